"""The compiled (numba) and pure-numpy kernels, and the solvers, give the same answers.

Kernels: the two implementations do the same arithmetic in a different summation order,
so each result agrees to a few ulps of the sum of the absolute values of its terms
(tolerance 64 eps times that scale).

Trajectories (a 307-disc rockfall, 150 steps, with impact, closing and slipping
contacts):
* numba against numpy kernels, same solver: the per-step difference is round-off
  (~10 eps, at most ~10 terms summed per unknown) carried forward by the stable scheme,
  so it stays below steps * 100 eps of the state (measured 8.7e-14, bound 3.3e-12);
* cg (and auto) against direct: cg stops at a relative residual tol = 1e-10, so each step's
  increments carry a relative error up to cond(K) tol with cond(K) ~ 1 here (inertia
  dominates), and these add up over the steps: bound steps * tol = 1.5e-8 of the state
  (measured 2.7e-9);
* a Verlet skin of 0 (list rebuilt every step) against the default skin: the extra
  listed pairs are open and add nothing, so the same round-off bound as the kernels.

Needs numba (the compiled kernels), from the ``test`` extra (or ``fast``).
"""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe import kernels
from ddaframe.contact.geometry import contact_geometry
from ddaframe.contact.topology import PairTopology
from ddaframe.kernels import numba_kernels, numpy_kernels
from ddaframe.model import Model
from ddaframe.testing import random_discs, random_pairs
from ddaframe_validation.bench.scene import rockfall_scene

EPS = np.finfo(float).eps
STEPS = 150


@pytest.fixture(autouse=True)
def _restore_backend():
    before = kernels.active()
    yield
    kernels.use(before.NAME)


def _random_frame(seed: int, n: int = 40, m: int = 120):
    rng = np.random.default_rng(seed)
    s = random_discs(rng, n)
    keys = np.unique(rng.integers(0, n, (m, 2)) @ np.array([n, 1]))
    i, j = keys // n, keys % n
    keep = i < j
    i, j = i[keep], j[keep]
    topo = PairTopology(n, i, j)
    kernels.use("numpy")
    g = contact_geometry(s.position, s.radius, s.strain, s.length, i, j)
    c = rng.normal(0, 1e4, (topo.count, 2, 2))
    c[rng.random(topo.count) < 0.3] = 0.0            # open contacts
    return rng, s, topo, g, c


def _close(a, b, scale):
    np.testing.assert_allclose(a, b, rtol=0, atol=64 * EPS * scale)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compiled_kernels_equal_the_numpy_kernels(seed):
    rng, s, topo, g, c = _random_frame(seed)
    x = rng.normal(0, 1, 4 * s.count)
    f = rng.normal(0, 1, (topo.count, 2))
    local = rng.normal(0, 1, (topo.count, 8))
    absu = np.abs(g.U)
    # pair_frame
    for a, b in zip(numba_kernels.pair_frame(s.position, s.radius, s.strain, s.length, topo.i, topo.j),
                    numpy_kernels.pair_frame(s.position, s.radius, s.strain, s.length, topo.i, topo.j)):
        _close(a, b, np.abs(b).max())
    # products: scale = sum of |terms| per unknown
    scale = np.abs(c).max() * absu.sum(axis=(1, 2)).max() ** 2 * np.abs(x).max()
    for name in ("frame_product", "frame_diagonal", "frame_abs_row_sums"):
        outs = []
        for mod in (numba_kernels, numpy_kernels):
            out = np.zeros(4 * s.count)
            getattr(mod, name)(topo, g, c, *((x,) if name == "frame_product" else ()), out)
            outs.append(out)
        _close(outs[0], outs[1], scale)
    outs = []
    for mod in (numba_kernels, numpy_kernels):
        out = np.zeros(4 * s.count)
        mod.frame_loads(topo, g, f, out)
        outs.append(out)
    _close(outs[0], outs[1], absu.sum(axis=(1, 2)).max() * np.abs(f).max() * 8)
    _close(numba_kernels.frame_displacements(topo, g, x), numpy_kernels.frame_displacements(topo, g, x),
           absu.sum(axis=2).max() * np.abs(x).max())
    _close(numba_kernels.scatter_pairs(topo, local), numpy_kernels.scatter_pairs(topo, local),
           8 * np.abs(local).max())
    np.testing.assert_array_equal(numba_kernels.gather_pairs(topo, x), numpy_kernels.gather_pairs(topo, x))
    # local blocks (fixed springs, 8x8 laws): gather, product, scatter
    k = rng.normal(0, 1, (topo.count, 8, 8))
    outs = []
    for mod in (numba_kernels, numpy_kernels):
        out = np.zeros(4 * s.count)
        mod.local_product(topo.dofs, k, x, out)
        outs.append(out)
    _close(outs[0], outs[1], 8 * np.abs(k).max() * np.abs(x).max() * np.bincount(topo.dofs.reshape(-1)).max())
    # the fused CG updates
    vecs = [rng.normal(0, 1, 50) for _ in range(5)]
    a = [v.copy() for v in vecs]
    b = [v.copy() for v in vecs]
    ra = numba_kernels.cg_update(a[0], a[1], a[2], a[3], np.abs(a[4]), 0.3)
    rb = numpy_kernels.cg_update(b[0], b[1], b[2], b[3], np.abs(b[4]), 0.3)
    np.testing.assert_allclose(ra, rb, rtol=100 * EPS)
    for va, vb in zip(a, b):
        _close(va, vb, 4.0)
    numba_kernels.cg_direction(a[2], a[1], np.abs(a[4]), 0.7)
    numpy_kernels.cg_direction(b[2], b[1], np.abs(b[4]), 0.7)
    _close(a[2], b[2], 16.0)


@pytest.mark.parametrize("seed", [0, 1])
def test_the_elastic_plastic_judgement_is_the_same_in_both_backends(seed):
    """Logic and sign choices only (no arithmetic but a product's sign): equal to the bit,
    every combination of the boolean inputs drawn, NaN and signed zeros included."""
    rng = np.random.default_rng(seed)
    m = 4000
    flags = [rng.random(m) < 0.5 for _ in range(4)]           # closed, locked, plastic, exceeds
    old_sign = rng.choice([-1.0, 1.0], m)
    total, increment = (rng.choice([-1.0, -0.0, 0.0, 1.0, np.nan], m) * rng.random(m) for _ in range(2))
    args = (flags[0], flags[1], flags[2], old_sign, flags[3], total, increment)
    for a, b in zip(numba_kernels.elastic_plastic(*args), numpy_kernels.elastic_plastic(*args)):
        np.testing.assert_array_equal(a, b)
    # and with a single locked value for all (a scalar is broadcast)
    for a, b in zip(numba_kernels.elastic_plastic(*args[:1], False, *args[2:]),
                    numpy_kernels.elastic_plastic(*args[:1], False, *args[2:])):
        np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("per_contact", [False, True])
def test_the_friction_judgement_is_the_same_in_both_backends(per_contact):
    """The tangential laws' judgement (Coulomb cap on the linearised normal force, then the
    stick/slip change): the same bits, with the friction and stiffness one number or one
    per contact (material pairs), forces of both signs, zeros of both signs and NaN."""
    rng = np.random.default_rng(4)
    m = 5000
    closed, locked, slipping = (rng.random(m) < p for p in (0.7, 0.1, 0.3))
    force0 = rng.choice([-1.0, -0.0, 0.0, 1.0, np.nan], m) * rng.random(m)
    tangent, dn = rng.random(m) * 1e4, rng.normal(0, 1e-4, m)
    s, ds = rng.normal(0, 1e-3, m), rng.choice([-1.0, -0.0, 0.0, 1.0], m) * rng.random(m)
    sign = rng.choice([-1.0, 1.0], m)
    factor, ks = (rng.random(m), rng.random(m) * 1e4) if per_contact else (0.25, 5e3)
    args = (closed, force0, tangent, dn, factor, ks, s, ds, locked, slipping, sign)
    a, b = numba_kernels.friction_judge(*args), numpy_kernels.friction_judge(*args)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert 0 < np.count_nonzero(a[2]) < m          # some change, not all


@pytest.mark.parametrize("case", ["plain", "ties", "near", "nan", "walls", "tiny"])
def test_the_largest_ratios_of_the_health_checks_are_the_same_in_both_backends(case):
    """The pair and disc numpy's argmax picks (the first largest; the first NaN) and the
    same ratio to the bit."""
    rng = np.random.default_rng(3)
    n, m = 300, 900
    radius = rng.uniform(0.5, 1.5, n + 2)
    if case == "walls":
        radius[n:] = np.inf
    i, j = np.sort(rng.integers(0, n + 2 if case == "walls" else n, (2, m)), axis=0)
    dn0, dz, d = rng.normal(0, 1, m), rng.normal(0, 1, (m, 2)), rng.normal(0, 1, (n, 4))
    if case == "ties":
        dn0[[5, 700]] = dn0.max() + 10.0
        dz[[5, 700], 0] = 0.0
        i[700], j[700] = i[5], j[5]                 # the same ratio twice: the first counts
        radius[200] = radius[7]
        d[[7, 200], :2] = 50.0
    if case == "near":           # moves an ulp apart: the compiled kernel's first pass on
        d[[7, 200], :2] = 50.0   # squares must not decide between them (hypot does)
        d[200, 0] = np.nextafter(50.0, 100.0)
        radius[200] = radius[7]
    if case == "tiny":           # squares below the underflow
        d *= 1e-160
    if case == "nan":
        dz[[300, 400], 0] = np.nan
        d[[9, 100], 1] = np.nan
    pair = [mod.largest_overlap(dn0, dz, i, j, radius) for mod in (numba_kernels, numpy_kernels)]
    disc = [mod.largest_move(d, radius[:n]) for mod in (numba_kernels, numpy_kernels)]
    for a, b in (pair, disc):
        assert a[0] == b[0]
        np.testing.assert_array_equal(a[1], b[1])
    if case == "ties":
        assert pair[0][0] == 5 and disc[0][0] == 7
    if case == "nan":
        assert pair[0][0] == 300 and disc[0][0] == 9


@pytest.mark.parametrize("beta, gamma", [(0.5, 1.0), (0.25, 0.5), (0.3025, 0.6)])
def test_the_disc_update_is_the_same_in_both_backends(beta, gamma):
    """Newmark's update and the position update: the same operations in the same order,
    so the same bits (shi, the trapezoidal rule, a Bossak-like pair)."""
    rng = np.random.default_rng(5)
    d, v0, a0 = (rng.normal(0, 1, (500, 4)) for _ in range(3))
    for a, b in zip(numba_kernels.newmark_update(d, v0, a0, 1e-4, beta, gamma),
                    numpy_kernels.newmark_update(d, v0, a0, 1e-4, beta, gamma)):
        np.testing.assert_array_equal(a, b)
    discs = [(rng.normal(0, 1, (500, 2)), rng.normal(0, 1, 500), rng.normal(0, 1, 500)) for _ in range(2)]
    discs[1] = tuple(x.copy() for x in discs[0])
    numba_kernels.advance_discs(*discs[0], d, 0.05)
    numpy_kernels.advance_discs(*discs[1], d, 0.05)
    for a, b in zip(*discs):
        np.testing.assert_array_equal(a, b)


def test_the_fixed_springs_points_are_the_same_in_both_backends():
    """The springs' current offsets and stretches: numpy's element-wise operations one
    element at a time (cos and sin included), so the same bits, and the offsets are
    ``DiscState.attached_offset``'s; an increment spring (not restoring) has no stretch."""
    rng = np.random.default_rng(11)
    s = random_discs(rng, 60)
    s.rotation[:] = rng.normal(0, 2, s.count)
    s.strain[:] = rng.normal(0, 1e-3, s.count)
    disc = rng.integers(0, s.count, 90)
    ref = rng.normal(0, 0.05, (90, 2))
    anchor = s.position[disc] + rng.normal(0, 1e-3, (90, 2))
    restoring = rng.random(90) < 0.7
    a = numba_kernels.spring_points(s.position, s.rotation, s.strain, disc, ref, anchor, restoring)
    b = numpy_kernels.spring_points(s.position, s.rotation, s.strain, disc, ref, anchor, restoring)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    np.testing.assert_array_equal(a[0], s.attached_offset(disc, ref))
    assert np.all(a[1][~restoring] == 0.0) and np.all(a[1][restoring] != 0.0)


def test_the_block_assembly_and_its_norm_are_the_same_in_both_backends():
    """BlockPattern.add's scatter (contributions summed in order, then added): the same
    operations in the same order, so the same bits, on a pattern with repeated blocks
    (pairs sharing discs) and a non-contiguous block view. The matrix's infinity norm sums
    positive terms in numpy's reduceat order, which is not the loop's: within the module's
    64 eps of the sum (it only scales the reported backward error)."""
    from ddaframe.assembly import BlockPattern
    rng = np.random.default_rng(11)
    n = 30
    pairs = random_pairs(rng, n, 80)
    pattern = BlockPattern(n, pairs)
    smap = pattern.scatter_map(np.concatenate([pairs, pairs[:7]]))     # some blocks twice
    local_k = rng.normal(0, 1e8, (smap.shape[0], 8, 8))
    blocks = local_k.reshape(smap.shape[0], 2, 4, 2, 4).transpose(0, 1, 3, 2, 4)
    flat = (smap.reshape(-1, 1) * 16 + np.arange(16)).reshape(-1)
    start = rng.normal(0, 1e4, (pattern.nnzb, 4, 4))
    a, b = start.copy(), start.copy()
    numba_kernels.add_blocks(a, flat, blocks)
    numpy_kernels.add_blocks(b, flat, blocks)
    np.testing.assert_array_equal(a, b)
    compiled = numba_kernels.block_row_abs_sum_max(a, pattern.indptr)
    reference = numpy_kernels.block_row_abs_sum_max(a, pattern.indptr)
    assert abs(compiled - reference) <= 64 * EPS * reference


@pytest.mark.parametrize("seed", range(4))
def test_the_layouts_are_built_alike_in_both_backends(seed):
    """The set-up of a layout (the distinct blocks of a pattern, the reduced system's CSR
    cut): integer work, so the same arrays exactly; on repeated pairs, empty columns and a
    random set of kept unknowns."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 40))
    major = rng.integers(0, n, 300)
    minor = rng.integers(0, n, 300)
    for name in ("csc_order", "distinct_pairs"):
        for out in zip(getattr(numba_kernels, name)(major, minor, n), getattr(numpy_kernels, name)(major, minor, n)):
            np.testing.assert_array_equal(*out)
    pointers, kept, index = numba_kernels.distinct_pairs(major, minor, n)
    rows = np.repeat(np.arange(n), np.diff(pointers))
    np.testing.assert_array_equal(rows[index], major)       # every pair is where it says
    np.testing.assert_array_equal(kept[index], minor)
    blocks = np.unique(rng.integers(0, n, (60, 2)), axis=0)
    free = np.flatnonzero(rng.random(4 * n) < 0.7)
    inverse = np.full(4 * n, -1, dtype=np.int64)
    inverse[free] = np.arange(free.shape[0])
    for out in zip(numba_kernels.reduced_layout(blocks[:, 0], blocks[:, 1], inverse, free.shape[0]),
                   numpy_kernels.reduced_layout(blocks[:, 0], blocks[:, 1], inverse, free.shape[0])):
        np.testing.assert_array_equal(*out)


def test_contact_blocks_are_assembled_alike_and_open_contacts_add_nothing():
    # the compiled kernel forms U^T C U entry by entry (two products, then two), numpy by
    # two batched matrix products (perhaps fused multiply-adds): each entry of a contact's
    # block is a sum of 4 products, added to the others of its block entry; so the two
    # assemblies differ by at most gamma_k |U|^T |C| |U| summed (Higham 3.5), k = 4 + the
    # contributions of an entry (here at most 3), taken as 16
    from ddaframe.assembly import BlockPattern
    rng = np.random.default_rng(5)
    n = 30
    pairs = random_pairs(rng, n, 80)
    pattern = BlockPattern(n, pairs)
    smap = pattern.scatter_map(pairs)
    flat = (smap.reshape(-1, 1) * 16 + np.arange(16)).reshape(-1)
    m = pairs.shape[0]
    u = rng.normal(size=(m, 2, 8))
    c = rng.normal(0, 1e8, (m, 2, 2))
    c = c + np.swapaxes(c, 1, 2)
    c[rng.random(m) < 0.4] = 0.0                      # open contacts
    a, b = pattern.zeros(), pattern.zeros()
    numba_kernels.add_frame_blocks(a, flat, u, c)
    numpy_kernels.add_frame_blocks(b, flat, u, c)
    size = pattern.zeros()
    numpy_kernels.add_frame_blocks(size, flat, np.abs(u), np.abs(c))
    gamma = 16 * EPS / (1 - 16 * EPS)
    assert np.all(np.abs(a - b) <= gamma * size)
    assert np.array_equal(a == 0.0, size == 0.0)      # nothing where only open contacts are
    closed = np.zeros_like(c)                         # every contact open: nothing at all
    for kern in (numba_kernels, numpy_kernels):
        z = pattern.zeros()
        kern.add_frame_blocks(z, flat, u, closed)
        assert not z.any()


def test_both_backends_offer_the_same_kernels():
    def public(mod):
        return {k for k, v in vars(mod).items() if callable(v) and not k.startswith("_")
                and getattr(v, "__module__", "") == mod.__name__}
    assert public(numba_kernels) == public(numpy_kernels)


def test_the_frame_product_is_the_assembled_contact_matrix():
    """U^T C U x applied matrix-free equals the assembled 8x8 blocks times x."""
    rng, s, topo, g, c = _random_frame(3)
    x = rng.normal(0, 1, 4 * s.count)
    k = np.einsum("mai,mab,mbj->mij", g.U, c, g.U)
    expected = np.zeros(4 * s.count)
    np.add.at(expected, topo.dofs.ravel(), np.einsum("mij,mj->mi", k, x[topo.dofs]).ravel())
    for mod in (numba_kernels, numpy_kernels):
        out = np.zeros(4 * s.count)
        mod.frame_product(topo, g, c, x, out)
        _close(out, expected, np.abs(k).sum(axis=2).max() * np.abs(x).max())


def _trajectory(kern: str, solver: str, skin=None) -> np.ndarray:
    kernels.use(kern)
    scene = rockfall_scene(300, STEPS, solver=solver)
    if skin is not None:
        scene["contact"]["detection"] = {"skin": skin}
    m = Model.from_dict(scene).run()
    assert m.last_stats.closed > 100 and m.last_stats.slipping > 0   # a non-trivial run
    s = m.state
    return np.concatenate([s.position.ravel(), s.rate.ravel(), s.strain, s.rotation])


def _rel(a, b):
    return float(np.abs(a - b).max() / np.abs(b).max())


def test_compiled_and_numpy_paths_give_the_same_trajectory():
    ref = _trajectory("numpy", "direct")
    assert _rel(_trajectory("numba", "direct"), ref) <= STEPS * 100 * EPS


@pytest.mark.parametrize("solver", ["cg", "auto"])
def test_cg_and_auto_follow_the_direct_solver_within_the_cg_tolerance(solver):
    ref = _trajectory("numba", "direct")
    assert _rel(_trajectory("numba", solver), ref) <= STEPS * 1e-10


def test_the_verlet_skin_does_not_change_the_trajectory():
    ref = _trajectory("numba", "auto")
    assert _rel(_trajectory("numba", "auto", skin=0.0), ref) <= STEPS * 100 * EPS


def _small_system(seed: int, parts: int):
    """A step system on a random frame: a dominant diagonal, symmetric contact-frame C and
    ``parts`` local block terms (springs on single discs, 8x8 blocks on pairs)."""
    from ddaframe.system import Frame, LocalBlocks, StepSystem
    rng, s, topo, g, c = _random_frame(seed)
    c = c @ np.swapaxes(c, 1, 2) / 1e4            # positive semi-definite; open ones stay 0
    n = s.count
    local = []
    for width in (1, 2)[:parts]:
        ents = rng.integers(0, n, (7, width))
        a = rng.normal(0, 1e3, (7, 4 * width, 4 * width))
        local.append(LocalBlocks(ents, a @ np.swapaxes(a, 1, 2)))
    kdiag = rng.uniform(1e6, 2e6, 4 * n)
    return rng, StepSystem(n, kdiag, rng.normal(0, 1, (n, 4)), Frame(topo, g, c), tuple(local),
                           mass=kdiag)


@pytest.mark.parametrize("parts", [0, 1, 2])
@pytest.mark.parametrize("cap", [100, 2])
@pytest.mark.parametrize("reduced", [False, True])
def test_the_one_call_conjugate_gradients_are_pcg_bit_for_bit(parts, cap, reduced):
    """numba's ``small_pcg`` calls the same compiled pieces as ``solvers.pcg`` with the
    compiled kernels, in the same order: x, the iterations, convergence and the true
    residual are equal to the bit (``cap`` 2: the run that stops at its cap; ``reduced``:
    on the free unknowns of a constraint, rigid discs' strains and a moved disc)."""
    from ddaframe.constraints import Constraint
    from ddaframe.solvers import pcg
    rng, system = _small_system(parts, parts)
    kernels.use("numba")
    free = None
    if reduced:
        n = system.n
        index = np.concatenate([4 * np.arange(0, n, 3) + 3, [4, 5, 6]])
        value = np.concatenate([np.zeros(len(index) - 3), [1e-3, -2e-3, 0.0]])
        system = Constraint(n, n, index, value).reduce(system)
        free = system.free
    b = system.rhs.reshape(-1)
    x0 = rng.normal(0, 1e-6, b.shape[0])
    inv = 1.0 / system.diagonal_entries
    x, its, ok = pcg(system.matvec, b, x0, inv, 1e-12, cap)
    fx, fits, fok, residual, measures = numba_kernels.small_pcg(system.kernel_operator, b, x0,
                                                                inv, 1e-12, cap, free)
    assert (fits, fok) == (its, ok) and ok == (cap == 100)
    r = system.matvec(x) - b
    assert np.array_equal(fx, x) and np.array_equal(residual, r)
    dot = numba_kernels.dot
    assert measures == (dot(r, r), dot(b, b), np.abs(x).max(), np.abs(b).max(), np.abs(r).max(),
                        system.norm_inf_bound(), True)
    assert numpy_kernels.small_pcg(system.kernel_operator, b, x0, inv, 1e-12, cap, free) is None


def test_a_reduced_system_without_free_unknowns_writes_nothing_past_its_empty_vectors():
    """Every unknown prescribed leaves a reduced system of size 0. Its product read the
    empty list of free unknowns as "no constraint" and wrote K x of every unknown into the
    empty y: past the end of the array (glibc aborted 3 runs of 4 of two rigid discs both
    under prescribed motion). Here y is an empty view at the start of a buffer, so a write
    past its end shows in the buffer."""
    from ddaframe.constraints import Constraint
    _, system = _small_system(2, 2)
    n = system.n
    reduced = Constraint(n, n, np.arange(4 * n), np.zeros(4 * n)).reduce(system)
    assert reduced.free.shape == (0,)
    pieces = reduced.kernel_operator()
    buffer = np.full(4 * n + 8, 7.0)
    x, y = np.zeros(0), buffer[:0]
    full_x, full_y = np.empty(4 * n), np.empty(4 * n)
    numba_kernels._free_product(*pieces[:7], True, reduced.free, x, y, full_x, full_y)
    assert np.all(buffer == 7.0)


def test_two_rigid_discs_whose_every_unknown_is_prescribed_run_as_under_numpy():
    """The scene of the test above: two rigid discs in contact, both moved (their rotation
    held), so that no unknown is left free; under the compiled kernels as under numpy's."""
    scene = {"time": {"dt": 1e-4, "steps": 50}, "integrator": "trapezoidal",
             "materials": {"A": {"density": 2.0, "young": 1e6, "poisson": 0.3, "rigid": True}},
             "discs": [{"center": [10.0, 5.0], "radius": 0.5, "material": "A"},
                       {"center": [10.996, 5.0], "radius": 0.5, "material": "A"}],
             "prescribed_motion": [{"disc": 0, "velocity": [0.0, 0.01]}, {"disc": 1, "velocity": [0.0, 0.0]}],
             "health": {"max_initial_overlap": 0.02},
             "contact": {"normal": {"stiffness": 1e4}, "shear": {"friction": 10.0}}}
    ends = []
    for kern in ("numba", "numpy"):
        kernels.use(kern)
        model = Model.from_dict(scene)
        model.run()
        ends.append((model.state.position.copy(), model.contacts.shear_force.copy()))
    assert np.array_equal(ends[0][0], ends[1][0])
    assert ends[0][0][0, 1] == pytest.approx(5.0 + 50 * 1e-4 * 0.01, rel=1e-12)
    assert np.array_equal(ends[0][1], ends[1][1])
    assert ends[0][1][0] < 0.0          # the moved disc drags the other along


@pytest.mark.parametrize("kern, threads", [("numba", 1), ("numba", 2), ("numpy", 1)])
def test_a_frame_mostly_open_gives_its_products_on_its_closed_contacts_to_the_bit(kern, threads):
    """``Frame.products``: a long list (``COMPACT_FROM`` contacts or more) with at most a
    quarter of its C nonzero keeps those contacts alone, in order; the product, diagonal and
    row-sum bound are then those of the whole frame to the bit (the open contacts add
    nothing and the others are added in the same order). A frame with more closed contacts
    is kept whole. (The numpy kernels run on one thread.)"""
    from ddaframe.system import COMPACT_FROM, Frame, StepSystem
    from ddaframe.kernels.numba_kernels import PARALLEL_CONTACTS
    rng = np.random.default_rng(11)
    n = 20000
    s = random_discs(rng, n)
    keys = np.unique(rng.integers(0, n, (2 * PARALLEL_CONTACTS + 2000, 2)) @ np.array([n, 1]))
    i, j = keys // n, keys % n
    i, j = i[i < j], j[i < j]
    topo = PairTopology(n, i, j)
    m = topo.count
    # (the case: a long list, whose whole passes run on the pool at 2 threads)
    assert m >= max(COMPACT_FROM, PARALLEL_CONTACTS)
    kernels.use(kern)
    k = kernels.active()
    before = numba_kernels.threads()
    numba_kernels.set_threads(threads)
    try:
        g = contact_geometry(s.position, s.radius, s.strain, s.length, i, j)
        x = rng.normal(0, 1, 4 * n)
        kdiag = rng.uniform(1e6, 2e6, 4 * n)
        for share, compact in ((0.1, True), (0.5, False)):
            c = rng.normal(0, 1e4, (m, 2, 2))
            c[rng.random(m) >= share] = 0.0
            frame = Frame(topo, g, c)
            assert (frame.products is not frame) == compact
            if compact:
                closed = np.abs(c).sum(axis=(1, 2)) > 0
                assert np.array_equal(frame.products.topology.pairs, topo.pairs[closed])
            system = StepSystem(n, kdiag, np.zeros((n, 4)), frame)
            product, diagonal, rows = k.diagonal_product(kdiag, x), k.copy(kdiag), np.abs(kdiag)
            k.frame_product(topo, g, c, x, product)              # the whole list's passes
            k.frame_diagonal(topo, g, c, diagonal)
            k.frame_abs_row_sums(topo, g, c, rows)
            assert np.array_equal(system.matvec(x), product)
            assert np.array_equal(system.diagonal(), diagonal)
            assert system.norm_inf_bound() == k.largest_abs(rows)
            # a frame is freed when its system goes, without the cycle collector: one that kept
            # itself as its products held its arrays until a collection (the 160,000-disc bed's
            # peak went from 470 to 1,800 MB over three runs where the frames were kept whole)
            import gc
            import weakref
            gone = weakref.ref(frame)
            gc.disable()
            try:
                del system, frame
                assert gone() is None
            finally:
                gc.enable()
    finally:
        numba_kernels.set_threads(before)


@pytest.mark.parametrize("n", [100, 9000, 300_000])
def test_the_energy_sums_are_numpys_on_short_arrays_and_the_same_for_every_thread_count(n):
    """``total`` and ``gravity_energy``: up to BLOCK entries numpy's own sums (the bits of
    earlier releases); longer, fixed blocks summed in order, the same for 1 and 2 threads
    and within the summation bound n eps sum |x| of numpy's (Higham 4.2, for any order)."""
    rng = np.random.default_rng(n)
    x = rng.normal(0, 1, n)
    mass = rng.uniform(1, 2, n)
    p, p0 = rng.normal(0, 1, (n, 2)), rng.normal(0, 1, (n, 2))
    g = np.array([0.3, -9.8])
    sums = []
    before = numba_kernels.threads()
    try:
        for threads in (1, 2):
            numba_kernels.set_threads(threads)
            sums.append((numba_kernels.total(x), numba_kernels.gravity_energy(mass, p, p0, g)))
    finally:
        numba_kernels.set_threads(before)
    assert sums[0] == sums[1]
    reference = (numpy_kernels.total(x), numpy_kernels.gravity_energy(mass, p, p0, g))
    terms = (np.abs(x).sum(), np.abs(mass * ((p - p0) @ g)).sum() + np.abs(mass[:, None] * (p - p0) * g).sum())
    for got, want, size in zip(sums[0], reference, terms):
        if n <= numba_kernels.BLOCK:
            assert got == want
        else:
            assert abs(got - want) <= 2 * n * EPS * size
