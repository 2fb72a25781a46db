"""``ddaframe run --set / --log-json``, the probe columns of the history and ``ddaframe plot``.

Needs matplotlib (``ddaframe plot``), from the ``test`` extra."""
from __future__ import annotations

import json
import re

import numpy as np
import pytest

from conftest import SCENES, SMALL_SCENE_YAML as SMALL_SCENE
from ddaframe import Model
from ddaframe.cli import main
from ddaframe.output import read_history

COLLISION = SCENES / "two_disc_collision.yaml"


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_set_changes_the_scene_and_the_resolved_scene_says_so(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet",
                       "--set", "contact.normal.stiffness=2e4", "--set", "time.steps=120",
                       "--set", "discs.0.velocity=[0.5, 0]")
    assert code == 0, err
    resolved = json.loads((out / "scene.resolved.json").read_text())
    assert resolved["contact"]["normal"]["stiffness"] == 2e4
    assert resolved["time"]["steps"] == 120 and resolved["discs"][0]["velocity"] == [0.5, 0.0]
    assert json.loads((out / "summary.json").read_text())["steps"] == 120
    # the same as changing the scene by hand
    import yaml
    data = yaml.safe_load(COLLISION.read_text())
    data["contact"]["normal"]["stiffness"] = 2e4
    data["time"]["steps"] = 120
    data["discs"][0]["velocity"] = [0.5, 0]
    model = Model.from_dict(data, base_dir=SCENES).run()
    final = np.loadtxt(out / "final_state.csv", delimiter=",", skiprows=1, usecols=(1, 2))
    np.testing.assert_array_equal(final, model.state.position)


def test_set_null_turns_a_health_check_off_and_elsewhere_gives_the_default(tmp_path, capsys):
    """``--set health.max_initial_overlap=null`` is null as in a scene file (not checked):
    overlapping discs run (it deleted the key, and the default 0.01 refused them); null for
    a key whose null is no value of its own (output.every) still gives the default."""
    out = tmp_path / "out"
    overlap = ("--set", "discs.1.center=[0.5, 0]")
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--steps", "2", *overlap)
    assert code == 2 and "health.max_initial_overlap" in err and not out.exists()
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--steps", "2", *overlap,
                       "--set", "health.max_initial_overlap=null", "--set", "health.max_penetration_ratio=null",
                       "--set", "output.every=null")
    assert code == 0, err
    resolved = json.loads((out / "scene.resolved.json").read_text())
    assert resolved["health"]["max_initial_overlap"] is None and resolved["health"]["max_penetration_ratio"] is None
    assert resolved["output"]["every"] == 1


def test_only_the_health_limits_take_null_as_a_value_of_their_own():
    """``null_is_a_value`` read from the schema: the fields that take null and have another
    default. Any field added with that property gets null from --set and sweeps too."""
    import typing
    from ddaframe.scene import schema
    from ddaframe.scene.overrides import null_is_a_value
    names = {"health." + n for n, f in schema.Health.model_fields.items()
             if f.default is not None and type(None) in typing.get_args(f.annotation)}
    assert names == {"health.max_penetration_ratio", "health.max_energy_growth", "health.max_backward_error",
                     "health.max_initial_overlap"}
    assert all(null_is_a_value(n) for n in names)
    assert not any(null_is_a_value(n) for n in ("health.step_cuts", "output.every", "time.steps",
                                                 "discs.0.velocity", "materials.sand.young", "health"))


@pytest.mark.parametrize("assignment, words", [
    ("contact.normal.stiffness", ["expected key.path=value"]),
    ("contact.normal.stiffness=", ["no value after '='"]),
    ("contact..stiffness=1", ["empty part"]),
    ("discs.7.radius=1", ["discs is a list of 2 items", "'7'", "0 to 1"]),
    ("discs.x.radius=1", ["discs is a list of 2 items", "'x'"]),
    ("time.dt.value=1", ["time.dt is 0.0001", "no key 'value'", "allowed: time.dt=value"]),
    ("contact.normal.stifness=1e4", ["contact.normal.stifness", "stiffness"]),
    ("contact.normal.stiffness=-5", ["contact.normal.stiffness (from --set)", "-5"]),
    # a key of a mapping the change made (it was named with the line of the scene's materials:)
    ("materials.new.density=1", ["materials.new.young (from --set)", "required key is missing"]),
    ("discs.0.velocity=[1, ", ["not valid YAML", "allowed: a YAML value"]),
    # a check of one field against another names the changed value (it named the scene's line)
    ("time.dt_min=1e-5", ["time (line 4; time.dt_min from --set)", "allowed: dt_min only with time.tolerance"]),
])
def test_bad_set_is_one_line_and_writes_nothing(tmp_path, capsys, assignment, words):
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--set", assignment)
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("ddaframe: error: ") and "Traceback" not in err
    for w in words:
        assert w in err, (w, err)
    assert not out.exists() and stdout == ""


def test_log_json_has_one_line_per_report(tmp_path, capsys):
    out, log = tmp_path / "out", tmp_path / "log.jsonl"
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--steps", "95",
                       "--log-json", log, "--log-every", "10")
    assert code == 0, err
    lines = [json.loads(x) for x in log.read_text().splitlines()]
    assert [x["event"] for x in lines] == ["start"] + ["report"] * 10 + ["end"]
    assert [x["step"] for x in lines[1:-1]] == [10, 20, 30, 40, 50, 60, 70, 80, 90, 95]
    assert lines[-1]["status"] == "finished" and lines[-1]["step"] == 95
    for x in lines[1:-1]:
        assert x["steps_per_s"] > 0 and x["eta_s"] >= 0
        assert x["time"] == pytest.approx(x["step"] * 1e-4, rel=1e-12)
        assert set(x) >= {"wall_s", "contacts", "candidates", "contact_iterations", "solver_iterations"}
    assert lines[-2]["eta_s"] == 0
    assert [x["contacts"] for x in lines[1:4]] == [1, 1, 1]                 # the discs are in contact


def test_an_error_controlled_run_reports_its_eta_by_simulated_time_and_warns_at_dt_min_at_once(tmp_path, capsys):
    """Under time.tolerance the number of steps is unknown: the ETA is the wall time left at
    the simulated time's pace so far, and the first step accepted at dt_min above the
    tolerance is reported when it is taken (a tolerance the steps cannot meet ran for hours
    and said so only at the end). Tolerance 1e-8 of the radius under ``shi`` (first order)
    with dt_min = dt / 10: every step is at dt_min, from the first."""
    out, log = tmp_path / "out", tmp_path / "log.jsonl"
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--log-json", log,
                       "--log-every", "100", "--set", "time={dt: 1.0e-4, end: 0.01, tolerance: 1.0e-8, "
                       "dt_min: 1.0e-5}", "--set", "output.every=10")
    assert code == 0, err
    lines = [json.loads(x) for x in log.read_text().splitlines()]
    warnings = [x for x in lines if x["event"] == "warning"]
    assert len(warnings) == 1 and warnings[0]["step"] == 1, warnings
    assert "time.dt_min = 1e-05 s" in warnings[0]["message"] and "allowed:" in warnings[0]["message"]
    assert err.count("was accepted at time.dt_min") == 1        # once, when it happened,
    assert re.search(r"time.tolerance: (\d+) of \1 steps were accepted at time.dt_min", err)   # and at the end
    reports = [x for x in lines if x["event"] == "report"]
    assert len(reports) >= 5
    for x in reports[:-1]:      # steps of 1e-5 s at an even pace: eta = wall (end - t) / t
        assert x["eta_s"] == pytest.approx(x["wall_s"] * (0.01 - x["time"]) / x["time"], rel=1e-9)
    assert reports[-1]["eta_s"] == 0


def test_log_json_may_go_into_the_output_directory(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--steps", "20",
                       "--log-json", out / "logs" / "run.jsonl")
    assert code == 0, err
    assert json.loads((out / "logs" / "run.jsonl").read_text().splitlines()[-1])["status"] == "finished"
    assert "logs/run.jsonl" in json.loads((out / "manifest.json").read_text())["files"]


def test_a_log_json_that_is_an_input_or_an_existing_file_is_refused(tmp_path, capsys):
    """The --log-json file is replaced by the run: given the scene itself, the scene was
    deleted and written over with the log (exit 0); another existing file outside the
    output directory needs --overwrite. One line each, exit 2, nothing written."""
    scene = tmp_path / "scene.yaml"
    scene.write_bytes(COLLISION.read_bytes())
    notes = tmp_path / "notes.txt"
    notes.write_text("mine\n")
    for log, expected in ((scene, "is a file the scene reads"), (notes, "exists; allowed: a new file, or --overwrite")):
        code, out_text, err = run(capsys, "run", scene, "--out", tmp_path / "out", "--quiet", "--log-json", log)
        assert code == 2 and expected in err and err.count("\n") == 1, err
        assert not (tmp_path / "out").exists()
    assert scene.read_bytes() == COLLISION.read_bytes() and notes.read_text() == "mine\n"
    code, _, err = run(capsys, "run", scene, "--out", tmp_path / "out", "--quiet", "--steps", "5",
                       "--log-json", notes, "--overwrite")
    assert code == 0, err
    assert notes.read_text().startswith('{"event": "start"')


def test_bad_log_json_is_an_input_error(tmp_path, capsys):
    code, _, err = run(capsys, "run", COLLISION, "--out", tmp_path / "out", "--quiet",
                       "--log-json", tmp_path / "missing" / "log.jsonl")
    assert code == 2 and "--log-json" in err and not (tmp_path / "out").exists()


def test_history_carries_the_probe_signals_with_units(tmp_path, capsys):
    """The restitution probe is -(v_n at the end) / (v_n at the start) of the recorded
    relative normal velocity; the history column is that velocity, so the same ratio of
    its last and first rows gives the probe's value exactly."""
    out = tmp_path / "out"
    assert run(capsys, "run", COLLISION, "--out", out, "--quiet")[0] == 0
    history, units = read_history(out / "history.csv")
    assert units["probe.restitution.normal_velocity"] == "m/s"
    assert units["probe.contact_duration.overlap"] == "m" and units["total"] == "kN m"
    vn = history["probe.restitution.normal_velocity"]
    summary = json.loads((out / "summary.json").read_text())
    assert -vn[-1] / vn[0] == summary["probes"]["restitution"]
    overlap = history["probe.contact_duration.overlap"]
    assert overlap[0] == pytest.approx(0.0, abs=1e-15) and overlap.max() > 0 and overlap[-1] < 0


def test_a_contact_the_run_did_not_see_end_has_no_duration_or_restitution(tmp_path, capsys):
    """Stopped at step 100 of the collision (the discs still overlap: the contact lasts
    about 300 steps) or before any step, the contact duration and the restitution are null
    (they were 0.01 s and -0.50, and at 0 steps 0 and -1.0: the overlap and the relative
    velocity of the last step taken as the contact's end); the whole run gives both."""
    probes = {}
    for steps in ("0", "100", None):
        out = tmp_path / f"out_{steps}"
        extra = ("--steps", steps) if steps is not None else ()
        assert run(capsys, "run", COLLISION, "--out", out, "--quiet", *extra)[0] == 0
        probes[steps] = json.loads((out / "summary.json").read_text())["probes"]
        history, _ = read_history(out / "history.csv")
        if steps == "100":
            assert history["probe.contact_duration.overlap"][-1] > 0      # still in contact
    for steps in ("0", "100"):
        assert probes[steps]["contact_duration"] is None and probes[steps]["restitution"] is None
    assert probes[None]["contact_duration"] > 0 and 0 < probes[None]["restitution"] <= 1


def test_plot_draws_the_figures_of_a_run(tmp_path, capsys):
    out = tmp_path / "out"
    assert run(capsys, "run", COLLISION, "--out", out, "--quiet", "--steps", "60",
               "--set", "output.series_every=30")[0] == 0
    code, stdout, err = run(capsys, "plot", out)
    assert code == 0, err
    names = sorted(p.name for p in (out / "plots").iterdir())
    assert names == ["contacts.png", "energy.png", "force_chains.png", "probes.png"]
    for name in names:
        assert (out / "plots" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert stdout.count("\n") == 4


def test_plot_draws_the_force_chains_of_a_scene_with_walls(tmp_path, capsys):
    """A disc-wall contact is a line of the contacts block to a wall point, which is a
    point of that block, not a disc: the figure draws it there."""
    import meshio
    import yaml
    from ddaframe_validation.walls import R, disc, scene
    from ddaframe.plots import force_chains
    path = tmp_path / "wall.yaml"
    path.write_text(yaml.safe_dump(scene([disc((0.0, R)), disc((2 * R, R))],
                                         [{"points": [[-2, 0], [2, 0]], "material": "steel"}], steps=20,
                                         output={"series_every": 10})))
    out = tmp_path / "out"
    assert run(capsys, "run", path, "--out", out, "--quiet")[0] == 0
    code, _, err = run(capsys, "plot", out)
    assert code == 0, err
    assert (out / "plots" / "force_chains.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    last = sorted((out / "series").glob("contacts_*.vtu"))[-1]
    contacts = meshio.read(last)
    assert contacts.points.shape[0] > 2       # the two discs, then the wall points
    figure = force_chains(meshio.read(str(last).replace("contacts_", "discs_")), contacts,
                          tmp_path / "chains.png")
    assert figure.is_file()


def test_plot_of_a_directory_without_a_history_is_an_input_error(tmp_path, capsys):
    code, _, err = run(capsys, "plot", tmp_path, "--out", tmp_path / "figs")
    assert code == 2 and "no history.csv" in err and err.count("\n") == 1
    assert not (tmp_path / "figs").exists()


@pytest.fixture(scope="module")
def series_run(tmp_path_factory):
    """A run with a series (frames at steps 0, 30 and 60), to be copied and damaged."""
    out = tmp_path_factory.mktemp("series_run") / "out"
    code = main([str(a) for a in ("run", COLLISION, "--out", out, "--quiet", "--steps", "60",
                                  "--set", "output.series_every=30")])
    assert code == 0
    return out


def _header_only(path):
    path.write_text(path.read_text().splitlines()[0] + "\n")


#: id -> (the damage done to a copy of the run, fragments of the one error line)
DAMAGED = {
    "missing-frame": (lambda d: (d / "series" / "discs_000000060.vtu").unlink(),
                      ["discs_000000060.vtu does not exist (series.pvd lists it)"]),
    "corrupt-frame": (lambda d: (d / "series" / "contacts_000000060.vtu").write_text("<VTKFile"),
                      ["contacts_000000060.vtu cannot be read"]),
    "corrupt-pvd": (lambda d: (d / "series.pvd").write_text("<VTKFile"), ["series.pvd cannot be read"]),
    "corrupt-summary": (lambda d: (d / "summary.json").write_text("{bad"),
                        ["summary.json is not readable JSON"]),
    "summary-not-a-mapping": (lambda d: (d / "summary.json").write_text("[1, 2]"),
                              ["summary.json holds a list, not a mapping"]),
    "header-only-history": (lambda d: _header_only(d / "history.csv"),
                            ["history.csv has no rows, only its header"]),
    "history-without-a-column": (lambda d: (d / "history.csv").write_text("time [s],total [kN m]\n0,0\n"),
                                 ["history.csv has no column 'kinetic'"]),
}


@pytest.mark.parametrize("case", list(DAMAGED))
def test_plot_of_a_damaged_run_is_one_line_and_writes_no_figure(series_run, tmp_path, capsys, case):
    # guards: a damaged input gave a traceback (meshio's ReadError, JSONDecodeError, numpy's
    # zero-size ValueError), after energy.png, contacts.png and probes.png were written
    import shutil
    damage, words = DAMAGED[case]
    run_dir = tmp_path / "run"
    shutil.copytree(series_run, run_dir)
    damage(run_dir)
    code, stdout, err = run(capsys, "plot", run_dir)
    assert code == 2 and stdout == "" and err.count("\n") == 1, err
    assert err.startswith("ddaframe: error: plot: ")
    for word in words:
        assert word in err, err
    assert not (run_dir / "plots").exists()


def test_plot_into_a_directory_below_a_file_is_one_line(series_run, tmp_path, capsys):
    # guards: --out below a regular file raised NotADirectoryError from the mkdir
    (tmp_path / "notdir").write_text("")
    code, _, err = run(capsys, "plot", series_run, "--out", tmp_path / "notdir" / "sub")
    assert code == 2 and err.count("\n") == 1, err
    assert f"{tmp_path / 'notdir' / 'sub'} cannot be made: {tmp_path / 'notdir'} is a file" in err


def test_compile_time_is_reported_and_kept_out_of_the_time_per_step(tmp_path):
    """A kernel compiled inside the run (here: a fresh numba function that the progress
    object's start calls) is in ``wall_s`` and ``compile_s``, and not in ``s_per_step``.
    The first call's time is its compile (the compiler lock held) plus a run of
    microseconds, so ``compile_s`` holds at least 90 % of it."""
    import time

    import numba

    from conftest import small_scene
    from ddaframe import kernels
    from ddaframe.runner import run_to_directory

    before = kernels.name()
    kernels.use("numba")
    fresh = numba.njit(lambda x: 2.0 * x + 1.0)
    called = []

    class CompilesAtStart:
        def start(self, model):
            t0 = time.perf_counter()
            fresh(1.0)
            called.append(time.perf_counter() - t0)

        def step(self, model):
            pass

        def close(self, model, status, message=None):
            pass

    try:
        outcome = run_to_directory(Model.from_dict(small_scene()), tmp_path, scene_path=tmp_path / "scene.yaml",
                                   progress=CompilesAtStart(), handle_signals=False)
    finally:
        kernels.use(before)
    s = outcome.summary
    assert s == json.loads((tmp_path / "summary.json").read_text())
    assert 0.9 * called[0] <= s["compile_s"] <= s["wall_s"]
    assert s["s_per_step"] == pytest.approx((s["wall_s"] - s["compile_s"]) / s["steps"], rel=1e-12)
    kernels.use("numba")
    try:
        with kernels.CompileTime() as again:       # compiled now: calling it compiles nothing
            fresh(2.0)
    finally:
        kernels.use(before)
    assert again.seconds == 0.0


def test_the_last_line_names_the_compile_time_from_its_threshold(tmp_path, capsys, monkeypatch):
    """At or above ``cli.COMPILE_NOTED_S`` the run's last line says how much of the wall
    time the kernels' compile took (here the threshold is lowered to 0)."""
    from conftest import write_scene
    from ddaframe import cli

    scene = write_scene(tmp_path, SMALL_SCENE)
    monkeypatch.setattr(cli, "COMPILE_NOTED_S", 0.0)
    code, out, _ = run(capsys, "run", scene, "--out", tmp_path / "a")
    assert code == 0 and re.search(r"ms/step, of the wall time \d+\.\d s compiling the kernels", out)
    monkeypatch.setattr(cli, "COMPILE_NOTED_S", float("inf"))
    code, out, _ = run(capsys, "run", scene, "--out", tmp_path / "b")
    assert code == 0 and "compiling" not in out and "ms/step; outputs in" in out


def test_a_health_stop_writes_the_last_good_state_in_the_history(tmp_path, capsys):
    """A run that stops on a health check ends its history at the last good state, as its
    series, final state and summary do (the history stopped at the last multiple of
    output.every before it: here step 4 of 5)."""
    out = tmp_path / "out"
    code, _, err = run(capsys, "run", COLLISION, "--out", out, "--quiet", "--set", "health.max_penetration_ratio=1e-3",
                       "--set", "output.series_every=4", "--set", "output.every=4")
    assert code == 3 and "the model is at the last good state (step 5)" in err, err
    history = read_history(out / "history.csv")[0]
    assert history["step"].tolist() == [0, 4, 5]
    assert json.loads((out / "summary.json").read_text())["steps"] == 5
    final = np.loadtxt(out / "final_state.csv", delimiter=",", skiprows=1, usecols=(1, 2))
    model = Model.from_yaml(COLLISION).step(5)
    np.testing.assert_array_equal(final, model.state.position)
    assert history["kinetic"][-1] == pytest.approx(model.energy()["kinetic"], rel=1e-15)


def test_the_phase_times_leave_out_the_compiling_within_them():
    """A kernel compiled within a phase (as a first run after an install compiles in
    whichever phase calls a kernel first) is not that phase's time, nor the rest's
    (``update``): each holds the microseconds of the call, under 10 % of the compile
    (measured about 0.1 s for a fresh function; before, the phases held all of it)."""
    import time

    import numba

    from ddaframe import kernels
    from ddaframe.timing import PhaseTimes

    before = kernels.name()
    kernels.use("numba")
    try:
        times = PhaseTimes()
        for name in ("solve", "update"):
            fresh = numba.njit(lambda x: 3.0 * x - 1.0)
            t0, c0 = time.perf_counter(), kernels.compile_seconds()
            if name == "update":
                mark = times.start()
                fresh(1.0)
                times.add_rest("update", mark)
            else:
                with times.phase(name):
                    fresh(1.0)
            took, compiled = time.perf_counter() - t0, kernels.compile_seconds() - c0
            assert compiled >= 0.9 * took > 0
            assert 0.0 <= times.seconds[name] < 0.1 * compiled, (name, times.seconds, compiled)
    finally:
        kernels.use(before)


def test_out_of_memory_is_one_line(capsys, monkeypatch, tmp_path):
    """A MemoryError (numpy's, or numba's 'Allocation failed') is one line, exit 1, with no
    traceback (it printed one)."""
    from ddaframe import model as model_module

    def crowded(*args, **kwargs):
        raise MemoryError("Unable to allocate 1.2 TiB for an array with shape (80000000000,)")

    monkeypatch.setattr(model_module.Model, "from_yaml", crowded)
    code, out, err = run(capsys, "run", COLLISION, "--out", tmp_path / "out", "--quiet")
    assert code == 1 and err.count("\n") == 1 and err.startswith("ddaframe: out of memory: Unable to allocate"), err
    assert not (tmp_path / "out").exists()
