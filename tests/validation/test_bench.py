"""The benchmark's scene, measurement record, targets and page (no timing assertions:
speed lives in the benchmark itself, docs/performance.md)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ddaframe.cli import main as cli
from ddaframe_validation.bench import report, targets
from ddaframe_validation.bench.scene import SIZES, rockfall_scene
from ddaframe_validation.bench.worker import measure

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("size", list(SIZES.values()))
def test_scene_has_about_the_requested_size_and_the_rock_touches_the_bed(size):
    scene = rockfall_scene(size)
    from ddaframe.scene.build import build_scene
    built = build_scene(scene)
    n = built.discs.count
    assert abs(n - size) <= 0.06 * size            # c^2 + 3c + 3 rounded: within 6 % at 381 of 400
    rock = int(np.argmax(built.discs.radius))
    centre = built.discs.center
    gaps = np.hypot(*(centre - centre[rock]).T) - built.discs.radius - built.discs.radius[rock]
    gaps[rock] = np.inf
    assert abs(gaps.min()) < 1e-12                  # touching, not overlapping
    assert built.discs.velocity[rock, 1] == -10.0


def test_worker_record_is_consistent():
    from ddaframe import kernels
    before = kernels.active().NAME         # measure() switches the process's kernels (it is
    try:                                   # meant for a process of its own): put them back
        r = measure("lattice", 100, steps=3, repeats=2, kernels="numpy", solver="auto")
    finally:
        kernels.use(before)
    assert r["discs"] == 91 and r["steps"] == 3 and len(r["wall_s"]) == 2        # 8 x 8 bed
    assert r["s_per_step"] * 3 in r["wall_s"]
    assert sum(r["phases_s_per_step"].values()) * 3 <= max(r["wall_s"]) * (1 + 1e-9)
    assert r["us_per_disc_step"] == pytest.approx(r["s_per_step"] / r["discs"] * 1e6)
    assert r["contacts"] > r["discs"] and r["solver_iterations_per_step"] > 0
    assert r["peak_rss_bytes"] >= r["baseline_rss_bytes"] > 0


def test_loaded_bed_is_settled_with_its_weight_on_closed_contacts(tmp_path):
    """loaded_scene: after the settling, every vertical contact of the square lattice carries
    weight (closed, the overlap of a column's load), the bed starts at rest and the rock at
    its 10 m/s; the open bed has only the contacts the rock and the lining touch closed."""
    from ddaframe.model import Model
    from ddaframe_validation.bench.scene import loaded_scene
    columns = rows = 8
    loaded = Model.from_dict(loaded_scene(100, tmp_path, 3))
    opened = Model.from_dict(rockfall_scene(100, 3))
    assert loaded.state.count == opened.state.count == 91
    rock = loaded.state.count - 1
    assert loaded.state.rate[rock, 1] == -10.0 and not np.any(loaded.state.rate[:rock])
    # each of the 8 columns: 8 sand-sand or sand-lining contacts under load (the initial
    # contacts, committed with the force of their overlap), plus the rock's
    pos, pairs = loaded.state.position, loaded.contacts.pairs
    d = pos[pairs[:, 1]] - pos[pairs[:, 0]]
    vertical = np.abs(d[:, 1]) > 0.99 * np.hypot(d[:, 0], d[:, 1])
    loaded_vertical = vertical & (loaded.contacts.normal_force > 0)
    assert np.count_nonzero(loaded_vertical) >= columns * rows
    assert np.count_nonzero(opened.contacts.normal_force > 0) < columns
    sand = loaded.state.group == "sand"
    y = loaded.state.position[sand, 1]
    assert y.max() < opened.state.position[sand, 1].max() - 1e-4      # compressed under the weight


def test_preloaded_bed_rests_the_rock_on_the_column_under_it(tmp_path):
    """_preloaded_bed at 40,000 discs (198 rows): every column pre-compressed by its sand
    alone, so the column under the rock is level with its neighbours (booked down it, the
    rock's weight would sink it by more than a disc diameter), and the rock on its top with
    the overlap of its own weight, clear of the neighbours' top discs."""
    import math
    from ddaframe_validation.bench.scene import GRAVITY, ROCK_RADIUS, _preloaded_bed
    base = rockfall_scene(40_000)
    rows = base["discs"][3]["square_lattice"]["rows"]
    data = np.genfromtxt(_preloaded_bed(base, tmp_path, 40_000), delimiter=",", skip_header=1, usecols=(0, 1, 2))
    x, y, r = data.T
    rock = len(x) - 1
    top = y[:rock].reshape(-1, rows)[:, -1]                   # (columns,)
    assert np.ptp(top) < 1e-12
    gaps = np.hypot(x[:rock] - x[rock], y[:rock] - y[rock]) - r[:rock] - r[rock]
    k = base["contact"]["normal"]["stiffness"]
    weight = base["materials"]["rock"]["density"] * math.pi * ROCK_RADIUS ** 2 * GRAVITY
    assert np.sort(gaps)[0] == pytest.approx(-weight / k, rel=1e-9)
    assert np.sort(gaps)[1] > 0.01                              # the neighbours' top discs: 13 mm below


def test_targets_are_judged_from_the_records():
    def rec(n, us, peak=1000.0):
        return {"kernels": "numba", "discs_requested": n, "us_per_disc_step": us, "peak_bytes_per_disc": peak}
    data = {"kernels": "numba", "runs": [rec(4000, 1.0), rec(40000, 0.9), rec(160000, 1.6, 2500.0)],
            "case4": [{"kernels": "numba", "solver": "auto", "s_per_step": 0.005}]}
    t = targets.evaluate(data)
    assert t["us_per_disc_step_at_40k"]["met"] is True
    assert t["scaling_160k_over_4k"]["value"] == pytest.approx(1.6) and t["scaling_160k_over_4k"]["met"] is False
    assert t["peak_bytes_per_disc_at_160k"]["met"] is False
    assert t["case4_250_steps_s"]["value"] == pytest.approx(1.25) and t["case4_250_steps_s"]["met"] is False
    assert targets.evaluate({"kernels": "numba", "runs": []})["us_per_disc_step_at_40k"]["met"] is None


def test_committed_page_matches_the_committed_measurements():
    data = json.loads((ROOT / "docs" / "performance.json").read_text())
    page = report.page(data, "figures/performance.png")
    assert (ROOT / "docs" / "performance.md").read_text() == page, (
        "run: python -m ddaframe_validation.bench --from-json docs/performance.json --doc docs/performance.md")
    assert data["targets"] == targets.evaluate(data)
    sizes = {r["discs_requested"] for r in data["runs"] if r["kernels"] == data["kernels"]}
    assert sizes == set(SIZES.values())


@pytest.mark.parametrize("args,field", [
    (["--sizes", "abc"], "--sizes"),
    (["--sizes", "5"], "--sizes"),
    (["--sizes", "99999999999999"], "--sizes: '99999999999999' is too large"),     # (a traceback)
    (["--repeats", "0"], "--repeats"),
    (["--json", "no/such/dir/b.json"], "--json"),
    (["--from-json", "missing.json"], "--from-json"),
    (["--laws", "nosuch"], "argument --laws: invalid choice: 'nosuch' (choose from 'default', 'hertz_mindlin')"),
    (["--repeats", "1.5"], "argument --repeats: invalid int value: '1.5'; allowed: a whole number"),
])
def test_bad_arguments_give_one_line_and_write_nothing(args, field, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    try:
        code = cli(["bench", *args])
    except SystemExit as exc:           # argparse's own checks exit (status 2) in the parser
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ddaframe bench: error: " + field) and "\n" not in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("case", ["empty", "not utf-8", "a list", "no machine", "json a directory",
                                  "plot a directory", "nothing to write"])
def test_bad_measurement_files_and_outputs_give_one_line_and_write_nothing(case, tmp_path, capsys, monkeypatch):
    """--from-json of a file that is not a bench JSON gave tracebacks (JSONDecodeError,
    TypeError, KeyError, UnicodeDecodeError); --json or --plot naming a directory failed
    after the benchmark ran (--plot wrote adir.png); --from-json alone did nothing, exit 0."""
    monkeypatch.chdir(tmp_path)
    inputs = tmp_path / "inputs"
    inputs.mkdir()
    (inputs / "adir").mkdir()
    committed = str(ROOT / "docs" / "performance.json")
    files = {"empty": b"", "not utf-8": b"\xe9", "a list": b"[1]", "no machine": b'{"kernels": "numba"}'}
    if case in files:
        (inputs / "m.json").write_bytes(files[case])
    args, expected = {
        "empty": (["--from-json", "inputs/m.json", "--doc", "p.md"], "--from-json: 'inputs/m.json' is not a JSON file"),
        "not utf-8": (["--from-json", "inputs/m.json", "--doc", "p.md"], "--from-json: 'inputs/m.json' is not a JSON file"),
        "a list": (["--from-json", "inputs/m.json", "--doc", "p.md"], "--from-json: 'inputs/m.json' has no 'machine'"),
        "no machine": (["--from-json", "inputs/m.json", "--doc", "p.md"], "--from-json: 'inputs/m.json' has no 'machine'"),
        "json a directory": (["--from-json", committed, "--json", "inputs/adir"], "--json: 'inputs/adir' is a directory"),
        "plot a directory": (["--from-json", committed, "--plot", "inputs/adir"], "--plot: 'inputs/adir' is a directory"),
        "nothing to write": (["--from-json", committed], "--from-json: nothing to write"),
    }[case]
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert cli(["bench", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("ddaframe bench: error: " + expected) and "\n" not in err, err
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before

