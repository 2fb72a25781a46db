"""The kernels of numpy_kernels compiled with numba: one pass over the contacts, no
temporaries (see ddaframe/kernels/__init__.py). Import fails without numba."""
from __future__ import annotations

import numba
import numpy as np

NAME = "numba"
_jit = numba.njit(cache=True, fastmath=False, nogil=True)


@_jit
def _pair_frame(position, radius, strain, length, i, j, dist, dn0, u):
    for c in range(i.shape[0]):
        a, b = i[c], j[c]
        vx = position[b, 0] - position[a, 0]
        vy = position[b, 1] - position[a, 1]
        L = np.sqrt(vx * vx + vy * vy)
        cs, sn = vx / L, vy / L
        ri = radius[a] * (1.0 + strain[a])
        rj = radius[b] * (1.0 + strain[b])
        d0 = ri + rj - L
        li = ri - 0.5 * d0
        lj = rj - 0.5 * d0
        dist[c], dn0[c] = L, d0
        u[c, 0, 0], u[c, 0, 1], u[c, 0, 3] = cs, sn, radius[a] / length
        u[c, 0, 4], u[c, 0, 5], u[c, 0, 7] = -cs, -sn, radius[b] / length
        u[c, 1, 0], u[c, 1, 1], u[c, 1, 2] = -sn, cs, li / length
        u[c, 1, 4], u[c, 1, 5], u[c, 1, 6] = sn, -cs, lj / length


def pair_frame(position, radius, strain, length: float, i, j):
    m = i.shape[0]
    dist, dn0, u = np.empty(m), np.empty(m), np.zeros((m, 2, 8))
    _pair_frame(position, radius, strain, length, i, j, dist, dn0, u)
    return dist, dn0, u


@_jit
def _scatter_pairs(dofs, local, y):
    for c in range(dofs.shape[0]):
        for k in range(8):
            y[dofs[c, k]] += local[c, k]


def scatter_pairs(topology, local) -> np.ndarray:
    y = np.zeros(4 * topology.n)
    _scatter_pairs(topology.dofs, local, y)
    return y


@_jit
def _frame_loads(dofs, U, f, y):
    for c in range(dofs.shape[0]):
        fn, fs = f[c, 0], f[c, 1]
        if fn == 0.0 and fs == 0.0:
            continue
        for k in range(8):
            y[dofs[c, k]] += U[c, 0, k] * fn + U[c, 1, k] * fs


def frame_loads(topology, U, f, out: np.ndarray) -> None:
    _frame_loads(topology.dofs, U, f, out)


@_jit
def _frame_displacements(dofs, U, x, z):
    for c in range(dofs.shape[0]):
        zn = 0.0
        zs = 0.0
        for k in range(8):
            xk = x[dofs[c, k]]
            zn += U[c, 0, k] * xk
            zs += U[c, 1, k] * xk
        z[c, 0] = zn
        z[c, 1] = zs


def frame_displacements(topology, U, x: np.ndarray) -> np.ndarray:
    z = np.empty((topology.count, 2))
    _frame_displacements(topology.dofs, U, x.reshape(-1), z)
    return z


@_jit
def _frame_product(dofs, U, C, x, y):
    m = dofs.shape[0]
    for c in range(m):
        if C[c, 0, 0] == 0.0 and C[c, 0, 1] == 0.0 and C[c, 1, 0] == 0.0 and C[c, 1, 1] == 0.0:
            continue                       # an open contact: nothing to add
        zn = 0.0
        zs = 0.0
        for k in range(8):
            xk = x[dofs[c, k]]
            zn += U[c, 0, k] * xk
            zs += U[c, 1, k] * xk
        wn = C[c, 0, 0] * zn + C[c, 0, 1] * zs
        ws = C[c, 1, 0] * zn + C[c, 1, 1] * zs
        for k in range(8):
            y[dofs[c, k]] += U[c, 0, k] * wn + U[c, 1, k] * ws


def frame_product(topology, U, C, x, out: np.ndarray) -> None:
    _frame_product(topology.dofs, U, C, x, out)


@_jit
def _frame_diagonal(dofs, U, C, y):
    m = dofs.shape[0]
    for c in range(m):
        cnn, cx, css = C[c, 0, 0], C[c, 0, 1] + C[c, 1, 0], C[c, 1, 1]
        if cnn == 0.0 and cx == 0.0 and css == 0.0:
            continue
        for k in range(8):
            e = U[c, 0, k]
            g = U[c, 1, k]
            y[dofs[c, k]] += cnn * e * e + cx * e * g + css * g * g


def frame_diagonal(topology, U, C, out: np.ndarray) -> None:
    _frame_diagonal(topology.dofs, U, C, out)


@_jit
def _frame_abs_row_sums(dofs, U, C, y):
    m = dofs.shape[0]
    for c in range(m):
        if C[c, 0, 0] == 0.0 and C[c, 0, 1] == 0.0 and C[c, 1, 0] == 0.0 and C[c, 1, 1] == 0.0:
            continue
        sn = 0.0
        ss = 0.0
        for k in range(8):
            sn += abs(U[c, 0, k])
            ss += abs(U[c, 1, k])
        wn = abs(C[c, 0, 0]) * sn + abs(C[c, 0, 1]) * ss
        ws = abs(C[c, 1, 0]) * sn + abs(C[c, 1, 1]) * ss
        for k in range(8):
            y[dofs[c, k]] += abs(U[c, 0, k]) * wn + abs(U[c, 1, k]) * ws


def frame_abs_row_sums(topology, U, C, out: np.ndarray) -> None:
    _frame_abs_row_sums(topology.dofs, U, C, out)
