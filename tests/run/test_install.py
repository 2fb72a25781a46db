"""A regular (non-editable) install, used from the top of the repository.

What it protects: after ``pip install .`` (no ``-e``), ``python -m ddaframe ...`` and
``python -m pytest`` run from the repository root, where the source folder ``ddaframe/``
comes first on ``sys.path`` and shadows the installed copy. That only works if the
source folder is the whole package: the validation code (the folder ``validation/``) is
therefore installed as its own top-level package ``ddaframe_validation``
(pyproject.toml), and nothing imports it as a subpackage of ddaframe. With the former
mapping ``"ddaframe.validation" = "validation"`` the source ``ddaframe/`` has no
``validation/``, and ``ddaframe terms`` and the collection of four test files failed
with ``ModuleNotFoundError: No module named 'ddaframe.validation'``.

How: the project is installed with ``pip install --no-deps --no-build-isolation
--no-index --target TMP`` from a copy of the working tree (so that the build writes
nothing into the repository), and each child runs with cwd = the repository root and
``PYTHONPATH=TMP``. If this interpreter also has an editable install (``pip install -e``,
the README's test command), its import finders map the packages back to the source tree
and would hide the failure; the children drop those finders before running the module,
so they see what a regular install sees. Needs pip and setuptools (the build backend; setuptools
is in the ``test`` extra). About 10 s: one build, then the children side by side.
"""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]

#: ``python -c LAUNCH MODULE ARGS`` = ``python -m MODULE ARGS`` (sys.path[0] is the current
#: directory in both) without the finders of an editable install of ddaframe (those of
#: other projects, e.g. the plugin's, stay); it then writes where
#: ddaframe and ddaframe_validation were imported from (None: not imported) as JSON to the
#: file $DDAFRAME_TEST_WHERE.
LAUNCH = r"""
import json, os, runpy, sys

def editable_ddaframe(finder):   # a finder of `pip install -e` mapping ddaframe* to sources
    module = sys.modules.get(getattr(finder, "__module__", None) or "")
    return (module is not None and module.__name__.startswith("__editable__")
            and any(name.split(".")[0] in ("ddaframe", "ddaframe_validation")
                    for name in getattr(module, "MAPPING", {})))

sys.meta_path[:] = [f for f in sys.meta_path if not editable_ddaframe(f)]
sys.path_hooks[:] = [h for h in sys.path_hooks if not editable_ddaframe(h)]
sys.path_importer_cache.clear()
module, sys.argv = sys.argv[1], sys.argv[1:]
code = 0
try:
    runpy.run_module(module, run_name="__main__", alter_sys=True)
except SystemExit as exc:
    code = exc.code
finally:
    with open(os.environ["DDAFRAME_TEST_WHERE"], "w") as f:
        json.dump({name: getattr(sys.modules.get(name), "__file__", None)
                   for name in ("ddaframe", "ddaframe_validation")}, f)
sys.exit(code)
"""

#: Not copied for the build: version control, caches and earlier build outputs.
NOT_COPIED = (".git", ".pytest_cache", ".hypothesis", ".benchmarks", "__pycache__", "*.pyc",
              "*.egg-info", "build", "dist", "site", "out")


@pytest.fixture(scope="module")
def target(tmp_path_factory) -> Path:
    """A regular install of this working tree (ddaframe and ddaframe_validation) in a
    fresh directory, without dependencies (they come from this interpreter)."""
    src = tmp_path_factory.mktemp("src") / "ddaframe-src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(*NOT_COPIED))
    target = tmp_path_factory.mktemp("target")
    proc = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-build-isolation", "--no-index", "--disable-pip-version-check",
                           "--target", str(target), str(src)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return target


def _from_root(target: Path, where: Path, module: str,
               *args: str) -> tuple[subprocess.CompletedProcess, dict]:
    """``python -m MODULE ARGS`` with cwd = the repository root and PYTHONPATH = target."""
    env = {**os.environ, "PYTHONPATH": str(target), "DDAFRAME_TEST_WHERE": str(where)}
    env.pop("PYTHONSAFEPATH", None)          # the current directory must come first
    proc = subprocess.run([sys.executable, "-c", LAUNCH, module, *args], cwd=REPO, env=env,
                          capture_output=True, text=True, timeout=240)
    return proc, json.loads(where.read_text()) if where.is_file() else {}


@pytest.fixture(scope="module")
def runs(target, tmp_path_factory) -> dict:
    """name -> (CompletedProcess, {module: file it was imported from}), run side by side."""
    jobs = {
        "terms": ("ddaframe", "terms"),
        "validate --help": ("ddaframe", "validate", "--help"),
        "bench --help": ("ddaframe", "bench", "--help"),
        "pytest --collect-only": ("pytest", "--collect-only", "-q", "-p", "no:cacheprovider",
                                  "tests"),
    }
    where = tmp_path_factory.mktemp("where")
    with ThreadPoolExecutor(max_workers=len(jobs)) as pool:
        futures = {name: pool.submit(_from_root, target, where / f"{i}.json", *job)
                   for i, (name, job) in enumerate(jobs.items())}
        return {name: f.result() for name, f in futures.items()}


def _inside(path, folder: Path) -> bool:
    return path is not None and Path(path).resolve().is_relative_to(folder.resolve())


def test_the_install_holds_the_validation_package_and_its_data(target):
    pkg = target / "ddaframe_validation"
    for name in ("__init__.py", "suite.py", "convergence.json", "bench/run.py",
                 "scenes/rockfall_case2.yaml", "sweep_files/spring_stiffness.yaml"):
        assert (pkg / name).is_file(), name
    assert not (target / "ddaframe" / "validation").exists()


@pytest.mark.parametrize("name", ["terms", "validate --help", "bench --help"])
def test_cli_runs_from_the_repository_root(runs, target, name):
    proc, where = runs[name]
    assert proc.returncode == 0, proc.stderr
    # the source folder does shadow the installed copy: that is the case under test
    assert _inside(where["ddaframe"], REPO / "ddaframe"), where
    if name == "terms":
        assert "normal_contact" in proc.stdout
        assert where["ddaframe_validation"] is None, "ddaframe terms needs no validation code"
    else:
        assert _inside(where["ddaframe_validation"], target), where
        assert not _inside(where["ddaframe_validation"], REPO), where
    if name == "validate --help":
        assert "rockfall_case4" in proc.stdout       # the --case names, listed by the help


def test_pytest_collects_every_test_file_from_the_repository_root(runs, target):
    proc, where = runs["pytest --collect-only"]
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "error" not in out.lower().splitlines()[-1], out[-3000:]
    assert "tests/validation/test_validation.py" in proc.stdout and "tests/run/test_install.py" in proc.stdout
    assert _inside(where["ddaframe_validation"], target), where
