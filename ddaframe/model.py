"""The Model: composes the terms a scene needs and advances it in time.

A step (Shi's DDA):
1. contact stage: the candidate pairs (a Verlet list, rebuilt only when discs have moved
   far enough, with its scatter maps) and the geometry shared by all contact laws;
2. step-fixed terms (inertia, elastic, viscosity, body force, fixed springs, point loads)
   assembled once into the step's base system (``system.fixed_system``);
3. open-close iteration: base + contact laws (``system.contact_system``) -> solve -> each
   contact law judges its trial state; repeat until nothing changes (policy
   ``open_close``) or once (``paper``);
4. commit the contact state, update positions, rotations, strains and velocities.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from time import perf_counter

import numpy as np

from . import health
from .assembly import add_vector, gather
from .context import StepContext
from .contact.stage import ContactStage
from .errors import NumericalError, SceneError
from .integrators import make_integrator
from .scene.resolved import ResolvedScene
from .solvers import make_solver
from .state import DiscState
from .system import contact_system, fixed_system
from .timing import PhaseTimes
from .terms import Phase, Support, get_term, load_plugin


@dataclass
class StepStats:
    """What one step did and what its health monitors measured (summed or maximal over
    the sub-steps of a cut step)."""
    contact_iterations: int = 0
    solver_iterations: int = 0
    residual: float = 0.0          # largest relative linear-solve residual
    backward_error: float = 0.0    # largest normwise backward error of a linear solve
    candidates: int = 0
    closed: int = 0
    slipping: int = 0
    converged: bool = True         # the open-close iteration settled before its cap
    cuts: int = 0                  # step halvings done (health.step_cuts)
    penetration_ratio: float = 0.0     # largest pair overlap / smaller radius
    displacement_ratio: float = 0.0    # largest |translation increment| / radius
    energy_growth: float = 0.0     # (total - total at start) / largest energy seen; 0 if not checked

    def add_work(self, other: "StepStats") -> None:
        """Count the iterations of an attempt (also of one that failed and was cut)."""
        self.contact_iterations += other.contact_iterations
        self.solver_iterations += other.solver_iterations

    def merge(self, other: "StepStats") -> None:
        """Fold in an accepted (sub-)step."""
        self.add_work(other)
        self.residual = max(self.residual, other.residual)
        self.backward_error = max(self.backward_error, other.backward_error)
        self.penetration_ratio = max(self.penetration_ratio, other.penetration_ratio)
        self.displacement_ratio = max(self.displacement_ratio, other.displacement_ratio)
        self.converged &= other.converged
        self.candidates, self.closed, self.slipping = other.candidates, other.closed, other.slipping
        self.energy_growth = other.energy_growth


@dataclass
class _Snapshot:
    position: np.ndarray
    rotation: np.ndarray
    strain: np.ndarray
    rate: np.ndarray
    accel: np.ndarray
    time: float
    work_of_loads: float
    last_d: np.ndarray
    energy_scale: float
    contact: tuple | None


class _Failed(Exception):
    """Internal: a health check failed inside a (sub-)step."""

    def __init__(self, failure):
        super().__init__(failure.what)
        self.failure = failure


@dataclass
class ContactReport:
    pairs: np.ndarray          # (m, 2) disc ids
    normal_force: np.ndarray   # (m,) compression positive
    shear_force: np.ndarray    # (m,)
    state: np.ndarray          # (m,) "open" | "stick" | "slip"
    penetration: np.ndarray    # (m,) dn at the end of the last step

    def __len__(self) -> int:
        return int(self.pairs.shape[0])


def _count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise SceneError(f"{name}: must be a whole number >= 0; got {value!r}")
    return int(value)


class Model:
    def __init__(self, scene: ResolvedScene):
        self.scene = scene
        for spec in scene.plugins:
            load_plugin(spec)
        self.dt = float(scene.dt)
        self.steps_planned = int(scene.steps)
        self.integrator = make_integrator(scene.integrator)
        self.solver = make_solver(scene.solver.name, scene.solver.tolerance, scene.solver.max_iterations)
        self.state = self._initial_state(scene)
        self.time = 0.0
        self.step_count = 0
        self.work_of_loads = 0.0
        self.last_stats = StepStats()
        self.times = PhaseTimes()       # wall time per phase, summed over the steps run
        self._initial_position = self.state.position.copy()
        self._last_d = np.zeros((self.state.count, 4))     # the last step's increments
        self.step_terms, self.contact_terms = self._compose(scene)
        self.contact_stage = (ContactStage(self.contact_terms, scene.contact.detection, self.state.radius)
                              if self.contact_terms else None)
        if self.contact_stage is not None:
            self._initial_contacts()
            self._check_initial_overlap()
        if self.integrator.needs_initial_acceleration:
            self.state.accel = self._initial_acceleration()
        e = self.energy()
        self._energy0 = e["total"]
        self._energy_scale = max(health.energy_scale(e), np.finfo(float).tiny)

    # construction -------------------------------------------------------------------
    @classmethod
    def from_yaml(cls, path, assignments=()) -> "Model":
        """The model of a scene file; ``assignments`` are ``(dotted path, value)`` changes
        to it (``ddaframe run --set``), see ``ddaframe.scene.overrides``."""
        from .scene.build import build_scene_from_file
        scene = build_scene_from_file(Path(path), assignments)
        try:
            return cls(scene)
        except SceneError as exc:       # errors found while composing the terms
            raise type(exc)(f"{Path(path).name}: {exc}") from None

    @classmethod
    def from_dict(cls, data: dict, base_dir=None) -> "Model":
        from .scene.build import build_scene
        source = Path(base_dir) / "<dict>" if base_dir is not None else None
        return cls(build_scene(data, source=source))

    @staticmethod
    def _initial_state(scene: ResolvedScene) -> DiscState:
        d, mat = scene.discs, scene.materials
        length = scene.characteristic_length or float(np.mean(d.radius))
        rate = np.zeros((d.count, 4))
        rate[:, :2] = d.velocity
        rate[:, 2] = length * d.angular_velocity
        rate[:, 3] = length * d.strain_rate
        m = d.material
        return DiscState(position=d.center.astype(float).copy(), radius=d.radius.astype(float).copy(),
                         rotation=np.zeros(d.count), strain=d.strain.astype(float).copy(), rate=rate,
                         accel=np.zeros((d.count, 4)), density=mat.density[m], young=mat.young[m],
                         poisson=mat.poisson[m], viscosity=mat.viscosity[m], length=length,
                         material=m.copy(), group=d.group.copy())

    def _compose(self, scene: ResolvedScene):
        """Only the terms the scene needs."""
        s = self.state
        step_terms = [get_term("inertia")(), get_term("elastic")()]
        if np.any(s.viscosity > 0):
            step_terms.append(get_term("viscosity")())
        if scene.gravity is not None and np.any(scene.gravity != 0):
            step_terms.append(get_term("body_force")(gravity=scene.gravity))
        fs = scene.fixed_springs
        if fs.count:
            step_terms.append(get_term("fixed_spring")(
                fs.disc, s.reference_offset(fs.disc, fs.point), restoring=fs.restoring,
                stiffness=fs.stiffness, anchor=fs.point))
        pl = scene.point_loads
        if pl.count:
            step_terms.append(get_term("point_load")(
                pl.disc, s.reference_offset(pl.disc, pl.point), force=pl.force))
        contact_terms = []
        c = scene.contact
        if c is not None:
            normal_cls = get_term(c.normal.law, "contact.normal.law")
            if normal_cls.role != "normal":
                raise SceneError(f"contact.normal.law: term {c.normal.law!r} is a {normal_cls.role} term; "
                                 f"allowed: a normal contact law")
            contact_terms.append(normal_cls(stiffness=c.normal.stiffness, **c.normal.parameters))
            shear_cls = get_term(c.shear.law, "contact.shear.law") if c.shear is not None else None
            if shear_cls is not None and shear_cls.role != "shear":
                raise SceneError(f"contact.shear.law: term {c.shear.law!r} is a {shear_cls.role} term; "
                                 f"allowed: a tangential contact law")
            if shear_cls is not None and c.shear.friction:     # friction 0: no shear term
                ks = c.shear.stiffness if c.shear.stiffness is not None else c.normal.stiffness
                contact_terms.append(shear_cls(friction=c.shear.friction, stiffness=ks, **c.shear.parameters))
        for t in contact_terms:
            if t.phase is not Phase.ITERATION:
                raise SceneError(f"contact law {t.name!r} must be an iteration-phase pair term")
        return step_terms, contact_terms

    @property
    def active_terms(self) -> list[str]:
        return [t.name for t in self.step_terms + self.contact_terms]

    @property
    def terms(self) -> list:
        return self.step_terms + self.contact_terms

    def term(self, name: str):
        for t in self.terms:
            if t.name == name:
                return t
        return None

    def context(self, contacts=None, dt: float | None = None) -> StepContext:
        policy = self.scene.contact.detection.policy if self.scene.contact else "open_close"
        return StepContext(self.state, self.dt if dt is None else dt, self.integrator.beta,
                           self.integrator.gamma, contacts, policy)

    # time stepping ---------------------------------------------------------------------
    def run(self, steps: int | None = None, callback=None) -> "Model":
        """Run the scene's steps (or ``steps``); ``callback(model)`` after every step."""
        steps = self.steps_planned if steps is None else _count("steps", steps)
        for _ in range(steps):
            self._advance()
            if callback is not None:
                callback(self)
        return self

    def step(self, n: int = 1) -> "Model":
        """Advance ``n`` steps."""
        for _ in range(_count("n", n)):
            self._advance()
        return self

    def _advance(self) -> None:
        """One time step; on a failed health check cut it (if allowed) or stop cleanly."""
        start = self._snapshot()
        stats = StepStats()
        try:
            self._span(self.dt, 0, stats, start)
        except _Failed as failed:
            self._restore(start)
            raise failed.failure.stop(self.step_count + 1, self.time + self.dt, stats.cuts) from None
        self.step_count += 1
        self.time = self.step_count * self.dt
        self.last_stats = stats

    def _span(self, dt: float, depth: int, stats: "StepStats", snap: "_Snapshot | None" = None) -> None:
        """Advance by dt: one step, or (after a failure, within ``health.step_cuts``) two of dt/2.
        ``snap``: the state at the start of this span, when the caller already has it."""
        snap = self._snapshot() if snap is None else snap
        attempt = StepStats()          # health values of this attempt only
        try:
            self._substep(dt, attempt)
        except _Failed:
            stats.add_work(attempt)
            if depth >= self.scene.health.step_cuts:
                raise
            self._restore(snap)
            stats.cuts += 1
            self._span(0.5 * dt, depth + 1, stats)
            self._span(0.5 * dt, depth + 1, stats)
        else:
            stats.merge(attempt)

    def _substep(self, dt: float, stats: "StepStats") -> None:
        """Contact stage, assembly, solve (or explicit update), checks, commit."""
        s, times = self.state, self.times
        t0, measured0 = perf_counter(), times.measured()
        with times.phase("detection"):
            contacts = self.contact_stage.begin_step(s, dt) if self.contact_stage else None
        ctx = self.context(contacts, dt)
        if self.integrator.explicit:
            d, loads, accel = self._explicit(ctx, stats)
        else:
            with times.phase("assembly"):
                base, loads = fixed_system(s.count, self.step_terms, ctx)
            d, accel = self._iterate(ctx, base, stats), None
        stats.candidates = contacts.count if contacts is not None else 0
        failure = health.check_increments(d, self.scene.health, s, contacts, stats)
        if failure is not None:
            raise _Failed(failure)
        if contacts is not None:
            dl = contacts.local(d)
            for term in self.contact_terms:
                term.prepare(ctx)
                term.commit(ctx, dl)
            self.contact_stage.commit()
            stats.closed = int(np.count_nonzero(contacts.closed))
            stats.slipping = int(np.count_nonzero(contacts.state["slipping"]))
        for term, ents, f in loads:
            if term.does_work:
                self.work_of_loads += float(np.sum(f * gather(d, ents)))
        self._update_discs(d, dt, accel)
        if self.scene.health.max_energy_growth is not None:
            e = self.energy()
            self._energy_scale = max(self._energy_scale, health.energy_scale(e))
            stats.energy_growth = (e["total"] - self._energy0) / self._energy_scale
            failure = health.check_energy(stats.energy_growth, self.scene.health, s, d)
            if failure is not None:
                raise _Failed(failure)
        times.seconds["update"] += perf_counter() - t0 - (times.measured() - measured0)

    def _iterate(self, ctx, base, stats: StepStats) -> np.ndarray:
        """Solve the step, re-judging the contact states until they settle (open-close)."""
        n = self.state.count
        contacts = ctx.contacts
        has_contacts = bool(self.contact_terms) and contacts is not None and contacts.count > 0
        cap = self.scene.contact.detection.max_iterations if has_contacts else 1
        s = self.state           # warm start: the kinematic predictor dt V0 + dt^2/2 a0
        d = ctx.dt * s.rate + (0.5 * ctx.dt * ctx.dt) * s.accel
        if has_contacts and ctx.policy != "paper":
            # first trial states: those of the predicted motion (fewer open-close rounds);
            # the changes made here do not count towards the chattering lock
            self._judge(ctx, contacts.local(d))
            contacts.flips[...] = 0
        for it in range(1, cap + 1):
            with self.times.phase("assembly"):
                system = contact_system(base, self.contact_terms, ctx) if has_contacts else base
            try:
                with self.times.phase("solve"):
                    x, info = self.solver.solve(system, system.rhs.reshape(-1), d.reshape(-1))
            except NumericalError as exc:
                raise _Failed(health.Failure("solver", str(exc), float("nan"), None, "")) from None
            stats.contact_iterations += 1
            stats.solver_iterations += info.iterations
            stats.residual = max(stats.residual, info.residual)
            stats.backward_error = max(stats.backward_error, info.backward_error)
            d = x.reshape(n, 4)          # the same array object from here on (local() keeps it)
            if not has_contacts or not np.all(np.isfinite(d)):
                break
            changed = self._judge(ctx, contacts.local(d))
            if ctx.policy == "paper" or not changed:
                break
        else:
            stats.converged = False
        return d

    def _explicit(self, ctx, stats: StepStats):
        """Central differences: D from the start-of-step velocity and acceleration, the
        contact states judged once on that D, a1 = (F - K D) / (M S) of the non-inertial
        terms; K D is applied matrix-free, no system is solved."""
        s, n = self.state, self.state.count
        d = self.integrator.increments(s.rate, s.accel, ctx.dt)
        with self.times.phase("assembly"):
            system, loads = fixed_system(n, [t for t in self.step_terms if not t.inertial], ctx)
            contacts = ctx.contacts
            if contacts is not None and contacts.count:
                self._judge(ctx, contacts.local(d))
                system = contact_system(system, self.contact_terms, ctx)
        with self.times.phase("solve"):       # the explicit "solve": one product K D
            force = system.rhs.reshape(-1) - system.matvec(d.reshape(-1))
        stats.contact_iterations += 1
        return d, loads, force.reshape(n, 4) / s.mass_diagonal()

    def _update_discs(self, d: np.ndarray, dt: float, accel=None) -> None:
        """Accept the increments: positions, rotations, strains and velocities."""
        s = self.state
        if accel is None:
            s.rate, s.accel = self.integrator.update(d, s.rate, s.accel, dt)
        else:
            s.rate, s.accel = self.integrator.update(d, s.rate, s.accel, accel, dt)
        s.position += d[:, :2]
        s.rotation += d[:, 2] / s.length
        s.strain += d[:, 3] / s.length
        self._last_d = d
        self.time += dt

    def _snapshot(self) -> "_Snapshot":
        s = self.state
        stage = self.contact_stage
        return _Snapshot(s.position.copy(), s.rotation.copy(), s.strain.copy(), s.rate.copy(),
                         s.accel.copy(), self.time, self.work_of_loads, self._last_d,
                         self._energy_scale,
                         stage.snapshot() if stage is not None else None)

    def _restore(self, snap: "_Snapshot") -> None:
        s = self.state
        s.position[...] = snap.position
        s.rotation[...] = snap.rotation
        s.strain[...] = snap.strain
        s.rate, s.accel = snap.rate.copy(), snap.accel.copy()
        self.time, self.work_of_loads = snap.time, snap.work_of_loads
        self._last_d, self._energy_scale = snap.last_d, snap.energy_scale
        if snap.contact is not None:
            self.contact_stage.restore(snap.contact)

    def _judge(self, ctx, dl) -> bool:
        """Re-judge every contact law's trial state; True when anything changed."""
        changed = np.zeros(ctx.contacts.count, dtype=bool)
        for term in self.contact_terms:
            changed |= term.judge(ctx, dl)
            if term.role == "normal":
                term.prepare(ctx)
        ctx.contacts.flips += changed
        return bool(changed.any())

    def _initial_contacts(self) -> None:
        """Contacts of the initial state, committed with the normal force of any initial
        overlap (so that its energy is counted from the start)."""
        contacts = self.contact_stage.begin_step(self.state, self.dt)
        ctx = self.context(contacts)
        for term in self.contact_terms:
            term.prepare(ctx)
        contacts.state["normal_force"] = contacts.normal_force0
        self.contact_stage.commit()

    def _check_initial_overlap(self) -> None:
        """Refuse discs that overlap beyond ``health.max_initial_overlap`` at the start."""
        limit = self.scene.health.max_initial_overlap
        c = self.contact_stage.current
        if limit is None or c.count == 0:
            return
        r = self.state.radius
        ratio = c.geometry.dn0 / np.minimum(r[c.topology.i], r[c.topology.j])
        k = int(np.argmax(ratio))
        if ratio[k] > limit:
            i, j = int(c.topology.i[k]), int(c.topology.j[k])
            many = int(np.count_nonzero(ratio > limit))
            raise SceneError(
                f"discs: discs {i} and {j} overlap by {c.geometry.dn0[k]:.4g} m ({ratio[k]:.3g} of the "
                f"smaller radius) at the start" + (f", and {many - 1} more pairs" if many > 1 else "")
                + f"; allowed: at most health.max_initial_overlap = {limit:g} (null: not checked)")

    def _initial_acceleration(self) -> np.ndarray:
        """a0 = (M S)^-1 (forces of all non-inertial terms at the initial state)."""
        s = self.state
        contacts = self.contact_stage.current if self.contact_stage else None
        ctx = self.context(contacts)
        f = np.zeros((s.count, 4))
        for term in self.step_terms:
            if not term.inertial:
                add_vector(f, term.entities(ctx), term.blocks(ctx)[1])
        if contacts is not None and contacts.count:
            for term in self.contact_terms:
                term.prepare(ctx)
                add_vector(f, contacts.pairs, term.blocks(ctx)[1])
        # at D = 0 the K blocks contribute nothing: the loads F of the other terms (elastic
        # restoring force at eps0, gravity, springs, point loads, contacts) are the force
        return f / s.mass_diagonal()

    # results -------------------------------------------------------------------------
    def energy(self) -> dict:
        """Energies of the current state (units of force x length)."""
        s = self.state
        ctx = self.context(self.contact_stage.current if self.contact_stage else None)
        stored = {"strain": 0.0, "contact": 0.0, "spring": 0.0}
        for term in self.terms:
            if term.stored_energy_key is not None and (term.support is not Support.PAIR or ctx.contacts is not None):
                stored[term.stored_energy_key] += float(np.sum(term.stored_energy(ctx)))
        kinetic = 0.5 * float(np.sum(s.mass_diagonal() * s.rate**2))
        g = self.scene.gravity
        gravity = 0.0 if g is None else -float(np.sum(s.mass * ((s.position - self._initial_position) @ g)))
        total = kinetic + gravity + sum(stored.values()) - self.work_of_loads
        return {"kinetic": kinetic, **stored, "gravity": gravity, "work": self.work_of_loads,
                "total": total}

    @property
    def contacts(self) -> ContactReport:
        c = self.contact_stage.current if self.contact_stage else None
        if c is None:
            z = np.zeros(0)
            return ContactReport(np.zeros((0, 2), dtype=np.int64), z, z, np.zeros(0, dtype="<U5"), z)
        st = c.state.committed
        state = np.where(~st["closed"], "open", np.where(st["slipping"], "slip", "stick"))
        dl = gather(self._last_d, c.pairs)
        return ContactReport(c.pairs.copy(), st["normal_force"].copy(), st["shear_force"].copy(),
                             state, c.geometry.dn0 + c.normal_increment(dl))
