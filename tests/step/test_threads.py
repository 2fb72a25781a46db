"""The compiled kernels give the same numbers, to the bit, for every thread count.

The claim (ddaframe/kernels/numba_kernels.py) rests on two constructions, each tested
here on its own and then on a whole trajectory:

* the scatters over contacts run on runs of whole discs (kernels/chunks.py), each run
  adding first the contacts of earlier runs that reach its discs, then its own, so every
  unknown gets its terms in the order of the one-thread loop: the run plan is checked
  against its definition, and the threaded kernels against the plain loops for 2 to 8
  runs (whatever the pool's size: the run split, not the thread count, decides the order);
* the vector reductions of conjugate gradients sum fixed blocks, then the blocks in
  order: checked for the pool's size against one thread;
* the largest-value searches (the search margin, the rebuild test, the health checks) take
  each run's largest (the first of equal ones, or its first NaN) and then the runs' in
  order: checked for 2 to 8 runs against one, with ties and NaN.

Needs numba (the ``test`` extra). Equality is exact (assert_array_equal): no tolerance.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import pool_threads, run_cli, small_scene, write_scene
from ddaframe import kernels
from ddaframe.contact.geometry import contact_geometry
from ddaframe.contact.topology import PairTopology
from ddaframe.kernels import numba_kernels
from ddaframe.kernels.chunks import plan
from ddaframe.model import Model
from ddaframe.testing import random_discs
from ddaframe_validation.bench.scene import rockfall_scene


@pytest.fixture(autouse=True)
def _restore():
    before = kernels.active()
    yield
    kernels.use(before.NAME)
    kernels.set_threads(None)


def _pairs(rng, n: int, m: int, walls: int = 0):
    """Sorted candidate pairs i < j of n discs plus ``walls`` wall bodies (j >= n), with a
    few discs of many contacts (a rock), as the contact stage lists them."""
    a = rng.integers(0, n, m)
    b = np.where(rng.random(m) < 0.2, rng.integers(0, n + walls, m), a + rng.integers(1, 12, m))
    b[0:8] = 5 + np.arange(8)                     # disc 0... a hub
    a[0:8] = 0
    i, j = np.minimum(a, b), np.maximum(a, b)
    keep = (i < j) & (j < n + walls) & (i < n)
    keys = np.unique(i[keep] * (n + walls) + j[keep])
    return keys // (n + walls), keys % (n + walls)


@pytest.mark.parametrize("parts", [2, 3, 5, 8])
@pytest.mark.parametrize("walls", [0, 3])
def test_the_run_plan_cuts_at_disc_boundaries_and_lists_every_reach(parts, walls):
    rng = np.random.default_rng(parts + 10 * walls)
    n = 60
    i, j = _pairs(rng, n, 300, walls)
    bodies = n + walls
    r = plan(i, j, bodies, parts)
    m = i.shape[0]
    assert r.cstart[0] == 0 and r.cstart[-1] == m and np.all(np.diff(r.cstart) >= 0)
    assert r.first[0] == 0 and r.first[-1] == bodies and np.all(np.diff(r.first) >= 0)
    own = np.searchsorted(r.cstart, np.arange(m), side="right") - 1
    assert np.all((r.first[own] <= i) & (i < r.first[own + 1]))       # i side: always its own run
    reach = np.searchsorted(r.first, j, side="right") - 1
    assert np.all((r.first[reach] <= j) & (j < r.first[reach + 1]))
    expected = [np.flatnonzero((reach == u) & (own != u)) for u in range(parts)]   # in contact order
    got = [r.dlist[r.dptr[u]:r.dptr[u + 1]] for u in range(parts)]
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(g, e)
    assert sum(len(e) for e in expected) > 0          # the case is not trivial: some contacts reach on


def test_an_unsorted_list_gets_one_run():
    r = plan(np.array([3, 1]), np.array([4, 2]), 5, 4)
    assert list(r.cstart) == [0, 2] and list(r.first) == [0, 5] and r.dlist.size == 0


def _frame(seed: int, walls: int = 0):
    rng = np.random.default_rng(seed)
    n = 80
    s = random_discs(rng, n + walls)
    i, j = _pairs(rng, n, 400, walls)
    topo = PairTopology(n + walls, i, j)
    g = contact_geometry(s.position, s.radius, s.strain, s.length, i, j)
    c = rng.normal(0, 1e4, (topo.count, 2, 2))
    c[rng.random(topo.count) < 0.3] = 0.0            # open contacts
    return rng, topo, g, c


@pytest.mark.parametrize("parts", [2, 3, 8])
@pytest.mark.parametrize("walls", [0, 4])
def test_threaded_scatters_add_in_the_one_thread_order(parts, walls):
    rng, topo, g, c = _frame(parts + walls, walls)
    kernels.use("numba")
    runs = plan(topo.i, topo.j, topo.n, parts)
    size = 4 * topo.n
    x, y0 = rng.normal(0, 1, size), rng.normal(0, 1, size)
    f = rng.normal(0, 1, (topo.count, 2))
    f[rng.random(topo.count) < 0.3] = 0.0
    local = rng.normal(0, 1, (topo.count, 8))
    frame = (topo.dofs, g.normal, g.arms)
    cases = {"frame_product": (*frame, c, x), "frame_diagonal": (*frame, c),
             "frame_abs_row_sums": (*frame, c), "frame_loads": (*frame, f), "scatter_pairs": (topo.dofs, local)}
    for name, args in cases.items():
        loop, threaded = getattr(numba_kernels, "_" + name)
        a, b = y0.copy(), y0.copy()
        loop(*args, a)
        threaded(*args, b, *runs)
        np.testing.assert_array_equal(b, a, err_msg=name)


def test_block_reductions_are_the_same_for_every_thread_count():
    kernels.use("numba")
    rng = np.random.default_rng(7)
    n = numba_kernels.PARALLEL_ENTRIES + 3 * numba_kernels.BLOCK + 17     # on the pool, in 20 blocks
    vecs = [rng.normal(0, 1, n) for _ in range(5)]
    vecs[4] = np.abs(vecs[4])
    out = {}
    for t in (1, pool_threads()):
        kernels.set_threads(t)
        v = [a.copy() for a in vecs]
        rr = numba_kernels.cg_update(v[0], v[1], v[2], v[3], v[4], 0.3)
        numba_kernels.cg_direction(v[2], v[1], v[4], 0.7)
        out[t] = (rr, numba_kernels.dot(v[0], v[3]), v)
    first = out[1]
    for rr, d, v in out.values():
        assert rr == first[0] and d == first[1]
        for a, b in zip(v, first[2]):
            np.testing.assert_array_equal(a, b)
    # the block sums are a dot product: within n eps sum |a b| of numpy's (Higham's bound
    # for any summation order)
    a, b = first[2][0], vecs[3]
    assert abs(first[1] - float(a @ b)) <= n * np.finfo(float).eps * float(np.abs(a) @ np.abs(b))
    # up to one block: numpy's own dot (the sums of earlier releases)
    short = vecs[0][:numba_kernels.BLOCK]
    assert numba_kernels.dot(short, short) == float(short @ short)


def test_the_disc_updates_are_the_same_on_the_pool():
    """Newmark's update and the position update, per disc, above the pool's threshold."""
    kernels.use("numba")
    rng = np.random.default_rng(8)
    n = numba_kernels.PARALLEL_ENTRIES // 4 + 5
    d, v0, a0 = (rng.normal(0, 1, (n, 4)) for _ in range(3))
    start = (rng.normal(0, 1, (n, 2)), rng.normal(0, 1, n), rng.normal(0, 1, n))
    out = {}
    for t in (1, pool_threads()):
        kernels.set_threads(t)
        discs = tuple(x.copy() for x in start)
        numba_kernels.advance_discs(*discs, d, 0.05)
        out[t] = (*numba_kernels.newmark_update(d, v0, a0, 1e-4, 0.25, 0.5), *discs)
    for v in out.values():
        for a, b in zip(v, out[1]):
            np.testing.assert_array_equal(a, b)


def _end_state(threads: int, parts, monkeypatch) -> np.ndarray:
    kernels.use("numba")
    kernels.set_threads(threads)
    if parts is not None:     # every contact loop split into ``parts`` runs, even a small one
        monkeypatch.setattr(numba_kernels, "_parts", lambda size: parts if numba_kernels._pool() else 1)
    m = Model.from_dict(rockfall_scene(300, 120, solver="auto")).run()
    assert m.last_stats.closed > 100 and m.last_stats.slipping > 0   # a non-trivial run
    monkeypatch.undo()
    s = m.state
    return np.concatenate([s.position.ravel(), s.rate.ravel(), s.strain, s.rotation])


def test_a_trajectory_is_the_same_to_the_bit_on_the_pool(monkeypatch):
    pool = pool_threads()
    one = _end_state(1, None, monkeypatch)
    np.testing.assert_array_equal(_end_state(pool, 3, monkeypatch), one)


def test_bad_thread_counts_are_refused_and_change_nothing():
    kernels.use("numba")
    before = kernels.set_threads(1)
    pool = numba_kernels.pool_size()
    for bad, text in ((0, "threads: 0 is not allowed; allowed: a whole number >= 1"),
                      ("2", "threads: '2' is not allowed"), (True, "threads: True is not allowed"),
                      (pool + 1, f"threads: {pool + 1} is more than this process can run; allowed: 1 to {pool}")):
        with pytest.raises(kernels.ThreadsError, match=text.replace("(", r"\(")):
            kernels.set_threads(bad)
        assert kernels.threads() == before
    kernels.use("numpy")
    with pytest.raises(kernels.ThreadsError, match="threads: 2 needs the compiled kernels"):
        kernels.set_threads(2)
    assert kernels.threads() == 1


def test_the_cli_takes_a_thread_count_and_refuses_a_bad_one(tmp_path):
    scene = write_scene(tmp_path, small_scene())
    bad = run_cli("run", scene, "--out", tmp_path / "bad", "--threads", "0", "--quiet")
    assert bad.returncode == 2 and not (tmp_path / "bad").exists()
    assert bad.stderr.strip().splitlines() == [
        "ddaframe: error: --threads: 0 is not allowed; allowed: a whole number >= 1"]
    ok = run_cli("run", scene, "--out", tmp_path / "ok", "--threads", "1", "--quiet")
    assert ok.returncode == 0, ok.stderr
    import json
    assert json.loads((tmp_path / "ok" / "summary.json").read_text())["threads"] == 1


@pytest.mark.parametrize("env, expected", [({"OMP_NUM_THREADS": "1"}, 1), ({"NUMBA_NUM_THREADS": "1"}, 1),
                                           ({"NUMBA_NUM_THREADS": "1", "OMP_NUM_THREADS": "4"}, 1)])
def test_the_default_count_follows_the_usual_variables(env, expected):
    import os
    import subprocess
    import sys
    clean = {k: v for k, v in os.environ.items() if k not in ("OMP_NUM_THREADS", "NUMBA_NUM_THREADS")}
    proc = subprocess.run([sys.executable, "-c", "from ddaframe import kernels; kernels.use('numba'); "
                           "print(kernels.threads())"], capture_output=True, text=True, timeout=120,
                          env={**clean, **env})
    assert proc.returncode == 0, proc.stderr
    assert int(proc.stdout.strip()) == expected


def test_a_small_scene_does_not_start_the_pool():
    """Numba's pool starts at the first loop that runs on it (a few MB and threads that a
    small scene never needs)."""
    import subprocess
    import sys
    code = ("from ddaframe import kernels; from ddaframe.kernels import numba_kernels as nk; "
            "from ddaframe.model import Model; from ddaframe_validation.bench.scene import rockfall_scene; "
            "kernels.use('numba'); kernels.set_threads(nk.pool_size()); "
            "Model.from_dict(rockfall_scene(300, 5)).run(); print(nk._pool_threads)")
    # (the child inherits the suite's pool of at least 2, tests/conftest.py: with one thread
    # no loop could go to the pool, and the test could not fail)
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[-1] == "0"


def _searches(rng, n: int, ties: bool, nan: bool):
    """Inputs of the four searches over n discs and n contacts."""
    rate = rng.normal(0, 1, (n, 4))
    position, position0 = rng.normal(0, 1, (n, 2)), rng.normal(0, 1, (n, 2))
    radius, radius0 = rng.uniform(0.5, 1.0, n), rng.uniform(0.5, 1.0, n)
    d = rng.normal(0, 1, (n, 4))
    dn0, dz = rng.normal(0, 1, n), rng.normal(0, 1, (n, 2))
    i, j = rng.integers(0, n, n), rng.integers(0, n, n)
    if ties:         # the largest value at several places, in different runs
        rate[3, :2] = d[3, :2] = position[3] = 1e3
        at = [3, n // 2, n - 2]
        for a in (rate, position, position0, d, dz):
            a[at] = a[3]
        radius[at] = radius0[at] = radius[3]
        dn0[at], i[at], j[at] = 1e3, 0, 1
    if nan:
        for a in (rate, position, d, dz):
            a[n // 3, 0] = np.nan
        dn0[2 * n // 3] = np.nan
    return rate, position, position0, radius, radius0, d, dn0, dz, i, j


@pytest.mark.parametrize("parts", [2, 3, 5, 8])
@pytest.mark.parametrize("case", ["plain", "ties", "nan"])
def test_the_largest_value_searches_are_the_same_for_every_run_split(parts, case):
    rng = np.random.default_rng(parts)
    rate, position, position0, radius, radius0, d, dn0, dz, i, j = _searches(
        rng, 1000, case == "ties", case == "nan")
    k = numba_kernels
    for one, many in [(k._max_speed[0](rate, radius, 0.7, 1), k._max_speed[1](rate, radius, 0.7, parts)),
                      (k._largest_two_moves[0](position, position0, radius, radius0, 1),
                       k._largest_two_moves[1](position, position0, radius, radius0, parts))]:
        np.testing.assert_array_equal(one, many)
    for one, many in [(k._largest_overlap[0](dn0, dz, i, j, radius, 1),
                       k._largest_overlap[1](dn0, dz, i, j, radius, parts)),
                      (k._largest_move[0](d, radius, 1), k._largest_move[1](d, radius, parts))]:
        assert one[0] == many[0]
        np.testing.assert_array_equal(one[1], many[1])
    if case == "ties":               # the first of the equal largest, as numpy's argmax
        assert k._largest_overlap[1](dn0, dz, i, j, radius, parts)[0] == 3
        assert k._largest_move[1](d, radius, parts)[0] == 3


@pytest.mark.parametrize("case", ["plain", "nan"])
def test_the_solvers_vector_passes_on_the_pool_are_numpys(case):
    """The long vectors' element-wise passes of the solvers (differences, the inverse
    diagonal and its test) give numpy's bits."""
    rng = np.random.default_rng(3)
    a, b = rng.normal(0, 1, 5000), rng.uniform(0.5, 2.0, 5000)
    if case == "nan":
        a[3000] = np.nan
    k = numba_kernels
    out = np.empty_like(a)
    k._difference(a, b, out)
    np.testing.assert_array_equal(out, a - b)
    assert k._positive_inverse(b, out) and np.array_equal(out, 1.0 / b)
    for bad in (0.0, -1.0, np.inf, np.nan):          # refused, as numpy's min/max test refuses
        c = b.copy()
        c[4000] = bad
        assert not k._positive_inverse(c, out)
        assert numba_kernels.positive_inverse(c) is None


@pytest.mark.parametrize("predicting", [False, True])
def test_the_linear_laws_kernels_on_the_pool_are_numpys(predicting, monkeypatch):
    """The normal spring's judgement, response and force, the two linear laws' contact-frame
    terms, the friction force, the predictor and the finiteness test, element by element
    on the pool: numpy's bits (touching contacts, locked ones, per-contact stiffnesses,
    NaN, a contact pulled apart)."""
    from ddaframe.kernels import numpy_kernels
    rng = np.random.default_rng(4)
    m = 3000
    distance = rng.uniform(0.09, 0.11, m)
    dn0 = rng.normal(0, 1e-3, m)
    dn0[:300] = rng.normal(0, 1e-12, 300)            # touching to within the band
    dz = rng.normal(0, 1e-3, (m, 2))
    dz[:300] = rng.normal(0, 1e-13, (300, 2))
    dz[5, 0] = np.nan
    locked, closed, judged_open, slipping = (rng.random(m) < p for p in (0.1, 0.5, 0.2, 0.3))
    kp, sign = rng.uniform(1.0, 2.0, m), np.where(rng.random(m) < 0.5, -1.0, 1.0)
    # the pool's forms on a scene's worth of contacts, whatever their count and the pool's size
    monkeypatch.setattr(numba_kernels, "_parts", lambda size: 3)
    for stiffness in (kp, 1.5):
        a = numba_kernels.normal_judge(dn0, dz, distance, 1e-10, locked, closed, judged_open, predicting)
        b = numpy_kernels.normal_judge(dn0, dz, distance, 1e-10, locked, closed, judged_open, predicting)
        for x, y in zip(a, b):
            assert (x is None) == (y is None)
            if x is not None:
                np.testing.assert_array_equal(x, y)
        touching = b[2]
        for x, y in zip(numba_kernels.normal_response(stiffness, closed, touching, dn0),
                        numpy_kernels.normal_response(stiffness, closed, touching, dn0)):
            np.testing.assert_array_equal(x, y)
        _, force0, tangent = numpy_kernels.normal_response(stiffness, closed, touching, dn0)
        c0, f0 = rng.normal(0, 1, (m, 2, 2)), rng.normal(0, 1, (m, 2))     # the earlier laws' sums
        outs = []
        for mod in (numba_kernels, numpy_kernels):
            c, f = c0.copy(), f0.copy()
            mod.add_normal_frame(stiffness, closed, dn0, c, f)
            mod.add_slip_stick_frame(stiffness, 0.5, 0.5, closed, slipping, sign, force0, tangent, c, f)
            outs.append((c, f))
        for x, y in zip(*outs):
            np.testing.assert_array_equal(x, y)
        np.testing.assert_array_equal(numba_kernels.normal_force(stiffness, closed, dn0, dz),
                                      numpy_kernels.normal_force(stiffness, closed, dn0, dz))
        force0[7] = -force0[7] - 1.0              # a contact pulled apart: no friction
        np.testing.assert_array_equal(
            numba_kernels.friction_force(stiffness, 0.25, closed, slipping, sign, force0, tangent, dz),
            numpy_kernels.friction_force(stiffness, 0.25, closed, slipping, sign, force0, tangent, dz))
    rate, accel = rng.normal(0, 1, (m, 4)), rng.normal(0, 1, (m, 4))
    np.testing.assert_array_equal(numba_kernels._count_non_finite(rate.reshape(-1)), 0)
    rate[11, 2] = np.inf
    assert not numba_kernels.all_finite(rate) and numba_kernels._count_non_finite(rate.reshape(-1)) == 1
    out = np.empty_like(rate)
    numba_kernels._predicted_increments(rate, accel, 1e-4, 0.5 * 1e-4 * 1e-4, out)
    np.testing.assert_array_equal(out, numpy_kernels.predicted_increments(rate, accel, 1e-4))


def test_the_disc_passes_on_the_pool_are_numpys():
    """The inertia term's loads (with and without a0), the kinetic energy's terms, zeros,
    copies, sums and assignments of long arrays and the chattering counts on the pool:
    numpy's bits."""
    from ddaframe.kernels import numpy_kernels
    rng = np.random.default_rng(9)
    n = numba_kernels.PARALLEL_ENTRIES // 4 + 7
    mass, rate, accel = rng.uniform(1, 2, (n, 4)), rng.normal(0, 1, (n, 4)), rng.normal(0, 1, (n, 4))
    kernels.use("numba")
    for t in (1, pool_threads()):
        kernels.set_threads(t)
        for c_accel in (None, 0.75):
            np.testing.assert_array_equal(numba_kernels.inertia_loads(mass, rate, accel, 2e4, c_accel),
                                          numpy_kernels.inertia_loads(mass, rate, accel, 2e4, c_accel))
        np.testing.assert_array_equal(numba_kernels.kinetic_terms(mass, rate), numpy_kernels.kinetic_terms(mass, rate))
        np.testing.assert_array_equal(numba_kernels.zeros((n, 4)), np.zeros((n, 4)))
        np.testing.assert_array_equal(numba_kernels.copy(rate), rate)
        target, flips = rate.copy(), rng.integers(0, 3, 4 * n)
        numba_kernels.add_into(target, accel)
        np.testing.assert_array_equal(target, rate + accel)
        numba_kernels.assign(target, mass)
        np.testing.assert_array_equal(target, mass)
        changed = rng.random(4 * n) < 0.3
        expected = flips + changed
        numba_kernels.count_changes(flips, changed)
        np.testing.assert_array_equal(flips, expected)
        np.testing.assert_array_equal(numba_kernels.at_least(flips, 2), flips >= 2)
    out = np.empty_like(rate)        # the pool's forms themselves, whatever the pool's size
    numba_kernels._inertia_loads(mass, rate, accel, 2e4, 0.75, True, out)
    np.testing.assert_array_equal(out, numpy_kernels.inertia_loads(mass, rate, accel, 2e4, 0.75))
    numba_kernels._kinetic_terms(mass, rate, out)
    np.testing.assert_array_equal(out, mass * rate**2)


@pytest.mark.parametrize("parts", [1, 2, 3, 8])
@pytest.mark.parametrize("bad", [None, np.nan, np.inf, -np.inf])
def test_the_largest_entries_on_the_pool_are_numpys(parts, bad):
    """The solvers' largest |v| and largest quotient (eight running maxima a run, then the
    runs' in order): numpy's maximum, with NaN, infinities, negative zeros and lengths that
    are not multiples of eight; the normal spring's start test and stored energy too."""
    from ddaframe.kernels import numpy_kernels
    rng = np.random.default_rng(parts)
    for n in (0, 5, 1003):
        v, w = rng.normal(0, 1, n), rng.uniform(0.5, 2.0, n)
        if n:
            v[n // 2] = -0.0
            if bad is not None:
                v[n - 1] = bad
        np.testing.assert_array_equal(numba_kernels._largest(v, v, 0.0, False, parts),
                                      numpy_kernels.largest_abs(v))
        np.testing.assert_array_equal(numba_kernels._largest(v, w, 1.0, True, parts),
                                      numpy_kernels.largest_quotient(v, w, 1.0))
    m = 2000
    dn0, distance, force = rng.normal(0, 1e-11, m), rng.uniform(0.09, 0.11, m), rng.normal(0, 1, m)
    out = np.empty(m, dtype=bool)
    numba_kernels._penetrating(dn0, distance, 1e-10, out.view(np.uint8))
    np.testing.assert_array_equal(out, numpy_kernels.penetrating(dn0, distance, 1e-10))
    energy = np.empty(m)
    numba_kernels._spring_energy(force, np.full(m, 3.0), energy)
    np.testing.assert_array_equal(energy, numpy_kernels.spring_energy(force, 3.0))


def test_the_strain_loads_on_the_pool_are_numpys():
    from ddaframe.kernels import numpy_kernels
    rng = np.random.default_rng(12)
    c, eps = rng.uniform(1, 2, 3001), rng.normal(0, 1e-3, 3001)
    out = np.empty((3001, 4))
    numba_kernels._strain_loads(c, eps, 0.05, out)
    np.testing.assert_array_equal(out, numpy_kernels.strain_loads(c, eps, 0.05))
