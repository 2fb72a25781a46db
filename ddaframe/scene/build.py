"""Validated scene -> ``ResolvedScene`` arrays.

``build_scene`` validates a scene mapping with the pydantic schema
(``ddaframe.scene.schema.Scene``), expands the disc generators, resolves the
references (materials, groups, disc indices, plugin files) and returns the
``ResolvedScene`` the Model consumes.

Every problem raises ``SceneError`` with a one-line message::

    [<file>: ]<field path>[ (line N)]: <what is wrong>; got <value>[; allowed: <what is allowed>]

for instance ``case2.yaml: discs[3].radius (line 17): must be > 0; got -0.1;
allowed: number > 0``. When pydantic finds several errors the first one is
reported followed by ``(and N more errors)``.
"""
from __future__ import annotations

import math
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import annotated_types
import numpy as np
from pydantic import BaseModel, ValidationError

from ddaframe.errors import SceneError
from ddaframe.scene import schema
from ddaframe.scene.resolved import (
    ResolvedScene,
    ContactSpec,
    Detection,
    Discs,
    FixedSprings,
    LawSpec,
    Materials,
    HealthSpec,
    OutputSpec,
    ProbeSpec,
    PointLoads,
    SolverSpec,
)
from ddaframe.scene.loader import LineMap, PathKey, format_path, load_yaml

_MAX_VALUE_CHARS = 80
#: discs a scene may hold (a guard against a typo asking for 10^12 discs)
MAX_DISCS = 10_000_000


# ===================================================================== public API


def build_scene_from_file(path: str | Path, assignments=()) -> ResolvedScene:
    """Load a YAML scene file and build it (errors carry the file name and line).

    ``assignments``: ``(dotted path, value)`` changes applied before validation (the
    command line's ``--set``); their entries lose the file's line numbers."""
    data, lines = load_yaml(path)
    if assignments:
        from .overrides import apply_assignments
        data = apply_assignments(data, list(assignments))
        changed = [tuple(int(k) if k.lstrip("-").isdigit() else k for k in p.split("."))
                   for p, _ in assignments]
        lines = {key: line for key, line in lines.items()
                 if not any(key[:len(c)] == c for c in changed)}
        lines.update({c: "from --set" for c in changed})     # errors there name the option
    return build_scene(data, source=Path(path), lines=lines)


def build_scene(data: dict, source: Path | None = None, lines: LineMap | None = None) -> ResolvedScene:
    """Validate a scene mapping and turn it into a ``ResolvedScene``.

    ``source`` (the YAML file) prefixes error messages with its name and is the
    folder relative to which ``.py`` plugins are found; ``lines`` (from
    ``load_yaml``) adds line numbers to error messages.
    """
    source = Path(source) if source is not None else None
    report = _Reporter(source, lines or {}, data)
    if not isinstance(data, dict):
        raise report.error((), "the top level must be a mapping of scene keys", data,
                           "a mapping with keys time, materials, discs, ...")
    try:
        scene = schema.Scene.model_validate(data)
    except ValidationError as err:
        raise _validation_error(err, report) from None

    materials = _materials(scene)
    discs = _discs(scene, materials, report)
    return ResolvedScene(
        dt=scene.time.dt,
        steps=_steps(scene.time),
        gravity=_gravity(scene.gravity),
        characteristic_length=scene.characteristic_length,
        materials=materials,
        discs=discs,
        contact=_contact(scene.contact),
        fixed_springs=_fixed_springs(scene, discs, report),
        point_loads=_point_loads(scene, discs, report),
        integrator=scene.integrator.name,
        solver=SolverSpec(
            name=scene.solver.name,
            tolerance=scene.solver.tolerance,
            max_iterations=scene.solver.max_iterations,
        ),
        output=OutputSpec(
            every=scene.output.every,
            history=scene.output.history,
            final_state=scene.output.final_state,
            series_every=scene.output.series_every,
        ),
        health=HealthSpec(**scene.health.model_dump()),
        probes=_probes(scene, discs, report),
        plugins=_plugins(scene, source, report),
        source=source.resolve() if source is not None else None,
        raw=scene.model_dump(mode="python"),
        warnings=_warnings(scene),
    )


# ================================================================ error messages


@dataclass(frozen=True)
class _Reporter:
    """Makes the one-line SceneError messages for one scene."""

    source: Path | None
    lines: LineMap
    data: Any

    def error(self, path: PathKey, problem: str, value: Any, allowed: str = "",
              more: int = 0) -> SceneError:
        """SceneError naming ``path`` (and its line), the problem, the value and what is allowed."""
        path = self._trim_to_data(path)
        text = format_path(path)
        line = self._line(path)
        if isinstance(line, str):
            text += f" ({line})"
        elif line is not None:
            text += f" (line {line})"
        text += f": {problem}; got {_show(value)}"
        if allowed:
            text += f"; allowed: {allowed}"
        if more:
            text += f" (and {more} more errors)"
        if self.source is not None:
            text = f"{self.source.name}: {text}"
        return SceneError(" ".join(text.split()))

    def _line(self, path: PathKey) -> int | str | None:
        """Line of the longest prefix of ``path`` known in the line map (or where else the
        value came from, e.g. "from --set")."""
        for end in range(len(path), 0, -1):
            if path[:end] in self.lines:
                return self.lines[path[:end]]
        return None

    def _trim_to_data(self, path: PathKey) -> PathKey:
        """Cut ``path`` where the data holds a scalar (``integrator: x`` -> ``integrator``)."""
        node = self.data
        for end, part in enumerate(path):
            if isinstance(node, dict) and part in node:
                node = node[part]
            elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
                node = node[part]
            elif isinstance(node, (dict, list)):
                return path
            else:
                return path[:end]
        return path


def _show(value: Any) -> str:
    """Short repr of an offending value."""
    text = repr(value)
    if len(text) > _MAX_VALUE_CHARS:
        text = text[: _MAX_VALUE_CHARS - 3] + "..."
    return text


def _validation_error(err: ValidationError, report: _Reporter) -> SceneError:
    """The SceneError for the first error pydantic found."""
    errors = err.errors(include_url=False)
    first = errors[0]
    loc = tuple(first["loc"])
    path = _data_path(loc)
    problem, value, allowed = _explain(first, loc)
    return report.error(path, problem, value, allowed, more=len(errors) - 1)


def _data_path(loc: tuple) -> PathKey:
    """Pydantic loc -> path in the scene data: drop the union tag of a discs entry."""
    if len(loc) > 2 and loc[0] == "discs" and isinstance(loc[1], int) \
            and loc[2] in schema.DISC_ENTRY_MODELS:
        loc = loc[:2] + loc[3:]
    return tuple(part for part in loc if part != "[key]")


_BOUNDS = {
    "greater_than": (">", "gt"),
    "greater_than_equal": (">=", "ge"),
    "less_than": ("<", "lt"),
    "less_than_equal": ("<=", "le"),
}


def _explain(error: dict, loc: tuple) -> tuple[str, Any, str]:
    """(what is wrong, offending value, what is allowed) for one pydantic error."""
    kind = error["type"]
    value = error.get("input")
    ctx = error.get("ctx") or {}
    if kind == schema.RULE_ERROR:
        return error["msg"], value, str(ctx.get("allowed", ""))
    if "[key]" in loc:
        return "a key must be a string", value, "string keys"
    if kind == "extra_forbidden":
        return "unknown key", value, "keys " + ", ".join(_keys_at(loc[:-1]))
    allowed = _describe_at(loc)
    if kind == "missing":
        given = ", ".join(map(str, value)) if isinstance(value, dict) else ""
        return "required key is missing", _Given(given), allowed
    if kind in _BOUNDS:
        symbol, name = _BOUNDS[kind]
        return f"must be {symbol} {_number(ctx.get(name))}", value, allowed
    if kind == "finite_number":
        return "must be a finite number", value, allowed
    if kind in ("too_short", "too_long"):
        return f"wrong number of items ({ctx.get('actual_length', '?')})", value, allowed
    if kind == "literal_error":
        return "not an allowed value", value, allowed or str(ctx.get("expected", ""))
    if kind.endswith("_type") or kind.endswith("_parsing") or kind == "int_from_float":
        return f"wrong type ({type(value).__name__})", value, allowed
    message = error["msg"]
    return message[:1].lower() + message[1:], value, allowed


class _Given(str):
    """The keys given, shown instead of the value for a missing key."""

    def __repr__(self) -> str:
        return f"keys [{self}]" if self else "no keys"


def _number(value: Any) -> str:
    """A bound as short text: 0.0 -> '0', 1e-10 -> '1e-10'."""
    return f"{value:g}" if isinstance(value, (int, float)) else str(value)


# ---------------------------------------------------- what the schema allows


def _walk_schema(loc: tuple) -> tuple[Any, tuple]:
    """(annotation, constraints) of the schema entry at a raw pydantic loc.

    Returns (None, ()) when the loc does not lead to a schema entry.
    """
    annotation: Any = schema.Scene
    constraints: tuple = ()
    for part in loc:
        annotation, _ = _unwrap(annotation)
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            field = annotation.model_fields.get(part) if isinstance(part, str) else None
            if field is None:
                return None, ()
            annotation, constraints = field.annotation, tuple(field.metadata)
        elif typing.get_origin(annotation) is list:
            annotation, constraints = typing.get_args(annotation)[0], ()
        elif typing.get_origin(annotation) is dict:
            annotation, constraints = typing.get_args(annotation)[1], ()
        elif part in schema.DISC_ENTRY_MODELS:
            annotation, constraints = schema.DISC_ENTRY_MODELS[part], ()
        else:
            return None, ()
    return annotation, constraints


def _unwrap(annotation: Any) -> tuple[Any, tuple]:
    """Strip ``Annotated`` (keeping its constraints) and ``X | None``."""
    meta: tuple = ()
    while True:
        origin = typing.get_origin(annotation)
        if origin is typing.Annotated:
            args = typing.get_args(annotation)
            annotation, meta = args[0], meta + tuple(args[1:])
            continue
        if origin in (typing.Union, types.UnionType):
            options = [a for a in typing.get_args(annotation) if a is not type(None)]
            if len(options) == 1 and len(options) < len(typing.get_args(annotation)):
                annotation = options[0]
                continue
        return annotation, _constraints_of(meta)


def _constraints_of(meta: tuple) -> tuple:
    """The annotated_types constraints in Annotated metadata (FieldInfo included)."""
    found: list = []
    for item in meta:
        if hasattr(item, "metadata"):  # a pydantic FieldInfo used as Annotated metadata
            found.extend(item.metadata)
        else:
            found.append(item)
    return tuple(found)


def _keys_at(loc: tuple) -> list[str]:
    """Allowed keys of the model at ``loc``."""
    annotation, _ = _unwrap(_walk_schema(loc)[0])
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return list(annotation.model_fields)
    return []


def _describe_at(loc: tuple) -> str:
    """Human text of what the schema allows at ``loc``."""
    annotation, constraints = _walk_schema(loc)
    if annotation is None:
        return ""
    return _describe(annotation, constraints)


def _describe(annotation: Any, constraints: tuple = ()) -> str:
    """Human text of a type and its constraints: 'number > -1 and < 1'."""
    annotation, meta = _unwrap(annotation)
    constraints = tuple(constraints) + meta
    lengths = _lengths(constraints)
    origin = typing.get_origin(annotation)
    if annotation is float:
        base = "number"
    elif annotation is bool:
        return "true or false"
    elif annotation is int:
        base = "integer"
    elif annotation is str:
        return "non-empty string" if lengths[0] else "string"
    elif origin is typing.Literal:
        return " | ".join(repr(v) for v in typing.get_args(annotation))
    elif origin is list:
        item = _describe(typing.get_args(annotation)[0])
        if lengths[0] is not None and lengths[0] == lengths[1]:
            return f"list of {lengths[0]} items: {item}"
        return f"list (at least {lengths[0] or 0} items) of: {item}"
    elif origin is dict:
        item = _describe(typing.get_args(annotation)[1])
        return f"mapping (at least {lengths[0] or 0} entries) of names to: {item}"
    elif isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "mapping with keys " + ", ".join(annotation.model_fields)
    elif origin in (typing.Union, types.UnionType):
        return "a disc mapping or {square_lattice | hexagonal | row: {...}}"
    else:
        return ""
    bounds = [f"{sym} {_number(getattr(c, attr))}" for c in constraints
              for cls, sym, attr in _BOUND_TYPES if isinstance(c, cls)]
    return base + (" " + " and ".join(bounds) if bounds else "")


_BOUND_TYPES = (
    (annotated_types.Gt, ">", "gt"),
    (annotated_types.Ge, ">=", "ge"),
    (annotated_types.Lt, "<", "lt"),
    (annotated_types.Le, "<=", "le"),
)


def _lengths(constraints: tuple) -> tuple[int | None, int | None]:
    """(min_length, max_length) found among constraints."""
    low = high = None
    for c in constraints:
        if isinstance(c, annotated_types.MinLen):
            low = c.min_length
        elif isinstance(c, annotated_types.MaxLen):
            high = c.max_length
    return low, high


# ===================================================================== building


def _steps(time: schema.Time) -> int:
    """Number of steps: given, or round(end / dt)."""
    if time.steps is not None:
        return time.steps
    return int(round(time.end / time.dt))


def _gravity(gravity: list[float] | None) -> np.ndarray | None:
    """Gravity vector, or None when absent or zero."""
    if gravity is None or (gravity[0] == 0 and gravity[1] == 0):
        return None
    return np.array(gravity, dtype=np.float64)


#: Poisson's ratio of an isotropic solid lies in (-1, 0.5]; the disc model's plane-stress
#: modulus E / (1 - nu) stays finite up to 1, so the schema allows (-1, 1)
PHYSICAL_POISSON = 0.5


def _warnings(scene: schema.Scene) -> tuple[str, ...]:
    return tuple(f"materials.{name}.poisson = {m.poisson:g} is above {PHYSICAL_POISSON:g}, the largest "
                 f"Poisson's ratio of an isotropic solid; the disc model accepts it (E / (1 - nu) is "
                 f"finite below 1)" for name, m in scene.materials.items() if m.poisson > PHYSICAL_POISSON)


def _materials(scene: schema.Scene) -> Materials:
    """Material table, in the order written."""
    items = list(scene.materials.values())
    return Materials(
        names=tuple(scene.materials),
        density=np.array([m.density for m in items], dtype=np.float64),
        young=np.array([m.young for m in items], dtype=np.float64),
        poisson=np.array([m.poisson for m in items], dtype=np.float64),
        viscosity=np.array([m.viscosity for m in items], dtype=np.float64),
    )


@dataclass
class _Block:
    """Discs from one `discs` entry: centres plus per-block properties."""

    center: np.ndarray                 # (k, 2)
    radius: float
    material: int
    group: str
    velocity: list[float]
    angular_velocity: float = 0.0
    strain: float = 0.0
    strain_rate: float = 0.0


def _discs(scene: schema.Scene, materials: Materials, report: _Reporter) -> Discs:
    """Expand every `discs` entry, in order, into the disc arrays."""
    blocks = [_block(entry, index, materials, report) for index, entry in enumerate(scene.discs)]
    blocks = [b for b in blocks if len(b.center)]
    if not blocks:  # cannot happen with the schema's minimums; kept as a guard
        raise report.error(("discs",), "no disc after expanding the generators", [], "at least one disc")
    counts = [len(b.center) for b in blocks]
    if sum(counts) > MAX_DISCS:
        raise report.error(("discs",), f"the entries make {sum(counts):,} discs", len(scene.discs),
                           f"at most {MAX_DISCS:,} discs in a scene")

    def per_disc(attr: str, dtype: Any) -> np.ndarray:
        return np.repeat(np.array([getattr(b, attr) for b in blocks], dtype=dtype), counts, axis=0)

    return Discs(
        center=np.concatenate([b.center for b in blocks]).astype(np.float64),
        radius=per_disc("radius", np.float64),
        material=per_disc("material", np.int64),
        group=per_disc("group", np.str_),
        velocity=per_disc("velocity", np.float64),
        angular_velocity=per_disc("angular_velocity", np.float64),
        strain=per_disc("strain", np.float64),
        strain_rate=per_disc("strain_rate", np.float64),
    )


def _block(entry: BaseModel, index: int, materials: Materials, report: _Reporter) -> _Block:
    """The discs of one `discs` entry."""
    if isinstance(entry, schema.Disc):
        return _Block(
            center=np.array([entry.center], dtype=np.float64),
            radius=entry.radius,
            material=_material_index(entry.material, ("discs", index, "material"), materials, report),
            group=entry.group,
            velocity=entry.velocity,
            angular_velocity=entry.angular_velocity,
            strain=entry.strain,
            strain_rate=entry.strain_rate,
        )
    kind = schema.disc_entry_kind(entry)
    generator = getattr(entry, kind)
    count = generator.count if kind == "row" else generator.rows * generator.columns
    if count > MAX_DISCS:
        field = "count" if kind == "row" else "rows"
        raise report.error(("discs", index, kind, field), f"would make {count:,} discs", getattr(generator, field),
                           f"at most {MAX_DISCS:,} discs in a scene")
    centers = _GENERATORS[kind](generator)
    return _Block(
        center=centers,
        radius=generator.radius,
        material=_material_index(generator.material, ("discs", index, kind, "material"), materials, report),
        group=generator.group,
        velocity=generator.velocity,
    )


def _material_index(name: str, path: PathKey, materials: Materials, report: _Reporter) -> int:
    """Index of a material name, or a SceneError listing the names."""
    if name not in materials.names:
        raise report.error(path, "unknown material", name,
                           "one of " + ", ".join(repr(n) for n in materials.names))
    return materials.names.index(name)


def _spacing(generator: schema._GeneratorBase) -> float:
    """Centre distance of a generator: given, or 2 * radius (touching)."""
    return generator.spacing if generator.spacing is not None else 2.0 * generator.radius


def square_lattice_centers(lattice: schema.SquareLattice) -> np.ndarray:
    """Centres of a square lattice, row by row from the bottom, left to right."""
    s = _spacing(lattice)
    rows, cols = np.divmod(np.arange(lattice.rows * lattice.columns), lattice.columns)
    return np.column_stack([lattice.origin[0] + cols * s, lattice.origin[1] + rows * s])


def hexagonal_centers(hexagonal: schema.Hexagonal) -> np.ndarray:
    """Centres of a hexagonal packing, row by row from the bottom, left to right."""
    s = _spacing(hexagonal)
    row_height = s * math.sqrt(3.0) / 2.0
    centers = []
    for k in range(hexagonal.rows):
        odd = k % 2 == 1
        count = hexagonal.columns - 1 if odd and hexagonal.alternate == "shorter" else hexagonal.columns
        x0 = hexagonal.origin[0] + (s / 2.0 if odd else 0.0)
        y = hexagonal.origin[1] + k * row_height
        centers.extend((x0 + j * s, y) for j in range(count))
    return np.array(centers, dtype=np.float64).reshape(-1, 2)


def row_centers(row: schema.Row) -> np.ndarray:
    """Centres of a straight row along the unit vector of ``direction``."""
    direction = np.array(row.direction, dtype=np.float64)
    direction /= np.hypot(direction[0], direction[1])
    steps = np.arange(row.count, dtype=np.float64) * _spacing(row)
    return np.array(row.start, dtype=np.float64) + steps[:, None] * direction


_GENERATORS = {
    "square_lattice": square_lattice_centers,
    "hexagonal": hexagonal_centers,
    "row": row_centers,
}


def _contact(contact: schema.Contact | None) -> ContactSpec | None:
    """Contact laws, or None when the scene has no `contact`."""
    if contact is None:
        return None
    shear = None
    if contact.shear is not None:
        shear = LawSpec(
            law=contact.shear.law,
            stiffness=contact.shear.stiffness,
            friction=contact.shear.friction,
            parameters=dict(contact.shear.parameters),
        )
    return ContactSpec(
        normal=LawSpec(
            law=contact.normal.law,
            stiffness=contact.normal.stiffness,
            parameters=dict(contact.normal.parameters),
        ),
        shear=shear,
        detection=Detection(
            policy=contact.detection.policy,
            search_distance=contact.detection.search_distance,
            max_iterations=contact.detection.max_iterations,
            skin=contact.detection.skin,
        ),
    )


def _probes(scene: schema.Scene, discs: Discs, report: _Reporter) -> tuple[ProbeSpec, ...]:
    """The probes, with their disc indices checked and their names unique."""
    out, seen = [], set()
    for index, probe in enumerate(scene.probes):
        base = ("probes", index)
        if probe.name in seen:
            raise report.error(base + ("name",), "probe name used twice", probe.name, "a unique name")
        seen.add(probe.name)
        if probe.disc is not None:
            _check_disc_index(probe.disc, base + ("disc",), discs.count, report)
        for k, value in enumerate(probe.discs or ()):
            _check_disc_index(value, base + ("discs", k), discs.count, report)
        data = probe.model_dump()
        data["discs"] = tuple(probe.discs) if probe.discs is not None else None
        out.append(ProbeSpec(**data))
    return tuple(out)


def _check_disc_index(value: int, path: PathKey, count: int, report: _Reporter) -> int:
    """A disc index in [0, count), or a SceneError."""
    if not 0 <= value < count:
        raise report.error(path, "disc index out of range", value,
                           f"integer in [0, {count}) (the scene has {count} discs)")
    return value


def _selected_discs(spring: schema.FixedSpringInput, index: int, discs: Discs,
                    report: _Reporter) -> np.ndarray:
    """Indices of the discs a fixed spring selects (non-empty)."""
    base = ("fixed_springs", index)
    if spring.group is not None:
        selected = np.flatnonzero(discs.group == spring.group)
        if selected.size == 0:
            groups = sorted(set(discs.group.tolist()) - {""})
            allowed = ", ".join(repr(g) for g in groups) if groups else "none (no disc has a group)"
            raise report.error(base + ("group",), "no disc in this group", spring.group,
                               f"one of the groups {allowed}")
        return selected
    if spring.disc is not None:
        return np.array([_check_disc_index(spring.disc, base + ("disc",), discs.count, report)],
                        dtype=np.int64)
    seen: set[int] = set()
    for position, value in enumerate(spring.discs):
        _check_disc_index(value, base + ("discs", position), discs.count, report)
        if value in seen:
            raise report.error(base + ("discs", position), "disc listed twice", value,
                               "each disc index once")
        seen.add(value)
    return np.array(spring.discs, dtype=np.int64)


def _fixed_springs(scene: schema.Scene, discs: Discs, report: _Reporter) -> FixedSprings:
    """One spring row per selected disc of every `fixed_springs` entry."""
    disc_rows, points, stiffness, restoring = [], [], [], []
    for index, spring in enumerate(scene.fixed_springs):
        selected = _selected_discs(spring, index, discs, report)
        if spring.point is not None and selected.size != 1:
            raise report.error(("fixed_springs", index, "point"),
                               f"a point needs exactly one selected disc, {selected.size} are selected",
                               spring.point,
                               "omit point (each spring at its disc centre) or select one disc")
        disc_rows.append(selected)
        if spring.point is not None:
            points.append(np.array([spring.point], dtype=np.float64))
        else:
            points.append(discs.center[selected])
        stiffness.append(np.full(selected.size, spring.stiffness, dtype=np.float64))
        restoring.append(np.full(selected.size, spring.mode == "total", dtype=bool))
    return FixedSprings(
        disc=_join(disc_rows, np.int64),
        point=_join(points, np.float64, width=2),
        stiffness=_join(stiffness, np.float64),
        restoring=_join(restoring, bool),
    )


def _point_loads(scene: schema.Scene, discs: Discs, report: _Reporter) -> PointLoads:
    """Point loads; the point defaults to the disc centre."""
    disc_rows, points, forces = [], [], []
    for index, load in enumerate(scene.point_loads):
        disc = _check_disc_index(load.disc, ("point_loads", index, "disc"), discs.count, report)
        disc_rows.append(disc)
        points.append(load.point if load.point is not None else discs.center[disc].tolist())
        forces.append(load.force)
    return PointLoads(
        disc=np.array(disc_rows, dtype=np.int64),
        point=np.array(points, dtype=np.float64).reshape(-1, 2),
        force=np.array(forces, dtype=np.float64).reshape(-1, 2),
    )


def _join(parts: list[np.ndarray], dtype: Any, width: int | None = None) -> np.ndarray:
    """Concatenate arrays; an empty array of the right shape when there are none."""
    if not parts:
        return np.zeros((0, width) if width else (0,), dtype=dtype)
    return np.concatenate(parts).astype(dtype)


def _plugins(scene: schema.Scene, source: Path | None, report: _Reporter) -> tuple[str, ...]:
    """Module names as given; ``.py`` paths made absolute (relative to the scene file)."""
    base = source.resolve().parent if source is not None else Path.cwd()
    resolved = []
    for index, plugin in enumerate(scene.plugins):
        if not plugin.endswith(".py"):
            resolved.append(plugin)
            continue
        path = Path(plugin).expanduser()
        path = (path if path.is_absolute() else base / path).resolve()
        if not path.is_file():
            raise report.error(("plugins", index), f"plugin file not found ({path})", plugin,
                               "a module name or an existing .py file (relative to the scene file)")
        resolved.append(str(path))
    return tuple(resolved)
