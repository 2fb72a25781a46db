"""The kernels of numpy_kernels compiled with numba: one pass over the contacts, the
rows E and G formed in registers from the compact geometry (normal, arms), no
temporaries (see ddaframe/kernels/__init__.py). Import fails without numba.

For contact c with n = (cs, sn) and arms a = [r_i, r_j, l_i, l_j] / l:
    E = ( cs,  sn,  0,  a0, -cs, -sn,  0,  a1)
    G = (-sn,  cs,  a2, 0,   sn, -cs,  a3, 0 )
"""
from __future__ import annotations

import numba
import numpy as np

NAME = "numba"
_jit = numba.njit(cache=True, fastmath=False, nogil=True, error_model="numpy")   # x / 0 -> inf, as numpy


@_jit
def _rows(normal, arms, c):
    cs, sn = normal[c, 0], normal[c, 1]
    a0, a1, a2, a3 = arms[c, 0], arms[c, 1], arms[c, 2], arms[c, 3]
    e = (cs, sn, 0.0, a0, -cs, -sn, 0.0, a1)
    g = (-sn, cs, a2, 0.0, sn, -cs, a3, 0.0)
    return e, g


@_jit
def _project(dofs, e, g, x, c):
    """(E . x_c, G . x_c) of contact c."""
    zn = 0.0
    zs = 0.0
    for k in range(8):
        xk = x[dofs[c, k]]
        zn += e[k] * xk
        zs += g[k] * xk
    return zn, zs


@_jit
def _is_open(C, c):
    return C[c, 0, 0] == 0.0 and C[c, 0, 1] == 0.0 and C[c, 1, 0] == 0.0 and C[c, 1, 1] == 0.0


@_jit
def _pair_frame(position, radius, strain, length, i, j, dist, dn0, normal, arms):
    for c in range(i.shape[0]):
        a, b = i[c], j[c]
        vx = position[b, 0] - position[a, 0]
        vy = position[b, 1] - position[a, 1]
        L = np.sqrt(vx * vx + vy * vy)
        ri = radius[a] * (1.0 + strain[a])
        rj = radius[b] * (1.0 + strain[b])
        d0 = ri + rj - L
        dist[c], dn0[c] = L, d0
        normal[c, 0], normal[c, 1] = vx / L, vy / L
        arms[c, 0], arms[c, 1] = radius[a] / length, radius[b] / length
        arms[c, 2], arms[c, 3] = (ri - 0.5 * d0) / length, (rj - 0.5 * d0) / length


def pair_frame(position, radius, strain, length: float, i, j):
    m = i.shape[0]
    dist, dn0, normal, arms = np.empty(m), np.empty(m), np.empty((m, 2)), np.empty((m, 4))
    _pair_frame(position, radius, strain, length, i, j, dist, dn0, normal, arms)
    return dist, dn0, normal, arms


# The two per-step scans of the Verlet list in one pass each, with numpy's arithmetic
# (hypot, x*x + y*y then sqrt; no FMA without fastmath), so the same numbers: about 1 us
# each against 6-9 us of array passes at 400 discs.
@_jit
def max_speed(rate, radius, length):
    best = 0.0
    for k in range(rate.shape[0]):
        s = np.hypot(rate[k, 0], rate[k, 1]) + abs(rate[k, 3]) * (radius[k] / length)
        if s > best or s != s:          # NaN propagates, as in numpy's max
            best = s
            if s != s:
                break
    return best


@_jit
def largest_two_moves(position, position0, radius, radius0):
    first = -np.inf                     # the largest and the second largest so far
    second = -np.inf
    for k in range(position.shape[0]):
        dx = position[k, 0] - position0[k, 0]
        dy = position[k, 1] - position0[k, 1]
        m = np.sqrt(dx * dx + dy * dy) + abs(radius[k] - radius0[k])
        if m != m:                      # NaN: numpy's partition puts it last
            return m
        if m > first:
            second = first
            first = m
        elif m > second:
            second = m
    return second + first


@_jit
def _spring_blocks(offset, length, kf, w0, k, f):
    for e in range(offset.shape[0]):
        dx, dy = offset[e, 0] / length, offset[e, 1] / length
        t0 = (1.0, 0.0, -dy, dx)        # the rows of T (eq. 1)
        t1 = (0.0, 1.0, dx, dy)
        for a in range(4):
            # the sums over T's two rows have one addition each: numpy's einsum gives the
            # same numbers (up to the sign of an exact zero)
            for b in range(4):
                k[e, a, b] = kf[e] * (t0[a] * t0[b] + t1[a] * t1[b])
            f[e, a] = -kf[e] * (t0[a] * w0[e, 0] + t1[a] * w0[e, 1])


def spring_blocks(offset, length: float, kf, w0):
    # T, T^T T and T^T w0 in one pass: ~2 us against ~12 us of array passes for the ~60
    # springs of a small scene
    m = offset.shape[0]
    k, f = np.empty((m, 4, 4)), np.empty((m, 4))
    _spring_blocks(np.ascontiguousarray(offset), float(length), np.ascontiguousarray(kf, dtype=np.float64),
                   np.ascontiguousarray(w0), k, f)
    return k, f


@_jit
def _gather_pairs(dofs, x, out):
    for c in range(dofs.shape[0]):
        for k in range(8):
            out[c, k] = x[dofs[c, k]]


def gather_pairs(topology, x: np.ndarray) -> np.ndarray:
    out = np.empty((topology.count, 8))
    _gather_pairs(topology.dofs, x, out)
    return out


@_jit
def _scatter_pairs(dofs, local, y):
    for c in range(dofs.shape[0]):
        for k in range(8):
            y[dofs[c, k]] += local[c, k]


def scatter_pairs(topology, local: np.ndarray) -> np.ndarray:
    y = np.zeros(4 * topology.n)
    _scatter_pairs(topology.dofs, local, y)
    return y


@_jit
def _scatter_local(dofs, local, y):
    for e in range(dofs.shape[0]):
        for k in range(dofs.shape[1]):
            y[dofs[e, k]] += local[e, k]


def scatter_local(dofs: np.ndarray, local: np.ndarray, out: np.ndarray) -> None:
    # the same additions in the same order as np.add.at (bitwise equal), without its
    # per-call overhead: 1 us against 5-10 us for the ~100 springs of a small scene
    _scatter_local(dofs, local, out)


@_jit
def _local_product(dofs, k, x, y):
    for e in range(dofs.shape[0]):
        p = dofs.shape[1]
        for a in range(p):
            acc = 0.0
            for b in range(p):
                acc += k[e, a, b] * x[dofs[e, b]]
            y[dofs[e, a]] += acc


def local_product(dofs: np.ndarray, k: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
    # one pass for gather, product and scatter: about 2 us against 25 us for the einsum
    # and scatter of the ~100 fixed springs of a small scene, called by every cg iteration
    _local_product(dofs, k, x, out)


@_jit
def _frame_loads(dofs, normal, arms, f, y):
    for c in range(dofs.shape[0]):
        fn, fs = f[c, 0], f[c, 1]
        if fn == 0.0 and fs == 0.0:
            continue
        e, g = _rows(normal, arms, c)
        for k in range(8):
            y[dofs[c, k]] += e[k] * fn + g[k] * fs


def frame_loads(topology, geom, f: np.ndarray, out: np.ndarray) -> None:
    _frame_loads(topology.dofs, geom.normal, geom.arms, f, out)


@_jit
def _frame_displacements(dofs, normal, arms, x, z):
    for c in range(dofs.shape[0]):
        e, g = _rows(normal, arms, c)
        z[c, 0], z[c, 1] = _project(dofs, e, g, x, c)


def frame_displacements(topology, geom, x: np.ndarray) -> np.ndarray:
    z = np.empty((topology.count, 2))
    _frame_displacements(topology.dofs, geom.normal, geom.arms, x.reshape(-1), z)
    return z


@_jit
def _frame_product(dofs, normal, arms, C, x, y):
    for c in range(dofs.shape[0]):
        if _is_open(C, c):
            continue                       # an open contact: nothing to add
        e, g = _rows(normal, arms, c)
        zn, zs = _project(dofs, e, g, x, c)
        wn = C[c, 0, 0] * zn + C[c, 0, 1] * zs
        ws = C[c, 1, 0] * zn + C[c, 1, 1] * zs
        for k in range(8):
            y[dofs[c, k]] += e[k] * wn + g[k] * ws


def frame_product(topology, geom, C, x: np.ndarray, out: np.ndarray) -> None:
    _frame_product(topology.dofs, geom.normal, geom.arms, C, x, out)


@_jit
def _frame_diagonal(dofs, normal, arms, C, y):
    for c in range(dofs.shape[0]):
        if _is_open(C, c):
            continue
        e, g = _rows(normal, arms, c)
        cnn, cx, css = C[c, 0, 0], C[c, 0, 1] + C[c, 1, 0], C[c, 1, 1]
        for k in range(8):
            y[dofs[c, k]] += cnn * e[k] * e[k] + cx * e[k] * g[k] + css * g[k] * g[k]


def frame_diagonal(topology, geom, C, out: np.ndarray) -> None:
    _frame_diagonal(topology.dofs, geom.normal, geom.arms, C, out)


@_jit
def _frame_abs_row_sums(dofs, normal, arms, C, y):
    for c in range(dofs.shape[0]):
        if _is_open(C, c):
            continue
        e, g = _rows(normal, arms, c)
        sn = 0.0
        ss = 0.0
        for k in range(8):
            sn += abs(e[k])
            ss += abs(g[k])
        wn = abs(C[c, 0, 0]) * sn + abs(C[c, 0, 1]) * ss
        ws = abs(C[c, 1, 0]) * sn + abs(C[c, 1, 1]) * ss
        for k in range(8):
            y[dofs[c, k]] += abs(e[k]) * wn + abs(g[k]) * ws


def frame_abs_row_sums(topology, geom, C, out: np.ndarray) -> None:
    _frame_abs_row_sums(topology.dofs, geom.normal, geom.arms, C, out)


@_jit
def _cg_update(x, r, p, q, inv_diag, alpha):
    rr = 0.0
    rz = 0.0
    for k in range(x.shape[0]):
        x[k] += alpha * p[k]
        rk = r[k] - alpha * q[k]
        r[k] = rk
        rr += rk * rk
        rz += rk * inv_diag[k] * rk
    return rr, rz


def cg_update(x, r, p, q, inv_diag, alpha: float) -> tuple[float, float]:
    return _cg_update(x, r, p, q, inv_diag, alpha)


@_jit
def _cg_direction(p, r, inv_diag, beta):
    for k in range(p.shape[0]):
        p[k] = inv_diag[k] * r[k] + beta * p[k]


def cg_direction(p, r, inv_diag, beta: float) -> None:
    _cg_direction(p, r, inv_diag, beta)
