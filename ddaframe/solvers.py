"""Linear solvers for the assembled step system K D = F."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .errors import NumericalError, SceneError


@dataclass
class SolveInfo:
    iterations: int
    residual: float         # relative residual ||K D - F|| / ||F|| (2-norms)
    backward_error: float   # normwise backward error ||r|| / (||K|| ||D|| + ||F||) (inf-norms)


def _residual(a, x, b) -> tuple[float, float]:
    """(relative residual, normwise backward error) of a solution x of a x = b.

    The backward error is the smallest relative change of a and b that makes x exact
    (Rigal-Gaches); a stable solve has it near machine epsilon whatever the condition of
    a, while the relative residual grows with the condition.
    """
    r = a @ x - b
    nb = np.linalg.norm(b)
    rel = float(np.linalg.norm(r) / nb) if nb > 0 else float(np.linalg.norm(r))
    norm_a = float(abs(a).sum(axis=1).max()) if a.shape[0] else 0.0
    den = norm_a * float(np.abs(x).max(initial=0.0)) + float(np.abs(b).max(initial=0.0))
    back = float(np.abs(r).max(initial=0.0) / den) if den > 0 else 0.0
    return rel, back


class DirectSolver:
    """Sparse LU (SuperLU) with a symmetric fill-reducing ordering."""

    name = "direct"

    def solve(self, a: sp.bsr_matrix, b: np.ndarray, x0=None) -> tuple[np.ndarray, SolveInfo]:
        csc = a.tocsc()
        try:
            x = spla.spsolve(csc, b, permc_spec="MMD_AT_PLUS_A")
        except RuntimeError as exc:  # singular factor
            raise NumericalError(f"direct solve failed: {exc}") from exc
        if not np.all(np.isfinite(x)):
            raise NumericalError("direct solve gave a non-finite solution (singular system?)")
        return x, SolveInfo(0, *_residual(csc, x, b))


class CGSolver:
    """Conjugate gradients with a block-Jacobi (inverted 4x4 diagonal blocks) preconditioner,
    warm-started from the previous step's increments."""

    name = "cg"

    def __init__(self, tolerance: float = 1e-10, max_iterations: int = 1000):
        self.tolerance = tolerance
        self.max_iterations = max_iterations

    def solve(self, a: sp.bsr_matrix, b: np.ndarray, x0=None) -> tuple[np.ndarray, SolveInfo]:
        n = a.shape[0] // 4
        bsr = a if sp.isspmatrix_bsr(a) and a.blocksize == (4, 4) else sp.bsr_matrix(a, blocksize=(4, 4))
        rows = np.repeat(np.arange(n), np.diff(bsr.indptr))
        on_diag = rows == bsr.indices
        blocks = np.zeros((n, 4, 4))
        blocks[rows[on_diag]] = bsr.data[on_diag]
        csr = bsr.tocsr()
        try:
            inv = np.linalg.inv(blocks)
        except np.linalg.LinAlgError as exc:
            raise NumericalError("cg: a diagonal block is singular (free disc without mass?)") from exc
        m = spla.LinearOperator(a.shape, matvec=lambda r: np.einsum("nij,nj->ni", inv, r.reshape(n, 4)).reshape(-1))
        count = [0]

        def cb(_):
            count[0] += 1

        x, status = spla.cg(csr, b, x0=x0, rtol=self.tolerance, atol=0.0,
                            maxiter=self.max_iterations, M=m, callback=cb)
        if status != 0 or not np.all(np.isfinite(x)):
            raise NumericalError(f"cg did not converge in {self.max_iterations} iterations "
                                 f"(residual {_residual(csr, x, b)[0]:.2e}); use solver: direct")
        return x, SolveInfo(count[0], *_residual(csr, x, b))


def make_solver(name: str, tolerance: float = 1e-10, max_iterations: int = 1000):
    if name == "direct":
        return DirectSolver()
    if name == "cg":
        return CGSolver(tolerance, max_iterations)
    raise SceneError(f"solver: unknown solver {name!r}; allowed: direct, cg")
