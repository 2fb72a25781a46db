"""Assembly, the open-close iteration and the step solution against independent references.

Needs plugins/cundall_strack installed (pip install -e ./plugins/cundall_strack, part of
the README's test command): the shear-law cases also run its cundall_strack law, found
through its entry point."""
import numpy as np
import pytest

import ddaframe.contact.stage as stage_module
from ddaframe import Model
from ddaframe.assembly import BlockPattern, gather
from ddaframe.system import fixed_system


def pile_scene(policy="open_close", law="shear_contact", steps=30):
    mat = {"density": 2.0, "young": 1e4, "poisson": 0.3}
    return {
        "time": {"dt": 1e-3, "steps": steps}, "gravity": [0.0, -9.8],
        "materials": {"m": mat},
        "discs": [{"row": {"start": [0.0, 0.0], "count": 4, "radius": 0.5, "material": "m", "group": "base"}},
                  {"center": [0.5, 0.86], "radius": 0.5, "material": "m", "velocity": [0.3, -1.0]},
                  {"center": [1.5, 0.87], "radius": 0.5, "material": "m", "angular_velocity": 2.0},
                  {"center": [1.02, 1.74], "radius": 0.5, "material": "m", "strain_rate": 0.01}],
        "contact": {"normal": {"stiffness": 1e4}, "shear": {"law": law, "friction": 0.4},
                    "detection": {"policy": policy}},
        "fixed_springs": [{"group": "base", "stiffness": 1e6}],
        "point_loads": [{"disc": 6, "point": [1.2, 1.74], "force": [0.5, -0.2]}],
        # the upper discs start pressed into their neighbours (up to 1.3 % of a radius) on purpose: the
        # contacts carry force from the first step
        "health": {"max_initial_overlap": 0.05},
    }


def test_block_pattern_scatter_matches_dense_assembly():
    rng = np.random.default_rng(0)
    n = 7
    pairs = np.array([[0, 3], [1, 2], [2, 6], [4, 5]])
    pat = BlockPattern(n, pairs)
    data = pat.zeros()
    dense = np.zeros((4 * n, 4 * n))
    for ents in (np.arange(n)[:, None], pairs, pairs[::-1]):
        k = rng.normal(size=(len(ents), 4 * ents.shape[1], 4 * ents.shape[1]))
        pat.add(data, pat.scatter_map(ents), k)
        for e, ke in zip(ents, k):          # reference: a loop over entities (test only)
            dofs = np.concatenate([4 * d + np.arange(4) for d in e])
            dense[np.ix_(dofs, dofs)] += ke
    np.testing.assert_allclose(pat.matrix(data).toarray(), dense, rtol=1e-14, atol=1e-14)
    with pytest.raises(ValueError):
        pat.scatter_map(np.array([[0, 1]]))          # (0, 1) is not in the pattern


def test_matrices_of_one_pattern_keep_their_own_values_and_free_the_pattern():
    """``matrix`` copies a template kept with the pattern (scipy's constructor runs once): each
    matrix has its own values and is scipy's matrix of them; ``diagonal_data`` puts a
    diagonal on the diagonal blocks; a pattern goes with its last reference."""
    import gc
    import weakref
    rng = np.random.default_rng(1)
    n, pairs = 5, np.array([[0, 1], [1, 4], [2, 3]])
    pat = BlockPattern(n, pairs)
    first, second = rng.normal(size=(2, pat.nnzb, 4, 4))
    a, b = pat.matrix(first), pat.matrix(second)
    assert a.data is first and b.data is second and a.layout is pat and b.layout is pat
    reference = BlockPattern(n, pairs)          # a fresh pattern: scipy's constructor itself
    np.testing.assert_array_equal(a.toarray(), reference.matrix(first).toarray())
    np.testing.assert_array_equal(b.toarray(), reference.matrix(second).toarray())
    x = rng.normal(size=4 * n)
    np.testing.assert_array_equal(b @ x, reference.matrix(second) @ x)
    diagonal = rng.normal(size=4 * n)
    np.testing.assert_array_equal(pat.matrix(pat.diagonal_data(diagonal)).toarray(), np.diag(diagonal))
    # no reference cycle through the template (a cycle kept every fresh model's patterns
    # until the cyclic collector ran, and made the settling bed's first step 0.3 ms slower)
    gone = weakref.ref(pat)
    enabled = gc.isenabled()
    gc.disable()
    try:
        del pat, a, b
        assert gone() is None
    finally:
        if enabled:
            gc.enable()


@pytest.mark.parametrize("law", ["shear_contact", "coulomb_friction", "cundall_strack"])
def test_energy_gradient_equals_assembled_system(law):
    """Sum over terms of -dPi/dD at D (central differences) = F - K D of the assembled system,
    so the step's solution of K D = F is the stationary point of the total energy."""
    m = Model.from_dict(pile_scene(law=law))
    m.step(10)
    assert m.last_stats.closed >= 3
    s, stage, saved = m.state, m.contact_stage, m.state_dict()
    ctx = m.context()
    stage.begin_step(ctx)
    base, _ = fixed_system(s.count, m.step_terms, ctx)
    system = stage.system(base, ctx)
    a, rhs = system.assembled(), system.rhs
    rng = np.random.default_rng(1)
    d = rng.normal(0, 1e-3, (s.count, 4))
    # the matrix-free product is the assembled matrix
    np.testing.assert_allclose(system.matvec(d.reshape(-1)), a @ d.reshape(-1), rtol=0,
                               atol=1e-13 * np.abs(a @ d.reshape(-1)).max())

    def total(dd):
        steps = sum(float(np.sum(t.energy(ctx, gather(dd, t.entities(ctx))))) for t in m.step_terms)
        return steps + float(np.sum(stage.energy(ctx, ctx.contacts.local(dd))))

    h = 1e-4
    grad = np.zeros((s.count, 4))
    for i in range(s.count):            # test-side loop over the unknowns
        for c in range(4):
            e = np.zeros_like(d)
            e[i, c] = h
            grad[i, c] = (total(d + e) - total(d - e)) / (2 * h)
    residual = rhs.reshape(-1) - a @ d.reshape(-1)
    scale = np.abs(rhs).max() + np.abs(a @ d.reshape(-1)).max()
    np.testing.assert_allclose(-grad.reshape(-1), residual, rtol=0, atol=1e-7 * scale)
    m.load_state_dict(saved)


def test_pair_topology_is_kept_while_the_verlet_list_is_unchanged(monkeypatch):
    """Scatter maps (PairTopology) are built once per rebuild of the pair list, not per
    step and not per open-close iteration."""
    built = []
    real = stage_module.PairTopology

    class Counting(real):
        def __init__(self, *a, **k):
            built.append(1)
            super().__init__(*a, **k)

    monkeypatch.setattr(stage_module, "PairTopology", Counting)
    m = Model.from_dict(pile_scene())
    iterations = 0
    for _ in range(20):
        m.step()
        iterations += m.last_stats.contact_iterations
    assert iterations > 20, "the scene must need more than one iteration in some step"
    assert len(built) == m.contact_stage.verlet.builds < 20


def test_open_close_catches_a_contact_inside_the_step_that_the_paper_policy_misses():
    # two discs 1 mm apart closing at 20 m/s with dt = 1e-3: the gap closes within the
    # first step. Shi's iteration inserts the spring in that step; the paper's policy
    # only at the start of the next step, after 19 mm of unresisted overlap. The first
    # trial states are judged on the predicted motion (19 mm of overlap), so the spring
    # is in from the first solve and that solve keeps it: one open-close round.
    def scene(policy):
        return {"time": {"dt": 1e-3, "steps": 1},
                "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
                "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [20.0, 0.0]},
                          {"center": [1.001, 0.0], "radius": 0.5, "material": "m"}],
                "contact": {"normal": {"stiffness": 1e5}, "detection": {"policy": policy}}}
    oc = Model.from_dict(scene("open_close")).run()
    paper = Model.from_dict(scene("paper")).run()
    assert oc.last_stats.closed == 1 and oc.last_stats.contact_iterations == 1
    assert paper.last_stats.candidates == 0
    assert oc.state.velocity[1, 0] > 0.0 and paper.state.velocity[1, 0] == 0.0
    assert oc.contacts.penetration[0] < 0.019


@pytest.mark.parametrize("mode,moves_back", [("total", True), ("increment", False)])
def test_fixed_spring_modes(mode, moves_back):
    # a disc displaced 1 cm from its spring anchor, at rest: the restoring (total) spring
    # pulls it back, the paper's increment spring does not (it only resists increments).
    scene = {"time": {"dt": 1e-3, "steps": 200},
             "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"}],
             "fixed_springs": [{"disc": 0, "stiffness": 1e3, "mode": mode}],
             # moving the anchor after construction adds energy the model cannot see
             "health": {"max_energy_growth": None}}
    m = Model.from_dict(scene)
    m.term("fixed_spring").params["anchor"][:] = [[-0.01, 0.0]]
    m.run()
    if moves_back:
        assert m.state.position[0, 0] < -0.005
    else:
        assert m.state.position[0, 0] == 0.0


def test_the_reduced_layout_cuts_the_sliced_matrix_and_is_kept():
    # ReducedSystem.assembled (rigid discs, prescribed motions, walls) cuts K_ff from the
    # block data by BlockPattern.reduced instead of slicing a CSR copy each round: the same
    # pattern (explicit zeros included), values and upper triangle, so the L D L^T is the
    # same to the bit; the layout is computed once while the free set is unchanged.
    import scipy.sparse as sp
    rng = np.random.default_rng(3)
    n = 6
    pat = BlockPattern(n, np.array([[0, 1], [1, 2], [2, 5], [3, 4], [0, 5]]))
    data = pat.zeros()
    data[:] = rng.normal(size=data.shape)
    data[rng.random(pat.nnzb) < 0.3] = 0.0          # whole zero blocks stay in the pattern
    data += np.swapaxes(data, 1, 2)[np.argsort(pat.col * n + pat.row)]   # symmetric
    full = pat.matrix(data)
    free = np.setdiff1d(np.arange(4 * n), [3, 7, 8, 9, 10, 23])
    layout = pat.reduced(free)
    cut, sliced = layout.matrix(full.data), full.tocsr()[free][:, free]
    assert np.array_equal(cut.indptr, sliced.indptr) and np.array_equal(cut.indices, sliced.indices)
    assert np.array_equal(cut.data, sliced.data)
    indptr, indices, take = layout.upper_layout()
    upper = sp.triu(sliced, format="csc")
    assert np.array_equal(indptr, upper.indptr) and np.array_equal(indices, upper.indices)
    assert np.array_equal(cut.data[take], upper.data)
    assert layout.row_abs_sum_max(cut.data) == pytest.approx(abs(sliced).sum(axis=1).max(), rel=1e-15)
    assert pat.reduced(free.copy()) is layout                  # kept for the same free set
    assert pat.reduced(free[1:]) is not layout
