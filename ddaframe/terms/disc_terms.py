"""Terms carried by every disc: inertia, elastic strain, viscosity, body force (composed in
this order, the order of registration)."""
from __future__ import annotations

import numpy as np

from .. import kernels
from .base import Param, Phase, Support, Term
from .registry import register


class _PerDisc(Term):
    support = Support.DISC
    phase = Phase.STEP
    diagonal = True           # the per-disc terms' K (if any) is diagonal
    reads = "discs"

    @classmethod
    def from_scene(cls, scene, state):
        """Every disc carries it."""
        return cls()

    def entities(self, ctx) -> np.ndarray:
        return ctx.discs.all_discs

    def _kept(self, name: str, key: tuple, make):
        """``make()``, formed once and kept (read-only) while ``key`` is the same: its arrays
        the same objects (the discs' property arrays do not change during a run; the
        mass diagonal is kept the same way) and its numbers equal (dt, beta, ...)."""
        kept = self.__dict__.get(name)
        if kept is None or len(kept[0]) != len(key) or not all(
                a is b if isinstance(b, np.ndarray) else (not isinstance(a, np.ndarray) and a == b)
                for a, b in zip(kept[0], key)):
            value = make()
            value.flags.writeable = False
            kept = self.__dict__[name] = (key, value)
        return kept[1]


@register
class Inertia(_PerDisc):
    r"""Inertia of the disc for the Newmark(beta, gamma) integrator (eqs. 5-6, 14-17).

    With a1 = (D - dt V0 - dt^2 (1/2 - beta) a0) / (beta dt^2) the acceleration at the
    end of the step and M S = M * integral of T^T T dA = M diag(pi r^2, pi r^2,
    pi r^4/(2 l^2), pi r^4/(2 l^2)) (eq. 17):
        Pi_i = (beta dt^2 / 2) a1^T (M S) a1          (so that dPi/dD = M S a1)
    K = M S / (beta dt^2),  F = M S (V0 / (beta dt) + (1 - 2 beta) / (2 beta) a0).
    The paper's scheme is beta = 1/2, gamma = 1: K = 2 M S / dt^2, F = 2 M S V0 / dt
    (eq. 16), and a0 drops out. With Bossak's alpha_m (``generalized_alpha``) the inertia
    acts at a = (1 - alpha_m) a1 + alpha_m a0:
        Pi_i = beta dt^2 / (2 (1 - alpha_m)) a^T (M S) a,   K = (1 - alpha_m) M S / (beta dt^2),
        F = M S ((1 - alpha_m) V0 / (beta dt) + ((1 - alpha_m)(1/2 - beta) / beta - alpha_m) a0).
    """

    name = "inertia"
    paper_equation = "14-17"
    inertial = True

    def diagonal_blocks(self, ctx):
        m = ctx.discs.mass_diagonal()
        b, dt, am = ctx.beta, ctx.dt, ctx.alpha_m
        s, loads = ctx.discs, kernels.active().inertia_loads
        if am != 0.0:                              # Bossak: M S ((1 - am) a1 + am a0)
            c = (1.0 - am) / (b * dt * dt)
            f = loads(m, s.rate, s.accel, (1.0 - am) / (b * dt), (1.0 - am) * (0.5 - b) / b - am)
            return self._kept("_kept_k", (m, b, dt, am), lambda: m * c), f
        # the a0 term vanishes for beta = 1/2
        f = loads(m, s.rate, s.accel, 1.0 / (b * dt), (1.0 - 2.0 * b) / (2.0 * b) if b != 0.5 else None)
        return self._kept("_kept_k", (m, b, dt, am), lambda: m * (1.0 / (b * dt * dt))), f

    def energy(self, ctx, d):
        s, b, dt, am = ctx.discs, ctx.beta, ctx.dt, ctx.alpha_m
        a1 = (d - dt * s.rate - dt * dt * (0.5 - b) * s.accel) / (b * dt * dt)
        if am != 0.0:
            a = (1.0 - am) * a1 + am * s.accel
            return 0.5 * b * dt * dt / (1.0 - am) * np.sum(s.mass_diagonal() * a * a, axis=1)
        return 0.5 * b * dt * dt * np.sum(s.mass_diagonal() * a1 * a1, axis=1)


@register
class Elastic(_PerDisc):
    r"""Uniform elastic strain of each disc (paper eqs. 2, 7-9, corrected).

    Energy (plane stress, sigma = E eps / (1 - nu), integral over r dr dtheta):
        Pi_e = pi r^2 E / (1 - nu) * (eps0 + D4 / l)^2
    K44 = 2 pi r^2 E / ((1 - nu) l^2),   F4 = -2 pi r^2 E eps0 / ((1 - nu) l).
    The paper prints K44 = pi (r^2 / l) 2E/(1-nu) and F4 with a + sign; with that sign
    the strain grows without bound.

    Rigid discs (``materials.<name>.rigid``) have no strain unknown and are left out.
    """

    name = "elastic"
    objective = True
    stored_energy_key = "strain"
    paper_equation = "7-9"

    def __init__(self, discs: np.ndarray | None = None, **params):
        super().__init__(**params)
        #: the discs it acts on (None: every disc)
        self.discs = None if discs is None else np.asarray(discs, dtype=np.int64)
        self._entities = None if discs is None else self.discs[:, None]

    @classmethod
    def from_scene(cls, scene, state):
        """Every disc that is not rigid carries it."""
        rigid = scene.materials.rigid
        rigid = rigid[state.material] if rigid.size else np.zeros(state.count, dtype=bool)
        if not rigid.any():
            return cls()
        return None if rigid.all() else cls(np.flatnonzero(~rigid))

    def entities(self, ctx) -> np.ndarray:
        return ctx.discs.all_discs if self.discs is None else self._entities

    @property
    def _rows(self):
        """Index of its discs in the disc arrays (every disc: a slice, no copy)."""
        return slice(None) if self.discs is None else self.discs

    def _modulus(self, ctx):
        """pi r^2 E / (1 - nu) of its discs (kept: radius, Young's modulus and Poisson's
        ratio do not change during a run)."""
        s, k = ctx.discs, self._rows
        return self._kept("_kept_modulus", (s.radius, s.young, s.poisson),
                          lambda: np.pi * s.radius[k]**2 * s.young[k] / (1.0 - s.poisson[k]))

    def diagonal_blocks(self, ctx):
        c, l = self._modulus(ctx), ctx.length

        def stiffness():
            diag = np.zeros((c.shape[0], 4))
            diag[:, 3] = 2.0 * c / l**2
            return diag
        f = kernels.active().strain_loads(c, ctx.discs.strain[self._rows], l)     # -2 c eps / l
        return self._kept("_kept_k", (c, l), stiffness), f

    def energy(self, ctx, d):
        eps = ctx.discs.strain[self._rows] + d[:, 3] / ctx.length
        return self._modulus(ctx) * eps**2

    def stored_energy(self, ctx):
        """The energy at D = 0 (no zero increments formed: the energy check runs every step)."""
        return self._modulus(ctx) * ctx.discs.strain[self._rows]**2


@register
class Viscosity(_PerDisc):
    r"""Velocity-proportional resistance of each disc (eqs. 18-20, corrected).

    Force per unit area f = -eta v, eta the material's ``viscosity``; with C = eta S
    (S = integral T^T T dA, the inertia's M S over the density):
    * the paper's scheme (``shi``, beta = 1/2, gamma = 1), on the step's mean velocity D / dt:
        Pi_v = eta / (2 dt) * integral |T D|^2 dA = D^T C D / (2 dt),  K = C / dt,  F = 0
      (eq. 19 prints a stray factor r);
    * the other Newmark schemes, on the end velocity V1 = (gamma / (beta dt)) D
      + (1 - gamma / beta) V0 + dt (1 - gamma / (2 beta)) a0, as the schemes' own balance
      M a1 + C V1 + ... = f (the mean velocity lags V1 by dt / 2: first order):
        K = (gamma / (beta dt)) C,  F = -C ((1 - gamma / beta) V0 + dt (1 - gamma / (2 beta)) a0),
        Pi_v = D^T K D / 2 - F . D.
    Its force in the start state is -C V0 (``start_force``: the start acceleration holds it).
    """

    name = "viscosity"
    paper_equation = "18-20"
    dissipative = True

    @classmethod
    def from_scene(cls, scene, state):
        """Only where a material has a viscosity."""
        return cls() if np.any(state.viscosity > 0) else None

    @staticmethod
    def _paper(ctx) -> bool:
        return ctx.beta == 0.5 and ctx.gamma == 1.0

    def _c(self, ctx):
        """(n, 4) the diagonal of C = eta S."""
        s = ctx.discs
        m = s.mass_diagonal()
        return self._kept("_kept_c", (m, s.density, s.viscosity), lambda: m / s.density[:, None] * s.viscosity[:, None])

    def _s(self, ctx):
        c, dt = self._c(ctx), ctx.dt
        factor = 1.0 / dt if self._paper(ctx) else ctx.gamma / (ctx.beta * dt)
        return self._kept("_kept_k", (c, factor), lambda: c * factor)

    def _load(self, ctx):
        s = ctx.discs
        if self._paper(ctx):
            return self._kept("_kept_load", (s.mass_diagonal(),), lambda: np.zeros((s.count, 4)))
        b, g = ctx.beta, ctx.gamma
        return -self._c(ctx) * ((1.0 - g / b) * s.rate + ctx.dt * (1.0 - g / (2.0 * b)) * s.accel)

    def diagonal_blocks(self, ctx):
        return self._s(ctx), self._load(ctx)

    def energy(self, ctx, d):
        return np.sum(0.5 * self._s(ctx) * d * d - self._load(ctx) * d, axis=1)

    def start_force(self, ctx) -> np.ndarray:
        """The drag in the start state, -C V0 (where F at D = 0 is the force at D = 0 of
        the step, not at its start)."""
        return -self._c(ctx) * ctx.discs.rate


@register
class BodyForce(_PerDisc):
    r"""Uniform body force per unit area f = M g on every disc (eqs. 12-13).

    Pi_w = -integral f . u dA = -pi r^2 M g . (D1, D2)   (the rotation and strain
    columns of T integrate to zero over the disc)
    F = (pi r^2 M gx, pi r^2 M gy, 0, 0),  K = 0.
    """

    name = "body_force"
    objective = False
    reads = "gravity"
    paper_equation = "12-13"
    parameters = {"gravity": Param("acceleration vector [gx, gy]", shape=(2,),
                                   sample=(-20.0, 20.0), unit="m/s^2")}

    @classmethod
    def from_scene(cls, scene, state):
        """Only under a non-zero gravity."""
        g = scene.gravity
        return cls(gravity=g) if g is not None and np.any(g != 0) else None

    def diagonal_blocks(self, ctx):
        # F depends only on the masses: formed once and kept (read-only) while the discs'
        # mass array is the same (``DiscState.mass_diagonal`` is itself kept); ~6 us a step
        def load():
            f = np.zeros((ctx.discs.count, 4))
            f[:, :2] = ctx.discs.mass[:, None] * np.asarray(self.params["gravity"], float)[None, :]
            return f
        return None, self._kept("_kept_load", (ctx.discs.mass_diagonal(), self.params["gravity"]), load)

    def energy(self, ctx, d):
        g = np.asarray(self.params["gravity"], float)
        return -ctx.discs.mass * (d[:, :2] @ g)
