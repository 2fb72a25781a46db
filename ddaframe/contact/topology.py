"""Connectivity of the candidate pairs: what stays fixed while the pair list does.

Built once per rebuild of the pair list (not per step, not per open-close iteration):
the pairs and their keys, the entity-to-DOF map of a pair (8 unknowns: disc i's four,
then disc j's four) and the sparse scatter ``P`` (4n x 8m, one 1 per column) that adds
local pair vectors into the global (n, 4) vector: ``y += P @ local.ravel()``. The block
pattern of an assembled matrix is made from it only when a solver asks for one.
"""
from __future__ import annotations

from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .. import kernels


class PairTopology:
    def __init__(self, n_discs: int, i: np.ndarray, j: np.ndarray):
        self.n = int(n_discs)
        self.pairs = np.stack([i, j], axis=1)
        self.i, self.j = self.pairs[:, 0], self.pairs[:, 1]
        self.keys = self.i.astype(np.int64) * self.n + self.j
        m = self.pairs.shape[0]
        index = np.int32 if 4 * self.n < 2**31 else np.int64
        self.dofs = (4 * self.pairs[:, :, None] + np.arange(4)).reshape(m, 8).astype(index)  # unknowns

    @cached_property
    def scatter(self) -> sp.csr_matrix:
        """(4n, 8m) sparse sum of local pair vectors (the numpy kernels' scatter)."""
        m = self.count
        return sp.csr_matrix((np.ones(8 * m), (self.dofs.ravel(), np.arange(8 * m))),
                             shape=(4 * self.n, 8 * m))

    @property
    def count(self) -> int:
        return int(self.i.shape[0])

    def gather(self, x: np.ndarray) -> np.ndarray:
        """Local (m, 8) values of the global (n, 4) or (4n,) array x."""
        return kernels.active().gather_pairs(self, np.ascontiguousarray(x).reshape(-1))

    def scatter_add(self, local: np.ndarray) -> np.ndarray:
        """Global (4n,) sum of local (m, 8) pair vectors."""
        return kernels.active().scatter_pairs(self, local)

    def subset(self, mask: np.ndarray) -> "PairTopology":
        return PairTopology(self.n, self.i[mask], self.j[mask])

    def chunks(self, parts: int):
        """The pairs cut into ``parts`` runs of whole discs for the threaded scatter kernels
        (kernels/chunks.py), kept while the list is."""
        runs = self.__dict__.setdefault("_runs", {})
        if parts not in runs:
            from ..kernels.chunks import plan
            runs[parts] = plan(self.i, self.j, self.n, parts)
        return runs[parts]

    @cached_property
    def block_pattern(self):
        """The BSR pattern (diagonal plus both blocks of every pair), for assembled solves."""
        from ..assembly import BlockPattern
        return BlockPattern(self.n, self.pairs)

    @cached_property
    def block_map(self) -> np.ndarray:
        """(m, 2, 2) positions of the pairs' blocks in ``block_pattern``."""
        return self.block_pattern.scatter_map(self.pairs)
