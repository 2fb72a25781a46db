"""The direct solver's L D L^T path (``qdldl``, ddaframe/solvers.py) against SuperLU's LU.

The step matrix is symmetric positive definite (inertia plus positive semi-definite
terms), so the L D L^T of its upper triangle without pivoting is backward stable: both
factorisations must solve it to round-off. Tolerances: the solutions agree to
cond(K) * eps in the relative 2-norm; the chains here have cond(K) <= 1 + 4 s (Gershgorin,
springs s on unit masses), so 1e4 * eps * (1 + 4 s) bounds the difference with a margin of
at least 10 over what is measured (about 1e-15 at s = 1e6). Needs qdldl (the ``fast`` and
``test`` extras).
"""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.assembly import BlockPattern
from ddaframe.solvers import LDL_BACKWARD_ERROR, DirectSolver
from ddaframe.system import LocalBlocks, StepSystem
from ddaframe.testing import random_pairs

import qdldl  # noqa: E402,F401  (in the test extra: a missing one fails, not skips)
EPS = np.finfo(float).eps


def chain(n: int, s: float, seed: int = 0, negative: bool = False) -> StepSystem:
    """n unit masses joined by springs s on every unknown; random loads. ``negative``:
    the springs' sign flipped (an indefinite matrix for large s)."""
    pairs = np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)
    k = np.zeros((n - 1, 8, 8))
    sign = -1.0 if negative else 1.0
    for a in range(4):
        k[:, a, a] = k[:, 4 + a, 4 + a] = sign * s
        k[:, a, 4 + a] = k[:, 4 + a, a] = -sign * s
    rhs = np.random.default_rng(seed).normal(size=(n, 4))
    return StepSystem(n, np.ones(4 * n), rhs, local=(LocalBlocks(pairs, k),), mass=np.ones(4 * n))


def solve(solver, system):
    return solver.solve(system, system.rhs.reshape(-1))


@pytest.mark.parametrize("s", [0.1, 1e3, 1e6])
def test_ldl_and_lu_give_the_same_solution(s):
    system = chain(200, s)
    ldl, lu = DirectSolver(), DirectSolver(ldl=False)
    assert ldl.method == "ldl" and lu.method == "lu"
    x, info = solve(ldl, system)
    y, info_lu = solve(lu, system)
    assert info.backward_error <= LDL_BACKWARD_ERROR
    bound = 1e4 * EPS * (1 + 4 * s)
    assert np.linalg.norm(x - y) <= bound * np.linalg.norm(y)
    assert ldl.ldl_analyses == 1


def test_the_symbolic_analysis_is_kept_while_the_pattern_is_unchanged():
    ldl = DirectSolver()
    for seed in range(4):                 # new values and loads, the same pattern
        system = chain(100, 10.0 ** seed, seed)
        x, info = solve(ldl, system)
        assert info.backward_error <= LDL_BACKWARD_ERROR
    assert ldl.ldl_analyses == 1 and ldl.factorizations == 4
    solve(ldl, chain(101, 1.0))           # a different pattern: analysed again
    assert ldl.ldl_analyses == 2


def test_a_matrix_without_a_block_pattern_uses_its_upper_triangle():
    system = chain(50, 100.0)

    class Plain:                          # an assembled matrix from elsewhere (CSR, no pattern)
        def assembled(self):
            return system.assembled().tocsr()

    x, info = DirectSolver().solve(Plain(), system.rhs.reshape(-1))
    y, _ = DirectSolver(ldl=False).solve(system, system.rhs.reshape(-1))
    assert info.backward_error <= LDL_BACKWARD_ERROR
    assert np.linalg.norm(x - y) <= 1e4 * EPS * 401 * np.linalg.norm(y)


def test_an_indefinite_system_is_still_solved_to_round_off():
    # springs of -1e3 on unit masses: eigenvalues down to 1 - 4e3 < 0. Without pivoting the
    # L D L^T may break down or lose accuracy; the solver must then fall back to pivoted LU
    # (either way the answer has a round-off backward error).
    system = chain(200, 1e3, negative=True)
    x, info = solve(DirectSolver(), system)
    y, _ = solve(DirectSolver(ldl=False), system)
    assert info.backward_error <= LDL_BACKWARD_ERROR
    np.testing.assert_allclose(x, y, rtol=0, atol=1e-8 * np.abs(y).max())


def test_a_zero_pivot_falls_back_to_lu():
    # A structurally singular leading block for L D L^T without pivoting: [[0, 1], [1, 0]]
    # on the first unknowns of two discs (their diagonal entries zero), regular overall.
    n = 2
    k = np.zeros((1, 8, 8))
    k[0, 0, 4] = k[0, 4, 0] = 1.0
    kdiag = np.ones(4 * n)
    kdiag[0] = kdiag[4] = 0.0
    system = StepSystem(n, kdiag, np.arange(1.0, 9.0).reshape(n, 4),
                        local=(LocalBlocks(np.array([[0, 1]]), k),))
    x, info = solve(DirectSolver(), system)
    a = system.assembled().toarray()
    np.testing.assert_allclose(a @ x, system.rhs.reshape(-1), rtol=1e-14, atol=1e-14)


def test_upper_layout_is_the_upper_triangle_of_the_block_matrix():
    rng = np.random.default_rng(3)
    n = 30
    pairs = random_pairs(rng, n, 60)
    pattern = BlockPattern(n, pairs)
    data = rng.normal(size=(pattern.nnzb, 4, 4))
    a = pattern.matrix(data)
    indptr, indices, take = pattern.upper_layout()
    import scipy.sparse as sp
    upper = sp.csc_matrix((data.reshape(-1)[take], indices, indptr), shape=a.shape)
    assert (upper != sp.triu(a.tocsr())).nnz == 0
    assert pattern.row_abs_sum_max(data) == pytest.approx(float(abs(a).sum(axis=1).max()), rel=1e-15)


def test_a_run_gives_the_same_result_with_ldl_and_with_lu(monkeypatch):
    # A stiff two-disc impact (direct solver), 40 steps: the same trajectory to round-off.
    scene = {
        "time": {"dt": 1e-3, "steps": 40},
        "materials": {"m": {"density": 1.0, "young": 1e6, "poisson": 0.3}},
        "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [1.0, 0.0]},
                  {"center": [1.001, 0.0], "radius": 0.5, "material": "m"}],
        "contact": {"normal": {"stiffness": 1e7}},
        "integrator": "generalized_alpha", "solver": "direct",
    }
    runs = {}
    for flag in ("1", "0"):
        monkeypatch.setenv("DDAFRAME_LDL", flag)
        m = Model.from_dict(scene)
        assert m.solver.method == ("ldl" if flag == "1" else "lu")
        m.run()
        runs[flag] = m.state.position.copy()
    assert runs["1"][1, 0] > 1.01          # the discs did collide and part
    np.testing.assert_allclose(runs["1"], runs["0"], rtol=0, atol=1e-12)
