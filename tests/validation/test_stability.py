"""Samples of the stability campaign (validation/stability.py) and its generated page.

The whole campaign (529 runs, ~85 s on 2 cores) is not run here; these runs are taken
from it, one per behaviour the page reports, and must still behave so.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from ddaframe_validation.stability import run_case

ROOT = Path(__file__).resolve().parents[2]


def test_explicit_baseline_stops_above_its_limit_and_runs_below():
    above = run_case("map", "central_difference", 1e-4, stiffness_ratio=1e4)
    assert above["dt_over_crit"] > 1 and not above["finished"] and above["check"] == "energy_growth"
    below = run_case("map", "central_difference", 1e-6, stiffness_ratio=1e4)
    assert below["dt_over_crit"] < 1 and below["finished"] and below["stable"]


def test_paper_scheme_far_beyond_the_explicit_limit_on_the_stiffest_contact():
    r = run_case("map", "shi", 1e-2, stiffness_ratio=1e12)
    assert r["dt_over_crit"] > 1e6 and r["finished"] and r["stable"]
    assert r["max_energy_growth"] <= 1e-9          # never adds energy (tests/step/test_health.py)
    # an ill-conditioned but exact solve: round-off backward error, large relative residual
    assert r["max_backward_error"] < 1e-15 and r["max_residual"] > 1e-6


def test_trapezoidal_energy_stop_when_a_stiff_contact_opens_and_step_cuts_get_past_it():
    r = run_case("map", "trapezoidal", 1e-6, stiffness_ratio=1e8)
    assert not r["finished"] and r["check"] == "energy_growth"
    cut = run_case("map", "trapezoidal", 1e-6, stiffness_ratio=1e8, health={"step_cuts": 4})
    assert cut["finished"] and cut["stable"] and cut["cuts"] >= 1


def test_stability_page_is_generated_from_the_committed_json():
    from ddaframe_validation import stability_report
    data = json.loads((ROOT / "validation" / "stability.json").read_text())
    committed = (ROOT / "docs" / "stability.md").read_text()
    assert committed == stability_report.build_doc(data, "figures"), \
        ("run: python -m ddaframe_validation.stability --from-json validation/stability.json "
         "--doc docs/stability.md --figures docs/figures")
    for name in re.findall(r"\]\(figures/([^)]+)\)", committed):
        assert (ROOT / "docs" / "figures" / name).is_file(), name


@pytest.mark.parametrize("family,integrator,dt,params", [
    ("map", "shi", 1e-2, {"stiffness_ratio": 1e12}),
    ("map", "central_difference", 1e-4, {"stiffness_ratio": 1e4}),
])
def test_committed_records_match_the_code(family, integrator, dt, params):
    data = json.loads((ROOT / "validation" / "stability.json").read_text())
    runs = [r for r in data["runs"] if r["family"] == family and r["integrator"] == integrator
            and r["dt"] == dt and r["params"] == params and not r.get("remedy")]
    assert len(runs) == 1
    fresh = run_case(family, integrator, dt, **params)
    for key in ("finished", "check", "steps_done"):
        assert fresh[key] == runs[0][key], key
    assert fresh["max_energy_growth"] == pytest.approx(runs[0]["max_energy_growth"], rel=1e-6)
