"""Terms carried by material points attached to discs: point loads and fixed springs.

A point is given by its disc and its offset from the centre in the disc's reference
configuration; its current offset follows the disc's rotation and uniform strain
(``DiscState.attached_offset``), and T(p) of eq. (1) maps D to its displacement.
"""
from __future__ import annotations

import numpy as np

from .. import kernels
from ..state import displacement_matrix
from .base import Param, Phase, Support, Term
from .registry import register


class _PointTerm(Term):
    support = Support.POINT
    phase = Phase.STEP

    def __init__(self, disc, offset, **params):
        self.disc = np.asarray(disc, dtype=np.int64).reshape(-1)
        self.offset = np.asarray(offset, dtype=float).reshape(-1, 2)
        self._entities = self.disc[:, None]
        super().__init__(**params)
        for key, spec in self.parameters.items():
            if spec.per_entity:
                self.params[key] = np.broadcast_to(
                    self.params[key], (self.count,) + spec.shape).astype(float)

    @property
    def count(self) -> int:
        return int(self.disc.shape[0])

    def entities(self, ctx) -> np.ndarray:
        """(k, 1) the discs of the points: the same array every step (the assembly keeps
        its scatter maps by the array)."""
        return self._entities

    def point(self, ctx) -> np.ndarray:
        """Current coordinates (k, 2) of the points."""
        s = ctx.discs
        return s.position[self.disc] + s.attached_offset(self.disc, self.offset)

    def t_matrix(self, ctx) -> np.ndarray:
        s = ctx.discs
        return displacement_matrix(s.attached_offset(self.disc, self.offset), s.length, 1.0 + s.strain[self.disc])


@register
class PointLoad(_PointTerm):
    r"""A force f = (fx, fy) at a point p attached to a disc (eqs. 10-11), constant or
    varying in time.

    Pi_f = -f . u(p) = -D^T T(p)^T f,   F = T(p)^T f,   K = 0.

    A force varying in time is taken at the end of the step, f(t + dt) with t = ``ctx.time``
    the time at the start of the step (``force``), as the implicit step balances the forces
    at its end (the inertia term uses the end-of-step acceleration); a constant force costs
    nothing per step. ``varying`` are the rows whose force varies and ``functions`` their
    ``ddaframe.timefunctions.VectorFunction`` (one evaluation per such load and step); the
    parameter ``force`` holds the constant rows (and the others' value at t = 0).
    """

    name = "point_load"
    reads = "point_loads"
    paper_equation = "10-11"
    does_work = True
    parameters = {"force": Param("force [fx, fy] at the point", shape=(2,), per_entity=True,
                                 sample=(-10.0, 10.0), unit="kN")}

    def __init__(self, disc, offset, varying=(), functions=(), **params):
        super().__init__(disc, offset, **params)
        self.varying = np.asarray(varying, dtype=np.int64).reshape(-1)
        self.functions = tuple(functions)
        if self.varying.size != len(self.functions):
            raise ValueError(f"point_load: {self.varying.size} varying rows but {len(self.functions)} functions")

    @classmethod
    def from_scene(cls, scene, state):
        pl = scene.point_loads
        if not pl.count:
            return None
        return cls(pl.disc, state.reference_offset(pl.disc, pl.point), varying=pl.varying,
                   functions=pl.functions, force=pl.force)

    def force_at(self, t: float) -> np.ndarray:
        """The forces (k, 2) at time t (the parameter ``force`` itself when none varies)."""
        force = self.params["force"]
        if not self.functions:
            return force
        force = force.copy()
        force[self.varying] = [f.value(t) for f in self.functions]
        return force

    def force(self, ctx) -> np.ndarray:
        """The forces (k, 2) of the step: at its end, ctx.time + ctx.dt."""
        return self.force_at(ctx.time + ctx.dt)

    def blocks(self, ctx):
        t = self.t_matrix(ctx)
        return None, np.einsum("kai,ka->ki", t, self.force(ctx))

    @property
    def varies_in_time(self) -> bool:
        return bool(self.functions)

    def start_force(self, ctx):
        """T^T f(t) at the step's start t = ctx.time (not the step's f(t + dt)): the force
        of the start state, from which a0 is formed."""
        if not self.functions:
            return self.blocks(ctx)[1]
        return np.einsum("kai,ka->ki", self.t_matrix(ctx), self.force_at(ctx.time))

    def energy(self, ctx, d):
        u = np.einsum("kai,ki->ka", self.t_matrix(ctx), d)
        return -np.sum(self.force(ctx) * u, axis=1)


@register
class FixedSpring(_PointTerm):
    r"""A spring of stiffness kf in x and y between a point p of a disc and a fixed anchor A
    (eqs. 21-23).

    Restoring form (default, ``mode: total``), w0 = p - A the displacement from the anchor:
        Pi_m = kf / 2 |w0 + T(p) D|^2,   K = kf T^T T,   F = -kf T^T w0.
    Increment form (``mode: increment``, as printed in the paper): w0 = 0, so the spring
    resists the step's increment only and does not pull the point back.
    """

    name = "fixed_spring"
    objective = False
    reads = "fixed_springs"
    stored_energy_key = "spring"
    paper_equation = "21-23"
    parameters = {
        "stiffness": Param("spring constant kf", low=0.0, open_low=True, per_entity=True,
                           sample=(1.0, 1e3), unit="kN/m"),
        "anchor": Param("fixed point A (default: the initial position of p)", shape=(2,),
                        per_entity=True, sample=(-1.0, 1.0), unit="m"),
    }

    def __init__(self, disc, offset, restoring=True, **params):
        super().__init__(disc, offset, **params)
        self.restoring = np.broadcast_to(np.asarray(restoring, dtype=bool), (self.count,)).copy()

    @classmethod
    def from_scene(cls, scene, state):
        fs = scene.fixed_springs
        if not fs.count:
            return None
        return cls(fs.disc, state.reference_offset(fs.disc, fs.point), restoring=fs.restoring,
                   stiffness=fs.stiffness, anchor=fs.point)

    def points(self, ctx) -> tuple[np.ndarray, np.ndarray]:
        """(offsets, stretches w0), each (k, 2): the points' current offsets from their
        discs' centres, and their displacements p - A from the anchors (0 for increment
        springs)."""
        d = ctx.discs
        return kernels.active().spring_points(d.position, d.rotation, d.strain, self.disc, self.offset,
                                              self.params["anchor"], self.restoring)

    def stretch(self, ctx) -> np.ndarray:
        """w0 (k, 2): displacement of each point from its anchor (0 for increment springs)."""
        return self.points(ctx)[1]

    def blocks(self, ctx):
        offset, w0 = self.points(ctx)
        # K = kf T^T T, F = -kf T^T w0
        return kernels.active().spring_blocks(offset, ctx.discs.length, self.params["stiffness"], w0,
                                              1.0 + ctx.discs.strain[self.disc])

    def energy(self, ctx, d):
        offset, w0 = self.points(ctx)
        t = displacement_matrix(offset, ctx.discs.length, 1.0 + ctx.discs.strain[self.disc])
        w = w0 + np.einsum("kai,ki->ka", t, d)
        return 0.5 * self.params["stiffness"] * np.sum(w * w, axis=1)

    def stored_energy(self, ctx):
        """The energy at D = 0: kf/2 |w0|^2 (the energy check evaluates it every step)."""
        w = self.stretch(ctx)
        return 0.5 * self.params["stiffness"] * np.sum(w * w, axis=1)
