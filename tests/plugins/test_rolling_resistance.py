"""The ``rolling_resistance`` plugin (plugins/rolling_resistance): the harness on 200 seeds,
its elastic-plastic state logic, and its closed forms (plugins/rolling_resistance/closed_forms.py,
docs/formulation.md, section ``rolling_resistance``).

Needs plugins/cundall_strack installed (the README's test command): the closed-form
scenes use it as the tangential law. The plugin under test is loaded from its file (as a
scene's ``plugins:`` entry does), inside ``registry.isolated()``.
"""
import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe.terms import LawInputs, NormalResponse, get_term, registry
from ddaframe.testing import check_term, random_context

PLUGIN_DIR = Path(__file__).resolve().parents[2] / "plugins" / "rolling_resistance"
PLUGIN_FILE = PLUGIN_DIR / "ddaframe_rolling_resistance.py"


def _closed_forms():
    spec = importlib.util.spec_from_file_location("rolling_resistance_closed_forms",
                                                  PLUGIN_DIR / "closed_forms.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


cf = _closed_forms()


@pytest.fixture(scope="module")
def law():
    with registry.isolated():
        assert registry.load_plugin(str(PLUGIN_FILE)) == ["rolling_resistance"]
        yield get_term("rolling_resistance")


@pytest.fixture(scope="module")
def study(law):
    """Every closed-form scene at dt = 2e-3, 1e-3, 5e-4 s (about 12 s)."""
    return cf.study()


# ------------------------------------------------------------------ the term itself

def test_harness_on_200_seeds(law):
    for seed in range(200):
        check_term(law, seed)
    doc = law.__doc__
    assert "Pi" in doc and "K" in doc and "F" in doc
    assert law.slot == "rolling" and law.dissipative and law.positive_semidefinite


def _context(law, seed=0):
    """A random chain of contacts (testing.random_context), every contact closed with a
    normal force fn0 = 10 kN, all elastic at theta0 = 0."""
    rng = np.random.default_rng(seed)
    ctx = random_context(rng, law.state_fields)
    m = ctx.contacts.count
    ctx.contacts.state["rolling_rotation"] = np.zeros(m)
    ctx.contacts.state["rolling_plastic"] = np.zeros(m, dtype=bool)
    ctx.contacts.state["rolling_sign"] = np.ones(m)
    normal = NormalResponse(np.ones(m, dtype=bool), np.full(m, 10.0), np.full(m, 1e3))
    return ctx, LawInputs(normal=normal), law(stiffness=1e3, friction=0.2)


def _rotations(ctx, theta):
    """Local increments (m, 8) with relative rotation theta (rad), disc j not rotating."""
    d = np.zeros((ctx.contacts.count, 8))
    d[:, 2] = theta * ctx.discs.length
    return d


def test_blocks_are_moments_on_the_rotation_unknowns_only(law):
    ctx, inputs, term = _context(law)
    state = ctx.contacts.state
    state["rolling_rotation"] = np.linspace(-1e-3, 1e-3, ctx.contacts.count)
    state["rolling_plastic"][::2] = True
    k, f = term.blocks(ctx, inputs)
    others = [a for a in range(8) if a not in (2, 6)]
    assert np.all(k[:, others, :] == 0) and np.all(k[:, :, others] == 0)
    assert np.all(f[:, others] == 0)
    np.testing.assert_array_equal(f[:, 2], -f[:, 6])          # equal and opposite moments
    assert np.all(f[:, 2] != 0)
    # elastic: moment -k_r theta0 on disc i, as a generalised force / l
    kr = term.rolling_stiffness(ctx)
    el = ~state["rolling_plastic"]
    np.testing.assert_allclose(f[el, 2] * ctx.discs.length, -kr[el] * state["rolling_rotation"][el])
    # plastic: -s M_max with M_max = mu_r R* fn0, K = 0
    pl = state["rolling_plastic"]
    mmax = 0.2 * term.effective_radius(ctx) * 10.0
    np.testing.assert_allclose(f[pl, 2] * ctx.discs.length, -state["rolling_sign"][pl] * mmax[pl])
    assert np.all(k[pl] == 0)


def test_elastic_to_plastic_at_the_cap_and_commit_at_the_cap(law):
    ctx, inputs, term = _context(law)
    kr, mmax = term.rolling_stiffness(ctx), term.limit(ctx, inputs.normal)
    cap = mmax / kr
    m = ctx.contacts.count
    factor = np.where(np.arange(m) % 2 == 0, 0.5, 1.5) * np.where(np.arange(m) % 4 < 2, 1, -1)
    d = _rotations(ctx, factor * cap)
    changed = term.judge(ctx, d, inputs)
    plastic = np.abs(factor) > 1
    np.testing.assert_array_equal(changed, plastic)
    np.testing.assert_array_equal(ctx.contacts.state["rolling_plastic"], plastic)
    np.testing.assert_array_equal(ctx.contacts.state["rolling_sign"][plastic], np.sign(factor[plastic]))
    term.commit(ctx, d, inputs)
    expected = np.where(plastic, np.sign(factor) * cap, factor * cap)
    np.testing.assert_allclose(ctx.contacts.state["rolling_rotation"], expected, rtol=1e-14)


def test_plastic_to_elastic_when_the_rolling_reverses(law):
    # plastic at the cap (sign +1, theta0 = M_max / k_r, as a commit leaves it): rolling on
    # keeps it plastic, rolling back takes the trial moment within M_max: elastic
    ctx, inputs, term = _context(law)
    m = ctx.contacts.count
    ctx.contacts.state["rolling_plastic"][:] = True
    cap = term.limit(ctx, inputs.normal) / term.rolling_stiffness(ctx)
    ctx.contacts.state["rolling_rotation"] = cap.copy()
    theta = np.where(np.arange(m) % 2 == 0, 1e-2, -1e-2) * cap      # even ones go on
    changed = term.judge(ctx, _rotations(ctx, theta), inputs)
    np.testing.assert_array_equal(ctx.contacts.state["rolling_plastic"], theta > 0)
    np.testing.assert_array_equal(changed, theta < 0)


def test_a_reversed_rolling_under_a_shrunk_cap_stays_plastic(law):
    """The return mapping: where the normal force (and so M_max) has dropped by more than
    the reversed rolling unloads the spring, the trial moment is still above the cap, so
    the contact rolls on plastically with the sign of theta0 + theta. (The rule "plastic
    -> elastic when the rolling reverses" made it elastic above its cap; chattering
    between the two then locked it there, and the excess moment was carried on.)"""
    ctx, inputs, term = _context(law)
    m = ctx.contacts.count
    ctx.contacts.state["rolling_plastic"][:] = True
    ctx.contacts.state["rolling_sign"] = -np.ones(m)
    old_cap = term.limit(ctx, inputs.normal) / term.rolling_stiffness(ctx)
    ctx.contacts.state["rolling_rotation"] = -old_cap           # at the cap of fn0 = 10 kN
    weaker = LawInputs(normal=NormalResponse(np.ones(m, dtype=bool), np.full(m, 5.0), np.full(m, 1e3)))
    theta = np.where(np.arange(m) % 2 == 0, 0.25, 0.75) * old_cap  # reversed; under 5 kN the cap halves
    changed = term.judge(ctx, _rotations(ctx, theta), weaker)
    on = np.arange(m) % 2 == 0              # |theta0 + theta| = 0.75 old cap > 0.5 old cap: plastic
    np.testing.assert_array_equal(ctx.contacts.state["rolling_plastic"], on)
    np.testing.assert_array_equal(ctx.contacts.state["rolling_sign"][on], -1.0)
    np.testing.assert_array_equal(changed, ~on)
    term.commit(ctx, _rotations(ctx, theta), weaker)
    new_cap = term.limit(ctx, weaker.normal) / term.rolling_stiffness(ctx)
    np.testing.assert_allclose(ctx.contacts.state["rolling_rotation"],
                               np.where(on, -new_cap, -old_cap + theta), rtol=1e-14)


def test_a_chattering_contact_stays_elastic(law):
    ctx, inputs, term = _context(law)
    ctx.contacts.flips[:] = ctx.contacts.LOCK_AFTER
    cap = term.limit(ctx, inputs.normal) / term.rolling_stiffness(ctx)
    changed = term.judge(ctx, _rotations(ctx, 2 * cap), inputs)
    assert not changed.any() and not ctx.contacts.state["rolling_plastic"].any()


def test_an_open_contact_holds_nothing_and_forgets_its_rotation(law):
    ctx, inputs, term = _context(law)
    m = ctx.contacts.count
    ctx.contacts.state["rolling_rotation"] = np.full(m, 1e-3)
    ctx.contacts.state["rolling_plastic"][::2] = True
    opened = LawInputs(normal=NormalResponse(np.zeros(m, dtype=bool), np.zeros(m), np.zeros(m)))
    term.start_step(ctx, opened)
    assert not ctx.contacts.state["rolling_plastic"].any()
    k, f = term.blocks(ctx, opened)
    assert np.all(k == 0) and np.all(f == 0)
    d = _rotations(ctx, np.full(m, 1e-2))
    assert np.all(term.energy(ctx, d, opened) == 0)
    term.commit(ctx, d, opened)
    assert np.all(ctx.contacts.state["rolling_rotation"] == 0)


def test_parameters_are_checked_with_the_scene(law):
    scene = cf.scene(0.0, 1e-3, 1)
    scene["contact"]["rolling"]["parameters"]["friction"] = -0.1
    with pytest.raises(SceneError, match="friction"):
        Model.from_dict(scene)


# ------------------------------------------------------------------ closed forms

def test_below_the_critical_slope_the_disc_stays_at_rest(study):
    # tan theta_c = mu_r R*/a with the DDA lever arm a = r (1 + eps) - dn/2 (contact point
    # at the middle of the overlap), here theta = 0.8 theta_c. The static state is a fixed
    # point of the step for every dt, and the viscous disc's transient is gone by the end:
    # measured |error| <= 2.6e-8 (displacement) and 4.4e-8 (moment) at dt = 2e-3, 1e-3,
    # 5e-4 s, with no dt dependence; the tolerances are 1e-6.
    theta = cf.BELOW * cf.critical_slope()
    x_s, m_s = cf.static_displacement(theta), cf.static_moment(theta)
    for dt, r in study.items():
        rest = r["rest"]
        assert not rest["plastic"], dt            # the rolling spring never reached the cap
        # a step load on a damped linear system from rest overshoots by less than 100 %
        assert rest["peak"] <= 2 * x_s, dt
        assert abs(rest["final"] / x_s - 1) < 1e-6, dt
        assert abs(rest["moment"] / m_s - 1) < 1e-6, dt
        assert rest["speed"] < 1e-8, dt
    assert x_s < 2e-5          # at rest: 14 micrometres of elastic rolling, 2.7e-5 rad


@pytest.mark.parametrize("ratio", cf.ABOVE)
def test_above_the_critical_slope_the_disc_rolls_with_the_closed_form_acceleration(study, ratio):
    # acc = g (sin theta - mu_r (R*/a) cos theta) / (1 + I/(m a^2)), I = m r^2/2 (eq. 17,
    # natural radius), a the DDA lever arm. shi is exact for the constant plastic moment
    # and the stuck tangential spring's constant force; the ground's curvature is
    # cancelled to first order by the start point (closed_forms.rolling). Measured
    # relative errors 8.5e-7 to 2.8e-6 at dt = 2e-3, 1e-3, 5e-4 s, no dt dependence (the
    # floor falls as 1/R_b: the curvature acting on the speed gained during the elastic
    # start, which the start point does not cancel); tolerance 2e-5.
    theta = math.atan(ratio * math.tan(cf.critical_slope()))
    ref = cf.acceleration(theta)
    assert ref > 0.1
    for dt, r in study.items():
        roll = r["roll"][ratio]
        assert roll["all_plastic_after"], dt
        assert abs(roll["acceleration"] / ref - 1) < 2e-5, (dt, roll["acceleration"], ref)


def test_stop_distance_on_the_flat(study):
    # s = v0^2 (1 + I/(m a^2)) / (2 g mu_r R*/a). What the closed form leaves out, each
    # bounded relative to s: the elastic loading of the rolling spring at the start,
    # a theta_e / 2 with theta_e = M_max / k_r (it falls within the first step, which is
    # plastic throughout, at these dt: the commit at the cap creates the spring's energy);
    # the stick spring's stretch |F_t| / k_s with F_t = M_max / (a (1 + I/(m a^2)));
    # the centripetal reduction of N, at most v0^2 / (g L). Their sum is the tolerance.
    a = cf.statics(0.0)["arm"]
    s = cf.stop_distance(cf.V0, elastic_start=False)
    m_max = cf.MU_R * cf.R_STAR * cf.MASS * cf.G
    q = 1 + cf.INERTIA / (cf.MASS * a * a)
    bound = (a * m_max / cf.K_R / 2 + m_max / (a * q) / cf.KS) / s \
        + cf.V0**2 / (cf.G * cf.statics(0.0)["distance"])
    assert bound < 1e-4
    for dt, r in study.items():
        stop = r["stop"]
        assert abs(stop["distance"] / s - 1) < bound, (dt, stop["distance"], s)
        assert abs(stop["time"] / cf.stop_time(cf.V0) - 1) < 0.01, dt
        # after the stop the rolling spring gives back theta_e: the disc stays within it
        assert s - 2.5 * a * m_max / cf.K_R < stop["final"] <= stop["distance"], dt


def test_stop_distance_with_the_trapezoidal_rule_is_first_order(study):
    # trapezoidal starts from the initial acceleration, in which the rolling moment is
    # still 0 (theta0 = 0); the moment M_max of the first step is then averaged with it:
    # the disc loses only half the first step's deceleration, so it rolls v0 dt / 2
    # further (derived). Measured: error / (v0 dt / (2 s)) = 1.0026, 1.0037, 1.0066 at
    # dt = 2e-3, 1e-3, 5e-4 s (the rest is the shi floor of 3e-6 and the ringing of the
    # undamped rolling spring after the stop, a theta_e = 1.5e-5 m); tolerance 2 %.
    s = cf.stop_distance(cf.V0, elastic_start=False)
    for dt, r in study.items():
        error = r["stop_trapezoidal"]["distance"] / s - 1
        assert abs(error / (cf.V0 * dt / (2 * s)) - 1) < 0.02, (dt, error)


def test_closed_form_table(study):
    rows = cf.table(study)
    assert all(set(r) >= {"quantity", "value", "reference", "error", "dt", "order"} for r in rows)
    assert len(rows) == 6
    trapezoidal = rows[-1]
    assert trapezoidal["order"] is not None and abs(trapezoidal["order"] - 1) < 0.05
    for r in rows[:-1]:
        assert abs(r["error"]) < 1e-4, r
    text = cf.markdown(rows)
    assert text.count("\n") == len(rows) + 1


def test_example_scene_rolls_to_its_closed_form_stop(law):
    # plugins/rolling_resistance/example.yaml is the scene of closed_forms.stopping at
    # dt = 1e-3 s, written out (its centre, strain and speeds rounded to 11 digits): its
    # probes' references are the closed forms, met within the bound of
    # test_stop_distance_on_the_flat (4.7e-5) and, for the time of the largest
    # displacement, within one step.
    import yaml
    model = Model.from_yaml(PLUGIN_DIR / "example.yaml")
    probes = {p["name"]: p for p in yaml.safe_load((PLUGIN_DIR / "example.yaml").read_text())["probes"]}
    x0, rows = model.state.position[0, 0], []
    model.run(callback=lambda m: rows.append((m.time, m.state.position[0, 0] - x0)))
    t, ux = np.array(rows).T
    k = int(np.argmax(ux))
    assert abs(ux[k] / probes["stop_distance"]["reference"] - 1) < 4.7e-5
    assert abs(t[k] - probes["stop_time"]["reference"]) <= model.dt
    assert probes["stop_distance"]["reference"] == pytest.approx(cf.stop_distance(cf.V0, False), rel=1e-10)
    assert probes["stop_time"]["reference"] == pytest.approx(cf.stop_time(cf.V0), rel=1e-10)
