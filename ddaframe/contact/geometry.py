"""Contact geometry of all candidate pairs, computed once per step and shared by every
contact law (normal and tangential).

For a pair (i, j): n = (cos a, sin a) the unit vector from centre i to centre j, L the
centre distance, t = (-sin a, cos a).

* penetration (eq. 24, corrected): dn = dn0 + E_i D_i + E_j D_j,
  dn0 = r_i (1 + eps_i) + r_j (1 + eps_j) - L,
  E_i = (cos a, sin a, 0, r_i / l),  E_j = (-cos a, -sin a, 0, r_j / l);
* shear displacement of the step (eq. 27, corrected): ds = G_i D_i + G_j D_j,
  G_i = (-sin a, cos a, l_i / l, 0),  G_j = (sin a, -cos a, l_j / l, 0),
  with lever arms l_i = r_i (1 + eps_i) - dn0 / 2, l_j = r_j (1 + eps_j) - dn0 / 2 from
  each centre to the contact point at the middle of the overlap, so l_i + l_j = L and a
  rigid rotation gives ds = 0 exactly. (The paper uses r (1 + eps); the difference is
  dn0 / 2 and its arms give ds = theta * dn0 under a rigid rotation theta.)
"""
from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cached_property

import numpy as np

from .. import kernels


@dataclass
class ContactGeometry:
    """The step's contact frame in compact form: 8 numbers per contact; the rows E, G
    (``U``) are formed only when asked for (the compiled kernels never ask)."""
    i: np.ndarray         # (m,) first disc
    j: np.ndarray         # (m,) second disc, i < j
    distance: np.ndarray  # (m,) L
    dn0: np.ndarray       # (m,) penetration at the start of the step (> 0: overlap)
    normal: np.ndarray    # (m, 2) unit vector n = (cos a, sin a) from i to j
    arms: np.ndarray      # (m, 4) [r_i, r_j, l_i, l_j] / l: the strain and rotation entries
    keys: np.ndarray      # (m,) int64 pair key i * n + j (sorted)

    @property
    def count(self) -> int:
        return int(self.i.shape[0])

    @cached_property
    def U(self) -> np.ndarray:
        """(m, 2, 8) rows E = [E_i, E_j] and G = [G_i, G_j]."""
        m = self.count
        u = np.zeros((m, 2, 8))
        c, s = self.normal[:, 0], self.normal[:, 1]
        a = self.arms
        u[:, 0, 0], u[:, 0, 1], u[:, 0, 3] = c, s, a[:, 0]
        u[:, 0, 4], u[:, 0, 5], u[:, 0, 7] = -c, -s, a[:, 1]
        u[:, 1, 0], u[:, 1, 1], u[:, 1, 2] = -s, c, a[:, 2]
        u[:, 1, 4], u[:, 1, 5], u[:, 1, 6] = s, -c, a[:, 3]
        return u

    @property
    def E(self) -> np.ndarray:
        """(m, 8) normal row: dn - dn0 = E . d."""
        return self.U[:, 0]

    @property
    def G(self) -> np.ndarray:
        """(m, 8) shear row: ds = G . d."""
        return self.U[:, 1]

    def subset(self, mask: np.ndarray) -> "ContactGeometry":
        return ContactGeometry(**{f.name: getattr(self, f.name)[mask] for f in fields(self)})


def contact_geometry(position, radius, strain, length, i, j, keys=None) -> ContactGeometry:
    """Geometry of pairs (i, j) at the current configuration (one kernel call, no loops
    here; see ``ddaframe.kernels``: ``pair_frame``)."""
    dist, dn0, nrm, arms = kernels.active().pair_frame(position, radius, strain, float(length), i, j)
    return ContactGeometry(i=i, j=j, distance=dist, dn0=dn0, normal=nrm, arms=arms,
                           keys=i.astype(np.int64) * radius.shape[0] + j if keys is None else keys)
