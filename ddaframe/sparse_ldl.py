"""Sparse L D L^T of the nonzero entries of a kept symmetric layout (the direct solver's).

The step matrix's layout holds every candidate pair's blocks (``assembly.BlockPattern``),
so that it is kept while the Verlet list is; the blocks of the open contacts are zero.
A factorisation of the whole layout (``qdldl.Solver.update``) pays for them: on the
400-disc settling bed, whose side and diagonal neighbours are candidates but carry
nothing, L has 28,869 entries where the nonzero entries need 2,150. This factorisation
skips the zero entries: its elimination tree and column counts are those of the matrix's
nonzero entries, computed at every factorisation (O(nnz(L)), a fraction of the numeric
work), in an ordering kept with the layout.

* Ordering: AMD (qdldl's, from its factors' permutation) of the layout's graph of nodes
  (discs: the four unknowns of a disc are one node), the unknowns of a node kept together
  in their order. Of the whole layout, so that the fill of any active set is at most that
  of today's ``qdldl`` factorisation of the layout in the same ordering.
* Numeric: the up-looking algorithm of QDLDL (Stellato, Banjac, Goulart et al., the OSQP
  project; the same arithmetic, compiled with numba) on the nonzero entries.

The factor of a symmetric positive definite matrix needs no pivoting (backward stable); a
zero or non-finite pivot returns failure and the caller solves with a pivoted LU, as it
does when the backward error is too large (an indefinite matrix). Needs numba and qdldl
(the ``fast`` extra).
"""
from __future__ import annotations

import numba
import numpy as np
import scipy.sparse as sp

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@_jit
def _etree(n, ap, ai, ax, parent, counts, work):
    """Elimination tree (parent, -1 at a root) and column counts of L of the nonzero
    entries of the upper triangle (ap, ai, ax) in CSC order; nnz(L), or -1 when an entry
    lies below the diagonal."""
    total = 0
    for i in range(n):
        parent[i] = -1
        counts[i] = 0
        work[i] = -1
    for j in range(n):
        work[j] = j
        for p in range(ap[j], ap[j + 1]):
            i = ai[p]
            if i > j:
                return -1
            if ax[p] == 0.0:
                continue
            while work[i] != j:
                if parent[i] == -1:
                    parent[i] = j
                counts[i] += 1
                total += 1
                work[i] = j
                i = parent[i]
    return total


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
        top = 0
        for p in range(ap[k], ap[k + 1]):
            b = ai[p]
            if b == k:
                d[k] = ax[p]
                continue
            if ax[p] == 0.0:
                continue
            y[b] = ax[p]
            if marked[b]:
                continue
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


def node_ordering(nodes: int, pairs: np.ndarray, node: np.ndarray) -> np.ndarray:
    """A fill-reducing order (new -> old) of unknowns: AMD of the graph of ``nodes`` nodes
    with the edges ``pairs`` (m, 2), each node's unknowns (``node[i]``: the node of
    unknown i, e.g. its disc) together in increasing order. AMD is qdldl's, run on a
    diagonally dominant matrix of that graph (the ordering depends on the pattern only)."""
    import qdldl
    lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    degree = np.bincount(lo, minlength=nodes) + np.bincount(hi, minlength=nodes)
    diag = np.arange(nodes)
    rows, cols = np.concatenate([lo, diag]), np.concatenate([hi, diag])
    vals = np.concatenate([np.full(lo.shape[0], -1.0), degree + 1.0])
    graph = sp.csc_matrix((vals, (rows, cols)), shape=(nodes, nodes))
    perm = qdldl.Solver(graph, upper=True).factors()[2]
    rank = np.empty(nodes, dtype=np.int64)
    rank[perm] = np.arange(nodes)
    return np.lexsort((np.arange(node.shape[0]), rank[node])).astype(np.int64)


class MaskedLDL:
    """L D L^T of the nonzero entries of matrices with one upper-triangle layout.

    ``layout``: an ``assembly.BlockPattern`` or ``ScalarPattern``; its upper triangle's
    entries (``upper_entries``), its graph of discs (``node_graph``) and the disc of each
    unknown (``unknown_nodes``) for the ordering."""

    def __init__(self, layout):
        rows, cols, take = layout.upper_entries()
        node = layout.unknown_nodes()
        self.n = n = node.shape[0]
        self.order = node_ordering(*layout.node_graph(), node)
        inverse = np.empty(n, dtype=np.int64)
        inverse[self.order] = np.arange(n)
        r, c = inverse[rows], inverse[cols]
        lo, hi = np.minimum(r, c), np.maximum(r, c)
        sort = np.argsort(hi * n + lo)        # CSC of the permuted upper triangle
        self.take = take[sort]
        self.ai = lo[sort]
        self.ap = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(np.bincount(hi, minlength=n), out=self.ap[1:])
        self.parent, self.counts, self.work, self.pattern, self.path, self.fill = (
            np.empty(n, dtype=np.int64) for _ in range(6))
        self.lp = np.empty(n + 1, dtype=np.int64)
        self.d, self.dinv, self.y = np.empty(n), np.empty(n), np.empty(n)
        self.marked = np.zeros(n, dtype=np.bool_)
        self.li, self.lx = np.empty(0, dtype=np.int64), np.empty(0)
        self.factor_entries = 0           # nnz(L) of the last factorisation

    def factor(self, data: np.ndarray) -> bool:
        """Factorise the matrix whose data (any shape, flattened) is ``data``; False on a
        zero or non-finite pivot."""
        ax = data.reshape(-1)[self.take]
        entries = _etree(self.n, self.ap, self.ai, ax, self.parent, self.counts, self.work)
        if entries < 0:
            raise ValueError("MaskedLDL: an entry below the diagonal in the upper layout")
        if self.li.shape[0] < entries:
            self.li, self.lx = np.empty(entries, dtype=np.int64), np.empty(entries)
        self.factor_entries = entries
        return bool(_factor(self.n, self.ap, self.ai, ax, self.parent, self.counts, self.lp, self.li,
                            self.lx, self.d, self.dinv, self.y, self.marked, self.pattern, self.path,
                            self.fill))

    def solve(self, b: np.ndarray) -> np.ndarray:
        """x with A x = b, A the last matrix factorised."""
        return _solve(self.n, self.lp, self.li, self.lx, self.dinv, self.order,
                      np.ascontiguousarray(b, dtype=float))
