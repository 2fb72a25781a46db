"""The kernels of numpy_kernels compiled with numba: one pass over the contacts, no
temporaries (see ddaframe/kernels/__init__.py). Import fails without numba."""
from __future__ import annotations

import numba
import numpy as np

NAME = "numba"
_jit = numba.njit(cache=True, fastmath=False, nogil=True)


@_jit
def _block_diagonal_product(diag, x, y):
    n = diag.shape[0]
    for d in range(n):
        for a in range(4):
            acc = 0.0
            for b in range(4):
                acc += diag[d, a, b] * x[4 * d + b]
            y[4 * d + a] = acc


def block_diagonal_product(diag: np.ndarray, x: np.ndarray) -> np.ndarray:
    y = np.empty(4 * diag.shape[0])
    _block_diagonal_product(diag, x, y)
    return y


@_jit
def _frame_product(dofs, U, C, x, y):
    m = dofs.shape[0]
    for c in range(m):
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


def frame_product(dofs, scatter, U, C, x: np.ndarray) -> np.ndarray:
    y = np.zeros(scatter.shape[0])
    _frame_product(dofs, U, C, x, y)
    return y


@_jit
def _frame_diagonal(dofs, U, C, y):
    m = dofs.shape[0]
    for c in range(m):
        cnn, cx, css = C[c, 0, 0], C[c, 0, 1] + C[c, 1, 0], C[c, 1, 1]
        for k in range(8):
            e = U[c, 0, k]
            g = U[c, 1, k]
            y[dofs[c, k]] += cnn * e * e + cx * e * g + css * g * g


def frame_diagonal(dofs, scatter, U, C) -> np.ndarray:
    y = np.zeros(scatter.shape[0])
    _frame_diagonal(dofs, U, C, y)
    return y


@_jit
def _frame_abs_row_sums(dofs, U, C, y):
    m = dofs.shape[0]
    for c in range(m):
        sn = 0.0
        ss = 0.0
        for k in range(8):
            sn += abs(U[c, 0, k])
            ss += abs(U[c, 1, k])
        wn = abs(C[c, 0, 0]) * sn + abs(C[c, 0, 1]) * ss
        ws = abs(C[c, 1, 0]) * sn + abs(C[c, 1, 1]) * ss
        for k in range(8):
            y[dofs[c, k]] += abs(U[c, 0, k]) * wn + abs(U[c, 1, k]) * ws


def frame_abs_row_sums(dofs, scatter, U, C) -> np.ndarray:
    y = np.zeros(scatter.shape[0])
    _frame_abs_row_sums(dofs, U, C, y)
    return y
