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
from typing import Annotated, Any, Literal, Union, get_args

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
        raise rule_error("must be a number", "a finite number (in the range its law or term declares)")
    if isinstance(value, float) and not math.isfinite(value):
        raise rule_error("must be a finite number", "a finite number (in the range its law or term declares)")
    return value


ParameterValue = Annotated[
    Union[float, int, str],
    PlainValidator(_check_parameter, json_schema_input_type=Union[float, str]),
]
"""A law-specific parameter as written: a finite number (a string is let through here so that
the scene builder can refuse it with the range the law declares)."""


# --------------------------------------------------------------------------- time


#: the smallest time step (dt, time.dt_min) in s
SMALLEST_STEP = 1e-12
#: the largest count of steps or iterations a scene may ask for (a float holds it exactly,
#: and a run of so many steps would take years)
MAX_COUNT = 10**12
#: the largest coordinate of a disc centre or a region's corner, in m (distances between
#: such points stay finite floats)
MAX_COORDINATE = 1e100
#: the largest disc radius or length scale, in m (its fourth power, as in a disc's moment of
#: inertia times its area, stays a finite float)
LARGEST_LENGTH = 1e50
#: the smallest disc radius or length scale, in m (a disc's r^4 / l^2, its rotational inertia
#: per density, stays a normal float at every pair within the bounds: 1e-200 / 1e100; at
#: l = 1e-154 its square underflowed and the first solve met a singular system)
SMALLEST_LENGTH = 1e-50


class Time(StrictModel):
    """Time stepping: the step ``dt`` and either ``steps`` or ``end``; with a `tolerance`,
    steps chosen from a local error estimate (docs/accuracy.md, "Error-controlled steps")."""

    dt: float = Field(
        ge=SMALLEST_STEP, description="Time step in s (at least 1e-12 s: with 20 step cuts a step stays "
        "above 1e-18 s, so dt^2 in the inertia term stays a normal number). With `tolerance`: "
        "the first step, and the spacing of the output grid (output.every counts steps of dt).",
        json_schema_extra=unit("s"))
    tolerance: float | None = Field(
        default=None, gt=0, lt=1, description="Error-controlled steps: the displacement error "
        "allowed at `end`, as a fraction of the smallest disc radius; each step is chosen from the "
        "integrator's local error estimate and redone shorter when it exceeds its share. Needs "
        "`end`. None: every step is dt.", json_schema_extra=unit("-"))
    dt_min: float | None = Field(
        default=None, ge=SMALLEST_STEP, description="Smallest step of an error-controlled run in s (a "
        "step at dt_min is accepted whatever its error estimate, and counted), at most dt. Default "
        "1e-6 dt, and at least 1e-12 s.", json_schema_extra=unit("s"))
    dt_max: float | None = Field(
        default=None, gt=0, description="Largest step of an error-controlled run in s, at least dt "
        "and dt_min. Default: no bound but the output grid.", json_schema_extra=unit("s"))
    steps: int | None = Field(
        default=None, ge=0, le=MAX_COUNT, description="Number of steps (give this or `end`).",
        json_schema_extra=unit("steps"),
    )
    end: float | None = Field(
        default=None,
        ge=SMALLEST_STEP,
        description="End time in s, at least 1e-12 s, the smallest step (give this or `steps`); "
        "steps = round(end / dt).",
        json_schema_extra=unit("s"),
    )

    @model_validator(mode="after")
    def _one_of_steps_or_end(self) -> "Time":
        if (self.steps is None) == (self.end is None):
            raise rule_error(
                "give exactly one of 'steps' or 'end'",
                "steps (integer >= 0) or end (number > 0, in s), not both",
            )
        if self.tolerance is None and self.end is not None:     # (steps = round(end / dt))
            if not self.end / self.dt <= MAX_COUNT:
                raise rule_error(f"end / dt = {self.end / self.dt:.3g} steps of dt",
                                 f"at most {MAX_COUNT:.0e} steps of dt")
            if round(self.end / self.dt) < 1:
                raise rule_error(f"end = {self.end:g} s is at most half a step of dt = {self.dt:g} s: "
                                 f"round(end / dt) = 0, no step would be taken",
                                 "end of at least one step (round(end / dt) >= 1)")
        if self.tolerance is None:
            for key in ("dt_min", "dt_max"):
                if getattr(self, key) is not None:
                    raise rule_error(f"{key} = {getattr(self, key):g} without tolerance",
                                     f"{key} only with time.tolerance (error-controlled steps)")
            return self
        if self.end is None:
            raise rule_error("tolerance needs end, not steps (the number of steps follows "
                             "from the error)", "end (number > 0, in s) with tolerance")
        low = self.dt_min if self.dt_min is not None else 0.0
        if self.dt_max is not None and self.dt_max < low:
            raise rule_error(f"dt_max = {self.dt_max:g} is below dt_min = {low:g}",
                             "dt_max >= dt_min")
        if low > self.dt:
            raise rule_error(f"dt_min = {low:g} is above dt = {self.dt:g}", "dt_min <= dt")
        if self.dt_max is not None and self.dt_max < self.dt:
            raise rule_error(f"dt_max = {self.dt_max:g} is below dt = {self.dt:g} (the first step)",
                             "dt_max >= dt")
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
    rigid: bool = Field(
        default=False,
        description="Rigid discs: no strain unknown (3 unknowns per disc instead of 4) and no "
        "elastic term; young and poisson still enter contact laws that use them (Hertz).",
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


# ----------------------------------------------- packings, disc files, series frames
# (built by ddaframe/packing.py, imported only for a scene that has such an entry)


class UniformRadii(StrictModel):
    """Radii uniformly distributed (by number) between `min` and `max`."""

    min: float = Field(gt=0, description="Smallest radius in m.", json_schema_extra=unit("m"))
    max: float = Field(gt=0, description="Largest radius in m (>= min; equal to min: one size).",
                       json_schema_extra=unit("m"))

    @model_validator(mode="after")
    def _ordered(self) -> "UniformRadii":
        if self.max < self.min:
            raise rule_error("max is below min", "min <= max")
        return self


class LognormalRadii(StrictModel):
    """Radii whose logarithm is normally distributed (by number), truncated to [min, max]
    when given (drawn by the inverse of the truncated distribution function)."""

    median: float = Field(gt=0, description="Median radius exp(mu) in m of the distribution "
                          "before truncation.", json_schema_extra=unit("m"))
    sigma: float = Field(gt=0, description="Standard deviation of ln(radius).", json_schema_extra=unit("-"))
    min: float | None = Field(default=None, gt=0, description="Smallest radius in m; absent = no "
                              "lower cut.", json_schema_extra=unit("m"))
    max: float | None = Field(default=None, gt=0, description="Largest radius in m; absent = no "
                              "upper cut (a radius too large for the region then fails the packing).",
                              json_schema_extra=unit("m"))

    @model_validator(mode="after")
    def _ordered(self) -> "LognormalRadii":
        if self.min is not None and self.max is not None and not self.min < self.max:
            raise rule_error("min is not below max", "min < max")
        return self


class RadiusTable(StrictModel):
    """Given radii with their fractions. The counts are apportioned, not drawn: with `count`,
    largest remainder of count x number fraction; with `solid_fraction`, the counts whose
    area is closest to the target with the table's split."""

    radii: list[Annotated[float, Field(gt=0)]] = Field(
        min_length=1, description="The radii in m, each once.", json_schema_extra=unit("m"))
    fractions: list[Annotated[float, Field(ge=0)]] = Field(
        min_length=1, description="Fraction of each radius (>= 0, summing to 1 within 1e-6; "
        "normalised).", json_schema_extra=unit("-"))
    by: Literal["number", "area"] = Field(
        default="number", description="'number': fraction of the discs; 'area': fraction of the "
        "solid area (a sieve curve by mass).")

    @field_validator("radii")
    @classmethod
    def _distinct(cls, value: list[float]) -> list[float]:
        if len(set(value)) != len(value):
            raise rule_error("a radius is listed twice", "each radius once")
        return value

    @field_validator("fractions")
    @classmethod
    def _sum_to_one(cls, value: list[float], info) -> list[float]:
        radii = info.data.get("radii")
        if radii is not None and len(radii) != len(value):
            raise rule_error(f"{len(value)} fractions for {len(radii)} radii", "one fraction per radius")
        if abs(math.fsum(value) - 1.0) > 1e-6:
            raise rule_error(f"the fractions sum to {math.fsum(value):.9g}", "fractions >= 0 summing to 1 "
                             "(within 1e-6)")
        return value


class RadiusDistribution(StrictModel):
    """The radius distribution of a packing: exactly one of `uniform`, `lognormal`, `table`."""

    uniform: UniformRadii | None = Field(default=None, description="{min, max}: uniform by number.")
    lognormal: LognormalRadii | None = Field(
        default=None, description="{median, sigma, min, max}: lognormal by number, truncated.")
    table: RadiusTable | None = Field(
        default=None, description="{radii, fractions, by}: given sizes with fractions by number or area.")

    @model_validator(mode="after")
    def _exactly_one(self) -> "RadiusDistribution":
        if sum(x is not None for x in (self.uniform, self.lognormal, self.table)) != 1:
            raise rule_error("give exactly one distribution",
                             "{uniform: {min, max}} | {lognormal: {median, sigma, min, max}} | "
                             "{table: {radii, fractions, by}}")
        return self


class Region(StrictModel):
    """Where a packing's discs go: exactly one of `box` or `polygon`. Every disc lies
    entirely inside (it may touch the boundary)."""

    box: Annotated[list[float], Field(min_length=4, max_length=4)] | None = Field(
        default=None, description="[x0, y0, x1, y1] in m: the corners, x1 > x0, y1 > y0.",
        json_schema_extra=unit("m"))
    polygon: Annotated[list[Vec2], Field(min_length=3)] | None = Field(
        default=None, description="Vertices [[x, y], ...] in m in order (either sense; closed "
        "implicitly) of a simple polygon, convex or not (no edge may cross another).",
        json_schema_extra=unit("m"))

    @field_validator("box")
    @classmethod
    def _corners(cls, value: list[float] | None) -> list[float] | None:
        if value is not None and not (value[2] > value[0] and value[3] > value[1]):
            raise rule_error("the box is empty", "[x0, y0, x1, y1] with x1 > x0 and y1 > y0")
        if value is not None and not max(map(abs, value)) <= MAX_COORDINATE:
            raise rule_error(f"a corner at {max(map(abs, value)):.3g} m",
                             f"corners within {MAX_COORDINATE:g} m of the origin")
        return value

    @model_validator(mode="after")
    def _exactly_one(self) -> "Region":
        if (self.box is None) == (self.polygon is None):
            raise rule_error("give exactly one of 'box' or 'polygon'",
                             "box: [x0, y0, x1, y1] | polygon: [[x, y], ...] (at least 3 vertices)")
        return self


class Packing(StrictModel):
    """Random discs of a radius distribution in a region, by random sequential addition
    (largest first, seeded): no disc overlaps another or crosses the region's boundary, so
    `health.max_initial_overlap` holds whatever its value. Random placement reaches a solid
    fraction of about 0.52 with discs of one size, 0.6-0.75 with wider size distributions
    (docs/packings.md); deposit under gravity (`ddaframe pack`) for denser packings. The
    discs are listed largest first."""

    radius: RadiusDistribution = Field(description="Radius distribution: {uniform: ...}, "
                                       "{lognormal: ...} or {table: ...}.")
    region: Region = Field(description="The region: {box: [x0, y0, x1, y1]} or {polygon: [[x, y], ...]}.")
    count: int | None = Field(default=None, ge=1, le=10_000_000,
                              description="Number of discs (give this or `solid_fraction`).",
                              json_schema_extra=unit("-"))
    solid_fraction: float | None = Field(
        default=None, gt=0, lt=1, description="Disc area over region area to reach, within half "
        "a disc's area (give this or `count`).", json_schema_extra=unit("-"))
    seed: int = Field(default=0, ge=0, description="Seed of the random generator: the same seed "
                      "gives the same packing.", json_schema_extra=unit("-"))
    min_gap: float = Field(default=0.0, ge=0, description="Smallest gap in m between two discs "
                           "(not to the boundary).", json_schema_extra=unit("m"))
    material: str = Field(description="Name of a material in `materials`.")
    group: str = Field(default="", description="Group name of every disc; '' = none.")
    velocity: Vec2 = Field(
        default=[0.0, 0.0], description="Initial velocity [vx, vy] in m/s of every disc.",
        json_schema_extra=unit("m/s"),
    )

    @model_validator(mode="after")
    def _count_or_fraction(self) -> "Packing":
        if (self.count is None) == (self.solid_fraction is None):
            raise rule_error("give exactly one of 'count' or 'solid_fraction'",
                             "count (integer >= 1) or solid_fraction (number > 0 and < 1), not both")
        return self


class SeriesFrame(StrictModel):
    """A frame of a previous run's ParaView series (`output.series_every`): centres, radii,
    velocities, angular velocities, strains, materials and groups of its discs (the names
    from series/legend.json; every material must be in `materials`)."""

    path: str = Field(min_length=1, description="The run's output directory, its series/ folder "
                      "or its series.pvd (relative to the scene file).")
    frame: int | None = Field(default=None, description="Index of the frame in series.pvd "
                              "(0 = the first; negative counts from the end); default the last.",
                              json_schema_extra=unit("-"))


class PackingItem(StrictModel):
    """A `discs` entry ``{packing: {...}}``."""

    packing: Packing = Field(description="Random packing generator.")


class DiscFileItem(StrictModel):
    """A `discs` entry ``{file: discs.csv}``: a CSV file with the header x, y, radius,
    material and optionally group, vx, vy, angular_velocity, strain, strain_rate (in any order; `#`
    lines are comments), one disc per line, as `ddaframe pack` writes it."""

    file: str = Field(min_length=1, description="Path of the disc file (relative to the scene file).")


class SeriesItem(StrictModel):
    """A `discs` entry ``{series: {path, frame}}``."""

    series: SeriesFrame = Field(description="A frame of a previous run's series.")


#: Tag of each kind of `discs` entry -> its model. A mapping holding one of the
#: generator keys is that generator; any other mapping is an explicit disc.
DISC_ENTRY_MODELS: dict[str, type[StrictModel]] = {
    "disc": Disc,
    "square_lattice": SquareLatticeItem,
    "hexagonal": HexagonalItem,
    "row": RowItem,
    "packing": PackingItem,
    "file": DiscFileItem,
    "series": SeriesItem,
}
GENERATOR_KEYS = ("square_lattice", "hexagonal", "row")
#: entries whose discs differ one from another (built by ddaframe/packing.py)
PACKING_KEYS = ("packing", "file", "series")


def disc_entry_kind(value: Any) -> str | None:
    """The tag of a `discs` entry (see ``DISC_ENTRY_MODELS``); None if not a mapping, or a
    mapping with neither a generator's key nor any key of a disc (a misspelled generator)."""
    if isinstance(value, dict):
        for key in GENERATOR_KEYS + PACKING_KEYS:
            if key in value:
                return key
        return "disc" if any(key in Disc.model_fields for key in value) else None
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
        Annotated[PackingItem, Tag("packing")],
        Annotated[DiscFileItem, Tag("file")],
        Annotated[SeriesItem, Tag("series")],
    ],
    Discriminator(
        disc_entry_kind,
        custom_error_type=RULE_ERROR,
        custom_error_message="each entry of discs must be a disc or a generator of discs",
        custom_error_context={
            "allowed": "a disc {center, radius, material, ...} or one of "
            "{square_lattice: ...}, {hexagonal: ...}, {row: ...}, {packing: ...}, "
            "{file: discs.csv}, {series: {path, frame}}",
            "show": "keys",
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
        default=20, ge=1, le=MAX_COUNT, description="Cap on open-close iterations per step.",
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
        "fraction of the largest entry of the contact laws' F and K D, or below what the linear "
        "solves resolve of the whole system, 10 solver.tolerance times its largest entry of F and "
        "K D, inertia included (a floor that, at the defaults, is often the larger: to converge "
        "further, lower solver.tolerance too).",
        json_schema_extra=unit("-"),
    )
    max_iterations: int = Field(
        default=60, ge=1, le=MAX_COUNT, description="Newton iterations per open-close round (at `round_tolerance` "
        "and then at `tolerance` together) before the step fails (health check 'newton'). The "
        "conserving integrator's closing contacts take up to 45 at kp / E = 1e12 and dt 1e-2 (the "
        "stability campaign's map).",
        json_schema_extra=unit("-"),
    )
    round_tolerance: float | None = Field(
        default=None, gt=0, lt=1,
        description="Newton's tolerance in the open-close rounds, or none (the default): every round "
        "converges to `tolerance`. Set (above `tolerance`), each round's Newton stops at this fraction "
        "and the contacts are judged; the round whose judgement changes nothing is then converged to "
        "`tolerance` and judged again, so an accepted step meets `tolerance` with states that the "
        "judgement keeps. 1e-3 made `conserving` 1.2 to 1.3 times faster on the stiff rockfall, but "
        "the stiffest runs of the stability campaign (kp / E = 1e10 and 1e12) then gained more "
        "energy (docs/formulation.md §6.5).",
        json_schema_extra=unit("-"),
    )

    @model_validator(mode="after")
    def _round_above_tolerance(self):
        if self.round_tolerance is not None and self.round_tolerance < self.tolerance:
            raise rule_error(f"round_tolerance = {self.round_tolerance:g} is below tolerance = "
                             f"{self.tolerance:g} (a round's Newton never stops before tolerance)",
                             f"a number from {self.tolerance:g} (the same as none) to below 1, or none")
        return self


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


# -------------------------------------------------------------- functions of time
# A quantity that may vary in time is a number (a constant) or a one-key mapping naming
# its kind; ``ddaframe.timefunctions`` defines them and builds their functions.


class ConstantFunctionItem(StrictModel):
    """A function of time ``{constant: c}``: f(t) = c (the same as the number c)."""

    constant: float = Field(description="The value c, in the unit of the quantity (e.g. kN for a force).",
                            json_schema_extra=unit("of the quantity"))


class RampFunction(StrictModel):
    """Linear from `start_value` at `start_time` to `end_value` at `end_time`; `start_value`
    before `start_time`, `end_value` after `end_time`."""

    start_time: float = Field(default=0.0, description="Time in s where the ramp starts.",
                              json_schema_extra=unit("s"))
    end_time: float = Field(description="Time in s where the ramp ends (> start_time).",
                            json_schema_extra=unit("s"))
    start_value: float = Field(default=0.0, description="Value up to `start_time`, in the unit of the quantity.",
                               json_schema_extra=unit("of the quantity"))
    end_value: float = Field(description="Value from `end_time` on, in the unit of the quantity.",
                             json_schema_extra=unit("of the quantity"))

    @field_validator("end_time")
    @classmethod
    def _after_start(cls, value: float, info) -> float:
        start = info.data.get("start_time")
        if start is not None and not value > start:
            raise rule_error(f"must be > start_time = {start:g}", f"a time > {start:g} s (start_time)")
        return value


class RampFunctionItem(StrictModel):
    """A function of time ``{ramp: {...}}``."""

    ramp: RampFunction = Field(description="Linear ramp between two values.")


class SineFunction(StrictModel):
    """f(t) = offset + amplitude sin(2 pi frequency (t - start_time) + phase) from
    `start_time` on, f(t) = offset before (with a phase other than 0, f jumps by
    amplitude sin(phase) at `start_time`)."""

    amplitude: float = Field(description="Amplitude A, in the unit of the quantity.",
                             json_schema_extra=unit("of the quantity"))
    frequency: float = Field(gt=0, description="Frequency in Hz (cycles per second).", json_schema_extra=unit("Hz"))
    phase: float = Field(default=0.0, description="Phase in rad at `start_time`.", json_schema_extra=unit("rad"))
    offset: float = Field(default=0.0, description="Mean value, and the value before `start_time`, in the "
                          "unit of the quantity.", json_schema_extra=unit("of the quantity"))
    start_time: float = Field(default=0.0, description="Time in s where the sine starts.",
                              json_schema_extra=unit("s"))


class SineFunctionItem(StrictModel):
    """A function of time ``{sine: {...}}``."""

    sine: SineFunction = Field(description="Sine about an offset.")


_TABLE_POINTS = "times: [...] with values: [...] (as many), or file: <csv file>"


class TableFunction(StrictModel):
    """Piecewise linear through points (time, value), given inline (`times` and `values`) or
    read from a CSV file (`file`); the first value is held before the first time, the last
    value after the last time."""

    times: Annotated[list[float], Field(min_length=2)] | None = Field(
        default=None, description="Times of the points in s, strictly increasing (with `values`; or give `file`).",
        json_schema_extra=unit("s"))
    values: Annotated[list[float], Field(min_length=2)] | None = Field(
        default=None, description="Values at `times`, in the unit of the quantity (before `scale`).",
        json_schema_extra=unit("of the quantity"))
    file: str | None = Field(
        default=None, min_length=1,
        description="CSV file (comma separated, its first row naming the columns) holding the points, "
        "relative to the scene file's folder; instead of `times` and `values`.")
    time_column: str = Field(default="time", min_length=1,
                             description="Name of the column of `file` holding the times in s.")
    value_column: str = Field(default="value", min_length=1,
                              description="Name of the column of `file` holding the values.")
    scale: float = Field(default=1.0, description="Factor on the values (inline or from `file`), e.g. "
                         "9.81 for an accelerogram written in g.", json_schema_extra=unit("-"))

    @field_validator("times")
    @classmethod
    def _increasing(cls, value: list[float] | None) -> list[float] | None:
        for k in range(1, len(value or ())):
            if not value[k] > value[k - 1]:
                raise rule_error(f"must be strictly increasing (times[{k}] = {value[k]:g} is not after "
                                 f"times[{k - 1}] = {value[k - 1]:g})", "strictly increasing times in s")
        return value

    @model_validator(mode="after")
    def _points(self) -> "TableFunction":
        inline = self.times is not None or self.values is not None
        if self.file is not None and inline:
            raise rule_error("give times and values, or file, not both", _TABLE_POINTS)
        if self.file is None:
            if self.times is None or self.values is None:
                raise rule_error("give both times and values (or file)", _TABLE_POINTS)
            if len(self.times) != len(self.values):
                raise rule_error(f"times and values differ in length ({len(self.times)} and "
                                 f"{len(self.values)})", _TABLE_POINTS)
            # (set to their defaults they say nothing: a resolved scene, which fills in every
            # default, validates again)
            columns = {c for c in ("time_column", "value_column")
                       if c in self.model_fields_set and getattr(self, c) != type(self).model_fields[c].default}
            if columns:
                raise rule_error(f"{' and '.join(sorted(columns))}: only with a file, and no file "
                                 "is given", "omit them, or give file")
        return self


class TableFunctionItem(StrictModel):
    """A function of time ``{table: {...}}``."""

    table: TableFunction = Field(description="Piecewise-linear table of points.")


#: tag of each kind of time function (as pydantic puts it in an error's location; the
#: scene messages drop it) -> its model; a number is a constant
TIME_FUNCTION_TAGS: dict[str, Any] = {
    "<number>": float,
    "<constant>": ConstantFunctionItem,
    "<ramp>": RampFunctionItem,
    "<sine>": SineFunctionItem,
    "<table>": TableFunctionItem,
}
TIME_FUNCTION_ALLOWED = ("a number or a mapping with one key: {constant: <number>}, {ramp: {...}}, "
                         "{sine: {...}} or {table: {...}}")


def time_function_kind(value: Any) -> str | None:
    """The tag of a time function entry (see ``TIME_FUNCTION_TAGS``); None if it is neither
    a number nor a mapping with exactly one key that is a kind."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return "<number>"
    if isinstance(value, dict):
        kinds = [key for key in ("constant", "ramp", "sine", "table") if key in value]
        return f"<{kinds[0]}>" if len(value) == 1 and kinds else None
    for tag, model in TIME_FUNCTION_TAGS.items():
        if isinstance(model, type) and issubclass(model, BaseModel) and isinstance(value, model):
            return tag
    return None


TimeFunctionInput = Annotated[
    Union[
        Annotated[float, Tag("<number>")],
        Annotated[ConstantFunctionItem, Tag("<constant>")],
        Annotated[RampFunctionItem, Tag("<ramp>")],
        Annotated[SineFunctionItem, Tag("<sine>")],
        Annotated[TableFunctionItem, Tag("<table>")],
    ],
    Discriminator(
        time_function_kind,
        custom_error_type=RULE_ERROR,
        custom_error_message="must be a number or a function of time",
        custom_error_context={"allowed": TIME_FUNCTION_ALLOWED},
    ),
]
"""A quantity as a function of time: a number (constant) or ``{constant | ramp | sine | table: ...}``
(``ddaframe.timefunctions.time_function`` builds it)."""

TimeVector = Annotated[list[TimeFunctionInput], Field(min_length=2, max_length=2)]
"""A 2-vector ``[x, y]`` whose components are functions of time (``TimeFunctionInput``)
(``ddaframe.timefunctions.vector_function`` builds it)."""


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
    """A force applied to a point of a disc, constant or varying in time (each component a
    number or a function of time); in a step the force at the end of the step is applied."""

    disc: int = Field(description="Index of the loaded disc.", json_schema_extra=unit("-"))
    point: Vec2 | None = Field(
        default=None, description="Point of application [x, y] in m (absolute, initial); default the disc centre.",
        json_schema_extra=unit("m"),
    )
    force: TimeVector = Field(
        description="Force [fx, fy] in kN; each component a number or a function of time, e.g. "
        "[0, {ramp: {end_time: 1.0, end_value: -5.0}}].", json_schema_extra=unit("kN"))


# ---------------------------------------------------------- walls, prescribed motion


class MotionInput(StrictModel):
    """A prescribed translation in time: exactly one of ``velocity`` or ``displacement``."""

    velocity: TimeVector = Field(   # None: not given (no `| None`: the union cannot hash it)
        default=None, description="Velocity [vx, vy] in m/s, each a number or a function of time.",
        json_schema_extra=unit("m/s"),
    )
    displacement: TimeVector = Field(
        default=None, description="Displacement [ux, uy] in m from the initial position (so 0 at "
        "t = 0), each a number or a function of time.", json_schema_extra=unit("m"),
    )

    @model_validator(mode="before")
    @classmethod
    def _null_is_absent(cls, data: Any) -> Any:
        """``velocity: null`` is no velocity (a dumped scene writes the absent one as null)."""
        if isinstance(data, dict):
            return {k: v for k, v in data.items() if not (k in ("velocity", "displacement") and v is None)}
        return data

    @model_validator(mode="after")
    def _one_kind(self) -> "MotionInput":
        if (self.velocity is None) == (self.displacement is None):
            raise rule_error("give exactly one of 'velocity' or 'displacement'",
                             "velocity: [vx, vy] | displacement: [ux, uy]")
        return self


class PrescribedMotionInput(MotionInput):
    """Discs whose translation follows a prescribed motion (their rotation is held, their
    strain is free); select with exactly one of group / disc / discs."""

    group: str | None = Field(default=None, description="Select every disc of this group.")
    disc: int | None = Field(default=None, description="Select one disc by index.", json_schema_extra=unit("-"))
    discs: list[int] | None = Field(
        default=None, min_length=1, description="Select discs by index.", json_schema_extra=unit("-"),
    )

    @model_validator(mode="after")
    def _one_selector(self) -> "PrescribedMotionInput":
        if sum(x is not None for x in (self.group, self.disc, self.discs)) != 1:
            raise rule_error("give exactly one of 'group', 'disc' or 'discs'",
                             "group: <name> | disc: <index> | discs: [<index>, ...]")
        return self


class WallInput(StrictModel):
    """A rigid wall: a polyline of straight segments (a floor, a slope profile, a box, a
    funnel). Discs touch it through the same contact laws as each other; the wall's
    material is the second material of those contacts (``contact.pairs``)."""

    name: str = Field(default="", description="Name of the wall, for outputs; default 'wall<k>'.")
    points: Annotated[list[Vec2], Field(min_length=2)] = Field(
        description="Vertices [[x, y], ...] in m of the polyline (at least 2).",
        json_schema_extra=unit("m"),
    )
    closed: bool = Field(default=False, description="Join the last vertex to the first (a box).")
    material: str = Field(description="Name of a material in `materials` (its young and poisson "
                          "enter the laws that use them, e.g. Hertz; density is not used).")
    motion: MotionInput | None = Field(
        default=None, description="Prescribed translation of the whole wall; absent = at rest.")

    @model_validator(mode="after")
    def _segments(self) -> "WallInput":
        pts = self.points + (self.points[:1] if self.closed else [])
        for k in range(len(pts) - 1):
            if pts[k] == pts[k + 1]:
                raise rule_error(f"vertices {k} and {(k + 1) % len(self.points)} coincide (a segment of "
                                 "zero length)", "consecutive vertices that differ")
        if self.closed and len(self.points) < 3:
            raise rule_error("a closed wall needs at least 3 vertices", "at least 3 points with closed: true")
        return self


# ------------------------------------------------------------- integrator, solver


class Integrator(StrictModel):
    """Time integration scheme."""

    name: Literal["shi", "trapezoidal", "generalized_alpha", "conserving", "central_difference"] = Field(
        default="shi",
        description="'shi' (Shi's DDA scheme, first order), 'trapezoidal' (second order, no "
        "dissipation), 'generalized_alpha' (second order, high-frequency dissipation "
        "rho_infinity; opening contacts do not carry their force into the step), "
        "'conserving' (second order; the contacts' work over each step is their energy change "
        "or a frictional loss, also where they open or close: no energy gained at any dt; "
        "normal_contact with shear_contact, coulomb_friction or cundall_strack; fixed dt only), or "
        "'central_difference' (explicit; "
        "stable only for dt < 2 / omega_max).",
    )
    rho_infinity: float = Field(
        default=0.0, ge=0, le=1,
        description="Spectral radius of generalized_alpha at omega dt -> infinity: 1 keeps "
        "the highest modes (trapezoidal), 0 removes them in one step. Only generalized_alpha "
        "uses it.", json_schema_extra=unit("-"),
    )
    dynamics: float = Field(
        default=1.0, ge=0, le=1,
        description="Factor on the velocities (and accelerations) carried into each step: 1 = "
        "dynamic analysis, 0 = quasi-static (each step starts at rest; Shi's dynamic ratio).",
        json_schema_extra=unit("-"),
    )


class Solver(StrictModel):
    """Linear solver of the step's equations."""

    name: Literal["auto", "direct", "cg"] = Field(
        default="auto",
        description="'auto' (cg, and a direct solve for a system cg does not solve in 100 iterations), "
        "'direct' (sparse L D L^T with qdldl installed, else LU) or 'cg' (matrix-free conjugate gradients, Jacobi preconditioner).",
    )
    tolerance: float = Field(
        default=1e-10, gt=0, description="CG relative residual tolerance.",
        json_schema_extra=unit("-"),
    )
    max_iterations: int = Field(
        default=1000, ge=1, le=MAX_COUNT, description="CG iteration cap.",
        json_schema_extra=unit("-"),
    )


class Output(StrictModel):
    """What is recorded."""

    every: int = Field(
        default=1, ge=1, le=MAX_COUNT, description="Record a history row every N steps.",
        json_schema_extra=unit("steps"),
    )
    history: bool = Field(default=True, description="Record the history.")
    final_state: bool = Field(default=True, description="Record the final state.")
    series_every: int | None = Field(
        default=None, ge=1, le=MAX_COUNT,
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


#: the keys each kind of probe reads, beside the common ones
PROBE_KEYS = {"disc": ("disc", "field", "reduce", "time"),
              "contact_force": ("group", "disc", "from_group", "from_wall", "component", "reduce", "time"),
              "contact_duration": ("discs",), "restitution": ("discs",), "arrival_speed": ("discs", "field"),
              "energy_balance": ()}
PROBE_COMMON_KEYS = ("name", "kind", "reference", "reference_source", "unit")


class Probe(StrictModel):
    """A quantity measured from the run, reported with its error against a reference.

    kinds: 'disc' (``field`` of ``disc`` reduced by ``reduce``); 'contact_force' (the
    ``component`` of the resultant contact force on the discs of ``group``, or on ``disc``,
    from the other bodies or only from ``from_group`` / ``from_wall``, reduced by
    ``reduce``); 'contact_duration' (time the pair ``discs`` overlaps); 'restitution'
    (relative normal speed of ``discs`` after over before; these two are null unless the
    pair touched and is apart at the end of the run); 'arrival_speed' (distance
    between ``discs`` over the time between the peaks of |``field``| at the two discs);
    'energy_balance' (change of the total energy over the largest energy seen).
    """

    name: str = Field(min_length=1, description="Name of the probe (unique).")
    kind: Literal["disc", "contact_force", "contact_duration", "restitution", "arrival_speed",
                  "energy_balance"] = Field(default="disc", description="What is measured (see above).")
    disc: int | None = Field(
        default=None, description="Disc index (kinds 'disc' and 'contact_force').",
        json_schema_extra=unit("-"),
    )
    group: str | None = Field(
        default=None, description="Kind 'contact_force': the discs of this group (or give `disc`) "
        "whose resultant contact force is measured (the contacts between two of them cancel).")
    from_group: str | None = Field(
        default=None, description="Kind 'contact_force': only the contacts with discs of this group "
        "(default: with every other disc and wall).")
    from_wall: str | None = Field(
        default=None, description="Kind 'contact_force': only the contacts with this wall (its "
        "name); the force on the wall is minus the probe's.")
    component: Literal["x", "y", "magnitude"] | None = Field(
        default=None, description="Kind 'contact_force': the force's x or y component or its "
        "magnitude, in kN (the normal and shear forces of contacts.csv, along the step's "
        "contact frame).", json_schema_extra=unit("kN"))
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
        description="How the field's history becomes one number (kinds 'disc' and 'contact_force'): 'at' the value at "
        "`time` (linear in time), 'mean_from' the mean over time from `time` on (the trapezoidal "
        "rule over the samples: steps of varying length weigh as the time they cover).",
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
        need = {"disc": ("disc", "field"), "contact_force": ("component",), "contact_duration": ("discs",),
                "restitution": ("discs",), "arrival_speed": ("discs", "field"), "energy_balance": ()}[self.kind]
        for key in need:
            if getattr(self, key) is None:
                raise rule_error(f"kind {self.kind!r} needs '{key}'",
                                 f"{', '.join(need)} for kind {self.kind!r}")
        uses = PROBE_KEYS[self.kind]
        fields = type(self).model_fields      # (a key at its default does nothing either way)
        unused = [k for k in fields if k not in uses and k not in PROBE_COMMON_KEYS
                  and getattr(self, k) != fields[k].default]
        if unused:
            raise rule_error(f"'{unused[0]}' is not a key of kind {self.kind!r} (it would do nothing)",
                             f"{', '.join(uses) or 'no keys beyond'} {'and ' if uses else ''}"
                             f"{', '.join(PROBE_COMMON_KEYS)} for kind {self.kind!r}")
        if self.kind == "contact_force":
            if (self.group is None) == (self.disc is None):
                raise rule_error("kind 'contact_force' needs exactly one of 'group' or 'disc'",
                                 "group: <name> | disc: <index>")
            if self.from_group is not None and self.from_wall is not None:
                raise rule_error("give at most one of 'from_group' or 'from_wall'",
                                 "from_group: <name> | from_wall: <name> | neither (every other body)")
            if self.from_group is not None and self.from_group == self.group:
                raise rule_error(f"from_group = group = {self.group!r}: the contacts within a group cancel "
                                 "(the probe would read 0)", "another group, or no from_group")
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


def _names(model) -> str:
    """The allowed values of a model's ``name`` (a Literal), as 'a' | 'b' | ..."""
    return " | ".join(map(repr, get_args(model.model_fields["name"].annotation)))


class Scene(StrictModel):
    """A DDA scene of elastic discs (units t, m, s, kN)."""

    time: Time = Field(description="Time step and duration.")
    gravity: Vec2 | None = Field(
        default=None, description="Gravity acceleration [gx, gy] in m/s^2; absent or [0, 0] = none.",
        json_schema_extra=unit("m/s^2"),
    )
    characteristic_length: float | None = Field(
        default=None, ge=SMALLEST_LENGTH, le=LARGEST_LENGTH, description="Characteristic length l in m scaling the rotation and strain unknowns (l dphi, l deps); results do not depend on it; default: the mean disc radius.",
        json_schema_extra=unit("m"),
    )
    materials: dict[str, Material] = Field(
        min_length=1, description="Materials by name (at least one)."
    )
    discs: list[DiscEntry] = Field(
        min_length=1,
        description="Discs, in order: explicit discs or generators {square_lattice | hexagonal | row: {...}}, "
        "random packings {packing: {...}}, disc files {file: discs.csv} and series frames {series: {...}}.",
    )
    contact: Contact | None = Field(default=None, description="Contact laws; absent = no contact.")
    walls: list[WallInput] = Field(default_factory=list, description="Rigid walls (polylines of segments).")
    prescribed_motion: list[PrescribedMotionInput] = Field(
        default_factory=list, description="Discs whose translation is prescribed in time.")
    fixed_springs: list[FixedSpringInput] = Field(default_factory=list, description="Springs to fixed points.")
    point_loads: list[PointLoadInput] = Field(default_factory=list, description="Point loads, constant or varying in time.")
    integrator: Integrator = Field(
        default_factory=Integrator,
        description=f"Integrator: a name ({_names(Integrator)}) or {{name: ..., ...}}; default 'shi'.",
    )
    solver: Solver = Field(
        default_factory=Solver,
        description=f"Linear solver: a name ({_names(Solver)}) or {{name: ..., tolerance, max_iterations}}; "
        "default 'auto'.",
    )
    output: Output = Field(default_factory=Output, description="Output settings.")
    health: Health = Field(default_factory=Health, description="Health monitors and their thresholds.")
    probes: list[Probe] = Field(default_factory=list, description="Measured quantities (see `ddaframe study`).")
    plugins: list[Annotated[str, Field(min_length=1)]] = Field(
        default_factory=list,
        description="Plugins to load: module names or .py file paths (relative to the scene file).",
    )
    terms: dict[str, dict[str, ParameterValue] | None] = Field(
        default_factory=dict,
        description="Step terms composed where the scene names them, with their parameters: "
        "{name: {parameter: value}} (a term that declares reads = 'terms', e.g. a plugin's; "
        "`ddaframe terms` lists them). Composed after the built-in terms, in this order.",
        json_schema_extra=unit("per term"),
    )

    @field_validator("integrator", "solver", mode="before")
    @classmethod
    def _name_shorthand(cls, value: Any) -> Any:
        """Accept ``integrator: shi`` / ``solver: cg`` for ``{name: ...}``."""
        return _name_to_mapping(value)
