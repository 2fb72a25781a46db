"""Checkpoints and exact restart.

A run of 2N steps straight, and the same run killed with SIGKILL at a random moment after
its checkpoint at step N and then resumed, write the same final state, contacts and
history, byte for byte (same build, one thread: the restored state makes the same
arithmetic). A corrupt or truncated newest checkpoint is skipped for the previous one.
"""
from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import SCENES, run_cli
from ddaframe.series import read_pvd

ROCKFALL = SCENES / "rockfall_case2.yaml"
COLLISION = SCENES / "two_disc_collision.yaml"
N = 600
ENV = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", NUMBA_NUM_THREADS="1")
OUTPUTS = ("final_state.csv", "contacts.csv", "history.csv")


def _run(out: Path, *extra) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "ddaframe", "run", str(ROCKFALL), "--out", str(out),
                             "--steps", str(2 * N), "--quiet", "--set", f"output.series_every={N // 3}",
                             *extra], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    out = tmp_path_factory.mktemp("straight") / "out"
    proc = _run(out)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    return out


def test_killed_and_resumed_run_equals_the_straight_run(straight, tmp_path):
    out = tmp_path / "out"
    proc = _run(out, "--checkpoint-every", str(N))
    mark = out / "checkpoints" / f"step_{N:09d}.json"
    deadline = time.time() + 120
    while not mark.is_file() and time.time() < deadline:
        time.sleep(0.01)
    assert mark.is_file(), "the checkpoint at step N was not written"
    # a moment after the checkpoint within the first half of the run's last N steps, as long
    # as the straight run took for them (seeded: the same moment every time; a fixed delay
    # would have outlasted the steps on a faster machine)
    per_step = json.loads((straight / "summary.json").read_text())["s_per_step"]
    time.sleep(random.Random(N).uniform(0.0, 0.5) * N * per_step)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=60)
    assert proc.returncode == -signal.SIGKILL, "the run must be killed before it finishes"
    assert not (out / "manifest.json").exists()
    resumed = subprocess.run([sys.executable, "-m", "ddaframe", "resume", str(out), "--quiet"],
                             env=ENV, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    for name in OUTPUTS:
        assert (out / name).read_bytes() == (straight / name).read_bytes(), name
    _same_series(out, straight)
    steps = [int(line.split(",", 1)[0]) for line in (out / "history.csv").read_text().splitlines()[1:]]
    assert steps == sorted(set(steps)) and steps[-1] == 2 * N      # no duplicated or missing rows
    assert json.loads((out / "manifest.json").read_text())["finished"] is True


def test_a_run_stopped_by_a_signal_and_resumed_equals_the_straight_run(tmp_path):
    """SIGTERM writes a history row, a series frame and a checkpoint of the step the run
    stopped at; the run that was not interrupted has neither row nor frame there when the
    step is off their grids (here every 1,000 and 1,100 steps), so the resume drops them
    and then gives the straight run's outputs, byte for byte."""
    grids = ("--set", "output.every=1000", "--set", "output.series_every=1100")
    straight = tmp_path / "straight"
    proc = _run(straight, *grids)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    out = tmp_path / "out"
    proc = _run(out, *grids, "--checkpoint-every", "100")
    mark = out / "checkpoints" / f"step_{100:09d}.json"
    deadline = time.time() + 120
    while not mark.is_file() and time.time() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, err
    step = json.loads((out / "summary.json").read_text())["steps"]
    # The case under test: a stop off both grids. On a grid step the straight run has that
    # row and frame too, and the comparison below would pass without a resume dropping
    # anything; the two lines after it check that the signal did write the row and frame
    # to drop (the signal arrives after the checkpoint of step 100, long before step 1,000).
    assert step % 1000 and step % 1100, step
    assert (out / "history.csv").read_text().splitlines()[-1].startswith(f"{step},")
    assert (out / "series" / f"discs_{step:09d}.vtu").is_file()
    resumed = subprocess.run([sys.executable, "-m", "ddaframe", "resume", str(out), "--quiet"],
                             env=ENV, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    for name in OUTPUTS:
        assert (out / name).read_bytes() == (straight / name).read_bytes(), name
    assert sorted(p.name for p in (out / "series").iterdir()) == sorted(p.name for p in (straight / "series").iterdir())
    assert (out / "series.pvd").read_bytes() == (straight / "series.pvd").read_bytes()


def _same_series(out: Path, straight: Path) -> None:
    """The ParaView series of the resumed run: the same frames (the ones written after the
    checkpoint by the killed run are replaced), byte for byte, and the same collection."""
    names = sorted(p.name for p in (straight / "series").iterdir())
    assert len(names) == 3 * 7 + 1                    # 7 frames x (discs, contacts, springs) + legend
    assert sorted(p.name for p in (out / "series").iterdir()) == names
    for name in names:
        assert (out / "series" / name).read_bytes() == (straight / "series" / name).read_bytes(), name
    assert (out / "series.pvd").read_bytes() == (straight / "series.pvd").read_bytes()


def test_a_corrupt_newest_checkpoint_falls_back_to_the_previous_one(straight, tmp_path):
    from ddaframe import checkpoint
    out = tmp_path / "out"
    proc = _run(out, "--checkpoint-every", str(N // 2), "--keep", "5")
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    ckpt = out / "checkpoints"
    assert sorted(p.name for p in ckpt.glob("*.json"))[-1] == f"step_{2 * N:09d}.json"
    newest = ckpt / f"step_{2 * N:09d}.npz"
    newest.write_bytes(newest.read_bytes()[:-100])                 # truncated
    meta, _ = checkpoint.latest(ckpt)
    assert meta["step"] == 3 * N // 2
    (ckpt / f"step_{3 * N // 2:09d}.json").write_text("{not json")  # and a corrupt one before it
    meta, _ = checkpoint.latest(ckpt)
    assert meta["step"] == N
    for name in ("manifest.json", "summary.json", "final_state.csv", "contacts.csv"):
        (out / name).unlink()          # as if killed after the newest checkpoint (a finished run is not resumed)
    resumed = subprocess.run([sys.executable, "-m", "ddaframe", "resume", str(out), "--quiet"],
                             env=ENV, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert json.loads((out / "summary.json").read_text())["resumed_from_step"] == N
    for name in OUTPUTS:
        assert (out / name).read_bytes() == (straight / name).read_bytes(), name


def test_resume_without_a_checkpoint_is_an_input_error(tmp_path):
    proc = run_cli("resume", tmp_path)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "no complete checkpoint" in proc.stderr


def test_resume_restores_the_probe_records(tmp_path):
    """The two-disc collision's probes (contact duration, restitution) read the whole
    record of the run: resumed from its middle, within the contact (steps 100 to 405, the
    discs 1 cm apart at the start), they give the values of the straight run. Without the
    records restored the duration is 0.02816 against 0.03050 (the resumed recorder holds
    the start and the steps from 200)."""
    scene = SCENES / "two_disc_collision.yaml"
    out = tmp_path / "out"
    gap = ("--set", "discs.1.center=[1.01, 0.0]")
    proc = run_cli("run", scene, "--out", out, "--checkpoint-every", "100", "--keep", "10", "--quiet", *gap)
    assert proc.returncode == 0, proc.stderr
    straight = json.loads((out / "summary.json").read_text())["probes"]
    ckpt = sorted((out / "checkpoints").glob("*.json"))
    assert len(ckpt) == 5
    for meta in ckpt[2:]:                          # keep steps 100 and 200: resume from 200
        meta.unlink()
        meta.with_suffix(".npz").unlink()
    (out / "manifest.json").unlink()               # as if killed (a finished run is not resumed)
    resumed = run_cli("resume", out, "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["resumed_from_step"] == 200 and summary["probes"] == straight


def test_a_run_resumed_from_its_last_step_keeps_its_last_row_and_frame(tmp_path):
    """Killed after the checkpoint of its last step (1,203: off the history's grid of 10
    and the series' of 200), a run resumes with nothing left to step: the last step's row
    and frame, which the straight run writes too, are kept, and the collection lists only
    frames that exist."""
    steps = ("--steps", "1203")
    straight = tmp_path / "straight"
    proc = _run(straight, *steps)
    proc.communicate(timeout=300)
    assert proc.returncode == 0
    out = tmp_path / "out"
    proc = _run(out, *steps, "--checkpoint-every", "1203")
    proc.communicate(timeout=300)
    assert proc.returncode == 0 and (out / "checkpoints" / f"step_{1203:09d}.json").is_file()
    for name in ("manifest.json", "summary.json", "final_state.csv", "contacts.csv"):
        (out / name).unlink()                      # as if killed right after the checkpoint
    resumed = subprocess.run([sys.executable, "-m", "ddaframe", "resume", str(out), "--quiet"],
                             env=ENV, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    for name in OUTPUTS:
        assert (out / name).read_bytes() == (straight / name).read_bytes(), name
    assert (out / "series.pvd").read_bytes() == (straight / "series.pvd").read_bytes()
    assert all((out / e["file"]).is_file() for e in read_pvd(out / "series.pvd"))


#: a scene of two discs read from a file, a load read from a table and a plugin file
FILE_SCENE = """\
time: {dt: 1.0e-4, steps: 40}
materials:
  rock: {density: 2.0, young: 1.0e+4, poisson: 0.3}
discs:
  - {file: discs.csv}
point_loads:
  - {disc: 0, force: [{table: {file: force.csv}}, 0.0]}
contact:
  normal: {stiffness: 1.0e+4}
plugins: [my_plugin.py]
"""
#: file -> (its contents, the edit made after the run was interrupted)
SCENE_FILES = {
    "discs.csv": ("x,y,radius,material\n0.0,0.0,0.5,rock\n1.0,0.0,0.5,rock\n", ("1.0,0.0,0.5", "1.0,0.0,0.45")),
    "force.csv": ("time,value\n0,0\n0.01,1\n", ("0.01,1", "0.01,2")),
    "my_plugin.py": ("# registers nothing\n", ("nothing", "nothing yet")),
}


def _killed_file_scene_run(tmp_path: Path) -> Path:
    """The output directory of a run of FILE_SCENE (its files written into tmp_path), as if
    killed after its checkpoint of step 20 (the later checkpoint and the manifest deleted)."""
    for name, (text, _) in SCENE_FILES.items():
        (tmp_path / name).write_text(text)
    scene = tmp_path / "scene.yaml"
    scene.write_text(FILE_SCENE)
    out = tmp_path / "out"
    proc = run_cli("run", scene, "--out", out, "--checkpoint-every", "20", "--quiet")
    assert proc.returncode == 0, proc.stderr
    for last in [*(out / "checkpoints").glob(f"step_{40:09d}.*"), out / "manifest.json"]:
        last.unlink()
    return out


@pytest.mark.parametrize("edited", list(SCENE_FILES))
def test_resume_is_refused_when_a_file_the_scene_reads_changed(tmp_path, edited):
    # guards: a resume rebuilt the scene from the edited disc file, table or plugin and
    # mixed the new contents into the state it reached (exit 0)
    out = _killed_file_scene_run(tmp_path)                # resume from step 20
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    path = tmp_path / edited
    path.write_text(path.read_text().replace(*SCENE_FILES[edited][1]))
    resumed = run_cli("resume", out, "--quiet")
    assert resumed.returncode == 2 and resumed.stderr.count("\n") == 1, resumed.stderr
    assert f"resume: {path.resolve()} has changed since the run read it" in resumed.stderr
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before     # nothing written
    path.write_text(SCENE_FILES[edited][0])     # as the run read it: the resume goes on
    assert run_cli("resume", out, "--quiet").returncode == 0


def test_a_resumed_runs_time_per_step_is_of_the_steps_it_took(tmp_path):
    """Resumed from its checkpoint of step 200 of 300, a run's summary says so
    (``resumed_from_step``) and its seconds per step are its wall time over the 100 steps
    it took, less its compile time (they were over all 300: a third of the real cost per
    step)."""
    out = tmp_path / "out"
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", "300", "--quiet", "--checkpoint-every", "100")
    assert proc.returncode == 0, proc.stderr
    straight = json.loads((out / "summary.json").read_text())
    assert straight["resumed_from_step"] is None
    assert straight["s_per_step"] == (straight["wall_s"] - straight["compile_s"]) / 300
    for name in ("manifest.json", "summary.json", "checkpoints/step_000000300.json",
                 "checkpoints/step_000000300.npz"):
        (out / name).unlink()                  # as if killed before the last checkpoint
    resumed = run_cli("resume", out, "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == 300 and summary["resumed_from_step"] == 200
    assert summary["s_per_step"] == (summary["wall_s"] - summary["compile_s"]) / 100


def test_resuming_a_finished_run_leaves_its_outputs(tmp_path):
    """A finished run (its manifest says so) resumed: exit 0, one line that there is
    nothing to resume, and every output as it was (summary.json and the manifest were
    written again, with the timing of a resume that took no step)."""
    out = tmp_path / "out"
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", "200", "--checkpoint-every", "100", "--quiet")
    assert proc.returncode == 0, proc.stderr
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    resumed = run_cli("resume", out)
    assert resumed.returncode == 0 and resumed.stdout == f"{out}: the run finished; nothing to resume\n", resumed
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def test_a_signal_in_the_last_step_ends_the_run_as_it_would(tmp_path):
    """SIGTERM arriving during the last step: every step is done, so the run ends as the
    straight run does (finished, the same history; it wrote the last row twice, reported
    itself stopped by the signal, and a resume kept the doubled row)."""
    from conftest import small_scene, write_scene
    from ddaframe import Model
    from ddaframe.runner import run_to_directory

    scene = small_scene()
    scene["time"] = {"dt": 1e-4, "steps": 7}
    scene["output"] = {"every": 3}          # the last step, 7, is off the grid
    path = write_scene(tmp_path, scene)

    class SignalInTheLastStep:
        def start(self, model):
            pass

        def step(self, model):
            if model.finished:
                os.kill(os.getpid(), signal.SIGTERM)

        def close(self, *args):
            pass

    outcomes = {}
    for name, progress in (("straight", None), ("signalled", SignalInTheLastStep())):
        (tmp_path / name).mkdir()
        outcomes[name] = run_to_directory(Model.from_yaml(path), tmp_path / name, scene_path=path,
                                          progress=progress)
    assert outcomes["signalled"].status == "finished" and outcomes["signalled"].summary["stopped"] is None
    history = [(tmp_path / name / "history.csv").read_text() for name in outcomes]
    assert history[0] == history[1] and len(history[0].splitlines()) == 1 + 4     # steps 0, 3, 6, 7


def test_a_resumed_run_goes_on_checkpointing_as_the_interrupted_one(tmp_path):
    """Without --checkpoint-every, ``ddaframe resume`` writes checkpoints at the interval
    (and keeps as many) as the interrupted run did (it wrote none, so a second kill lost
    everything since the first resume)."""
    out = tmp_path / "out"
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", "200", "--quiet", "--checkpoint-every", "50")
    assert proc.returncode == 0, proc.stderr
    for name in ("manifest.json", "checkpoints/step_000000200.json", "checkpoints/step_000000200.npz",
                 "checkpoints/step_000000150.json", "checkpoints/step_000000150.npz"):
        (out / name).unlink()                  # as if killed after the checkpoint of step 100
    resumed = run_cli("resume", out, "--quiet")
    assert resumed.returncode == 0, resumed.stderr
    kept = sorted(p.name for p in (out / "checkpoints").glob("*.json"))
    assert kept == ["step_000000100.json", "step_000000150.json", "step_000000200.json"]


@pytest.mark.parametrize("deleted", ["force.csv", "my_plugin.py"])
def test_a_resume_whose_scene_file_is_gone_names_the_scene(tmp_path, deleted):
    """A table or plugin deleted since the run: one line that names the scene file and the
    missing one (it named ``<dict>``, the scene's mapping in the checkpoint)."""
    out = _killed_file_scene_run(tmp_path)
    (tmp_path / deleted).unlink()
    resumed = run_cli("resume", out, "--quiet")
    assert resumed.returncode == 2 and resumed.stderr.count("\n") == 1, resumed.stderr
    assert resumed.stderr.startswith("ddaframe: error: scene.yaml: ") and deleted in resumed.stderr
    assert "<dict>" not in resumed.stderr


def test_a_checkpoint_keeps_the_counts_of_the_last_step(tmp_path):
    """The last step's counts (contacts, iterations, health ratios) are the history row a
    health stop writes for the last good state: a stop in the first step after a resume
    wrote that row as zeros (a fresh model's counts), where the straight run had them."""
    from ddaframe import Model, checkpoint
    model = Model.from_yaml(COLLISION)
    model.run(steps=37)
    assert model.last_stats.closed == 1 and model.last_stats.contact_iterations >= 1
    checkpoint.save(model, tmp_path)
    fresh = Model.from_yaml(COLLISION)
    meta, arrays = checkpoint.latest(tmp_path)
    checkpoint.restore(fresh, meta, arrays)
    assert vars(fresh.last_stats) == vars(model.last_stats)


def _interrupted_collision(tmp_path: Path, name: str, *extra) -> tuple[Path, bytes]:
    """A 40-step run of the two-disc collision with a checkpoint every 10 steps, made into
    one killed after its step 25: no manifest, the checkpoints after step 20 gone, the
    history cut after row 25. Also the history of the run not interrupted."""
    out = tmp_path / name
    proc = run_cli("run", COLLISION, "--out", out, "--steps", "40", "--checkpoint-every", "10",
                   "--keep", "5", "--quiet", *extra)
    assert proc.returncode == 0, proc.stderr
    straight = (out / "history.csv").read_bytes()
    (out / "manifest.json").unlink()
    for step in (30, 40):
        for suffix in (".json", ".npz"):
            (out / "checkpoints" / f"step_{step:09d}{suffix}").unlink()
    rows = straight.splitlines(keepends=True)
    (out / "history.csv").write_bytes(b"".join(rows[:27]))      # the header, rows 0 to 25
    return out, straight


@pytest.mark.parametrize("tail", [b"2", b"\0" * 300], ids=["torn row", "zeros"])
def test_a_resume_drops_a_torn_or_zeroed_end_of_the_history(tmp_path, tail):
    """What a crash or a full disk leaves at the end of history.csv: a torn row (here
    the "2" of row 26, which was read as row 2 and kept, glued to the next row) or a
    block of zeros (a traceback). The resumed history is the straight run's."""
    out, straight = _interrupted_collision(tmp_path, "out")
    with open(out / "history.csv", "ab") as f:
        f.write(tail)
    proc = run_cli("resume", out, "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert (out / "history.csv").read_bytes() == straight


def test_a_checkpoint_of_another_scene_is_not_resumed(tmp_path):
    """The checkpoints of a run of another scene (a spring twice as stiff) copied into an
    interrupted run's directory: one line naming the run's scene.resolved.json, exit 2,
    nothing written (it resumed, and the history held the first run's rows, then the
    other's)."""
    out, _ = _interrupted_collision(tmp_path, "out")
    other, _ = _interrupted_collision(tmp_path, "other", "--set", "contact.normal.stiffness=2e4")
    for path in (other / "checkpoints").iterdir():
        (out / "checkpoints" / path.name).write_bytes(path.read_bytes())
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    proc = run_cli("resume", out)
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "of another scene than the run in" in proc.stderr
    assert "scene.resolved.json" in proc.stderr and "Traceback" not in proc.stderr
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


@pytest.mark.parametrize("broken", ["a list", "no scene", "checkpoint_every x", "keep -3"])
def test_a_newest_checkpoint_whose_metadata_is_not_a_checkpoints_is_skipped(tmp_path, broken):
    """Metadata that parses but is not a checkpoint's (a list; step 20's without its
    scene, or with a --checkpoint-every or --keep no command takes, beside a copy of its
    arrays) is skipped for the checkpoint before, as a torn one is (a TypeError or
    KeyError traceback; 'x' appended to the history, then crashed)."""
    out, straight = _interrupted_collision(tmp_path, "out")
    folder = out / "checkpoints"
    meta = json.loads((folder / "step_000000020.json").read_text())
    if broken == "no scene":
        meta.pop("scene")
    elif broken != "a list":        # the command's values, which a resume takes over
        key, value = broken.split()
        meta[key] = int(value) if value.lstrip("-").isdigit() else value
    (folder / "step_000000030.json").write_text("[1, 2]" if broken == "a list" else json.dumps(meta))
    (folder / "step_000000030.npz").write_bytes((folder / "step_000000020.npz").read_bytes())
    proc = run_cli("resume", out, "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert (out / "history.csv").read_bytes() == straight


def test_a_resume_goes_on_writing_the_runs_log_and_lists_it(tmp_path):
    """The run's --log-json file: a resume goes on writing it without being told (it
    stopped logging), from the checkpoint's step (the lines a kill left after it are
    redone, not doubled), and its manifest lists it, so --overwrite removes it (it was
    left behind to mix with the next run's)."""
    log = tmp_path / "out" / "log.jsonl"
    out, _ = _interrupted_collision(tmp_path, "out", "--log-json", log, "--log-every", "5")
    proc = run_cli("resume", out, "--quiet")
    assert proc.returncode == 0, proc.stderr
    lines = [json.loads(x) for x in log.read_text().splitlines()]
    reports = [x["step"] for x in lines if x["event"] == "report"]
    assert reports == [5, 10, 15, 20, 25, 30, 35, 40]
    assert [x["event"] for x in lines].count("start") == 2 and lines[-1]["event"] == "end"
    assert "log.jsonl" in json.loads((out / "manifest.json").read_text())["files"]
    again = run_cli("run", COLLISION, "--out", out, "--steps", "10", "--quiet", "--overwrite")
    assert again.returncode == 0, again.stderr
    assert not log.exists()


def test_a_resume_without_the_runs_history_is_refused(tmp_path):
    """history.csv deleted: the resume wrote a history without the rows before the
    checkpoint, and its manifest said finished. One line, exit 2, nothing written."""
    out, _ = _interrupted_collision(tmp_path, "out")
    (out / "history.csv").unlink()
    before = {p: p.read_bytes() for p in out.rglob("*") if p.is_file()}
    proc = run_cli("resume", out)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert "history.csv is missing" in proc.stderr and "before step 20" in proc.stderr
    assert {p: p.read_bytes() for p in out.rglob("*") if p.is_file()} == before


def test_a_run_whose_every_checkpoint_is_broken_says_so(tmp_path):
    """Every checkpoint torn: the message said there was none ('the output directory of a
    run started with --checkpoint-every'), which the run was."""
    out, _ = _interrupted_collision(tmp_path, "out")
    for path in (out / "checkpoints").glob("step_*.npz"):
        path.write_bytes(b"")
    proc = run_cli("resume", out)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert "none of the 2 checkpoints in" in proc.stderr and "is complete" in proc.stderr

