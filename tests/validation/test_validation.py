"""Fast subset of the validation (docs/validation.md): the 1D wave basic case, rockfall
Case 2 cut to 10 ms, and the trend claims of the sweeps (paper sections 3.2-3.4).

Regression tolerances come from the dt-convergence study in
validation/convergence.json (python -m ddaframe_validation.convergence): tol =
|q(dt) - q(dt/2)|, what halving the paper's step changes; a change of q(dt) smaller
than that is within the method's own discretisation error, a larger one is not.
"""

import numpy as np
import pytest

from ddaframe_validation import convergence, records, rockfall, scenes, suite, sweeps, wave

STUDY = convergence.load()


def check_against_study(case: str, measured: dict):
    """Each measured quantity within |q(dt) - q(dt/2)| of the study's q(dt); only for a
    quantity the study saw converge (order above ``MIN_TESTED_ORDER``: the difference is
    then of the order of q(dt)'s own error)."""
    for q, value in measured.items():
        row = STUDY["cases"][case][q]
        assert row["order"] > convergence.MIN_TESTED_ORDER, (f"{case} {q}: the study measured order {row['order']:.2f}, so "
                                    f"|q(dt) - q(dt/2)| is no discretisation error to test against")
        assert abs(value - row["dt"]) <= row["tol"], (q, value, row)


def test_wave_1d_basic_case_reproduces_within_discretisation_error():
    r = wave.run(wave.basic_scene())
    check_against_study("wave_1d", {"c_v": r.c_v, "c_e": r.c_e, "peak_velocity_mean": r.peak_velocity_mean,
                                    "peak_strain_mean": r.peak_strain_mean})
    # the closed forms of the paper's eq. 34 (the paper prints them rounded to 4 digits)
    assert r.c0 == pytest.approx(67.41, abs=0.01)
    assert r.c1 == pytest.approx(76.09, abs=0.02)
    # for the basic case the peak (a group velocity of the dispersive chain) travels below
    # the long-wave speed; at kp = 4e4 it does not (docs/validation.md, section 2)
    assert r.c_v < r.c_chain


def test_rockfall_case2_first_10ms_reproduces_within_discretisation_error():
    r = rockfall.run(convergence.rockfall_reduced_scene(), 2)
    assert r.steps == convergence.REDUCED_STEPS
    # (not the top disc's peak strain: it does not converge at these steps, order -0.11 in
    # the study, -0.0547, -0.0553, -0.0559 at dt, dt/2, dt/4, so its |q(dt) - q(dt/2)| of
    # 1.1 % bounds nothing; docs/validation.md reports it)
    check_against_study("rockfall_case2_10ms", {"settlement_10ms": r.settlement,
                                                "rock_force_peak": float(r.rock_force.max())})


def test_wave_speed_and_strain_grow_with_the_contact_spring():
    # paper section 3.2, Fig. 5: both grow with kp (chain theory: c ~ sqrt(k_eff))
    res = sweeps.run("spring", values=[5e3, 1e4, 2e4])
    assert np.all(np.diff(res.series("c_v")) > 0)
    assert np.all(np.diff(res.series("c_e")) > 0)
    assert np.all(np.diff(-res.series("peak_strain_mean")) > 0)


def test_peaks_are_linear_in_the_impact_velocity_and_speed_is_not():
    # paper section 3.3, Fig. 6. Without friction or gravity the step equations are
    # homogeneous of degree one in the initial velocity; the only departure is the contact
    # geometry updated with the strain (radius r(1 + eps)), of relative order max |eps|.
    res = sweeps.run("velocity", values=[1.0, 10.0])
    bound = float(np.max(np.abs(res.series("peak_strain_mean"))))
    v0 = np.array(res.values)
    for q in ("peak_velocity_mean", "peak_strain_mean"):
        ratio = res.series(q) / v0
        assert abs(ratio[1] - ratio[0]) <= bound * abs(ratio[0]), q
    c = res.series("c_v")
    assert abs(c[1] - c[0]) <= bound * c[0]


def test_wave_speed_does_not_depend_on_the_disc_scale():
    # paper section 3.4, Fig. 7. With kp fixed the chain is scale-free: d sqrt(k_eff / m)
    # does not depend on d. Halving d doubles every frequency, so at a fixed dt it acts
    # like doubling dt: the allowed difference between d = 0.5 and d = 1 is the
    # first-order discretisation error of c_v at 2 dt, 2 x (c(dt) - c_extrapolated),
    # c_extrapolated = 2 c(dt/2) - c(dt) from the convergence study.
    row = STUDY["cases"]["wave_1d"]["c_v"]
    err_2dt = 2 * abs(row["dt"] - (2 * row["dt/2"] - row["dt"]))
    res = sweeps.run("diameter", values=[0.5, 1.0])
    c = res.series("c_v")
    assert abs(c[0] - c[1]) <= err_2dt
    s = res.series("peak_strain_mean")
    srow = STUDY["cases"]["wave_1d"]["peak_strain_mean"]
    assert abs(s[0] - s[1]) <= 2 * abs(srow["dt"] - (2 * srow["dt/2"] - srow["dt"]))


def test_records_carry_the_issue_keys_and_relative_error():
    r = records.Record(case="c", quantity="q", value=1.1, reference=1.0, source="s", wall_s=1.0, steps=3)
    d = r.to_dict()
    assert list(d)[:8] == list(records.KEYS)
    assert d["rel_error"] == pytest.approx(0.1)
    assert records.Record(case="c", quantity="q", value=1.0).rel_error is None
    assert records.Record(case="c", quantity="q", value=-0.07, reference=-0.1).rel_error == pytest.approx(0.3)


def test_scene_changes_are_deep_and_dotted():
    base = wave.basic_scene()
    out = scenes.changed(base, {"contact.normal.stiffness": 2e4, "discs.0.velocity": [1.0, 0.0]})
    assert out["contact"]["normal"]["stiffness"] == 2e4 and out["discs"][0]["velocity"] == [1.0, 0.0]
    assert base["contact"]["normal"]["stiffness"] == 1e4 and base["discs"][0]["velocity"] == [3.0, 0.0]


def test_half_width_interpolates_the_half_maximum():
    x = np.array([0.0, 0.1, -0.1, 0.2, -0.2])
    peak = np.array([-1.0, -0.8, -0.8, -0.2, -0.2])
    # half of 1.0 is crossed between |x| = 0.1 (0.8) and 0.2 (0.2): 0.1 + 0.3 / 0.6 * 0.1
    assert rockfall.half_width(x, peak) == pytest.approx(0.15)


def test_lining_variant_keeps_the_fixed_sand_discs():
    base = rockfall.case_scene(1)
    out = suite._lining_20(base)
    m0, m1 = scenes.model(base), scenes.model(out)
    ends0 = base["fixed_springs"][1]["discs"]
    ends1 = out["fixed_springs"][1]["discs"]
    np.testing.assert_allclose(m0.state.position[ends0], m1.state.position[ends1])
    assert np.count_nonzero(m1.state.group == "lining") == 20


def test_lining_variant_moves_the_probes_with_their_discs():
    """Case 2 carries a probe on the disc under the rock; the 20-disc lining shifts the
    indices by -20, so the probe must follow (a full `ddaframe validate` runs this variant)."""
    base = rockfall.case_scene(2)
    out = suite._lining_20(base)
    assert base["probes"], "case 2 must have a probe for this test to check anything"
    m0, m1 = scenes.model(base), scenes.model(out)
    for p0, p1 in zip(base["probes"], out["probes"]):
        np.testing.assert_allclose(m0.state.position[p0["disc"]], m1.state.position[p1["disc"]])
