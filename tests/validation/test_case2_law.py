"""validation/case2_law.py: in rockfall Case 2 the paper's shear law makes the scene depend on
ks dt, so halving ks moves the settlement as halving dt does (docs/accuracy.md, "What dt
changes in Case 2")."""
from __future__ import annotations

import json

import pytest

from ddaframe_validation import accuracy, case2_law


def test_halving_ks_moves_the_settlement_as_halving_dt_does():
    # Measured (docs/case2_law.json): at ks dt = 0.5 the dt-halved run moves 0.81 % from the
    # paper's dt and the ks-halved one lands 0.016 % from it, 0.02 of the move. A law with
    # memory would barely move (with cundall_strack the settlement changes by about 0.1 %
    # between these dt); a pair that parts, as at ks dt = 0.1, differs by half the move.
    base = case2_law.settlement(case2_law.DT, case2_law.KS)["uy"]
    by_dt = case2_law.settlement(case2_law.DT / 2, case2_law.KS)["uy"]
    by_ks = case2_law.settlement(case2_law.DT, case2_law.KS / 2)["uy"]
    move = abs(by_dt - base)
    assert move > 5e-3 * abs(base)
    assert abs(by_ks - by_dt) < 0.1 * move


def test_the_section_reads_the_committed_runs():
    data = json.loads(accuracy.CASE2_LAW_JSON.read_text())
    text = case2_law.section(data)
    assert text.startswith("## What dt changes in Case 2")
    for p in data["pairs"]:
        assert f"| {p['ks_dt']:g} | {p['by_dt']['dt']:g}, {p['by_dt']['uy']:.6g} m |" in text
    assert case2_law.section(None) == ""


def test_the_history_case_in_the_committed_json_comes_from_this_code():
    # one cheap run of the study (25 steps) again: the engine is deterministic
    from ddaframe.study import Study
    data = json.loads((accuracy.ROOT / "docs" / "accuracy.json").read_text())["rockfall_case2_history"]
    run = next(r for r in data["runs"] if (r["integrator"], r["solver"], r["dt"]) == ("generalized_alpha", "cg", 1e-3))
    fresh = Study(accuracy.ROOT / data["scene"], end=data["end"]).run(1e-3, "generalized_alpha", "cg")
    for name, value in run["values"].items():
        assert fresh.values[name] == pytest.approx(value, rel=1e-9, abs=1e-15), name


def test_one_case_run_again_keeps_the_other_cases_of_the_file(tmp_path, monkeypatch):
    class Result:
        def __init__(self, name):
            self.name = name

        def to_dict(self):
            return {"scene": f"/somewhere/{self.name}.yaml", "runs": [], "new": True}

    def fake_study(scene, *args, **kwargs):
        return Result(scene.stem)

    monkeypatch.setattr(accuracy, "run_study", fake_study)
    path = tmp_path / "accuracy.json"
    path.write_text(json.dumps({"wave_1d": {"old": 1}, "two_disc_collision": {"old": 2}}))
    out = accuracy.run_all(["sliding_disc"], path, None, progress=lambda m: None, merge=True)
    assert list(out) == ["two_disc_collision", "sliding_disc", "wave_1d"]      # STUDIES' order
    assert out["wave_1d"] == {"old": 1} and out["sliding_disc"]["new"]
    assert json.loads(path.read_text()) == out
    alone = accuracy.run_all(["sliding_disc"], path, None, progress=lambda m: None)
    assert list(alone) == ["sliding_disc"]                                     # without merge: the file is replaced
