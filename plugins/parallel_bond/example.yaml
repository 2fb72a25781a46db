# A cantilever of six bonded discs (radius 0.5 m, in a row, touching), the first held by
# two stiff fixed springs off its centre (so its rotation is held too), a downward load
# P = 22.2 kN at the tip disc's centre applied suddenly at t = 0: 0.6 times the static
# load P_b = sigma_c I / (R_b x_0) = 37.04 kN that breaks the root bond in bending
# (I = 2 R_b^3 / 3, x_0 = 4.5 m from the root bond's contact point to the load). The
# beam swings past its static deflection and the root bond breaks at step 91 (t = 0.091
# s); the detached five discs then fall under the load. docs/formulation.md §4 (plugin
# parallel_bond) derives the static deflection and the breaking load.
# Units: t, m, s, kN (density t/m^3, young kN/m^2, bond stiffnesses kN/m^3, strengths kPa).

plugins: [ddaframe_parallel_bond.py]

time: {dt: 1.0e-3, steps: 240}

materials:
  rock: {density: 2.0, young: 1.0e+7, poisson: 0.3}

discs:
  - {center: [0.0, 0.0], radius: 0.5, material: rock}
  - {center: [1.0, 0.0], radius: 0.5, material: rock}
  - {center: [2.0, 0.0], radius: 0.5, material: rock}
  - {center: [3.0, 0.0], radius: 0.5, material: rock}
  - {center: [4.0, 0.0], radius: 0.5, material: rock}
  - {center: [5.0, 0.0], radius: 0.5, material: rock}

contact:
  normal: {stiffness: 1.0e+6}
  cohesion:
    law: parallel_bond
    parameters:
      normal_stiffness: 1.0e+6     # kn_b, kN/m^3
      shear_stiffness: 1.0e+5      # ks_b, kN/m^3
      tensile_strength: 1.0e+3     # sigma_c, kPa
      shear_strength: 1.0e+3       # tau_c, kPa
      radius_multiplier: 1.0       # lambda: R_b = lambda min(r_i, r_j)

fixed_springs:
  - {disc: 0, stiffness: 1.0e+9, point: [-0.25, 0.0]}
  - {disc: 0, stiffness: 1.0e+9, point: [0.25, 0.0]}

point_loads:
  - {disc: 5, force: [0.0, -22.2222222222]}
