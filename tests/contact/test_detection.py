"""The Verlet pair list never misses a pair that can touch in the step, and is rebuilt
only when the discs have moved far enough."""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe.contact.detection import VerletList, candidate_pairs
from ddaframe.model import Model


def _gas(seed: int, n: int = 60, skin: float | None = 0.05) -> dict:
    """Discs of radii 0.05-0.15 plus one of 1.0 (a 1:20 ratio, queried on its own) moving
    at up to 5 m/s: many pairs come and go."""
    rng = np.random.default_rng(seed)
    side = int(np.ceil(np.sqrt(n)))
    centers = [[0.4 * (k % side), 0.4 * (k // side)] for k in range(n)]
    discs = [{"center": c, "radius": float(rng.uniform(0.05, 0.15)), "material": "m",
              "velocity": rng.uniform(-5, 5, 2).tolist()} for c in centers]
    discs.append({"center": [0.2 * side, -1.5], "radius": 1.0, "material": "m", "velocity": [0.0, 5.0]})
    detection = {} if skin is None else {"skin": skin}
    return {"time": {"dt": 1e-3, "steps": 1},
            "materials": {"m": {"density": 1.0, "young": 1e4, "poisson": 0.3}},
            "discs": discs,
            "contact": {"normal": {"stiffness": 1e4}, "shear": {"friction": 0.3}, "detection": detection}}


def test_the_list_holds_every_pair_within_the_search_distance():
    """The step's list holds every pair within the search distance (from scratch, with the
    stage's own margin) and, checked without that margin, every pair that overlaps at the
    end of the step (all n (n - 1) / 2 pairs tested): a margin too small for the step's
    motion would miss those."""
    for seed in range(3):
        m = Model.from_dict(_gas(seed))
        stage = m.contact_stage
        touched = set()
        for _ in range(120):
            s = m.state
            margin = stage.margin(s, m.dt)
            i, j = candidate_pairs(s.position, s.current_radius, margin)     # from scratch
            m.step()
            listed = set(stage.current.topology.keys.tolist())
            assert set((i * s.count + j).tolist()) <= listed
            i, j = _brute_force(s.position, s.current_radius, 0.0)           # overlapping now
            assert set((i * s.count + j).tolist()) <= listed, "a pair closed that the step did not list"
            touched |= set(stage.current.topology.keys[stage.closed].tolist())
        assert len(touched) >= 20, "the discs must collide"          # measured 30 to 45 pairs
        # measured 29 to 31 builds in 120 steps: the skin (0.05) lasts a few steps at up to
        # 5 m/s (5 mm a step); every step (120) would mean the list is never kept, 1 never rebuilt
        assert 1 < stage.verlet.builds < 120, "the list must be kept between rebuilds, and rebuilt"


def test_without_a_skin_the_search_distance_alone_finds_every_pair_that_closes():
    """Skin 0: the list is rebuilt each step with the search distance alone, which must
    cover the step's motion; every pair overlapping at the end of a step (all pairs tested)
    was in its list (with the margin less its 4 dt v_max share, some were not)."""
    for seed in range(3):
        m = Model.from_dict(_gas(seed, skin=0.0))
        stage, closing = m.contact_stage, 0
        for _ in range(60):
            s = m.state
            i0, j0 = _brute_force(s.position, s.current_radius, 0.0)
            m.step()
            listed = set(stage.current.topology.keys.tolist())
            i, j = _brute_force(s.position, s.current_radius, 0.0)
            now = set((i * s.count + j).tolist())
            assert now <= listed, sorted(now - listed)
            closing += len(now - set((i0 * s.count + j0).tolist()))
        assert closing >= 10, "pairs must close within the steps"        # (the case under test)


def test_skin_zero_rebuilds_every_step_and_gives_the_same_contacts():
    a, b = Model.from_dict(_gas(0, skin=0.0)), Model.from_dict(_gas(0))
    for _ in range(40):
        a.step()
        b.step()
        ca, cb = a.contacts, b.contacts
        closed_a = {tuple(p) for p, st in zip(ca.pairs.tolist(), ca.state) if st != "open"}
        closed_b = {tuple(p) for p, st in zip(cb.pairs.tolist(), cb.state) if st != "open"}
        assert closed_a == closed_b
    assert a.contact_stage.verlet.builds == 41        # the initial contacts + one per step
    assert b.contact_stage.verlet.builds < 41


def test_the_rebuild_bound_is_the_two_largest_movements():
    v = VerletList(skin=0.1)
    pos = np.zeros((3, 2))
    pos[:, 0] = [0.0, 1.0, 2.0]
    r = np.full(3, 0.4)
    v.pairs(pos, r, 0.05)
    moved = pos.copy()
    moved[0, 0] += 0.03
    moved[2, 0] -= 0.02
    assert np.isclose(v.approach(moved, r), 0.05)
    assert not v.pairs(moved, r, 0.05)[2]             # 0.05 + 0.05 < 0.15: kept
    moved[1, 1] += 0.06                               # two largest: 0.06 + 0.03
    assert v.pairs(moved, r, 0.07)[2]                 # 0.09 + 0.07 >= 0.15: rebuilt


def _brute_force(position, radius, margin):
    """Every pair with gap < margin, by testing all n (n - 1) / 2 pairs."""
    i, j = np.triu_indices(radius.shape[0], 1)
    gap = np.linalg.norm(position[j] - position[i], axis=1) - radius[i] - radius[j]
    return i[gap < margin], j[gap < margin]


@pytest.mark.parametrize("case", ["packing", "big discs", "dense", "sparse", "line", "equal centres"])
def test_both_searches_find_exactly_the_pairs_within_the_margin(case):
    """The compiled cells and the k-d tree give the same sorted pairs as testing every pair:
    a random packing, with big discs (1:20, searched on their own), a margin so wide that
    the cells' first guess of places overflows (about 11 pairs a disc; it guesses 4), a
    box too sparse for cells (the tree then), discs on a line (one row of cells), and
    discs at the same centre."""
    from ddaframe.kernels import numba_kernels, numpy_kernels
    rng = np.random.default_rng(7)
    n = 900
    position = rng.uniform(0.0, 3.0, (n, 2))
    radius = rng.uniform(0.04, 0.06, n)
    margin = 0.02
    if case == "big discs":
        radius[[3, 500, 501]] = 1.0
    if case == "dense":
        margin = 0.12
    if case == "sparse":
        position[:10] *= 1e4
    if case == "line":
        position[:, 1] = 0.0
        position[:, 0] *= 30.0
    if case == "equal centres":
        position[100:110] = position[99]
    expected = _brute_force(position, radius, margin)
    for mod in (numba_kernels, numpy_kernels):
        got = mod.close_pairs(position, radius, margin)
        for a, b in zip(got, expected):
            np.testing.assert_array_equal(a, b)
            assert a.dtype == np.int64
    if case == "dense":
        assert expected[0].shape[0] > 4 * n
