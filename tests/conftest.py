"""Shared scene builders and helpers of the test suite.

Where a test goes: the folder of the part of the code it tests.

| folder | tests |
|---|---|
| tests/terms/ | ddaframe/terms/ (every registered term through the harness, ddaframe/testing.py), the registry and plugin loading, the plugin guide |
| tests/plugins/ | the shipped plugins of plugins/ (one file each: harness, closed forms, wrong copies failing) |
| tests/contact/ | ddaframe/contact/: the contact stage, detection and the Verlet list |
| tests/scene/ | ddaframe/scene/: schema, building, one-line messages, overrides, the fuzz test of input |
| tests/step/ | the step at the top of ddaframe/: model.py, composition.py, system.py, assembly.py, solvers.py, integrators.py, kernels/, health.py, spectrum.py (closed forms, invariances, energy consistency, step cuts) |
| tests/run/ | running a scene and what it writes: cli.py, runner.py, output.py, series.py, checkpoint.py, probes.py, study.py, plots.py, packaging and import lightness |
| tests/sweep/ | ddaframe/sweep/ |
| tests/validation/ | validation/ (the package ddaframe_validation): the paper's cases, the benchmark, the stability campaign |
| tests/docs/ | pages of docs/ generated from the code, and the docs site |

A test file is named after the module it tests (test_<module>.py) or the property it
checks (test_invariance.py); file names are unique across folders. Helpers shared by
several folders live here; tests import them with ``from conftest import ...``.
"""
from __future__ import annotations

import copy
import json
import math
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import yaml

# The thread tests (tests/step/test_threads.py, test_kernels.py) compare 1 thread with the
# pool's; a pool of one thread (a one-core machine, or NUMBA_NUM_THREADS=1) would compare a
# run with itself. Numba reads the variable once, at its import, which comes after this
# file: the suite's pool has at least 2 threads on any machine (measured on one core,
# taskset -c 0: a pool of 2 runs, with the same bits). The tests that need one thread set
# it themselves (kernels.set_threads, or NUMBA_NUM_THREADS=1 in a child's environment).
if int(os.environ.get("NUMBA_NUM_THREADS") or 0) < 2:
    os.environ["NUMBA_NUM_THREADS"] = str(max(2, os.cpu_count() or 1))

REPO = Path(__file__).resolve().parent.parent
SCENES = REPO / "ddaframe" / "scenes"
PLUGIN_FILE = REPO / "plugins" / "cundall_strack" / "ddaframe_cundall_strack.py"


def installed_plugin_file() -> Path:
    """The file the cundall_strack entry point imports: PLUGIN_FILE itself after an
    editable install of plugins/cundall_strack, its copy in site-packages after a regular
    one (where PLUGIN_FILE, named in a scene, is a second file registering the same name)."""
    import importlib.util
    spec = importlib.util.find_spec("ddaframe_cundall_strack")
    assert spec is not None and spec.origin, \
        "the cundall_strack plugin is not installed (pip install -e plugins/cundall_strack)"
    return Path(spec.origin)

#: Every term the engine registers itself (the plugin adds cundall_strack).
BUILTIN_TERMS = ("elastic", "point_load", "body_force", "inertia", "viscosity", "fixed_spring",
                 "normal_contact", "shear_contact", "coulomb_friction")

#: A small valid scene as YAML text: two touching discs, normal contact only.
SMALL_SCENE_YAML = """\
time: {dt: 1.0e-4, steps: 5}
materials:
  rock: {density: 2.0, young: 1.0e+4, poisson: 0.3}
discs:
  - {center: [0.0, 0.0], radius: 0.5, material: rock, velocity: [1.0, 0.0]}
  - {center: [1.0, 0.0], radius: 0.5, material: rock}
contact:
  normal: {stiffness: 1.0e+4}
"""


def small_scene() -> dict:
    """SMALL_SCENE_YAML as a fresh dict (two touching discs, kn 1e4, dt 1e-4, 5 steps)."""
    return yaml.safe_load(SMALL_SCENE_YAML)


def write_scene(directory: Path, scene: dict | str, name: str = "scene.yaml") -> Path:
    """Write a scene (a dict, dumped as YAML, or YAML text as is) and return its path."""
    path = Path(directory) / name
    text = scene if isinstance(scene, str) else yaml.safe_dump(scene, sort_keys=False)
    path.write_text(text, encoding="utf-8")
    return path


def modules_after(code: str) -> set[str]:
    """The modules loaded in a fresh interpreter after running ``code``."""
    probe = f"{code}\nimport json, sys; print(json.dumps(sorted(sys.modules)))"
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return set(json.loads(proc.stdout.splitlines()[-1]))


def loaded(modules: set[str], package: str) -> bool:
    """Whether ``package`` or one of its submodules is in ``modules``."""
    return any(m == package or m.startswith(package + ".") for m in modules)


def pool_threads() -> int:
    """The size of numba's thread pool, for a test that compares thread counts: at least 2
    (set above, before numba's import), so that the comparison is of two counts."""
    from ddaframe.kernels import numba_kernels
    pool = numba_kernels.pool_size()
    assert pool >= 2, f"numba's pool has {pool} thread: numba was imported before tests/conftest.py"
    return pool


def run_cli(*args, cwd=None, timeout: float = 60) -> subprocess.CompletedProcess:
    """Run ``python -m ddaframe ARGS`` in a real child process."""
    return subprocess.run([sys.executable, "-m", "ddaframe", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, cwd=cwd)


def run_cli_many(jobs: dict, timeout: float = 120) -> dict:
    """``{key: args}`` -> ``{key: CompletedProcess}``: one real process per job, as many at a
    time as there are CPUs. A process costs ~0.7 s, nearly all of it importing numpy, scipy
    and pydantic, so running them side by side is what keeps the CLI tests fast."""
    workers = max(2, os.cpu_count() or 2)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {key: pool.submit(run_cli, *args, timeout=timeout) for key, args in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


# ------------------------------------------------------------------ invariance scene

#: Friction coefficient of the pile; its contacts both stick and slip within 200 steps.
PILE_FRICTION = 0.5


def pile_scene(*, length: float | None = None, shear_law: str = "shear_contact",
               policy: str = "open_close", integrator: str = "shi", steps: int = 200) -> dict:
    """A 7-disc pile under gravity exercising every rotation/strain coupling.

    * discs 0-2: bottom row (radii 0.5, 0.45, 0.55) with gaps between them; disc 1 is held
      by a centred spring, disc 0 by a spring attached off-centre (so it rotates), disc 2
      by an incremental spring;
    * discs 3-4: second row resting on the bottom row; disc 3 has an initial strain rate,
      disc 4 carries an off-centre point load;
    * disc 5: on top of 3 and 4, spinning (initial angular velocity), so its contacts slip;
    * disc 6: a small disc touching disc 2, moving towards it, with initial strain.
    All contacts touch exactly (gap 0 up to round-off) at the start.
    """
    r0, r1, r2 = 0.5, 0.45, 0.55
    x0, x1, x2 = 0.0, 1.2, 2.45          # gaps of 0.25 and 0.25 in the bottom row
    r3, r4, r5, r6 = 0.5, 0.48, 0.52, 0.3
    c3 = _resting_on((x0, 0.0), r0, (x1, 0.0), r1, r3)
    c4 = _resting_on((x1, 0.0), r1, (x2, 0.0), r2, r4)
    c5 = _resting_on(c3, r3, c4, r4, r5)
    c6 = (x2 + (r2 + r6) * math.cos(0.3), (r2 + r6) * math.sin(0.3))
    disc = lambda c, r, mat="rock", **kw: {"center": [float(c[0]), float(c[1])], "radius": r,
                                           "material": mat, **kw}
    scene = {
        "time": {"dt": 1.0e-4, "steps": steps},
        "gravity": [0.0, -9.8],
        "materials": {
            "rock": {"density": 2.0, "young": 1.0e4, "poisson": 0.3},
            "soft": {"density": 1.8, "young": 5.0e3, "poisson": 0.25},
        },
        "discs": [
            disc((x0, 0.0), r0),
            disc((x1, 0.0), r1, "soft"),
            disc((x2, 0.0), r2),
            disc(c3, r3, "soft", strain_rate=-0.8, velocity=[0.2, 0.0]),
            disc(c4, r4),
            disc(c5, r5, angular_velocity=6.0, velocity=[0.0, -0.3]),
            disc(c6, r6, "soft", strain=0.002, velocity=[-0.5, -0.2], angular_velocity=-2.0),
        ],
        "contact": {
            "normal": {"stiffness": 1.0e4},
            "shear": {"law": shear_law, "friction": PILE_FRICTION},
            "detection": {"policy": policy},
        },
        "fixed_springs": [
            {"disc": 1, "stiffness": 1.0e5},
            {"disc": 0, "stiffness": 5.0e4, "point": [x0 - 0.3, -0.2]},
            {"disc": 2, "stiffness": 5.0e4, "mode": "increment"},
        ],
        "point_loads": [
            {"disc": 4, "point": [float(c4[0]) + 0.3, float(c4[1]) + 0.2], "force": [3.0, -5.0]},
        ],
        "integrator": integrator,
    }
    if length is not None:
        scene["characteristic_length"] = length
    return scene


def _resting_on(a, ra, b, rb, r):
    """Centre of a disc of radius r touching discs (a, ra) and (b, rb), above them."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    da, db, dab = ra + r, rb + r, float(np.linalg.norm(b - a))
    along = (da * da - db * db + dab * dab) / (2 * dab)
    up = math.sqrt(da * da - along * along)
    e = (b - a) / dab
    return a + along * e + up * np.array([-e[1], e[0]])


def permute_scene(scene: dict, order) -> dict:
    """The scene with its explicit discs listed as ``[discs[k] for k in order]``.

    The disc indices of fixed springs and point loads are remapped, so disc ``order[i]`` of
    the original scene is disc ``i`` of the new one.
    """
    new = copy.deepcopy(scene)
    order = list(order)
    new_index = {old: i for i, old in enumerate(order)}
    new["discs"] = [copy.deepcopy(scene["discs"][k]) for k in order]
    for spring in new.get("fixed_springs", []):
        if "disc" in spring:
            spring["disc"] = new_index[spring["disc"]]
        if "discs" in spring:
            spring["discs"] = [new_index[k] for k in spring["discs"]]
    for load in new.get("point_loads", []):
        load["disc"] = new_index[load["disc"]]
    return new


TRAJECTORY_FIELDS = ("position", "rotation", "strain", "velocity", "angular_velocity")


def trajectory(model, steps: int) -> dict[str, np.ndarray]:
    """Run ``steps`` steps and stack every disc quantity after each step: (steps, n, ...).

    Also records, per step, the number of closed and of slipping contacts
    (``closed``, ``slipping``: (steps,) integers).
    """
    out = {k: [] for k in TRAJECTORY_FIELDS + ("closed", "slipping")}

    def record(m):
        for k in TRAJECTORY_FIELDS:
            out[k].append(np.array(getattr(m.state, k), dtype=float, copy=True))
        out["closed"].append(m.last_stats.closed)
        out["slipping"].append(m.last_stats.slipping)

    model.run(steps, callback=record)
    return {k: np.stack(v) for k, v in out.items()}
