# Two equal touching discs, the left one moving right at 1 m/s (the scene of
# ddaframe/scenes/two_disc_collision.yaml): the paper's normal spring with the dashpot of
# the plugin file next to this one beside it, asked for a restitution of 0.5 (of rigid
# discs). Units: t, m, s, kN (density t/m^3, young kN/m^2, stiffness kN/m).

plugins: [ddaframe_viscous_damping.py]

time: {dt: 1.0e-4, steps: 500}

materials:
  elastic: {density: 2.0, young: 1.0e+4, poisson: 0.3}

discs:
  - {center: [0.0, 0.0], radius: 0.5, material: elastic, velocity: [1.0, 0.0]}
  - {center: [1.0, 0.0], radius: 0.5, material: elastic}

contact:
  normal: {stiffness: 1.0e+4}
  damping:
    law: viscous_damping
    parameters: {restitution: 0.5}

# Closed forms (docs/plugin-guide.md, "What it measured"; plugins/viscous_damping/
# closed_forms.py): the discs' uniform strain softens the contact, so the impact keeps
# more than the 0.5 asked for rigid discs.
probes:
  - name: restitution
    kind: restitution
    discs: [0, 1]
    reference: 0.5969413829
    reference_source: "closed form: spring-dashpot with uniform strain (docs/plugin-guide.md)"
    unit: "-"
  - name: contact_duration
    kind: contact_duration
    discs: [0, 1]
    reference: 0.0319979820
    reference_source: "closed form: spring-dashpot with uniform strain (docs/plugin-guide.md)"
    unit: s
  - name: energy_balance
    kind: energy_balance
    reference: -0.3084752515
    reference_source: "closed form: energy kept by the discs after the impact (docs/plugin-guide.md)"
    unit: "-"
