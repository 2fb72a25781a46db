"""The inertia term with Bossak's alpha_m (``generalized_alpha``): K and F are the Hessian
and minus the gradient at D = 0 of its stated energy, for random states and rho_infinity.

The energy is quadratic in D, so central differences of step h are exact up to round-off:
the gradient's error is about eps |Pi| / h and the Hessian's eps |Pi| / h^2 (h = 1e-3 of
the increments' scale here), far below the tolerances (1e-7 and 1e-5 relative).
"""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe.integrators import generalized_alpha
from ddaframe.terms import get_term
from ddaframe.testing import random_context


@pytest.mark.parametrize("seed", range(12))
def test_bossak_inertia_blocks_are_the_derivatives_of_its_energy(seed):
    rng = np.random.default_rng(1000 + seed)
    ctx = random_context(rng)
    ctx.discs.accel = rng.normal(size=ctx.discs.rate.shape)
    scheme = generalized_alpha(float(rng.uniform(0.0, 1.0)))
    ctx.beta, ctx.gamma, ctx.alpha_m = scheme.beta, scheme.gamma, scheme.alpha_m
    term = get_term("inertia")()
    kd, f = term.diagonal_blocks(ctx)
    n = ctx.discs.count
    d0 = np.zeros((n, 4))
    h = 1e-3 * float(np.max(np.abs(ctx.dt * ctx.discs.rate)) + 1e-3)
    grad, hess = np.zeros((n, 4)), np.zeros((n, 4))
    for a in range(4):
        step = np.zeros((n, 4))
        step[:, a] = h
        ep, em, e0 = term.energy(ctx, d0 + step), term.energy(ctx, d0 - step), term.energy(ctx, d0)
        grad[:, a] = (ep - em) / (2 * h)
        hess[:, a] = (ep - 2 * e0 + em) / (h * h)
    np.testing.assert_allclose(-grad, f, rtol=1e-7, atol=1e-7 * np.abs(f).max())
    np.testing.assert_allclose(hess, kd, rtol=1e-5)


def test_rho_one_is_the_trapezoidal_rule_and_rho_zero_annihilates():
    # Bossak: alpha_m = (rho - 1) / (rho + 1), gamma = 1/2 - alpha_m, beta = (1 - alpha_m)^2 / 4
    one = generalized_alpha(1.0)
    assert (one.beta, one.gamma, one.alpha_m) == (0.25, 0.5, 0.0)
    zero = generalized_alpha(0.0)
    assert (zero.beta, zero.gamma, zero.alpha_m) == (1.0, 1.5, -1.0)


@pytest.mark.parametrize("rho", [0.0, 0.5, 0.9, 1.0])
def test_the_spectral_radius_at_large_omega_dt_is_rho_infinity(rho):
    # one disc on a fixed spring at omega dt = 1e4: the step's amplification matrix of
    # (x, v dt, a dt^2), built column by column from the Model's own steps, has spectral
    # radius rho_infinity + O(1 / (omega dt)) (a double eigenvalue -rho_infinity in the limit)
    from ddaframe import Model
    m, k = 2.0 * np.pi * 0.25, 1.0e10
    dt = 1e4 / np.sqrt(k / m)
    scene = {"time": {"dt": float(dt), "steps": 1},
             "materials": {"rock": {"density": 2.0, "young": 1e7, "poisson": 0.3, "rigid": True}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "rock"}],
             "fixed_springs": [{"disc": 0, "stiffness": k}],
             "integrator": {"name": "generalized_alpha", "rho_infinity": rho},
             "health": {"max_energy_growth": None}}
    columns = []
    for start in np.eye(3):
        model = Model.from_dict(scene)
        s = model.state
        s.position[0, 0], s.rate[0, 0], s.accel[0, 0] = start[0], start[1] / dt, start[2] / dt**2
        model.step()
        columns.append([s.position[0, 0], s.rate[0, 0] * dt, s.accel[0, 0] * dt**2])
    radius = max(abs(np.linalg.eigvals(np.array(columns).T)))
    # measured at omega dt = 1e4: 2.2e-3 for rho 0 (its limit, a double root at 0, is approached slowly),
    # below 1e-7 for the others
    assert radius == pytest.approx(rho, abs=5e-3 if rho == 0.0 else 1e-6)
