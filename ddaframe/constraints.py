"""Prescribed unknowns of a step, eliminated from the solve.

Some unknowns of a step are known before it is solved:

* every unknown of a wall segment (its prescribed translation, no rotation, no strain);
* the translation and rotation of discs that follow a prescribed motion;
* the strain of rigid discs (always zero: three unknowns per disc instead of four).

With D = (D_f, D_p), D_p given, the step's minimum of the total energy solves
K_ff D_f = F_f - K_fp D_p: ``ReducedSystem`` is that system (the same interface as
``system.StepSystem``: matvec, diagonal, assembled, rhs), so the solvers see only the free
unknowns and nothing else changes. ``Kinematics`` owns what is prescribed and makes the
``Constraint`` of each step.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from .assembly import BlockPattern
from .motion import end_velocity, translation
from .system import stiffness_ratio


@dataclass(frozen=True)
class Constraint:
    """The prescribed unknowns of one step: flat indices into the 4 N unknowns of all N
    bodies (discs, then wall segments) and their increments."""
    n_discs: int
    bodies: int
    index: np.ndarray       # (k,) flat indices
    value: np.ndarray       # (k,)

    @cached_property
    def held(self) -> np.ndarray:
        """(n_discs, 4) bool: the disc unknowns this step prescribes."""
        mask = np.zeros(4 * self.n_discs, dtype=bool)
        mask[self.index[self.index < 4 * self.n_discs]] = True
        return mask.reshape(self.n_discs, 4)

    @cached_property
    def free(self) -> np.ndarray:
        """(4 n_discs - k_discs,) flat indices of the unknowns the solver finds."""
        return np.flatnonzero(~self.held.reshape(-1))

    def impose(self, d: np.ndarray) -> np.ndarray:
        """Disc increments d (n, 4) with the prescribed entries set (a copy)."""
        out = np.array(d, dtype=float)
        mine = self.index < 4 * self.n_discs
        out.reshape(-1)[self.index[mine]] = self.value[mine]
        return out

    def full(self, d: np.ndarray) -> np.ndarray:
        """(4 N,) increments of all bodies: the discs' d (n, 4), then the walls' prescribed."""
        x = np.empty(4 * self.bodies)
        x[:4 * self.n_discs] = d.reshape(-1)
        x[self.index] = self.value
        return x

    def reduce(self, system) -> ReducedSystem:
        return ReducedSystem(system.padded(self.bodies), self)

    @property
    def moves(self) -> bool:
        """Whether a prescribed increment of this step is not zero."""
        return bool(np.any(self.value))

    def start_reactions(self, forces: np.ndarray) -> np.ndarray:
        """(k,) the reactions at the start of the step, -F_p, of the non-inertial terms' and
        the contact laws' forces (bodies, 4) in the start state (``Model._forces``)."""
        return -forces.reshape(-1)[self.index]

    def work(self, system, d: np.ndarray, inertial: np.ndarray | None = None,
             start: np.ndarray | None = None) -> float:
        """Work the constraints do in a step solved with ``system`` (a ``StepSystem`` or
        ``ReducedSystem``) and increments d (n, 4), less the kinetic energy they give the
        prescribed unknowns (``Kinematics.kinetic_change``, which the caller adds): R . D_p
        with the non-inertial reactions R = (K D - F)_p at the solution less ``inertial``
        (n, 4), the inertia terms' K D - F (None: the system has none), i.e. the force
        that holds each prescribed unknown against the other terms and the contacts; with
        ``start`` (k,) the start reactions, the step's mean (R0 + R) / 2 (the schemes that
        average the loads, docs/formulation.md §6.7). Zero for a rigid disc's strain, whose
        increment is zero."""
        if not self.moves:
            return 0.0
        full = getattr(system, "full_system", system).padded(self.bodies)
        x = self.full(d)
        reaction = full.matvec(x)[self.index] - full.rhs.reshape(-1)[self.index]
        if inertial is not None:
            mine = self.index < 4 * self.n_discs
            reaction[mine] -= inertial.reshape(-1)[self.index[mine]]
        if start is not None:
            reaction = 0.5 * (start + reaction)
        return float(reaction @ self.value)


class ReducedSystem:
    """K_ff D_f = F_f - K_fp D_p of a ``StepSystem`` on all bodies and a ``Constraint``."""

    def __init__(self, full, constraint: Constraint):
        self.full_system, self.constraint = full, constraint
        self.free = constraint.free
        self.n = full.n
        x = np.zeros(4 * full.n)
        x[constraint.index] = constraint.value
        self._prescribed = x
        r = full.rhs.reshape(-1) - full.matvec(x) if np.any(constraint.value) else full.rhs.reshape(-1)
        self.rhs = r[self.free]

    @property
    def size(self) -> int:
        return int(self.free.shape[0])

    @property
    def mass(self):
        m = self.full_system.mass
        return None if m is None else m[self.free]

    def restrict(self, d: np.ndarray) -> np.ndarray:
        return d.reshape(-1)[self.free]

    def expand(self, x: np.ndarray) -> np.ndarray:
        """Disc increments (n_discs, 4): the solved free unknowns and the prescribed ones."""
        c = self.constraint
        out = self._prescribed[:4 * c.n_discs].copy()
        out[self.free] = x
        return out.reshape(c.n_discs, 4)

    def matvec(self, x: np.ndarray) -> np.ndarray:
        y = np.zeros(4 * self.n)
        y[self.free] = x
        return self.full_system.matvec(y)[self.free]

    @cached_property
    def diagonal_entries(self) -> np.ndarray:
        return self.full_system.diagonal_entries[self.free]

    def kernel_operator(self):
        """The full system's pieces for the kernels' ``small_pcg`` (None without them)."""
        return self.full_system.kernel_operator()

    def norm_inf_bound(self) -> float:
        return self.full_system.norm_inf_bound()

    def stiffness_ratio(self) -> float:
        return stiffness_ratio(self.diagonal_entries, self.mass)

    def assembled(self) -> sp.csr_matrix:
        """K_ff: cut from the full matrix's block data by a layout kept with its pattern
        (``BlockPattern.reduced``), or sliced where the matrix has no block pattern."""
        full = self.full_system.assembled()
        layout = getattr(full, "layout", None)
        if isinstance(layout, BlockPattern):
            return layout.reduced(self.free).matrix(full.data)
        a = full.tocsr()
        return a[self.free][:, self.free]


class Kinematics:
    """What a scene prescribes of its discs: groups following a motion (translation given,
    rotation held) and rigid discs (no strain unknown). Stateless: the prescribed values
    are functions of time."""

    def __init__(self, scene, state):
        self.n = state.count
        self.motions = tuple(scene.prescribed_motion)
        rigid = scene.materials.rigid
        self.rigid = (np.flatnonzero(rigid[state.material]) if rigid.size else np.zeros(0, dtype=np.int64))
        index = [4 * self.rigid + 3]
        for m in self.motions:
            index += [4 * m.discs, 4 * m.discs + 1, 4 * m.discs + 2]
        # a disc is in at most one prescribed_motion entry (scene/build.py checks it)
        self._disc_index = np.concatenate(index).astype(np.int64)
        self._moving_index = self._disc_index[self.rigid.shape[0]:]     # (the motions' unknowns)

    @property
    def active(self) -> bool:
        return bool(self._disc_index.size)

    @property
    def prescribed(self) -> np.ndarray:
        """The flat indices (4 disc + k) of the disc unknowns the scene prescribes."""
        return self._disc_index

    def step(self, t0: float, t1: float, wall_increments: np.ndarray | None) -> Constraint | None:
        """The constraint of the step [t0, t1], or None when nothing is prescribed."""
        walls = 0 if wall_increments is None else wall_increments.shape[0]
        if not self._disc_index.size and not walls:
            return None
        values = [np.zeros(self.rigid.shape[0])]
        for m in self.motions:
            du, dv = translation(m.motion, t0, t1)
            k = m.discs.shape[0]
            values += [np.full(k, du), np.full(k, dv), np.zeros(k)]
        index, value = self._disc_index, np.concatenate(values)
        if walls:
            index = np.concatenate([index, 4 * self.n + np.arange(4 * walls)])
            value = np.concatenate([value, wall_increments.reshape(-1)])
        return Constraint(self.n, self.n + walls, index, value)

    def kinetic_change(self, mass: np.ndarray, rate0: np.ndarray, rate1: np.ndarray) -> float:
        """The kinetic energy the prescribed unknowns gained in a step, with the mass
        diagonal (n, 4) and the rates (n, 4) before and after it (``set_rates``): the part of
        the constraints' work that ``Constraint.work`` leaves out, exact in every scheme."""
        i = self._moving_index
        m, v0, v1 = mass.reshape(-1)[i], rate0.reshape(-1)[i], rate1.reshape(-1)[i]
        return 0.5 * float(np.sum(m * (v1 - v0) * (v1 + v0)))

    def set_rates(self, state, t0: float, t1: float) -> None:
        """After a step: the prescribed discs move with their motion's velocity at t1 and do
        not rotate; rigid discs do not strain. The velocities and accelerations are
        replaced by changed copies (a state_dict shares them: ``Model.state_dict``)."""
        state.rate, state.accel = state.rate.copy(), state.accel.copy()
        for m in self.motions:
            state.rate[m.discs, :2] = end_velocity(m.motion, t0, t1)
            state.rate[m.discs, 2] = 0.0
            state.accel[m.discs, :3] = 0.0     # (the strain of an elastic disc is free)
        if self.rigid.size:
            state.rate[self.rigid, 3] = 0.0
            state.accel[self.rigid, 3] = 0.0
