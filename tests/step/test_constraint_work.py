"""The work the constraints do (prescribed motions and moving walls) closes the energy
ledger: total = kinetic + stored + gravity - work stays at its start value where the scheme
conserves energy.

The constraints' work is the kinetic energy they give the prescribed unknowns (exact in
every scheme) plus their non-inertial reactions times the prescribed increments, taken as
the scheme takes its loads: the mean of the step's start and end reactions, but under `shi`, whose end
load is exact (docs/formulation.md §4.2).
Under the trapezoidal rule (`trapezoidal`, `conserving`) with linear springs the ledger is
then exact: what is left is round-off, bounded by steps x 8 eps x the energies' scale (each
step adds a few rounded terms of that size). Before, the inertia's reaction with the
prescribed unknowns' a0 = 0 gave twice the kinetic energy they gained under the
trapezoidal rule and none under central differences (no inertia in its system), and a
moving wall's work used its end-of-step reaction only (first order).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from ddaframe import Model

EPS = np.finfo(float).eps
ALL = ("shi", "trapezoidal", "conserving", "generalized_alpha", "central_difference")


def _drift(scene: dict) -> tuple[float, float, Model]:
    """(largest |total - total0| over the run, the energies' scale, the model)."""
    m = Model.from_dict(scene)
    e0 = m.energy()["total"]
    worst, scale = [0.0], [0.0]

    def watch(model):
        e = model.energy()
        worst[0] = max(worst[0], abs(e["total"] - e0))
        scale[0] = max(scale[0], *(abs(e[k]) for k in ("kinetic", "contact", "gravity", "work")))

    m.run(callback=watch)
    return worst[0], scale[0], m


def accelerating_disc(integrator: str, dt: float) -> dict:
    """A free disc whose motion ramps its velocity from 0 to 1 m/s in 1 s."""
    return {"time": {"dt": dt, "end": 1.0},
            "materials": {"a": {"density": 2.0, "young": 1.0e5, "poisson": 0.3}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "a"}],
            "prescribed_motion": [{"disc": 0, "velocity": [{"ramp": {"end_time": 1.0, "end_value": 1.0}}, 0.0]}],
            "integrator": integrator, "health": {"max_energy_growth": None}}


@pytest.mark.parametrize("integrator", ALL)
def test_a_prescribed_acceleration_does_the_work_of_the_kinetic_energy_it_gives(integrator):
    drift, _, m = _drift(accelerating_disc(integrator, 1e-2))
    kinetic = 0.5 * 2.0 * math.pi * 0.25 * 1.0 ** 2
    assert m.energy()["kinetic"] == pytest.approx(kinetic, rel=1e-12)
    assert m.energy()["work"] == pytest.approx(kinetic, rel=1e-12)       # was 2x, or 0
    assert drift <= 100 * 8 * EPS * kinetic


def piston(integrator: str, dt: float) -> dict:
    """A prescribed disc, accelerated from rest to 1 m/s in 0.1 s, pushing a free disc it
    touches through a linear contact spring that stays closed."""
    return {"time": {"dt": dt, "end": 0.1},
            "materials": {"a": {"density": 2.0, "young": 1.0e5, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "a", "group": "piston"},
                      {"center": [1.0, 0.0], "radius": 0.5, "material": "a"}],
            "prescribed_motion": [{"group": "piston",
                                   "velocity": [{"ramp": {"end_time": 0.1, "end_value": 1.0}}, 0.0]}],
            "contact": {"normal": {"stiffness": 1.0e5}},
            "integrator": integrator, "health": {"max_energy_growth": None}}


@pytest.mark.parametrize("integrator", ["trapezoidal", "conserving"])
def test_a_prescribed_disc_pushing_another_keeps_the_trapezoidal_ledger_exact(integrator):
    """Measured: 7e-15 and 2e-14 of energies of 1.6 (before: 0.78, the piston's kinetic
    energy counted twice)."""
    drift, scale, m = _drift(piston(integrator, 1e-3))
    assert m.contacts.normal_force[0] > 0 and m.energy()["kinetic"] > 1.5     # pushed all the way
    assert drift <= 100 * 8 * EPS * scale


@pytest.mark.parametrize("rho_infinity", [0.0, 0.5])
def test_a_prescribed_disc_pushing_another_keeps_the_bossak_ledger_second_order(rho_infinity):
    """Under generalized_alpha the ledger is not exact (the scheme damps the contact's
    mode), but its error is of the scheme's order, 2, once the constraint's work is the
    step's mean reaction times D_p, as its loads' work is (the end reaction alone is first
    order). Measured at dt 1e-3, 5e-4, 2.5e-4: rho 0: 2.0e-3, 5.4e-4, 1.3e-4 (orders 1.88,
    2.03); rho 0.5: 7.0e-4, 1.7e-4, 4.2e-5 (2.02, 2.03); before: orders 0.78 to 0.99 from
    6.3e-3. The finer pair is asserted."""
    integrator = {"name": "generalized_alpha", "rho_infinity": rho_infinity}
    errors = [_drift(piston(integrator, dt))[0] for dt in (1e-3, 5e-4, 2.5e-4)]
    assert math.log2(errors[1] / errors[2]) >= 1.9, errors


def shaken_floor(integrator: str, dt: float) -> dict:
    """A rigid disc resting on a frictionless floor that moves as y = A (1 - cos w t),
    A = 0.01 m at 2 Hz (A w^2 = 1.6 < g: it stays in contact), for one period."""
    return {"time": {"dt": dt, "end": 0.5}, "gravity": [0.0, -9.81],
            "materials": {"a": {"density": 2.0, "young": 1.0e5, "poisson": 0.3, "rigid": True},
                          "steel": {"density": 1.0, "young": 1.0e9, "poisson": 0.3}},
            "discs": [{"center": [0.0, 0.5 - 2.0 * math.pi * 0.25 * 9.81 / 1.0e6], "radius": 0.5,
                       "material": "a"}],
            "walls": [{"name": "floor", "points": [[-5.0, 0.0], [5.0, 0.0]], "material": "steel",
                       "motion": {"displacement": [0.0, {"sine": {"amplitude": 0.01, "frequency": 2.0,
                                                                   "phase": -math.pi / 2, "offset": 0.01}}]}}],
            "contact": {"normal": {"stiffness": 1.0e6}},
            "integrator": integrator, "health": {"max_energy_growth": None}}


@pytest.mark.parametrize("integrator", ["trapezoidal", "conserving"])
def test_a_moving_walls_work_keeps_the_trapezoidal_ledger_exact(integrator):
    """Measured: 6e-14 at dt 2e-4 (2,500 steps; before: 1.2e-4, first order in dt)."""
    drift, scale, m = _drift(shaken_floor(integrator, 2e-4))
    assert m.contacts.normal_force.size == 1 and m.contacts.normal_force[0] > 0   # still on the floor
    assert scale > 0.1 and drift <= 2500 * 8 * EPS * scale


def test_a_moving_walls_work_under_central_differences_is_second_order():
    """Central differences are second order, and so is their energy error once the wall's
    work is the scheme's own. Measured: 3.1e-7, 7.8e-8, 2.0e-8 at dt 4e-4, 2e-4, 1e-4
    (order 2.00 and 2.00; before: order 1.0 from 2.3e-4)."""
    errors = [_drift(shaken_floor("central_difference", dt))[0] for dt in (4e-4, 2e-4, 1e-4)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders >= 1.9), (errors, orders)
