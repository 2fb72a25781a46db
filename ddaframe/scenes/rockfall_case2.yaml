# Rock fall on a sand-covered tunnel lining: Koike & Mikami (2000), section 4, Case 2,
# at reduced length.
#
# Units: t, m, s, kN (density = the paper's unit weight in t/m^3, young in kN/m^2,
# spring stiffness in kN/m).
#
#   * lining: one row of 40 discs of radius 0.05 at y = 0, x = -1.95 ... 1.95 (group lining)
#   * sand:   hexagonal bed of 10 rows (40 / 39 discs alternately, 395 discs) of radius 0.05,
#             bottom row at y = 0.1 (touching the lining), spanning x in [-2, 2] (group sand)
#   * rock:   one disc of diameter 0.6 m falling at 10 m/s, touching the top sand row
#
# Disc indices: lining 0-39, sand 40-434, rock 435 (436 discs).
# This runs 100 steps (10 ms); set `time.steps: 250` for the paper's 25 ms.

time: {dt: 1.0e-4, steps: 100}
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
  # top sand row centre y = 0.1 + 9 * 0.1 * sqrt(3) / 2 = 0.879422863; rock y = that + 0.05 + 0.3
  - center: [0.0, 1.2294228634059948]
    radius: 0.3
    material: rock
    velocity: [0.0, -10.0]
    group: rock

contact:
  normal: {law: normal_contact, stiffness: 1.0e+4}
  shear: {law: shear_contact, friction: 0.5}     # stiffness omitted: the normal stiffness
  detection: {policy: open_close}

fixed_springs:
  - {group: lining, stiffness: 1.0e+6}
  # the leftmost and rightmost sand disc of every row (rows of 40, 39, 40, ... discs from index 40)
  - stiffness: 1.0e+6
    discs: [40, 79, 80, 118, 119, 158, 159, 197, 198, 237,
            238, 276, 277, 316, 317, 355, 356, 395, 396, 434]

integrator: shi
solver: auto          # cg, and sparse LU for a system cg cannot solve well (docs/formulation.md §7)
output: {every: 10}

# The paper's two forces: the vertical contact force on the rock, and the one the sand
# puts on the lining (downward, so its peak is the minimum), each the resultant of the
# contact forces of contacts.csv (docs/output.md)
probes:
  - {name: rock_force_peak, kind: contact_force, group: rock, component: y, reduce: max, unit: kN}
  - {name: lining_force_peak, kind: contact_force, group: lining, from_group: sand, component: y,
     reduce: min, unit: kN}
