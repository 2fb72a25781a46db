"""The measured known limits of docs/index.md (validation/limits.py): they hold as the page
states them, so a change that removes one (or makes it worse) shows here."""
from __future__ import annotations

import math

from ddaframe_validation import limits


def test_the_paper_slip_blocks_launch_a_fast_slide_and_not_a_slow_one():
    """130 static overlaps slid per step: airborne nearly throughout (measured 497 of 500),
    at 0.68 m/s after 0.05 s; 0.13 overlaps: the Coulomb deceleration (mu/2) g within 2.5 %
    (measured 0.978: the contact's start-up transient)."""
    fast = limits.slide(1e7, 1e-4, 500)
    assert fast["airborne"] > 450 and abs(fast["speed"] - 0.679) < 0.01
    slow = limits.slide(1e4, 1e-4, 500)
    assert slow["airborne"] == 0 and abs(slow["deceleration_over_half_mu_g"] - 1.0) < 0.025


def test_a_lever_arm_turning_within_the_step_is_first_order():
    """Off-centre spring: orders 1.11, 1.13, 1.24 (below 1.5); centre spring: 2.00 to 2.07
    (at least 1.9)."""
    dts = (2e-3, 1e-3, 5e-4)
    off, centre = limits.spin_errors(True, dts), limits.spin_errors(False, dts)
    assert all(math.log2(off[k] / off[k + 1]) < 1.5 for k in range(2))
    assert all(math.log2(centre[k] / centre[k + 1]) >= 1.9 for k in range(2))
