"""Sparse L D L^T of the nonzero entries of a kept symmetric layout (the direct solver's).

The step matrix's layout holds every candidate pair's blocks (``assembly.BlockPattern``),
so that it is kept while the Verlet list is; the blocks of the open contacts are zero.
A factorisation of the whole layout (``qdldl.Solver.update``) pays for them: on the
400-disc settling bed, whose side and diagonal neighbours are candidates but carry
nothing, L has 28,869 entries where the nonzero entries need 2,150. These factorisations
skip the zeros: their elimination tree and column counts are those of the matrix's
nonzero entries, computed at every factorisation (a fraction of the numeric work), in an
ordering kept with the layout.

* Ordering (``DiscOrdering``): AMD (qdldl's, from its factors' permutation) of the
  layout's graph of discs, the unknowns of a disc kept together in their order. Of the
  whole layout, so that the fill of any active set is at most that of the whole layout
  in the same ordering.
* ``MaskedLDL``: the up-looking algorithm of QDLDL (Stellato, Banjac, Goulart et al., the
  OSQP project; the same arithmetic, compiled with numba) on the nonzero entries.
* ``BlockLDL``: the same algorithm on the nonzero 4x4 blocks (a disc's unknowns; a disc
  with fewer free unknowns padded with unit pivots), each pivot block kept as its own
  unpivoted L D L^T and applied by solves: the scalar factorisation with the zeros inside
  a nonzero block kept, in dense 4x4 products (about twice as fast per multiply-add).
* ``NonzeroLDL``: the direct solver's; each factorisation takes the blocks when the
  nonzero blocks are mostly full, else the one of the two whose symbolic analysis counts
  fewer (weighted) multiply-adds.

The factor of a symmetric positive definite matrix needs no pivoting (backward stable); a
zero or non-finite pivot returns failure and the caller solves with a pivoted LU, as it
does when the backward error is too large (an indefinite matrix). Needs numba and qdldl
(the ``fast`` extra).
"""
from __future__ import annotations

import numba
import numpy as np
import scipy.sparse as sp

from .kernels.numba_kernels import _renamed, csc_order, distinct_pairs

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")
#: the small helpers of the loops below, inlined into them (a call costs the scalar factor
#: 40 % on the stiff column)
_inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")


def slp_enabled() -> bool:
    """Whether ``_slp_jit`` vectorises: LLVM 15 or later (numba turned LLVM's SLP
    vectorizer off by default in 0.57 for miscompilations of the LLVM 11 and 14 of its time,
    numba PR #8852), and not turned off by ``DDAFRAME_SLP=0``."""
    import os

    import llvmlite.binding as llvm
    return os.environ.get("DDAFRAME_SLP", "1") != "0" and llvm.llvm_version_info[0] >= 15


def _slp_jit(f):
    """f compiled as ``_jit`` with LLVM's superword-level parallelism (SLP) vectorizer on,
    when ``slp_enabled``: it packs the same operation on neighbouring values (a row of a
    4x4 block) into one SIMD instruction, in the same order and without reassociation, so
    the results are bit for bit the scalar code's (tests/step/test_sparse_ldl.py). The
    vectorised compile has its own name, so numba's cache never mixes the two."""
    if not slp_enabled():
        return _jit(f)
    return vectorised(_jit(_renamed(f, "_slp")))


def vectorised(dispatcher):
    """A numba dispatcher whose compiles (on a call with new argument types) run with
    LLVM's SLP vectorizer on (``_slp_jit``)."""
    plain = dispatcher.compile

    def compile_vectorised(sig):
        saved = numba.config.SLP_VECTORIZE
        numba.config.SLP_VECTORIZE = 1        # read when the pass manager is built
        try:
            return plain(sig)
        finally:
            numba.config.SLP_VECTORIZE = saved
    dispatcher.compile = compile_vectorised
    return dispatcher


@_inline
def _climb(i, j, parent, counts, work):
    """Column j's entry in row i: walk up the elimination tree from i to the nodes already
    visited for column j, setting missing parents to j and counting an entry of L in each
    column passed (Liu's algorithm, as QDLDL's etree). Returns the entries counted."""
    added = 0
    while work[i] != j:
        if parent[i] == -1:
            parent[i] = j
        counts[i] += 1
        added += 1
        work[i] = j
        i = parent[i]
    return added


@_inline
def _reach(b, k, parent, marked, path, pattern, top):
    """Push onto ``pattern`` (from ``top``) the unmarked path from the unmarked b up the
    elimination tree towards k, in topological order, marking it: row k's pattern of L
    (QDLDL). Returns the new top."""
    marked[b] = True
    path[0] = b
    depth = 1
    nxt = parent[b]
    while nxt != -1 and nxt < k and not marked[nxt]:
        marked[nxt] = True
        path[depth] = nxt
        depth += 1
        nxt = parent[nxt]
    while depth:
        depth -= 1
        pattern[top] = path[depth]
        top += 1
    return top


@_inline
def _row_pattern(k, ap, ai, nonzero, parent, marked, path, pattern):
    """Row k's pattern of L on ``pattern``, in topological order: the reach (``_reach``) of
    column k's off-diagonal entries that are not zero (``nonzero[p] != 0``: the values, or
    flags). Returns its length."""
    top = 0
    for p in range(ap[k], ap[k + 1]):
        b = ai[p]
        if b != k and nonzero[p] != 0 and not marked[b]:
            top = _reach(b, k, parent, marked, path, pattern, top)
    return top


@_inline
def _tree(n, ap, ai, keep, parent, counts, work):
    """Elimination tree (parent, -1 at a root) and column counts of L of the entries
    ``keep`` of the upper triangle (ap, ai) in CSC order (Liu's algorithm, as QDLDL's
    etree); the entries of L below the diagonal, or -1 when an entry lies below it."""
    for i in range(n):
        parent[i] = -1
        counts[i] = 0
        work[i] = -1
    total = 0
    for j in range(n):
        work[j] = j
        for p in range(ap[j], ap[j + 1]):
            i = ai[p]
            if i > j:
                return -1
            if i < j and keep[p]:
                total += _climb(i, j, parent, counts, work)
    return total


@_jit
def _etree(n, ap, ai, ax, parent, counts, work):
    """``_tree`` of the nonzero entries (values ax) of the upper triangle (ap, ai)."""
    return _tree(n, ap, ai, ax != 0.0, parent, counts, work)


@_jit
def _factor(n, ap, ai, ax, parent, counts, lp, li, lx, d, dinv, y, marked, pattern, path, fill):
    """Up-looking L D L^T (QDLDL's order of operations) of the nonzero entries: row k of L
    from the triangular solve with the rows before it, its pattern the reach of column k's
    entries in the elimination tree. Returns False on a zero or non-finite pivot."""
    lp[0] = 0
    for i in range(n):
        lp[i + 1] = lp[i] + counts[i]
        marked[i] = False
        y[i] = 0.0
        fill[i] = lp[i]
    for k in range(n):
        d[k] = 0.0
        for p in range(ap[k], ap[k + 1]):
            b = ai[p]
            if b == k:
                d[k] = ax[p]
            elif ax[p] != 0.0:
                y[b] = ax[p]
        top = _row_pattern(k, ap, ai, ax, parent, marked, path, pattern)
        for t in range(top - 1, -1, -1):
            c = pattern[t]
            slot = fill[c]
            yc = y[c]
            for q in range(lp[c], slot):
                y[li[q]] -= lx[q] * yc
            li[slot] = k
            lx[slot] = yc * dinv[c]
            d[k] -= yc * lx[slot]
            fill[c] = slot + 1
            y[c] = 0.0
            marked[c] = False
        if d[k] == 0.0 or not np.isfinite(d[k]):
            return False
        dinv[k] = 1.0 / d[k]
    return True


@_jit
def _solve(n, lp, li, lx, dinv, order, b):
    """x with A x = b from the factor of A[order][:, order]."""
    x = np.empty(n)
    for i in range(n):
        x[i] = b[order[i]]
    for i in range(n):
        xi = x[i]
        for q in range(lp[i], lp[i + 1]):
            x[li[q]] -= lx[q] * xi
    for i in range(n):
        x[i] *= dinv[i]
    for i in range(n - 1, -1, -1):
        s = x[i]
        for q in range(lp[i], lp[i + 1]):
            s -= lx[q] * x[li[q]]
        x[i] = s
    out = np.empty(n)
    for i in range(n):
        out[order[i]] = x[i]
    return out


def amd_order(nodes: int, pairs: np.ndarray) -> np.ndarray:
    """A fill-reducing order (new -> old) of the ``nodes`` nodes of the graph with the edges
    ``pairs`` (m, 2): qdldl's AMD, run on a diagonally dominant matrix of that graph (the
    ordering depends on the pattern only)."""
    import qdldl
    lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    degree = np.bincount(lo, minlength=nodes) + np.bincount(hi, minlength=nodes)
    diag = np.arange(nodes)
    rows, cols = np.concatenate([lo, diag]), np.concatenate([hi, diag])
    vals = np.concatenate([np.full(lo.shape[0], -1.0), degree + 1.0])
    pointers, indices, index = distinct_pairs(cols, rows, nodes)    # (duplicate edges summed)
    graph = sp.csc_matrix((np.bincount(index, vals, minlength=indices.shape[0]), indices, pointers),
                          shape=(nodes, nodes))
    return qdldl.Solver(graph, upper=True).factors()[2].astype(np.int64)


class DiscOrdering:
    """The factors' ordering of a layout's unknowns: AMD of its graph of discs (the discs
    that hold unknowns; ``node_graph``), each disc's unknowns together in slot order.

    ``block[i]``: the position of unknown i in the permuted block vector of 4 per disc
    (disc rank * 4 + slot); ``order``: the unknowns in the factor's order (new -> old)."""

    def __init__(self, layout):
        unknown = layout.block_unknowns()
        discs, pairs = layout.node_graph()
        used = np.flatnonzero(np.bincount(unknown // 4, minlength=discs))   # (sorted)
        self.nodes = n = used.shape[0]
        local = np.full(discs, -1, dtype=np.int64)
        local[used] = np.arange(n)
        edges = local[pairs].reshape(-1, 2)
        edges = edges[(edges[:, 0] >= 0) & (edges[:, 1] >= 0)]
        rank = np.empty(n, dtype=np.int64)
        rank[amd_order(n, edges)] = np.arange(n)
        self.node = rank[local[unknown // 4]]          # each unknown's disc, in factor order
        self.slot = unknown % 4
        self.block = self.node * 4 + self.slot
        self.order = np.argsort(self.block, kind="stable")


class _Factor:
    """A factorisation in two phases: ``symbolic(data)`` (its cost, in multiply-adds) and
    ``numeric()`` (False on a zero or non-finite pivot); ``factor`` runs both."""

    def factor(self, data: np.ndarray) -> bool:
        """Factorise the matrix whose data (any shape, flattened) is ``data``; False on a
        zero or non-finite pivot."""
        self.symbolic(data)
        return self.numeric()


class MaskedLDL(_Factor):
    """L D L^T of the nonzero entries of matrices with one upper-triangle layout.

    ``layout``: an ``assembly.BlockPattern`` or ``ScalarPattern``; its upper triangle's
    entries (``upper_entries``, or ``entries`` when the caller has them); ``ordering``: the
    ``DiscOrdering`` of the layout (made here if not given)."""

    def __init__(self, layout, ordering: DiscOrdering | None = None, entries=None):
        rows, cols, take = layout.upper_entries() if entries is None else entries
        self.order = (DiscOrdering(layout) if ordering is None else ordering).order
        self.n = n = self.order.shape[0]
        inverse = np.empty(n, dtype=np.int64)
        inverse[self.order] = np.arange(n)
        r, c = inverse[rows], inverse[cols]
        lo, hi = np.minimum(r, c), np.maximum(r, c)
        sort, self.ap = csc_order(hi, lo, n)      # CSC of the permuted upper triangle
        self.take = take[sort]
        self.ai = lo[sort]
        self.parent, self.counts, self.work, self.pattern, self.path, self.fill = (
            np.empty(n, dtype=np.int64) for _ in range(6))
        self.lp = np.empty(n + 1, dtype=np.int64)
        self.d, self.dinv, self.y = np.empty(n), np.empty(n), np.empty(n)
        self.marked = np.zeros(n, dtype=np.bool_)
        self.li, self.lx = np.empty(0, dtype=np.int64), np.empty(0)
        self.factor_entries = 0           # nnz(L) of the last factorisation

    def symbolic(self, data: np.ndarray) -> float:
        """The elimination tree and column counts of the nonzero entries of the matrix whose
        data (any shape, flattened) is ``data``; returns the multiply-adds of its numeric
        factorisation, sum over columns of count^2 (up to lower-order terms)."""
        self.ax = data.reshape(-1)[self.take]
        entries = _etree(self.n, self.ap, self.ai, self.ax, self.parent, self.counts, self.work)
        if entries < 0:
            raise ValueError("MaskedLDL: an entry below the diagonal in the upper layout")
        if self.li.shape[0] < entries:
            self.li, self.lx = np.empty(entries, dtype=np.int64), np.empty(entries)
        self.factor_entries = entries
        return float(np.dot(self.counts, self.counts))

    def numeric(self) -> bool:
        """The factor of the matrix of the last ``symbolic``; False on a zero or non-finite pivot."""
        return bool(_factor(self.n, self.ap, self.ai, self.ax, self.parent, self.counts, self.lp,
                            self.li, self.lx, self.d, self.dinv, self.y, self.marked, self.pattern,
                            self.path, self.fill))

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with A x = b, A the last matrix factorised."""
        return _solve(self.n, self.lp, self.li, self.lx, self.dinv, self.order,
                      np.ascontiguousarray(b, dtype=float))


# ------------------------------------------------------------------ 4x4 blocks


@_jit
def _block_etree(n, ap, ai, bx, nonzero, parent, counts, work):
    """Elimination tree and column counts (in blocks) of the nonzero 4x4 blocks of the
    upper block triangle (ap, ai; block p's 16 values at bx[p]); marks ``nonzero[p]``.
    Returns (the off-diagonal blocks of L, the nonzero off-diagonal blocks of the matrix
    and the nonzero entries in them)."""
    blocks = 0
    entries = 0
    for j in range(n):
        for p in range(ap[j], ap[j + 1]):
            count = 0
            for a in range(4):
                for b in range(4):
                    if bx[p, a, b] != 0.0:
                        count += 1
            nonzero[p] = ai[p] == j or count > 0
            if ai[p] != j and count > 0:
                blocks += 1
                entries += count
    return _tree(n, ap, ai, nonzero, parent, counts, work), blocks, entries


@_jit
def _ldl4(dk, out):
    """The unpivoted L D L^T of the symmetric 4x4 dk (its lower triangle), packed into out:
    the unit lower factor below the diagonal, the pivots on it. False on a zero or
    non-finite pivot."""
    for j in range(4):
        s = dk[j, j]
        for q in range(j):
            s -= out[j, q] * out[j, q] * out[q, q]
        if s == 0.0 or not np.isfinite(s):
            return False
        out[j, j] = s
        for i in range(j + 1, 4):
            t = dk[i, j]
            for q in range(j):
                t -= out[i, q] * out[j, q] * out[q, q]
            out[i, j] = t / s
        for i in range(j):
            out[i, j] = 0.0
    return True


@_jit
def _solve4(f, z):
    """z = D^-1 z in place for the packed L D L^T ``f`` of a 4x4 block (``_ldl4``)."""
    for i in range(4):
        for q in range(i):
            z[i] -= f[i, q] * z[q]
    for i in range(4):
        z[i] /= f[i, i]
    for i in range(3, -1, -1):
        for q in range(i + 1, 4):
            z[i] -= f[q, i] * z[q]


@_slp_jit      # (1.8 times faster vectorised: 192 against 349 us on the stiff column's matrix)
def _block_factor(n, ap, ai, bx, nonzero, parent, counts, lp, li, lx, pivots, y, marked, pattern,
                  path, fill, dk):
    """Up-looking block L D L^T with 4x4 blocks (QDLDL's algorithm, a block per entry, D
    block diagonal, each pivot block kept as its own L D L^T, ``pivots``): block row k of L
    from the block triangular solve with the rows before it. False on a zero or non-finite
    pivot."""
    lp[0] = 0
    for i in range(n):
        lp[i + 1] = lp[i] + counts[i]
        marked[i] = False
        fill[i] = lp[i]
    for k in range(n):
        for p in range(ap[k], ap[k + 1]):
            b = ai[p]
            if b == k:
                dk[:, :] = bx[p]
            elif nonzero[p]:
                y[b, :, :] = bx[p]
        top = _row_pattern(k, ap, ai, nonzero, parent, marked, path, pattern)
        for t in range(top - 1, -1, -1):
            c = pattern[t]
            slot = fill[c]
            yc = y[c]
            c00, c01, c02, c03 = yc[0, 0], yc[0, 1], yc[0, 2], yc[0, 3]   # Y_c, held in
            c10, c11, c12, c13 = yc[1, 0], yc[1, 1], yc[1, 2], yc[1, 3]   # registers over
            c20, c21, c22, c23 = yc[2, 0], yc[2, 1], yc[2, 2], yc[2, 3]   # the column (Y_r
            c30, c31, c32, c33 = yc[3, 0], yc[3, 1], yc[3, 2], yc[3, 3]   # may alias it)
            for q in range(lp[c], slot):        # Y_r -= L_rc Y_c
                yr, lq = y[li[q]], lx[q]
                for a in range(4):
                    l0, l1, l2, l3 = lq[a, 0], lq[a, 1], lq[a, 2], lq[a, 3]
                    yr[a, 0] -= l0 * c00 + l1 * c10 + l2 * c20 + l3 * c30
                    yr[a, 1] -= l0 * c01 + l1 * c11 + l2 * c21 + l3 * c31
                    yr[a, 2] -= l0 * c02 + l1 * c12 + l2 * c22 + l3 * c32
                    yr[a, 3] -= l0 * c03 + l1 * c13 + l2 * c23 + l3 * c33
            lk, f = lx[slot], pivots[c]         # L_kc = (D_c^-1 Y_c)^T, by solves with D_c's
            f10, f20, f30 = f[1, 0], f[2, 0], f[3, 0]        # factor (as _solve4, unrolled)
            f21, f31, f32 = f[2, 1], f[3, 1], f[3, 2]
            f00, f11, f22, f33 = f[0, 0], f[1, 1], f[2, 2], f[3, 3]
            for a in range(4):
                z0, z1, z2, z3 = yc[0, a], yc[1, a], yc[2, a], yc[3, a]
                z1 -= f10 * z0
                z2 -= f20 * z0
                z2 -= f21 * z1
                z3 -= f30 * z0
                z3 -= f31 * z1
                z3 -= f32 * z2
                z0 /= f00
                z1 /= f11
                z2 /= f22
                z3 /= f33
                z2 -= f32 * z3
                z1 -= f21 * z2
                z1 -= f31 * z3
                z0 -= f10 * z1
                z0 -= f20 * z2
                z0 -= f30 * z3
                lk[a, 0], lk[a, 1], lk[a, 2], lk[a, 3] = z0, z1, z2, z3
            for a in range(4):                  # D_k -= L_kc Y_c
                l0, l1, l2, l3 = lk[a, 0], lk[a, 1], lk[a, 2], lk[a, 3]
                dk[a, 0] -= l0 * c00 + l1 * c10 + l2 * c20 + l3 * c30
                dk[a, 1] -= l0 * c01 + l1 * c11 + l2 * c21 + l3 * c31
                dk[a, 2] -= l0 * c02 + l1 * c12 + l2 * c22 + l3 * c32
                dk[a, 3] -= l0 * c03 + l1 * c13 + l2 * c23 + l3 * c33
            li[slot] = k
            fill[c] = slot + 1
            for a in range(4):
                for b in range(4):
                    yc[a, b] = 0.0
            marked[c] = False
        if not _ldl4(dk, pivots[k]):
            return False
    return True


@_jit
def _block_solve(n, lp, li, lx, pivots, block, b):
    """x with A x = b, A's factor in blocks; ``block[i]``: the position of unknown i in the
    permuted, padded block vector (node * 4 + slot)."""
    x = np.zeros((n, 4))
    for i in range(b.shape[0]):
        x[block[i] // 4, block[i] % 4] = b[i]
    for i in range(n):
        x0, x1, x2, x3 = x[i, 0], x[i, 1], x[i, 2], x[i, 3]
        for q in range(lp[i], lp[i + 1]):
            r = li[q]
            for a in range(4):
                x[r, a] -= lx[q, a, 0] * x0 + lx[q, a, 1] * x1 + lx[q, a, 2] * x2 + lx[q, a, 3] * x3
    for i in range(n):
        _solve4(pivots[i], x[i])
    for i in range(n - 1, -1, -1):
        for q in range(lp[i], lp[i + 1]):
            r = li[q]
            for a in range(4):
                s = 0.0
                for e in range(4):
                    s += lx[q, e, a] * x[r, e]
                x[i, a] -= s
    out = np.empty(b.shape[0])
    for i in range(b.shape[0]):
        out[i] = x[block[i] // 4, block[i] % 4]
    return out


@_jit
def _block_entries(rows, cols, take, node, slot):
    """The block (lo, hi), lo <= hi, and the entry (a, b) in it of every upper-triangle entry
    (rows, cols; at ``take`` in the matrix data) in the factor's blocks (``node``, ``slot``
    of each unknown), and then, for the entries of a diagonal block off its diagonal, their
    mirror images (a diagonal block is kept whole): (lo, hi, a, b, take of each)."""
    m = rows.shape[0]
    mirrors = 0
    for e in range(m):
        if node[rows[e]] == node[cols[e]] and slot[rows[e]] != slot[cols[e]]:
            mirrors += 1
    lo, hi = np.empty(m + mirrors, dtype=np.int64), np.empty(m + mirrors, dtype=np.int64)
    a, b = np.empty(m + mirrors, dtype=np.int64), np.empty(m + mirrors, dtype=np.int64)
    src = np.empty(m + mirrors, dtype=np.int64)
    k = m
    for e in range(m):
        pr, pc, sr, sc = node[rows[e]], node[cols[e]], slot[rows[e]], slot[cols[e]]
        lo[e], hi[e], src[e] = min(pr, pc), max(pr, pc), take[e]
        a[e], b[e] = (sr, sc) if pr <= pc else (sc, sr)
        if pr == pc and sr != sc:
            lo[k], hi[k], a[k], b[k], src[k] = lo[e], hi[e], b[e], a[e], take[e]
            k += 1
    return lo, hi, a, b, src


@_jit
def _gather_blocks(bx, data, src, dest, pad):
    """The factor's block values from the matrix data: bx.flat[dest] = data[src], and 1 on
    the diagonal of the padding unknowns (``pad``)."""
    flat = bx.reshape(-1)
    flat[:] = 0.0
    for e in range(src.shape[0]):
        flat[dest[e]] = data[src[e]]
    for e in range(pad.shape[0]):
        flat[pad[e]] = 1.0


class BlockLDL(_Factor):
    """L D L^T in 4x4 blocks (a disc's unknowns) of the nonzero blocks of matrices with one
    upper-triangle layout. A disc with fewer than 4 free unknowns (``ScalarPattern``) is
    padded with unit diagonal entries, decoupled from the rest (their solution is 0).

    ``layout``: an ``assembly.BlockPattern`` or ``ScalarPattern``: its upper triangle's
    entries (``upper_entries``, or ``entries`` when the caller has them); ``ordering``: its
    ``DiscOrdering`` (made here if not given)."""

    def __init__(self, layout, ordering: DiscOrdering | None = None, entries=None):
        rows, cols, take = layout.upper_entries() if entries is None else entries
        ordering = DiscOrdering(layout) if ordering is None else ordering
        self.n = n = ordering.nodes
        self.block, self.order = ordering.block, ordering.order
        lo, hi, a, b, self.src = _block_entries(rows, cols, take, ordering.node, ordering.slot)
        self.ap, self.ai, index = distinct_pairs(hi, lo, n)     # the blocks in CSC order
        self.dest = (index * 16 + a * 4 + b).astype(np.int64)
        diag = self.ap[1:] - 1          # the diagonal block ends its column (lo <= hi)
        present = np.zeros((n, 4), dtype=bool)
        present[self.block // 4, self.block % 4] = True
        node, slot = np.nonzero(~present)
        self.pad = (diag[node] * 16 + slot * 5).astype(np.int64)
        self.bx = np.zeros((self.ai.shape[0], 4, 4))
        self.nonzero = np.zeros(self.ai.shape[0], dtype=np.bool_)
        self.parent, self.counts, self.work, self.pattern, self.path, self.fill = (
            np.empty(n, dtype=np.int64) for _ in range(6))
        self.lp = np.empty(n + 1, dtype=np.int64)
        self.pivots, self.y = np.zeros((n, 4, 4)), np.zeros((n, 4, 4))
        self.marked = np.zeros(n, dtype=np.bool_)
        self.dk = np.zeros((4, 4))       # the pivot block being formed
        self.li, self.lx = np.empty(0, dtype=np.int64), np.empty((0, 4, 4))
        self.factor_entries = 0         # entries of L (blocks x 16, diagonal blocks' lower 6)

    def symbolic(self, data: np.ndarray) -> float:
        """The block values, elimination tree and column counts of the nonzero blocks of the
        matrix whose data (any shape, flattened) is ``data``; returns the multiply-adds of its
        numeric factorisation, 64 (a 4x4 block product) x sum over columns of count^2."""
        _gather_blocks(self.bx, data.reshape(-1), self.src, self.dest, self.pad)
        blocks, coupled, entries = _block_etree(self.n, self.ap, self.ai, self.bx, self.nonzero,
                                                self.parent, self.counts, self.work)
        #: the share of nonzero entries in the nonzero off-diagonal blocks (1 without any)
        self.density = entries / (16.0 * coupled) if coupled else 1.0
        if self.li.shape[0] < blocks:
            self.li, self.lx = np.empty(blocks, dtype=np.int64), np.empty((blocks, 4, 4))
        self.factor_entries = 16 * blocks + 6 * self.n
        return 64.0 * float(np.dot(self.counts, self.counts))

    def numeric(self) -> bool:
        """The factor of the matrix of the last ``symbolic``; False on a zero or non-finite pivot."""
        return bool(_block_factor(self.n, self.ap, self.ai, self.bx, self.nonzero, self.parent,
                                  self.counts, self.lp, self.li, self.lx, self.pivots, self.y,
                                  self.marked, self.pattern, self.path, self.fill, self.dk))

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with A x = b, A the last matrix factorised."""
        return _block_solve(self.n, self.lp, self.li, self.lx, self.pivots, self.block,
                            np.ascontiguousarray(b, dtype=float))


#: how many times cheaper a multiply-add of the block factor is than one of the scalar factor,
#: as the symbolic analyses count them (both factors of the same matrices, one thread):
#: 0.137 ns against 0.490 on the stiff column mid-collapse (3.6 times), 0.435 against 1.175
#: on the stiff rockfall's impact (2.7 times; smaller factors, where the per-block work
#: weighs more); 2.8 and 2.2 times before the block loop held Y_c in registers. Kept at 2:
#: on the matrices where the two are closest (the settling bed's, the scalars with a third
#: of the block multiply-adds) the scalars it picks are at most 7 % slower, and no run
#: changes its factor.
BLOCK_SPEEDUP = 2.0
#: the share of nonzero entries in the nonzero off-diagonal blocks above which the block
#: factor is taken without the scalar analysis: the scalar factor then has about the fill of
#: the block one, at BLOCK_SPEEDUP times the cost (measured: 0.64 to 0.86 on the stiff
#: scenes' contact blocks; 0.06 and 0.31 on the settling bed, whose contacts each couple
#: one pair of unknowns)
DENSE_BLOCKS = 0.5


class NonzeroLDL:
    """L D L^T of the nonzero entries, in scalars (``MaskedLDL``) or in 4x4 blocks
    (``BlockLDL``), in one ordering; each factorisation takes the one its symbolic analysis
    says is cheaper (a function of the matrix alone, so a resumed run chooses the same):
    the blocks when their nonzero off-diagonal blocks are mostly full (``DENSE_BLOCKS``),
    else the one with fewer weighted multiply-adds. Contact blocks couple all four unknowns
    of both discs and favour the blocks; a lattice whose contacts each couple one pair of
    unknowns (the settling bed) favours the scalars."""

    def __init__(self, layout):
        ordering, entries = DiscOrdering(layout), layout.upper_entries()
        self.blocks = BlockLDL(layout, ordering, entries)
        self.scalars = MaskedLDL(layout, ordering, entries)
        self.last = self.blocks          # the factor of the last matrix
        self.factor_entries = 0

    def factor(self, data: np.ndarray) -> bool:
        """Factorise the matrix whose data is ``data``; False on a zero or non-finite pivot."""
        block_cost = self.blocks.symbolic(data) / BLOCK_SPEEDUP
        self.last = self.blocks
        if self.blocks.density < DENSE_BLOCKS and self.scalars.symbolic(data) < block_cost:
            self.last = self.scalars
        self.factor_entries = self.last.factor_entries
        return self.last.numeric()

    def solve(self, b: np.ndarray) -> np.ndarray:
        return self.last.solve(b)
