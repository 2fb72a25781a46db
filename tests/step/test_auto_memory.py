"""The ``auto`` solver remembers that cg failed (ddaframe/solvers.py) and counts its work.

The systems are chains of n unit masses joined by springs of stiffness s on the first
unknown of each disc (the other unknowns carry the mass alone): Jacobi-scaled condition
about 1 + 2s = the stiffness ratio + 1. With s = 4000 the forward-error test of ``auto``
passes (1e-10 * 8001 <= 1e-6) but cg needs several hundred iterations on 400 discs, far
above the cap of 100: it fails every time. With s = 0.1 cg converges in a few.
"""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe.solvers import (AUTO_CG_ITERATIONS, AUTO_FORWARD_ERROR, AUTO_MAX_SKIP, AutoSolver,
                              CGSolver, DirectSolver)
from ddaframe.system import LocalBlocks, StepSystem

N = 400
HARD, EASY, STIFF = 4000.0, 0.1, 1.0e6      # STIFF fails the forward-error test


def chain(s: float, seed: int = 0) -> StepSystem:
    """n unit masses, neighbours joined by springs s on unknown 0, random loads."""
    n = N
    pairs = np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)
    k = np.zeros((n - 1, 8, 8))
    k[:, 0, 0] = k[:, 4, 4] = s
    k[:, 0, 4] = k[:, 4, 0] = -s
    rhs = np.random.default_rng(seed).normal(size=(n, 4))
    return StepSystem(n, np.ones(4 * n), rhs, local=(LocalBlocks(pairs, k),), mass=np.ones(4 * n))


def solve(solver, system):
    return solver.solve(system, system.rhs.reshape(-1), np.zeros(system.size))


def direct_entries(system) -> int:
    """nnz(L) of one direct solve of ``system`` (each solve factorises the same matrix, so a
    solver's ``factor_entries`` is its factorisations times this; the value itself is checked
    in tests/step/test_sparse_ldl.py)."""
    solver = DirectSolver()
    solve(solver, system)
    return solver.factor_entries


def test_the_chains_are_what_the_tests_need():
    # The other tests are only meaningful if their systems sit on the intended side of the
    # solver's own forward-error test, tol (1 + stiffness ratio) <= AUTO_FORWARD_ERROR: HARD
    # and EASY must pass it (so auto tries cg), STIFF must fail it (so auto goes to LU without
    # trying cg). This checks that against the solver's constants, so a change of the
    # tolerance, the threshold or StepSystem.stiffness_ratio that moves a chain across the
    # test fails here instead of silently turning the back-off tests into LU-only runs.
    tol = CGSolver().tolerance

    def forward_error_bound(s):
        return tol * (1.0 + chain(s).stiffness_ratio())

    assert forward_error_bound(EASY) <= forward_error_bound(HARD) <= AUTO_FORWARD_ERROR
    assert forward_error_bound(STIFF) > AUTO_FORWARD_ERROR
    cg = CGSolver()
    assert cg.attempt(chain(HARD), chain(HARD).rhs.reshape(-1), None, AUTO_CG_ITERATIONS)[0] is None
    assert cg.attempt(chain(EASY), chain(EASY).rhs.reshape(-1), None, AUTO_CG_ITERATIONS)[0] is not None


def test_after_a_failed_cg_the_next_solve_is_direct_and_cg_is_retried_after_the_back_off():
    auto, system = AutoSolver(), chain(HARD)
    x, info = solve(auto, system)
    assert info.method == "direct" and info.iterations == AUTO_CG_ITERATIONS
    x, info = solve(auto, system)
    assert auto.counters() == {"solves": 2, "cg_attempts": 1, "cg_failures": 1,
                               "cg_iterations": AUTO_CG_ITERATIONS, "factorizations": 2,
                               "factor_entries": 2 * direct_entries(system)}
    assert info.method == "direct" and info.iterations == 0      # no cg run at all
    solve(auto, system)                                           # the back-off of 1 is over
    assert auto.cg_attempts == 2 and auto.cg_failures == 2 and auto.factorizations == 3


def test_the_back_off_doubles_up_to_its_cap():
    auto, system, attempted = AutoSolver(), chain(HARD), []
    for k in range(1, 300):
        before = auto.cg_attempts
        solve(auto, system)
        if auto.cg_attempts > before:
            attempted.append(k)
    gaps = np.diff(attempted)      # skipped solves + 1
    expected = [2, 3, 5, 9, 17, 33, 65] + [AUTO_MAX_SKIP + 1] * (len(gaps) - 7)
    assert list(gaps) == expected and len(gaps) >= 9
    assert auto.factorizations == auto.solves == 299 and auto.cg_failures == auto.cg_attempts


def test_a_cg_success_resets_the_back_off():
    auto = AutoSolver()
    methods = [solve(auto, chain(s))[1].method
               for s in (HARD, HARD, HARD, EASY, EASY, EASY, HARD, HARD, HARD)]
    # fail (skip 1), skipped, fail (skip 2), skipped, skipped, cg, fail (skip 1), skipped, cg tried
    assert methods == ["direct"] * 5 + ["cg"] + ["direct"] * 3
    assert auto.cg_attempts == 5 and auto.cg_failures == 4


def test_the_forward_error_test_comes_first_and_does_not_use_up_the_back_off():
    auto = AutoSolver()
    solve(auto, chain(HARD))                        # fails: the next eligible solve is skipped
    for _ in range(3):
        assert solve(auto, chain(STIFF))[1].method == "direct"
    assert auto.cg_attempts == 1 and auto.skip == 1
    solve(auto, chain(HARD))                        # skipped
    assert auto.cg_attempts == 1


def test_an_easy_system_is_solved_by_cg_every_time():
    auto = AutoSolver()
    for seed in range(20):
        system = chain(EASY, seed)
        x, info = solve(auto, system)
        assert info.method == "cg" and info.residual <= auto.cg.tolerance
    c = auto.counters()
    assert c["solves"] == c["cg_attempts"] == 20 and c["cg_failures"] == c["factorizations"] == 0
    assert 20 <= c["cg_iterations"] <= 20 * 30


@pytest.mark.parametrize("remembered", [False, True])
def test_a_direct_solve_of_auto_is_the_direct_solvers_answer(remembered):
    auto, system = AutoSolver(), chain(HARD, seed=3)
    if remembered:
        solve(auto, chain(HARD, seed=4))            # a failed cg: the next solve skips it
    x, info = solve(auto, system)
    assert info.method == "direct" and auto.cg_attempts == 1
    ref, _ = solve(DirectSolver(), system)
    assert np.linalg.norm(x - ref) <= 1e-12 * np.linalg.norm(ref)
    # and it solves the system to round-off
    assert np.linalg.norm(system.matvec(x) - system.rhs.reshape(-1)) <= 1e-12 * np.linalg.norm(system.rhs)


def test_every_solver_counts_its_work():
    direct, cg = DirectSolver(), CGSolver()
    solve(direct, chain(EASY))
    solve(cg, chain(EASY))
    assert direct.counters() == {"solves": 1, "cg_attempts": 0, "cg_failures": 0,
                                 "cg_iterations": 0, "factorizations": 1,
                                 "factor_entries": direct_entries(chain(EASY))}
    c = cg.counters()
    assert c["solves"] == c["cg_attempts"] == 1 and c["cg_iterations"] > 0
    assert c["cg_failures"] == c["factorizations"] == c["factor_entries"] == 0
    assert all(type(v) is int for v in c.values())
