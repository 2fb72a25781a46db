"""Newmark time integration of the step increments D (eqs. 5-6).

D = dt V0 + dt^2 ((1/2 - beta) a0 + beta a1),  V1 = V0 + dt ((1 - gamma) a0 + gamma a1).
The inertia term turns this into K and F; after the solve ``update`` gives V1 and a1.

* ``shi`` (the paper, default): beta = 1/2, gamma = 1; first order, unconditionally
  stable, dissipative: a linear mode of frequency w keeps 1/(1 + (w dt)^2/2) of its
  energy each step. V1 = 2 D / dt - V0 (eq. 6, corrected).
* ``trapezoidal``: beta = 1/4, gamma = 1/2; second order, no numerical dissipation.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import SceneError


@dataclass(frozen=True)
class Newmark:
    name: str
    beta: float
    gamma: float

    @property
    def needs_initial_acceleration(self) -> bool:
        return not (self.beta == 0.5 and self.gamma == 1.0)

    def update(self, d: np.ndarray, v0: np.ndarray, a0: np.ndarray, dt: float):
        """Velocities and accelerations at the end of the step from the increments."""
        a1 = (d - dt * v0 - dt * dt * (0.5 - self.beta) * a0) / (self.beta * dt * dt)
        v1 = v0 + dt * ((1.0 - self.gamma) * a0 + self.gamma * a1)
        return v1, a1


INTEGRATORS = {
    "shi": Newmark("shi", 0.5, 1.0),
    "trapezoidal": Newmark("trapezoidal", 0.25, 0.5),
}


def make_integrator(name: str) -> Newmark:
    try:
        return INTEGRATORS[name]
    except KeyError:
        raise SceneError(f"integrator: unknown integrator {name!r}; allowed: "
                         f"{', '.join(INTEGRATORS)}") from None
