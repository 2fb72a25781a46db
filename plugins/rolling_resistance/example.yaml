# A disc (r 0.5 m) launched at 0.5 m/s, rolling without slip, on the top of a ground disc
# of radius 1e4 m (a flat to 1e-5 over the run) that fixed springs hold and a point load
# relieves of its weight; rolling resistance of the plugin file next to this one
# (k_roll 1e5 kN/m, mu_r 0.1), tangential law cundall_strack (installed plugin, mu 1).
# The disc starts half its stop distance before the top, so the ground's curvature adds
# no work. Units: t, m, s, kN (density t/m^3, young kN/m^2, stiffness kN/m).
# The scene of closed_forms.stopping at dt = 1 ms (docs/formulation.md, rolling_resistance).

plugins: [ddaframe_rolling_resistance.py]

time: {dt: 1.0e-3, steps: 1000}
gravity: [0.0, -9.81]
characteristic_length: 0.5
solver: direct

materials:
  ball: {density: 2.0, young: 1.0e+6, poisson: 0.3}
  ground: {density: 1.0e-4, young: 1.0e+10, poisson: 0.3}

discs:
  # centre at the static overlap W / kp and the static strain -W (1 - nu) / (2 pi r E)
  - {center: [-0.09557377975, 0.49998241687], radius: 0.5, material: ball, strain: -3.4335e-6,
     velocity: [0.5, 4.77845e-6], angular_velocity: -1.00001884337}
  - {center: [0.0, -1.0e+4], radius: 1.0e+4, material: ground, strain: -1.71675e-14}

contact:
  normal: {stiffness: 1.0e+6}
  shear: {law: cundall_strack, friction: 1.0, stiffness: 1.0e+6}
  rolling:
    law: rolling_resistance
    parameters: {stiffness: 1.0e+5, friction: 0.1}

fixed_springs:
  - {disc: 1, stiffness: 1.0e+11}
  - {disc: 1, stiffness: 1.0e+11, point: [5000.0, -1.0e+4]}
  - {disc: 1, stiffness: 1.0e+11, point: [-5000.0, -1.0e+4]}

point_loads:
  - {disc: 1, point: [0.0, -1.0e+4], force: [0.0, 308190.2393171587]}

# Closed forms (docs/formulation.md, rolling_resistance): with the lever arm
# a = r (1 + eps) - dn / 2 and I = m r^2 / 2, s = v0^2 (1 + I/(m a^2)) / (2 g mu_r R*/a),
# t = v0 (1 + I/(m a^2)) / (g mu_r R*/a).
probes:
  - name: stop_distance
    kind: disc
    disc: 0
    field: ux
    reduce: max
    reference: 0.19113985451
    reference_source: "closed form: v0^2 (1 + I/(m a^2)) / (2 g mu_r R*/a) (docs/formulation.md)"
    unit: m
  - name: stop_time
    kind: disc
    disc: 0
    field: ux
    reduce: time_of_max
    reference: 0.76455941804
    reference_source: "closed form: v0 (1 + I/(m a^2)) / (g mu_r R*/a) (docs/formulation.md)"
    unit: s
