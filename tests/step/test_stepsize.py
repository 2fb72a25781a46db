"""Error-controlled time steps (``time.tolerance``, ``ddaframe.stepsize``).

* The global error follows the tolerance over three decades. The error is the one the
  tolerance names: the root mean square over the discs of the position error at the end,
  divided by the smallest radius, against a run with a 4-20 times finer fixed step of the
  trapezoidal rule (its own error, from the fixed-step orders of docs/accuracy.md, is
  below 1/10 of the smallest error measured here). The bands are measured (the
  convergence study in docs/accuracy.md, "Error-controlled steps", gives every ratio):
  error / tolerance lies in 0.13-1.5 for the second-order schemes and 0.06-0.1 for
  ``shi``; the tests allow a factor 2 around the measured range, and a slope of
  log(error) against log(tolerance) within 0.25 of 1.
* The sliding disc's slip stop is an event the controller locates (``stepsize``, "Slip
  stops"): its error then stays below the tolerance at every tolerance of the ladder
  (without location it is 6 times the tolerance at 3e-5) and falls with it, though less
  regularly than in the smooth cases: measured error / tolerance 0.018-0.67 over 1e-2 to
  1e-5, slope 0.59 (a slide through the stop and the slide back that follows partly cancel
  where the stop's error is within the share and it is left unlocated). The reference is
  Richardson's extrapolation of the fixed-step trapezoidal rule, whose own first-order
  error it removes (``tolerance.EXTRAPOLATED``: 3.4e-8 radii from an error-controlled run
  at 1e-8, below 1/10 of the smallest error measured). The test asks for error <=
  tolerance, a factor 2 below the smallest measured ratio, and a slope of at least 1/2.
* Steps land on the output grid; a step with too large an error is redone; a step at
  dt_min is accepted and counted; checkpoints resume to the same steps, bit for bit.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES, run_cli
from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe_validation import tolerance as tolerance_study

TWO_DISCS = SCENES / "two_disc_collision.yaml"
# the bands below: error / tolerance measured by ddaframe_validation.tolerance (docs/accuracy.md)
SECOND_ORDER_BAND = (0.13 / 2, 1.5 * 2)
SHI_BAND = (0.06 / 2, 0.1 * 2)
SLIDING_BAND = (0.018 / 2, 1.0)


def _controlled(scene, integrator: str, tolerance: float, end: float, **changes) -> Model:
    every = changes.pop("every", None)
    sets = [(k.replace("__", "."), v) for k, v in changes.items()]
    if every is not None:
        sets.append(("output.every", every))
    return tolerance_study.controlled(scene, integrator, tolerance, end, sets)


@pytest.fixture(scope="module")
def references():
    return {case: tolerance_study.case_reference(case) for case in tolerance_study.CASES}


@pytest.mark.parametrize("case,integrator,band", [
    ("two_disc_collision", "generalized_alpha", SECOND_ORDER_BAND),
    ("two_disc_collision", "trapezoidal", SECOND_ORDER_BAND),
    ("two_disc_collision", "shi", SHI_BAND),
    ("wave_1d", "generalized_alpha", SECOND_ORDER_BAND),
])
def test_the_error_follows_the_tolerance(references, case, integrator, band):
    scene, end, _, ladders = tolerance_study.CASES[case]
    rows = tolerance_study.follow(scene, integrator, ladders[integrator], end, references[case])
    assert len(rows) >= 3 and max(r["tolerance"] for r in rows) >= 100 * min(r["tolerance"] for r in rows)
    for r in rows:
        assert r["end"] == pytest.approx(end, rel=1e-12) and r["at_dt_min"] == 0
    ratios = [r["ratio"] for r in rows]
    assert all(band[0] <= x <= band[1] for x in ratios), ratios
    assert abs(tolerance_study.slope(rows) - 1.0) <= 0.25, ratios


def test_sliding_disc_error_follows_the_tolerance(references):
    scene, end, _, ladders = tolerance_study.CASES["sliding_disc"]
    rows = tolerance_study.follow(scene, "generalized_alpha", ladders["generalized_alpha"], end,
                                  references["sliding_disc"])
    tolerances = [r["tolerance"] for r in rows]
    assert max(tolerances) >= 1000 * min(tolerances)         # three decades
    ratios = [r["ratio"] for r in rows]
    assert all(SLIDING_BAND[0] <= x <= SLIDING_BAND[1] for x in ratios), ratios
    assert tolerance_study.slope(rows) >= 0.5, ratios


def test_a_slip_stop_is_located():
    """The step in which the slide ends starts at the closed form's stop time, to 0.5 %
    (measured 0.12 % at tolerance 1e-4: the located step ends where the slip velocity,
    extrapolated from its start acceleration, reaches 0, exact for a constant deceleration;
    the normal force oscillates a little about the weight). Without location, at this
    tolerance the disc slides through the stop, back, and sticks twice, in steps that
    start 2.6 % and 3.8 % after it."""
    from ddaframe_validation.closed_forms import sliding_to_rolling
    scene, end, _, _ = tolerance_study.CASES["sliding_disc"]
    _, _, t_stop = sliding_to_rolling(0.5, 2.0, 1e4, 0.5, 9.8, 1.0)
    m = _controlled(scene, "generalized_alpha", 1e-4, end)
    starts = []          # the start of each step that ends a slide
    while not m.finished:
        sliding = m.contacts.state[0] == "slip"
        m.step()
        if sliding and m.contacts.state[0] != "slip":
            starts.append(m.time - m.last_stats.dt)
    assert m.stepper.located >= 1 and m.stepper.counts()["located_events"] == m.stepper.located
    assert len(starts) == 1 and starts[0] == pytest.approx(t_stop, rel=5e-3)


# --- the controller ----------------------------------------------------------------------
def test_an_event_is_located_only_when_its_error_alone_exceeds_the_share():
    from ddaframe.contact.events import ContactEvents
    from ddaframe.stepsize import StepController
    # share of a step of dt: E dt / T = 1e-3 * 0.5 * 1e-2 / 1.0 = 5e-6 (displacement)
    c = StepController(1e-3, 1.0, 1e-6, 1.0, 0.5, (), np.ones((2, 4)), 1 / 12, 0.0, 1e-2)
    pairs = np.array([[0, 1], [0, 2]])       # body 2 is a wall: the second event has one disc

    def events(time, displacement, velocity=0.0, index=0):
        return ContactEvents(np.array([index]), np.array([time]), np.array([displacement]),
                             np.array([velocity]))

    assert c.locate(events(4e-3, 6e-6), pairs, 2, 1e-2) == 4e-3          # r = 1.2
    assert c.locate(events(4e-3, 4e-6), pairs, 2, 1e-2) is None          # r = 0.8
    # the velocity share E dt / T^2: 5e-6 / s
    assert c.locate(events(4e-3, 0.0, 6e-6), pairs, 2, 1e-2) == 4e-3
    # one disc of two: its error counts sqrt(1/2) in the root mean square over the discs
    assert c.locate(events(4e-3, 6e-6, index=1), pairs, 2, 1e-2) is None
    assert c.locate(events(4e-3, 8e-6, index=1), pairs, 2, 1e-2) == 4e-3
    # at the step's end (within EVENT_SLACK of it) the event counts as located there
    assert c.locate(events(1e-2 * (1 - 1e-4), 1.0), pairs, 2, 1e-2) is None
    # a verdict to locate rejects the step; the step after the located one starts again
    # from the step that was tried
    ok, retry = c.judge(1e-2, 0.5, 0.0, None, 4e-3)
    assert not ok and retry == 4e-3 and c.located == 1 and c.resume == 1e-2
    ok, after = c.judge(4e-3, 0.5, 0.0)
    assert ok and after >= 1e-2 * min(c.factor(0.5), 1.0) and c.resume == 0.0



def test_steps_land_on_the_output_grid_and_the_end():
    every, dt = 25, 1e-4
    m = _controlled(TWO_DISCS, "generalized_alpha", 1e-4, 0.0503, every=every)
    landed = []
    while not m.finished:
        m.step()
        if m.on_grid(every):
            landed.append(m.time)
    grid = [k * every * dt for k in range(1, 21)]
    assert landed == pytest.approx(grid, rel=0, abs=1e-15)       # the grid times exactly
    assert m.time == 0.0503
    assert m.step_count < 0.05 / dt / 2            # and steps larger than dt between them


def test_a_step_with_too_large_an_error_is_redone_shorter():
    m = _controlled(TWO_DISCS, "trapezoidal", 1e-6, 0.05, time__dt=2e-3)
    m.step()
    s = m.last_stats
    assert s.rejected >= 1 and s.dt < 2e-3 and s.error_ratio <= 1.0
    assert m.stepper.rejected == s.rejected


def test_a_step_at_dt_min_is_accepted_and_counted():
    m = _controlled(TWO_DISCS, "trapezoidal", 1e-9, 0.05, time__dt=1e-4, time__dt_min=1e-4)
    m.step(30)
    assert m.stepper.at_minimum > 0
    assert m.time == pytest.approx(30 * 1e-4, rel=1e-12)


def test_dt_max_bounds_the_steps():
    m = _controlled(TWO_DISCS, "generalized_alpha", 1e-1, 0.05, time__dt_max=2e-3)
    dts = []
    while not m.finished:
        m.step()
        dts.append(m.last_stats.dt)
    assert max(dts) <= 2e-3 * (1 + 1e-12) and max(dts) > 1.5e-3


def test_a_state_dict_resumes_to_the_same_steps_bit_for_bit():
    straight = _controlled(TWO_DISCS, "generalized_alpha", 1e-5, 0.05).step(60)
    cut = _controlled(TWO_DISCS, "generalized_alpha", 1e-5, 0.05).step(30)
    again = _controlled(TWO_DISCS, "generalized_alpha", 1e-5, 0.05)
    again.load_state_dict(cut.state_dict())
    again.step(30)
    assert again.time == straight.time
    np.testing.assert_array_equal(again.state.position, straight.state.position)
    np.testing.assert_array_equal(again.state.rate, straight.state.rate)
    assert again.stepper.state_dict() == straight.stepper.state_dict()


def test_a_state_dict_keeps_whether_the_time_is_on_the_output_grid():
    """Steps of varying length land on the output grid now and then: a model loaded from
    the state of another says the same of the time reached, at every step (a resume keeps
    the history row of the step it resumes at only on the grid)."""
    m = _controlled(TWO_DISCS, "generalized_alpha", 1e-5, 0.05, every=20)
    other = _controlled(TWO_DISCS, "generalized_alpha", 1e-5, 0.05, every=20)
    seen = set()
    for _ in range(60):
        m.step()
        other.load_state_dict(m.state_dict())
        assert other.on_grid(20) == m.on_grid(20), m.step_count
        seen.add(m.on_grid(20))
    assert seen == {True, False}


def test_resume_from_a_checkpoint_writes_the_same_history(tmp_path):
    scene = tmp_path / "scene.yaml"
    text = TWO_DISCS.read_text().replace("time: {dt: 1.0e-4, steps: 500}",
                                         "time: {dt: 1.0e-4, end: 0.05, tolerance: 1.0e-5}\n"
                                         "output: {every: 20}\nintegrator: {name: generalized_alpha}")
    assert "tolerance" in text
    scene.write_text(text)
    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    assert run_cli("run", str(scene), "--out", str(straight), "--quiet").returncode == 0
    first = run_cli("run", str(scene), "--out", str(resumed), "--quiet", "--checkpoint-every", "40",
                    "--keep", "100")
    assert first.returncode == 0, first.stderr
    kept = sorted((resumed / "checkpoints").glob("step_*.json"))
    assert len(kept) >= 2
    for later in kept[1:]:            # resume from the first checkpoint (step 40)
        later.unlink()
        later.with_suffix(".npz").unlink()
    (resumed / "final_state.csv").unlink()
    (resumed / "manifest.json").unlink()          # (killed: no manifest, which is written last)
    again = run_cli("resume", str(resumed), "--quiet")
    assert again.returncode == 0, again.stderr
    for name in ("history.csv", "final_state.csv"):
        assert (resumed / name).read_text() == (straight / name).read_text(), name
    times = [float(line.split(",")[1]) for line in (straight / "history.csv").read_text().splitlines()[1:]]
    assert times == pytest.approx([k * 20 * 1e-4 for k in range(len(times))], rel=0, abs=1e-15)


# --- input -----------------------------------------------------------------------------------
@pytest.mark.parametrize("time,needle", [
    ({"dt": 1e-4, "steps": 10, "tolerance": 1e-3}, "tolerance needs end"),
    ({"dt": 1e-4, "end": 0.01, "dt_min": 1e-6}, "dt_min = 1e-06 without tolerance"),
    ({"dt": 1e-4, "end": 0.01, "tolerance": 1e-3, "dt_min": 1e-3}, "dt_min = 0.001 is above dt"),
    ({"dt": 1e-4, "end": 0.01, "tolerance": 1e-3, "dt_min": 1e-5, "dt_max": 1e-6}, "dt_max = 1e-06 is below"),
    ({"dt": 1e-4, "end": 0.01, "tolerance": 2.0}, "time.tolerance"),
])
def test_bad_stepping_input_is_one_line_naming_the_field(time, needle):
    from ddaframe.scene.build import build_scene
    from ddaframe.scene.loader import load_yaml
    data, _ = load_yaml(TWO_DISCS)
    data["time"] = time
    with pytest.raises(SceneError) as err:
        build_scene(data)
    msg = str(err.value)
    assert "\n" not in msg and needle in msg and "time" in msg, msg


def test_a_fast_disc_does_not_jump_over_an_impact():
    """A loose tolerance and a first step of 10 radii of travel: the travel bound
    (stepsize.MAX_TRAVEL = 1/4 radius per step) keeps every accepted step short enough that
    the closing is seen, so the discs collide instead of passing through each other."""
    scene = {"time": {"dt": 0.5, "end": 1.0, "tolerance": 0.5},
             "integrator": {"name": "generalized_alpha"}, "output": {"every": 2},
             "materials": {"m": {"density": 2.0, "young": 1e6, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [10.0, 0.0]},
                       {"center": [3.0, 0.0], "radius": 0.5, "material": "m"}],
             "contact": {"normal": {"stiffness": 1e6}}}
    m = Model.from_dict(scene)
    travel = []
    while not m.finished:
        m.step()
        travel.append(m.last_stats.displacement_ratio)
    # (without the bound, measured: accepted steps of 4.3 radii of travel at this tolerance)
    assert max(travel) <= 0.25
    assert m.state.position[0, 0] < m.state.position[1, 0] - 0.9      # not passed through
    assert m.state.velocity[1, 0] > 5.0                                 # the momentum went over


@pytest.mark.parametrize("integrator", ["shi", "generalized_alpha"])
def test_prescribed_unknowns_are_not_in_the_error_estimate(integrator):
    """A disc falling freely beside a piston that a prescribed_motion ramps up: the piston's
    accelerations are set, not solved for (gravity's at the start, then none), and its
    motion is given, so the norm leaves its unknowns out. The free fall has a constant
    acceleration, which both schemes integrate exactly: every step is accepted, none at
    dt_min, and the disc is where g t^2 / 2 puts it (to round-off). (With the piston in the
    norm, measured: shi held the first step at dt_min and stopped on energy growth.)"""
    g = 9.81
    scene = {"time": {"dt": 1e-3, "end": 0.1, "tolerance": 1e-2}, "gravity": [0.0, -g],
             "integrator": {"name": integrator}, "output": {"every": 10},
             "materials": {"rock": {"density": 2.6, "young": 1e7, "poisson": 0.25}},
             "discs": [{"center": [0.0, 2.0], "radius": 0.5, "material": "rock"},
                       {"center": [3.0, 2.0], "radius": 0.5, "material": "rock", "group": "piston"}],
             "prescribed_motion": [{"group": "piston",
                                    "velocity": [{"ramp": {"end_time": 0.1, "end_value": -0.5}}, 0.0]}]}
    m = Model.from_dict(scene).run()
    counts = m.stepper.counts()
    assert m.finished and counts["rejected"] == 0 and counts["at_dt_min"] == 0
    assert counts["accepted"] < 50
    assert m.state.position[0, 1] == pytest.approx(2.0 - g * 0.1**2 / 2, abs=1e-12)
    assert m.state.position[1, 0] == pytest.approx(3.0 - 0.5 * 0.1 / 2, abs=1e-12)   # the ramp's travel


def test_the_auto_solvers_memory_is_in_the_state_dict():
    """auto's back-off after a failed cg picks the next solves' method, which changes results
    at the cg tolerance (and a contact's state can follow): a model loaded from a state has
    it; a step redone after a failed attempt keeps what that attempt learned."""
    m = Model.from_yaml(TWO_DISCS)
    assert m.solver.name == "auto"
    m.solver.skip, m.solver.backoff = 3, 4
    sd = m.state_dict()
    other = Model.from_yaml(TWO_DISCS)
    other.load_state_dict(sd)
    assert (other.solver.skip, other.solver.backoff) == (3, 4)
    m.solver.skip = 1
    m.load_state_dict(sd, solver_memory=False)
    assert m.solver.skip == 1


def _impact(time: dict, gap: float = 0.02, **extra) -> dict:
    """Two discs (r 0.5, kp 1e4) head on at 1 m/s, ``gap`` apart."""
    return {"time": time, "integrator": "generalized_alpha",
            "materials": {"e": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
            "discs": [{"center": [0, 0], "radius": 0.5, "material": "e", "velocity": [1.0, 0]},
                      {"center": [1.0 + gap, 0], "radius": 0.5, "material": "e"}],
            "contact": {"normal": {"stiffness": 1e4}}, **extra}


@pytest.mark.parametrize("dt_min,every", [(1e-3, 10), (1e-3, 1), (5e-4, 10)])
def test_a_step_at_dt_min_that_lands_on_an_output_time_is_accepted(dt_min, every):
    """The step that lands on an output time is its distance from the time reached, a sum of
    steps that rounds: 1.0000000000000009e-3 against dt_min = 1e-3. That step was not at
    dt_min, so it was rejected (shi's ratios here are up to 33), retried at dt_min, stretched to
    the same landing step, and rejected again: forever (steps 49, 8 and 99 of these runs).
    (Should the controller loop again, MAX_ATTEMPTS turns it into a health stop, which
    fails this test.)"""
    m = Model.from_dict(_impact({"dt": 1e-3, "end": 0.05, "tolerance": 1e-3, "dt_min": dt_min, "dt_max": 1e-3},
                                gap=0.0, output={"every": every}) | {"integrator": "shi"}).run()
    assert m.finished and m.stepper.at_minimum > 0      # its ratios were above 1 at dt_min


def test_a_controller_that_cannot_settle_stops_the_run(monkeypatch):
    from ddaframe import stepsize
    from ddaframe.errors import HealthStop
    monkeypatch.setattr(stepsize.StepController, "judge", lambda self, dt, *a, **k: (False, dt))
    m = Model.from_dict(_impact({"dt": 1e-3, "end": 0.01, "tolerance": 1e-3}))
    with pytest.raises(HealthStop, match=rf"rejected the step {stepsize.MAX_ATTEMPTS} times") as info:
        m.step()
    assert info.value.check == "step_controller" and m.step_count == 0


def test_inconsistent_time_control_is_refused():
    with pytest.raises(SceneError, match=r"time: dt_max = 1e-05 is below dt = 0\.0001 .*allowed: dt_max >= dt"):
        Model.from_dict(_impact({"dt": 1e-4, "end": 0.01, "tolerance": 1e-3, "dt_max": 1e-5}))
    # the default dt_min, 1e-6 dt, is kept at the smallest step a scene may give (1e-12 s)
    assert Model.from_dict(_impact({"dt": 1e-7, "end": 1e-5, "tolerance": 1e-3})).stepper.dt_min == 1e-12
    gravity = {"gravity": [0.0, -9.81]}
    # shi's estimate is of its velocity error, which a step started from a scaled velocity
    # holds at any dt (every step went to dt_min); the second-order schemes' is not
    with pytest.raises(SceneError, match=r"time.tolerance: 0.001 with integrator.dynamics = 0: the shi"):
        Model.from_dict(_impact({"dt": 1e-3, "end": 0.01, "tolerance": 1e-3}, **gravity)
                        | {"integrator": {"name": "shi", "dynamics": 0}})
    Model.from_dict(_impact({"dt": 1e-3, "end": 0.01, "tolerance": 1e-3}, **gravity)
                    | {"integrator": {"name": "trapezoidal", "dynamics": 0}}).run()
    # explicit central differences with dynamics 0 start every step from rest: nothing moves
    with pytest.raises(SceneError, match=r"integrator: dynamics 0 with central_difference"):
        Model.from_dict(_impact({"dt": 1e-4, "steps": 5}) | {"integrator": {"name": "central_difference",
                                                                              "dynamics": 0}})


def test_mean_from_is_a_mean_over_time_under_error_control():
    """Disc 1's velocity from t = 0: 0 before the impact, about 1 m/s after. The plain mean of
    the samples weighted the impact's short steps: 0.717 and 0.805 at tolerances 1e-3 and
    1e-5 against 0.6376 at fixed steps. Over time (the trapezoidal rule) the error-controlled
    runs measured 0.6383 and 0.6376; the test allows 0.5 % (the larger, 0.11 %, is the rule's
    error on the 67 samples of the coarser run)."""
    probe = {"name": "v", "kind": "disc", "disc": 1, "field": "vx", "reduce": "mean_from", "time": 0.0}
    from ddaframe.probes import ProbeRecorder
    values = []
    for time in ({"dt": 1e-4, "end": 0.1}, {"dt": 1e-3, "end": 0.1, "tolerance": 1e-3},
                 {"dt": 1e-3, "end": 0.1, "tolerance": 1e-5}):
        m = Model.from_dict(_impact(time, probes=[probe], output={"every": 10}))
        rec = ProbeRecorder(m)
        m.run(callback=rec)
        values.append(rec.values()["v"])
    assert 0.0 < values[0] < 1.0          # (a mean of 0 before the impact and about 1 after)
    for v in values[1:]:
        assert v == pytest.approx(values[0], rel=5e-3)


def test_shi_with_a_tolerance_on_contacts_is_warned_about():
    """shi's first-order estimate keeps granular runs at tiny steps (measured: 53,661 steps of
    about 3e-6 s against 250 with generalized_alpha on seven discs falling on a floor), so a
    scene that asks for it is told; generalized_alpha is not."""
    shi = Model.from_dict(_impact({"dt": 1e-3, "end": 0.01, "tolerance": 1e-3}) | {"integrator": "shi"})
    assert any("time.tolerance with integrator shi" in w for w in shi.scene.warnings)
    ga = Model.from_dict(_impact({"dt": 1e-3, "end": 0.01, "tolerance": 1e-3}))
    assert not any("integrator shi" in w for w in ga.scene.warnings)


@pytest.mark.parametrize("integrator", ["trapezoidal", "shi"])
def test_steps_end_on_the_kinks_of_the_time_functions(integrator):
    """A free disc (m = pi r^2 rho) under a point load switched on at ts = 0.0123 s (a table
    rising over 1e-9 s): x(T) = F (T - ts)^2 / (2 m). Steps spanning the switch left a
    first-order error the estimate did not see (trapezoidal: error up to 3.5 times the
    tolerance), and under shi the switch sent the steps to dt_min (ratios up to 1,040).
    Ending the steps on the table's points, trapezoidal is exact to the rise's own effect
    (measured error 2.4e-10 radii at every tolerance), shi takes 12 to 13 steps."""
    F, ts, T, r, rho = 10.0, 0.0123, 0.05, 0.5, 2.0
    exact = F / (2 * np.pi * r * r * rho) * (T - ts) ** 2
    for tolerance in (1e-3, 1e-5):
        times = []
        m = Model.from_dict({
            "time": {"dt": 1e-3, "end": T, "tolerance": tolerance}, "integrator": integrator,
            "materials": {"m": {"density": rho, "young": 1e4, "poisson": 0.3}},
            "discs": [{"center": [0, 0], "radius": r, "material": "m"}], "output": {"every": 10},
            "point_loads": [{"disc": 0, "force": [{"table": {"times": [0, ts, ts + 1e-9], "values": [0, 0, F]}}, 0]}]})
        m.run(callback=lambda model: times.append(model.time))
        assert ts in times and ts + 1e-9 in times        # landed exactly on both points
        if integrator == "trapezoidal":
            assert abs(m.state.position[0, 0] - exact) / r <= 1e-3 * tolerance
        else:
            assert m.step_count <= 20


def _steps(scene: dict) -> tuple[list[float], list[float], Model]:
    """(the steps, the times reached, the model) of a controlled run of ``scene``."""
    dts, times = [], []
    m = Model.from_dict(scene)
    m.run(callback=lambda model: (dts.append(model.last_stats.dt), times.append(model.time)))
    return dts, times, m


def test_the_landing_steps_keep_dt_max_and_dt_min():
    """A step that lands on an output time was up to 1.05 dt, above dt_max (a free disc
    under gravity: 1.24e-3 against dt_max 1.2e-3); one that split the distance in halves
    went below dt_min (an impact held at dt_min 3e-4 by a tolerance it cannot meet, output
    every 7 ms: 16 steps of down to 2e-4). The halves are taken only at or above dt_min;
    else one step of the distance, below 2 dt and within dt_max, at dt_min as its proposal."""
    free = {"time": {"dt": 1e-3, "end": 0.05024, "tolerance": 0.5, "dt_max": 1.2e-3}, "gravity": [0.0, -9.81],
            "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}}, "integrator": "trapezoidal",
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"}], "output": {"every": 1000}}
    dts, _, m = _steps(free)
    assert m.time == 0.05024 and max(dts) <= 1.2e-3 * (1 + 1e-12)
    held = _impact({"dt": 1e-3, "end": 0.05, "tolerance": 1e-9, "dt_min": 3e-4}, gap=0.0, output={"every": 7})
    dts, _, m = _steps(held)
    assert m.time == 0.05 and min(dts) >= 3e-4 * (1 - 1e-9) and m.stepper.at_minimum == m.stepper.accepted


def test_output_times_are_those_of_a_run_of_steps_of_dt():
    """The output times are (k every) dt, as step x dt of a fixed run (they were
    k (every dt): 0.15000000000000002 and 0.30000000000000004 at every = 50, dt = 1e-3)."""
    every, dt = 50, 1e-3
    scene = _impact({"dt": dt, "end": 0.3, "tolerance": 1e-2}, output={"every": every})
    m = Model.from_dict(scene)
    landed = []
    m.run(callback=lambda model: landed.append(model.time) if model.on_grid(every) else None)
    assert landed == [(k * every) * dt for k in range(1, 7)]


def test_a_stop_just_before_an_output_time_keeps_the_output_time():
    """A table's point at 0.00999999999 s, 1e-11 s before the output time 0.01: the steps
    land on both (the grid's index was taken with a slack of 1e-9 of the spacing, so from
    the point the next output time was 0.02 and the row at 0.01 was skipped)."""
    scene = {"time": {"dt": 1e-3, "end": 0.05, "tolerance": 1e-3}, "integrator": "generalized_alpha",
             "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [1.0, 0.0]}],
             "point_loads": [{"disc": 0, "force": [{"table": {"times": [0.0, 0.00999999999, 0.03],
                                                              "values": [0.0, 1.0, 0.0]}}, 0.0]}],
             "output": {"every": 10}}
    _, times, _ = _steps(scene)
    assert 0.00999999999 in times and 0.01 in times and 0.02 in times


def test_a_sines_start_is_a_stop():
    """A sine switched on at 0.0123 s jumps there (phase pi/2: by its amplitude): the steps
    end on it, as on a table's points (it had no breakpoints)."""
    sine = {"sine": {"amplitude": 1.0, "frequency": 5.0, "phase": np.pi / 2, "start_time": 0.0123}}
    scene = {"time": {"dt": 1e-3, "end": 0.05, "tolerance": 1e-5}, "integrator": "trapezoidal",
             "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"}],
             "point_loads": [{"disc": 0, "force": [sine, 0.0]}], "output": {"every": 1000}}
    _, times, m = _steps(scene)
    assert list(m.scene.breakpoints()) == [0.0123] and 0.0123 in times


def test_a_tolerance_not_met_at_dt_min_is_warned_about(tmp_path):
    """Every step accepted at dt_min above the tolerance: the run says so (it exited 0
    with only summary.json's ``stepping.at_dt_min`` to tell), at its end with the count and
    when the first such step is taken (``progress.Progress``)."""
    import yaml
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(_impact({"dt": 1e-3, "end": 0.05, "tolerance": 1e-9, "dt_min": 5e-4},
                                            gap=0.0, output={"every": 10})))
    proc = run_cli("run", scene, "--out", tmp_path / "out", "--quiet")
    assert proc.returncode == 0
    warning = [line for line in proc.stderr.splitlines() if "time.tolerance" in line]
    assert len(warning) == 2 and "steps were accepted at time.dt_min = 0.0005 s" in warning[1]
    assert "step 1 (t = 0.0005 s) was accepted at time.dt_min = 0.0005 s" in warning[0]


def test_only_the_outputs_written_bound_the_steps_and_an_every_step_series_is_warned_about():
    """Without a history, ``output.every`` (default 1) writes nothing and bounds no step
    (it held every step at dt, unwarned); ``output.series_every: 1`` does bound them, and
    is warned about as ``output.every: 1`` is."""
    base = {"dt": 1e-3, "end": 0.05, "tolerance": 1e-2}
    dts, _, _ = _steps(_impact(dict(base), output={"history": False}))
    assert max(dts) > 1.5e-3
    m = Model.from_dict(_impact(dict(base), output={"every": 50, "series_every": 1}))
    assert any("output.series_every = 1" in w for w in m.scene.warnings)
    assert not any("output.every = 1" in w
                   for w in Model.from_dict(_impact(dict(base), output={"history": False})).scene.warnings)


def test_no_step_past_the_end_of_an_error_controlled_run(tmp_path):
    """Its steps land on time.end; one more step (Model.step after the run) was a step of 0
    and a ZeroDivisionError; it is a one-line SceneError now. `study` with a first step of
    the whole run time (its warm-up took two steps) runs."""
    scene = {"time": {"dt": 1e-3, "end": 0.005, "tolerance": 0.5}, "integrator": "generalized_alpha",
             "materials": {"m": {"density": 1.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [1.0, 0.0]}]}
    m = Model.from_dict(scene).run()
    assert m.finished and m.time == 0.005
    with pytest.raises(SceneError, match=r"time.end: the error-controlled run is at its end, 0.005 s"):
        m.step()
    from conftest import write_scene
    path = write_scene(tmp_path, scene)
    proc = run_cli("study", path, "--tolerance", "0.5", "--first-dt", "0.05", "--integrator", "generalized_alpha")
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr


def test_central_differences_under_a_tolerance_warn_without_dt_max():
    """The error estimate does not see the explicit limit: without time.dt_max the scene
    warns (a bed struck at tolerance 0.999 gained 80 % energy and exited 0); with it, not."""
    scene = {"time": {"dt": 1e-3, "end": 0.01, "tolerance": 0.5}, "integrator": "central_difference",
             "materials": {"m": {"density": 1.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"}]}
    warned = [w for w in Model.from_dict(scene).scene.warnings if "explicit limit" in w]
    assert len(warned) == 1 and "time.dt_max" in warned[0]
    scene["time"]["dt_max"] = 1e-3
    assert not any("explicit limit" in w for w in Model.from_dict(scene).scene.warnings)
