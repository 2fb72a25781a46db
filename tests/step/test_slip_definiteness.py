"""When the paper's friction law makes the step's matrix indefinite, and the scene warning
that says so (``ddaframe.scene.build._indefinite_slip``, docs/formulation.md §4.9).

A sliding ``shear_contact`` adds C_ns = C_sn = c = (mu/2) kn in its (normal, shear) frame and
nothing to C_ss. For one contact between two free rigid discs of mass m the step matrix
(inertia (1 - alpha_m) M S / (beta dt^2) plus the contact) is positive definite exactly when
the frame's 2 x 2 block diag(a, b) + [[kn, c], [c, 0]] is, where a and b are the inertia
on the contact's relative normal and shear motions: a = (1 - alpha_m) (m / 2) / (beta dt^2),
b = (1 - alpha_m) (m / 6) / (beta dt^2) (E M^-1 E^T = 2 / m over the translations; G M^-1
G^T = 6 / m with the rotations; E M^-1 G^T = 0). So it is indefinite where c^2 > (a + kn) b,
that is where the warning's ratio R dt^2 = 3 mu^2 kn beta dt^2 / (2 (1 - alpha_m) m) exceeds
1 + a / kn, i.e. from dt*^2 = (1 + sqrt(1 + 3 mu^2)) / (2 R). The warning fires from ratio 1
(a, which helps, left out), so before dt*.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.system import fixed_system

R_DISC, DENSITY, KN, MU = 0.05, 1.8, 1.0e4, 0.5
MASS = DENSITY * math.pi * R_DISC ** 2


def pair(dt: float, integrator: str = "shi", law: str = "shear_contact") -> dict:
    return {"time": {"dt": dt, "steps": 1}, "integrator": integrator,
            "materials": {"m": {"density": DENSITY, "young": 1.0e6, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": [0.0, 0.0], "radius": R_DISC, "material": "m"},
                      {"center": [2 * R_DISC - 1e-5, 0.0], "radius": R_DISC, "material": "m"}],
            "contact": {"normal": {"stiffness": KN}, "shear": {"law": law, "friction": MU}}}


def smallest_eigenvalue_sliding(dt: float, integrator: str) -> float:
    """The smallest eigenvalue of the step matrix with the pair's contact closed and sliding."""
    model = Model.from_dict(pair(dt, integrator))
    stage = model.contact_stage
    ctx = model.context(None, dt)
    contacts = stage.begin_step(ctx)
    contacts.state["slipping"] = np.ones(contacts.count, dtype=bool)
    contacts.state["slip_sign"] = np.ones(contacts.count)
    stage.close(ctx, np.ones(contacts.count, dtype=bool))
    system, _ = fixed_system(model.state.count, model.step_terms, ctx)
    system = stage.system(system, ctx)
    constraint = model.kinematics.step(model.time, model.time + dt, None)
    if constraint is not None:              # the rigid discs' strain unknowns are not modes
        system = constraint.reduce(system)
    return float(np.linalg.eigvalsh(system.assembled().toarray()).min())


def threshold(integrator: str) -> float:
    """dt* of the module docstring."""
    scheme = Model.from_dict(pair(1e-3, integrator)).integrator
    rate = 3 * MU ** 2 * KN * scheme.beta / (2 * (1 - scheme.alpha_m) * MASS)
    return math.sqrt((1 + math.sqrt(1 + 3 * MU ** 2)) / (2 * rate))


def warned(dt: float, integrator: str = "shi", law: str = "shear_contact") -> bool:
    return any("indefinite" in w for w in Model.from_dict(pair(dt, integrator, law)).scene.warnings)


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal", "generalized_alpha"])
def test_the_sliding_pair_turns_indefinite_at_the_derived_step(integrator):
    """2 % either side of dt*: positive definite below, a negative eigenvalue above (the
    derivation is exact for this pair, so the margin only has to clear round-off)."""
    dt = threshold(integrator)
    assert smallest_eigenvalue_sliding(0.98 * dt, integrator) > 0
    assert smallest_eigenvalue_sliding(1.02 * dt, integrator) < 0


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal", "generalized_alpha"])
def test_the_warning_fires_before_the_matrix_turns_indefinite(integrator):
    """The warning's ratio leaves the normal inertia out, so it fires from the step where
    the ratio is 1, below dt*: silent at 0.95 of that step, warned at 1.05 and at dt*."""
    scheme = Model.from_dict(pair(1e-3, integrator)).integrator
    first = math.sqrt(2 * (1 - scheme.alpha_m) * MASS / (3 * MU ** 2 * KN * scheme.beta))
    assert first < threshold(integrator)
    assert not warned(0.95 * first, integrator)
    assert warned(1.05 * first, integrator)
    assert warned(threshold(integrator), integrator)


def test_no_warning_for_the_laws_whose_slip_adds_no_block():
    """coulomb_friction's slip is a load (K = 0), and central differences solve no matrix."""
    dt = 3 * threshold("shi")
    assert warned(dt)
    assert not warned(dt, law="coulomb_friction")
    assert not warned(dt, integrator="central_difference")
