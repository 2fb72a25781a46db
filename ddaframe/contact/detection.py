"""Broad phase: candidate pairs of discs whose gap is below a margin.

``candidate_pairs`` is one query on a k-d tree (scipy.spatial.cKDTree, O(n log n)) over
the centres. Discs much larger than the typical one (boundary discs, radius ratios up to
1:100) are queried separately with their own radius so that one big disc does not
inflate the search radius of all others.

``VerletList`` keeps the pairs within ``margin + skin`` and rebuilds them only when the
discs have moved (or swollen) far enough that a pair outside the list could have come
within the current margin: the gap of a pair shrinks by at most the sum of its two discs'
movements |x - x_build| + |r - r_build| since the build, so at most by the sum of the two
largest movements.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .. import kernels


def candidate_pairs(position: np.ndarray, radius: np.ndarray, margin: float):
    """Pairs (i, j), i < j, with gap = |x_j - x_i| - r_i - r_j < margin, sorted by (i, j).

    ``radius`` is the current radius r(1 + eps). Returns two int64 arrays.
    """
    n = radius.shape[0]
    empty = np.zeros(0, dtype=np.int64)
    if n < 2:
        return empty, empty
    tree = cKDTree(position, balanced_tree=False, compact_nodes=False)   # faster to build here
    big = radius > 4.0 * np.median(radius)
    r_small = radius[~big].max() if np.any(~big) else 0.0
    pairs = tree.query_pairs(2.0 * r_small + margin, output_type="ndarray").astype(np.int64).reshape(-1, 2)
    if np.any(big):
        bi = np.flatnonzero(big)
        lists = tree.query_ball_point(position[bi], radius[bi] + radius.max() + margin)
        counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=len(lists))
        others = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists]) if counts.sum() else empty
        owners = np.repeat(bi, counts)
        extra = np.stack([np.minimum(owners, others), np.maximum(owners, others)], axis=1)
        pairs = np.concatenate([pairs, extra[owners != others]])
    if pairs.size == 0:
        return empty, empty
    keys = np.sort(pairs[:, 0] * n + pairs[:, 1])      # sorted by (i, j) ...
    if keys.size > 1:
        keys = keys[np.concatenate([[True], keys[1:] != keys[:-1]])]   # ... duplicates removed
    i, j = keys // n, keys % n
    gap = np.linalg.norm(position[j] - position[i], axis=1) - radius[i] - radius[j]
    keep = gap < margin
    return i[keep], j[keep]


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
