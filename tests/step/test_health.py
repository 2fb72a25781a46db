"""Stiff and extreme cases, health monitors, clean stops and step cuts.

Energy bound used below: for Newmark with beta = gamma / 2 (the paper's scheme, 1/2 and
1) the discrete energy of a linear step changes by -(gamma - 1/2) dt^2 (a1 - a0)^T M
(a1 - a0) / 2 <= 0, so the energy never grows beyond the work of the loads; we allow
1e-9 of the energy scale for round-off (energies are sums of ~10 terms of size 1).
"""
from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import run_cli, write_scene
from ddaframe import DdaError, HealthStop, Model, NumericalError

ROUND_OFF = 1e-9


def material(density=2.0, young=1e4, poisson=0.3):
    return {"density": density, "young": young, "poisson": poisson}


def impact(kp, speed, dt, steps, integrator="shi", r2=0.5, density2=2.0, young2=1e4,
           poisson=0.3, health=None, speed2=0.0):
    """Disc 0 (r 0.5) hits disc 1 (radius r2, moving at ``speed2``) head on at ``speed``;
    touching at t = 0."""
    scene = {"time": {"dt": dt, "steps": steps}, "integrator": integrator,
             "materials": {"a": material(poisson=poisson),
                           "b": material(density2, young2, poisson)},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "a", "velocity": [speed, 0.0]},
                       {"center": [0.5 + r2, 0.0], "radius": r2, "material": "b", "velocity": [speed2, 0.0]}],
             "contact": {"normal": {"stiffness": kp}}}
    if health is not None:
        scene["health"] = health
    return scene


def run_monitored(scene):
    """Run to the end; (model, largest energy growth, largest penetration ratio, closed seen)."""
    m = Model.from_dict(scene)
    growth, pen, closed = [], [], 0
    for _ in range(scene["time"]["steps"]):
        m.step()
        growth.append(m.last_stats.energy_growth)
        pen.append(m.last_stats.penetration_ratio)
        closed = max(closed, m.last_stats.closed)
    return m, max(growth), max(pen), closed


def assert_finite(m):
    s = m.state
    for a in (s.position, s.rate, s.strain, s.rotation):
        assert np.all(np.isfinite(a))


# ------------------------------------------------------------------- stiff and extreme


@pytest.mark.parametrize("kp_over_e", [1e2, 1e6, 1e10, 1e12])
def test_paper_scheme_is_stable_for_any_contact_stiffness(kp_over_e):
    # 10 m/s impact, dt = 1e-3: omega dt of the contact is up to 1e5
    m, growth, pen, closed = run_monitored(impact(kp_over_e * 1e4, 10.0, 1e-3, 100))
    assert closed == 1
    assert_finite(m)
    assert growth <= ROUND_OFF
    assert pen < m.scene.health.max_penetration_ratio
    assert m.state.velocity[1, 0] > 0 and m.state.velocity[0, 0] < m.state.velocity[1, 0], "they separate"


@pytest.mark.parametrize("case", ["radius_1_to_100", "density_1_to_1e6", "stiffness_contrast_300",
                                  "poisson_-0.9", "poisson_0.49"])
def test_extreme_ratios_finish_without_energy_growth(case):
    kw = {"radius_1_to_100": dict(r2=0.005), "density_1_to_1e6": dict(r2=5.0, density2=2e-6),
          "stiffness_contrast_300": dict(young2=3e6), "poisson_-0.9": dict(poisson=-0.9),
          "poisson_0.49": dict(poisson=0.49)}[case]
    m, growth, pen, closed = run_monitored(impact(1e6, 10.0, 1e-4, 200, **kw))
    assert closed == 1
    assert_finite(m)
    assert growth <= ROUND_OFF
    assert pen < m.scene.health.max_penetration_ratio


def breathing_scene(dt, steps, integrator):
    return {"time": {"dt": dt, "steps": steps}, "integrator": integrator,
            "materials": {"m": material()},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "strain_rate": 1e-3}]}


OMEGA = np.sqrt(4 * 1e4 / ((1 - 0.3) * 2.0 * 0.25))     # breathing frequency of that disc


def test_explicit_baseline_stops_above_its_limit_where_the_implicit_schemes_run():
    dt_crit = 2.0 / OMEGA
    # below the limit: velocity Verlet keeps the modified energy E (1 - (w dt/2)^2 sin^2 ..)
    # so the physical energy swings by at most s/(1-s), s = (w dt / 2)^2 = 0.25 at dt_crit/2
    m, growth, _, _ = run_monitored(breathing_scene(0.5 * dt_crit, 200, "central_difference"))
    assert_finite(m)
    assert growth <= 0.25 / 0.75 + ROUND_OFF
    # above it the amplification factor exceeds 1: the energy monitor stops the run
    with pytest.raises(HealthStop) as info:
        Model.from_dict(breathing_scene(1.05 * dt_crit, 400, "central_difference")).run()
    assert info.value.check == "energy_growth" and info.value.discs == (0,)
    # the implicit schemes at 10 x the explicit limit
    for integrator in ("shi", "trapezoidal"):
        m, growth, _, _ = run_monitored(breathing_scene(10 * dt_crit, 200, integrator))
        assert_finite(m)
        assert growth <= ROUND_OFF


# ------------------------------------------------------------------------ clean stops


def test_penetration_threshold_stops_at_the_last_good_state():
    # soft contact (kp 1e4) at 100 m/s: the discs overlap by more than a radius in step 7
    scene = impact(1e4, 100.0, 1e-3, 20)
    with pytest.raises(HealthStop) as info:
        Model.from_dict(scene).run()
    stop = info.value
    assert isinstance(stop, NumericalError) and isinstance(stop, DdaError)
    assert stop.check == "penetration_ratio" and stop.discs == (0, 1) and stop.step == 7
    assert stop.value > 1.0 and stop.limit == 1.0
    msg = str(stop)
    assert "\n" not in msg
    for fragment in ("step 7", "discs 0, 1", "health.max_penetration_ratio = 1", "last good state (step 6)"):
        assert fragment in msg, msg
    # the model is left exactly where 6 steps take it
    good = Model.from_dict(scene).step(6)
    m = Model.from_dict(scene)
    with pytest.raises(HealthStop):
        m.run()
    assert m.step_count == 6 and m.time == good.time
    np.testing.assert_array_equal(m.state.position, good.state.position)
    np.testing.assert_array_equal(m.state.rate, good.state.rate)
    np.testing.assert_array_equal(m.contacts.normal_force, good.contacts.normal_force)
    # a threshold of null turns the check off
    scene["health"] = {"max_penetration_ratio": None}
    Model.from_dict(scene).run()


def test_non_finite_solution_stops_and_names_the_discs(monkeypatch):
    m = Model.from_dict(impact(1e6, 1.0, 1e-4, 10))
    m.step(2)
    before = m.state.position.copy()

    def broken(a, b, x0=None):
        x = np.zeros_like(b)
        x[4:8] = np.nan                   # disc 1
        return x, type("Info", (), {"iterations": 0, "residual": 0.0, "backward_error": 0.0})()

    monkeypatch.setattr(m.solver, "solve", broken)
    with pytest.raises(HealthStop) as info:
        m.step()
    assert info.value.check == "non_finite" and info.value.discs == (1,)
    assert "step 3" in str(info.value) and "non-finite increments at disc 1" in str(info.value)
    assert m.step_count == 2
    np.testing.assert_array_equal(m.state.position, before)


def test_a_failed_linear_solve_stops_at_the_last_good_state(monkeypatch):
    """A solver that raises a NumericalError (a singular factorisation, no convergence)
    is the `solver` check's stop: one line naming the step and the solver's message."""
    m = Model.from_dict(impact(1e6, 1.0, 1e-4, 10))
    m.step(2)
    before = m.state.position.copy()

    def broken(a, b, x0=None):
        raise NumericalError("direct solve gave a non-finite solution (singular system?)")

    monkeypatch.setattr(m.solver, "solve", broken)
    with pytest.raises(HealthStop) as info:
        m.step()
    assert info.value.check == "solver" and "step 3" in str(info.value) and "singular system" in str(info.value)
    assert "\n" not in str(info.value) and m.step_count == 2
    np.testing.assert_array_equal(m.state.position, before)


def test_the_open_close_cap_stops_the_run_when_asked():
    """health.stop_at_iteration_cap: true stops at the first step whose open-close
    iteration ends at contact.detection.max_iterations without settling (here 1 round on
    Case 2, whose steps take about 1.3), at the last good state; off, such steps are
    counted instead (tests/run/test_cli.py)."""
    from conftest import SCENES
    changes = [("contact.detection.max_iterations", 1), ("health.stop_at_iteration_cap", True)]
    m = Model.from_yaml(SCENES / "rockfall_case2.yaml", changes)
    with pytest.raises(HealthStop) as info:
        m.run(30)
    assert info.value.check == "iteration_cap" and "did not settle" in str(info.value)
    assert m.unsettled_steps == 0 and str(m.step_count + 1) in str(info.value)
    free = Model.from_yaml(SCENES / "rockfall_case2.yaml", changes[:1])
    free.run(m.step_count + 1)
    assert free.unsettled_steps == 1


def test_backward_error_threshold():
    # cg stopped at a relative residual of 1e-2: its backward error |r| / (|K| |D| + |F|)
    # is of the same order (|F| and |K| |D| are comparable here), far above 1e-6
    scene = impact(1e6, 1.0, 1e-4, 5, health={"max_backward_error": 1e-6})
    scene["solver"] = {"name": "cg", "tolerance": 1e-2}
    with pytest.raises(HealthStop) as info:
        Model.from_dict(scene).run()
    assert info.value.check == "backward_error" and info.value.value > 1e-6
    # the direct solve of the same system: backward error at round-off
    scene["solver"] = {"name": "direct"}
    m = Model.from_dict(scene).run()
    assert m.last_stats.backward_error < 100 * np.finfo(float).eps


def test_backward_error_does_not_stop_an_accurate_solve_of_an_ill_conditioned_system():
    # a column of 5 discs on a fixed spring with kp = 1e16 (condition ~1e13 at dt 1e-3):
    # the relative residual of the direct solve is ~1e-5, its backward error ~1e-17
    discs = [{"center": [0.0, 0.1 * k], "radius": 0.05, "material": "s"} for k in range(5)]
    discs[-1]["velocity"] = [0.0, -1.0]
    scene = {"time": {"dt": 1e-3, "steps": 3}, "gravity": [0.0, -9.8],
             "materials": {"s": {"density": 1.8, "young": 1e4, "poisson": 0.35}}, "discs": discs,
             "contact": {"normal": {"stiffness": 1e16}},
             "fixed_springs": [{"disc": 0, "stiffness": 1e16}]}
    m = Model.from_dict(scene).run()
    assert m.last_stats.residual > 1e-9 and m.last_stats.backward_error < 1e-14


def test_a_cut_step_is_judged_on_its_own_sub_steps():
    # health values of a failed attempt must not leak into the sub-steps that replace it
    health = {"max_displacement_ratio": 1.6e-4, "step_cuts": 1}
    m = Model.from_dict(impact(1e4, 1.5, 1e-4, 5, health=health, speed2=0.5))
    m.step()
    assert m.last_stats.cuts == 1 and m.last_stats.displacement_ratio <= 1.6e-4


# --------------------------------------------------------------------------- step cuts


def test_step_cut_is_two_half_steps():
    # speeds 1.5 and 0.5 m/s: the faster disc moves at 1 to 1.5 m/s throughout (equal
    # masses, momentum 2), so max |D| / r is 2e-4 to 3e-4 for dt = 1e-4 (every full step
    # fails a threshold of 1.6e-4) and 1e-4 to 1.5e-4 for dt/2 (every half step passes)
    health = {"max_displacement_ratio": 1.6e-4, "step_cuts": 1}
    cut = Model.from_dict(impact(1e4, 1.5, 1e-4, 300, health=health, speed2=0.5))
    half = Model.from_dict(impact(1e4, 1.5, 5e-5, 600, speed2=0.5))
    cuts, closed = [], 0
    for _ in range(300):
        cut.step()
        half.step(2)
        cuts.append(cut.last_stats.cuts)
        closed = max(closed, cut.last_stats.closed)
    assert set(cuts) == {1} and closed == 1
    np.testing.assert_allclose(cut.time, half.time, rtol=1e-14)
    np.testing.assert_allclose(cut.state.position, half.state.position, rtol=0, atol=1e-13)
    np.testing.assert_allclose(cut.state.rate, half.state.rate, rtol=0, atol=1e-11)
    # without cuts the same scene stops at the first step
    with pytest.raises(HealthStop) as info:
        Model.from_dict(impact(1e4, 1.0, 1e-4, 3, health={"max_displacement_ratio": 1.5e-4})).run()
    assert info.value.check == "displacement_ratio" and info.value.step == 1


def test_failed_cuts_are_reported():
    health = {"max_displacement_ratio": 1e-5, "step_cuts": 2}     # needs dt / 20: 2 cuts are not enough
    with pytest.raises(HealthStop) as info:
        Model.from_dict(impact(1e4, 1.0, 1e-4, 3, health=health)).run()
    # halvings tried: dt -> dt/2 -> dt/4, the first dt/4 step fails at the depth limit
    assert info.value.step == 1 and "after 2 step cuts;" in str(info.value)


# ----------------------------------------------------------------------------- the CLI


def test_cli_numerical_stop_exits_3_and_writes_the_last_good_state(tmp_path):
    path = write_scene(tmp_path, impact(1e4, 100.0, 1e-3, 20))
    out = tmp_path / "out"
    proc = run_cli("run", path, "--out", out, "--quiet")
    assert proc.returncode == 3, proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("ddaframe: numerical stop: step 7 ")
    assert "Traceback" not in proc.stderr and str(out) in lines[0]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == 6 and summary["stopped"]["check"] == "penetration_ratio"
    assert summary["stopped"]["discs"] == [0, 1]
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["finished"] is False and manifest["stopped"] == summary["stopped"]["message"]
    assert "final_state.csv" in manifest["files"]
    good = Model.from_dict(impact(1e4, 100.0, 1e-3, 20)).step(6)
    rows = (out / "final_state.csv").read_text().splitlines()
    x0 = float(rows[1].split(",")[1])
    assert x0 == good.state.position[0, 0]
    history = (out / "history.csv").read_text().splitlines()
    assert len(history) == 1 + 7          # header, step 0 and steps 1..6


def test_a_strain_that_makes_a_radius_negative_stops_the_run():
    """Soft discs (E = 1 kN/m^2) stacked on a floor under gravity: the lower one's strain
    passes -1 at step 164 (its radius r (1 + eps) <= 0) and it fell through the floor while
    the run went on to exit 0 (the penetration is over the natural radius, and the energy
    balanced); now a health stop names the disc, at the last good state."""
    scene = {"time": {"dt": 1e-3, "steps": 1000}, "gravity": [0.0, -9.8],
             "materials": {"m": {"density": 2.0, "young": 1.0, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.05], "radius": 0.05, "material": "m"},
                       {"center": [0.0, 0.15], "radius": 0.05, "material": "m"}],
             "walls": [{"points": [[-1.0, 0.0], [1.0, 0.0]], "material": "m"}],
             "contact": {"normal": {"stiffness": 1e4}}}
    m = Model.from_dict(scene)
    with pytest.raises(HealthStop) as info:
        m.run()
    assert info.value.check == "strain" and info.value.discs == (0,) and info.value.value <= -1.0
    assert m.state.strain.min() > -1.0 and m.state.position[:, 1].min() > 0.0      # above the floor
