"""Reference kernels in plain numpy (see ddaframe/kernels/__init__.py).

Shapes: n discs, m contacts; ``dofs`` (m, 8) the global unknowns of each pair, ``U``
(m, 2, 8) the contact frame rows E and G, ``C`` (m, 2, 2) the contact-frame stiffness,
``diag`` (n, 4, 4) the single-disc blocks, vectors flat (4n,).
"""
from __future__ import annotations

import numpy as np

NAME = "numpy"


def block_diagonal_product(diag: np.ndarray, x: np.ndarray) -> np.ndarray:
    """(4n,) blocks diag times x."""
    return np.einsum("nij,nj->ni", diag, x.reshape(-1, 4)).reshape(-1)


def frame_product(dofs, scatter, U, C, x: np.ndarray) -> np.ndarray:
    """(4n,) sum over contacts of U^T C U x_local, scattered to the discs."""
    xl = x[dofs]                                   # (m, 8)
    z = np.einsum("mai,mi->ma", U, xl)             # (dn, ds) of x
    w = np.einsum("mab,mb->ma", C, z)
    return scatter @ np.einsum("mai,ma->mi", U, w).reshape(-1)


def frame_diagonal(dofs, scatter, U, C) -> np.ndarray:
    """(4n,) diagonal of sum U^T C U: C_nn E^2 + (C_ns + C_sn) E G + C_ss G^2 per unknown."""
    e, g = U[:, 0], U[:, 1]
    local = (C[:, 0, 0, None] * e * e + (C[:, 0, 1] + C[:, 1, 0])[:, None] * e * g
             + C[:, 1, 1, None] * g * g)
    return scatter @ local.reshape(-1)


def frame_abs_row_sums(dofs, scatter, U, C) -> np.ndarray:
    """(4n,) row sums of sum |U^T| |C| |U| (a bound of the row sums of |U^T C U|)."""
    a = np.abs(U)
    s = a.sum(axis=2)                              # (m, 2)
    w = np.einsum("mab,mb->ma", np.abs(C), s)
    return scatter @ np.einsum("mai,ma->mi", a, w).reshape(-1)
