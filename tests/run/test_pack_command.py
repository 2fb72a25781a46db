"""``ddaframe pack`` (a deposit under gravity written as a disc file) and the packing entries'
errors through the command line, each in a real ``python -m ddaframe`` process."""
from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import REPO, run_cli, run_cli_many, write_scene
from ddaframe import Model
from ddaframe.packing import SETTLE_HOLD_STEPS, deposit, packing_regions, write_disc_file

def docs_scene(marker: str) -> str:
    """The YAML block of docs/packings.md that holds a whole scene with ``marker``."""
    blocks = re.findall(r"```yaml\n(.*?)```", (REPO / "docs" / "packings.md").read_text(), re.S)
    found = [b for b in blocks if b.startswith("time:") and marker in b]
    assert len(found) == 1, marker
    return found[0]


#: the worked example of docs/packings.md: a box of fixed discs (a floor row and two
#: walls, radius 0.05) holding 40 frictionless grains of radius 0.04-0.06 m packed at
#: random above the floor; it settles in about 500 steps (about a second)
BOX = docs_scene("packing:")
#: the next scene of that page, starting from the deposit
NEXT = docs_scene("{file: deposit.csv}")


def assert_one_line_error(proc, *fragments):
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("ddaframe: error: "), proc.stderr
    assert "Traceback" not in proc.stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


def test_pack_writes_a_settled_deposit_that_starts_the_next_scene(tmp_path):
    scene = write_scene(tmp_path, BOX)
    f = 1e-3
    proc = run_cli("pack", scene, "--out", tmp_path / "deposit.csv", "--kinetic-fraction", f, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    summary = proc.stdout.strip()
    assert summary.count("\n") == 0 and summary.startswith("packed: 77 discs written to "), summary
    steps = int(re.search(r"settled in (\d+) steps", summary).group(1))
    fraction = float(re.search(r"kinetic fraction ([0-9.e+-]+) of the largest", summary).group(1))
    phi = float(re.search(r"solid fraction ([0-9.]+) in the region of discs\[3\]", summary).group(1))
    assert fraction <= f and 10 <= steps < 3000
    # the page's numbers: the same run (the engine is deterministic; the kernels, numba or
    # numpy, may round differently, so the step count may move by a few and the fraction
    # by its last printed digit)
    page = " ".join((REPO / "docs" / "packings.md").read_text().split())
    assert int(re.search(r"settled in (\d+) steps", page).group(1)) == pytest.approx(steps, abs=5)
    assert float(re.search(r"solid fraction ([0-9.]+) in the region", page).group(1)) == pytest.approx(phi, abs=2e-3)
    # the same deposit in this process: the same steps, the same file bit for bit (the
    # engine is deterministic), and the rule of ddaframe.packing.deposit holds
    model = Model.from_yaml(scene)
    seen = []
    result = deposit(model, f, callback=lambda m: seen.append(m.energy()["kinetic"]))
    assert result.settled and result.steps == steps and result.kinetic_fraction <= f
    peak = np.maximum.accumulate([Model.from_yaml(scene).energy()["kinetic"]] + seen)[1:]
    assert np.all(np.array(seen[-SETTLE_HOLD_STEPS:]) <= f * peak[-SETTLE_HOLD_STEPS:])
    assert not np.all(np.array(seen[-SETTLE_HOLD_STEPS - 1:]) <= f * peak[-SETTLE_HOLD_STEPS - 1:])
    write_disc_file(tmp_path / "again.csv", model, comment=(tmp_path / "deposit.csv").read_text().splitlines()[0][2:])
    assert (tmp_path / "again.csv").read_bytes() == (tmp_path / "deposit.csv").read_bytes()
    # the file is a scene's discs: the grains settled inside the box, the walls kept
    nxt = write_scene(tmp_path, NEXT, "next.yaml")
    m = Model.from_yaml(nxt)
    assert m.state.count == 77 and sorted(set(m.state.group.tolist())) == ["grain", "wall"]
    grains = m.state.group == "grain"
    region = packing_regions(model.scene)[0][1]
    assert np.all(m.state.position[grains, 1] < 1.0) and region.contains(m.state.position[grains]).all()
    m.step(5)
    check = run_cli("check", nxt)
    assert check.returncode == 0 and check.stdout.startswith("ok: "), check.stderr


STILL = {"time": {"dt": 1e-3, "steps": 100},
         "materials": {"rock": {"density": 2.6, "young": 1e6, "poisson": 0.3}},
         "discs": [{"center": [0.0, 0.0], "radius": 0.1, "material": "rock"}]}


SPINNING = {**STILL, "discs": [{**STILL["discs"][0], "group": "grain"},
                               {"center": [1.0, 0.0], "radius": 0.1, "material": "rock", "angular_velocity": 10.0,
                                "group": "wall"}],
            "fixed_springs": [{"group": "wall", "stiffness": 1e6}]}


def test_pack_of_one_group_and_the_unsettled_case(tmp_path):
    scene = write_scene(tmp_path, BOX)
    jobs = {"group": ("pack", scene, "--out", tmp_path / "grains.csv", "--group", "grain", "--quiet"),
            "unsettled": ("pack", scene, "--out", tmp_path / "none.csv", "--max-steps", 40, "--quiet"),
            # a disc at rest, 5 steps: too few to judge (packing.SETTLE_MIN_STEPS) though nothing moves
            "too_few": ("pack", write_scene(tmp_path, STILL, "still.yaml"), "--out", tmp_path / "few.csv",
                        "--max-steps", 5, "--quiet"),
            # a disc held at its centre that turns for ever: the message says where the energy is
            "spinning": ("pack", write_scene(tmp_path, SPINNING, "spinning.yaml"), "--out",
                         tmp_path / "spin.csv", "--max-steps", 40, "--quiet"),
            # ... and of the group written, at rest beside it: settled (the turning disc held it)
            "spinning_other": ("pack", tmp_path / "spinning.yaml", "--out", tmp_path / "rest.csv",
                               "--max-steps", 40, "--group", "grain", "--quiet")}
    done = run_cli_many(jobs)
    assert done["group"].returncode == 0 and done["group"].stdout == "", done["group"].stderr
    lines = (tmp_path / "grains.csv").read_text().splitlines()
    assert lines[0].startswith("# ddaframe pack scene.yaml: ") and len(lines) == 2 + 40
    assert all(line.split(",")[4] == "grain" for line in lines[2:])
    un = done["unsettled"]
    assert un.returncode == 3 and "Traceback" not in un.stderr, un.stderr
    assert un.stderr.startswith("ddaframe: pack: not settled after 40 steps") and "nothing written" in un.stderr
    assert not (tmp_path / "none.csv").exists()
    few = done["too_few"]
    assert few.returncode == 3 and few.stderr.count("\n") == 1, few.stderr
    assert "kinetic fraction 0 is within --kinetic-fraction 0.001, but settling is judged from step 10 on" \
        in few.stderr
    assert not (tmp_path / "few.csv").exists()
    spin = done["spinning"]
    assert spin.returncode == 3 and spin.stderr.count("\n") == 1, spin.stderr
    assert "kinetic fraction 1 > --kinetic-fraction 0.001 (100 % of it in disc 1, mostly its rotation)" \
        in spin.stderr
    rest = done["spinning_other"]
    assert rest.returncode == 0, rest.stderr
    first, *rows = (tmp_path / "rest.csv").read_text().splitlines()
    assert first.startswith("# ddaframe pack spinning.yaml: 10 steps") and len(rows) == 1 + 1   # header, disc 0


def test_pack_refuses_bad_options_with_one_line_and_writes_nothing(tmp_path):
    scene = write_scene(tmp_path, BOX)
    (tmp_path / "taken.csv").write_text("x\n")
    (tmp_path / "adir").mkdir()
    out = tmp_path / "out.csv"
    jobs = {
        "fraction-0": (["--kinetic-fraction", 0], ["--kinetic-fraction: 0 is not allowed; allowed: a number > 0 and < 1"]),
        "fraction-nan": (["--kinetic-fraction", "nan"], ["--kinetic-fraction"]),
        "max-steps": (["--max-steps", 0], ["--max-steps: 0 is not allowed; allowed: a whole number >= 1"]),
        "group": (["--group", "sand"], ["--group: no disc in group 'sand'", "'grain', 'wall'"]),
    }
    procs = run_cli_many({k: ("pack", scene, "--out", out, *extra) for k, (extra, _) in jobs.items()}
                         | {"exists": ("pack", scene, "--out", tmp_path / "taken.csv"),
                            "dir": ("pack", scene, "--out", tmp_path / "adir"),
                            "parent": ("pack", scene, "--out", tmp_path / "no" / "d.csv"),
                            "scene": ("pack", tmp_path / "missing.yaml", "--out", out)})
    for key, (_, fragments) in jobs.items():
        assert_one_line_error(procs[key], *fragments)
    assert_one_line_error(procs["exists"], "exists", "--overwrite")
    assert_one_line_error(procs["dir"], "is a directory")
    assert_one_line_error(procs["parent"], "does not exist")
    assert_one_line_error(procs["scene"], "missing.yaml", "cannot read")
    assert not out.exists() and (tmp_path / "taken.csv").read_text() == "x\n"


PACKING = """\
time: {dt: 1.0e-3, steps: 2}
materials:
  rock: {density: 2.0, young: 1.0e+4, poisson: 0.3}
discs:
  - ENTRY
"""
UNIFORM = "{uniform: {min: 0.01, max: 0.02}}"
BOX_REGION = "{box: [0, 0, 1, 1]}"


def packing_entry(radius=UNIFORM, region=BOX_REGION, amount="count: 100") -> str:
    return f"{{packing: {{radius: {radius}, region: {region}, {amount}, material: rock}}}}"


#: case -> (the discs entry, fragments of the error line)
BROKEN = {
    "csv-unknown-material": ("{file: bad_material.csv}",
                             ["scene.yaml: discs[0].file (line 5)",
                              "bad_material.csv line 3: unknown material 'granite'", "allowed: one of 'rock'"]),
    "csv-missing-column": ("{file: no_radius.csv}", ["discs[0].file", "no_radius.csv line 1: no column 'radius'"]),
    "count-and-fraction": (packing_entry(amount="count: 10, solid_fraction: 0.3"),
                           ["discs[0].packing (line 5)", "give exactly one of 'count' or 'solid_fraction'"]),
    "unreachable-fraction": (packing_entry(amount="solid_fraction: 0.85"),
                             ["discs[0].packing.solid_fraction", "reached 0.", "got 0.85", "ddaframe pack"]),
    "polygon-two-vertices": (packing_entry(region="{polygon: [[0, 0], [1, 0]]}"),
                             ["discs[0].packing.region.polygon", "wrong number of items (2)"]),
    "table-sum": (packing_entry(radius="{table: {radii: [0.01, 0.02], fractions: [0.5, 0.4]}}"),
                  ["discs[0].packing.radius.table.fractions", "sum to 0.9"]),
    "table-negative": (packing_entry(radius="{table: {radii: [0.01, 0.02], fractions: [-0.5, 1.5]}}"),
                       ["discs[0].packing.radius.table.fractions[0]", "must be >= 0", "got -0.5"]),
    "series-missing": ("{series: {path: nowhere}}", ["discs[0].series.path", "no ParaView series there"]),
}


def test_broken_packing_entries_are_one_line_errors_of_the_command_line(tmp_path):
    # `ddaframe check` for every case; `ddaframe pack` (which loads the scene the same way,
    # before writing anything) for two
    (tmp_path / "bad_material.csv").write_text("x,y,radius,material\n0,0,1,rock\n3,0,1,granite\n")
    (tmp_path / "no_radius.csv").write_text("x,y,material,group\n0,0,rock,a\n")
    jobs = {}
    for case, (entry, _) in BROKEN.items():
        folder = tmp_path / case
        folder.mkdir()
        for name in ("bad_material.csv", "no_radius.csv"):
            (folder / name).write_bytes((tmp_path / name).read_bytes())
        scene = write_scene(folder, PACKING.replace("ENTRY", entry))
        jobs[case] = ("check", scene)
        if case in ("csv-unknown-material", "unreachable-fraction"):
            jobs[("pack", case)] = ("pack", scene, "--out", folder / "out.csv")
    procs = run_cli_many(jobs)
    for case, (_, fragments) in BROKEN.items():
        assert_one_line_error(procs[case], *fragments)
        if ("pack", case) in procs:
            assert_one_line_error(procs[("pack", case)], *fragments)
            assert not (tmp_path / case / "out.csv").exists()


def test_deposit_of_an_error_controlled_scene_runs_to_its_end_time():
    """Under ``time.tolerance`` a scene plans no step count: the deposit runs until the
    scene's end time (it compared the steps with None, a TypeError traceback of ``ddaframe
    pack``). One disc dropped 1 cm onto a floor (kn 1e5, ``generalized_alpha`` at
    rho_infinity 0) for at most 0.3 s."""
    scene = {"time": {"dt": 1e-3, "end": 0.3, "tolerance": 1e-2}, "gravity": [0.0, -9.81],
             "materials": {"m": {"density": 2.0, "young": 1e5, "poisson": 0.3, "rigid": True}},
             "discs": [{"center": [0.0, 0.51], "radius": 0.5, "material": "m"}],
             "walls": [{"points": [[-2.0, 0.0], [2.0, 0.0]], "material": "m"}],
             "contact": {"normal": {"stiffness": 1e5}}, "integrator": "generalized_alpha",
             "output": {"every": 300}}
    model = Model.from_dict(scene)
    assert model.steps_planned is None
    result = deposit(model, kinetic_fraction=1e-3)
    assert result.steps == model.step_count > 0
    assert result.settled or model.finished
