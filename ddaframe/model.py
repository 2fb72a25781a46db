"""The Model: a scene's terms and contact stage, advanced in time.

A step (Shi's DDA):
1. the contact stage begins the step (``ddaframe.contact.stage``): candidate pairs from a
   Verlet list, the geometry all contact laws share, the carried contact state and each
   law's start-of-step trial state;
2. step-fixed terms (inertia, elastic, viscosity, body force, fixed springs, point loads)
   assembled once into the step's base system (``system.fixed_system``);
3. open-close iteration: base + the stage's contact blocks -> solve -> the stage has every
   law judge its trial state; repeat until nothing changes (policy ``open_close``) or
   once (``paper``);
4. the stage commits the contact state; positions, rotations, strains and velocities
   are updated.

What the Model is made of comes from ``ddaframe.composition``; its whole state is
``state_dict()`` (step cuts, checkpoints and resume all use it).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import composition, health, kernels
from .assembly import add_vector, gather
from .constraints import Kinematics
from .context import StepContext
from .contact.report import ContactReport
from .errors import NumericalError, SceneError
from .integrators import make_integrator, with_error_estimate
from .scene.resolved import ResolvedScene
from .solvers import make_solver
from .system import fixed_system
from .terms.base import STORED_ENERGY_KEYS
from .stepsize import MAX_ATTEMPTS
from .timing import PhaseTimes
from .terms import load_plugin


@dataclass
class StepStats:
    """What one step did and what its health monitors measured (summed or maximal over
    the sub-steps of a cut step)."""
    contact_iterations: int = 0
    solver_iterations: int = 0
    newton_iterations: int = 0     # re-linearised solves of nonlinear laws (not open-close rounds)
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
    dt: float = 0.0                # the step taken (error-controlled runs: as chosen)
    rejected: int = 0              # error-controlled runs: attempts redone shorter
    error_ratio: float = 0.0       # error-controlled runs: local error estimate / its share

    def add_work(self, other: "StepStats") -> None:
        """Count the iterations of an attempt (also of one that failed and was cut)."""
        self.contact_iterations += other.contact_iterations
        self.solver_iterations += other.solver_iterations
        self.newton_iterations += other.newton_iterations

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


class _Failed(Exception):
    """Internal: a health check failed inside a (sub-)step."""

    def __init__(self, failure):
        super().__init__(failure.what)
        self.failure = failure


_EPS = float(np.finfo(float).eps)


def _total(x) -> float:
    """The sum of x's entries (``kernels.total``: numpy's on short arrays, the compiled
    block sums on the pool on long ones; the energy check sums a few arrays every step)."""
    return kernels.active().total(x)


def _same(a: np.ndarray | None, b: np.ndarray | None) -> bool:
    """Both None, or equal arrays."""
    return (a is None and b is None) or (a is not None and b is not None and np.array_equal(a, b))


def _path_argument(name: str, value) -> Path:
    """A path argument of the API as a Path, or a one-line SceneError naming it (a raw
    TypeError of pathlib's before)."""
    import os
    if not isinstance(value, (str, os.PathLike)) or value == "":
        raise SceneError(f"{name}: {value!r} is not a path; allowed: a str or pathlib.Path naming a file "
                         f"or folder")
    return Path(value)


def _count(name: str, value) -> int:
    """A count of steps: a whole number from 0 to the scene's ``time.steps`` bound."""
    from .scene.schema import MAX_COUNT
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= MAX_COUNT:
        raise SceneError(f"{name}: must be a whole number >= 0 and <= {MAX_COUNT:.0e}; got {value!r}")
    return int(value)


class Model:
    def __init__(self, scene: ResolvedScene):
        self.scene = scene
        for spec in scene.plugins:
            load_plugin(spec)
        self.dt = float(scene.dt)
        self.steps_planned = int(scene.steps)
        self.integrator = make_integrator(scene.integrator, scene.rho_infinity)
        self.stepper = None            # error-controlled steps (time.tolerance), see stepsize
        self._grid_index: int | None = 0    # output-grid index of the time reached, if on it
        self._a0_used = None           # the start acceleration of the last step's update
        self._fixed_kept = {}          # what fixed_system reuses between steps (solver-like cache)
        self.state = composition.initial_state(scene)
        self.solver = make_solver(scene.solver.name, scene.solver.tolerance, scene.solver.max_iterations,
                                  self.state.mass)
        self.time = 0.0
        self.step_count = 0
        self.work_of_loads = 0.0
        #: accepted steps whose open-close iteration ended at its cap without settling (their
        #: contact states are the last round's; ``health.stop_at_iteration_cap`` stops instead)
        self.unsettled_steps = 0
        self.last_stats = StepStats()
        self.times = PhaseTimes()       # wall time per phase, summed over the steps run
        self._initial_position = self.state.position.copy()
        self._last_d = np.zeros((self.state.count, 4))     # the last step's increments
        self.step_terms = composition.step_terms(scene, self.state)
        self.contact_stage = composition.contact_stage(scene, self.state)
        if self.contact_stage is not None and self.integrator.opening_free:
            self.contact_stage.keep_start_forces = True
        if self.contact_stage is not None and self.integrator.energy_consistent:
            self.contact_stage.use_conserving()
        self.kinematics = Kinematics(scene, self.state)
        if self.integrator.explicit and scene.dynamics == 0.0:
            raise SceneError(f"integrator: dynamics 0 with {self.integrator.name}: its increments come from "
                             f"the start velocity and acceleration alone, which dynamics 0 sets to zero (no disc "
                             f"would move); allowed: dynamics > 0, or an implicit integrator for a quasi-static run")
        if self.contact_stage is not None:
            health.refuse_coincident_centres(self.state.position)
            contacts = self.contact_stage.initial(self.context())
            health.check_initial_overlap(contacts, self.state.radius, scene.health.max_initial_overlap)
        if scene.stepping is not None:
            if not self.integrator.has_error_estimate:
                raise SceneError(f"time.tolerance: {scene.stepping.tolerance!r} needs an error estimate, which "
                                 f"the {self.integrator.name} integrator has not (it damps no mode, and the estimate "
                                 f"of its undamped stiff oscillations asks for steps that resolve them, "
                                 f"docs/formulation.md §5.8); allowed: "
                                 f"{', '.join(with_error_estimate())}")
            from .stepsize import StepController, error_coefficients
            if scene.dynamics != 1.0 and error_coefficients(self.integrator)[1]:
                implicit = [n for n in with_error_estimate() if not make_integrator(n).explicit
                            and not error_coefficients(make_integrator(n))[1]]
                raise SceneError(f"time.tolerance: {scene.stepping.tolerance!r} with integrator.dynamics = "
                                 f"{scene.dynamics:g}: the {self.integrator.name} integrator's estimate is of its "
                                 f"velocity error, and a step that starts with its velocity scaled by dynamics "
                                 f"has a jump no step length makes small (every step went to dt_min); allowed: "
                                 f"dynamics 1, a fixed dt (quasi-static runs: docs/accuracy.md), or an implicit "
                                 f"integrator of second order ({', '.join(implicit)})")
            self.steps_planned = None      # the number follows from the error (a cap if set)
            out = scene.output
            grid = [k for k in (out.every if out.history else None, out.series_every) if k]   # (rows, frames)
            self.stepper = StepController.for_model(scene.stepping, self.integrator, self.dt,
                                                    self.state.radius, self.state.length, grid,
                                                    self.kinematics.prescribed, scene.breakpoints())
        if self.integrator.needs_initial_acceleration or self.stepper is not None:
            contacts = self.contact_stage.current if self.contact_stage else None
            self.state.accel = self._start_acceleration(self.context(contacts))   # (the error estimate uses a0)
        e = self.energy()
        self._energy0 = e["total"]
        self._energy_scale = max(health.energy_scale(e), np.finfo(float).tiny)

    # construction -------------------------------------------------------------------
    @classmethod
    def from_yaml(cls, path, assignments=()) -> "Model":
        """The model of a scene file; ``assignments`` are changes to it, ``(dotted path,
        value)`` pairs or ``"path=value"`` strings as ``ddaframe run --set`` takes them (see
        ``ddaframe.scene.overrides.as_pairs``)."""
        from .scene.build import build_scene_from_file
        path = _path_argument("from_yaml: path", path)
        scene = build_scene_from_file(path, assignments)
        try:
            return cls(scene)
        except SceneError as exc:       # errors found while composing the terms
            raise type(exc)(f"{Path(path).name}: {exc}") from None

    @classmethod
    def from_dict(cls, data: dict, base_dir=None, source=None) -> "Model":
        """A model of the scene mapping ``data``; files it names are relative to
        ``base_dir``; ``source``: the scene file it came from (its name prefixes errors; its
        folder is the base when ``base_dir`` is not given)."""
        from .scene.build import build_scene
        if source is not None:
            source = _path_argument("from_dict: source", source)
        elif base_dir is not None:
            source = _path_argument("from_dict: base_dir", base_dir) / "<dict>"
        return cls(build_scene(data, source=source))

    @property
    def contact_laws(self) -> list:
        """The contact laws, in the order the contact stage calls them."""
        return list(self.contact_stage.laws) if self.contact_stage is not None else []

    @property
    def terms(self) -> list:
        return self.step_terms + self.contact_laws

    @property
    def active_terms(self) -> list[str]:
        return [t.name for t in self.terms]

    def term(self, name: str):
        for t in self.terms:
            if t.name == name:
                return t
        return None

    def context(self, contacts=None, dt: float | None = None) -> StepContext:
        policy = self.scene.contact.detection.policy if self.scene.contact else "open_close"
        return StepContext(self.state, self.dt if dt is None else dt, self.integrator.beta,
                           self.integrator.gamma, contacts, policy, self.time, self.step_count,
                           self.integrator.alpha_m)

    # state ---------------------------------------------------------------------------
    #: the disc fields a step changes in place (copied by ``state_dict``), and those it
    #: replaces by new arrays and never changes in place (shared)
    _DISC_FIELDS_IN_PLACE = ("position", "rotation", "strain")
    _DISC_FIELDS_REPLACED = ("rate", "accel")

    def state_dict(self) -> dict:
        """Everything a step changes, as nested dicts of arrays and numbers: the one
        serialisation of the state (step cuts, checkpoints, resume). Arrays the model
        changes in place are copied; those it replaces (velocities and accelerations, the
        contact state, the last increments) are shared."""
        s = self.state
        discs = {k: kernels.active().copy(getattr(s, k)) for k in self._DISC_FIELDS_IN_PLACE}
        discs.update((k, getattr(s, k)) for k in self._DISC_FIELDS_REPLACED)
        sd = {"discs": discs,
              "initial_position": self._initial_position, "last_d": self._last_d,
              "time": self.time, "step": self.step_count, "work_of_loads": self.work_of_loads,
              "energy0": self._energy0, "energy_scale": self._energy_scale,
              "unsettled_steps": self.unsettled_steps,
              "last_stats": dict(vars(self.last_stats))}   # (the history row of a stop after a resume)
        if self.contact_stage is not None:
            sd["contacts"] = self.contact_stage.state_dict()
        if self.stepper is not None:
            sd["stepping"] = self.stepper.state_dict()
            sd["grid_index"] = self._grid_index
        solver = self.solver.state_dict()
        if solver:
            sd["solver"] = solver
        return sd

    #: the numbers of a ``state_dict()`` (beside its arrays and its stages' parts)
    _STATE_NUMBERS = ("time", "step", "work_of_loads", "energy0", "energy_scale")

    def load_state_dict(self, sd: dict, solver_memory: bool = True) -> None:
        """Back to a ``state_dict()`` of this model or of one built from the same scene.
        ``solver_memory`` False (a step redone after a failed attempt) keeps what the solver
        learned in that attempt (``solvers.AutoSolver``: which solve suits the system).
        A state that does not fit this model is a SceneError naming what differs, and the
        model is left as it was (``_state_problem``)."""
        problem = self._state_problem(sd)
        if problem is not None:
            raise SceneError(f"load_state_dict: {problem}; allowed: a state_dict() of a model "
                             f"built from the same scene")
        s = self.state
        for k in ("position", "rotation", "strain"):
            getattr(s, k)[...] = sd["discs"][k]
        s.rate, s.accel = np.array(sd["discs"]["rate"]), np.array(sd["discs"]["accel"])
        self._initial_position = np.array(sd["initial_position"])
        self._last_d = sd["last_d"]
        self.time, self.step_count = float(sd["time"]), int(sd["step"])
        self.work_of_loads, self._energy0 = float(sd["work_of_loads"]), float(sd["energy0"])
        self._energy_scale = float(sd["energy_scale"])
        self.unsettled_steps = int(sd.get("unsettled_steps", 0))      # (older checkpoints lack it)
        if "last_stats" in sd:                                         # (older checkpoints lack it)
            self.last_stats = StepStats(**sd["last_stats"])
        if self.contact_stage is not None:
            self.contact_stage.load_state_dict(sd["contacts"], s.count)
        if self.stepper is not None:
            self.stepper.load_state_dict(sd["stepping"])
            self._grid_index = sd.get("grid_index", self._grid_index)    # (older checkpoints lack it)
        if "solver" in sd and solver_memory:
            self.solver.load_state_dict(sd["solver"])

    def _state_problem(self, sd) -> str | None:
        """What makes ``sd`` not a ``state_dict()`` of a model of this scene, or None: a key
        missing, a number that is not one, a disc array of another shape (another disc
        count), a contact state or a step controller's state that this model has not, or
        lacking one it has."""
        if not isinstance(sd, dict):
            return f"the state is of type {type(sd).__name__}, not a mapping"
        absent = [k for k in ("discs", "initial_position", "last_d", *self._STATE_NUMBERS) if k not in sd]
        if absent:
            return f"the state has no {absent[0]!r}"
        for k in self._STATE_NUMBERS:
            if isinstance(sd[k], bool) or not isinstance(sd[k], (int, float, np.integer, np.floating)):
                return f"{k} is {sd[k]!r}, not a number"
        stats = sd.get("last_stats", {})
        if not isinstance(stats, dict) or not set(stats) <= set(StepStats.__dataclass_fields__):
            return f"last_stats is {stats!r}, not the counts of a step (StepStats)"
        unsettled = sd.get("unsettled_steps", 0)
        if isinstance(unsettled, bool) or not isinstance(unsettled, (int, np.integer)) or unsettled < 0:
            return f"unsettled_steps is {unsettled!r}, not a count"
        discs = sd["discs"]
        if not isinstance(discs, dict):
            return f"discs is of type {type(discs).__name__}, not a mapping of the disc arrays"
        fields = self._DISC_FIELDS_IN_PLACE + self._DISC_FIELDS_REPLACED
        arrays = {f"discs.{k}": (discs.get(k), getattr(self.state, k)) for k in fields}
        arrays.update(initial_position=(sd["initial_position"], self._initial_position),
                      last_d=(sd["last_d"], self._last_d))
        for name, (given, own) in arrays.items():
            if given is None:
                return f"the state has no {name!r}"
            if np.shape(given) != own.shape:
                return (f"{name} has shape {np.shape(given)}, this model's {own.shape} (it has "
                        f"{self.state.count} discs)")
            if not np.all(np.isfinite(given)):
                return f"{name} holds a value that is not finite"
        if ("contacts" in sd) != (self.contact_stage is not None):
            return ("the state has a contact state ('contacts'), this model has no contact laws"
                    if "contacts" in sd else
                    "the state has no contact state ('contacts'), this model has contact laws")
        if self.contact_stage is not None:
            problem = self.contact_stage.state_problem(sd["contacts"])
            if problem is not None:
                return problem
        if ("stepping" in sd) != (self.stepper is not None):
            return ("the state is of error-controlled steps ('stepping'), this model takes steps of "
                    "dt (no time.tolerance)" if "stepping" in sd else
                    "the state is of steps of dt (no 'stepping'), this model's steps are "
                    "error-controlled (time.tolerance)")
        return None

    # time stepping ---------------------------------------------------------------------
    @property
    def finished(self) -> bool:
        """The planned steps are done (error-controlled: the end time is reached, or the
        step cap ``steps_planned`` if one was set)."""
        if self.stepper is None:
            return self.step_count >= self.steps_planned
        capped = self.steps_planned is not None and self.step_count >= self.steps_planned
        return capped or self._at_end()

    def _at_end(self) -> bool:
        """An error-controlled run's time is at time.end (its steps land on it)."""
        return self.time >= self.scene.stepping.end * (1.0 - 1e-12)

    def on_grid(self, every: int) -> bool:
        """The time reached is a multiple of ``every`` steps of dt (the output grid): for
        steps of dt, the step count is a multiple of ``every``."""
        if isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1:
            raise SceneError(f"on_grid: every must be a whole number >= 1 (steps of dt); got {every!r}")
        if self.stepper is None:
            return self.step_count % every == 0
        return self._grid_index is not None and self._grid_index % every == 0

    def run(self, steps: int | None = None, callback=None) -> "Model":
        """Run to the end of the scene (or ``steps`` steps); ``callback(model)`` after every step."""
        if callback is not None and not callable(callback):
            raise SceneError(f"run: callback is {callback!r}, not callable; allowed: None or a "
                             f"function called as callback(model) after every step")
        if steps is None:
            while not self.finished:
                self._advance()
                if callback is not None:
                    callback(self)
            return self
        for _ in range(_count("steps", steps)):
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
        if self.stepper is not None:
            if self._at_end():
                raise SceneError(f"time.end: the error-controlled run is at its end, {self.scene.stepping.end:g} s, "
                                 f"and takes no step past it; allowed: a scene with a later time.end (fixed "
                                 f"steps go on past their count)")
            return self._advance_controlled()
        start = self.state_dict()
        stats = StepStats()
        try:
            self._span(self.dt, 0, stats, start)
        except _Failed as failed:
            self.load_state_dict(start, solver_memory=False)
            raise failed.failure.stop(self.step_count + 1, self.time + self.dt, stats.cuts) from None
        self.step_count += 1
        self.time = self.step_count * self.dt
        stats.dt = self.dt
        self.unsettled_steps += not stats.converged
        self.last_stats = stats

    def _advance_controlled(self) -> None:
        """One error-controlled step: tried at the controller's step (landing on the next
        output time), redone shorter while its error estimate exceeds its share or a
        health check fails (``stepsize``)."""
        c = self.stepper
        start = self.state_dict()
        stats, rejected = StepStats(), c.rejected
        while True:
            if stats.rejected >= MAX_ATTEMPTS:      # (none does: a guard against a loop)
                raise health.Failure("step_controller", f"the step controller rejected the step {stats.rejected} "
                                     f"times (last dt {c.dt:.3g} s)", float(stats.rejected), None, "",
                                     ).stop(self.step_count + 1, self.time + c.dt, 0)
            proposal = c.dt
            dt, landing, output = c.span(self.time, proposal)
            attempt = StepStats()
            try:        # no step cuts: the controller shortens the step instead
                self._span(dt, self.scene.health.step_cuts, attempt, start)
            except _Failed as failed:
                stats.add_work(attempt)
                retry = c.failed(dt)
                self.load_state_dict(start, solver_memory=False)
                if retry is None:
                    raise failed.failure.stop(self.step_count + 1, self.time + dt, stats.rejected,
                                              "rejected attempt") from None
            else:
                r = c.ratio(dt, self._a0_used, self.state.accel)
                ok, retry = c.judge(dt, r, attempt.displacement_ratio,
                                    proposal if landing is not None else None, self._event(dt, start))
                if ok:
                    break
                stats.add_work(attempt)
                kept = c.located, c.resume      # what this verdict set, not the start's
                self.load_state_dict(start, solver_memory=False)
                c.located, c.resume = kept
            c.dt = retry               # (after the state of the start is back)
            stats.rejected += 1
        stats.merge(attempt)
        stats.dt, stats.error_ratio = dt, r
        c.dt, c.rejected = retry, rejected + stats.rejected
        c.accepted += 1
        self.step_count += 1
        if landing is not None:        # exactly on the output time (or stop)
            self.time = landing
        self._grid_index = int(round(landing / self.dt)) if output else None
        self.unsettled_steps += not stats.converged
        self.last_stats = stats

    def _event(self, dt: float, start: dict) -> float | None:
        """The step to redo the step just taken (of dt from ``start``) with, to end at a
        contact event (``stepsize``, "Slip stops"), or None."""
        stage = self.contact_stage
        if stage is None or stage.current is None or not stage.current.count:
            return None
        events = stage.events(self.context(stage.current, dt), start["discs"]["rate"],
                              self._a0_used, self.state.rate)
        return self.stepper.locate(events, stage.current.pairs, self.state.count, dt)

    def _span(self, dt: float, depth: int, stats: "StepStats", start: dict | None = None) -> None:
        """Advance by dt: one step, or (after a failure, within ``health.step_cuts``) two of dt/2.
        ``start``: the state at the start of this span, when the caller already has it."""
        start = self.state_dict() if start is None else start
        attempt = StepStats()          # health values of this attempt only
        try:
            self._substep(dt, attempt)
        except _Failed:
            stats.add_work(attempt)
            if depth >= self.scene.health.step_cuts:
                raise
            self.load_state_dict(start, solver_memory=False)
            stats.cuts += 1
            self._span(0.5 * dt, depth + 1, stats)
            self._span(0.5 * dt, depth + 1, stats)
        else:
            stats.merge(attempt)

    def _carry_dynamics(self) -> None:
        """Shi's dynamic ratio on what a step carries over (0: each step from rest): the
        velocities and accelerations times ``dynamics``, at the start of every solved step."""
        if self.scene.dynamics != 1.0:
            s = self.state
            s.rate = s.rate * self.scene.dynamics
            s.accel = s.accel * self.scene.dynamics

    def _substep(self, dt: float, stats: "StepStats") -> None:
        """Contact stage, assembly, solve (or explicit update), checks, commit."""
        s, times, stage = self.state, self.times, self.contact_stage
        mark = times.start()
        self._carry_dynamics()
        ctx = self.context(None, dt)
        start_time = self.time
        with times.phase("detection"):
            contacts = stage.begin_step(ctx) if stage is not None else None
        if self.integrator.energy_consistent:     # a0: the force of the start state (§5.8)
            s.accel = self._start_acceleration(ctx, self.scene.dynamics)
        walls = stage.wall_increments if stage is not None else None
        constraint = self.kinematics.step(start_time, start_time + dt, walls)
        start_reactions = None          # the prescribed unknowns' reactions at the start
        if constraint is not None and constraint.moves and self.integrator.averages_loads:
            start_reactions = constraint.start_reactions(self._forces(ctx, constraint.bodies))
        if self.integrator.explicit:
            d, loads, accel, system = self._explicit(ctx, stats, constraint)
        else:
            with times.phase("assembly"):
                base, loads = fixed_system(s.count, self.step_terms, ctx, self._fixed_kept)
            (d, system), accel = self._iterate(ctx, base, stats, constraint), None
        stats.candidates = contacts.count if contacts is not None else 0
        failure = health.check_increments(d, self.scene.health, s, contacts, stats)
        if failure is not None:
            raise _Failed(failure)
        if contacts is not None:
            stage.commit(ctx, d)
            stats.closed = int(np.count_nonzero(stage.closed))
            slipping = stage.outputs(ctx).get("slipping")
            stats.slipping = int(np.count_nonzero(slipping)) if slipping is not None else 0
        # the loads that do work, with the load each does it with over the step (at the
        # start positions: before the update moves the discs)
        working = [(ents, f, self._working_load(term, ctx, f)) for term, ents, f in loads if term.does_work]
        explicit = self.integrator.explicit
        if working and not explicit:
            self.work_of_loads += self._load_work(working, d, constraint, d)
        if constraint is not None and constraint.moves:      # moving walls and discs put work in too
            inertial = None if explicit else self._inertial_reactions(ctx, d, loads)
            self.work_of_loads += constraint.work(system, d, inertial, start_reactions)
        rate0 = s.rate
        self._update_discs(d, dt, accel)
        if working and explicit:
            self.work_of_loads += self._load_work(working, d, constraint, 0.5 * dt * (rate0 + s.rate))
        if self.kinematics.active:
            self.kinematics.set_rates(s, start_time, start_time + dt)
            if self.kinematics.motions:
                self.work_of_loads += self.kinematics.kinetic_change(s.mass_diagonal(), rate0, s.rate)
        if self.scene.health.max_energy_growth is not None:
            e = self.energy()
            self._energy_scale = max(self._energy_scale, health.energy_scale(e))
            stats.energy_growth = (e["total"] - self._energy0) / self._energy_scale
            failure = health.check_energy(stats.energy_growth, self.scene.health, s, d)
            if failure is not None:
                raise _Failed(failure)
        times.add_rest("update", mark)

    def _working_load(self, term, ctx, f: np.ndarray) -> np.ndarray:
        """The load a term does its work with over the step, of its step load f = F(t + dt):
        the mean (F(t) + F(t + dt)) / 2 where the scheme averages the loads
        (``averages_loads``: every scheme but ``shi``) and the load varies in time
        (``Term.varies_in_time``), else F(t + dt) (docs/formulation.md §4.2)."""
        if not (self.integrator.averages_loads and term.varies_in_time):
            return f
        return 0.5 * (term.start_force(ctx) + f)

    def _load_work(self, working, d: np.ndarray, constraint, travel: np.ndarray) -> float:
        """The work of the step's loads ``working``, [(entities, F(t + dt), working load)], the
        scheme's own: on the free unknowns the working load times ``travel`` (D; under
        central differences dt (V0 + V1) / 2); on the unknowns ``constraint`` prescribes
        the working load times D, which their reaction (``Constraint.work``, from the
        step's right-hand side, averaged as the loads are) cancels."""
        held = None if constraint is None else constraint.held
        if held is not None:
            travel, imposed = np.where(held, 0.0, travel), np.where(held, d, 0.0)
        work = 0.0
        for ents, f, load in working:
            work += _total(load * gather(travel, ents))
            if held is not None:
                work += _total(load * gather(imposed, ents))
        return work

    def _inertial_reactions(self, ctx, d: np.ndarray, loads) -> np.ndarray:
        """(n, 4) K D - F of the step's inertia terms at the increments d (their F from
        ``loads``, [(term, entities, F)] of ``fixed_system``)."""
        r = np.zeros_like(d)
        for term, ents, f in loads:
            if term.inertial:
                kd, _ = term.diagonal_blocks(ctx)
                add_vector(r, ents, kd.reshape(f.shape) * gather(d, ents).reshape(f.shape) - f)
        return r

    def _iterate(self, ctx, base, stats: StepStats, constraint=None) -> np.ndarray:
        """Solve the step, re-judging the contact states until they settle (open-close).
        ``constraint``: the step's prescribed unknowns (``constraints.Constraint``), or None."""
        stage, contacts = self.contact_stage, ctx.contacts
        has_contacts = contacts is not None and contacts.count > 0
        cap = self.scene.contact.detection.max_iterations if has_contacts else 1
        s = self.state           # warm start: the kinematic predictor dt V0 + dt^2/2 a0
        d = kernels.active().predicted_increments(s.rate, s.accel, ctx.dt)
        reduce = (lambda system: system) if constraint is None else constraint.reduce
        if constraint is not None:
            d = constraint.impose(d)
        newton = has_contacts and stage.nonlinear
        loose = None              # Newton's tolerance in rounds that still change states
        if newton:
            spec = self.scene.contact.newton      # (round_tolerance = tolerance: as none)
            rt = spec.round_tolerance
            loose = rt if rt is not None and rt > spec.tolerance else None
        opening_free = has_contacts and self.integrator.opening_free
        a0, start_base, opened = s.accel, base, None
        if newton:                 # nonlinear laws linearise at the predicted motion first
            stage.linearise(ctx, contacts.local(d))
        if has_contacts and ctx.policy != "paper":
            stage.predict(ctx, contacts.local(d))
        for it in range(1, cap + 1):
            if opening_free:            # the opening contacts' start forces out of a0
                f = stage.opening_forces(ctx)
                if not _same(f, opened):
                    opened = f
                    base = self._without_opening(ctx, start_base, a0, f)
            with self.times.phase("assembly"):
                system = reduce(stage.system(base, ctx) if has_contacts else base)
            d = self._solve(system, d, stats)
            stats.contact_iterations += 1
            spent = stats.newton_iterations
            finite = kernels.active().all_finite(d)
            if newton and finite:
                d = self._newton(ctx, base, d, stats, reduce, loose)
                finite = kernels.active().all_finite(d)
            if not has_contacts or not finite:
                break
            changed = stage.judge(ctx, contacts.local(d))
            if not changed and loose is not None:   # converge the settled round, judge again
                d = self._newton(ctx, base, d, stats, reduce, spent=stats.newton_iterations - spent)
                changed = np.all(np.isfinite(d)) and stage.judge(ctx, contacts.local(d))
            if ctx.policy == "paper" or not changed:
                break
        else:
            stats.converged = False
        return d, system

    def _without_opening(self, ctx, base, a0: np.ndarray, forces: np.ndarray | None):
        """``base`` with the start acceleration a0 less the share of ``forces`` (n, 4), the
        start forces of the contacts that open in the trial state (None: none open): their
        share of the algorithmic acceleration is f / ((1 - alpha_m) M S) (docs/formulation.md
        §5.6). Sets the state's a0 to it (the update uses the same a0)."""
        s = self.state
        m = s.mass_diagonal()
        s.accel = a0 if forces is None else a0 - forces / ((1.0 - ctx.alpha_m) * m)
        return replace(base, rhs=base.rhs + self.integrator.accel_coefficient * m * (s.accel - a0))

    def _solve(self, system, d: np.ndarray, stats: StepStats) -> np.ndarray:
        """One linear solve of ``system`` (warm-started at d): the new increments (n, 4)."""
        try:
            with self.times.phase("solve"):
                x, info = self.solver.solve(system, system.rhs.reshape(-1), system.restrict(d))
        except NumericalError as exc:
            raise _Failed(health.Failure("solver", str(exc), float("nan"), None, "")) from None
        stats.solver_iterations += info.iterations
        stats.residual = max(stats.residual, info.residual)
        stats.backward_error = max(stats.backward_error, info.backward_error)
        return system.expand(x)    # the same array object from here on (local() keeps it)

    def _residual(self, ctx, base, fixed, d: np.ndarray, reduce):
        """The step system linearised at d and its convergence measure: (system, the largest
        entry of the gradient K(d) d - F(d), the contact forces' scale, the round-off floor)."""
        stage, contacts = self.contact_stage, ctx.contacts
        with self.times.phase("assembly"):
            stage.linearise(ctx, contacts.local(d))
            system = reduce(stage.system(base, ctx))
            x = system.restrict(d)
            kd, f = system.matvec(x), system.rhs.reshape(-1)
            gradient = float(np.abs(kd - f).max(initial=0.0))
            # measured against the contact forces (the inertia's K D and F, far larger,
            # would hide an unconverged contact force)
            scale = max(float(np.abs(f - fixed.rhs.reshape(-1)).max(initial=0.0)),
                        float(np.abs(kd - fixed.matvec(x)).max(initial=0.0)))
            # ... or at what the linear solves resolve of the whole system (the solver's
            # relative tolerance, round-off for a direct solve; no contact force left)
            resolved = max(10.0 * self.scene.solver.tolerance, 64 * _EPS)
            floor = resolved * max(float(np.abs(f).max(initial=0.0)), float(np.abs(kd).max(initial=0.0)))
        return system, gradient, scale, floor

    @staticmethod
    def _stalled(gradient: float, best: float, d: np.ndarray, last: np.ndarray) -> bool:
        """At the round-off floor: the gradient is no longer falling (above half the best one
        so far) and the update moved d by less than 1e-6 of it. A very stiff contact's
        round-off, of |K| |d|, can stay above the floor, which is of |K d|: the conserving
        integrator's springs of kp / E = 1e10 to 1e12 at dt 1e-3 cycle between two d 7e-8
        apart with gradients 1e-6 to 3e-5 of the contact forces (the stability campaign's map)."""
        return gradient >= 0.5 * best and Model._near(d, last)

    #: how many earlier Newton iterates a new one is compared with (cycles up to this period)
    CYCLE_MEMORY = 8

    @staticmethod
    def _near(d: np.ndarray, other: np.ndarray) -> bool:
        """d and ``other`` differ by at most 1e-6 of d's largest entry."""
        return np.abs(d - other).max(initial=0.0) <= 1e-6 * np.abs(d).max(initial=0.0)

    def _newton(self, ctx, base, d: np.ndarray, stats: StepStats, reduce=lambda system: system,
                tolerance: float | None = None, spent: int = 0) -> np.ndarray:
        """Newton on the total energy at fixed contact states: re-linearise the nonlinear laws
        at d and solve again until the largest entry of the gradient K(d) d - F(d) is below
        ``tolerance`` (default ``contact.newton.tolerance``) times the largest contact force
        entry (docs/formulation.md §6.5). The linear terms' blocks are exact, so each solve is
        a Newton step of the whole system. ``spent``: iterations this round has already taken
        (``contact.newton.max_iterations`` caps the round's total).

        An iterate back at one of the last ``CYCLE_MEMORY`` iterates (within the stall rule's
        1e-6 of it) while farther than that from the last one is a cycle that Newton, a
        function of d, would repeat to the cap, exactly or to round-off: the next iterate is
        then the mean of the cycle's iterates (for a 2-cycle, the midpoint of the two). Met
        where closing contacts at kp / E = 1e12 alternate between branches (§6.5); a run
        that converges without it never meets one, so it changes nothing else."""
        spec = self.scene.contact.newton
        tolerance = spec.tolerance if tolerance is None else tolerance
        fixed = reduce(base)          # the step-fixed part alone, for the contact forces' scale
        best, last = float("inf"), None
        earlier: list[np.ndarray] = []     # the last iterates before d, oldest first
        for k in range(spent, spec.max_iterations + 1):
            system, gradient, scale, floor = self._residual(ctx, base, fixed, d, reduce)
            if (gradient <= max(tolerance * scale, floor) or not np.isfinite(gradient)
                    or (last is not None and self._stalled(gradient, best, d, last))):
                return d
            if k == spec.max_iterations:
                break
            new = self._solve(system, d, stats)
            stats.newton_iterations += 1
            if not self._near(new, d):
                for back, x in enumerate(reversed(earlier)):
                    if self._near(new, x):          # a cycle: new, ..., d; go to its mean
                        new = np.mean(earlier[len(earlier) - back - 1:] + [d], axis=0)
                        break
            earlier = (earlier + [d])[-self.CYCLE_MEMORY:]
            best, last, d = min(best, gradient), d, new
        raise _Failed(health.Failure(
            "newton", f"Newton did not converge in {spec.max_iterations} iterations (gradient "
            f"{gradient:.3g} of {scale:.3g})", gradient / scale if scale else float("inf"),
            spec.max_iterations, "contact.newton.max_iterations"))

    def _explicit(self, ctx, stats: StepStats, constraint=None):
        """Central differences: D from the start-of-step velocity and acceleration, the
        contact states judged once on that D, a1 = (F - K D) / (M S) of the non-inertial
        terms; K D is applied matrix-free, no system is solved. Prescribed unknowns take
        their values (their acceleration is not used)."""
        s, n = self.state, self.state.count
        d = self.integrator.increments(s.rate, s.accel, ctx.dt)
        if constraint is not None:
            d = constraint.impose(d)
        with self.times.phase("assembly"):
            system, loads = fixed_system(n, [t for t in self.step_terms if not t.inertial], ctx)
            contacts = ctx.contacts
            if contacts is not None and contacts.count:
                if self.contact_stage.nonlinear:     # F - K D is then the force at D exactly
                    self.contact_stage.linearise(ctx, contacts.local(d))
                self.contact_stage.judge(ctx, contacts.local(d))
                system = self.contact_stage.system(system, ctx)
        with self.times.phase("solve"):       # the explicit "solve": one product K D
            x = d.reshape(-1) if system.n == n else constraint.full(d)     # walls: bodies n..
            force = (system.rhs.reshape(-1) - system.matvec(x))[:4 * n]
        stats.contact_iterations += 1
        return d, loads, force.reshape(n, 4) / s.mass_diagonal(), system

    def _update_discs(self, d: np.ndarray, dt: float, accel=None) -> None:
        """Accept the increments: positions, rotations, strains and velocities."""
        s = self.state
        self._a0_used = s.accel
        if accel is None:
            s.rate, s.accel = self.integrator.update(d, s.rate, s.accel, dt)
        else:
            s.rate, s.accel = self.integrator.update(d, s.rate, s.accel, accel, dt)
        kernels.active().advance_discs(s.position, s.rotation, s.strain, d, s.length)
        self._last_d = d
        self.time += dt

    def _start_acceleration(self, ctx, scale: float = 1.0) -> np.ndarray:
        """a0 = scale (M S)^-1 (forces of all non-inertial terms in the start state of the
        step ``ctx``), 0 on the unknowns the scene prescribes (as ``set_rates`` leaves them
        after every step: their reaction would otherwise hold M S a0)."""
        a = self._forces(ctx) * (scale / self.state.mass_diagonal())
        a.reshape(-1)[self.kinematics.prescribed] = 0.0
        return a

    def _forces(self, ctx, bodies: int | None = None) -> np.ndarray:
        """(n, 4) the forces of all non-inertial terms and the contact laws at D = 0 of the
        step ``ctx`` (its contacts as begun): at D = 0 the K blocks contribute nothing, so
        the loads F of the other terms (elastic restoring force at eps0, gravity, springs,
        point loads, contacts) are the force; a load varying in time at the step's start
        time, not at its end as in the step's system (``Term.start_force``). With
        ``bodies`` (> n): (bodies, 4), the wall segments' rows holding the contacts'
        forces on them."""
        f = np.zeros((self.state.count if bodies is None else bodies, 4))
        for term in self.step_terms:
            if not term.inertial:
                add_vector(f, term.entities(ctx), term.start_force(ctx))
        if ctx.contacts is not None:
            self.contact_stage.start_forces(ctx, f)
        return f

    def unbalanced_forces(self) -> np.ndarray:
        """(n, 4) the net generalised force on each disc in the current state, without the
        inertia: the force and moment of gravity, loads, springs, the disc's own strain and
        every contact law, as the next step would begin them (the contact geometry of the
        current positions, the committed contact history). Columns: force x, force y,
        moment / l, strain force / l (the unknowns' work conjugates, l = the disc's length
        scale), so ``np.hypot(f[:, 0], f[:, 1])`` is the out-of-balance force of a
        quasi-static relaxation. The unknowns the scene prescribes (a rigid disc's strain, a
        prescribed motion's translation and rotation) are 0: what acts on them is held by
        the constraint's reaction, not left unbalanced. Changes nothing: the state is
        restored afterwards."""
        start = self.state_dict()
        try:
            self._carry_dynamics()              # as the next step begins (a drag's velocity)
            ctx = self.context(None, self.dt)
            if self.contact_stage is not None:
                ctx = self.context(self.contact_stage.begin_step(ctx), self.dt)
            f = self._forces(ctx)
        finally:
            self.load_state_dict(start)
        f.reshape(-1)[self.kinematics.prescribed] = 0.0
        return f

    # results -------------------------------------------------------------------------
    def energy(self) -> dict:
        """Energies of the current state (units of force x length)."""
        s, stage = self.state, self.contact_stage
        ctx = self.context(stage.current if stage else None)
        stored = dict.fromkeys(STORED_ENERGY_KEYS, 0.0)
        for term in self.step_terms:
            if term.stored_energy_key is not None:
                stored[term.stored_energy_key] += _total(term.stored_energy(ctx))
        if ctx.contacts is not None:
            for key, value in stage.stored_energies(ctx).items():
                stored[key] += value
        kinetic = 0.5 * _total(kernels.active().kinetic_terms(s.mass_diagonal(), s.rate))
        g = self.scene.gravity
        gravity = 0.0 if g is None else kernels.active().gravity_energy(s.mass, s.position,
                                                                        self._initial_position, g)
        total = kinetic + gravity + sum(stored.values()) - self.work_of_loads
        return {"kinetic": kinetic, **stored, "gravity": gravity, "work": self.work_of_loads,
                "total": total}

    @property
    def contacts(self) -> ContactReport:
        stage = self.contact_stage
        if stage is None or stage.current is None:
            return ContactReport.empty()
        return stage.report(self.context(stage.current), self._last_d)
