"""Validated scene -> ``ResolvedScene`` arrays.

``build_scene`` validates a scene mapping with the pydantic schema
(``ddaframe.scene.schema.Scene``), expands the disc generators, resolves the
references (materials, groups, disc indices, plugin files), loads the scene's plugins,
checks each contact law slot against the term registry (the law exists and has the
slot's role; its ``parameters`` are the law's and within their declared ranges) and
returns the ``ResolvedScene`` the Model consumes, with the SHA-256 of every file the scene
reads (``input_files``: disc files, series frames, tables, plugin files).

Every problem raises a one-line ``SceneError`` made by ``ddaframe.scene.messages``
(which describes the format), e.g. ``case2.yaml: discs[3].radius (line 17): must be > 0;
got -0.1; allowed: number > 0``.
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from ddaframe.errors import PluginError
from ddaframe.scene import schema
from ddaframe.scene.resolved import (
    ResolvedScene,
    Stepping,
    ContactSpec,
    Detection,
    Discs,
    FixedSprings,
    LawSpec,
    NewtonSpec,
    PairOverride,
    Materials,
    HealthSpec,
    OutputSpec,
    ProbeSpec,
    PointLoads,
    SolverSpec,
    Walls,
    MotionSpec,
    PrescribedMotion,
)
from ddaframe.scene.loader import LineMap, PathKey, load_yaml
from ddaframe.scene.messages import Given, Reporter, validation_error
from ddaframe.terms.base import Phase
from ddaframe.terms.contact_terms import SLOT_LAWS
from ddaframe.timefunctions import (TimeFunction, TimeFunctionError, VectorFunction, table_path, time_function,
                                   vector_function)

#: largest |x| or |y| of a disc centre, in m (squared distances stay finite)
MAX_COORDINATE = schema.MAX_COORDINATE
#: discs a scene may hold (a guard against a typo asking for 10^12 discs)
MAX_DISCS = 10_000_000


# ===================================================================== public API


def build_scene_from_file(path: str | Path, assignments=()) -> ResolvedScene:
    """Load a YAML scene file and build it (errors carry the file name and line).

    ``assignments``: ``(dotted path, value)`` changes (or ``"path=value"`` strings, the
    command line's ``--set``; ``overrides.as_pairs``) applied before validation; their
    entries lose the file's line numbers."""
    from .overrides import apply_assignments, as_pairs
    assignments = as_pairs(assignments)
    data, lines = load_yaml(path)
    if assignments:
        changed = [tuple(int(k) if k.isdigit() else k for k in p.split("."))
                   for p, _ in assignments]
        # the mappings a change makes (materials.new of materials.new.density=1) came from it too
        made = {c[:end] for c in changed for end in range(1, len(c)) if not _in_data(data, c[:end])}
        data = apply_assignments(data, assignments)
        lines = {key: line for key, line in lines.items()
                 if not any(key[:len(c)] == c for c in changed)}
        lines.update({c: "from --set" for c in [*changed, *made]})     # errors there name the option
    return build_scene(data, source=Path(path), lines=lines)


def _in_data(data, path: tuple) -> bool:
    """Whether the key path (names and list indices) is in the scene mapping ``data``."""
    node = data
    for part in path:
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
            node = node[part]
        else:
            return False
    return True


class _Cycle(Exception):
    """A mapping or list of the scene that contains itself, at ``path``."""

    def __init__(self, path: tuple):
        super().__init__(path)
        self.path = path


def _plain(value: Any, path: tuple = (), within: frozenset = frozenset()) -> Any:
    """``value`` with numpy's numbers and arrays as Python's (a scene built in Python from
    numpy values: np.int64 steps, an array centre), through mappings and lists. A mapping
    or list that contains itself (a YAML alias inside its own anchor, ``probes: &p [*p]``,
    or a dict put into itself) raises ``_Cycle`` at its path (it was a RecursionError)."""
    if isinstance(value, (dict, list, tuple)):
        if id(value) in within:
            raise _Cycle(path)
        within = within | {id(value)}
        if isinstance(value, dict):
            return {k: _plain(v, path + (k,), within) for k, v in value.items()}
        return [_plain(v, path + (i,), within) for i, v in enumerate(value)]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def build_scene(data: dict, source: Path | None = None, lines: LineMap | None = None) -> ResolvedScene:
    """Validate a scene mapping and turn it into a ``ResolvedScene``.

    ``source`` (the YAML file) prefixes error messages with its name and is the
    folder relative to which ``.py`` plugins are found; ``lines`` (from
    ``load_yaml``) adds line numbers to error messages.
    """
    source = Path(source) if source is not None else None
    try:
        data = _plain(data)
    except _Cycle as cycle:
        raise Reporter(source, lines or {}, data).error(
            cycle.path, "the value contains itself (an alias inside its own anchor, or a mapping "
            "or list put into itself)", "a cycle", "a value that does not contain itself") from None
    report = Reporter(source, lines or {}, data)
    if not isinstance(data, dict):
        raise report.error((), "the top level must be a mapping of scene keys", data,
                           "a mapping with keys time, materials, discs, ...")
    data, lines = _tangential_is_shear(data, lines or {}, report)
    report = Reporter(source, lines, data)
    try:
        scene = schema.Scene.model_validate(data)
    except ValidationError as err:
        raise validation_error(err, report) from None

    materials = _materials(scene)
    discs = _discs(scene, materials, report)
    fixed_springs = _fixed_springs(scene, discs, report)
    _check_rigid(discs, materials, report)
    walls = _walls(scene, materials, report)
    prescribed = _prescribed_motion(scene, discs, report)
    point_loads = _point_loads(scene, discs, report)
    probes = _probes(scene, discs, walls.names, report)
    plugins = _plugins(scene, source, report)
    _load_plugins(scene, plugins, report)          # their laws are looked up in `contact`
    terms = _named_terms(scene, report)
    return ResolvedScene(
        dt=scene.time.dt,
        steps=_steps(scene.time),
        stepping=_stepping(scene.time),
        gravity=_gravity(scene.gravity),
        characteristic_length=scene.characteristic_length,
        materials=materials,
        discs=discs,
        contact=_contact(scene.contact, materials, report),
        fixed_springs=fixed_springs,
        point_loads=point_loads,
        integrator=scene.integrator.name,
        walls=walls,
        prescribed_motion=prescribed,
        dynamics=scene.integrator.dynamics,
        rho_infinity=scene.integrator.rho_infinity,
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
        probes=probes,
        plugins=plugins,
        terms=terms,
        source=source.resolve() if source is not None else None,
        raw=scene.model_dump(mode="python"),
        input_files=_input_files(scene, plugins, report),
        warnings=_warnings(scene) + _indefinite_slip(scene, discs, materials) + _far_from_origin(discs),
    )


# ===================================================================== building


def _stepping(time: schema.Time) -> Stepping | None:
    """Error-controlled steps, or None for steps of dt."""
    if time.tolerance is None:
        return None
    low = max(1e-6 * time.dt, schema.SMALLEST_STEP) if time.dt_min is None else time.dt_min
    return Stepping(time.tolerance, time.end, min(low, time.dt),
                    float("inf") if time.dt_max is None else time.dt_max)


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
    out = [f"materials.{name}.poisson = {m.poisson!r} is above {PHYSICAL_POISSON:g}, the largest "
           f"Poisson's ratio of an isotropic solid; the disc model accepts it (E / (1 - nu) is "
           f"finite below 1)" for name, m in scene.materials.items() if m.poisson > PHYSICAL_POISSON]
    integ = scene.integrator
    if "rho_infinity" in integ.model_fields_set and integ.name != "generalized_alpha":
        out.append(f"integrator.rho_infinity = {integ.rho_infinity:g} does nothing under {integ.name}: only "
                   f"generalized_alpha uses it (integrator: {{name: generalized_alpha, rho_infinity: "
                   f"{integ.rho_infinity:g}}})")
    t = scene.time
    end = t.end if t.end is not None else t.dt * _steps(t)
    if t.tolerance is None and t.end is not None and abs(t.end / t.dt - _steps(t)) > 1e-9 * t.end / t.dt:
        out.append(f"time.end = {t.end!r} s is not a whole number of steps of dt = {t.dt!r} s "
                   f"({t.end / t.dt:.12g}): the run takes {_steps(t)} steps and ends at "
                   f"{_steps(t) * t.dt!r} s")
    out += [f"probes[{k}].time = {p.time:g} s is after the end of the run ({end:g} s): the probe "
            f"{p.name!r} will have no value (null in summary.json)"
            for k, p in enumerate(scene.probes)
            if p.reduce in ("at", "mean_from") and p.time is not None and p.time > end * (1 + 1e-12)]
    for key, every in (("every", scene.output.every if scene.output.history else None),
                       ("series_every", scene.output.series_every)):
        if t.tolerance is not None and every == 1:
            out.append(f"time.tolerance with output.{key} = 1: the steps land on every output time "
                       f"(k dt = k {t.dt:g} s), so no step exceeds dt; set output.{key} to the output "
                       f"spacing in steps of dt (e.g. output.{key} = 10 for outputs every {10 * t.dt:g} s)")
    if t.tolerance is not None and scene.integrator.name == "shi" and scene.contact is not None:
        out.append("time.tolerance with integrator shi: its first-order estimate asks for very short steps "
                   "where contacts close, rest or chatter (seven discs falling on a floor: 53,661 steps "
                   "of about 3e-6 s at tolerance 0.1, against 250 with generalized_alpha); a second-order "
                   "integrator (generalized_alpha, trapezoidal) suits error-controlled granular runs "
                   "(docs/accuracy.md)")
    if t.tolerance is not None and scene.integrator.name == "central_difference" and t.dt_max is None:
        out.append("time.tolerance with integrator central_difference and no time.dt_max: the error "
                   "estimate does not bound the steps by the explicit limit 2 / omega_max, and a step "
                   "above it gains energy (a bed struck by a disc at tolerance 0.999: +80 %, below the "
                   "energy monitor's threshold); set time.dt_max below the limit `ddaframe check "
                   "--explicit-limit` gives")
    return tuple(out)


#: the float spacing at the discs' coordinates, over the smallest radius, above which the
#: scene warns: a step's motion of a millionth of that radius is then lost to rounding
FAR_SPACING = 1e-6


def _far_from_origin(discs: Discs) -> tuple[str, ...]:
    """A warning where the centres are so far from the origin that the float spacing there
    is above FAR_SPACING of the smallest radius (a disc at x = 1e16 m, where the spacing is
    2 m, did not move at 1 m/s)."""
    if not discs.count:
        return ()
    reach = float(np.max(np.abs(discs.center)))
    small = float(np.min(discs.radius))
    spacing = float(np.spacing(reach))
    if not spacing > FAR_SPACING * small:
        return ()
    return (f"discs: centres up to {reach:.3g} m from the origin, where floats are {spacing:.3g} m apart "
            f"({spacing / small:.3g} of the smallest radius, {small:.3g} m): motions below that are lost "
            f"to rounding; move the scene's origin near the discs",)


#: the most contacts a disc of a packing of equal discs has in 2D (hexagonal): their slip
#: blocks share its inertia
SLIP_CONTACTS = 6


def _indefinite_slip(scene: schema.Scene, discs: Discs, materials: Materials) -> tuple[str, ...]:
    """The warning of a ``shear_contact`` whose slip blocks can make the step's matrix
    indefinite (docs/formulation.md §4.9). A sliding contact adds C_ns = C_sn = (mu/2) kn in
    its (normal, shear) frame and nothing to C_ss, so the frame's 2 x 2 block with the
    inertia's b = (1 - alpha_m) m_s / (beta dt^2) on the shear side is positive definite only
    if b > mu^2 kn / 4 (the normal side's inertia, which helps, left out). For one pair of
    free discs of mass m, m_s = m / 6 (each side's tangential mass at the contact point is
    m / 3, with its rotation): indefinite where R = 3 mu^2 kn beta dt^2 / (2 (1 - alpha_m) m)
    > 1. Where a disc slides at several contacts they share its inertia; splitting it among
    at most ``SLIP_CONTACTS`` contacts keeps every block definite while SLIP_CONTACTS R <= 1,
    so the warning is from there (a 3 x 3 block of sliding discs turned indefinite from
    R = 0.54, a hexagonal cluster of 7 from 0.42). Checked for the lightest disc, the
    largest friction and normal stiffness of the scene (its pair values included) and the
    largest step (an error-controlled run's: dt_max or its output spacing, the smaller). Not checked:
    normal laws whose stiffness comes from the materials (hertz), and ``conserving``, whose
    form of the law has no C_ns."""
    c = scene.contact
    if c is None or c.shear is None or c.shear.law != "shear_contact" or not discs.count:
        return ()
    integrator = scene.integrator.name
    if integrator in ("central_difference", "conserving"):      # (no matrix; no C_ns)
        return ()
    from ddaframe.integrators import make_integrator
    scheme = make_integrator(integrator, scene.integrator.rho_infinity)
    stiffness = [c.normal.stiffness or 0.0] + [p.normal["stiffness"] for p in c.pairs
                                                if p.normal and "stiffness" in p.normal]
    friction = [c.shear.friction] + [p.shear["friction"] for p in c.pairs if p.shear and "friction" in p.shear]
    kn, mu = max(float(k) for k in stiffness), max(float(f) for f in friction)
    t = scene.time
    dt = t.dt
    if t.tolerance is not None:         # its steps grow up to dt_max and land on every output time
        spacings = [t.dt * k for k in (scene.output.every if scene.output.history else None,
                                       scene.output.series_every) if k]
        dt = min(spacings + [t.end] + ([t.dt_max] if t.dt_max is not None else []))
    mass = float(np.min(materials.density[discs.material] * np.pi * discs.radius ** 2))
    ratio = SLIP_CONTACTS * 3.0 * mu * mu * kn * scheme.beta * dt * dt / (2.0 * (1.0 - scheme.alpha_m) * mass)
    if not ratio > 1.0:
        return ()
    return (f"contact.shear: shear_contact with friction {mu:g} and normal stiffness {kn:g} kN/m at "
            f"steps of {dt:g} s under {integrator}: where the lightest discs ({mass:.3g} t) slide at up "
            f"to {SLIP_CONTACTS} contacts each, the law's slip blocks can make the step's matrix indefinite "
            f"({SLIP_CONTACTS} x 3 mu^2 kn beta dt^2 / (2 (1 - alpha_m) m) = {ratio:.3g} > 1, "
            f"docs/formulation.md §4.9), so the solves give no reliable increments and the open-close "
            f"iteration may not settle; steps below {dt / math.sqrt(ratio):.3g} s keep it definite, or "
            f"coulomb_friction (its slip adds no block)",)


def _materials(scene: schema.Scene) -> Materials:
    """Material table, in the order written."""
    items = list(scene.materials.values())
    return Materials(
        names=tuple(scene.materials),
        density=np.array([m.density for m in items], dtype=np.float64),
        young=np.array([m.young for m in items], dtype=np.float64),
        poisson=np.array([m.poisson for m in items], dtype=np.float64),
        viscosity=np.array([m.viscosity for m in items], dtype=np.float64),
        rigid=np.array([m.rigid for m in items], dtype=bool),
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
    per_disc: bool = False             # radius ... strain hold one value per disc (packings)


def _discs(scene: schema.Scene, materials: Materials, report: Reporter) -> Discs:
    """Expand every `discs` entry, in order, into the disc arrays."""
    blocks = [_block(entry, index, materials, report) for index, entry in enumerate(scene.discs)]
    for index, b in enumerate(blocks):
        reach = float(np.max(np.abs(b.center), initial=0.0))
        if not reach <= MAX_COORDINATE:       # distances of such points overflow
            raise report.error(("discs", index), f"the entry puts a disc centre at {reach:.3g} m", reach,
                               f"centres within {MAX_COORDINATE:g} m of the origin")
        size = float(np.max(b.radius, initial=0.0))
        if not size <= schema.LARGEST_LENGTH:     # (a moment of inertia of such a disc overflows)
            raise report.error(("discs", index), f"the entry has a disc of radius {size:.3g} m", size,
                               f"radii up to {schema.LARGEST_LENGTH:g} m")
        small = float(np.min(b.radius, initial=np.inf))
        if not small >= schema.SMALLEST_LENGTH:   # (its moment of inertia underflows)
            raise report.error(("discs", index), f"the entry has a disc of radius {small:.3g} m", small,
                               f"radii from {schema.SMALLEST_LENGTH:g} m")
    blocks = [b for b in blocks if len(b.center)]
    if not blocks:  # cannot happen with the schema's minimums; kept as a guard
        raise report.error(("discs",), "no disc after expanding the generators", [], "at least one disc")
    counts = [len(b.center) for b in blocks]
    if sum(counts) > MAX_DISCS:
        raise report.error(("discs",), f"the entries make {sum(counts):,} discs", len(scene.discs),
                           f"at most {MAX_DISCS:,} discs in a scene")

    def per_disc(attr: str, dtype: Any) -> np.ndarray:
        if not any(b.per_disc for b in blocks):
            return np.repeat(np.array([getattr(b, attr) for b in blocks], dtype=dtype), counts, axis=0)
        return np.concatenate([np.asarray(getattr(b, attr), dtype=dtype) if b.per_disc else
                               np.repeat(np.array([getattr(b, attr)], dtype=dtype), len(b.center), axis=0)
                               for b in blocks])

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


def _block(entry: BaseModel, index: int, materials: Materials, report: Reporter) -> _Block:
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
    if kind in schema.PACKING_KEYS:
        return _packing_block(kind, getattr(entry, kind), index, materials, report)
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


def _packing_block(kind: str, spec: Any, index: int, materials: Materials, report: Reporter) -> _Block:
    """The discs of a packing, a disc file or a series frame (``ddaframe.packing``, imported
    only for a scene that has one); paths are relative to the scene file's folder."""
    from ddaframe import packing
    folder = report.source.resolve().parent if report.source is not None else Path.cwd()
    try:
        d = packing.entry_discs(kind, spec, folder, materials.names)
    except packing.EntryProblem as p:
        raise report.error(("discs", index, kind) + p.field, p.problem, p.value, p.allowed) from None
    return _Block(center=d.center, radius=d.radius, material=d.material, group=d.group,
                  velocity=d.velocity, angular_velocity=d.angular_velocity, strain=d.strain,
                  strain_rate=d.strain_rate, per_disc=True)


def _material_index(name: str, path: PathKey, materials: Materials, report: Reporter) -> int:
    """Index of a material name, or a SceneError listing the names."""
    if name not in materials.names:
        raise report.error(path, "unknown material", name,
                           "one of " + ", ".join(repr(n) for n in materials.names))
    return materials.names.index(name)


def _check_rigid(discs: Discs, materials: Materials, report: Reporter) -> None:
    """Rigid discs have no strain unknown: their initial strain and strain rate are zero."""
    rigid = materials.rigid[discs.material]
    bad = np.flatnonzero(rigid & ((discs.strain != 0.0) | (discs.strain_rate != 0.0)))
    if bad.size:
        k = int(bad[0])
        field = "strain" if discs.strain[k] != 0.0 else "strain_rate"
        raise report.error(("discs",), f"disc {k} is of the rigid material "
                           f"{materials.names[discs.material[k]]!r} but has {field} {getattr(discs, field)[k]:g}",
                           float(getattr(discs, field)[k]), "0 for a rigid disc (or rigid: false)")


def _walls(scene: schema.Scene, materials: Materials, report: Reporter) -> Walls:
    """Every wall split into its segments (a vertex shared by segments, of one wall or of
    several, counts once: ``contact.walls``)."""
    if not scene.walls:
        return Walls()
    start, end, wall, material, names = [], [], [], [], []
    motions = []
    for w, spec in enumerate(scene.walls):
        index = _material_index(spec.material, ("walls", w, "material"), materials, report)
        pts = np.asarray(spec.points + (spec.points[:1] if spec.closed else []), dtype=float)
        k = pts.shape[0] - 1
        start.append(pts[:-1]), end.append(pts[1:])
        wall.append(np.full(k, w)), material.append(np.full(k, index))
        names.append(spec.name or f"wall{w}")
        motions.append(_motion(spec.motion, ("walls", w, "motion"), report))
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise report.error(("walls", names.index(dup) + 1 + names[names.index(dup) + 1:].index(dup), "name"),
                           "wall name used twice", dup, "a different name for every wall")
    return Walls(names=tuple(names), start=np.concatenate(start), end=np.concatenate(end),
                 wall=np.concatenate(wall).astype(np.int64), material=np.concatenate(material).astype(np.int64),
                 motion=tuple(motions))


def _motion(spec: schema.MotionInput | None, path: PathKey, report: Reporter) -> MotionSpec | None:
    """The resolved motion of a ``motion``-like entry (None: at rest)."""
    if spec is None:
        return None
    kind = "velocity" if spec.velocity is not None else "displacement"
    function = _time_vector(getattr(spec, kind), path + (kind,), report)
    if kind == "displacement":      # from the initial position: 0 at t = 0, else a jump there
        start = np.asarray(function.value(0.0), dtype=float)
        moved = np.flatnonzero(start != 0.0)
        if moved.size:
            k = int(moved[0])
            raise report.error(path + ("displacement", k), "a displacement is from the initial position, "
                               "so at t = 0 it is 0 (else the body would start away from where the scene "
                               "puts it)", float(start[k]), "a function that is 0 at t = 0 (a sine's offset, a "
                               "table from 0), or a velocity")
    return MotionSpec(kind, function)


def _prescribed_motion(scene: schema.Scene, discs: Discs, report: Reporter) -> tuple:
    """Every ``prescribed_motion`` entry with its discs (no disc in two entries)."""
    out, seen = [], {}
    for index, entry in enumerate(scene.prescribed_motion):
        base = ("prescribed_motion", index)
        selected = _selected_discs(entry, index, discs, report, base)
        for k in selected.tolist():
            if k in seen:
                raise report.error(base, f"disc {k} is already prescribed by prescribed_motion[{seen[k]}]",
                                   k, "each disc in at most one entry")
            seen[k] = index
        out.append(PrescribedMotion(selected, _motion(entry, base, report)))
    return tuple(out)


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


def _contact(contact: schema.Contact | None, materials: Materials, report: Reporter) -> ContactSpec | None:
    """Contact laws, checked against the term registry; None when the scene has no `contact`."""
    if contact is None:
        return None
    normal = LawSpec(
        law=contact.normal.law,
        stiffness=contact.normal.stiffness,
        parameters=_law_parameters("normal", contact.normal, report),
    )
    shear = None
    if contact.shear is not None and contact.shear.stiffness is None and contact.normal.stiffness is None \
            and "stiffness" in _law_class("shear", contact.shear.law, report).slot_keys:
        raise report.error(("contact", "shear"), "contact.shear.stiffness is required when "
                           "contact.normal gives no stiffness to default to", Given("no stiffness"),
                           "stiffness: number > 0")
    if contact.shear is not None:
        shear = LawSpec(
            law=contact.shear.law,
            stiffness=contact.shear.stiffness,
            friction=contact.shear.friction,
            parameters=_law_parameters("shear", contact.shear, report),
        )
    others = {slot: LawSpec(law=getattr(contact, slot).law,
                            parameters=_law_parameters(slot, getattr(contact, slot), report))
              for slot in ("damping", "rolling", "cohesion") if getattr(contact, slot) is not None}
    return ContactSpec(
        normal=normal,
        shear=shear,
        **others,
        newton=NewtonSpec(tolerance=contact.newton.tolerance, max_iterations=contact.newton.max_iterations,
                          round_tolerance=contact.newton.round_tolerance),
        pairs=_pair_overrides(contact, materials, report),
        detection=Detection(
            policy=contact.detection.policy,
            search_distance=contact.detection.search_distance,
            max_iterations=contact.detection.max_iterations,
            skin=contact.detection.skin,
        ),
    )




def _tangential_is_shear(data: dict, lines: LineMap, report: Reporter) -> tuple[dict, LineMap]:
    """``contact.tangential`` (and ``tangential`` in ``contact.pairs`` entries) is the other
    name of the ``shear`` slot (LAMMPS and LIGGGHTS say tangential): renamed before
    validation, with its line numbers; messages then name it ``shear``."""
    contact = data.get("contact")
    if not isinstance(contact, dict):
        return data, lines
    renamed = {}

    def rename(mapping: dict, path: tuple) -> dict:
        if "tangential" not in mapping:
            return mapping
        if "shear" in mapping:
            raise report.error(path + ("tangential",), "given beside shear: they are one slot",
                               Given("tangential, shear"), "one of tangential or shear")
        renamed[path + ("tangential",)] = path + ("shear",)
        return {("shear" if k == "tangential" else k): v for k, v in mapping.items()}

    contact = rename(contact, ("contact",))
    if isinstance(contact.get("pairs"), list):
        contact = {**contact, "pairs": [rename(e, ("contact", "pairs", k)) if isinstance(e, dict) else e
                                        for k, e in enumerate(contact["pairs"])]}
    if not renamed:
        return data, lines
    moved = dict(lines)
    for key, line in lines.items():
        for old, new in renamed.items():
            if key[:len(old)] == old:
                moved[new + key[len(old):]] = line
    return {**data, "contact": contact}, moved


def _pair_overrides(contact: schema.Contact, materials: Materials, report: Reporter) -> tuple:
    """``contact.pairs``: material names known, each pair once, a slot overridden only where
    it has a law, each value a parameter of that law within its range."""
    out, seen = [], {}
    for k, entry in enumerate(contact.pairs):
        base = ("contact", "pairs", k)
        index = []
        for m, name in enumerate(entry.materials):
            if name not in materials.names:
                raise report.error(base + ("materials", m), "unknown material", name,
                                   "one of " + ", ".join(map(repr, materials.names)))
            index.append(materials.names.index(name))
        key = tuple(sorted(index))
        if key in seen:
            raise report.error(base + ("materials",), f"material pair listed twice (also contact.pairs[{seen[key]}])",
                               entry.materials, "each pair of materials once")
        seen[key] = k
        slots = {}
        for slot in SLOT_LAWS:
            given = getattr(entry, slot)
            if given is None:
                continue
            spec = getattr(contact, slot)
            if spec is None:
                raise report.error(base + (slot,), f"contact.{slot} has no law to take these parameters",
                                   Given(", ".join(given)), f"a law in contact.{slot} first")
            if slot == "shear" and not spec.friction:
                raise report.error(base + (slot,), "contact.shear.friction is 0, so there is no shear law "
                                   "for these parameters", Given(", ".join(given)),
                                   "a friction above 0 in contact.shear")
            cls = _law_class(slot, spec.law, report)
            names = [n for n, p in cls.parameters.items() if p.shape == ()]
            values = {}
            for name, value in given.items():
                path = base + (slot, name)
                if name == "law":
                    raise report.error(path, "a material pair takes the slot's law with other "
                                       "parameters, not another law", value, ", ".join(names))
                if name not in names:
                    raise report.error(path, f"not a parameter of law {spec.law!r}", value,
                                       ", ".join(names) or "none")
                values[name] = _parameter_value(cls.parameters[name], path, value, report)
            slots[slot] = values
        out.append(PairOverride(materials=key, slots=slots))
    return tuple(out)


def _law_parameters(slot: str, spec: schema.NormalLawInput | schema.ShearLawInput | schema.SubModelInput,
                    report: Reporter) -> dict[str, Any]:
    """The slot's ``parameters`` checked against its law's declared ``parameters`` (and
    the slot's own keys against their ranges there), as floats / float arrays."""
    base = ("contact", slot)
    cls = _law_class(slot, spec.law, report)
    own = cls.slot_keys         # the keys the slot sets itself (``ContactLaw.slot_keys``)
    for key in own:
        param = cls.parameters[key]            # (register refuses a slot key without its Param)
        if getattr(spec, key) is not None:
            _parameter_value(param, base + (key,), getattr(spec, key), report)
        elif param.default is None and (slot, key) != ("shear", "stiffness"):   # ks defaults to kp
            raise report.error(base, f"contact.{slot}.{key} is required by law {spec.law!r} "
                               f"({param.description})", Given(", ".join(
                                   k for k in type(spec).model_fields if getattr(spec, k) is not None)),
                               f"{key}: {param.allowed()}")
    for key in type(spec).model_fields:          # the slot's keys this law takes no value from
        if key not in ("law", "parameters") and key not in own and getattr(spec, key) is not None:
            raise report.error(base + (key,), f"law {spec.law!r} takes no contact.{slot}.{key}",
                               getattr(spec, key), f"omit it ({cls.__doc__.strip().splitlines()[0]})"
                               if cls.__doc__ else "omit it")
    others = [name for name in cls.parameters if name not in own]
    for name, value in spec.parameters.items():
        path = base + ("parameters", name)
        if name in own:
            default = " (which defaults to contact.normal.stiffness)" \
                if (slot, name) == ("shear", "stiffness") and spec.stiffness is None else ""
            raise report.error(path, f"given twice, also as contact.{slot}.{name}{default}", value,
                               f"contact.{slot}.{name} alone" + (
                                   f"; in parameters: {', '.join(others)}" if others
                                   else f" (law {spec.law!r} has no other parameters)"))
    unknown = ", ".join(others) if others else f"none (law {spec.law!r} takes only " + " and ".join(
        f"contact.{slot}.{key}" for key in own) + ")"
    return _declared_values(spec.parameters, {n: cls.parameters[n] for n in others}, base + ("parameters",),
                            f"law {spec.law!r}", unknown, report)


def _declared_values(given: dict, params: dict, path: PathKey, owner: str, unknown: str,
                     report: Reporter) -> dict[str, Any]:
    """``given`` {name: value} checked against the declared ``params`` {name: Param} of
    ``owner`` (a law, a named term): each a declared one within its range, every required
    one there; the values as the term will hold them. ``unknown``: what is allowed instead of
    an undeclared name."""
    out = {}
    for name, value in given.items():
        if name not in params:
            raise report.error(path + (name,), f"unknown parameter of {owner}", value, unknown)
        out[name] = _parameter_value(params[name], path + (name,), value, report)
    for name, param in params.items():
        if name not in out and param.default is None:
            raise report.error(path, f"required parameter {name!r} of {owner} is missing ({param.description})",
                               Given(", ".join(given)), f"{name}: {param.allowed()}")
    return out


def _named_terms(scene: schema.Scene, report: Reporter) -> tuple[tuple[str, dict], ...]:
    """The ``terms:`` entries: each a registered term that reads "terms", its parameters
    checked against the ones it declares (defaults filled in), in the scene's order."""
    from ddaframe.terms import registered_terms
    if not scene.terms:
        return ()
    known = registered_terms()
    named = sorted(n for n, c in known.items() if c.reads == "terms" and c.phase is Phase.STEP)
    out = []
    for name, given in scene.terms.items():
        path = ("terms", name)
        cls = known.get(name)
        if cls is None or cls.reads != "terms" or cls.phase is not Phase.STEP:
            what = ("unknown term" if cls is None else f"term {name!r} is composed from {cls.reads or 'Python'}, "
                    f"not named" if cls.reads != "terms" else f"term {name!r} is not a step-phase term")
            raise report.error(path, what, name, ", ".join(named) + " (the registered step terms that read "
                               "'terms'; a plugin's are loaded with `plugins:`)" if named else
                               "none registered (a term that declares reads = 'terms', e.g. a plugin's, "
                               "loaded with `plugins:`)")
        values = _declared_values(given or {}, cls.parameters, path, f"term {name!r}",
                                  ", ".join(cls.parameters) or "none", report)
        out.append((name, values))
    return tuple(out)


def _parameter_value(param, path: PathKey, value: Any, report: Reporter) -> Any:
    """``value`` as the law will hold it, after the parameter's own check (``Param.check``)."""
    wrong = param.check(value)
    if wrong is not None:
        problem, allowed = wrong
        raise report.error(path, problem, value, allowed)
    return param.convert(value)


def _law_class(slot: str, name: str, report: Reporter) -> type:
    """The registered term class of ``contact.<slot>.law``, of the slot's role."""
    from ddaframe.terms import registered_terms
    terms = registered_terms(include_entry_points=False)
    if name not in terms:
        terms = registered_terms()       # the installed plugins' laws (entry points) too
    cls = terms.get(name)
    path = ("contact", slot, "law")
    if cls is None:
        from ddaframe.terms.registry import broken_entry_points
        broken = broken_entry_points()
        raise report.error(path, "unknown contact law" + (f" (an installed plugin did not load: {broken[0]})"
                                                          if broken else ""), name, _laws_with_role(slot))
    if getattr(cls, "slot", None) != slot:
        what = f"a {cls.slot} law" if getattr(cls, "slot", "") in SLOT_LAWS else f"a {cls.support.value} term"
        raise report.error(path, f"{what}, not {SLOT_LAWS[slot]}", name, _laws_with_role(slot))
    return cls


def _laws_with_role(slot: str) -> str:
    """The registered laws of a slot, as the 'allowed' text of a message."""
    from ddaframe.terms import registered_terms
    names = [name for name, cls in registered_terms().items() if getattr(cls, "slot", None) == slot]
    return ("one of " + ", ".join(map(repr, names)) if names else "none registered") \
        + " (or a plugin's law, its module listed under plugins)"


def _probes(scene: schema.Scene, discs: Discs, wall_names: tuple[str, ...],
            report: Reporter) -> tuple[ProbeSpec, ...]:
    """The probes, with their disc indices, groups and walls (``wall_names``, as ``_walls``
    names them) checked and their names unique."""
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
        for key in ("group", "from_group"):
            if getattr(probe, key) is not None:
                _group_discs(getattr(probe, key), base + (key,), discs, report)
        if probe.kind == "contact_force" and scene.contact is None:
            raise report.error(base + ("kind",), "a contact_force probe in a scene without contact laws",
                               probe.kind, "a contact section (contact: {normal: ...}), or another kind")
        if probe.from_wall is not None:
            if probe.from_wall not in wall_names:
                raise report.error(base + ("from_wall",), "no wall of this name", probe.from_wall,
                                   f"one of the walls {', '.join(map(repr, wall_names))}" if wall_names
                                   else "none (the scene has no walls)")
        data = probe.model_dump()
        data["discs"] = tuple(probe.discs) if probe.discs is not None else None
        out.append(ProbeSpec(**data))
    return tuple(out)


def _group_discs(group: str, path: PathKey, discs: Discs, report: Reporter) -> np.ndarray:
    """Indices of the discs of ``group`` (non-empty), or a SceneError naming the groups ('' is
    the discs without one, not a group)."""
    selected = np.flatnonzero(discs.group == group) if group else np.zeros(0, dtype=np.int64)
    if selected.size == 0:
        groups = sorted(set(discs.group.tolist()) - {""})
        allowed = ", ".join(repr(g) for g in groups) if groups else "none (no disc has a group)"
        raise report.error(path, "no disc in this group", group, f"one of the groups {allowed}")
    return selected


def _check_disc_index(value: int, path: PathKey, count: int, report: Reporter) -> int:
    """A disc index in [0, count), or a SceneError."""
    if not 0 <= value < count:
        raise report.error(path, "disc index out of range", value,
                           f"integer in [0, {count}) (the scene has {count} discs)")
    return value


def _selected_discs(spring: schema.FixedSpringInput, index: int, discs: Discs,
                    report: Reporter, base: PathKey | None = None) -> np.ndarray:
    """Indices of the discs a fixed spring (or another entry with group / disc / discs at
    ``base``) selects (non-empty)."""
    base = ("fixed_springs", index) if base is None else base
    if spring.group is not None:
        return _group_discs(spring.group, base + ("group",), discs, report)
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


def _fixed_springs(scene: schema.Scene, discs: Discs, report: Reporter) -> FixedSprings:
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


def _point_loads(scene: schema.Scene, discs: Discs, report: Reporter) -> PointLoads:
    """Point loads; the point defaults to the disc centre. A constant force is a plain row
    of ``force``; a force varying in time also keeps its function (``PointLoads.varying``)."""
    disc_rows, points, forces, varying, functions = [], [], [], [], []
    for index, load in enumerate(scene.point_loads):
        disc = _check_disc_index(load.disc, ("point_loads", index, "disc"), discs.count, report)
        disc_rows.append(disc)
        points.append(load.point if load.point is not None else discs.center[disc].tolist())
        force = _time_vector(load.force, ("point_loads", index, "force"), report)
        forces.append(force.value(0.0))
        if not force.is_constant:
            varying.append(index)
            functions.append(force)
    return PointLoads(
        disc=np.array(disc_rows, dtype=np.int64),
        point=np.array(points, dtype=np.float64).reshape(-1, 2),
        force=np.array(forces, dtype=np.float64).reshape(-1, 2),
        varying=np.array(varying, dtype=np.int64),
        functions=tuple(functions),
    )


def _time_folder(report: Reporter) -> Path:
    """Folder of the files of functions of time (tables): the scene file's, else the working
    directory."""
    return report.source.resolve().parent if report.source is not None else Path.cwd()


def _time_vector(spec: list, path: PathKey, report: Reporter) -> VectorFunction:
    """The ``VectorFunction`` of a ``schema.TimeVector`` entry at ``path`` (a table file read
    relative to the scene file's folder); a problem is a one-line SceneError naming the entry."""
    try:
        return vector_function(spec, base_dir=_time_folder(report))
    except TimeFunctionError as exc:
        raise report.error(path + exc.key, exc.problem, exc.value, exc.allowed) from None


def _time_function(spec: Any, path: PathKey, report: Reporter) -> TimeFunction:
    """The ``TimeFunction`` of a ``schema.TimeFunctionInput`` entry at ``path`` (as
    ``_time_vector``)."""
    try:
        return time_function(spec, base_dir=_time_folder(report))
    except TimeFunctionError as exc:
        raise report.error(path + exc.key, exc.problem, exc.value, exc.allowed) from None


def _join(parts: list[np.ndarray], dtype: Any, width: int | None = None) -> np.ndarray:
    """Concatenate arrays; an empty array of the right shape when there are none."""
    if not parts:
        return np.zeros((0, width) if width else (0,), dtype=dtype)
    return np.concatenate(parts).astype(dtype)


def _plugins(scene: schema.Scene, source: Path | None, report: Reporter) -> tuple[str, ...]:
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
            what = "is a folder, not a file" if path.is_dir() else "not found"
            raise report.error(("plugins", index), f"plugin file {what} ({path})", plugin,
                               "a module name or an existing .py file (relative to the scene file)")
        resolved.append(str(path))
    return tuple(resolved)


def _input_files(scene: schema.Scene, plugins: tuple[str, ...], report: Reporter) -> dict[str, str]:
    """The files the scene reads, in its order, each once, by absolute path -> the SHA-256 of
    its contents (``ResolvedScene.input_files``): disc files and series frames
    (``packing.entry_files``), the files of tables (``timefunctions.table_path``, wherever a
    function of time is given) and ``.py`` plugins. Paths as the readers resolve them."""
    folder = _time_folder(report)       # (disc files and series are relative to it too)
    paths: list[Path] = []
    for item in _models_in(scene):
        if isinstance(item, (schema.DiscFileItem, schema.SeriesItem)):
            from ddaframe import packing
            kind = "file" if isinstance(item, schema.DiscFileItem) else "series"
            paths += packing.entry_files(kind, getattr(item, kind), folder)
        elif isinstance(item, schema.TableFunction) and item.file is not None:
            paths.append(table_path(item.file, folder))
    paths += [Path(p) for p in plugins if p.endswith(".py")]
    digests: dict[str, str] = {}
    for path in paths:
        key = str(path.resolve())
        if key not in digests:
            digests[key] = hashlib.sha256(path.read_bytes()).hexdigest()
    return digests


def _models_in(node: Any):
    """Every schema model in ``node`` (a model, or lists and mappings of them), depth first in
    the order written."""
    if isinstance(node, BaseModel):
        yield node
        node = [getattr(node, name) for name in type(node).model_fields]
    elif isinstance(node, dict):
        node = list(node.values())
    elif not isinstance(node, (list, tuple)):
        return
    for item in node:
        if isinstance(item, (BaseModel, dict, list, tuple)):
            yield from _models_in(item)


def _load_plugins(scene: schema.Scene, plugins: tuple[str, ...], report: Reporter) -> None:
    """Import every plugin (``ddaframe.terms.load_plugin``), so that their laws are
    registered when the contact laws are looked up; a failure names its ``plugins[i]``."""
    if not plugins:
        return
    from ddaframe.terms import load_plugin
    for index, plugin in enumerate(plugins):
        try:
            load_plugin(plugin)
        except PluginError as exc:
            cause = exc.__cause__
            if isinstance(cause, SystemExit):
                problem = f"cannot load it: it called sys.exit({cause.code!r}) when imported"
            elif cause is not None:
                problem = f"cannot load it: {type(cause).__name__}: {cause}"
            else:
                problem = str(exc).removeprefix("plugins: ")
            allowed = ("" if "allowed: " in problem else     # (the registry's own says what is)
                       "a module or .py file that imports and registers its terms without error")
            raise report.error(("plugins", index), problem, scene.plugins[index], allowed,
                               kind=PluginError) from None
