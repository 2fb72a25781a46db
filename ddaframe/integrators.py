"""Newmark time integration of the step increments D (eqs. 5-6).

D = dt V0 + dt^2 ((1/2 - beta) a0 + beta a1),  V1 = V0 + dt ((1 - gamma) a0 + gamma a1).
The inertia term turns this into K and F; after the solve ``update`` gives V1 and a1.

* ``shi`` (the paper, default): beta = 1/2, gamma = 1; first order, unconditionally
  stable, dissipative while w dt is of order 1: a linear mode of frequency w keeps
  1/(1 + (w dt)^2/2) of its energy each step while its amplification eigenvalues are
  complex; for w dt >> 1 they are real and one tends to -1, so a very stiff mode rings
  with alternating sign (docs/index.md, "Known limits"). V1 = 2 D / dt - V0 (eq. 6, corrected).
* ``trapezoidal``: beta = 1/4, gamma = 1/2; second order, no numerical dissipation.
* ``generalized_alpha``: the Bossak member of Chung & Hulbert's generalized-alpha family
  (alpha_f = 0): the inertia at the weighted acceleration (1 - alpha_m) a1 + alpha_m a0,
  alpha_m = (rho - 1) / (rho + 1), gamma = 1/2 - alpha_m, beta = (1 - alpha_m)^2 / 4, with
  rho = ``rho_infinity`` the spectral radius at w dt -> infinity (1: trapezoidal, 0: the
  highest modes annihilated in one step); second order, unconditionally stable. A contact
  that opens within the step does not carry its start-of-step force into the step through
  a0 (``opening_free``: its share of a0 is taken out), which is what makes the trapezoidal
  rule gain energy at stiff contacts (docs/formulation.md §5.6).
* ``conserving``: the trapezoidal rule with energy-consistent contacts. a0 is the force of
  the step's start state (recomputed each step), and each contact law acts with a force
  averaged over the step whose work is its energy change (normal spring: the discrete
  gradient (V(dn1) - V(dn0)) / (dn1 - dn0), also where the contact opens or closes) or a
  loss (sliding friction, implicit): no contact event gains energy. Second order; only the
  laws with the capability flag ``conserving`` (docs/formulation.md §5.8).
* ``central_difference``: explicit (velocity Verlet form), the baseline of explicit DEM
  codes. Built on the same terms: the mass is the inertia term's M S, and the force at
  the end of the step is F - K D of all the other terms with D = dt V0 + dt^2/2 a0
  (the exact gradient of their energy, which is quadratic in D). No linear solve;
  second order; stable only for dt < 2 / omega_max.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import kernels
from .errors import SceneError


@dataclass(frozen=True)
class Newmark:
    name: str
    beta: float
    gamma: float
    #: Bossak's alpha_m: the inertia acts at (1 - alpha_m) a1 + alpha_m a0 (0: Newmark)
    alpha_m: float = 0.0
    #: the start-of-step forces of contacts that open within the step are taken out of a0
    opening_free: bool = False
    #: the contact laws take their energy-consistent form and a0 is the start state's force
    #: at every step (``conserving``; docs/formulation.md §5.8)
    energy_consistent: bool = False
    explicit = False

    @property
    def has_error_estimate(self) -> bool:
        """Whether error-controlled steps (``stepsize``) can estimate the scheme's local error
        from a1 - a0: not under ``energy_consistent``, which damps no mode, so that the
        estimate of its unresolved stiff oscillations asks for steps that resolve them
        (measured, docs/formulation.md §5.8)."""
        return not self.energy_consistent

    @property
    def needs_initial_acceleration(self) -> bool:
        return not (self.beta == 0.5 and self.gamma == 1.0)

    @property
    def averages_loads(self) -> bool:
        """Whether the work of a load over a step is the step's mean load times D, else
        the end load f(t + dt) . D: under ``shi`` (beta = 1/2, gamma = 1) a free disc's
        kinetic energy changes by f(t + dt) . D, D = dt (V0 + V1) / 2, and under the
        trapezoidal rule (gamma = 1/2, no alpha_m; ``conserving`` too) by
        (f(t) + f(t + dt)) / 2 . D. The Bossak member's algorithmic acceleration makes
        neither exact; it takes the mean, the trapezoidal quadrature of the work (measured
        third order on a free disc, where the end load is first order), docs/formulation.md
        §4.2."""
        return not (self.beta == 0.5 and self.gamma == 1.0)

    @property
    def accel_coefficient(self) -> float:
        """c such that the inertia's load holds c (M S) a0 (``terms.Inertia``)."""
        b, am = self.beta, self.alpha_m
        return (1.0 - am) * (0.5 - b) / b - am

    def update(self, d: np.ndarray, v0: np.ndarray, a0: np.ndarray, dt: float):
        """Velocities and accelerations at the end of the step from the increments:
        a1 = (D - dt V0 - dt^2 (1/2 - beta) a0) / (beta dt^2), V1 = V0 + dt (gamma a1 +
        (1 - gamma) a0) (one pass of the active kernels, ``newmark_update``)."""
        return kernels.active().newmark_update(d, v0, a0, dt, self.beta, self.gamma)


@dataclass(frozen=True)
class CentralDifference:
    """Explicit central differences: D = dt V0 + dt^2/2 a0, a1 = (F - K D) / (M S),
    V1 = V0 + dt/2 (a0 + a1)."""

    name: str = "central_difference"
    explicit = True
    alpha_m = 0.0
    opening_free = False
    energy_consistent = False
    has_error_estimate = True
    needs_initial_acceleration = True
    #: a free disc's kinetic energy changes by the step's mean load times dt (V0 + V1) / 2
    averages_loads = True
    beta = 0.5          # only used if a term asks; the inertia term is not assembled
    gamma = 0.5

    @staticmethod
    def increments(v0: np.ndarray, a0: np.ndarray, dt: float) -> np.ndarray:
        return dt * v0 + 0.5 * dt * dt * a0

    @staticmethod
    def update(d: np.ndarray, v0: np.ndarray, a0: np.ndarray, a1: np.ndarray, dt: float):
        return v0 + 0.5 * dt * (a0 + a1), a1


def generalized_alpha(rho_infinity: float = 0.0) -> Newmark:
    """The Bossak (alpha_f = 0) member of the generalized-alpha family with spectral radius
    ``rho_infinity`` in [0, 1] at w dt -> inf: alpha_m = (rho - 1) / (rho + 1),
    gamma = 1/2 - alpha_m, beta = (1 - alpha_m)^2 / 4 (Wood, Bossak & Zienkiewicz 1980)."""
    if not 0.0 <= rho_infinity <= 1.0:
        raise SceneError(f"integrator.rho_infinity: must be in [0, 1]; got {rho_infinity!r}")
    am = (rho_infinity - 1.0) / (rho_infinity + 1.0)
    return Newmark("generalized_alpha", 0.25 * (1.0 - am) ** 2, 0.5 - am, am, True)


#: the default rho_infinity of generalized_alpha
RHO_INFINITY = 0.0

INTEGRATORS = {
    "shi": Newmark("shi", 0.5, 1.0),
    "trapezoidal": Newmark("trapezoidal", 0.25, 0.5),
    "generalized_alpha": generalized_alpha(RHO_INFINITY),
    "conserving": Newmark("conserving", 0.25, 0.5, energy_consistent=True),
    "central_difference": CentralDifference(),
}


def with_error_estimate() -> list[str]:
    """The integrators error-controlled steps (``time.tolerance``) work with."""
    return [name for name, integ in INTEGRATORS.items() if integ.has_error_estimate]


def make_integrator(name: str, rho_infinity: float | None = None):
    if name == "generalized_alpha":
        return generalized_alpha(RHO_INFINITY if rho_infinity is None else rho_infinity)
    try:
        return INTEGRATORS[name]
    except KeyError:
        raise SceneError(f"integrator: unknown integrator {name!r}; allowed: "
                         f"{', '.join(INTEGRATORS)}") from None
