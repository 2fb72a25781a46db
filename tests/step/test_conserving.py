"""``conserving``: the trapezoidal rule with a0 from the start state and the contact laws'
energy-consistent forms (docs/formulation.md §5.8).

* The normal spring's share: its trapezoidal work equals the energy change exactly
  (V(dn1) - V(dn0) = share (dn1 - dn0) / 2), its derivative is the tangent Newton uses, and a
  contact closed at both ends gets the trapezoidal kp (dn0 + dn1).
* The history spring's slide: its work is that of the path (the spring loaded to the cap,
  then Coulomb's slide), it meets the stick share with value and slope, and its derivative
  is the tangent Newton uses.
* A frictionless impact keeps its energy (to Newton's tolerance) where the contact opens
  inside a step (the trapezoidal rule gains energy there; measured +3.4 % at dt 5e-3).
* With friction (each built-in tangential law and ``cundall_strack``) no step gains energy.
* Second order, and the campaign's stiff impacts: tests/step/test_generalized_alpha.py.
* A law whose class does not declare the form itself, and error-controlled steps, are
  refused with a one-line error.
"""
from __future__ import annotations

import numpy as np
import pytest
from ddaframe_validation import stability
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import SCENES
from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe.terms.contact_terms import (NormalContact, discrete_gradient_share, has_conserving_form,
                                         slide_share)
from ddaframe.terms.registry import isolated, register

gaps = st.floats(-1e-2, 1e-2, allow_nan=False)


def spring_energy(kp, dn):
    return 0.5 * kp * np.maximum(dn, 0.0) ** 2


@settings(max_examples=200, deadline=None)
@given(dn0=gaps, dn1=gaps, kp=st.floats(1.0, 1e9))
def test_the_share_is_the_discrete_gradient(dn0, dn1, kp):
    a, b = np.array([dn0]), np.array([dn1])
    share, tangent = discrete_gradient_share(kp, a, b)
    work = share[0] * (dn1 - dn0) / 2.0
    change = spring_energy(kp, dn1) - spring_energy(kp, dn0)
    # round-off: a few operations on numbers of the size of kp dn^2
    assert abs(work - change) <= 1e-12 * kp * (dn0 * dn0 + dn1 * dn1) + 1e-300
    if dn0 > 0.0 and dn1 > 0.0:
        assert share[0] == pytest.approx(kp * (dn0 + dn1), rel=1e-14) and tangent[0] == kp
    # the tangent is d share / d dn1 (central difference; its error is h^2 / 6 share''')
    h = 1e-7 * (abs(dn0) + abs(dn1)) + 1e-12
    if min(abs(dn1 - h), abs(dn1 + h)) > 0 and (dn1 - h) * (dn1 + h) > 0:      # not across dn1 = 0
        up, _ = discrete_gradient_share(kp, a, b + h)
        down, _ = discrete_gradient_share(kp, a, b - h)
        assert tangent[0] == pytest.approx((up[0] - down[0]) / (2 * h), rel=1e-5, abs=1e-9 * kp)



@settings(max_examples=300, deadline=None)
@given(s0=st.floats(-1e-2, 1e-2), ds=st.floats(-1e-2, 1e-2), sigma=st.sampled_from([-1.0, 1.0]),
       cap=st.just(0.0) | st.floats(1e-6, 1e3), ks=st.floats(1.0, 1e9))
def test_the_slide_share_is_the_work_of_the_path(s0, ds, sigma, cap, ks):
    def a(x):
        return np.array([x])
    share, tangent = (float(x[0]) for x in slide_share(ks, a(s0), a(ds), sigma, cap))
    work = 0.5 * (share - ks * s0) * ds              # f_avg ds, f_avg = (share + f_start) / 2
    gap = max(cap - sigma * ks * s0, 0.0)
    w = sigma * ks * ds
    # round-off: a few operations on the spring's energy and the cap's work
    tol = 1e-12 * (ks * (s0 * s0 + ds * ds) + cap * abs(ds)) + 1e-300
    if gap == 0.0:                 # sliding from the cap (or the cap fell below the spring)
        assert work == pytest.approx(-sigma * cap * ds, abs=tol)
    elif w < gap:                  # not at the cap yet: the stick spring, exactly
        assert share == -ks * (s0 + ds) and tangent == ks
    else:                          # loaded to the cap sigma cap / ks, then slides the rest
        q = sigma * cap / ks
        path = -0.5 * ks * (q * q - s0 * s0) - cap * (sigma * ds - gap / ks)
        assert work == pytest.approx(path, abs=tol)
        assert 0.0 <= tangent <= ks
        # the tangent is -d share / d ds (central difference on the slide's side of W = a;
        # its relative error is of order (h / ds)^2)
        h = 1e-6 * abs(ds)
        if sigma * ks * (ds - sigma * h) > gap:
            up, _ = slide_share(ks, a(s0), a(ds + h), sigma, cap)
            down, _ = slide_share(ks, a(s0), a(ds - h), sigma, cap)
            assert -(up[0] - down[0]) / (2 * h) == pytest.approx(tangent, rel=1e-4, abs=1e-9 * ks)
    if gap > 0.0:                  # where the spring reaches the cap: the value and slope of stick
        at = sigma * gap / ks
        value, slope = slide_share(ks, a(s0), a(at), sigma, cap)
        assert value[0] == pytest.approx(-ks * (s0 + at), rel=1e-12, abs=1e-12 * (cap + ks * abs(s0)))
        assert slope[0] == pytest.approx(ks, rel=1e-12)

def collision(integrator, dt, steps=None):
    steps = steps or int(round(0.05 / dt))
    m = Model.from_yaml(SCENES / "two_disc_collision.yaml", [("integrator", integrator), ("time.dt", dt),
                                                              ("time.steps", steps)])
    from ddaframe.probes import ProbeRecorder
    rec = ProbeRecorder(m)
    e0 = m.energy()["total"]
    m.run(callback=rec)
    values = rec.values()
    return m, e0, {p.name: (values[p.name], p.reference) for p in m.scene.probes}


def test_a_frictionless_impact_keeps_its_energy_where_the_trapezoidal_rule_gains():
    # dt 5e-3: the contact (duration 0.0304 s) lasts 6 steps and opens inside one
    # the balance is exact up to Newton's stopping gradient (contact.newton.tolerance 1e-8 of
    # the contact forces) times the step's displacement, over the 6 contact steps: bounded
    # by 10 x 1e-8 of the energy (measured -3.8e-10)
    m, e0, _ = collision("conserving", 5e-3, 20)
    assert m.last_stats.closed == 0                   # the discs have parted
    assert abs(m.energy()["total"] - e0) <= 10 * 1e-8 * e0
    t, e0t, _ = collision("trapezoidal", 5e-3, 20)
    assert t.energy()["total"] - e0t > 1e-2 * e0t    # measured +3.4 %


@pytest.mark.parametrize("law", ["shear_contact", "coulomb_friction", "cundall_strack"])
@pytest.mark.parametrize("dt", [1e-3, 1e-4, 1e-5])
def test_with_friction_no_step_gains_energy(law, dt):
    # the campaign's rock on a lining and sand bed (contrast 300, gravity, mu 0.5), with each
    # friction law: per step the energy may rise only by what Newton leaves (its stopping
    # gradient, 1e-8 of the contact forces, times the step's displacement: below 1e-8 of
    # the energy; measured at most 6.0e-11), and the run loses energy to friction
    scene = stability.contrast_scene(300.0)
    scene["contact"]["shear"]["law"] = law
    if law == "cundall_strack":
        scene["plugins"] = ["ddaframe_cundall_strack"]
    scene["time"], scene["integrator"] = {"dt": dt, "steps": min(400, int(round(0.01 / dt)))}, "conserving"
    m = Model.from_dict(scene)
    e0 = previous = m.energy()["total"]
    rises = []
    for _ in range(scene["time"]["steps"]):
        m.step()
        e = m.energy()["total"]
        rises.append(e - previous)
        previous = e
    assert max(rises) <= 1e-8 * e0, max(rises) / e0
    assert previous < e0


def test_a_law_without_its_own_form_is_refused_with_a_one_line_error():
    # a subclass of normal_contact (a Hertz spring, say) does not inherit the conserving form
    class Stiffer(NormalContact):
        """normal_contact under another name. Pi K F as normal_contact."""
        name = "stiffer_contact_for_the_test"
    assert has_conserving_form(NormalContact) and not has_conserving_form(Stiffer)
    with isolated():
        register(Stiffer)
        scene = {"time": {"dt": 1e-3, "steps": 1}, "integrator": "conserving",
                 "materials": {"e": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
                 "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "e"},
                           {"center": [1.0, 0.0], "radius": 0.5, "material": "e"}],
                 "contact": {"normal": {"law": "stiffer_contact_for_the_test", "stiffness": 1e4}}}
        with pytest.raises(SceneError) as info:
            Model.from_dict(scene)
    message = str(info.value)
    assert "\n" not in message and "stiffer_contact_for_the_test" in message
    assert "allowed:" in message and "normal_contact" in message and "cundall_strack" not in message.split("allowed:")[0]


def test_error_control_is_refused_with_a_one_line_error():
    # conserving damps no mode, and the step-size estimate of its unresolved stiff
    # oscillations asks for steps that resolve them (measured, docs/formulation.md §5.8)
    with pytest.raises(SceneError) as info:
        Model.from_yaml(SCENES / "two_disc_collision.yaml",
                        [("integrator", "conserving"), ("time.tolerance", 1e-3), ("time.steps", None),
                         ("time.end", 0.05)])
    message = str(info.value)
    assert "\n" not in message and "time.tolerance" in message and "allowed: shi" in message


def test_a_restored_state_continues_as_the_straight_run():
    # a0 is formed from the state at every step, so a checkpoint's state_dict is all a
    # restart needs: the same arithmetic, bit for bit
    sets = [("integrator", "conserving"), ("time.steps", 40)]
    straight = Model.from_yaml(SCENES / "rockfall_case2.yaml", sets)
    straight.step(20)
    saved = straight.state_dict()
    straight.step(20)
    resumed = Model.from_yaml(SCENES / "rockfall_case2.yaml", sets)
    resumed.load_state_dict(saved)
    resumed.step(20)
    assert resumed.state.position.tobytes() == straight.state.position.tobytes()
    assert resumed.state.rate.tobytes() == straight.state.rate.tobytes()


def test_the_explicit_limit_is_the_scenes_not_the_integrators():
    # ddaframe.spectrum judges every touching contact closed with its linear spring; the
    # conserving step's average of a contact that touches (dn0 = 0) has no stiffness at D = 0
    from ddaframe import spectrum
    scene = stability.map_scene(1.0)
    scene["time"] = {"dt": 1e-4, "steps": 1}
    omega = {name: spectrum.max_frequency(Model.from_dict(dict(scene, integrator=name)))
             for name in ("shi", "conserving")}
    assert omega["conserving"] == omega["shi"]


@pytest.mark.parametrize("law,dt,steps", [("cundall_strack", 1e-3, 10), ("shear_contact", 1e-4, 100)])
def test_loose_newton_in_unsettled_rounds_keeps_the_accepted_states(law, dt, steps):
    # contact.newton.round_tolerance: a round whose judgement changes states stops Newton at
    # 1e-3; the settled round is converged to contact.newton.tolerance (1e-8) and judged
    # again. Both runs accept converged states the judgement keeps, so their end positions
    # agree to the order of that tolerance (measured at most 6.3e-9 of the displacement in
    # these and the two other combinations; bound 1e-7), with fewer Newton iterations
    # (measured 11 against 30 and 11 against 29)
    runs = {}
    for rt in (1e-3, 1e-8):
        scene = stability.contrast_scene(300.0)
        scene["contact"]["shear"]["law"] = law
        if law == "cundall_strack":
            scene["plugins"] = ["ddaframe_cundall_strack"]
        scene["contact"]["newton"] = {"round_tolerance": rt}
        scene["time"], scene["integrator"] = {"dt": dt, "steps": steps}, "conserving"
        m = Model.from_dict(scene)
        x0, newton, multi = m.state.position.copy(), 0, 0
        for _ in range(steps):
            m.step()
            newton += m.last_stats.newton_iterations
            multi += m.last_stats.contact_iterations > 1
        runs[rt] = (m.state.position - x0, newton, multi)
    (loose, n_loose, _), (tight, n_tight, multi) = runs[1e-3], runs[1e-8]
    assert multi > 0                        # some steps needed more than one round
    assert np.abs(loose - tight).max() <= 1e-7 * np.abs(tight).max()
    assert n_loose < n_tight


def test_newton_leaves_an_exact_two_cycle():
    # the campaign's map column at kp / E = 1e12, dt 1e-3, with a loose Newton in unsettled
    # rounds: at step 6 the tight Newton alternated bit for bit between two iterates 5.9e-9
    # apart (gradients 7.2e-5 and 3.8e-5 of the contact forces) and stopped at
    # max_iterations; from the cycle's midpoint it converges
    scene = stability.map_scene(1e12)
    scene["integrator"], scene["time"] = "conserving", {"dt": 1e-3, "steps": 10}
    scene.setdefault("contact", {})["newton"] = {"round_tolerance": 1e-3}
    m = Model.from_dict(scene).run()
    assert m.step_count == 10


@pytest.mark.parametrize("law, coefficient", [("coulomb_friction", 1.0), ("shear_contact", 0.5)])
def test_a_pushed_disc_sticks_until_its_friction_and_never_moves_back(law, coefficient):
    """A rigid disc on a floor, pushed at its contact point by a force rising at 2 mu N per
    second: it sticks until F = c mu N (c: the law's ``coefficient_factor``) and friction
    never moves it against the push. The law keeps no force from step to step, so the start
    acceleration of ``conserving`` holds the push alone; the first trial state of every step
    used to be judged on that free motion and to start the slide at F = mu N / (1 + ks dt^2 /
    (2 m / 3)), 0.51 of it at dt 1e-3, with 52 steps moving back (``ContactLaw.keeps_force``).
    Slip is judged at the ends of steps: the onset is seen at most one step late (2 mu N dt
    of force, 0.002 mu N), measured 1.002 to 1.004 mu N with ``trapezoidal``."""
    r, rho, g, mu, kp, dt = 0.5, 2.0, 9.81, 0.5, 1e6, 1e-3
    weight = rho * np.pi * r**2 * g
    m = Model.from_dict({
        "time": {"dt": dt, "end": 0.6}, "gravity": [0, -g],
        "materials": {"m": {"density": rho, "young": 1e6, "poisson": 0.3, "rigid": True}},
        "discs": [{"center": [0, r - weight / kp], "radius": r, "material": "m"}],
        "walls": [{"points": [[-5, 0], [5, 0]], "material": "m"}],
        "contact": {"normal": {"stiffness": kp}, "shear": {"law": law, "friction": mu}},
        "point_loads": [{"disc": 0, "point": [0, 0],
                         "force": [{"ramp": {"end_time": 1.0, "end_value": 2 * mu * weight}}, 0]}],
        "integrator": "conserving", "solver": "direct"})
    slip, back = [], []

    def record(model):
        if model.contacts.state[0] == "slip":
            slip.append(2 * model.time)          # F / (mu N)
        if model.state.rate[0, 0] < 0:
            back.append(model.time)

    m.run(callback=record)
    assert slip and coefficient <= slip[0] <= coefficient + 3 * 2 * dt
    assert not back
