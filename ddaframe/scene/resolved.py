"""The resolved scene: plain arrays handed from the schema to the Model.

``build_scene`` (scene/build.py) turns a validated YAML/dict scene into a
``ResolvedScene``; the Model consumes only this. Disc ids are row indices in the
expanded list, in the order written.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Materials:
    names: tuple[str, ...]
    density: np.ndarray      # (nmat,) mass per unit area (unit thickness)
    young: np.ndarray        # (nmat,)
    poisson: np.ndarray      # (nmat,)
    viscosity: np.ndarray    # (nmat,) eta, force per unit area per unit velocity; 0 = none
    rigid: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))  # (nmat,) no strain unknown


@dataclass(frozen=True)
class Discs:
    center: np.ndarray            # (n, 2)
    radius: np.ndarray            # (n,) natural radius
    material: np.ndarray          # (n,) int index into Materials
    group: np.ndarray             # (n,) str (numpy unicode), "" when none
    velocity: np.ndarray          # (n, 2)
    angular_velocity: np.ndarray  # (n,)
    strain: np.ndarray            # (n,) initial uniform strain
    strain_rate: np.ndarray       # (n,)

    @property
    def count(self) -> int:
        return int(self.radius.shape[0])


@dataclass(frozen=True)
class Walls:
    """Wall segments (each polyline split into its segments, in order)."""
    names: tuple[str, ...] = ()   # (n_walls,)
    start: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))   # (S, 2) at t = 0
    end: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))     # (S, 2) at t = 0
    wall: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))      # (S,) wall of each segment
    material: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))  # (S,)
    #: (n_walls,) each wall's prescribed motion (``MotionSpec``) or None (at rest)
    motion: tuple = ()

    @property
    def count(self) -> int:
        """Number of segments."""
        return int(self.start.shape[0])


@dataclass(frozen=True)
class MotionSpec:
    """A prescribed translation in time: ``kind`` 'velocity' (m/s) or 'displacement' (m from
    the initial position), ``function`` a ``ddaframe.timefunctions.VectorFunction``."""
    kind: str
    function: object


@dataclass(frozen=True)
class PrescribedMotion:
    """Discs whose translation follows ``motion``; their rotation is held."""
    discs: np.ndarray            # (k,) int
    motion: MotionSpec


@dataclass(frozen=True)
class LawSpec:
    law: str                      # registry name of the term
    stiffness: float | None = None  # normal: kp; shear: ks (None -> normal stiffness)
    friction: float | None = None  # shear laws only
    parameters: dict = field(default_factory=dict)  # law-specific extras, checked


@dataclass(frozen=True)
class Detection:
    policy: str = "open_close"            # "open_close" | "paper"
    search_distance: float | None = None  # None -> automatic
    max_iterations: int = 20              # open-close iteration cap
    skin: float | None = None             # Verlet skin; None -> half the median radius


@dataclass(frozen=True)
class NewtonSpec:
    tolerance: float = 1e-8       # |K D - F|_max <= tolerance * max(|F|_max, |K D|_max)
    max_iterations: int = 60
    round_tolerance: float | None = None  # the same in open-close rounds (None: tolerance)


@dataclass(frozen=True)
class PairOverride:
    """The laws' parameters for the contacts between materials ``materials`` (indices)."""
    materials: tuple[int, int]
    slots: dict                   # slot -> {parameter: value}, checked


@dataclass(frozen=True)
class ContactSpec:
    """One law per slot (``ddaframe.terms.SLOTS``); None: the slot is empty."""
    normal: LawSpec
    shear: LawSpec | None
    detection: Detection
    damping: LawSpec | None = None
    rolling: LawSpec | None = None
    cohesion: LawSpec | None = None
    newton: NewtonSpec = NewtonSpec()
    pairs: tuple[PairOverride, ...] = ()


@dataclass(frozen=True)
class FixedSprings:
    disc: np.ndarray       # (k,) int
    point: np.ndarray      # (k, 2) absolute initial coordinates of the attached point
    stiffness: np.ndarray  # (k,)
    restoring: np.ndarray  # (k,) bool: True acts on total displacement, False on step increment

    @property
    def count(self) -> int:
        return int(self.disc.shape[0])


@dataclass(frozen=True)
class PointLoads:
    """Point loads. A constant force is a plain row of ``force``; a force varying in time is
    the ``timefunctions.VectorFunction`` in ``functions`` of its row in ``varying`` (its
    ``force`` row holds its value at t = 0)."""
    disc: np.ndarray   # (k,) int
    point: np.ndarray  # (k, 2) absolute initial coordinates
    force: np.ndarray  # (k, 2)
    varying: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))  # (m,) rows
    functions: tuple = ()  # (m,) VectorFunction of each row in ``varying``

    @property
    def count(self) -> int:
        return int(self.disc.shape[0])


@dataclass(frozen=True)
class SolverSpec:
    name: str = "auto"            # "auto" | "direct" | "cg"
    tolerance: float = 1e-10      # cg relative residual
    max_iterations: int = 1000    # cg


@dataclass(frozen=True)
class OutputSpec:
    every: int = 1                # history row every N steps
    history: bool = True
    final_state: bool = True
    series_every: int | None = None   # ParaView frame every N steps; None = no series


@dataclass(frozen=True)
class HealthSpec:
    """Thresholds of the health monitors (see schema.Health); None = not checked."""
    max_penetration_ratio: float | None = 1.0
    max_energy_growth: float | None = 0.5
    max_backward_error: float | None = 1e-6
    max_displacement_ratio: float | None = None
    stop_at_iteration_cap: bool = False
    max_initial_overlap: float | None = 0.01
    step_cuts: int = 0


@dataclass(frozen=True)
class ProbeSpec:
    """One measured quantity (see schema.Probe); disc indices already checked."""
    name: str
    kind: str                         # disc | contact_force | contact_duration | restitution | arrival_speed | energy_balance
    disc: int | None = None
    discs: tuple[int, int] | None = None
    field: str | None = None
    group: str | None = None          # contact_force: the discs measured (or disc)
    from_group: str | None = None     # contact_force: only contacts with these discs
    from_wall: str | None = None      # contact_force: only contacts with this wall
    component: str | None = None      # contact_force: x | y | magnitude
    reduce: str = "final"
    time: float | None = None
    reference: float | None = None
    reference_source: str = ""
    unit: str = ""


@dataclass(frozen=True)
class Stepping:
    """Error-controlled steps (``time.tolerance``): see ``ddaframe.stepsize``."""
    tolerance: float            # displacement error allowed at `end`, / smallest disc radius
    end: float                  # s
    dt_min: float               # s
    dt_max: float               # s (inf: only the output grid bounds the step)


@dataclass(frozen=True)
class ResolvedScene:
    dt: float
    steps: int                            # with a tolerance: round(end / dt), a guess
    gravity: np.ndarray | None            # (2,) or None when absent or zero
    characteristic_length: float | None
    materials: Materials
    discs: Discs
    contact: ContactSpec | None           # None: no contact laws at all
    fixed_springs: FixedSprings
    point_loads: PointLoads
    integrator: str = "shi"               # "shi" | "trapezoidal" | "central_difference"
    walls: Walls = Walls()
    prescribed_motion: tuple[PrescribedMotion, ...] = ()
    dynamics: float = 1.0                 # factor on the velocities carried into each step
    rho_infinity: float = 0.0             # generalized_alpha's spectral radius at w dt -> inf
    stepping: "Stepping | None" = None    # error-controlled steps; None: fixed dt
    solver: SolverSpec = SolverSpec()
    output: OutputSpec = OutputSpec()
    health: HealthSpec = HealthSpec()
    probes: tuple[ProbeSpec, ...] = ()
    plugins: tuple[str, ...] = ()         # module names or absolute .py paths
    #: the step terms the scene names (``terms:``), in its order: ((name, {parameter: value}), ...)
    terms: tuple[tuple[str, dict], ...] = ()
    source: Path | None = None            # the YAML file, when read from one
    raw: dict = field(default_factory=dict)  # the validated scene as a plain dict (with defaults)
    #: the files the scene reads (disc files, series frames, tables, plugin .py files): absolute
    #: path -> SHA-256 of the contents; with ``raw``, what makes a run the same run (resume, sweeps)
    input_files: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()           # valid but doubtful input, one line each

    def breakpoints(self) -> np.ndarray:
        """The times where a load's or a prescribed motion's time function has a kink or a
        jump (``TimeFunction.breakpoints``), sorted, each once: error-controlled steps end
        on them, as on the output times."""
        functions = list(self.point_loads.functions)
        functions += [m.motion.function for m in self.prescribed_motion]
        functions += [m.function for m in self.walls.motion if m is not None]
        return np.unique(np.concatenate([f.breakpoints for f in functions] + [np.zeros(0)]))
