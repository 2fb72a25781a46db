"""The direct solver's L D L^T of the nonzero entries (ddaframe/sparse_ldl.py).

Tolerances. For a symmetric positive definite A, L D L^T without pivoting is backward
stable (Higham, *Accuracy and Stability of Numerical Algorithms*, Thm 10.3 for Cholesky,
of which L D L^T is a rescaling): the computed x solves (A + dA) x = b with
|dA| <= gamma_{n+1} |L| |D| |L^T|, and ||  |L||D||L^T|  ||_inf <= n ||A||_inf for such A,
so the normwise backward error ||A x - b||_inf / (||A||_inf ||x||_inf) is at most
(n + 1) n eps / (1 - (n + 1) eps). The tests use that bound. The structure tests are
exact (counts of entries).
"""
from __future__ import annotations

import functools
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ddaframe import kernels
from ddaframe.assembly import BlockPattern
from ddaframe.solvers import LDL_BACKWARD_ERROR, DirectSolver
from ddaframe.system import Frame, LocalBlocks, StepSystem

import qdldl  # noqa: E402,F401  (the test extra has numba and qdldl: a missing one fails, not skips)
from ddaframe import sparse_ldl  # noqa: E402  (needs numba)

EPS = np.finfo(float).eps


@pytest.fixture(autouse=True)
def _restore_backend():
    before = kernels.active()
    yield
    kernels.use(before.NAME)


def _matrix(seed: int, n: int, pairs: int, active: float):
    """A BlockPattern of n discs and random pairs, and SPD block data: unit-scale masses
    on the diagonal plus, for the pairs drawn ``active``, a random positive semi-definite
    8x8 contact block; the other pairs' blocks are zero (open contacts)."""
    rng = np.random.default_rng(seed)
    keys = np.unique(rng.integers(0, n, (pairs, 2)) @ np.array([n, 1]))
    i, j = keys // n, keys % n
    i, j = i[i < j], j[i < j]
    pattern = BlockPattern(n, np.stack([i, j], axis=1))
    data = pattern.zeros()
    data[pattern.diagonal_index()] += np.eye(4) * rng.uniform(0.5, 2.0, (n, 4, 1))
    on = rng.random(i.shape[0]) < active
    if on.any():
        u = rng.normal(size=(int(on.sum()), 3, 8))
        k = np.swapaxes(u, 1, 2) @ u * rng.uniform(1.0, 1e4, (int(on.sum()), 1, 1))
        smap = pattern.scatter_map(np.stack([i[on], j[on]], axis=1))
        pattern.add(data, smap, k)
    return pattern, data, rng.normal(size=4 * n)


def _backward_error(a, x, b) -> float:
    return float(np.abs(a @ x - b).max() / (np.abs(a).sum(axis=1).max() * np.abs(x).max()))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(1, 30), active=st.sampled_from([0.0, 0.3, 1.0]),
       kind=st.sampled_from(["scalars", "blocks"]))
def test_the_factor_of_the_nonzero_entries_solves_to_round_off(seed, n, active, kind):
    # the block factor is the same L D L^T in the same ordering, the zeros inside a nonzero
    # block treated as entries and each 4x4 pivot block inverted from its own L D L^T: the
    # same bound
    pattern, data, b = _matrix(seed, n, 3 * n, active)
    ldl = (sparse_ldl.MaskedLDL if kind == "scalars" else sparse_ldl.BlockLDL)(pattern)
    assert ldl.factor(data)
    x = ldl.solve(b)
    a = pattern.matrix(data).toarray()
    size = 4 * n
    assert _backward_error(a, x, b) <= (size + 1) * size * EPS / (1 - (size + 1) * EPS)


@pytest.mark.parametrize("seed", range(4))
def test_the_factor_has_exactly_the_fill_of_the_nonzero_entries(seed):
    # the dense L D L^T of the matrix in the factor's ordering: its nonzero entries below the
    # diagonal (random values: no cancellation) are the entries the factor counts and keeps;
    # the block factor keeps the 4x4 blocks that hold one (and the diagonal blocks' lower 6)
    pattern, data, _ = _matrix(seed, 25, 80, 0.4)
    ldl = sparse_ldl.MaskedLDL(pattern)
    assert ldl.factor(data)
    a = pattern.matrix(data).toarray()[np.ix_(ldl.order, ldl.order)]
    lower = np.abs(np.tril(np.linalg.cholesky(a), -1)) > 1e-300
    assert ldl.factor_entries == int(np.count_nonzero(lower))
    assert ldl.factor_entries < _full_fill(pattern, ldl.order)
    blocks = sparse_ldl.BlockLDL(pattern)
    assert blocks.factor(data) and np.array_equal(blocks.order, ldl.order)
    n = pattern.n
    off = np.tril(lower.reshape(n, 4, n, 4).any(axis=(1, 3)), -1)
    assert blocks.factor_entries == 16 * int(np.count_nonzero(off)) + 6 * n


def test_the_block_factor_pads_a_disc_with_fewer_unknowns():
    # a reduced layout (some unknowns prescribed: a rigid disc's strain, a disc that follows
    # a motion) has discs of 0 to 3 unknowns; the block factor pads them with unit pivots
    # decoupled from the rest, so the solution of the free unknowns is that of K_ff
    pattern, data, _ = _matrix(3, 12, 36, 1.0)
    rng = np.random.default_rng(3)
    free = np.flatnonzero(rng.random(4 * 12) < 0.7)
    free = free[free // 4 != 5]                  # disc 5: no free unknown at all
    reduced = pattern.reduced(free)
    a = reduced.matrix(data)
    b = rng.normal(size=free.shape[0])
    ldl = sparse_ldl.BlockLDL(reduced)
    assert ldl.n == np.unique(free // 4).shape[0] and ldl.factor(a.data)
    x = ldl.solve(b)
    dense = a.toarray()
    size = free.shape[0]
    assert _backward_error(dense, x, b) <= (size + 1) * size * EPS / (1 - (size + 1) * EPS)
    assert np.allclose(x, np.linalg.solve(dense, b), rtol=1e-9, atol=0)


def test_each_factorisation_takes_the_cheaper_factor():
    # the rule of NonzeroLDL.factor from both analyses of the same matrix: mostly full
    # nonzero blocks (DENSE_BLOCKS) -> the blocks; else the fewer multiply-adds, the block
    # ones divided by the measured BLOCK_SPEEDUP
    picked = set()
    for seed, n, active, sparse in ((0, 200, 1.0, False), (1, 200, 0.3, True), (2, 10, 1.0, True),
                                    (3, 60, 1.0, True)):
        pattern, data, b = _matrix(seed, n, 3 * n, active)
        if sparse:          # keep one entry per nonzero off-diagonal block: a sparse coupling
            keep = np.zeros((4, 4), dtype=bool)
            keep[0, 0] = True
            off = pattern.row != pattern.col
            data[off] = np.where(keep, data[off], 0.0)
        ldl = sparse_ldl.NonzeroLDL(pattern)
        assert ldl.factor(data)
        blocks, scalars = sparse_ldl.BlockLDL(pattern), sparse_ldl.MaskedLDL(pattern)
        block_cost = blocks.symbolic(data) / sparse_ldl.BLOCK_SPEEDUP
        if blocks.density >= sparse_ldl.DENSE_BLOCKS or block_cost <= scalars.symbolic(data):
            cheaper = ldl.blocks
        else:
            cheaper = ldl.scalars
        assert ldl.last is cheaper and ldl.factor_entries == cheaper.factor_entries
        picked.add(cheaper is ldl.blocks)
        a = pattern.matrix(data).toarray()
        assert _backward_error(a, ldl.solve(b), b) <= LDL_BACKWARD_ERROR
    assert picked == {True, False}          # both branches taken


def _full_fill(pattern, order) -> int:
    """Entries of L for the whole layout (every block not zero) in the given ordering."""
    data = pattern.zeros() + 1e-3
    data[pattern.diagonal_index()] += np.eye(4) * 1e3
    a = pattern.matrix(data).toarray()[np.ix_(order, order)]
    return int(np.count_nonzero(np.abs(np.tril(np.linalg.cholesky(a), -1)) > 1e-300))


@pytest.mark.parametrize("kind", ["MaskedLDL", "BlockLDL"])
def test_a_zero_pivot_is_reported(kind):
    pattern = BlockPattern(2, np.array([[0, 1]]))
    data = pattern.zeros()
    data[pattern.diagonal_index()] += np.eye(4)
    data[pattern.diagonal_index()[0], 0, 0] = 0.0
    assert not getattr(sparse_ldl, kind)(pattern).factor(data)


def test_the_ordering_keeps_each_discs_unknowns_together():
    pattern, _, _ = _matrix(1, 20, 60, 0.5)
    order = sparse_ldl.MaskedLDL(pattern).order
    assert sorted(order) == list(range(80))
    assert np.all(order.reshape(20, 4) // 4 == (order.reshape(20, 4) // 4)[:, :1])
    assert np.all(np.diff(order.reshape(20, 4), axis=1) == 1)


def _chain_system(n: int, s: float, open_every: int = 3) -> StepSystem:
    """n unit-mass discs on a line, contact-frame springs s on every pair of neighbours,
    every ``open_every``-th pair open (C = 0): the layout holds them all."""
    from ddaframe.contact.geometry import contact_geometry
    from ddaframe.contact.topology import PairTopology
    i, j = np.arange(n - 1), np.arange(1, n)
    topo = PairTopology(n, i, j)
    pos = np.stack([np.arange(n, dtype=float), np.zeros(n)], axis=1)
    g = contact_geometry(pos, np.full(n, 0.5), np.zeros(n), 1.0, i, j)
    c = np.zeros((n - 1, 2, 2))
    c[:, 0, 0], c[:, 1, 1] = s, 0.5 * s
    c[::open_every] = 0.0
    rhs = np.random.default_rng(0).normal(size=(n, 4))
    return StepSystem(n, np.ones(4 * n), rhs, frame=Frame(topo, g, c), mass=np.ones(4 * n))


@pytest.mark.parametrize("s", [1.0, 1e4, 1e8])
def test_the_compiled_and_the_numpy_kernels_direct_solves_agree(s):
    # numba kernels: this factor of the nonzero entries; numpy kernels: qdldl's factor of the
    # whole layout. Both backward stable (module docstring), so the solutions differ by at most
    # cond(K) times the sum of their backward errors; cond(K) <= 1 + 4 s (Gershgorin).
    system = _chain_system(60, s)
    out = {}
    for name in ("numba", "numpy"):
        kernels.use(name)
        solver = DirectSolver()
        x, info = solver.solve(system, system.rhs.reshape(-1))
        assert info.backward_error <= LDL_BACKWARD_ERROR
        out[name] = x, info.backward_error
    (x, bx), (y, by) = out["numba"], out["numpy"]
    assert np.abs(x - y).max() <= (1 + 4 * s) * (bx + by + 2 * EPS) * np.abs(y).max()


def test_the_ordering_is_kept_while_the_layout_is():
    kernels.use("numba")
    solver = DirectSolver()
    system = _chain_system(40, 1e6)
    for open_every in (2, 3, 5):          # other active sets, the same candidate layout
        sys_k = _chain_system(40, 1e6, open_every)
        system = StepSystem(sys_k.n, sys_k.kdiag, sys_k.rhs, frame=Frame(system.frame.topology,
                            system.frame.geometry, sys_k.frame.C), mass=sys_k.mass)
        x, info = solver.solve(system, system.rhs.reshape(-1))
        assert info.backward_error <= LDL_BACKWARD_ERROR
    assert solver.ldl_analyses == 1 and solver.factorizations == 3


def test_the_factor_entries_are_counted():
    # a chain of discs coupled on their first unknown only: a path graph, which AMD (minimum
    # degree: an end of the path first, then the new end) eliminates with no fill, so L of
    # the nonzero entries has one entry per spring, n - 1; qdldl's factor of the whole layout
    # (the numpy kernels) counts what its own factors() holds
    import qdldl
    import scipy.sparse as sp
    n = 50
    k = np.zeros((n - 1, 8, 8))
    k[:, 0, 0] = k[:, 4, 4] = 3.0
    k[:, 0, 4] = k[:, 4, 0] = -3.0
    pairs = np.stack([np.arange(n - 1), np.arange(1, n)], axis=1)
    system = StepSystem(n, np.ones(4 * n), np.ones((n, 4)), local=(LocalBlocks(pairs, k),),
                        mass=np.ones(4 * n))
    kernels.use("numba")
    solver = DirectSolver()
    solver.solve(system, system.rhs.reshape(-1))
    solver.solve(system, system.rhs.reshape(-1))
    assert solver.factor_entries == 2 * (n - 1)
    kernels.use("numpy")
    solver = DirectSolver()
    solver.solve(system, system.rhs.reshape(-1))
    whole = qdldl.Solver(sp.triu(system.assembled(), format="csc"), upper=True).factors()[0].nnz
    assert solver.factor_entries == whole > n - 1


def test_the_settling_beds_factor_is_a_fraction_of_the_whole_layouts():
    # the 400-disc bed of the quasi-static benchmark in its settling step: its side and
    # diagonal candidates carry nothing. Measured: 2,150 entries in L against 28,869 for
    # the whole layout (qdldl, its own ordering, the numpy kernels); the bound 0.2 leaves
    # a margin of 2.7
    from ddaframe import Model
    from ddaframe_validation.bench.solution import settle_scene
    per_factor = {}
    for name in ("numba", "numpy"):
        kernels.use(name)
        m = Model.from_dict(settle_scene(1e8, 1.0, 400))
        m.step()
        c = m.solver.counters()
        per_factor[name] = c["factor_entries"] / c["factorizations"]
    assert per_factor["numba"] <= 0.2 * per_factor["numpy"]


@functools.lru_cache(maxsize=None)
def _block_factors():
    """The block factor's Python function compiled plainly and vectorised (uncached)."""
    import numba
    jit = numba.njit(nogil=True, error_model="numpy")
    source = sparse_ldl._block_factor.py_func
    return jit(source), sparse_ldl.vectorised(jit(source))


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), n=st.integers(1, 40), active=st.sampled_from([0.3, 1.0]))
def test_the_vectorised_block_factor_is_the_scalar_codes_to_the_bit(seed, n, active):
    # LLVM's SLP vectorizer (sparse_ldl._slp_jit) packs the same operation on neighbouring
    # entries of a block row into one SIMD instruction; it reorders and fuses nothing, so the
    # factor is bit for bit that of the same code compiled without it. Both compiled here
    # from the one Python function; the vectorised one must hold more packed multiplies
    # (else this would compare the scalar code with itself: locally 34 against 0)
    plain, packed = _block_factors()
    pattern, data, _ = _matrix(seed, n, 3 * n, active)
    ldl = sparse_ldl.BlockLDL(pattern)
    ldl.symbolic(data)
    factors = []
    for compiled in (plain, packed):
        lx, pivots = np.zeros_like(ldl.lx), np.zeros_like(ldl.pivots)
        assert compiled(ldl.n, ldl.ap, ldl.ai, ldl.bx, ldl.nonzero, ldl.parent, ldl.counts, ldl.lp,
                        ldl.li, lx, pivots, np.zeros_like(ldl.y), np.zeros_like(ldl.marked),
                        ldl.pattern, ldl.path, ldl.fill, ldl.dk)
        factors.append((lx.view(np.int64), pivots.view(np.int64)))
    # (AVX or SSE2 packed multiplies; the plain compile may hold a few, in the helpers it
    # calls, which are compiled once, vectorised if the vectorised factor compiled them)
    packed_multiply = re.compile(r"\bv?mulpd\b")
    count = [len(packed_multiply.findall(f.inspect_asm(f.signatures[0]))) for f in (plain, packed)]
    assert count[1] >= count[0] + 16, count
    np.testing.assert_array_equal(factors[0][0], factors[1][0])
    np.testing.assert_array_equal(factors[0][1], factors[1][1])


def test_the_direct_solver_uses_the_vectorised_factor_where_llvm_allows():
    # LLVM 15 or later and not DDAFRAME_SLP=0: the vectorised compile (its own cache name)
    expected = "_block_factor_slp" if sparse_ldl.slp_enabled() else "_block_factor"
    assert sparse_ldl._block_factor.py_func.__name__ == expected
