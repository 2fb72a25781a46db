# Two-disc collision over contact stiffness x impact speed (12 runs of 500 steps).
#   ddaframe sweep ddaframe/sweeps/collision_stiffness.yaml --workers 2
# The contact of the linear spring lasts the same time whatever the speed: 0.042 s at
# k = 5e3 down to 0.020 s at k = 4e4 (docs/sweeps.md), all within the 0.05 s simulated, a
# little longer than pi sqrt(m_eff / k) of rigid discs (0.039 and 0.014 s: the discs'
# breathing, their strain unknown, takes part, the more so the stiffer the spring), and the
# restitution (separation over approach speed; the discs' breathing keeps 1 - e^2 of the
# energy) depends on k only.
# docs/sweeps.md explains every key.

base: ../scenes/two_disc_collision.yaml

grid:
  contact.normal.stiffness: [5.0e+3, 1.0e+4, 2.0e+4, 4.0e+4]   # kN/m
  discs.0.velocity.0: [0.5, 1.0, 2.0]                         # impact speed, m/s

labels:
  contact.normal.stiffness: stiffness
  discs.0.velocity.0: speed

collect:
  contact_duration: probes.contact_duration    # s
  restitution: probes.restitution              # -
  kinetic_end: energy.kinetic                  # kN m
  steps: steps

plot:
  x: stiffness
  y: [contact_duration, restitution]
  group: speed
  log_x: true
  title: two-disc collision
