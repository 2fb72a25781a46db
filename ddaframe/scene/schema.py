"""Pydantic models of the YAML scene.

The models only check the *shape* of a scene: key names, types and ranges.
Cross references (material names, groups, disc indices) and the expansion of
disc generators are done afterwards by ``ddaframe.scene.build``.

Units follow the paper (Koike & Mikami 2000): t, m, s, kN. Hence density is in
t/m^3 (the paper's unit weight), Young's modulus in kN/m^2, spring stiffness in
kN/m, force in kN, velocity in m/s.

Every model is strict: unknown keys are errors, numbers must be finite, a
bool or a string is never accepted where a number is expected (an int is
accepted where a float is expected).
"""
from __future__ import annotations

import math
from typing import Annotated, Any, Literal, Union

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    PlainValidator,
    Tag,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

#: Error type used for the scene's own rules; its ``ctx`` may carry ``allowed``.
RULE_ERROR = "scene_rule"


def rule_error(message: str, allowed: str) -> PydanticCustomError:
    """A validation error for a scene rule, with the text of what is allowed."""
    return PydanticCustomError(RULE_ERROR, message, {"allowed": allowed})


def unit(symbol: str) -> dict[str, str]:
    """Metadata of a numeric key: its unit, listed in docs/scene-reference.md.

    Use as ``Field(..., json_schema_extra=unit("kN/m"))``; ``"-"`` for a dimensionless number
    (a ratio, a count, an index), ``"steps"`` for a number of time steps.
    """
    return {"unit": symbol}


class StrictModel(BaseModel):
    """Base of all scene models: strict types, no extra keys, finite numbers."""

    model_config = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False)


# --------------------------------------------------------------------------- types

Vec2 = Annotated[list[float], Field(min_length=2, max_length=2)]
"""A 2-vector written as a YAML list ``[x, y]`` of finite numbers."""


def _check_parameter(value: Any) -> Any:
    """Accept a finite number or a string as a free law parameter."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise rule_error("must be a number or a string", "finite number or string")
    if isinstance(value, float) and not math.isfinite(value):
        raise rule_error("must be a finite number", "finite number or string")
    return value


ParameterValue = Annotated[
    Union[float, int, str],
    PlainValidator(_check_parameter, json_schema_input_type=Union[float, str]),
]
"""A law-specific parameter as written: a finite number (a string is let through here so that
the scene builder can refuse it with the range the law declares)."""


# --------------------------------------------------------------------------- time


class Time(StrictModel):
    """Time stepping: the step ``dt`` and either ``steps`` or ``end``."""

    dt: float = Field(
        ge=1e-12, description="Time step in s (at least 1e-12 s: with 20 step cuts a step stays "
        "above 1e-18 s, so dt^2 in the inertia term stays a normal number).",
        json_schema_extra=unit("s"))
    steps: int | None = Field(
        default=None, ge=0, description="Number of steps (give this or `end`).",
        json_schema_extra=unit("steps"),
    )
    end: float | None = Field(
        default=None,
        gt=0,
        description="End time in s (give this or `steps`); steps = round(end / dt).",
        json_schema_extra=unit("s"),
    )

    @model_validator(mode="after")
    def _one_of_steps_or_end(self) -> "Time":
        if (self.steps is None) == (self.end is None):
            raise rule_error(
                "give exactly one of 'steps' or 'end'",
                "steps (integer >= 0) or end (number > 0, in s), not both",
            )
        return self


# ---------------------------------------------------------------------- materials


class Material(StrictModel):
    """Elastic properties of a disc material."""

    density: float = Field(
        gt=0, description="Density (unit weight) in t/m^3.",
        json_schema_extra=unit("t/m^3"),
    )
    young: float = Field(gt=0, description="Young's modulus E in kN/m^2.", json_schema_extra=unit("kN/m^2"))
    poisson: float = Field(gt=-1, lt=1, description="Poisson's ratio nu.", json_schema_extra=unit("-"))
    viscosity: float = Field(
        default=0.0,
        ge=0,
        description="Viscosity eta in kN s/m^3 (force per unit area per unit velocity); 0 = none.",
        json_schema_extra=unit("kN s/m^3"),
    )


# -------------------------------------------------------------------------- discs


class Disc(StrictModel):
    """One explicit disc."""

    center: Vec2 = Field(description="Centre [x, y] in m.", json_schema_extra=unit("m"))
    radius: float = Field(gt=0, description="Natural radius in m.", json_schema_extra=unit("m"))
    material: str = Field(description="Name of a material in `materials`.")
    velocity: Vec2 = Field(
        default=[0.0, 0.0], description="Initial velocity [vx, vy] in m/s.",
        json_schema_extra=unit("m/s"),
    )
    angular_velocity: float = Field(
        default=0.0, description="Initial angular velocity in rad/s.",
        json_schema_extra=unit("rad/s"),
    )
    strain: float = Field(
        default=0.0, gt=-1, description="Initial uniform strain (dimensionless).",
        json_schema_extra=unit("-"),
    )
    strain_rate: float = Field(
        default=0.0, description="Initial uniform strain rate in 1/s.",
        json_schema_extra=unit("1/s"),
    )
    group: str = Field(default="", description="Group name, used to select discs; '' = none.")


class _GeneratorBase(StrictModel):
    """Keys shared by the disc generators."""

    radius: float = Field(gt=0, description="Radius of every disc in m.", json_schema_extra=unit("m"))
    material: str = Field(description="Name of a material in `materials`.")
    group: str = Field(default="", description="Group name of every disc; '' = none.")
    spacing: float | None = Field(
        default=None, gt=0, description="Centre distance in m; default 2 * radius (touching).",
        json_schema_extra=unit("m"),
    )
    velocity: Vec2 = Field(
        default=[0.0, 0.0], description="Initial velocity [vx, vy] in m/s.",
        json_schema_extra=unit("m/s"),
    )


class SquareLattice(_GeneratorBase):
    """Rows x columns of discs on a square grid, ordered row by row from the bottom."""

    origin: Vec2 = Field(
        description="Centre [x, y] of the bottom-left disc in m.",
        json_schema_extra=unit("m"),
    )
    rows: int = Field(ge=1, description="Number of rows.", json_schema_extra=unit("-"))
    columns: int = Field(ge=1, description="Number of columns.", json_schema_extra=unit("-"))


class Hexagonal(_GeneratorBase):
    """Hexagonal close packing, ordered row by row from the bottom, left to right.

    Row k has its centres at y = origin.y + k * spacing * sqrt(3) / 2; odd rows
    are shifted right by spacing / 2.
    """

    origin: Vec2 = Field(
        description="Centre [x, y] of the bottom-left disc in m.",
        json_schema_extra=unit("m"),
    )
    rows: int = Field(ge=1, description="Number of rows.", json_schema_extra=unit("-"))
    columns: int = Field(
        ge=1, description="Number of discs in the even rows (row 0 is the bottom).",
        json_schema_extra=unit("-"),
    )
    alternate: Literal["shorter", "same"] = Field(
        default="shorter",
        description="Odd rows have columns - 1 discs ('shorter') or columns discs ('same').",
    )


class Row(_GeneratorBase):
    """A straight row of discs."""

    start: Vec2 = Field(description="Centre [x, y] of the first disc in m.", json_schema_extra=unit("m"))
    count: int = Field(ge=1, description="Number of discs.", json_schema_extra=unit("-"))
    direction: Vec2 = Field(
        default=[1.0, 0.0], description="Direction [dx, dy] of the row (normalised; non-zero).",
        json_schema_extra=unit("-"),
    )

    @field_validator("direction")
    @classmethod
    def _non_zero(cls, value: list[float]) -> list[float]:
        if value[0] == 0 and value[1] == 0:
            raise rule_error("must be a non-zero vector", "[dx, dy] with dx or dy non-zero")
        return value


class SquareLatticeItem(StrictModel):
    """A `discs` entry ``{square_lattice: {...}}``."""

    square_lattice: SquareLattice = Field(description="Square lattice generator.")


class HexagonalItem(StrictModel):
    """A `discs` entry ``{hexagonal: {...}}``."""

    hexagonal: Hexagonal = Field(description="Hexagonal packing generator.")


class RowItem(StrictModel):
    """A `discs` entry ``{row: {...}}``."""

    row: Row = Field(description="Row generator.")


#: Tag of each kind of `discs` entry -> its model. A mapping holding one of the
#: generator keys is that generator; any other mapping is an explicit disc.
DISC_ENTRY_MODELS: dict[str, type[StrictModel]] = {
    "disc": Disc,
    "square_lattice": SquareLatticeItem,
    "hexagonal": HexagonalItem,
    "row": RowItem,
}
GENERATOR_KEYS = ("square_lattice", "hexagonal", "row")


def disc_entry_kind(value: Any) -> str | None:
    """The tag of a `discs` entry (see ``DISC_ENTRY_MODELS``); None if not a mapping."""
    if isinstance(value, dict):
        for key in GENERATOR_KEYS:
            if key in value:
                return key
        return "disc"
    for tag, model in DISC_ENTRY_MODELS.items():
        if isinstance(value, model):
            return tag
    return None


DiscEntry = Annotated[
    Union[
        Annotated[Disc, Tag("disc")],
        Annotated[SquareLatticeItem, Tag("square_lattice")],
        Annotated[HexagonalItem, Tag("hexagonal")],
        Annotated[RowItem, Tag("row")],
    ],
    Discriminator(
        disc_entry_kind,
        custom_error_type=RULE_ERROR,
        custom_error_message="each entry of discs must be a mapping",
        custom_error_context={
            "allowed": "a disc {center, radius, material, ...} or one of "
            "{square_lattice: ...}, {hexagonal: ...}, {row: ...}"
        },
    ),
]


# ------------------------------------------------------------------------ contact


class NormalLawInput(StrictModel):
    """Normal contact law."""

    law: str = Field(default="normal_contact", description="Registered name of the normal contact term.")
    stiffness: float | None = Field(
        default=None, gt=0, description="Normal contact spring stiffness kp in kN/m (required by the laws that "
        "take it, e.g. normal_contact; laws with stiffness from the materials, e.g. hertz, take none).",
        json_schema_extra=unit("kN/m"),
    )
    parameters: dict[str, ParameterValue] = Field(
        default_factory=dict, description="Law-specific extra parameters (numbers), checked against the parameters the law declares (ddaframe terms).",
        json_schema_extra=unit("per law"),
    )


class ShearLawInput(StrictModel):
    """Shear (friction) contact law."""

    law: str = Field(default="shear_contact", description="Registered name of the shear contact term.")
    friction: float = Field(
        ge=0, description="Coulomb friction coefficient (tan of the friction angle).",
        json_schema_extra=unit("-"),
    )
    stiffness: float | None = Field(
        default=None, gt=0, description="Shear spring stiffness ks in kN/m; default: the normal stiffness.",
        json_schema_extra=unit("kN/m"),
    )
    parameters: dict[str, ParameterValue] = Field(
        default_factory=dict, description="Law-specific extra parameters (numbers), checked against the parameters the law declares (ddaframe terms).",
        json_schema_extra=unit("per law"),
    )


class SubModelInput(StrictModel):
    """A contact sub-model (damping, rolling, cohesion): a registered law of the slot."""

    law: str = Field(description="Registered name of the law (`ddaframe terms` lists them by slot).")
    parameters: dict[str, ParameterValue] = Field(
        default_factory=dict, description="The law's parameters (numbers), checked against those it declares.",
        json_schema_extra=unit("per law"),
    )


class ContactDetection(StrictModel):
    """How contacts are found and their open/closed state decided."""

    policy: Literal["open_close", "paper"] = Field(
        default="open_close",
        description="'open_close': iterate the contact states within a step; 'paper': the paper's scheme.",
    )
    search_distance: float | None = Field(
        default=None, gt=0, description="Gap in m below which a pair is a contact candidate; default automatic.",
        json_schema_extra=unit("m"),
    )
    max_iterations: int = Field(
        default=20, ge=1, description="Cap on open-close iterations per step.",
        json_schema_extra=unit("-"),
    )
    skin: float | None = Field(
        default=None, ge=0,
        description="Verlet skin in m: pairs within search distance + skin are listed, and the list is "
        "rebuilt only when discs have moved enough for an unlisted pair to come within the search "
        "distance; default half the median radius (0: rebuild every step).",
        json_schema_extra=unit("m"),
    )


class PairLawsInput(StrictModel):
    """Parameters of the contact laws for the contacts between two materials: for each slot,
    values that replace the slot's own for these contacts (the laws stay those of the slots)."""

    materials: Annotated[list[str], Field(min_length=2, max_length=2)] = Field(
        description="The two material names, in either order (the same name twice: contacts "
        "within one material).")
    normal: dict[str, ParameterValue] | None = Field(
        default=None, description="Parameters of the normal law for these contacts, e.g. {stiffness: 2.0e+4}.",
        json_schema_extra=unit("per law"))
    damping: dict[str, ParameterValue] | None = Field(
        default=None, description="Parameters of the damping law for these contacts.", json_schema_extra=unit("per law"))
    shear: dict[str, ParameterValue] | None = Field(
        default=None, description="Parameters of the shear law for these contacts, e.g. {friction: 0.3}.",
        json_schema_extra=unit("per law"))
    rolling: dict[str, ParameterValue] | None = Field(
        default=None, description="Parameters of the rolling law for these contacts.", json_schema_extra=unit("per law"))
    cohesion: dict[str, ParameterValue] | None = Field(
        default=None, description="Parameters of the cohesion law for these contacts.", json_schema_extra=unit("per law"))


class Newton(StrictModel):
    """Newton iterations of a step with a nonlinear contact law (its energy not quadratic in
    the step, e.g. Hertz); scenes with only linear laws never iterate."""

    tolerance: float = Field(
        default=1e-8, gt=0, lt=1,
        description="Converged when the largest entry of the energy gradient (K D - F) is below this "
        "fraction of the largest entry of the contact laws' F and K D.",
        json_schema_extra=unit("-"),
    )
    max_iterations: int = Field(
        default=25, ge=1, description="Newton iterations per solve before the step fails (health check 'newton').",
        json_schema_extra=unit("-"),
    )


class Contact(StrictModel):
    """Contact laws between discs."""

    normal: NormalLawInput = Field(description="Normal contact law.")
    damping: SubModelInput | None = Field(
        default=None, description="Damping law beside the normal law (e.g. viscous_damping); absent = none.")
    shear: ShearLawInput | None = Field(
        default=None, description="Shear (tangential) contact law; absent = frictionless. The key "
        "`tangential` is another name of this slot.")
    rolling: SubModelInput | None = Field(
        default=None, description="Rolling-resistance law (e.g. rolling_resistance); absent = none.")
    cohesion: SubModelInput | None = Field(
        default=None, description="Cohesion or bond law (e.g. parallel_bond); absent = none.")
    detection: ContactDetection = Field(
        default_factory=ContactDetection, description="Contact detection settings."
    )
    newton: Newton = Field(default_factory=Newton, description="Newton iterations for nonlinear contact laws.")
    pairs: list[PairLawsInput] = Field(
        default_factory=list, description="Per-material-pair values of the laws' parameters (the "
        "slots above are the defaults), e.g. [{materials: [rock, sand], shear: {friction: 0.3}}].")


# ----------------------------------------------------------------- springs, loads


class FixedSpringInput(StrictModel):
    """Springs tying discs to fixed points; select with exactly one of group / disc / discs."""

    group: str | None = Field(default=None, description="Select every disc of this group.")
    disc: int | None = Field(
        default=None, description="Select one disc by index.",
        json_schema_extra=unit("-"),
    )
    discs: list[int] | None = Field(
        default=None, min_length=1, description="Select discs by index.",
        json_schema_extra=unit("-"),
    )
    stiffness: float = Field(gt=0, description="Spring stiffness in kN/m.", json_schema_extra=unit("kN/m"))
    point: Vec2 | None = Field(
        default=None,
        description="Attached point [x, y] in m (absolute, initial); default the centre of each "
        "selected disc. When given, exactly one disc must be selected.",
        json_schema_extra=unit("m"),
    )
    mode: Literal["total", "increment"] = Field(
        default="total",
        description="'total': restoring spring on the displacement from the initial point; "
        "'increment': the paper's form, acting on the step increment only.",
    )

    @model_validator(mode="after")
    def _one_selector(self) -> "FixedSpringInput":
        given = [self.group is not None, self.disc is not None, self.discs is not None]
        if sum(given) != 1:
            raise rule_error(
                "give exactly one of 'group', 'disc' or 'discs'",
                "group: <name> | disc: <index> | discs: [<index>, ...]",
            )
        return self


class PointLoadInput(StrictModel):
    """A constant force applied to a point of a disc."""

    disc: int = Field(description="Index of the loaded disc.", json_schema_extra=unit("-"))
    point: Vec2 | None = Field(
        default=None, description="Point of application [x, y] in m (absolute, initial); default the disc centre.",
        json_schema_extra=unit("m"),
    )
    force: Vec2 = Field(description="Force [fx, fy] in kN.", json_schema_extra=unit("kN"))


# ------------------------------------------------------------- integrator, solver


class Integrator(StrictModel):
    """Time integration scheme."""

    name: Literal["shi", "trapezoidal", "central_difference"] = Field(
        default="shi",
        description="'shi' (Shi's DDA scheme), 'trapezoidal', or 'central_difference' (explicit; "
        "stable only for dt < 2 / omega_max).",
    )


class Solver(StrictModel):
    """Linear solver of the step's equations."""

    name: Literal["auto", "direct", "cg"] = Field(
        default="auto",
        description="'auto' (cg, and a direct solve for a system cg does not solve in 100 iterations), "
        "'direct' (sparse LU) or 'cg' (matrix-free conjugate gradients, Jacobi preconditioner).",
    )
    tolerance: float = Field(
        default=1e-10, gt=0, description="CG relative residual tolerance.",
        json_schema_extra=unit("-"),
    )
    max_iterations: int = Field(
        default=1000, ge=1, description="CG iteration cap.",
        json_schema_extra=unit("-"),
    )


class Output(StrictModel):
    """What is recorded."""

    every: int = Field(
        default=1, ge=1, description="Record a history row every N steps.",
        json_schema_extra=unit("steps"),
    )
    history: bool = Field(default=True, description="Record the history.")
    final_state: bool = Field(default=True, description="Record the final state.")
    series_every: int | None = Field(
        default=None, ge=1,
        description="Write a ParaView frame (VTU files of discs, contacts as force-chain lines, "
        "fixed springs, point loads, collected in series.pvd with the simulated times) every N "
        "steps, and at the first and last step; null = no series.",
        json_schema_extra=unit("steps"),
    )


class Health(StrictModel):
    """Health monitors checked at every step; a crossed threshold stops the run (or cuts the step).

    On a stop the model keeps the last good state, the CLI writes it and exits 3, and the
    Python API raises ``ddaframe.HealthStop``.
    """

    max_penetration_ratio: float | None = Field(
        default=1.0, gt=0,
        description="Largest allowed overlap of a disc pair at the end of a step, as a fraction of "
        "the smaller radius; null = not checked.",
        json_schema_extra=unit("-"),
    )
    max_energy_growth: float | None = Field(
        default=0.5, gt=0,
        description="Largest allowed growth of the total energy (kinetic + stored + gravity - work "
        "of loads) since the start, as a fraction of the largest energy seen; null = not checked.",
        json_schema_extra=unit("-"),
    )
    max_backward_error: float | None = Field(
        default=1e-6, gt=0,
        description="Largest allowed normwise backward error |K D - F| / (|K| |D| + |F|) (inf-norms) of a "
        "linear solve; null = not checked. Unlike the relative residual it does not grow with the "
        "condition of K; cg with `solver.tolerance` t gives at most about t.",
        json_schema_extra=unit("-"),
    )
    max_displacement_ratio: float | None = Field(
        default=None, gt=0,
        description="Largest allowed translation increment of a disc in one step, as a fraction of "
        "its radius (Shi's maximum displacement ratio); null = not checked.",
        json_schema_extra=unit("-"),
    )
    stop_at_iteration_cap: bool = Field(
        default=False,
        description="Treat an open-close iteration that hits contact.detection.max_iterations as a "
        "failure (else the step is accepted and the count reported).",
    )
    max_initial_overlap: float | None = Field(
        default=0.01, ge=0,
        description="Largest overlap of a disc pair in the initial state, as a fraction of the smaller "
        "radius; a scene whose discs overlap more is refused before it runs (it would start with a "
        "stored contact energy that was probably not meant); null = not checked.",
        json_schema_extra=unit("-"),
    )
    step_cuts: int = Field(
        default=0, ge=0, le=20,
        description="On a failed check, retry the step as two steps of dt/2, at most this many "
        "halvings deep; 0 = stop at the first failure.",
        json_schema_extra=unit("-"),
    )


class Probe(StrictModel):
    """A quantity measured from the run, reported with its error against a reference.

    kinds: 'disc' (``field`` of ``disc`` reduced by ``reduce``); 'contact_duration' (time the
    pair ``discs`` overlaps); 'restitution' (relative normal speed of ``discs`` after over
    before); 'arrival_speed' (distance between ``discs`` over the time between the peaks of
    |``field``| at the two discs); 'energy_balance' (change of the total energy over the
    largest energy seen).
    """

    name: str = Field(min_length=1, description="Name of the probe (unique).")
    kind: Literal["disc", "contact_duration", "restitution", "arrival_speed", "energy_balance"] = Field(
        default="disc", description="What is measured (see above)."
    )
    disc: int | None = Field(
        default=None, description="Disc index (kind 'disc').",
        json_schema_extra=unit("-"),
    )
    discs: list[int] | None = Field(
        default=None, min_length=2, max_length=2,
        description="Two disc indices (kinds 'contact_duration', 'restitution', 'arrival_speed').",
        json_schema_extra=unit("-"),
    )
    field: Literal["x", "y", "ux", "uy", "vx", "vy", "speed", "rotation", "angular_velocity",
                   "strain", "strain_rate"] | None = Field(
        default=None,
        description="Disc field (kind 'disc'; for 'arrival_speed' the field whose |peak| is timed). "
        "ux, uy: displacement from the start in m.",
    )
    reduce: Literal["final", "max", "min", "at", "mean_from", "time_of_max", "time_of_min"] = Field(
        default="final",
        description="How the field's history becomes one number (kind 'disc'): 'at' the value at "
        "`time` (linear in time), 'mean_from' the mean of the samples from `time` on.",
    )
    time: float | None = Field(
        default=None, ge=0, description="Time in s for reduce 'at' and 'mean_from'.",
        json_schema_extra=unit("s"),
    )
    reference: float | None = Field(
        default=None, description="Known answer (closed form or published); absent = none.",
        json_schema_extra=unit("as `unit`"),
    )
    reference_source: str = Field(default="", description="Where the reference comes from.")
    unit: str = Field(default="", description="Unit of the value, for reports.")

    @model_validator(mode="after")
    def _keys_for_kind(self) -> "Probe":
        need = {"disc": ("disc", "field"), "contact_duration": ("discs",), "restitution": ("discs",),
                "arrival_speed": ("discs", "field"), "energy_balance": ()}[self.kind]
        for key in need:
            if getattr(self, key) is None:
                raise rule_error(f"kind {self.kind!r} needs '{key}'",
                                 f"{', '.join(need)} for kind {self.kind!r}")
        if self.reduce in ("at", "mean_from") and self.time is None:
            raise rule_error(f"reduce {self.reduce!r} needs 'time'", f"time: <s> with reduce: {self.reduce}")
        if self.discs is not None and self.discs[0] == self.discs[1]:
            raise rule_error("the two discs must differ", "two different disc indices")
        return self


def _name_to_mapping(value: Any) -> Any:
    """Turn the shorthand ``integrator: shi`` into ``{name: shi}``."""
    if isinstance(value, str):
        return {"name": value}
    return value


# -------------------------------------------------------------------------- scene


class Scene(StrictModel):
    """A DDA scene of elastic discs (units t, m, s, kN)."""

    time: Time = Field(description="Time step and duration.")
    gravity: Vec2 | None = Field(
        default=None, description="Gravity acceleration [gx, gy] in m/s^2; absent or [0, 0] = none.",
        json_schema_extra=unit("m/s^2"),
    )
    characteristic_length: float | None = Field(
        default=None, gt=0, description="Characteristic length l in m scaling the rotation and strain unknowns (l dphi, l deps); results do not depend on it; default: the mean disc radius.",
        json_schema_extra=unit("m"),
    )
    materials: dict[str, Material] = Field(
        min_length=1, description="Materials by name (at least one)."
    )
    discs: list[DiscEntry] = Field(
        min_length=1,
        description="Discs, in order: explicit discs or generators {square_lattice | hexagonal | row: {...}}.",
    )
    contact: Contact | None = Field(default=None, description="Contact laws; absent = no contact.")
    fixed_springs: list[FixedSpringInput] = Field(default_factory=list, description="Springs to fixed points.")
    point_loads: list[PointLoadInput] = Field(default_factory=list, description="Constant point loads.")
    integrator: Integrator = Field(
        default_factory=Integrator, description="Integrator: 'shi' | 'trapezoidal' or {name: ...}."
    )
    solver: Solver = Field(
        default_factory=Solver, description="Linear solver: 'direct' | 'cg' or {name: ..., tolerance, max_iterations}."
    )
    output: Output = Field(default_factory=Output, description="Output settings.")
    health: Health = Field(default_factory=Health, description="Health monitors and their thresholds.")
    probes: list[Probe] = Field(default_factory=list, description="Measured quantities (see `ddaframe study`).")
    plugins: list[Annotated[str, Field(min_length=1)]] = Field(
        default_factory=list,
        description="Plugins to load: module names or .py file paths (relative to the scene file).",
    )

    @field_validator("integrator", "solver", mode="before")
    @classmethod
    def _name_shorthand(cls, value: Any) -> Any:
        """Accept ``integrator: shi`` / ``solver: cg`` for ``{name: ...}``."""
        return _name_to_mapping(value)
