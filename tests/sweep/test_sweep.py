"""``ddaframe sweep`` (ddaframe/sweep/): a small sweep on a local Dask cluster of two worker
processes, compared with the same runs done one after the other in this process; a stopped
run reported while the others finish; a rerun that redoes only the missing and the stopped
run (through ``--scheduler``, on a cluster this test starts); bad input as one line, exit 2,
nothing written.

Needs dask[distributed] and matplotlib (the sweep plot), from the ``test`` extra."""
from __future__ import annotations

import contextlib
import csv
import hashlib
import io
import json
import shutil
import sys
from pathlib import Path

import pytest

from ddaframe import cli, kernels, sweep
from ddaframe.model import Model
from ddaframe.probes import ProbeRecorder
from ddaframe.runner import run_to_directory

REPO = Path(__file__).resolve().parents[2]
BASE = REPO / "ddaframe" / "scenes" / "two_disc_collision.yaml"

# 300 steps (0.03 s) hold the whole contact at these stiffnesses (0.024 s and 0.020 s).
SWEEP = """\
base: base.yaml
set: {time.steps: 300}
grid:
  contact.normal.stiffness: [2.0e+4, 4.0e+4]
  discs.0.velocity.0: [0.5, 1.0]
runs:
  - name: too-deep          # the overlap check stops this run: a stopped run, not bad input
    set: {health.max_penetration_ratio: 1.0e-3}
collect:
  duration: probes.contact_duration
  restitution: probes.restitution
  total_energy: energy.total
  steps: steps
plot: {x: contact.normal.stiffness, y: [duration, restitution], group: discs.0.velocity.0}
"""
NAMES = ["00_stiffness=20000_velocity.0=0.5", "01_stiffness=20000_velocity.0=1",
         "02_stiffness=40000_velocity.0=0.5", "03_stiffness=40000_velocity.0=1", "04_too-deep"]
COLLECTED = ("duration", "restitution", "total_energy", "steps")


def _main(*args) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = cli.main([str(a) for a in args])
    return rc, out.getvalue(), err.getvalue()


def _rows(out: Path) -> dict[str, dict]:
    with open(out / "sweep.csv", newline="") as fh:
        return {row["name"]: row for row in csv.DictReader(fh)}


def _write_sweep(directory: Path, text: str = SWEEP) -> Path:
    (directory / "base.yaml").write_text(BASE.read_text())
    path = directory / "sweep.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """The sweep, once, on a LocalCluster of 2 worker processes."""
    d = tmp_path_factory.mktemp("sweep")
    path = _write_sweep(d)
    rc, out, err = _main("sweep", path, "--out", d / "out", "--workers", "2", "--quiet")
    return d, path, d / "out", rc, out, err


def test_sweep_on_two_workers_reports_every_run(swept):
    _, _, out, rc, stdout, stderr = swept
    assert rc == 3, stderr                       # one run stopped: exit 3, the others written
    assert stdout == ""                          # --quiet
    assert stderr.strip().splitlines() == [
        f"ddaframe: sweep: 1 of 5 runs did not finish (1 stopped, 0 failed); see {out / 'sweep.csv'}"]
    rows = _rows(out)
    assert list(rows) == NAMES
    assert list(next(iter(rows.values()))) == [
        "name", "contact.normal.stiffness", "discs.0.velocity.0", "health.max_penetration_ratio",
        "status", "reused", "wall_s", *COLLECTED, "message"]
    for name in NAMES[:4]:
        row = rows[name]
        assert (row["status"], row["reused"], row["message"]) == ("finished", "false", "")
        assert row["steps"] == "300" and float(row["wall_s"]) > 0
        assert row["health.max_penetration_ratio"] == "1.0"      # the base's value, filled in
        manifest = json.loads((out / "runs" / name / "manifest.json").read_text())
        assert manifest["finished"] is True
    stopped = rows["04_too-deep"]
    assert stopped["status"] == "stopped" and "penetration" in stopped["message"]
    assert stopped["contact.normal.stiffness"] == "10000.0"       # the base's stiffness
    assert stopped["health.max_penetration_ratio"] == "0.001"
    record = json.loads((out / "runs" / "04_too-deep" / "sweep_run.json").read_text())
    assert record["overrides"] == {"health.max_penetration_ratio": 0.001}
    assert record["set"] == [["time.steps", 300], ["health.max_penetration_ratio", 0.001]]
    info = json.loads((out / "sweep.json").read_text())
    assert info["counts"] == {"finished": 4, "stopped": 1, "failed": 0, "pending": 0, "reused": 0}
    assert info["cluster"] == "2 local workers"
    assert (out / "sweep.png").stat().st_size > 10_000


def test_a_value_the_summary_holds_as_null_is_an_empty_cell(swept):
    """The stopped run's contact never ends: its duration is NaN in the model and null in
    its summary.json; the cell is empty on the first sweep too (it was 'nan', and '' once
    the run was reused from its summary)."""
    _, _, out, *_ = swept
    summary = json.loads((out / "runs" / "04_too-deep" / "summary.json").read_text())
    assert summary["probes"]["contact_duration"] is None
    assert _rows(out)["04_too-deep"]["duration"] == ""
    assert "nan" not in (out / "sweep.csv").read_text()
    assert sweep.worker.collect({"probes": {"d": float("nan"), "e": 1.5}},
                                {"d": "probes.d", "e": "probes.e"}) == {"d": None, "e": 1.5}


def test_collected_values_equal_serial_runs_bitwise(swept, tmp_path):
    """The same code on the same numbers: one thread per worker process, and the kernel
    backend of the workers (the summary names it) used here too, so every collected number
    is the same double (compared through its repr, as the CSV writes it)."""
    d, _, out, *_ = swept
    rows = _rows(out)
    backend = json.loads((out / "runs" / NAMES[0] / "summary.json").read_text())["kernels"]
    before = kernels.name()
    kernels.use(backend)
    try:
        for name in NAMES:
            record = json.loads((out / "runs" / name / "sweep_run.json").read_text())
            model = Model.from_yaml(d / "base.yaml", [tuple(a) for a in record["set"]])
            (tmp_path / name).mkdir()
            outcome = run_to_directory(model, tmp_path / name, scene_path=d / "base.yaml",
                                       probes=ProbeRecorder(model), handle_signals=False)
            values = sweep.collect(outcome.summary, {"duration": "probes.contact_duration",
                                                     "restitution": "probes.restitution",
                                                     "total_energy": "energy.total",
                                                     "steps": "steps"})
            row = rows[name]
            assert row["status"] == outcome.status, name
            for column in COLLECTED:
                assert row[column] == sweep.table._cell(values[column]), (name, column)
            assert row["message"] == (str(outcome.stop) if outcome.stop else "")
    finally:
        kernels.use(before)


def test_rerun_skips_finished_runs_and_redoes_the_others(swept, tmp_path):
    """Into a copy of the output: one finished run deleted; rerun through --scheduler on a
    cluster started here. The three finished runs keep their files, the deleted one and
    the stopped one run again."""
    from distributed import LocalCluster
    _, path, out, *_ = swept
    copy = tmp_path / "out"
    shutil.copytree(out, copy)                   # copy2: the times are kept
    shutil.rmtree(copy / "runs" / NAMES[1])
    kept = NAMES[0], NAMES[2], NAMES[3]

    def stamp(name):
        f = copy / "runs" / name / "summary.json"
        return f.stat().st_mtime_ns, hashlib.sha256(f.read_bytes()).hexdigest()

    before = {name: stamp(name) for name in (*kept, NAMES[4])}
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster:
        rc, stdout, stderr = _main("sweep", path, "--out", copy, "--scheduler",
                                   cluster.scheduler_address)
    assert rc == 3, stderr
    lines = stdout.splitlines()
    assert lines[0] == "3 of 5 runs finished earlier; reused"
    assert sorted(line.split()[1] for line in lines[1:3]) == [f"{NAMES[1]}:", f"{NAMES[4]}:"]
    assert lines[3].startswith("sweep: 5 runs: 4 finished (3 reused from an earlier sweep), "
                               "1 stopped, 0 failed")
    for name in kept:
        assert stamp(name) == before[name], name                 # not touched
    assert stamp(NAMES[4])[0] != before[NAMES[4]][0]              # the stopped run ran again
    rows, first = _rows(copy), _rows(out)
    assert [rows[n]["reused"] for n in NAMES] == ["true", "false", "true", "true", "false"]
    for name in NAMES:
        for column in COLLECTED:
            assert rows[name][column] == first[name][column], (name, column)
    assert rows[NAMES[1]]["status"] == "finished"


def test_a_run_that_raises_is_failed_not_raised(tmp_path):
    scene = tmp_path / "gone.yaml"                # removed after the sweep was planned
    task = {"name": "00_x", "base": str(scene), "dir": str(tmp_path / "runs" / "00_x"),
            "assignments": [["time.steps", 5]], "record": {"set": [["time.steps", 5]]},
            "collect": {"steps": "steps"}}
    result = sweep.run_one(task)
    assert result["status"] == "failed" and result["wall_s"] is None
    assert result["message"].startswith("SceneError: gone.yaml: cannot read the scene file")
    assert "Traceback" in (tmp_path / "runs" / "00_x" / "error.txt").read_text()


def _bad(text):
    return SWEEP.replace(*text) if isinstance(text, tuple) else text


#: id -> (sweep file text, extra arguments, fragments of the one error line)
BAD = {
    "unknown-key": (SWEEP + "gird: {a: [1]}\n", [], ["sweep.yaml: gird (line 15): unknown key",
                                                     "allowed: keys base, set, grid"]),
    "grid-not-a-list": (("[2.0e+4, 4.0e+4]", "2.0e+4"), [],
                        ["grid[contact.normal.stiffness] (line 4): wrong type", "got 20000.0"]),
    "invalid-value": (("[2.0e+4, 4.0e+4]", "[2.0e+4, -1]"), [],
                      ["run 02_stiffness=-1_velocity.0=0.5 (grid)", "contact.normal.stiffness",
                       "must be > 0", "got -1"]),
    "missing-list-item": (("discs.0.velocity.0", "discs.7.velocity.0"), [],
                          ["set discs.7.velocity.0", "list of 2 items"]),
    "unknown-probe": (("probes.restitution", "probes.bounce"), [],
                      ["collect[restitution]", "has no probe 'bounce'",
                       "allowed: probes.contact_duration, probes.restitution"]),
    "unknown-summary-key": (("energy.total", "enrgy.total"), [],
                            ["collect[total_energy]", "not a key of summary.json", "energy, probes"]),
    "unknown-phase": (("energy.total", "phases_s.nosuch"), [],
                      ["collect[total_energy]", "not a key of summary.json's phases_s", "phases_s.solve"]),
    "below-the-terms": (("energy.total", "terms.nosuch"), [],
                        ["collect[total_energy]", "summary.json's terms is one value"]),
    "plot-unknown-column": (("y: [duration, restitution]", "y: [duration, bounce]"), [],
                            ["plot.y", "not a column of the sweep", "got 'bounce'"]),
    "missing-base": (("base: base.yaml", "base: nowhere.yaml"), [],
                     ["base (line 1): the scene file", "nowhere.yaml does not exist"]),
    "no-runs": ("base: base.yaml\n", [], ["the sweep has no runs"]),
    "duplicate-name": (SWEEP.replace("runs:\n", "runs:\n  - {name: too-deep}\n"), [],
                       ["runs[1].name", "the name of runs[0] too"]),
    "workers-0": (SWEEP, ["--workers", "0"], ["--workers: 0 is not allowed; allowed: a whole number >= 1"]),
    "workers-and-scheduler": (SWEEP, ["--workers", "2", "--scheduler", "tcp://127.0.0.1:9"],
                              ["only for the local cluster"]),
    "unreachable-scheduler": (SWEEP, ["--scheduler", "tcp://127.0.0.1:9"],
                              ["--scheduler tcp://127.0.0.1:9: cannot connect"]),
    "missing-distributed": (SWEEP, ["--quiet"],
                            ["needs Dask's distributed package", "pip install 'ddaframe[sweep]'"]),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_is_one_line_exit_2_nothing_written(case, tmp_path, monkeypatch):
    import dask
    text, extra, fragments = BAD[case]
    path = _write_sweep(tmp_path, _bad(text))
    if case == "missing-distributed":
        monkeypatch.setitem(sys.modules, "distributed", None)     # as if not installed
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        rc, stdout, stderr = _main("sweep", path, "--out", tmp_path / "out", *extra)
    assert rc == 2, (stdout, stderr)
    lines = stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("ddaframe: error: "), stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    assert not (tmp_path / "out").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base.yaml", "sweep.yaml"]


def test_out_must_be_a_sweep_output_or_empty(tmp_path):
    path = _write_sweep(tmp_path)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    rc, _, stderr = _main("sweep", path, "--out", tmp_path / "other")
    assert rc == 2 and "is not the output of a sweep" in stderr
    assert sorted(p.name for p in (tmp_path / "other").iterdir()) == ["notes.txt"]


def test_bundled_sweep_files_are_valid(tmp_path):
    example = sweep.plan(REPO / "ddaframe" / "sweeps" / "collision_stiffness.yaml",
                         out=tmp_path / "a", workers=2)
    assert len(example.runs) == 12 and example.runs[0].name == "00_stiffness=5000_speed=0.5"
    assert example.plot["x"] == "contact.normal.stiffness" and example.plot["log_x"] is True
    paper = sweep.plan(REPO / "validation" / "sweep_files" / "spring_stiffness.yaml",
                       out=tmp_path / "b")
    assert [r.columns["contact.normal.stiffness"] for r in paper.runs] == [2.5e3, 5e3, 1e4, 2e4, 4e4]
    # its time.end differs in every run: grouping by it drew five one-point lines
    assert example.plot["group"] == "discs.0.velocity.0" and paper.plot["group"] is None
    assert list(tmp_path.iterdir()) == []


def test_plot_group_null_is_one_line(tmp_path):
    """``plot: {group: null}`` draws no group (it was the default's, the next varied path)."""
    p = sweep.plan(_write_sweep(tmp_path, SWEEP.replace("group: discs.0.velocity.0", "group: null")),
                   tmp_path / "out")
    assert p.plot["group"] is None
    unset = sweep.plan(_write_sweep(tmp_path, SWEEP.replace(", group: discs.0.velocity.0", "")), tmp_path / "out")
    assert unset.plot["group"] == "discs.0.velocity.0"


def test_collect_takes_every_key_of_the_summary(tmp_path):
    """The summary's threads and stepping are columns a sweep can collect (summary.json has
    them), as is each phase's time; the plan is checked without running anything."""
    from ddaframe.sweep.planning import SUMMARY_KEYS, plan
    from ddaframe.timing import PHASES
    text = SWEEP.replace("  steps: steps\n", "  steps: steps\n  threads: threads\n  accepted: stepping.accepted\n"
                                            + "".join(f"  {p}_s: phases_s.{p}\n" for p in PHASES))
    p = plan(_write_sweep(tmp_path, text), tmp_path / "out")
    assert {"threads", "accepted", "solve_s"} <= set(p.collect)
    from ddaframe import Model
    from ddaframe.runner import run_to_directory
    model = Model.from_yaml(tmp_path / "base.yaml", [("time.steps", 2)])
    (tmp_path / "one").mkdir()
    summary = run_to_directory(model, tmp_path / "one", scene_path=tmp_path / "base.yaml",
                               handle_signals=False).summary
    assert set(SUMMARY_KEYS) == set(summary)          # every key, and no other


def test_an_edited_disc_file_reruns_the_runs_that_read_it(tmp_path):
    """The runs are done here one after the other by ``run_one`` (what a worker runs), so
    the reuse is checked without a cluster."""
    # guards: a run reading an edited disc file was reused with the numbers of the old file
    discs = tmp_path / "discs.csv"
    discs.write_text("x,y,radius,material\n0.0,0.0,0.5,rock\n1.0,0.0,0.5,rock\n")
    (tmp_path / "base.yaml").write_text(
        "time: {dt: 1.0e-4, steps: 10}\n"
        "materials: {rock: {density: 2.0, young: 1.0e+4, poisson: 0.3}}\n"
        "discs: [{file: discs.csv}]\n"
        "contact: {normal: {stiffness: 1.0e+4}}\n")
    path = tmp_path / "sweep.yaml"
    path.write_text("base: base.yaml\ngrid: {contact.normal.stiffness: [1.0e+4, 2.0e+4]}\n"
                    "collect: {steps: steps}\nplot: false\n")
    out = tmp_path / "out"
    first = sweep.plan(path, out)
    assert not first.reused
    for run in first.todo:
        task = {"name": run.name, "base": str(first.base), "dir": str(run.dir.resolve()),
                "assignments": [list(a) for a in run.assignments],
                "record": run.record(first.path, first.base), "collect": first.collect}
        assert sweep.run_one(task)["status"] == "finished"
    assert sorted(sweep.plan(path, out).reused) == [r.name for r in first.runs]     # unchanged: reused
    discs.write_text(discs.read_text().replace("1.0,0.0,0.5", "1.0,0.0,0.45"))
    again = sweep.plan(path, out)
    assert again.reused == {} and [r.name for r in again.todo] == [r.name for r in first.runs]
