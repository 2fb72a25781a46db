"""``ddaframe study``: observed orders of the integrators, probes, references, the CLI.

Needs matplotlib (``ddaframe study --plot``), from the ``test`` extra."""
from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import REPO, run_cli, run_cli_many, write_scene
from ddaframe.study import run_study

#: breathing mode of a free disc (r 0.5, E 1e4, nu 0.3, density 2): eps = (rate0 / w) sin(w t)
OMEGA = float(np.sqrt(4 * 1e4 / ((1 - 0.3) * 2.0 * 0.25)))
PERIOD = 2 * np.pi / OMEGA
T_PROBE = 3 * PERIOD / 8         # a multiple of every dt below: no interpolation error


def breathing_scene() -> dict:
    return {"time": {"dt": PERIOD / 64, "end": T_PROBE},
            "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "strain_rate": 1e-3}],
            "probes": [{"name": "strain", "kind": "disc", "disc": 0, "field": "strain",
                        "reference": float(1e-3 / OMEGA * np.sin(OMEGA * T_PROBE)),
                        "reference_source": "closed form: linear oscillator"}]}


@pytest.fixture(scope="module")
def breathing_study(tmp_path_factory):
    path = write_scene(tmp_path_factory.mktemp("study"), breathing_scene())
    dts = [PERIOD / 128, PERIOD / 256]
    return run_study(path, dts, ["shi", "trapezoidal", "central_difference"], ["direct"])


@pytest.mark.parametrize("integrator,order", [("shi", 1), ("trapezoidal", 2), ("central_difference", 2)])
def test_observed_order_matches_theory(breathing_study, integrator, order):
    # error = C h^p (1 + c1 w h + ...): the observed order between h and h/2 differs from p
    # by O(w h) for p = 1 (the next term is one order up) and O((w h)^2) for the symmetric
    # p = 2 schemes (their expansion has only even powers); w h = 2 pi / 128 = 0.049.
    wh = OMEGA * PERIOD / 128
    tol = wh if order == 1 else wh**2
    line = "central_difference/none" if integrator == "central_difference" else f"{integrator}/direct"
    observed = breathing_study.orders[line]["strain"]
    assert abs(observed - order) < tol, observed
    errors = [r.errors["strain"] for r in breathing_study.runs if r.integrator == integrator]
    assert errors[1] < errors[0]


def test_energy_balance_reference_and_trapezoidal_conservation(breathing_study):
    ref = breathing_study.references["energy_balance"]
    assert ref.value == 0.0 and not ref.relative and "energy conservation" in ref.source
    for r in breathing_study.runs:
        if r.integrator == "trapezoidal":
            # the trapezoidal rule conserves the quadratic energy of a linear system exactly:
            # round-off, ~ steps x eps
            assert r.errors["energy_balance"] < 1e-12
        if r.integrator == "shi":
            # Newmark(1/2, 1) dissipates: the energy only decreases (see test_health.py)
            assert r.values["energy_balance"] < 0


def test_probe_without_reference_uses_a_finer_run(tmp_path):
    scene = breathing_scene()
    del scene["probes"][0]["reference"]
    path = write_scene(tmp_path, scene)
    result = run_study(path, [PERIOD / 64, PERIOD / 128], ["shi"], ["direct", "cg"])
    ref = result.references["strain"]
    assert ref.source == f"finer run: trapezoidal, direct, dt={PERIOD / 512:g}"
    exact = 1e-3 / OMEGA * np.sin(OMEGA * T_PROBE)
    # trapezoidal at dt = T/512: relative error (w dt)^2 / 12 x w t ~ 3e-4 x 2.4
    assert abs(ref.value / exact - 1) < (OMEGA * PERIOD / 512) ** 2 / 12 * OMEGA * T_PROBE * 1.1
    assert result.reference_run.integrator == "trapezoidal"
    by = {(r.solver, r.dt): r for r in result.runs}
    # cg and direct solve the same system: the same values to the cg tolerance
    for dt in (PERIOD / 64, PERIOD / 128):
        assert by[("cg", dt)].values["strain"] == pytest.approx(by[("direct", dt)].values["strain"], rel=1e-8)
        assert by[("cg", dt)].solver_iterations > 0 and by[("direct", dt)].solver_iterations == 0


def test_probe_kinds_on_the_two_disc_collision():
    # the bundled scene's closed forms (validation/closed_forms.py) are met to the
    # first-order error of the paper's scheme: contact duration and restitution at
    # dt 1e-4 are within 2x of the measured dt-convergence ((validation) 0.0022, 0.0069)
    from ddaframe_validation.closed_forms import two_disc_collision
    duration, e = two_disc_collision(0.5, 0.5, 2.0, 2.0, 1e4, 1e4, 0.3, 0.3, 1e4, 1.0, 0.0)
    path = REPO / "ddaframe" / "scenes" / "two_disc_collision.yaml"
    result = run_study(path, [2e-4, 1e-4], ["shi"], ["direct"])
    # the scene states the closed form's values as computed once; expm's matrix products
    # round by the CPU's BLAS kernel (two CPUs measured 4e-16 apart on the restitution),
    # so the values agree to 1e-13, not to the bit
    assert result.references["contact_duration"].value == pytest.approx(duration, rel=1e-13)
    assert result.references["restitution"].value == pytest.approx(e, rel=1e-13)
    by = {r.dt: r for r in result.runs}
    assert by[1e-4].errors["contact_duration"] < 2 * 0.0022
    assert by[1e-4].errors["restitution"] < 2 * 0.0069
    # first order: halving dt halves the error; the next term of the error, O(w dt) with
    # w dt ~ 0.02 here, and the measured ladder (docs/accuracy.md: ratios 1.88 and 2.00)
    # stay well inside 2 +- 15 %; a second-order error would give 4, a stalled one 1
    for name in ("contact_duration", "restitution"):
        ratio = by[2e-4].errors[name] / by[1e-4].errors[name]
        assert 1.7 < ratio < 2.3, (name, ratio)


def test_study_cli_writes_json_and_a_work_precision_plot(tmp_path):
    out_json, out_png = tmp_path / "s.json", tmp_path / "wp.png"
    path = write_scene(tmp_path, breathing_scene())
    proc = run_cli("study", path, "--dt", f"{PERIOD / 32},{PERIOD / 64}",
                   "--integrator", "shi,central_difference", "--json", out_json, "--plot", out_png,
                   "--quiet", timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "observed order shi/direct" in proc.stdout and "err strain" in proc.stdout
    data = json.loads(out_json.read_text())
    assert len(data["runs"]) == 4 and set(data["orders"]) == {"shi/direct", "central_difference/none"}
    run = data["runs"][0]
    for key in ("integrator", "solver", "dt", "steps", "wall_s", "contact_iterations",
                "solver_iterations", "cuts", "stopped", "values", "errors"):
        assert key in run
    assert out_png.stat().st_size > 10_000


def test_study_tolerance_ladder_beside_the_dt_ladder(tmp_path):
    """--tolerance adds error-controlled runs on every line: their own line in the table, the
    JSON and the orders (the slope against log tolerance), and on the one diagram."""
    out_json, out_png = tmp_path / "s.json", tmp_path / "wp.png"
    path = write_scene(tmp_path, breathing_scene())
    proc = run_cli("study", path, "--dt", f"{PERIOD / 32},{PERIOD / 64}", "--tolerance", "1e-7,1e-8,1e-9",
                   "--integrator", "trapezoidal", "--json", out_json, "--plot", out_png, "--quiet",
                   timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "error against tolerance, slope trapezoidal/direct tolerance" in proc.stdout
    data = json.loads(out_json.read_text())
    controlled = [r for r in data["runs"] if r["tolerance"]]
    assert [r["tolerance"] for r in controlled] == [1e-7, 1e-8, 1e-9]
    assert set(data["orders"]) == {"trapezoidal/direct", "trapezoidal/direct tolerance"}
    # a tighter tolerance takes more steps and gives a smaller error (the breathing amplitude
    # l eps is about 1.5e-6 m = 3e-6 of the radius: these tolerances are its fractions)
    steps = [r["steps"] for r in controlled]
    errors = [r["errors"]["strain"] for r in controlled]
    assert steps == sorted(steps) and steps[0] < steps[-1] and errors[-1] < errors[0]
    assert out_png.stat().st_size > 10_000


BAD = {
    "no-ladder": ([], ["--dt", "--tolerance"]),
    "tolerance-above-1": (["--tolerance", "2"], ["--tolerance", "below 1"]),
    "dt-not-a-number": (["--dt", "1e-3,abc"], ["--dt", "'abc'"]),
    "dt-negative": (["--dt=-1e-3"], ["--dt", "'-1e-3'", "> 0"]),
    "unknown-integrator": (["--dt", "1e-3", "--integrator", "shi,euler"], ["--integrator", "'euler'", "trapezoidal"]),
    "unknown-solver": (["--dt", "1e-3", "--solver", "lu"], ["--solver", "'lu'", "direct, cg"]),
    "tolerance-without-estimate": (["--tolerance", "1e-3", "--integrator", "shi,conserving"],
                                   ["--tolerance", "conserving", "generalized_alpha"]),
    "json-dir-missing": (["--dt", "1e-3", "--json", "NOWHERE/x.json"], ["--json", "does not exist"]),
    # the probes would be read at another time than the scene's end
    "dt-not-dividing": (["--dt", f"{PERIOD / 64!r},1e-3"], ["--dt: 0.001 does not divide the run time"]),
    "dt-longer-than-the-run": (["--dt", "1"], ["--dt: 1 does not divide the run time"]),
    "first-dt-without-tolerance": (["--dt", repr(PERIOD / 64), "--first-dt", "1e-3"],
                                   ["--first-dt", "without --tolerance"]),
    "first-dt-infinite": (["--tolerance", "1e-3", "--first-dt", "inf"], ["--first-dt: inf", "finite number >= 1e-12"]),
    # (it passed, and the scene's time.dt was blamed for it)
    "first-dt-below-the-smallest-step": (["--tolerance", "1e-3", "--first-dt", "1e-300"],
                                         ["--first-dt: 1e-300 is not allowed", "finite number >= 1e-12"]),
    # the option named, not the scene key it becomes
    "dt-below-the-smallest": (["--dt", "1e-20"], ["--dt: 1e-20 is below the smallest step", "1e-12 s"]),
    "end-too-long": (["--dt", repr(PERIOD / 64), "--end", "1e300"], ["--dt:", "at most 1e+12 steps"]),
    "reference-dt-infinite": (["--dt", repr(PERIOD / 64), "--reference-dt", "inf"],
                              ["--reference-dt: inf", "finite number > 0"]),
}


def test_study_bad_arguments_exit_2_in_one_line_and_write_nothing(tmp_path):
    path = write_scene(tmp_path, breathing_scene())
    jobs = {k: ["study", path, *[str(tmp_path / a) if a.startswith("NOWHERE") else a for a in args]]
            for k, (args, _) in BAD.items()}
    results = run_cli_many(jobs)
    for case, (_, fragments) in BAD.items():
        proc = results[case]
        assert proc.returncode == 2, (case, proc.stderr)
        lines = proc.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("ddaframe: error: "), (case, proc.stderr)
        for f in fragments:
            assert f in lines[0], (case, f, lines[0])
        assert proc.stdout == ""
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.yaml"]


def test_study_names_the_line_of_a_scene_error(tmp_path):
    data = breathing_scene()
    data["materials"]["m"]["young"] = -1.0
    path = write_scene(tmp_path, data)
    study, check = (run_cli(cmd, path, *args) for cmd, args in (("study", ("--dt", "1e-3")), ("check", ())))
    assert study.returncode == check.returncode == 2
    assert study.stderr == check.stderr and "materials.m.young (line " in study.stderr, study.stderr


def test_run_writes_the_probe_values_into_the_summary(tmp_path):
    from ddaframe.study import Study
    path = REPO / "ddaframe" / "scenes" / "two_disc_collision.yaml"
    proc = run_cli("run", path, "--out", tmp_path / "out", "--quiet")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    fresh = Study(path).run(1e-4, "shi", "auto").values         # the scene's own settings
    assert set(summary["probes"]) == {"contact_duration", "restitution"}
    for name, value in summary["probes"].items():
        assert value == pytest.approx(fresh[name], rel=1e-12)


def test_a_probe_time_after_the_end_is_a_warning(tmp_path):
    """Not an error: a scene shortened for a try (--set time.steps=...) keeps its probes."""
    data = breathing_scene()
    data["probes"][0].update(reduce="at", time=100.0)
    proc = run_cli("check", write_scene(tmp_path, data))
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.startswith("ddaframe: warning: ") and proc.stderr.count("\n") == 1, proc.stderr
    assert "probes[0].time = 100 s is after the end of the run" in proc.stderr
    assert f"({T_PROBE:g} s)" in proc.stderr and "null in summary.json" in proc.stderr


def test_a_probe_the_run_did_not_reach_is_null_in_the_summary(tmp_path):
    """--steps ends the run before the probe's time: the value is NaN, which JSON has
    not; summary.json says null (and parses as strict JSON)."""
    data = breathing_scene()
    data["probes"][0].update(reduce="at", time=T_PROBE)
    out = tmp_path / "out"
    proc = run_cli("run", write_scene(tmp_path, data), "--out", out, "--quiet", "--steps", "3")
    assert proc.returncode == 0, proc.stderr

    def refuse(name):
        raise ValueError(f"not JSON: {name}")
    summary = json.loads((out / "summary.json").read_text(), parse_constant=refuse)
    assert summary["probes"] == {"strain": None}


def _collision(**extra) -> dict:
    """The two-disc collision (one moving at 1 m/s), 0.05 s, with a probe of disc 0's
    velocity at 0.0123 s."""
    scene = {"time": {"dt": 1e-3, "end": 0.05},
             "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [1.0, 0.0]},
                       {"center": [1.0, 0.0], "radius": 0.5, "material": "m"}],
             "contact": {"normal": {"stiffness": 1e4}},
             "probes": [{"name": "vx", "kind": "disc", "disc": 0, "field": "vx", "reduce": "at", "time": 0.0123}]}
    scene.update(extra)
    return scene


def test_a_study_keeps_the_scene_beside_the_step_the_integrator_and_the_solver(tmp_path):
    """A study changes the step, the integrator's name and the solver's name only: the
    integrator's dynamics and rho_infinity and a tolerance run's dt_max stay the scene's,
    so each study run is the run of ``ddaframe run`` at that setting (they replaced whole
    mappings: a dynamics of 0.5 ran at 1, and dt_max was dropped, 8 steps against 42)."""
    from ddaframe import Model
    scene = _collision(integrator={"name": "generalized_alpha", "rho_infinity": 1.0, "dynamics": 0.5})
    scene["time"].update({"tolerance": 1e-2, "dt_max": 1.2e-3})
    scene["output"] = {"every": 50}        # the end only, as the study's tolerance runs
    path = write_scene(tmp_path, scene)
    result = run_study(path, [1e-3], ["generalized_alpha"], ["direct"], tolerances=[1e-2], tolerance_dt=1e-3)
    fixed, controlled = result.runs
    straight = Model.from_yaml(path)
    straight.run()
    assert controlled.tolerance == 1e-2 and controlled.steps == straight.step_count
    scene["time"], scene["output"] = {"dt": 1e-3, "end": 0.05}, {}
    plain = Model.from_dict(scene, base_dir=tmp_path)
    values = []
    plain.run(callback=lambda m: values.append((m.time, m.state.rate[0, 0])))
    assert fixed.steps == 50 and plain.scene.dynamics == 0.5
    assert fixed.values["vx"] == pytest.approx(np.interp(0.0123, *zip(*values)), rel=1e-12)


def test_friction_under_the_slots_other_name_is_not_conservative():
    """The energy balance's reference is 0 only without dissipation: friction named under
    ``tangential`` (the shear slot's other name) counts (it was taken as conservative), and
    so does a dynamic ratio below 1."""
    from ddaframe.scene.build import build_scene
    from ddaframe.study import conservative
    contact = {"normal": {"stiffness": 1e4}, "tangential": {"law": "coulomb_friction", "friction": 0.5}}
    assert not conservative(build_scene(_collision(contact=contact)))
    assert conservative(build_scene(_collision()))
    assert not conservative(build_scene(_collision(integrator={"name": "shi", "dynamics": 0.5})))


def test_a_tolerance_study_takes_a_first_step_that_does_not_divide_the_run_time(tmp_path):
    """The tolerance runs land on the end whatever their first step, and so does their
    warm-up now (it was a fixed-step run, which refused the step naming ``dt``). Its wall
    times leave the kernels' compile out (``kernels.CompileTime``)."""
    path = write_scene(tmp_path, _collision())
    result = run_study(path, [], ["generalized_alpha"], ["direct"], tolerances=[1e-3], tolerance_dt=3e-3)
    (run,) = result.runs
    assert run.tolerance == 1e-3 and run.stopped is None and run.steps > 0 and run.wall_s > 0
