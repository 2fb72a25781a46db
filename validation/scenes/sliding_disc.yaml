# A disc started sliding at 1 m/s on a flat support: Coulomb friction slows it and spins
# it up until it rolls. Closed form (validation/closed_forms.py): v_end = v0 q / (1 + q),
# q = 2 (l/r)^2 (2/3 v0 at l = r), rolling from t = 0.068 s.
# The support is a disc of radius 1000 m (flat over the 0.1 m travelled: slope < 1e-4)
# held by two stiff fixed springs; the ball starts at its static penetration W/kp.
# The stick spring ks = 1e10 is much stiffer than m / dt^2 (docs/formulation.md).
# Units: t, m, s, kN.

time: {dt: 1.0e-4, end: 0.1}
gravity: [0.0, -9.8]

materials:
  ball:   {density: 2.0, young: 1.0e+6, poisson: 0.3}
  ground: {density: 1.0e-6, young: 1.0e+8, poisson: 0.3}

discs:
  - {center: [0.0, -1000.0], radius: 1000.0, material: ground}
  - {center: [0.0, 0.49846061959974103], radius: 0.5, material: ball, velocity: [1.0, 0.0]}

contact:
  normal: {stiffness: 1.0e+4}
  shear: {law: coulomb_friction, friction: 0.5, stiffness: 1.0e+10}

fixed_springs:
  - {disc: 0, stiffness: 1.0e+9}
  - {disc: 0, stiffness: 1.0e+9, point: [500.0, -1000.0]}

probes:
  - name: rolling_speed
    kind: disc
    disc: 1
    field: vx
    reduce: mean_from
    time: 0.08
    reference: 0.665981619215519
    reference_source: "closed form: v0 q / (1 + q), q = 2 (l/r)^2 (validation/closed_forms.py)"
    unit: m/s
  - name: rolling_spin
    kind: disc
    disc: 1
    field: angular_velocity
    reduce: mean_from
    time: 0.08
    reference: -1.3340167977431001
    reference_source: "closed form: -v_end / l (validation/closed_forms.py)"
    unit: rad/s
