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
