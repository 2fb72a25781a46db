"""Fuzzed scenes: `ddaframe check` and `ddaframe run` either succeed (0), stop on a
numerical check (3), or refuse the input with one line (2) and write nothing; never a
traceback. Mutations of a valid scene: wrong types, missing and unknown keys, extreme and
non-finite numbers, huge lists, deep nesting. (`run` is given --steps 2, so that a
mutated step count or end time cannot make an example run for long; `check` sees it.)

Needs hypothesis, from the ``test`` extra.
"""
from __future__ import annotations

import copy
import io
import math
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ddaframe.cli import main

BASE = {
    "time": {"dt": 1.0e-3, "steps": 2},
    "gravity": [0.0, -9.8],
    "materials": {"m": {"density": 2.0, "young": 1.0e4, "poisson": 0.3, "viscosity": 0.1}},
    "discs": [
        {"row": {"start": [0.0, 0.0], "count": 3, "radius": 0.5, "material": "m", "group": "base"}},
        {"center": [1.0, 1.0], "radius": 0.5, "material": "m", "velocity": [0.0, -1.0]},
    ],
    "contact": {"normal": {"stiffness": 1.0e4}, "shear": {"law": "shear_contact", "friction": 0.5},
                "detection": {"policy": "open_close"}},
    "fixed_springs": [{"group": "base", "stiffness": 1.0e6}],
    "point_loads": [{"disc": 3, "force": [1.0, 0.0]}],
    "integrator": "shi",
    "solver": "auto",
    "output": {"every": 1},
    "health": {"step_cuts": 1},
    "probes": [{"name": "drop", "kind": "disc", "disc": 3, "field": "uy", "reduce": "final"}],
}

ODD_VALUES = st.one_of(
    st.none(), st.booleans(), st.text(max_size=5), st.just([]), st.just({}),
    st.integers(min_value=-10**12, max_value=10**12),
    st.sampled_from([0.0, -1.0, 1e-308, -1e-308, 1e308, -1e308, math.inf, -math.inf, math.nan, 0.5, 2.0]),
    st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=4),
    st.builds(lambda n: [0.0] * n, st.integers(0, 3000)),                 # huge lists
    st.builds(lambda d: _nest(d), st.integers(1, 60)),                      # deep nesting
)


def _nest(depth: int):
    out = 1.0
    for _ in range(depth):
        out = {"a": [out]}
    return out


def _paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _paths(v, prefix + (i,))


PATHS = [p for p in _paths(BASE) if p]


@st.composite
def mutated(draw):
    scene = copy.deepcopy(BASE)
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(PATHS))
        parent = scene
        try:
            for key in path[:-1]:
                parent = parent[key]
            action = draw(st.sampled_from(["replace", "replace", "delete", "unknown_key"]))
            if action == "replace":
                parent[path[-1]] = draw(ODD_VALUES)
            elif action == "delete":
                del parent[path[-1]]
            elif isinstance(parent, dict):
                parent[draw(st.text(min_size=1, max_size=8))] = draw(ODD_VALUES)
        except (KeyError, IndexError, TypeError):
            pass                                   # an earlier mutation removed the path
    return scene


def _cli(*args) -> tuple[int, str]:
    """Exit code and standard error of the CLI; fails on a floating-point or singular-matrix
    warning, which the CLI would print (source lines) before its one-line report."""
    import warnings

    from scipy.sparse.linalg import MatrixRankWarning
    err = io.StringIO()
    with redirect_stdout(io.StringIO()), redirect_stderr(err), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = main([str(a) for a in args])
    numerical = [w for w in caught if issubclass(w.category, (RuntimeWarning, MatrixRankWarning))]
    assert not numerical, [f"{w.filename}:{w.lineno}: {w.message}" for w in numerical]
    return code, err.getvalue()


TRIED = []


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_fuzzed_scenes_succeed_or_fail_with_one_line(scene):
    TRIED.append(1)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "scene.yaml"
        path.write_text(yaml.safe_dump(scene, allow_unicode=True))
        out = Path(tmp) / "out"
        for args in (("check", path), ("run", path, "--out", out, "--steps", "2", "--quiet")):
            code, err = _cli(*args)
            assert code in (0, 2, 3), (code, err)
            assert "Traceback" not in err
            if code == 2:
                assert err.count("\n") == 1 and err.startswith("ddaframe: error: "), err
                assert not out.exists(), "an invalid input must not write anything"
            if code != 0:
                break


@pytest.mark.parametrize("path, value", [(("discs", 1, "velocity"), [0.0, -1e300]),
                                         (("contact", "normal", "stiffness"), 1e300)])
def test_a_blow_up_is_reported_in_one_line_without_numpy_warnings(path, value):
    """Extreme finite input overflows inside the step (the kinetic energy, the cg products;
    an exactly singular matrix in SuperLU): the health checks stop the run (exit 3) with
    their one line, and no floating-point or singular-matrix warning is printed before it
    (``_cli`` fails on one). ddaframe's own warnings of the scene may come first (kn 1e300
    makes the friction law's slip blocks indefinite at any dt: one line)."""
    scene = copy.deepcopy(BASE)
    parent = scene
    for key in path[:-1]:
        parent = parent[key]
    parent[path[-1]] = value
    with tempfile.TemporaryDirectory() as tmp:
        file = Path(tmp) / "scene.yaml"
        file.write_text(yaml.safe_dump(scene))
        code, err = _cli("run", file, "--out", Path(tmp) / "out", "--steps", "2", "--quiet")
    lines = err.splitlines()
    warned = [line for line in lines if line.startswith("ddaframe: warning: scene.yaml: ")]
    assert len(warned) == (1 if path[0] == "contact" else 0), err
    assert code == 3 and len(lines) == len(warned) + 1, err
    assert lines[-1].startswith("ddaframe: numerical stop: "), err
