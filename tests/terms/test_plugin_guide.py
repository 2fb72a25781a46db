"""docs/plugin-guide.md against the plugin it walks through (plugins/viscous_damping).

The guide marks every block the tests use with an HTML comment on the line before it:
``<!-- file: PATH -->`` (consecutive pieces of one file, concatenated as they are),
``<!-- snippet: NAME -->`` (Python the tests run) and ``<!-- output: NAME -->`` (what a
command or snippet printed). The guide's files are written to a temporary directory and
everything runs from there, so that neither the page nor the shipped plugin can drift.
"""
import ast
import contextlib
import io
import json
import os
import re
import shlex
import subprocess
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from ddaframe import cli
from ddaframe.terms import get_term, load_plugin, registry
from ddaframe.testing import check_all, check_term

ROOT = Path(__file__).resolve().parents[2]
GUIDE = ROOT / "docs" / "plugin-guide.md"
PLUGIN_DIR = "plugins/viscous_damping"
MODULE = f"{PLUGIN_DIR}/ddaframe_viscous_damping.py"
SCENE = f"{PLUGIN_DIR}/example.yaml"
PYPROJECT = f"{PLUGIN_DIR}/pyproject.toml"
NAME = "viscous_damping"
#: what ``ddaframe check`` lists for the example: the normal law, then the damping law
TERMS = f"terms: inertia, elastic, normal_contact, {NAME}"

_BLOCK = re.compile(r"^<!-- (file|snippet|output): (\S+) -->\n\n```[^\n]*\n(.*?)^```$", re.M | re.S)


def guide_blocks(kind: str) -> dict[str, str]:
    """{name: text} of the guide's marked blocks of one kind, pieces of a name concatenated."""
    out: dict[str, str] = {}
    for k, name, text in _BLOCK.findall(GUIDE.read_text(encoding="utf-8")):
        if k == kind:
            out[name] = out.get(name, "") + text
    return out


def printed(name: str) -> dict[str, float]:
    """An ``output:`` block of ``name value`` lines as {name: value}."""
    rows = [line.split() for line in guide_blocks("output")[name].splitlines()]
    return {key: float(value) for key, value in rows}


def digits(value: float) -> float:
    """Half a unit of the last of the 5 significant digits the guide prints."""
    return 0.5 * 10.0 ** (int(f"{abs(value):.4e}".split("e")[1]) - 4)


def write_guide_files(root: Path) -> Path:
    for rel, text in guide_blocks("file").items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


def probes(out: Path) -> dict[str, float]:
    return json.loads((out / "summary.json").read_text())["probes"]


@pytest.fixture
def own_registry():
    """Plugins loaded by a test leave the registry as they found it (tests/docs/test_docs.py
    requires every registered term to be in docs/formulation.md). If the plugin is
    installed, its entry-point copy is set aside so that the guide's copy can register."""
    with registry.isolated():
        registry._REGISTRY.pop(NAME, None)
        yield


def test_the_guides_file_blocks_are_the_shipped_plugin_byte_for_byte():
    files = guide_blocks("file")
    assert set(files) == {MODULE, SCENE, PYPROJECT}
    for rel, text in files.items():
        assert text == (ROOT / rel).read_text(encoding="utf-8"), (
            f"docs/plugin-guide.md and {rel} differ: change both")


def test_harness_snippet_passes_and_fails_on_a_broken_copy(tmp_path, own_registry, monkeypatch):
    write_guide_files(tmp_path)
    monkeypatch.chdir(tmp_path)             # the snippet names the plugin relative to the top
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(guide_blocks("snippet")["harness"], "plugin-guide.md", "exec"), {})
    assert out.getvalue().strip() == f"{NAME}: harness passed on 200 random scenes"
    assert get_term(NAME).origin == f"scene plugin {MODULE}"
    assert NAME in check_all(0)              # the registry-wide harness covers a loaded plugin

    # the guide's failure: the dashpot's sign flipped in frame_blocks (K != d2Pi/dD2)
    source = (tmp_path / MODULE).read_text()
    good = "cf[:, 0, 0], f[:, 0] = rate, force"
    bad = "cf[:, 0, 0], f[:, 0] = -rate, force"
    assert f"`{bad}`" in GUIDE.read_text(encoding="utf-8")      # the change the guide names
    assert source.count(good) == 1
    broken = tmp_path / "broken_law.py"
    broken.write_text(source.replace(good, bad).replace(f'name = "{NAME}"', f'name = "{NAME}_broken"'))
    load_plugin(str(broken))
    with pytest.raises(AssertionError) as failure:
        check_term(get_term(f"{NAME}_broken"), 0)
    quoted = guide_blocks("output")["harness-failure"].strip()
    assert f"AssertionError: {failure.value}" == quoted.replace(f"{NAME}:", f"{NAME}_broken:", 1)


def test_closed_form_snippet_prints_the_examples_references():
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(guide_blocks("snippet")["reference"], "plugin-guide.md", "exec"), {})
    values = {k: float(v) for k, v in (line.split() for line in out.getvalue().splitlines())}
    assert values == pytest.approx(printed("reference"), rel=1e-9)
    import yaml
    scene = yaml.safe_load(guide_blocks("file")[SCENE])
    assert {p["name"]: p["reference"] for p in scene["probes"]} == pytest.approx(values, rel=1e-9)


def test_example_runs_through_the_cli_with_the_quoted_numbers(tmp_path, own_registry, capsys):
    root = write_guide_files(tmp_path)
    scene = root / SCENE
    assert cli.main(["check", str(scene)]) == 0
    assert f"{TERMS}, plugins: " in capsys.readouterr().out
    assert cli.main(["run", str(scene), "--out", str(tmp_path / "vd"), "--quiet"]) == 0
    plain = ROOT / "ddaframe" / "scenes" / "two_disc_collision.yaml"
    assert cli.main(["run", str(plain), "--out", str(tmp_path / "plain"), "--quiet"]) == 0
    vd, nc = probes(tmp_path / "vd"), probes(tmp_path / "plain")

    # the numbers the guide prints, to their 5 significant digits (the runs are
    # deterministic; only the rounding of the print separates them)
    for measured, quoted in ((vd, printed(NAME)), (nc, printed("normal_contact"))):
        assert set(measured) == set(quoted)
        for key, value in quoted.items():
            assert abs(measured[key] - value) <= digits(value), key
    assert vd["restitution"] < nc["restitution"] - 0.3      # the dashpot takes energy out

    # against the closed form (the probes' references, checked against the guide's
    # closed-form snippet above). Tolerances from the measured dt-convergence study in
    # the guide (`ddaframe study ... --dt 4e-4,...,2.5e-5`, shi, first order): at this
    # dt = 1e-4 the relative errors are 0.0077 (restitution), 1.4e-4 (duration) and
    # 0.015 (energy balance); the bounds are those errors with a margin of 1.3 to 1.5,
    # the scatter of the error about first order in that table (1e-4 -> 5e-5 gains 3.7).
    ref = printed("reference")
    tolerance = {"restitution": 0.01, "contact_duration": 2e-4, "energy_balance": 0.02}
    for key, rel in tolerance.items():
        assert vd[key] == pytest.approx(ref[key], rel=rel), key


def test_every_context_name_the_guide_names_exists(tmp_path, own_registry):
    """Every `ctx.…` the guide says a law may read resolves on the context of a running
    scene (the guide's example, in contact after 20 steps)."""
    from ddaframe import Model
    names = set(re.findall(r"`(ctx(?:\.[A-Za-z_]\w*)+)", GUIDE.read_text(encoding="utf-8")))
    assert {"ctx.contacts.geometry.dn0", "ctx.contacts.state.committed", "ctx.discs.radius",
            "ctx.dt", "ctx.time", "ctx.step"} <= names, names
    model = Model.from_yaml(write_guide_files(tmp_path) / SCENE).step(20)
    ctx = model.context(model.contact_stage.current)
    assert ctx.contacts.count == 1
    for name in sorted(names):
        obj = ctx
        for attribute in name.split(".")[1:]:
            assert hasattr(obj, attribute), f"docs/plugin-guide.md names {name}: no {attribute!r}"
            obj = getattr(obj, attribute)


def test_the_hertz_restitutions_the_guide_quotes():
    import importlib.util
    spec = importlib.util.spec_from_file_location("viscous_damping_closed_forms_for_guide",
                                                  ROOT / PLUGIN_DIR / "closed_forms.py")
    closed_forms = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(closed_forms)
    quoted = printed("hertz")
    assert set(quoted) == {"0.3", "0.5", "0.9"}
    for e, value in quoted.items():
        assert abs(closed_forms.hertz_restitution(float(e)) - value) <= digits(value), e


def _run(args, env, cwd):
    return subprocess.run([sys.executable, "-m", "ddaframe", *args], capture_output=True,
                          text=True, timeout=120, env=env, cwd=cwd)


def test_the_guides_entry_point_installs_the_law(tmp_path):
    # what `pip install` of the guide's pyproject.toml produces, without a build or a
    # network: the module and a dist-info with its metadata and entry points on a path
    # of the child process only (this process's registry is not touched)
    project = tomllib.loads(guide_blocks("file")[PYPROJECT])["project"]
    site = tmp_path / "site"
    module = tmp_path / "src" / MODULE
    write_guide_files(tmp_path / "src")
    (site / module.name).parent.mkdir(parents=True)
    (site / module.name).write_text(module.read_text())
    info = site / f"{project['name'].replace('-', '_')}-{project['version']}.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {project['name']}\n"
                                   f"Version: {project['version']}\n")
    group = project["entry-points"]["ddaframe.terms"]
    (info / "entry_points.txt").write_text(
        "[ddaframe.terms]\n" + "".join(f"{k} = {v}\n" for k, v in group.items()))
    assert group == {NAME: "ddaframe_viscous_damping:ViscousDamping"}

    import yaml
    scene = yaml.safe_load(guide_blocks("file")[SCENE])
    del scene["plugins"]
    scene["time"]["steps"] = 5
    (tmp_path / "installed.yaml").write_text(yaml.safe_dump(scene, sort_keys=False))
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), os.environ.get("PYTHONPATH", "")])}
    jobs = {"terms": ["terms"], "check": ["check", "installed.yaml"],
            "run": ["run", "installed.yaml", "--out", "out", "--quiet"]}
    with ThreadPoolExecutor(len(jobs)) as pool:
        done = {k: f.result() for k, f in {k: pool.submit(_run, a, env, tmp_path) for k, a in jobs.items()}.items()}
    for key, proc in done.items():
        assert proc.returncode == 0, (key, proc.stderr)
    origin = f"entry point {NAME} ({project['name']})"
    row = next(line for line in done["terms"].stdout.splitlines() if line.startswith(NAME + " "))
    assert row.split()[:3] == [NAME, "pair", "iteration"] and origin in row
    assert TERMS in done["check"].stdout
    assert "installed plugin terms: " in done["check"].stdout and f"{NAME} ({origin})" in done["check"].stdout
    assert NAME in json.loads((tmp_path / "out" / "summary.json").read_text())["terms"]


def test_every_command_in_the_guide_parses_and_names_existing_files():
    text = GUIDE.read_text(encoding="utf-8")
    commands = [line for block in re.findall(r"^```bash\n(.*?)^```$", text, re.M | re.S)
                for line in block.splitlines() if line.strip()]
    ddaframe = [shlex.split(c)[1:] for c in commands if c.startswith("ddaframe ")]
    assert {a[0] for a in ddaframe} >= {"terms", "check", "run", "study"}
    parser = cli.build_parser()
    for args in ddaframe:
        parsed = parser.parse_args(args)       # exits 2 (a SystemExit) on a bad command
        scene = getattr(parsed, "scene", None)
        assert scene is None or (ROOT / scene).is_file(), scene
    for c in commands:
        words = shlex.split(c)
        if words[:3] == ["python3", "-m", "pytest"]:
            assert all((ROOT / w).is_file() for w in words[3:] if not w.startswith("-")), c
        if words[:4] == ["python3", "-m", "pip", "install"]:
            assert (ROOT / words[-1]).is_dir(), c
        if words[:2] == ["python3", "-c"]:
            ast.parse(words[2])
        if words[0] == "python3" and words[1].endswith(".py") and "/" in words[1]:
            assert (ROOT / words[1]).is_file(), c      # (a bare name is a file the reader saves)
    assert "python3 -m pytest -q tests/terms/test_plugin_guide.py" in text
