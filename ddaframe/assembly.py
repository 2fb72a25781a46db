"""Block-sparse assembly (4x4 blocks per disc pair), scikit-fem style, for the solves and
spectra that need an assembled matrix (``StepSystem.assembled``; cg and the explicit
scheme apply K matrix-free, see system.py).

``BlockPattern`` holds the diagonal plus the (i, j) and (j, i) blocks of given pairs; the
pattern of the candidate contact pairs is kept with them (``PairTopology.block_pattern``)
while the Verlet list is unchanged. ``scatter_map`` gives the index of every local 4x4
block in the BSR data array; adding local blocks is then one ``np.bincount``, with no
Python loop over entities.
"""
from __future__ import annotations

import copy

import numpy as np
import scipy.sparse as sp

from . import kernels

BLOCK = 4


def entry_rows_cols(row: np.ndarray, col: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scalar row and column of every entry of the blocks at (row, col), in the order of
    the block data flattened (block, then entry row, then entry column)."""
    i = np.arange(BLOCK)
    rows = (row[:, None, None] * BLOCK + i[None, :, None]).repeat(BLOCK, axis=2).reshape(-1)
    cols = (col[:, None, None] * BLOCK + i[None, None, :]).repeat(BLOCK, axis=1).reshape(-1)
    return rows, cols


class BlockPattern:
    def __init__(self, n_discs: int, pairs: np.ndarray):
        """Pattern with the diagonal blocks and both (i, j) and (j, i) for each pair."""
        self.n = n_discs
        diag = np.arange(n_discs, dtype=np.int64)
        rows = [diag]
        cols = [diag]
        if pairs.size:
            rows += [pairs[:, 0], pairs[:, 1]]
            cols += [pairs[:, 1], pairs[:, 0]]
        self.indptr, self.col, _ = kernels.active().distinct_pairs(
            np.concatenate(rows), np.concatenate(cols), n_discs)     # the blocks, row by row
        self.row = np.repeat(np.arange(n_discs, dtype=np.int64), np.diff(self.indptr))
        self.keys = self.row * n_discs + self.col
        self.nnzb = self.keys.shape[0]
        # derived index arrays of entity and scatter-map arrays, by the array's identity
        # (the array is kept with its entry, so its id cannot be reused while cached)
        self._maps: dict[tuple[int, str], tuple[np.ndarray, np.ndarray]] = {}
        self._diagonal: np.ndarray | None = None
        self._diagonal_flat: np.ndarray | None = None
        self._upper = None
        self._reduced: ScalarPattern | None = None
        self._template = None            # see _with_data

    #: how many entity arrays' index arrays a pattern keeps (the contact pairs, each term's
    #: entities and their flat scatter indices: a handful per step)
    KEPT_MAPS = 16

    def _kept(self, key: np.ndarray, tag: str, make):
        """``make()`` for the array ``key``, computed once while ``key`` is kept."""
        entry = self._maps.get((id(key), tag))
        if entry is not None and entry[0] is key:
            return entry[1]
        value = make()
        if len(self._maps) >= self.KEPT_MAPS:
            self._maps.pop(next(iter(self._maps)))
        self._maps[(id(key), tag)] = (key, value)
        return value

    def block_index(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Position in the data array of blocks (a, b); the blocks must be in the pattern."""
        key = a.astype(np.int64) * self.n + b
        pos = np.searchsorted(self.keys, key)
        if np.any(pos >= self.nnzb) or np.any(self.keys[np.minimum(pos, self.nnzb - 1)] != key):
            raise ValueError("block outside the sparsity pattern")
        return pos

    def diagonal_index(self) -> np.ndarray:
        """(n,) positions of the diagonal blocks (computed once)."""
        if self._diagonal is None:
            d = np.arange(self.n, dtype=np.int64)
            self._diagonal = self.block_index(d, d)
        return self._diagonal

    def scatter_map(self, discs: np.ndarray) -> np.ndarray:
        """(n_e, k, k) block positions for entities with discs (n_e, k) (computed once for
        the same ``discs`` array)."""
        def make():
            k = discs.shape[1]
            a = np.repeat(discs[:, :, None], k, axis=2)
            b = np.repeat(discs[:, None, :], k, axis=1)
            return self.block_index(a.reshape(-1), b.reshape(-1)).reshape(discs.shape[0], k, k)
        return self._kept(discs, "map", make)

    def zeros(self) -> np.ndarray:
        return np.zeros((self.nnzb, BLOCK, BLOCK))

    def _flat(self, smap: np.ndarray) -> np.ndarray:
        """The flat data positions (n_e k k 16,) of the blocks of ``smap``, kept with it."""
        return self._kept(smap, "flat", lambda: (smap.reshape(-1, 1) * (BLOCK * BLOCK)
                                                 + np.arange(BLOCK * BLOCK)).reshape(-1))

    def add(self, data: np.ndarray, smap: np.ndarray, local_k: np.ndarray) -> None:
        """Scatter local matrices (n_e, 4k, 4k) into the block data."""
        n_e, k, _ = smap.shape
        if n_e == 0:
            return
        blocks = local_k.reshape(n_e, k, BLOCK, k, BLOCK).transpose(0, 1, 3, 2, 4)
        kernels.active().add_blocks(data, self._flat(smap), blocks)

    def add_frame(self, data: np.ndarray, smap: np.ndarray, u: np.ndarray, c: np.ndarray) -> None:
        """Scatter the contact blocks U^T C U of pairs (``smap`` (m, 2, 2), frame rows U
        (m, 2, 8), contact-frame stiffnesses C (m, 2, 2)) into the block data; an open
        contact's (C = 0) adds nothing and is skipped."""
        if smap.shape[0]:
            kernels.active().add_frame_blocks(data, self._flat(smap), u, c)

    def matrix(self, data: np.ndarray) -> sp.bsr_matrix:
        """The BSR matrix of block data ``data`` (not copied) in this pattern."""
        return _with_data(self, lambda: sp.bsr_matrix((data, self.col, self.indptr),
                                                      shape=(self.n * BLOCK, self.n * BLOCK)), data)

    def diagonal_data(self, diagonal: np.ndarray) -> np.ndarray:
        """New block data with the (4n,) ``diagonal`` on the diagonal blocks' diagonals and
        zeros elsewhere (the 4n entries set, not 16n added)."""
        if self._diagonal_flat is None:     # unknown 4i + s: entry (s, s) of disc i's diagonal block
            self._diagonal_flat = ((self.diagonal_index()[:, None] * (BLOCK * BLOCK)
                                    + np.arange(BLOCK) * (BLOCK + 1)).reshape(-1))
        data = self.zeros()
        data.reshape(-1)[self._diagonal_flat] = diagonal
        return data

    def reduced(self, free: np.ndarray) -> "ScalarPattern":
        """The pattern of the rows and columns ``free`` (flat indices of scalar unknowns,
        increasing) of ``matrix(data)``, as a CSR layout into ``data.reshape(-1)``: every
        entry of the pattern's blocks in those rows and columns, zeros too. The last one is
        kept while ``free`` holds the same indices (a scene's free unknowns change only with
        its kinematics), so the open-close rounds and steps between Verlet rebuilds reuse it."""
        last = self._reduced
        if last is not None and np.array_equal(last.free, free):
            return last
        inverse = np.full(self.n * BLOCK, -1, dtype=np.int64)
        inverse[free] = np.arange(free.shape[0])
        indptr, indices, take = kernels.active().reduced_layout(self.row, self.col, inverse, free.shape[0])
        has = np.zeros(self.n, dtype=bool)
        has[free // BLOCK] = True
        n, pairs = self.node_graph()          # of the discs that keep an unknown
        graph = (n, pairs[has[pairs[:, 0]] & has[pairs[:, 1]]])
        self._reduced = ScalarPattern(indptr, indices, take, free.copy(), graph)
        return self._reduced

    def upper_layout(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(indptr, indices, take): the upper triangle of the scalar matrix, every entry of
        the pattern's blocks kept (zeros too, so the layout is that of the pattern, not of
        the values), in CSC order; its data is ``data.reshape(-1)[take]``. Computed once."""
        if self._upper is None:
            rows, cols, take = self.upper_entries()
            order, indptr = kernels.active().csc_order(cols, rows, self.n * BLOCK)
            self._upper = indptr, rows[order], take[order]
        return self._upper

    def upper_entries(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rows, cols, take): every entry of the upper triangle (rows <= cols) of the scalar
        matrix, in no particular order, and its position in ``data.reshape(-1)``."""
        rows, cols = entry_rows_cols(self.row, self.col)
        take = np.flatnonzero(rows <= cols)
        return rows[take], cols[take], take

    def block_unknowns(self) -> np.ndarray:
        """The unknown of the block matrix (disc * 4 + slot) of every scalar unknown."""
        return np.arange(self.n * BLOCK)

    def node_graph(self) -> tuple[int, np.ndarray]:
        """(discs, pairs (m, 2)): the graph of the pattern's off-diagonal blocks, each pair once."""
        upper = self.row < self.col
        return self.n, np.stack([self.row[upper], self.col[upper]], axis=1)

    def row_abs_sum_max(self, data: np.ndarray) -> float:
        """max over rows of the sum of |entries|: ||K||_inf of ``matrix(data)``."""
        if not self.nnzb:
            return 0.0
        return kernels.active().block_row_abs_sum_max(data, self.indptr)


class ScalarPattern:
    """A symmetric CSR pattern cut from a ``BlockPattern`` (``BlockPattern.reduced``): the
    matrix of the free unknowns, with the layout the direct solver asks a matrix for (the
    upper triangle in CSC order and the row sums, as ``BlockPattern`` gives them)."""

    def __init__(self, indptr: np.ndarray, indices: np.ndarray, take: np.ndarray, free: np.ndarray,
                 graph: tuple[int, np.ndarray]):
        self.indptr, self.indices = indptr, indices
        self.take = take                 # positions of the entries in the block data, flat
        self.free = free                 # the block matrix's rows and columns kept
        self.graph = graph               # (discs, pairs): the graph of its discs' blocks
        self.n = indptr.shape[0] - 1
        #: what makes two patterns equal (the direct solver keeps its analysis for an equal one)
        self.keys = np.concatenate([indptr, indices])
        self._upper = None
        self._template = None            # see _with_data

    def matrix(self, block_data: np.ndarray) -> sp.csr_matrix:
        """The free rows and columns of ``BlockPattern.matrix(block_data)``."""
        data = block_data.reshape(-1)[self.take]
        return _with_data(self, lambda: sp.csr_matrix((data, self.indices, self.indptr),
                                                      shape=(self.n, self.n)), data)

    def upper_layout(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(indptr, indices, take): the upper triangle in CSC order; its data is
        ``data[take]`` of ``matrix(...)``'s data. Computed once."""
        if self._upper is None:
            rows, cols, take = self.upper_entries()
            order, indptr = kernels.active().csc_order(cols, rows, self.n)
            self._upper = indptr, rows[order], take[order]
        return self._upper

    def upper_entries(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(rows, cols, take): every entry of the upper triangle (rows <= cols), in no
        particular order, and its position in ``matrix(...)``'s data."""
        rows = np.repeat(np.arange(self.n), np.diff(self.indptr))
        take = np.flatnonzero(rows <= self.indices)
        return rows[take], self.indices[take], take

    def block_unknowns(self) -> np.ndarray:
        """The unknown of the block matrix (disc * 4 + slot) of every free unknown."""
        return self.free

    def node_graph(self) -> tuple[int, np.ndarray]:
        """(discs, pairs (m, 2)): the graph of the discs' blocks that hold free unknowns."""
        return self.graph

    def row_abs_sum_max(self, data: np.ndarray) -> float:
        """max over rows of the sum of |entries| (every row holds its diagonal entry)."""
        if not self.n:
            return 0.0
        return float(np.add.reduceat(np.abs(data), self.indptr[:-1]).max())


def frame_to_local(u: np.ndarray, c: np.ndarray) -> np.ndarray:
    """(m, 8, 8) local blocks U^T C U of contact-frame stiffnesses C (m, 2, 2) with the
    frame rows U (m, 2, 8), as two batched matrix products (a three-operand einsum, which
    numpy runs as a plain loop, is 20 times slower)."""
    return np.swapaxes(u, 1, 2) @ (c @ u)


def add_vector(rhs: np.ndarray, discs: np.ndarray, local_f: np.ndarray) -> None:
    """Scatter local load vectors (n_e, 4k) into the global (n, 4) load, in entity order
    (repeated discs summed one after the other, as ``np.add.at``: the kernels' scatter, bit
    for bit, without its overhead)."""
    n_e, k = discs.shape
    if not rhs.flags.c_contiguous:
        np.add.at(rhs, discs.reshape(-1), local_f.reshape(n_e * k, BLOCK))
        return
    dofs = (BLOCK * discs[:, :, None] + np.arange(BLOCK)).reshape(n_e, BLOCK * k)
    kernels.active().scatter_local(dofs, local_f.reshape(n_e, BLOCK * k), rhs.reshape(-1))


def gather(d: np.ndarray, discs: np.ndarray) -> np.ndarray:
    """Local increments (n_e, 4k) of entities from the global (n, 4) increments."""
    return d[discs].reshape(discs.shape[0], BLOCK * discs.shape[1])


def _with_data(pattern, make, data: np.ndarray):
    """The matrix of ``pattern`` with values ``data``: a shallow copy of a template kept with
    the pattern (``make()`` once, its values dropped) with its documented ``data`` attribute
    set, so that the open-close rounds skip scipy's constructor and its checks of the
    unchanged index arrays (about 25 us a round on the stiff column); ``layout`` is the
    pattern (the direct solver's upper-triangle layout). The template does not refer to the
    pattern: a reference cycle would keep every pattern, and what it holds, until the
    cyclic garbage collector ran."""
    if pattern._template is None:
        template = make()
        template.data = None          # (not kept alive with the pattern)
        pattern._template = template
    m = copy.copy(pattern._template)
    m.data = data
    m.layout = pattern
    return m
