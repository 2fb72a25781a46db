"""Linear solvers for the step system K D = F (a ``system.StepSystem``).

* ``direct``: sparse L D L^T (of the nonzero entries with the compiled kernels,
  ``sparse_ldl``; ``qdldl``'s of the whole layout with the numpy kernels; needs the ``fast``
  extra) or LU (SuperLU) of the assembled matrix; for stiff or small systems.
* ``cg``: conjugate gradients, matrix-free (K applied in pieces, see system.py), with a
  Jacobi preconditioner, warm-started from the predicted increments. The inertia term
  makes K strongly diagonally dominant at the paper's time steps, so it converges in a
  handful of iterations.
* ``auto`` (default): cg with at most ``AUTO_CG_ITERATIONS`` iterations when its forward
  error bound tol * (1 + stiffness ratio) * (heaviest / lightest disc's mass) is at most
  ``AUTO_FORWARD_ERROR``; a stiffer
  system (stiff contacts, large dt), or one cg does not solve in those iterations to
  its tolerance (true residual), is solved directly.

  ``auto`` remembers a failure: consecutive systems (open-close rounds, Newton iterations,
  steps) change little, so a system cg failed on is followed by more. After a failed cg
  the next 1 solve that passes the forward-error test goes straight to the direct solve;
  a further consecutive failure doubles that (2, 4, 8, ... at most ``AUTO_MAX_SKIP``
  solves), and a success resets it. The memory only picks which of two acceptable
  answers is computed (cg to its tolerance in the true residual, or LU to round-off),
  but that changes results at the cg tolerance, and a contact's state can follow: it is
  in ``state_dict`` (so in checkpoints, and a resumed run solves as the straight one).

Every solve reports its iterations, relative residual and normwise backward error.
Every solver counts its work, summed over its solves (``counters()``): ``solves``,
``cg_attempts``, ``cg_failures``, ``cg_iterations`` (failed attempts included) and
``factorizations`` (direct solves, one sparse factorisation each) and ``factor_entries``
(the entries of L summed over the L D L^T factorisations: divided by the factorisations,
the size of a factor; SuperLU's LU counts none).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import kernels
from .errors import NumericalError, SceneError

#: cg iteration cap of the ``auto`` solver before it falls back to a direct solve
AUTO_CG_ITERATIONS = 100
#: largest forward error ``auto`` accepts from cg: cg stops at a relative residual tol, so
#: its relative error is up to tol * cond(K); with the inertia dominating the diagonal, the
#: inertia-scaled M^-1/2 K M^-1/2 has a condition of about 1 + the system's stiffness
#: ratio (see StepSystem.stiffness_ratio), and K's is up to that times the ratio of the
#: heaviest disc's mass to the lightest's (``AutoSolver.mass_ratio``): a disc 1e4 times
#: heavier than the one it strikes made the light disc's velocity 1.3e-3 off under cg at a
#: relative residual of 1e-10 (1e3 times: 7.4e-7)
AUTO_FORWARD_ERROR = 1e-6
#: largest backward error the L D L^T solve (no pivoting) may leave before the direct solver
#: redoes the system with SuperLU's pivoted LU: 1e4 x machine epsilon (a stable
#: factorisation of these systems measures 1e-20 to 1e-16, tests/step/test_direct_ldl.py)
LDL_BACKWARD_ERROR = 1e4 * float(np.finfo(float).eps)
#: longest run of solves ``auto`` sends straight to the direct solve after cg failed
AUTO_MAX_SKIP = 64


@dataclass
class SolveInfo:
    iterations: int
    residual: float         # relative residual ||K D - F|| / ||F|| (2-norms)
    backward_error: float   # normwise backward error ||r|| / (||K|| ||D|| + ||F||) (inf-norms)
    method: str = ""        # what solved it: "direct" or "cg"


def _norm(v: np.ndarray) -> float:
    """The 2-norm by the kernels' dot product (numpy's up to a block, then block sums: the
    same for every thread count of the kernels and of OpenBLAS)."""
    return float(np.sqrt(kernels.active().dot(v, v)))


def _measure(r: np.ndarray, x: np.ndarray, b: np.ndarray, norm_a: float,
             norms: tuple[float, float] | None = None) -> tuple[float, float]:
    """(relative residual, normwise backward error) of a solution x with residual r;
    ``norms``: (||r||, ||b||) when the caller has them (2-norms).

    The backward error is the smallest relative change of K and F that makes x exact
    (Rigal-Gaches); a stable solve has it near machine epsilon whatever the condition of
    K, while the relative residual grows with the condition.
    """
    nr, nb = (_norm(r), _norm(b)) if norms is None else norms
    kern = kernels.active()
    return _measured(nr, nb, norm_a, kern.largest_abs(x), kern.largest_abs(b), kern.largest_abs(r))


def _measured(nr: float, nb: float, norm_a: float, x_max: float, b_max: float, r_max: float):
    """``_measure`` of the norms ||r||, ||b|| (2-norms) and the largest entries of x, b, r."""
    rel = float(nr / nb) if nb > 0 else float(nr)
    den = norm_a * x_max + b_max
    back = float(r_max / den) if den > 0 else 0.0
    return rel, back


class Counted:
    """The work counters of a solver, plain ints summed over its solves (module docstring)."""

    COUNTERS = ("solves", "cg_attempts", "cg_failures", "cg_iterations", "factorizations",
                "factor_entries")

    def __init__(self):
        self.solves = self.cg_attempts = self.cg_failures = self.cg_iterations = 0
        self.factorizations = self.factor_entries = 0

    def counters(self) -> dict[str, int]:
        return {name: getattr(self, name) for name in self.COUNTERS}

    def state_dict(self) -> dict:
        """What the solver remembers from solve to solve that picks its next answer (part
        of ``Model.state_dict``, so of checkpoints); none for most solvers."""
        return {}

    def load_state_dict(self, sd: dict) -> None:
        pass

    def _count_cg(self, iterations: int, converged: bool) -> None:
        self.cg_attempts += 1
        self.cg_iterations += iterations
        self.cg_failures += 0 if converged else 1


def _load_qdldl():
    """The ``qdldl`` package (sparse LDL^T with AMD ordering, from the OSQP project), or None;
    ``DDAFRAME_LDL=0`` turns it off (SuperLU for every direct solve)."""
    import os
    if os.environ.get("DDAFRAME_LDL", "1") == "0":
        return None
    try:
        import qdldl
    except ImportError:
        return None
    return qdldl


class DirectSolver(Counted):
    """Sparse direct solve of the assembled matrix.

    The step matrix is symmetric (every term's blocks are: tests/terms) and, with the
    inertia term, positive definite, so when the ``qdldl`` package is installed (the
    ``fast`` extra) it is factorised as L D L^T (AMD fill-reducing ordering) from its upper
    triangle; the ordering and the symbolic factorisation are kept while the matrix pattern
    is unchanged (the open-close rounds and the steps between Verlet rebuilds), only the
    numeric factorisation is redone. On small systems this is 3 to 6 times faster than
    SuperLU, whose set-up dominates there (docs/formulation.md §7). With the compiled
    kernels the factorisation is of the matrix's nonzero entries only, in the ordering kept
    with the layout (``sparse_ldl.NonzeroLDL``, formulation §7.1). Without the package, or
    when the L D L^T meets a zero or non-finite pivot or leaves a backward error above
    ``LDL_BACKWARD_ERROR`` (a system that is not positive definite), SuperLU's LU with a
    symmetric fill-reducing ordering (MMD on A^T + A) solves it. Either way the backward
    error of the solution is measured and reported.
    """

    name = "direct"

    def __init__(self, ldl: bool = True):
        super().__init__()
        self._qdldl = _load_qdldl() if ldl else None
        self._ldl = None                 # the qdldl.Solver of the last pattern
        self._pattern = None             # that layout: a BlockPattern or ScalarPattern, or (indptr, indices)
        self._upper = None               # its upper triangle (CSC), values replaced per solve
        self._nonzero = None             # or the sparse_ldl.NonzeroLDL of that layout (numba kernels)
        self.ldl_analyses = 0            # symbolic analyses (new patterns) so far
        self._layout_entries = 0         # nnz(L) of qdldl's factor of the kept layout

    @property
    def method(self) -> str:
        """What factorises: "ldl" (qdldl) or "lu" (SuperLU)."""
        return "ldl" if self._qdldl is not None else "lu"

    def _layout(self, a):
        """a's layout (``assembly.BlockPattern`` or ``ScalarPattern``; None if it has none);
        the last one when it is equal to it (a system with non-frame contact blocks builds
        its pattern anew for every solve)."""
        pattern = getattr(a, "layout", None)
        last = self._pattern
        if (pattern is not None and last is not None and last is not pattern
                and type(last) is type(pattern) and last.n == pattern.n
                and np.array_equal(last.keys, pattern.keys)):
            return last
        return pattern

    def _ldl_solve(self, a, b: np.ndarray):
        """x from the L D L^T of a's upper triangle, or None when it cannot be had."""
        pattern = self._layout(a)
        if pattern is not None and kernels.name() == "numba":
            return self._nonzero_solve(a, b, pattern)
        if pattern is not None:         # a fixed layout: the same pattern object means the same
            indptr, indices, take = pattern.upper_layout()
            same = self._pattern is pattern and self._nonzero is None
            if same:                    # the kept upper triangle, its values replaced
                upper = self._upper
                np.take(a.data.reshape(-1), take, out=upper.data)
            else:
                upper = sp.csc_matrix((a.data.reshape(-1)[take], indices, indptr), shape=a.shape)
        else:
            upper = sp.triu(a, format="csc")
            same = (isinstance(self._pattern, tuple) and np.array_equal(self._pattern[0], upper.indptr)
                    and np.array_equal(self._pattern[1], upper.indices))
        try:
            if same:
                self._ldl.update(upper, upper=True)
            else:
                self._ldl = self._qdldl.Solver(upper, upper=True)
                self._pattern = pattern if pattern is not None else (upper.indptr.copy(), upper.indices.copy())
                self._upper = upper if pattern is not None else None
                self._nonzero = None
                self.ldl_analyses += 1
                self._layout_entries = int(self._ldl.factors()[0].nnz)   # nnz(L) of the layout
            self.factor_entries += self._layout_entries
            x = self._ldl.solve(b)
        except (ValueError, RuntimeError):   # a zero pivot: not positive definite
            self._ldl = self._pattern = self._upper = None
            return None
        return x if np.all(np.isfinite(x)) else None

    def _nonzero_solve(self, a, b: np.ndarray, pattern):
        """x from the L D L^T of a's nonzero entries in the ordering kept with its layout
        (``sparse_ldl``, with the compiled kernels), or None on a zero pivot."""
        if self._pattern is not pattern or self._nonzero is None:
            from . import sparse_ldl
            self._nonzero = sparse_ldl.NonzeroLDL(pattern)
            self._pattern, self._ldl, self._upper = pattern, None, None
            self.ldl_analyses += 1
        ok = self._nonzero.factor(a.data)
        self.factor_entries += self._nonzero.factor_entries
        if not ok:
            return None
        x = self._nonzero.solve(b)
        return x if np.all(np.isfinite(x)) else None

    def solve(self, system, b: np.ndarray, x0=None) -> tuple[np.ndarray, SolveInfo]:
        self.solves += 1
        self.factorizations += 1
        a = system.assembled()
        pattern = getattr(a, "layout", None)
        norm_a = (pattern.row_abs_sum_max(a.data) if pattern is not None
                  else float(abs(a).sum(axis=1).max()) if a.shape[0] else 0.0)
        if self._qdldl is not None and a.shape[0]:
            x = self._ldl_solve(a, b)
            if x is not None:
                rel, back = _measure(a @ x - b, x, b, norm_a)
                if back <= LDL_BACKWARD_ERROR:   # else unstable without pivoting: LU below
                    return x, SolveInfo(0, rel, back, method="direct")
        csc = a.tocsc()
        try:
            with warnings.catch_warnings():     # an exactly singular matrix: NaN, reported below
                warnings.simplefilter("ignore", spla.MatrixRankWarning)
                x = spla.spsolve(csc, b, permc_spec="MMD_AT_PLUS_A")
        except RuntimeError as exc:  # singular factor
            raise NumericalError(f"direct solve failed: {exc}") from exc
        if not np.all(np.isfinite(x)):
            raise NumericalError("direct solve gave a non-finite solution (singular system?)")
        return x, SolveInfo(0, *_measure(csc @ x - b, x, b, norm_a), method="direct")


def pcg(matvec, b: np.ndarray, x0: np.ndarray, inv_diag: np.ndarray, tolerance: float,
        max_iterations: int) -> tuple[np.ndarray, int, bool]:
    """Jacobi-preconditioned conjugate gradients from x0 until ||r|| <= tolerance ||b||.
    Returns (x, iterations, converged). The vector updates are fused kernels."""
    kern = kernels.active()
    x = kern.copy(np.asarray(x0, dtype=float))
    r = kern.difference(b, matvec(x))
    goal = tolerance * tolerance * kern.dot(b, b)        # on squared norms
    if kern.dot(r, r) <= goal:
        return x, 0, True
    p = kern.diagonal_product(inv_diag, r)
    rz = kern.dot(r, p)
    for it in range(1, max_iterations + 1):
        q = matvec(p)
        pq = kern.dot(p, q)
        if not pq > 0.0:                   # not positive definite (or NaN)
            return x, it, False
        rr, rz_new = kern.cg_update(x, r, p, q, inv_diag, rz / pq)
        if rr <= goal:
            return x, it, True
        kern.cg_direction(p, r, inv_diag, rz_new / rz)
        rz = rz_new
    return x, max_iterations, False


class CGSolver(Counted):
    """Matrix-free conjugate gradients with a Jacobi preconditioner, warm-started."""

    name = "cg"

    def __init__(self, tolerance: float = 1e-10, max_iterations: int = 1000):
        super().__init__()
        self.tolerance = tolerance
        self.max_iterations = max_iterations

    def attempt(self, system, b, x0, max_iterations):
        """(x, SolveInfo) and the iterations, or (None, iterations) when cg cannot deliver
        the tolerance (non-positive diagonal, no convergence, or a true residual above it)."""
        out, its = self._run(system, b, x0, max_iterations)
        self._count_cg(its, out is not None)
        return out, its

    def _run(self, system, b, x0, max_iterations):
        kern = kernels.active()
        inv_diag = kern.positive_inverse(system.diagonal_entries)   # (every entry > 0 and finite)
        if inv_diag is None:
            return None, 0
        x0 = np.zeros_like(b) if x0 is None else x0
        operator = getattr(system, "kernel_operator", None)
        out = (None if operator is None else
               kern.small_pcg(operator, b, x0, inv_diag, self.tolerance, max_iterations,
                              getattr(system, "free", None)))
        if out is None:
            x, its, ok = pcg(system.matvec, b, x0, inv_diag, self.tolerance, max_iterations)
            if not ok or not kern.all_finite(x):
                return None, its
            r = kern.difference(system.matvec(x), b)
            nr, nb = _norm(r), _norm(b)
            measured = None
        else:                # the same iterations in one compiled call (small systems)
            x, its, ok, r, (rr, bb, x_max, b_max, r_max, norm_a, finite) = out
            if not ok or not finite:
                return None, its
            nr, nb = float(np.sqrt(rr)), float(np.sqrt(bb))
            measured = _measured(nr, nb, norm_a, x_max, b_max, r_max)
        if nr > self.tolerance * nb:
            # the recursively updated residual drifted from the true one: on an
            # ill-conditioned system cg cannot deliver the tolerance
            return None, its
        if measured is None:
            measured = _measure(r, x, b, system.norm_inf_bound(), (nr, nb))
        return (x, SolveInfo(its, *measured, method="cg")), its

    def solve(self, system, b: np.ndarray, x0=None) -> tuple[np.ndarray, SolveInfo]:
        self.solves += 1
        out, its = self.attempt(system, b, x0, self.max_iterations)
        if out is None:
            raise NumericalError(f"cg did not reach the relative residual {self.tolerance:g} within "
                                 f"{self.max_iterations} iterations; use solver: direct or auto")
        return out


class AutoSolver(Counted):
    """cg while it converges within AUTO_CG_ITERATIONS, else a direct solve; after a failed
    cg, the next ``skip`` solves are direct (the back-off of the module docstring)."""

    name = "auto"

    def __init__(self, tolerance: float = 1e-10, max_iterations: int = 1000, mass_ratio: float = 1.0):
        super().__init__()
        self.cg = CGSolver(tolerance, max_iterations)
        self.direct = DirectSolver()
        self.cap = min(max_iterations, AUTO_CG_ITERATIONS)
        self.skip = 0       # solves left that go straight to the direct solve
        self.backoff = 0    # length of the last skip (0: cg did not fail since its last success)
        #: the heaviest disc's mass over the lightest's (a constant of the scene): it
        #: multiplies the condition of K beyond the stiffness ratio's
        self.mass_ratio = mass_ratio

    def state_dict(self) -> dict:
        return {"skip": self.skip, "backoff": self.backoff}

    def load_state_dict(self, sd: dict) -> None:
        self.skip, self.backoff = int(sd.get("skip", 0)), int(sd.get("backoff", 0))

    def solve(self, system, b: np.ndarray, x0=None) -> tuple[np.ndarray, SolveInfo]:
        self.solves += 1
        its = 0
        if self.cg.tolerance * (1.0 + system.stiffness_ratio()) * self.mass_ratio <= AUTO_FORWARD_ERROR:
            if self.skip > 0:
                self.skip -= 1
            else:
                out, its = self.cg.attempt(system, b, x0, self.cap)
                self._count_cg(its, out is not None)
                if out is not None:
                    self.backoff = 0
                    return out
                self.backoff = min(max(2 * self.backoff, 1), AUTO_MAX_SKIP)
                self.skip = self.backoff
        self.factorizations += 1
        entries = self.direct.factor_entries
        x, info = self.direct.solve(system, b)
        self.factor_entries += self.direct.factor_entries - entries
        info.iterations = its
        return x, info


SOLVERS = {"auto": AutoSolver, "direct": DirectSolver, "cg": CGSolver}


def make_solver(name: str, tolerance: float = 1e-10, max_iterations: int = 1000, mass=None):
    """The solver of a scene; ``mass``: the discs' masses, whose spread ``auto`` counts in
    its forward-error bound (``AUTO_FORWARD_ERROR``)."""
    if name == "direct":
        return DirectSolver()
    if name == "auto":
        mass = np.asarray(mass if mass is not None and len(mass) else [1.0], dtype=float)
        low = float(np.min(mass))
        return AutoSolver(tolerance, max_iterations, float(np.max(mass)) / low if low > 0.0 else np.inf)
    if name in SOLVERS:
        return SOLVERS[name](tolerance, max_iterations)
    raise SceneError(f"solver: unknown solver {name!r}; allowed: {', '.join(SOLVERS)}")
