"""The bundled example ddaframe/scenes/slope_rockfall.yaml (a rock down a slope profile onto a
sand cushion): it passes ``ddaframe check``, and a shortened run completes with the rock
rolling on the slope wall, in real ``python -m ddaframe`` processes."""
from __future__ import annotations

import csv
import json
import math

from conftest import REPO, SCENES, run_cli_many

SCENE = SCENES / "slope_rockfall.yaml"
STEPS, DT = 300, 1e-3
SLOPE = math.atan2(14.0 - 8.4, 8.0)                # the upper segment, 35 deg
ROCK_MASS = 2.6 * math.pi * 0.5**2


def test_slope_example_checks_and_a_short_run_rolls_the_rock_on_the_slope(tmp_path):
    out = tmp_path / "out"
    procs = run_cli_many({
        "check": ("check", SCENE),
        "run": ("run", SCENE, "--out", out, "--quiet", "--set", f"time.steps={STEPS}"),
    })
    check, run = procs["check"], procs["run"]
    assert check.returncode == 0, check.stderr
    assert check.stdout.startswith("ok: ") and "walls: 1 (6 segments)" in check.stdout, check.stdout
    assert "252 discs" in check.stdout and "rigid discs: 252 of 252" in check.stdout
    assert run.returncode == 0, run.stderr

    summary = json.loads((out / "summary.json").read_text())
    assert summary["steps"] == STEPS and summary["stopped"] is None
    assert set(summary["probes"]) == {"runout_x", "final_y", "max_speed", "time_of_max_speed"}

    # the rock (disc 0) rolls on segment 0 of the wall "slope"
    with open(out / "contacts.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["i"] == "0" and r["j"] == "-1"]
    assert [(r["wall"], r["segment"], r["state"]) for r in rows] == [("slope", "0", "stick")]
    # Rolling on an incline: N = m g cos(theta) at rest normal to the slope; the contact
    # starts at zero penetration, and its transient (w dt = 0.7 for the rock on 1e6 kN/m)
    # decays by Shi's damping to 1.3e-10 of N at step 200, 1.0e-11 at step 300 (measured):
    # tolerance 1e-8.
    normal = float(rows[0]["normal_force [kN]"])
    weight_normal = ROCK_MASS * 9.81 * math.cos(SLOPE)
    assert math.isclose(normal, weight_normal, rel_tol=1e-8), (normal, weight_normal)
    # Speed (2/3) g sin(theta) t (rolling without slip), plus one step's offset: in the
    # first step the contact has no normal force at its start, so coulomb_friction puts
    # no friction load on it and the rock slides freely, gaining at most (1/3) g sin dt
    # = 1.9e-3 m/s over the rolling rock (measured: a constant offset of 1.27e-3 m/s).
    with open(out / "final_state.csv", newline="") as f:
        rock = next(csv.DictReader(f))
    speed = math.hypot(float(rock["vx [m/s]"]), float(rock["vy [m/s]"]))
    rolling = 2 / 3 * 9.81 * math.sin(SLOPE) * STEPS * DT
    assert 0.0 <= speed - rolling <= 9.81 * math.sin(SLOPE) * DT / 3, (speed, rolling)


def test_slope_example_gives_the_documented_speed_peak(tmp_path):
    """The bounce on the bench (before the rock reaches the sand) is the example's
    reproducible figure: docs/walls.md and the scene's comments give max_speed 12.98 m/s
    at 2.82 s, to the digits printed (the cg and direct solves agree on both to 1e-11,
    measured; the rest in the cushion is path-dependent and not checked). 3,000 steps
    reach past the peak."""
    out = tmp_path / "out"
    run = run_cli_many({"run": ("run", SCENE, "--out", out, "--quiet", "--set", "time.steps=3000")})["run"]
    assert run.returncode == 0, run.stderr
    probes = json.loads((out / "summary.json").read_text())["probes"]
    assert round(probes["max_speed"], 2) == 12.98 and round(probes["time_of_max_speed"], 2) == 2.82, probes
    text = (REPO / "docs" / "walls.md").read_text()
    assert "`max_speed` 12.98 m/s, `time_of_max_speed` 2.82 s" in text
