"""``generalized_alpha`` (Bossak, rho_infinity) and ``conserving``: second order on a smooth
impact, and where the trapezoidal rule gains energy at a stiff contact that opens inside a
step, they do not.

Orders: the two-disc collision's restitution (closed form in the scene,
validation/closed_forms.py) at dt = 2e-4 ... 2.5e-5; the test asks >= 1.9 (the issue's
target) of the least-squares slope of log error against log dt.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from ddaframe_validation import stability

from conftest import SCENES
from ddaframe import Model
from ddaframe.errors import HealthStop


def collision(integrator, dt):
    m = Model.from_yaml(SCENES / "two_disc_collision.yaml", [("integrator", integrator), ("time.dt", dt),
                                                              ("time.steps", int(round(0.05 / dt)))])
    from ddaframe.probes import ProbeRecorder
    rec = ProbeRecorder(m)
    m.run(callback=rec)
    values = rec.values()
    return {p.name: (values[p.name], p.reference) for p in m.scene.probes}


@pytest.mark.parametrize("integrator", [{"name": "generalized_alpha", "rho_infinity": rho} for rho in (0.0, 0.5, 0.9)]
                         + ["conserving"])
def test_second_order_on_the_two_disc_collision(integrator):
    # the restitution (the rebound velocity against the closed form) at dt = 2e-4 ... 2.5e-5:
    # measured slopes 2.0 (rho 0), 2.03 (rho 0.5), 2.0 (conserving); the contact duration, which the probe
    # takes from the closing and opening crossings, scatters about its trend (slopes 1.5
    # to 1.9 over these dts for every scheme), so it is not the order measure here
    dts = [2e-4, 1e-4, 5e-5, 2.5e-5]
    errors = []
    for dt in dts:
        value, reference = collision(integrator, dt)["restitution"]
        errors.append(abs(value - reference) / abs(reference))
    slope = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert slope >= 1.9, (errors, slope)


@pytest.mark.parametrize("integrator", ["generalized_alpha", "conserving"])
@pytest.mark.parametrize("params, dt", [({"speed": 30.0, "stiffness_ratio": 1e4}, 1e-4),
                                        ({"speed": 10.0, "stiffness_ratio": 100.0}, 1e-3)])
def test_it_finishes_the_stiff_impacts_where_trapezoidal_gains_energy(params, dt, integrator):
    # two cases of the stability campaign (family impact) where trapezoidal stops at step 2
    # on energy growth: the contact force in a0 acts on after the contact opens
    with pytest.raises(HealthStop, match="energy grew"):
        stability.scenes.model(stability.scene("impact", "trapezoidal", dt, **params)).run()
    record = stability.run_case("impact", integrator, dt, diagnose=False, **params)
    assert record["finished"] and record["stable"], record["message"]
    # generalized_alpha dissipates (measured growths -0.17 and -0.37: never above the start);
    # conserving balances up to Newton's stopping gradient, 1e-8 of the energy (the bound
    # test_conserving.py derives; measured 4.1e-10 and 1.9e-10)
    assert record["max_energy_growth"] <= (0.0 if integrator == "generalized_alpha" else 1e-8)
    assert math.isfinite(record["max_penetration_ratio"])
