"""Broad phase: candidate pairs of discs whose gap is below a margin.

``candidate_pairs`` asks the active kernels (``close_pairs``): the numpy kernels query a
k-d tree (scipy.spatial.cKDTree, O(n log n)) over the centres, the compiled ones sort the
discs into square cells of the typical disc's search diameter (O(n), as LAMMPS' bins).
Discs much larger than the typical one (boundary discs, radius ratios up to 1:100) are
searched separately with their own radius, so that one big disc does not inflate the
search radius of all others.

``VerletList`` keeps the pairs within ``margin + skin`` and rebuilds them only when the
discs have moved (or swollen) far enough that a pair outside the list could have come
within the current margin: the gap of a pair shrinks by at most the sum of its two discs'
movements |x - x_build| + |r - r_build| since the build, so at most by the sum of the two
largest movements.
"""
from __future__ import annotations

import numpy as np

from .. import kernels


def candidate_pairs(position: np.ndarray, radius: np.ndarray, margin: float):
    """Pairs (i, j), i < j, with gap = |x_j - x_i| - r_i - r_j < margin, sorted by (i, j).

    ``radius`` is the current radius r(1 + eps). Returns two int64 arrays. The search is
    the active kernels' ``close_pairs`` (a k-d tree, or compiled cells); both give the
    same pairs.
    """
    if radius.shape[0] < 2:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    return kernels.active().close_pairs(np.ascontiguousarray(position, dtype=np.float64),
                                        np.ascontiguousarray(radius, dtype=np.float64), float(margin))


class VerletList:
    """Candidate pairs within ``margin + skin``, rebuilt only when needed.

    ``pairs(position, radius, margin)`` returns the listed (i, j) and whether the list was
    rebuilt. Between rebuilds the list (and so the contact connectivity, the scatter maps
    and the contact state arrays) stays the same; pairs in the list whose gap is above
    the margin are simply open contacts.
    """

    def __init__(self, skin: float):
        self.skin = float(skin)
        self.builds = 0
        self._cutoff = -np.inf
        self._position = None
        self._radius = None
        self._i = self._j = np.zeros(0, dtype=np.int64)

    def approach(self, position: np.ndarray, radius: np.ndarray) -> float:
        """Bound on how much any pair's gap has shrunk since the build: the sum of the two
        largest |x - x_build| + |r - r_build| over the discs."""
        if self._position is None or self._position.shape != position.shape:
            return np.inf
        if position.shape[0] < 2:
            dx = position - self._position
            moved = np.sqrt(dx[:, 0] ** 2 + dx[:, 1] ** 2) + np.abs(radius - self._radius)
            return float(moved.sum())
        return float(kernels.active().largest_two_moves(position, self._position, radius, self._radius))

    @property
    def listed(self) -> tuple[np.ndarray, np.ndarray]:
        """The listed pairs (i, j)."""
        return self._i, self._j

    def state_dict(self) -> dict:
        """The list's whole state (arrays shared: a rebuild replaces them, never changes them)."""
        sd = {"i": self._i, "j": self._j, "cutoff": self._cutoff, "builds": self.builds}
        if self._position is not None:
            sd.update(position=self._position, radius=self._radius)
        return sd

    def load_state_dict(self, sd: dict) -> None:
        self._i, self._j = np.asarray(sd["i"]), np.asarray(sd["j"])
        self._position, self._radius = sd.get("position"), sd.get("radius")
        self._cutoff, self.builds = float(sd["cutoff"]), int(sd["builds"])

    def pairs(self, position: np.ndarray, radius: np.ndarray, margin: float):
        rebuilt = self.approach(position, radius) + margin >= self._cutoff
        if rebuilt:
            self._cutoff = margin + self.skin
            self._i, self._j = candidate_pairs(position, radius, self._cutoff)
            self._position, self._radius = position.copy(), radius.copy()
            self.builds += 1
        return self._i, self._j, rebuilt
