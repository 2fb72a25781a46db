# One-dimensional wave propagation: Koike & Mikami (2000), section 3.1, basic case.
# An impact disc moving at 3 m/s hits a row of 11 touching discs.
# Units: t, m, s, kN (density t/m^3, young kN/m^2, stiffness kN/m). No gravity, no friction.

time: {dt: 1.0e-4, end: 0.2}    # 2000 steps

materials:
  impactor: {density: 2.2, young: 1.0e+5, poisson: 0.3}
  medium:   {density: 2.2, young: 1.0e+4, poisson: 0.3}

discs:
  - {center: [0.0, 0.0], radius: 0.5, material: impactor, velocity: [3.0, 0.0], group: impactor}
  - row: {start: [1.0, 0.0], count: 11, radius: 0.5, material: medium, group: medium}

contact:
  normal: {stiffness: 1.0e+4}

output: {every: 1}

# measured by `ddaframe study` (docs/accuracy.md); no closed form: a finer run is the reference
probes:
  - {name: wave_speed, kind: arrival_speed, discs: [2, 10], field: vx, unit: m/s}
  - {name: peak_strain, kind: disc, disc: 6, field: strain, reduce: min, unit: "-"}
