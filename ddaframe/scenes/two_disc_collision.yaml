# Two equal touching discs; the left one moves right at 1 m/s. No gravity, no friction.
# Units: t, m, s, kN (density t/m^3, young kN/m^2, stiffness kN/m).

time: {dt: 1.0e-4, steps: 500}

materials:
  elastic: {density: 2.0, young: 1.0e+4, poisson: 0.3}

discs:
  - {center: [0.0, 0.0], radius: 0.5, material: elastic, velocity: [1.0, 0.0]}
  - {center: [1.0, 0.0], radius: 0.5, material: elastic}

contact:
  normal: {stiffness: 1.0e+4}

# Closed forms (exact solution of the linear contact with the discs' uniform strain,
# validation/closed_forms.py): part of the energy stays in the discs' breathing, hence
# a restitution below 1 without any damping.
probes:
  - name: contact_duration
    kind: contact_duration
    discs: [0, 1]
    reference: 0.030430100721908056
    reference_source: "closed form: linear contact with uniform strain (validation/closed_forms.py)"
    unit: s
  - name: restitution
    kind: restitution
    discs: [0, 1]
    reference: 0.9702532183705976
    reference_source: "closed form: linear contact with uniform strain (validation/closed_forms.py)"
    unit: "-"
