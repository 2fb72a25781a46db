"""The two sides of a contact: discs 0..n-1, then wall segments n..n+S-1.

A contact pair (i, j) always has a disc i; j is a disc (j < n) or a wall segment (j >= n).
Contact laws read the properties of both sides here (``ctx.contacts.bodies``), never from
the disc arrays, so the same law serves disc-disc and disc-wall contacts. A wall segment
is a flat rigid body of the wall's material: radius and mass infinite (the effective
radius and mass of a disc-wall contact are the disc's), no rotation or strain unknown.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Bodies:
    n_discs: int
    radius: np.ndarray     # (N,) natural radius; inf for wall segments
    mass: np.ndarray       # (N,) M pi r^2; inf for wall segments
    young: np.ndarray      # (N,) E
    poisson: np.ndarray    # (N,) nu
    material: np.ndarray   # (N,) material index

    @property
    def count(self) -> int:
        return int(self.radius.shape[0])

    @property
    def walls(self) -> int:
        """Number of wall segments."""
        return self.count - self.n_discs

    @classmethod
    def of(cls, discs, walls=None, materials=None) -> Bodies:
        """The discs of ``discs`` (a DiscState) followed by the segments of ``walls`` (a
        resolved ``Walls``, whose materials are rows of ``materials``)."""
        if walls is None or walls.count == 0:
            return cls(discs.count, discs.radius, discs.mass, discs.young, discs.poisson,
                       np.asarray(discs.material, dtype=np.int64))
        inf = np.full(walls.count, np.inf)
        m = walls.material
        return cls(discs.count, np.concatenate([discs.radius, inf]), np.concatenate([discs.mass, inf]),
                   np.concatenate([discs.young, materials.young[m]]),
                   np.concatenate([discs.poisson, materials.poisson[m]]),
                   np.concatenate([np.asarray(discs.material, dtype=np.int64), m]))

    @staticmethod
    def effective(a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """a b / (a + b) (a harmonic half-sum: effective radius, effective mass), which is
        a where b is infinite (a wall)."""
        with np.errstate(invalid="ignore"):
            return np.where(np.isinf(b), a, a * b / (a + b))

    def effective_radius(self, g) -> np.ndarray:
        """(m,) r_i r_j / (r_i + r_j) of the contacts of geometry ``g`` (r_i on a wall)."""
        return self.effective(self.radius[g.i], self.radius[g.j])

    def effective_mass(self, g) -> np.ndarray:
        """(m,) m_i m_j / (m_i + m_j) (m_i on a wall)."""
        return self.effective(self.mass[g.i], self.mass[g.j])
