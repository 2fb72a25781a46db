"""Tests of the command line (ddaframe.cli), each through a real ``python -m ddaframe`` process.

Needs plugins/cundall_strack installed (pip install -e ./plugins/cundall_strack, part of
the README's test command: ``ddaframe terms`` and ``check`` must list its entry point) and
matplotlib (``ddaframe validate --plots``), from the ``test`` extra."""
from __future__ import annotations

import csv
import json
import re
import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import numpy as np
import pytest

from conftest import (BUILTIN_TERMS, REPO, SCENES, SMALL_SCENE_YAML, installed_plugin_file, run_cli,
                      run_cli_many, small_scene, write_scene)
from ddaframe import Model

ROCKFALL = SCENES / "rockfall_case2.yaml"


def assert_one_line_error(proc, *fragments: str) -> str:
    """Exit 2, stderr one non-empty line ``ddaframe: error: ...`` naming every fragment."""
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].strip(), proc.stderr
    line = lines[0]
    assert line.startswith("ddaframe: error: "), line
    for fragment in fragments:
        assert fragment in line, (fragment, line)
    return line


# =========================================================== broken scenes -> exit 2


def _replace(old: str, new: str):
    """A scene edit: replace one exact piece of SMALL_SCENE_YAML (which must occur once)."""
    def edit(text: str) -> str:
        assert text.count(old) == 1, old
        return text.replace(old, new)
    return edit


def _append(extra: str):
    return lambda text: text + extra


def _viscous_damping(parameters: str):
    """A scene edit: the plugin damping law viscous_damping (plugins: its file, on a new
    first line) with ``parameters: {<parameters>}`` in the damping slot, on a new last
    line; the normal law is then on line 9, the damping law on line 10."""
    def edit(text: str) -> str:
        law = "  damping: {law: viscous_damping, parameters: {" + parameters + "}}\n"
        return f"plugins: ['{VISCOUS_DAMPING_FILE}']\n" + _append(law)(text)
    return edit


VISCOUS_DAMPING_FILE = REPO / "plugins" / "viscous_damping" / "ddaframe_viscous_damping.py"
DISC1 = "- {center: [1.0, 0.0], radius: 0.5, material: rock}"
MATERIAL = "rock: {density: 2.0, young: 1.0e+4, poisson: 0.3}"
NORMAL = "normal: {stiffness: 1.0e+4}"

#: id -> (edit of the valid scene text, fragments the error line must contain: the field
#: path and, where the scene gives one, the offending value as ``got <value>``).
BROKEN = {
    "unknown-top-level-key": (_append("speed_of_light: 3.0e+8\n"),
                              ["speed_of_light", "unknown key", "got 300000000.0"]),
    "unknown-disc-key": (_replace(DISC1, DISC1[:-1] + ", colour: red}"),
                         ["discs[1].colour", "unknown key", "got 'red'"]),
    "negative-radius": (_replace(DISC1, DISC1.replace("radius: 0.5", "radius: -0.5")),
                        ["discs[1].radius", "got -0.5"]),
    "poisson-equal-1": (_replace(MATERIAL, MATERIAL.replace("0.3", "1.0")),
                        ["materials.rock.poisson", "got 1.0"]),
    "missing-material": (_replace(DISC1, DISC1.replace("material: rock", "material: granite")),
                         ["discs[1].material", "got 'granite'"]),
    "negative-dt": (_replace("dt: 1.0e-4", "dt: -1.0e-4"), ["time.dt", "got -0.0001"]),
    "zero-dt": (_replace("dt: 1.0e-4", "dt: 0.0"), ["time.dt", "got 0.0"]),
    "nan": (_replace("young: 1.0e+4", "young: .nan"), ["materials.rock.young", "got nan"]),
    "inf": (_replace(DISC1, DISC1.replace("radius: 0.5", "radius: .inf")),
            ["discs[1].radius", "got inf"]),
    "string-for-number": (_replace("density: 2.0", "density: heavy"),
                          ["materials.rock.density", "got 'heavy'"]),
    "unknown-integrator": (_append("integrator: euler\n"), ["integrator", "'euler'"]),
    # detected by the scene builder against the term registry, not by the schema
    "unknown-normal-law": (_replace(NORMAL, "normal: {law: nope, stiffness: 1.0e+4}"),
                           ["contact.normal.law (line 8)", "unknown contact law", "'nope'",
                            "allowed: one of 'normal_contact'"]),
    "unknown-shear-law": (_append("  shear: {law: nope, friction: 0.5}\n"),
                          ["contact.shear.law (line 9)", "unknown contact law", "'nope'"]),
    "shear-law-as-normal-law": (_replace(NORMAL, "normal: {law: shear_contact, stiffness: 1.0e+4}"),
                                ["contact.normal.law (line 8)", "a shear law, not a normal contact law",
                                 "'shear_contact'"]),
    "normal-law-as-shear-law": (_append("  shear: {law: normal_contact, friction: 0.5}\n"),
                                ["contact.shear.law (line 9)", "a normal law", "'normal_contact'"]),
    # law parameters, checked against the law's declared parameters
    "shear-stiffness-given-twice": (_append("  shear: {friction: 0.5, parameters: {stiffness: 5.0}}\n"),
                                    ["scene.yaml: contact.shear.parameters.stiffness (line 9): given twice, "
                                     "also as contact.shear.stiffness", "got 5.0"]),
    "shear-friction-given-twice": (_append("  shear: {friction: 0.5, parameters: {friction: high}}\n"),
                                   ["contact.shear.parameters.friction (line 9): given twice, also as "
                                    "contact.shear.friction", "got 'high'"]),
    "normal-stiffness-given-twice": (_replace(NORMAL, "normal: {stiffness: 1.0e+4, parameters: {stiffness: 5.0}}"),
                                     ["contact.normal.parameters.stiffness (line 8): given twice, also as "
                                      "contact.normal.stiffness", "got 5.0"]),
    "unknown-law-parameter": (_replace(NORMAL, "normal: {stiffness: 1.0e+4, parameters: {friction: high}}"),
                              ["contact.normal.parameters.friction (line 8): unknown parameter of law "
                               "'normal_contact'", "got 'high'"]),
    "plugin-law-parameter-not-a-number": (_viscous_damping("restitution: high"),
                                          ["contact.damping.parameters.restitution (line 10): must be a number",
                                           "got 'high'", "allowed: number > 0 and <= 1"]),
    "plugin-law-parameter-out-of-range": (_viscous_damping("restitution: 1.5"),
                                          ["contact.damping.parameters.restitution (line 10): must be <= 1",
                                           "got 1.5", "allowed: number > 0 and <= 1"]),
    "plugin-law-parameter-not-finite": (_viscous_damping("restitution: 1" + "0" * 400),
                                        ["contact.damping.parameters.restitution (line 10): must be a finite "
                                         "number", "got 1000"]),
    "plugin-law-parameter-inf": (_viscous_damping("restitution: .inf"),
                                 ["contact.damping.parameters.restitution (line 10): must be a finite number",
                                  "got inf"]),
    "plugin-law-parameter-unknown": (_viscous_damping("restitutoin: 0.5"),
                                     ["contact.damping.parameters.restitutoin (line 10): unknown parameter of law "
                                      "'viscous_damping'", "allowed: restitution"]),
    "plugin-law-parameter-missing": (_viscous_damping(""),
                                     ["contact.damping.parameters (line 10): required parameter 'restitution' of "
                                      "law 'viscous_damping' is missing", "got no keys"]),
    "plugin-law-without-its-plugin": (_append("  damping: {law: viscous_damping, parameters: {restitution: 0.5}}\n"),
                                      ["contact.damping.law (line 9): unknown contact law", "'viscous_damping'"]),
    "plugin-module-missing": (lambda text: "plugins: [no_such_plugin_module_for_test]\n" + text,
                              ["scene.yaml: plugins[0] (line 1): cannot load it: ModuleNotFoundError",
                               "got 'no_such_plugin_module_for_test'"]),
    "missing-discs": (lambda text: text.split("discs:")[0] + "contact:" + text.split("contact:")[1],
                      ["scene.yaml: discs", "required key is missing"]),
    "yaml-syntax-error": (_replace("steps: 5}", "steps: 5"), ["scene.yaml: line 2", "YAML syntax error"]),
}


#: The unsafe tag would create MARKER (a file in the case's folder) if it were executed.
UNSAFE_TAG = (_append('extra: !!python/object/apply:os.system ["echo hacked > MARKER"]\n'),
              ["scene.yaml", "python/object/apply"])
COMMANDS = ("check", "run")


@pytest.fixture(scope="module")
def broken_runs(tmp_path_factory):
    """(case, command) -> (CompletedProcess, case folder), all run as one parallel batch."""
    jobs, folders = {}, {}
    for case, (edit, _) in {**BROKEN, "unsafe-tag": UNSAFE_TAG}.items():
        for command in COMMANDS:
            folder = tmp_path_factory.mktemp(f"{case}-{command}")
            text = edit(SMALL_SCENE_YAML).replace("MARKER", str(folder / "hacked"))
            scene = write_scene(folder, text)
            jobs[case, command] = (["check", scene] if command == "check"
                                   else ["run", scene, "--out", folder / "out", "--quiet"])
            folders[case, command] = folder
    results = run_cli_many(jobs)
    return {key: (results[key], folders[key]) for key in jobs}


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("case", list(BROKEN))
def test_broken_scene_exits_2_with_one_line(broken_runs, case, command):
    proc, folder = broken_runs[case, command]
    assert_one_line_error(proc, *BROKEN[case][1])
    assert proc.stdout == ""
    assert not (folder / "out").exists()     # nothing is written before the scene is valid


@pytest.mark.parametrize("command", COMMANDS)
def test_unsafe_yaml_tag_is_rejected_not_executed(broken_runs, command):
    proc, folder = broken_runs["unsafe-tag", command]
    assert "os.system" in (folder / "scene.yaml").read_text()
    assert_one_line_error(proc, *UNSAFE_TAG[1])
    assert not (folder / "hacked").exists()
    assert proc.stdout == ""
    assert not (folder / "out").exists()


def test_the_small_scene_itself_is_valid(tmp_path):
    """Guard: the broken scenes fail because of their one edit, not because the base is bad."""
    proc = run_cli("check", write_scene(tmp_path, SMALL_SCENE_YAML))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("ok:")


def test_unknown_shear_law_with_zero_friction_is_rejected(tmp_path):
    scene = write_scene(tmp_path, SMALL_SCENE_YAML + "  shear: {law: nope, friction: 0.0}\n")
    assert_one_line_error(run_cli("check", scene), "contact.shear.law", "'nope'")


@pytest.mark.parametrize("command", COMMANDS)
def test_a_plugin_file_that_fails_to_load_is_a_one_line_error(tmp_path, command):
    (tmp_path / "broken_law.py").write_text("raise RuntimeError('boom')\n")
    scene = write_scene(tmp_path, "plugins: [broken_law.py]\n" + SMALL_SCENE_YAML)
    args = ["check", scene] if command == "check" else ["run", scene, "--out", tmp_path / "out", "--quiet"]
    proc = run_cli(*args)
    assert_one_line_error(proc, "scene.yaml: plugins[0] (line 1): cannot load it: RuntimeError: boom",
                          "got 'broken_law.py'")
    assert proc.stdout == "" and not (tmp_path / "out").exists()


def test_a_plugin_laws_parameters_run(tmp_path):
    """The checked parameters reach the law: an integer restitution is a number like 1.0."""
    scene = write_scene(tmp_path, _viscous_damping("restitution: 1")(SMALL_SCENE_YAML))
    proc = run_cli("check", scene)
    assert proc.returncode == 0, proc.stderr
    assert "normal_contact, viscous_damping" in proc.stdout.split("terms:")[1]
    proc = run_cli("run", scene, "--out", tmp_path / "out", "--quiet")
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "out" / "summary.json").exists()


# ================================================================ bad arguments


BAD_ARGUMENTS = {
    "no-subcommand": [],
    "unknown-subcommand": ["frobnicate"],
    "run-without-out": ["run", "SCENE"],
    "steps-not-an-integer": ["run", "SCENE", "--out", "OUT", "--steps", "three"],
    "steps-negative": ["run", "SCENE", "--out", "OUT", "--steps", "-1"],
    "steps-beyond-time-steps-bound": ["run", "SCENE", "--out", "OUT", "--steps", "99999999999999999999999"],
    "missing-scene-file": ["check", "does_not_exist.yaml"],
    "out-is-a-file": ["run", "SCENE", "--out", "A_FILE"],
    "keep-0": ["run", "SCENE", "--out", "OUT", "--checkpoint-every", "2", "--keep", "0"],
    "log-every-0": ["run", "SCENE", "--out", "OUT", "--log-json", "OUT.jsonl", "--log-every", "0"],
    "checkpoint-every-0": ["run", "SCENE", "--out", "OUT", "--checkpoint-every", "0"],
    "threads-0": ["run", "SCENE", "--out", "OUT", "--threads", "0"],
    # (validate checks --plots before it runs the cases: it wrote the JSON, then raised)
    "plots-below-a-file": ["validate", "--quick", "--case", "wave_1d", "--json", "OUT.json",
                           "--plots", "A_FILE/figs"],
}
#: of these, the line also says what is allowed (the others are argparse's usage lines)
SAYS_ALLOWED = ("steps-negative", "steps-beyond-time-steps-bound", "keep-0", "log-every-0", "checkpoint-every-0", "threads-0")
#: and names the option
NAMES_OPTION = {"threads-0": "--threads: ", "plots-below-a-file": "--plots: "}


@pytest.fixture(scope="module")
def bad_argument_runs(tmp_path_factory):
    jobs, folders = {}, {}
    for case, args in BAD_ARGUMENTS.items():
        folder = tmp_path_factory.mktemp(case)
        (folder / "a_file").write_text("x")
        subst = {"SCENE": write_scene(folder, SMALL_SCENE_YAML), "OUT": folder / "out",
                 "A_FILE": folder / "a_file", "OUT.json": folder / "out.json",
                 "A_FILE/figs": folder / "a_file" / "figs"}
        jobs[case] = [subst.get(a, a) for a in args]
        folders[case] = folder
    results = run_cli_many(jobs)
    return {case: (results[case], folders[case]) for case in jobs}


@pytest.mark.parametrize("case", list(BAD_ARGUMENTS))
def test_bad_arguments_exit_2_with_one_line(bad_argument_runs, case):
    proc, folder = bad_argument_runs[case]
    assert_one_line_error(proc)
    if case in SAYS_ALLOWED:
        assert "is not allowed; allowed: a whole number >= " in proc.stderr, proc.stderr
    if case in NAMES_OPTION:
        assert proc.stderr.startswith("ddaframe: error: " + NAMES_OPTION[case]), proc.stderr
    assert proc.stdout == ""
    assert not (folder / "out").exists() and not (folder / "out.json").exists()
    assert (folder / "a_file").read_text() == "x"


# ============================================================== run: the outputs


def history_steps(total: int, every: int) -> list[int]:
    """The rule of cli.cmd_run: step 0, then every step k with k % every == 0, and the last."""
    return [0] + [k for k in range(1, total + 1) if k % every == 0 or k == total]


def read_csv(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def _float(text: str) -> float:
    """A number of the CSV (plain decimal, checked by test_final_state_numbers_are_plain)."""
    return float(text)


@pytest.fixture(scope="module")
def rockfall_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("rockfall") / "out"
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", 3, "--quiet", timeout=120)
    return proc, out


def test_run_rockfall_exits_0_quietly(rockfall_run):
    proc, out = rockfall_run
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "" and proc.stderr == ""           # --quiet: no bar, no summary line
    assert sorted(p.name for p in out.iterdir()) == [
        "contacts.csv", "final_state.csv", "history.csv", "manifest.json", "scene.resolved.json",
        "summary.json"]


def test_manifest_lists_every_output_with_its_checksum(rockfall_run):
    import hashlib
    _, out = rockfall_run
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["finished"] is True and manifest["stopped"] is None
    names = sorted(p.name for p in out.iterdir() if p.name != "manifest.json")
    assert sorted(manifest["files"]) == names
    for name, entry in manifest["files"].items():
        data = (out / name).read_bytes()
        assert entry == {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}


def test_an_existing_output_directory_is_not_overwritten(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "history.csv").write_text("an earlier run\n")
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", "1", "--quiet")
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "--out" in proc.stderr and "--overwrite" in proc.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before          # nothing written
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", "1", "--quiet", "--overwrite")
    assert proc.returncode == 0, proc.stderr
    assert (out / "history.csv").read_text() != "an earlier run\n"
    assert (out / "manifest.json").is_file()


def test_run_rockfall_history_rows(rockfall_run):
    _, out = rockfall_run
    header, rows = read_csv(out / "history.csv")
    assert header[:2] == ["step [-]", "time [s]"]
    # every column has its unit; the probes' are named probe.NAME.SIGNAL
    assert all(re.fullmatch(r"(\w+|probe\.\w+\.\w+) \[[^\]]+\]", h) for h in header), header
    assert "kinetic [kN m]" in header and "total [kN m]" in header
    assert "probe.rock_force_peak.force_y [kN]" in header
    every = Model.from_yaml(ROCKFALL).scene.output.every
    assert every == 10
    expected = history_steps(3, every)
    assert expected == [0, 3]
    assert [int(r[0]) for r in rows] == expected
    np.testing.assert_allclose([float(r[1]) for r in rows], [k * 1e-4 for k in expected],
                               rtol=1e-12, atol=0)
    assert all(len(r) == len(header) for r in rows)


def test_history_every_rule_on_a_small_scene(tmp_path):
    data = small_scene()
    data["output"] = {"every": 2}
    out = tmp_path / "out"
    proc = run_cli("run", write_scene(tmp_path, data), "--out", out, "--quiet")
    assert proc.returncode == 0, proc.stderr
    _, rows = read_csv(out / "history.csv")
    assert [int(r[0]) for r in rows] == history_steps(5, 2) == [0, 2, 4, 5]


def test_run_rockfall_final_state_matches_the_python_api(rockfall_run):
    _, out = rockfall_run
    header, rows = read_csv(out / "final_state.csv")
    assert header[:3] == ["id", "x [m]", "y [m]"]
    assert len(rows) == 436
    assert [int(r[0]) for r in rows] == list(range(436))
    cli_pos = np.array([[_float(r[1]), _float(r[2])] for r in rows])

    model = Model.from_yaml(ROCKFALL)
    model.step(3)
    # Same scene, same code path: the CLI calls Model.run with a callback that only writes
    # history rows (Model.energy reads the state, it must not change it), and the CSV holds
    # repr() of each float, which round-trips exactly. So equality is expected bit for bit;
    # atol=1e-12 m (1e-11 of the 0.1 m discs) only admits a writer that prints fewer digits,
    # far below the 1e-7 m (median) to 3e-3 m (the rock) the discs move in these 3 steps.
    np.testing.assert_allclose(cli_pos, model.state.position, rtol=0, atol=1e-12)
    assert np.any(cli_pos != Model.from_yaml(ROCKFALL).state.position)   # the discs moved

    c_header, c_rows = read_csv(out / "contacts.csv")
    assert c_header[:3] == ["i", "j", "state"]
    report = model.contacts
    assert len(c_rows) == len(report) > 0
    np.testing.assert_array_equal([[int(r[0]), int(r[1])] for r in c_rows], report.pairs)
    assert [r[2] for r in c_rows] == report.state.tolist()


def test_final_state_numbers_are_plain(rockfall_run):
    _, out = rockfall_run
    _, rows = read_csv(out / "final_state.csv")
    for row in rows[:5]:
        [float(v) for v in row[1:10]]       # x ... strain_rate are plain numbers


def test_run_rockfall_json_outputs(rockfall_run):
    _, out = rockfall_run
    summary = json.loads((out / "summary.json").read_text())
    assert {"discs", "steps", "wall_s", "s_per_step"} <= set(summary)
    assert summary["discs"] == 436 and summary["steps"] == 3
    assert summary["wall_s"] > 0
    assert 0 <= summary["compile_s"] <= summary["wall_s"]
    assert summary["s_per_step"] == pytest.approx((summary["wall_s"] - summary["compile_s"]) / 3, rel=1e-12)
    resolved = json.loads((out / "scene.resolved.json").read_text())
    assert resolved["time"]["dt"] == 1e-4 and resolved["output"]["every"] == 10
    assert resolved["contact"]["shear"]["law"] == "shear_contact"
    assert resolved["solver"]["name"] == "auto" and resolved["solver"]["tolerance"] == 1e-10  # defaults filled in
    assert summary["unsettled_steps"] == 0


def test_steps_accepted_at_the_open_close_cap_are_counted_and_warned_about(tmp_path):
    """Case 2 with the open-close iteration capped at one round: a step whose round changed
    a contact state is accepted unsettled (health.stop_at_iteration_cap is off), 15 of the
    first 30 (measured; the count is the steps with ``StepStats.converged`` False, checked
    against the Python API). The run ends normally, with one warning line and the count in
    summary.json; the settled run above has neither."""
    cap = ("contact.detection.max_iterations", 1)
    model, unsettled = Model.from_yaml(ROCKFALL, [cap]), []
    model.run(30, callback=lambda m: unsettled.append(not m.last_stats.converged))
    assert model.unsettled_steps == sum(unsettled) > 0
    out = tmp_path / "out"
    proc = run_cli("run", ROCKFALL, "--out", out, "--steps", 30, "--quiet", "--set", f"{cap[0]}={cap[1]}",
                   timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == (f"ddaframe: warning: {sum(unsettled)} of 30 steps ended at the open-close cap "
                           "(contact.detection.max_iterations = 1) without settling; their contact states "
                           "are the last round's. Set health.stop_at_iteration_cap: true to stop at the "
                           "first, or shorten time.dt (docs/reliability.md)\n")
    assert json.loads((out / "summary.json").read_text())["unsettled_steps"] == sum(unsettled)
    # a run that then stops on a health check warns too, before its stop line
    stopped = run_cli("run", ROCKFALL, "--out", tmp_path / "stopped", "--steps", 30, "--quiet",
                      "--set", f"{cap[0]}={cap[1]}", "--set", "health.max_penetration_ratio=0.02", timeout=120)
    lines = stopped.stderr.splitlines()
    assert stopped.returncode == 3 and len(lines) == 2, stopped.stderr
    assert lines[0].startswith("ddaframe: warning: 1 of 1 steps ended at the open-close cap")
    assert lines[1].startswith("ddaframe: numerical stop: step 2 ")


# ======================================================== check / terms / plugins


@pytest.mark.parametrize("scene", sorted(SCENES.glob("*.yaml")), ids=lambda p: p.stem)
def test_check_every_bundled_scene(scene):
    proc = run_cli("check", scene)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert len(lines) == 1 and lines[0].startswith("ok:"), proc.stdout
    assert proc.stderr == ""


def test_terms_lists_builtins_and_the_entry_point_plugin():
    assert any(ep.name == "cundall_strack" for ep in entry_points(group="ddaframe.terms")), \
        "the cundall_strack plugin is not installed (pip install -e plugins/cundall_strack)"
    proc = run_cli("terms")
    assert proc.returncode == 0, proc.stderr
    rows = {line.split()[0]: line for line in proc.stdout.splitlines()[1:] if line.strip()}
    for name in BUILTIN_TERMS:
        assert name in rows, name
        assert "builtin" in rows[name]
    assert "cundall_strack" in rows
    assert "entry point" in rows["cundall_strack"]
    assert rows["cundall_strack"].split()[3] == "shear" and rows["body_force"].split()[3] == "-"   # slot


def test_terms_json_gives_the_declared_metadata():
    proc = run_cli("terms", "--json")
    assert proc.returncode == 0, proc.stderr
    terms = {t["name"]: t for t in json.loads(proc.stdout)}
    assert set(BUILTIN_TERMS) | {"cundall_strack"} <= set(terms)
    assert terms["normal_contact"]["support"] == "pair" and terms["normal_contact"]["phase"] == "iteration"
    assert terms["shear_contact"]["positive_semidefinite"] is False
    assert "tangential_displacement" in terms["cundall_strack"]["state"]
    assert terms["fixed_spring"]["parameters"].keys() == {"stiffness", "anchor"}
    kp = terms["normal_contact"]["parameters"]["stiffness"]
    assert kp["unit"] == "kN/m" and kp["allowed"] == "number > 0" and kp["high"] is None    # (inf: null)
    law = terms["cundall_strack"]
    assert law["slot"] == "shear" and law["contact_frame"] is True and law["conserving"] is True
    assert terms["normal_contact"]["objective"] is True and terms["point_load"]["does_work"] is True
    assert law["state"]["tangential_displacement"]["dtype"] == "float64"


def test_check_prints_the_explicit_limit_when_asked(tmp_path):
    # one rigid disc tied at its centre by a fixed spring k: omega_max = sqrt(k / m), the
    # limit 2 / omega_max; printed to 3 significant digits (relative rounding <= 5e-3)
    import math
    import re
    k, rho, r = 1.0e6, 2.0, 0.5
    scene = {"time": {"dt": 1e-3, "steps": 1},
             "materials": {"rock": {"density": rho, "young": 1e9, "poisson": 0.3, "rigid": True}},
             "discs": [{"center": [0.0, 0.0], "radius": r, "material": "rock"}],
             "fixed_springs": [{"disc": 0, "stiffness": k}]}
    path = write_scene(tmp_path, scene)
    plain = run_cli("check", path)
    assert plain.returncode == 0 and len(plain.stdout.splitlines()) == 1
    proc = run_cli("check", path, "--explicit-limit")
    assert proc.returncode == 0, proc.stderr
    ok, limit_line = proc.stdout.splitlines()
    assert ok == plain.stdout.strip()
    expected = 2.0 / math.sqrt(k / (rho * math.pi * r * r))
    printed = float(re.search(r"2 / omega_max = ([0-9.e+-]+) s", limit_line).group(1))
    assert printed == pytest.approx(expected, rel=5e-3)
    ratio = float(re.search(r"is ([0-9.e+-]+) times it", limit_line).group(1))
    assert ratio == pytest.approx(1e-3 / expected, rel=5e-3)


def test_check_scene_with_a_plugin_file(tmp_path):
    data = small_scene()
    data["contact"]["shear"] = {"law": "cundall_strack", "friction": 0.5}
    plugin = installed_plugin_file()     # the file its entry point imports, too
    data["plugins"] = [str(plugin)]
    proc = run_cli("check", write_scene(tmp_path, data))
    assert proc.returncode == 0, proc.stderr
    line = proc.stdout.strip()
    assert line.startswith("ok:")
    assert "cundall_strack" in line.split("terms:")[1]
    assert str(plugin) in line


# =========================================================== validate


def test_validate_one_case_writes_json_records_and_figures(tmp_path):
    out, figs = tmp_path / "v.json", tmp_path / "figs"
    proc = run_cli("validate", "--quick", "--case", "wave_1d", "--json", out, "--plots", figs, "--quiet",
                   timeout=120)
    assert proc.returncode == 0, proc.stderr
    recs = json.loads(out.read_text())
    assert {r["quantity"] for r in recs} >= {"c0", "c1", "c_v", "c_e", "peak_velocity_mean", "peak_strain_mean"}
    for r in recs:
        assert set(r) >= {"case", "quantity", "value", "reference", "source", "rel_error", "wall_s", "steps"}
        assert r["case"] == "wave_1d" and r["steps"] == 2000 and r["wall_s"] > 0
    c_v = next(r for r in recs if r["quantity"] == "c_v")
    assert c_v["reference"] == 66.71 and c_v["rel_error"] == pytest.approx((c_v["value"] - 66.71) / 66.71)
    # the printed table has one row per record
    assert sum(1 for line in proc.stdout.splitlines() if line.startswith("wave_1d ")) == len(recs)
    assert (figs / "fig4_wave_histories.png").stat().st_size > 10_000


@pytest.mark.parametrize("args, fragments", [
    (["--case", "rockfall_case9"], ["--case", "'rockfall_case9'", "allowed", "rockfall_case1"]),
    (["--json", "/nonexistent-dir/x.json"], ["--json", "/nonexistent-dir", "does not exist"]),
])
def test_validate_bad_arguments_fail_in_one_line_and_write_nothing(tmp_path, args, fragments):
    proc = run_cli("validate", "--quick", *args, "--plots", tmp_path / "figs", cwd=tmp_path)
    assert_one_line_error(proc, *fragments)
    assert not (tmp_path / "figs").exists()
    assert proc.stdout == ""


@pytest.mark.parametrize("signame", ["SIGTERM", "SIGINT"])
def test_a_signal_stops_the_run_at_the_end_of_a_step_with_its_outputs(tmp_path, signame):
    """SIGTERM / Ctrl-C: the step in progress ends, the state reached is written (final
    state, contacts, summary, a history row for that step, a checkpoint, the manifest) and
    the exit status is 128 + the signal number."""
    import signal
    import time
    out = tmp_path / "out"
    proc = subprocess.Popen([sys.executable, "-m", "ddaframe", "run", str(ROCKFALL), "--out", str(out),
                             "--steps", "1000000", "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    history = out / "history.csv"
    deadline = time.time() + 60
    while time.time() < deadline and (not history.is_file() or history.read_text().count("\n") < 4):
        time.sleep(0.05)                  # running: the header, step 0 and two more rows
    sig = getattr(signal, signame)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, err
    assert err.count("\n") == 1 and f"stopped by {signame} at the end of step" in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["stopped"]["signal"] == signame and summary["steps"] >= 20
    header, rows = read_csv(history)
    assert header[0] == "step [-]" and int(rows[-1][0]) == summary["steps"]   # the history reaches that step
    _, discs = read_csv(out / "final_state.csv")
    assert len(discs) == 436
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["finished"] is False and "final_state.csv" in manifest["files"]
    step = summary["steps"]
    assert (out / "checkpoints" / f"step_{step:09d}.json").is_file()   # a checkpoint to resume from


def test_initial_overlap_beyond_the_tolerance_is_refused(tmp_path):
    """Two discs 10 % of a radius into each other: one line naming the pair, the overlap and
    the key that allows it; nothing runs, nothing is written."""
    scene = tmp_path / "overlap.yaml"
    scene.write_text("time: {dt: 1.0e-3, steps: 2}\n"
                     "materials: {m: {density: 1.0, young: 1.0e+4, poisson: 0.3}}\n"
                     "discs:\n"
                     "  - {center: [0.0, 0.0], radius: 0.5, material: m}\n"
                     "  - {center: [0.95, 0.0], radius: 0.5, material: m}\n"
                     "contact: {normal: {stiffness: 1.0e+4}}\n")
    for cmd in (["check", scene], ["run", scene, "--out", tmp_path / "out"]):
        proc = run_cli(*cmd)
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
        assert "discs 0 and 1 overlap by 0.05 m (0.1 of the smaller radius)" in proc.stderr
        assert "health.max_initial_overlap = 0.01" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()
    inside = tmp_path / "inside.yaml"         # a disc placed inside a fixed boundary disc
    inside.write_text("time: {dt: 1.0e-3, steps: 2}\n"
                      "materials: {m: {density: 1.0, young: 1.0e+4, poisson: 0.3}}\n"
                      "discs:\n"
                      "  - {center: [0.0, 0.0], radius: 5.0, material: m, group: boundary}\n"
                      "  - {center: [1.0, 0.0], radius: 0.5, material: m}\n"
                      "fixed_springs: [{group: boundary, stiffness: 1.0e+6}]\n"
                      "contact: {normal: {stiffness: 1.0e+4}}\n")
    proc = run_cli("check", inside)
    assert proc.returncode == 2 and "discs 0 and 1 overlap by 4.5 m (9 of the smaller radius)" in proc.stderr, \
        proc.stderr
    scene.write_text(scene.read_text() + "health: {max_initial_overlap: 0.2}\n")
    assert run_cli("check", scene).returncode == 0


def test_a_poisson_ratio_above_the_physical_range_warns_but_runs(tmp_path):
    scene = tmp_path / "nu.yaml"
    scene.write_text("time: {dt: 1.0e-3, steps: 2}\n"
                     "materials: {m: {density: 1.0, young: 1.0e+4, poisson: 0.7}}\n"
                     "discs:\n  - {center: [0.0, 0.0], radius: 0.5, material: m}\n")
    for cmd in (["check", scene], ["run", scene, "--out", tmp_path / "out", "--quiet"]):
        proc = run_cli(*cmd)
        assert proc.returncode == 0 and proc.stderr.count("\n") == 1, proc.stderr
        assert proc.stderr.startswith("ddaframe: warning: nu.yaml: materials.m.poisson = 0.7 is above 0.5")
    assert (tmp_path / "out" / "summary.json").is_file()


def test_check_names_the_terms_of_installed_plugins():
    proc = run_cli("check", ROCKFALL)
    assert proc.returncode == 0
    assert "installed plugin terms: cundall_strack (entry point cundall_strack" in proc.stdout


def test_a_scene_of_too_many_discs_is_refused_before_the_arrays_are_made():
    from ddaframe.scene.build import build_scene
    from ddaframe.errors import SceneError
    data = {"time": {"dt": 1e-3, "steps": 1}, "materials": {"m": {"density": 1.0, "young": 1.0, "poisson": 0.0}},
            "discs": [{"square_lattice": {"origin": [0.0, 0.0], "rows": 100_000, "columns": 100_000,
                                          "radius": 0.5, "material": "m"}}]}
    with pytest.raises(SceneError, match=r"discs\[0\]\.square_lattice\.rows.*10,000,000,000 discs.*at most 10,000,000"):
        build_scene(data)


def test_overwrite_leaves_nothing_of_the_earlier_run(tmp_path):
    """The earlier run wrote a series and a log into the directory; the run over it writes
    neither: none of the earlier files is left or listed in the new manifest, and a file
    put there after the earlier run ended is kept (and not listed: the run did not write it)."""
    out = tmp_path / "out"
    first = run_cli("run", ROCKFALL, "--out", out, "--steps", "4", "--quiet", "--set", "output.series_every=2",
                    "--log-json", out / "logs" / "log.jsonl")
    assert first.returncode == 0, first.stderr
    assert (out / "series.pvd").is_file() and (out / "logs" / "log.jsonl").is_file()
    (out / "notes.txt").write_text("mine\n")
    second = run_cli("run", ROCKFALL, "--out", out, "--steps", "3", "--quiet", "--overwrite")
    assert second.returncode == 0, second.stderr
    left = sorted(str(p.relative_to(out)) for p in out.rglob("*"))
    assert left == ["contacts.csv", "final_state.csv", "history.csv", "manifest.json", "notes.txt",
                    "scene.resolved.json", "summary.json"], left
    files = json.loads((out / "manifest.json").read_text())["files"]
    assert sorted(files) == [n for n in left if n not in ("manifest.json", "notes.txt")]   # (not the user's)


def test_overwrite_keeps_the_files_that_were_there_before_the_first_run(tmp_path):
    """A folder holding the scene and notes, run into twice with --overwrite: the manifest
    lists only what the run wrote, so the second run removes none of the user's files (it
    removed both, the scene it was running included: the manifest listed every file)."""
    out = tmp_path / "work"
    out.mkdir()
    scene = out / "scene.yaml"
    scene.write_text(Path(ROCKFALL).read_text())
    (out / "notes.txt").write_text("mine\n")
    for _ in range(2):
        proc = run_cli("run", scene, "--out", out, "--steps", "2", "--quiet", "--overwrite",
                       "--log-json", out / "log.jsonl")
        assert proc.returncode == 0, proc.stderr
        assert scene.is_file() and (out / "notes.txt").read_text() == "mine\n"
    files = json.loads((out / "manifest.json").read_text())["files"]
    assert "scene.yaml" not in files and "notes.txt" not in files and "log.jsonl" in files


def test_a_reader_that_leaves_early_gets_no_traceback():
    """``ddaframe terms --json | head -1``: the pipe's reader closed before the output is
    written (here before it starts: the same every time) ends the command quietly with the
    status of a program killed by SIGPIPE (it was a BrokenPipeError traceback, status 1)."""
    import subprocess
    import sys
    proc = subprocess.Popen([sys.executable, "-m", "ddaframe", "terms", "--json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    proc.stdout.close()
    err = proc.stderr.read()
    assert proc.wait(timeout=60) == 141 and err == "", err


def test_an_unknown_kernel_backend_is_a_one_line_input_error(tmp_path):
    """DDAFRAME_KERNELS=bogus: exit 2, one line naming the variable, the value and the
    backends, nothing written (it was a ValueError traceback, status 1)."""
    import os
    import subprocess
    import sys
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "ddaframe", "run", ROCKFALL, "--out", str(out), "--quiet"],
                          capture_output=True, text=True, timeout=60,
                          env={**os.environ, "DDAFRAME_KERNELS": "bogus"})
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert "DDAFRAME_KERNELS" in proc.stderr and "'bogus'" in proc.stderr and "numpy, numba" in proc.stderr
    assert not out.exists()


def test_overwrite_keeps_the_users_files_in_folders_named_as_outputs(tmp_path):
    """A scene folder with the user's own plots/, series/ and checkpoints/ files, run into
    with --overwrite (a series, checkpoints, then ``ddaframe plot``'s figures) and again:
    the second run removes every file ddaframe wrote there and none of the user's (they
    were removed whole: the three folders were treated as ddaframe's), and no manifest
    lists the user's files."""
    out = tmp_path / "work"
    mine = {"plots/figure_for_the_paper.png": "mine\n", "series/notes.txt": "mine\n",
            "checkpoints/README": "mine\n"}
    for rel, text in mine.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_text(text)
    first = run_cli("run", ROCKFALL, "--out", out, "--steps", "4", "--quiet", "--overwrite",
                    "--set", "output.series_every=2", "--checkpoint-every", "2")
    assert first.returncode == 0, first.stderr
    listed = json.loads((out / "manifest.json").read_text())["files"]
    assert any(n.startswith("series/") for n in listed) and any(n.startswith("checkpoints/") for n in listed)
    assert not set(mine) & set(listed), sorted(listed)
    plot = run_cli("plot", out)
    assert plot.returncode == 0 and (out / "plots" / "energy.png").is_file(), plot.stderr
    second = run_cli("run", ROCKFALL, "--out", out, "--steps", "2", "--quiet", "--overwrite")
    assert second.returncode == 0, second.stderr
    left = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert left == sorted(["contacts.csv", "final_state.csv", "history.csv", "manifest.json",
                           "scene.resolved.json", "summary.json", *mine]), left
    assert all((out / rel).read_text() == text for rel, text in mine.items())
    assert not set(mine) & set(json.loads((out / "manifest.json").read_text())["files"])


def test_the_figures_of_ddaframe_plot_are_outputs_of_the_run_folder():
    """``OUTPUT_FOLDERS['plots']`` names every figure ``plots.run_figures`` can write (so
    --overwrite removes them): the names in its source."""
    import inspect
    import re
    from ddaframe import plots
    from ddaframe.output import OUTPUT_FOLDERS
    named = set(re.findall(r'out / "([a-z_]+\.png)"', inspect.getsource(plots.run_figures)))
    assert named and named == set(OUTPUT_FOLDERS["plots"]), named


@pytest.mark.parametrize("args, needle", [
    (("validate", "--threads", "abc"), "argument --threads: invalid int value: 'abc'; allowed: a whole number "
                                       "(see ddaframe validate --help)"),
    (("run",), "the following arguments are required: scene, --out (see ddaframe run --help)"),
])
def test_an_option_of_the_wrong_type_says_what_is_allowed(args, needle, tmp_path):
    proc = run_cli(*args)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and needle in proc.stderr, proc.stderr
    assert proc.stderr.startswith("ddaframe: error: ")


def test_an_output_file_below_a_file_is_named_as_such(tmp_path):
    (tmp_path / "afile").write_text("x\n")
    for cmd in (("validate", "--quick"), ("study", SCENES / "two_disc_collision.yaml", "--dt", "1e-3")):
        proc = run_cli(*cmd, "--json", tmp_path / "afile" / "x.json")
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
        assert f"--json: directory {tmp_path / 'afile'} is a file, not a directory" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]


SWEEP = REPO / "ddaframe" / "sweeps" / "collision_stiffness.yaml"


@pytest.mark.parametrize("case", ["run below a file", "log below a file", "run in /proc", "log in /proc",
                                  "sweep below a file", "pack in /proc", "run name too long",
                                  "sweep name too long"])
def test_an_output_path_that_cannot_be_written_is_one_line_and_nothing_is_written(case, tmp_path):
    """Output paths that the file system refuses: below a regular file, or in /proc (a
    directory no file can be made in, even by root; a Linux machine, as CI's). Each is
    refused before anything is written (they gave tracebacks: the run's --out made below a
    file, the log opened in /proc after the run's folder was made)."""
    assert Path("/proc").is_dir()                  # (the cases need Linux's /proc)
    (tmp_path / "afile").write_text("")
    scene = SCENES / "two_disc_collision.yaml"
    out = tmp_path / "out"
    args = {"run below a file": ("run", scene, "--out", tmp_path / "afile" / "sub"),
            "log below a file": ("run", scene, "--out", out, "--log-json", tmp_path / "afile" / "log.jsonl"),
            "run in /proc": ("run", scene, "--out", "/proc/ddaframe-out"),
            "log in /proc": ("run", scene, "--out", out, "--log-json", "/proc/ddaframe-log.jsonl"),
            "sweep below a file": ("sweep", SWEEP, "--out", tmp_path / "afile" / "sub"),
            "pack in /proc": ("pack", REPO / "ddaframe" / "scenes" / "two_disc_collision.yaml",
                              "--out", "/proc/ddaframe-deposit.csv"),
            # a folder name longer than the file system's 255 bytes (OSError tracebacks)
            "run name too long": ("run", scene, "--out", tmp_path / ("a" * 300)),
            "sweep name too long": ("sweep", SWEEP, "--out", tmp_path / ("a" * 300))}[case]
    proc = run_cli(*args, "--quiet")
    assert_one_line_error(proc, "--out" if "log" not in case else "--log-json")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile"]      # nothing written


def test_a_sweep_run_name_too_long_for_a_folder_is_refused_before_anything_is_written(tmp_path):
    """A run's folder is runs/NN_<name>: a 300-character name passed, every run failed on
    'File name too long' and the sweep wrote its tables and figure (exit 3)."""
    sweep_file = tmp_path / "sweep.yaml"
    sweep_file.write_text(f"base: {SCENES / 'two_disc_collision.yaml'}\nruns:\n  - name: {'a' * 300}\n"
                          f"    set: {{time.steps: 5}}\n")
    proc = run_cli("sweep", sweep_file, "--out", tmp_path / "out", "--workers", "1")
    assert_one_line_error(proc, "runs[0].name", "at most 200 characters")
    assert not (tmp_path / "out").exists()

