"""validation/stiff_rockfall.py: its run ladder, and ``--set`` changing every run's scene
(a bad assignment is a one-line error before anything runs)."""
from __future__ import annotations

from pathlib import Path

import pytest
from ddaframe_validation import stiff_rockfall

SCENE = str(Path(stiff_rockfall.__file__).resolve().parent / "scenes" / "rockfall_case1_rigid_stiff.yaml")


def test_the_ladder_is_parsed_into_fixed_and_controlled_runs():
    assert stiff_rockfall._pairs("shi:1e-4,generalized_alpha@1e-2,") == [
        ("shi", 1e-4, None), ("generalized_alpha", None, 1e-2)]


def test_extra_assignments_reach_every_run():
    # a run cut to 5 steps by the extra end time: the assignments come after the module's own
    r = stiff_rockfall.run(SCENE, "shi", 1e-4, extra=[("time.end", 5e-4)])
    assert r["steps"] == 5 and r["stopped"] is None


@pytest.mark.parametrize("assignment,says", [
    ("contact.newton.round_tolerance", ["--set 'contact.newton.round_tolerance'", "key.path=value"]),
    ("contact.newton.round_tolerance=2", ["round_tolerance", "2"]),
])
def test_a_bad_set_is_a_one_line_error(capsys, assignment, says):
    with pytest.raises(SystemExit) as exc:
        stiff_rockfall.main([SCENE, "--set", assignment, "--reference", "shi:1e-4"])
    assert exc.value.code == 2
    out = capsys.readouterr()
    assert out.out == "" and "Traceback" not in out.err
    err = out.err.strip().splitlines()[-1]
    assert all(s in err for s in says), err
