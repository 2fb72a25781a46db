"""The time-to-solution benchmark (validation/bench/solution.py) and the out-of-balance
force it stops the quasi-static runs on (``Model.unbalanced_forces``). No timing
assertions (speed lives in the benchmark, docs/time-to-solution.md), and no LAMMPS: the
parts that do not need it."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from ddaframe import Model
from ddaframe_validation.bench import solution

ROOT = Path(__file__).resolve().parents[2]
G, R, RHO, KN = 9.81, 0.5, 2.0, 1.0e7
WEIGHT = RHO * math.pi * R * R * G


def column(dt: float, steps: int) -> dict:
    """Five rigid discs stacked on a floor wall, touching with no overlap (tests/step/
    test_quasi_static.py): at t = 0 every disc's whole weight is unbalanced."""
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G],
        "materials": {"rock": {"density": RHO, "young": 1e9, "poisson": 0.3, "rigid": True},
                      "steel": {"density": 1.0, "young": 1e9, "poisson": 0.3}},
        "discs": [{"center": [0.0, R + 2 * R * q], "radius": R, "material": "rock"} for q in range(5)],
        "walls": [{"name": "floor", "points": [[-2.0, 0.0], [2.0, 0.0]], "material": "steel"}],
        "contact": {"normal": {"stiffness": KN}},
        "integrator": {"name": "shi", "dynamics": 0.0}, "solver": "direct",
        "health": {"max_energy_growth": None},
    }


def test_unbalanced_forces_are_the_weight_at_the_start_and_vanish_at_rest():
    m = Model.from_dict(column(0.1, 10))
    f = m.unbalanced_forces()
    # nothing is closed yet: gravity alone, -W on each disc's y, nothing else
    np.testing.assert_allclose(f[:, 1], -WEIGHT, rtol=1e-15)
    np.testing.assert_allclose(f[:, [0, 2]], 0.0, atol=1e-15 * WEIGHT)
    # dt = 0.1 s relaxes the slowest mode by rho = 3.9e-4 per step (test_quasi_static.py):
    # after 4 steps the largest error is below 5 W * rho^3 = 3e-10 W, far below the 1e-6 used
    m.step(4)
    before = m.state_dict()
    f = m.unbalanced_forces()
    assert np.hypot(f[:, 0], f[:, 1]).max() < 1e-6 * WEIGHT
    after = m.state_dict()          # asking changes nothing
    np.testing.assert_array_equal(before["discs"]["position"], after["discs"]["position"])
    m.step(1)                       # and the run goes on from the same state
    np.testing.assert_allclose(m.contacts.penetration[m.contacts.pairs[:, 1] == -1],
                               5 * WEIGHT / KN, rtol=1e-9)


def test_unbalanced_forces_leave_out_the_prescribed_unknowns():
    """The rigid discs' strain and a prescribed disc's translation and rotation are held by
    the constraint: 0, so a criterion on every column converges (it read the contacts'
    pressure on the rigid discs' strain, about 100 kN, and the held disc's weight and load,
    and never fell). The free entries are unchanged: the settled column's 1e-6 W."""
    data = column(0.1, 10)
    data["prescribed_motion"] = [{"disc": 0, "velocity": [0.0, 0.0]}]    # the bottom disc held
    m = Model.from_dict(data)
    m.step(4)
    f = m.unbalanced_forces()
    assert np.all(f[:, 3] == 0.0) and np.all(f[0, :3] == 0.0)
    assert np.abs(f).max() < 1e-6 * WEIGHT
    # what the constraint holds: the rigid discs' contact pressure on their strain unknown
    start = m.state_dict()
    ctx = m.context(m.contact_stage.begin_step(m.context(None, m.dt)), m.dt)
    held = m._forces(ctx)
    m.load_state_dict(start)
    assert np.abs(held[:, 3]).max() > WEIGHT and abs(held[0, 1]) > WEIGHT


def test_unbalanced_force_of_a_half_relaxed_column_matches_the_step_motion():
    # Under dynamics 0 a step's inertia term is a spring c = 2 m / dt^2 to the start, so
    # at the end of a step the out-of-balance force on disc i is c d_i to first order in
    # the step (docs/walls.md); exactly so for this column, whose contacts stay closed and
    # whose motion is vertical (no geometric non-linearity), up to the solve's round-off
    # amplified by the cancellation of W and the contact force: measured 3e-9 to 1e-8
    # relative on the five discs, so 1e-7.
    dt = 0.003
    m = Model.from_dict(column(dt, 10))
    m.step(3)
    d = m._last_d
    c = 2 * RHO * math.pi * R * R / dt**2
    f = m.unbalanced_forces()
    assert np.abs(f[:, 1]).min() > 0.005 * WEIGHT         # not at rest yet (1 to 3 % of W)
    np.testing.assert_allclose(f[:, 1], c * d[:, 1], rtol=1e-7)


def test_time_to_solution_needs_the_finer_runs_within_the_error_too():
    runs = [{"dt": 4e-4, "tolerance": None, "value": 1.00, "wall_s": 1.0},   # lucky: finer ones miss
            {"dt": 2e-4, "tolerance": None, "value": 1.20, "wall_s": 2.0},
            {"dt": 1e-4, "tolerance": None, "value": 1.01, "wall_s": 4.0},
            {"dt": 1e-4, "tolerance": 1e-2, "value": 1.03, "wall_s": 3.0},
            {"dt": 1e-4, "tolerance": 1e-3, "value": 1.02, "wall_s": 5.0}]
    best = solution.time_to_solution(runs, 1.0, 0.05)
    assert best is runs[3]          # 4e-4 is within, but 2e-4 is not: 4e-4 does not count
    assert solution.time_to_solution(runs, 1.0, 0.001) is None
    runs[3]["value"] = None         # a stopped run breaks its ladder from there on
    assert solution.time_to_solution(runs, 1.0, 0.05) is runs[2]


def test_each_integrator_is_its_own_ladder():
    """A finer run of another integrator that misses the error does not disqualify a run."""
    runs = [{"integrator": "conserving", "dt": 3e-5, "tolerance": None, "value": 1.01, "wall_s": 9.0},
            {"integrator": "conserving", "dt": 1e-4, "tolerance": None, "value": 1.04, "wall_s": 5.0},
            {"integrator": "generalized_alpha", "dt": 1e-5, "tolerance": None, "value": 0.70, "wall_s": 6.0},
            {"integrator": "generalized_alpha", "dt": 1e-4, "tolerance": None, "value": 0.65, "wall_s": 1.0}]
    assert solution.time_to_solution(runs, 1.0, 0.05) is runs[1]
    assert solution.time_to_solution(runs, 1.0, 0.02) is runs[0]


def test_the_quasi_static_settle_reaches_the_tolerance():
    r = solution.settle_ddaframe(1.0e4, 1.0)
    assert r["settled"] and r["unbalanced"] <= solution.SETTLE_TOLERANCE and r["steps"] <= 5


def test_bad_cases_give_one_line_and_write_nothing(tmp_path, capsys):
    out = tmp_path / "s.json"
    assert solution.main(["--cases", "settle,nope", "--json", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--cases" in err[0] and "'nope'" in err[0] and "rockfall_stiff" in err[0]
    assert not out.exists()


def test_committed_page_matches_the_committed_measurements():
    data = json.loads((ROOT / "docs" / "solution.json").read_text())
    assert (ROOT / "docs" / "time-to-solution.md").read_text() == solution.page(data)


def test_importing_the_benchmark_leaves_the_environment_alone():
    """It once set the thread variables at import: numba, which reads them again at each
    compile, then refused to run once its pool had started with another count."""
    import subprocess
    import sys
    code = ("import os; before = dict(os.environ); import ddaframe_validation.bench.solution; "
            "print(dict(os.environ) == before)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().splitlines()[-1] == "True"


def test_explicit_limits_of_the_scene_and_of_lammps_model_of_it(tmp_path):
    # two touching discs, the first tied by a fixed spring Kf at its centre: LAMMPS freezes
    # it, so its model is one free rigid disc on the normal spring kn (and the stick spring
    # ks, which turns it: a contact point at r moves by u_t + r phi with I = m r^2 / 2, so
    # the tangential mode has omega^2 = ks (1 / m + r^2 / I) = 3 ks / m); the scene as
    # ddaframe runs it has the spring's and the discs' strain modes besides
    import yaml
    from ddaframe_validation.bench import lammps_scene
    kn, ks, kf = 1.0e6, 4.0e5, 1.0e8
    scene = {"time": {"dt": 1e-4, "steps": 1},
             "materials": {"sand": {"density": RHO, "young": 1e9, "poisson": 0.3}},
             "discs": [{"center": [0.0, 0.0], "radius": R, "material": "sand"},
                       {"center": [2 * R, 0.0], "radius": R, "material": "sand"}],
             "fixed_springs": [{"disc": 0, "stiffness": kf}],
             "contact": {"normal": {"stiffness": kn},
                         "shear": {"law": "cundall_strack", "stiffness": ks, "friction": 0.5}}}
    path = tmp_path / "two.yaml"
    path.write_text(yaml.safe_dump(scene))
    mass = RHO * math.pi * R * R
    lim = lammps_scene.explicit_limits(path)
    # exact up to the dense eigensolver's round-off (a few ulp of the largest eigenvalue)
    assert lim["frozen"] == pytest.approx(2.0 / math.sqrt(max(kn, 3.0 * ks) / mass), rel=1e-12)
    assert lim["frozen_normal"] == pytest.approx(2.0 / math.sqrt(kn / mass), rel=1e-12)
    assert lim["scene"] < lim["frozen"]       # the spring kf on disc 0 is far stiffer
