# Rockfall Case 2 (validation/scenes/rockfall_case2.yaml) with a history shear law: the
# `cundall_strack` plugin (plugins/cundall_strack: an elastic stick spring kept from step to
# step, capped at friction 0.5 of the normal force) in place of the paper's `shear_contact`,
# whose stick spring acts on each step's increment only (a dashpot of coefficient ks dt,
# docs/formulation.md section 4.9). Shear stiffness = the normal one, as in the paper's law.
# Everything else is Case 2's. docs/accuracy.md compares the two: what the paper's law makes
# of the time step.
#
# Rock fall on a sand cushion over a tunnel lining: Koike & Mikami (2000), section 4,
# Table 3 Case 2 (hexagonal (close) packing, 10 rows, 395 sand discs, sand 87.9 cm), Table 4.
#
# Units: t, m, s, kN (density = the paper's unit weight in t/m^3, young in kN/m^2,
# spring stiffness in kN/m).
#
#   * lining: one row of 40 discs of radius 0.05 at y = 0, x = -1.95 ... 1.95 (group lining),
#             each tied to its centre by a fixed spring (choice: the paper leaves the
#             lining's discs open; see docs/validation.md for what the choice moves)
#   * sand:   10 rows of radius 0.05 discs, row sizes 40/39, bottom row at
#             y = 0.1 (touching the lining), x in [-2, 2] (group sand); disc 40 is bottom left
#   * rock:   one disc of diameter 0.6 m at x = 0 falling at 10 m/s, touching the top sand
#             row (the top row has a disc at x = 0: rock centre = top centre + 0.05 + 0.3); disc 435
#
# Fixed springs (1e6 kN/m) on the lining and on the leftmost and rightmost sand disc of
# every row; mode total (restoring), a choice: the paper prints the increment form.
# 400 steps (40 ms): the paper reports the settlement at 25 ms; the peak strains near
# the lining come after the wave has reached it (about 25 ms for the 1.2 m beds).

time: {dt: 1.0e-4, steps: 400}
gravity: [0.0, -9.8]

materials:                      # paper Table 4
  rock:   {density: 2.0, young: 1.0e+6, poisson: 0.25}
  sand:   {density: 1.8, young: 1.0e+4, poisson: 0.35}
  lining: {density: 2.5, young: 3.0e+6, poisson: 0.20}

discs:
  - row: {start: [-1.95, 0.0], count: 40, radius: 0.05, material: lining, group: lining}
  - hexagonal:
      origin: [-1.95, 0.1]
      rows: 10
      columns: 40
      alternate: shorter
      radius: 0.05
      material: sand
      group: sand
  - center: [0.0, 1.2294228634059947]
    radius: 0.3
    material: rock
    velocity: [0.0, -10.0]
    group: rock

contact:
  normal: {law: normal_contact, stiffness: 1.0e+4}
  shear: {law: cundall_strack, friction: 0.5, stiffness: 1.0e+4}   # history law; ks = kn
  detection: {policy: open_close}

fixed_springs:
  - {group: lining, stiffness: 1.0e+6}
  # leftmost and rightmost sand disc of every row
  - stiffness: 1.0e+6
    discs: [40, 79, 80, 118, 119, 158, 159, 197, 198, 237,
            238, 276, 277, 316, 317, 355, 356, 395, 396, 434]

integrator: shi
solver: auto          # cg, and sparse LU for a system cg cannot solve well (docs/formulation.md §7)
output: {every: 10}

# measured by `ddaframe study --end 0.025` (docs/accuracy.md); the paper reports 0.143 m
probes:
  - {name: settlement_25ms, kind: disc, disc: 435, field: uy, reduce: at, time: 0.025, unit: m}
