"""validation/case2_law.py: in rockfall Case 2 the paper's shear law makes the scene depend on
ks dt, so halving ks moves the settlement as halving dt does (docs/accuracy.md, "What dt
changes in Case 2")."""
from __future__ import annotations

import json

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
