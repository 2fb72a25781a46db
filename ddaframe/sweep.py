"""Parameter sweeps: one base scene run over a grid or a list of changes, on Dask.

``ddaframe sweep SWEEP.yaml`` (docs/sweeps.md). A sweep file is YAML with these keys:

``base`` (required)
    The scene file, relative to the folder of the sweep file (or absolute).
``set``
    ``{dotted.path: value}``: changes to the base scene made in every run, written as
    ``ddaframe run --set`` writes them (``contact.normal.stiffness``, ``discs.0.velocity``,
    ``discs.0.velocity.0``, ``time.steps``; ``null`` deletes a key).
``grid``
    ``{dotted.path: [value, ...]}``: one run per combination of the values (the cartesian
    product; the first key varies slowest).
``runs``
    ``[{name: ..., set: {dotted.path: value}}, ...]``: runs listed one by one, after the
    grid's runs. ``name`` is optional (default: the changes, as for a grid run); a run's
    ``set`` is applied after the sweep's ``set`` and may change the same paths.
``collect``
    ``{column: dotted path into the run's summary.json}``: the numbers put into the CSV,
    e.g. ``restitution: probes.restitution``, ``energy: energy.total``, ``steps: steps``,
    ``time_s: wall_s``. First parts allowed: ``SUMMARY_KEYS``.
``labels``
    ``{dotted.path: short name}``: the name of a varied path in run names and plot axes
    (default: the shortest unique tail of the path, e.g. ``stiffness``).
``plot``
    ``{x, y, group, log_x, log_y, title}`` or ``false``: the figure ``sweep.png``; ``x`` and
    ``group`` name a varied path (or its label) or a column; ``y`` is a list of columns.
    Defaults: ``x`` the first varied path with numbers, ``group`` the next varied path,
    ``y`` every collected column, ``log_x`` when the x values span a factor 50 or more.

At least one of ``grid`` and ``runs`` must give a run. Runs are named
``<index>_<label>=<value>_...`` (index from 0, zero-padded) or ``<index>_<name>``; each
writes ``OUT/runs/<run name>/`` as ``ddaframe run`` does, plus ``sweep_run.json`` (the
changes of the run; written first) and, for a failed run, ``error.txt`` (the traceback).

What counts as what:

* **bad input** (one line ``ddaframe: error: ...``, exit 2, nothing written, no cluster
  started): a wrong sweep file; a change that makes any run's scene invalid (every run's
  scene is built before anything runs); a ``collect`` path a run cannot have; a plot
  naming unknown columns; a wrong ``--out``, ``--workers`` or ``--scheduler``; Dask's
  ``distributed`` package missing.
* **stopped** run: a health check stopped it (``HealthStop``); its directory holds the
  last good state, the CSV its message.
* **failed** run: anything else raised while it ran (a singular system, a lost worker,
  an unexpected exception); the CSV holds the message, ``error.txt`` the traceback.

Stopped and failed runs do not stop the others. Running the sweep again into the same
directory reuses every run whose directory holds a ``manifest.json`` with ``finished:
true``, a ``sweep_run.json`` with the same changes and a ``scene.resolved.json`` equal to
the scene it would run now (so an edited base scene reruns its runs); their files are not
touched. Every other run (missing, interrupted, stopped, failed, changed) is run again
into a cleared directory.

Outputs: ``OUT/sweep.csv`` (one row per run, see ``columns``), ``OUT/sweep.json``
(everything of the CSV, with the sweep's settings and counts) and ``OUT/sweep.png``
(when matplotlib is installed). Dask is imported only when a sweep runs.
"""
from __future__ import annotations

import csv
import importlib.util
import itertools
import json
import os
import re
import shutil
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import DdaError, HealthStop, SceneError

RUN_FILE = "sweep_run.json"
#: first parts of a ``collect`` path: the keys of summary.json (``runner.run_to_directory``)
SUMMARY_KEYS = ("steps", "time", "wall_s", "s_per_step", "discs", "energy", "probes", "stopped",
                "phases_s", "terms", "kernels", "solver", "scene")
#: summary keys holding one value (a path may not go below them)
_SCALAR_KEYS = ("steps", "time", "wall_s", "s_per_step", "discs", "kernels", "solver", "scene")
_STOPPED_KEYS = ("message", "step", "check", "value", "limit", "discs", "signal")
#: the CSV columns every sweep has, around the varied paths and the collected columns
FIXED_COLUMNS = ("name", "status", "reused", "wall_s", "message")
STATUSES = ("finished", "stopped", "failed")
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._=,+-]*$")
_NAME_ALLOWED = "letters, digits and . _ = , + - (starting with a letter or digit)"
_MAX_DESCRIPTION = 80
_INSTALL = "pip install 'ddaframe[sweep]'"


# ================================================================ the sweep file


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class RunEntry(_Strict):
    """One entry of ``runs:``."""

    name: str | None = Field(default=None, description="Name of the run (default: its changes).")
    changes: dict[str, Any] = Field(default_factory=dict, alias="set",
                                    description="{dotted.path: value} changes of this run.")


class PlotEntry(_Strict):
    """``plot:``: which columns ``sweep.png`` shows."""

    x: str | None = None
    y: list[str] | None = Field(default=None, min_length=1)
    group: str | None = None
    log_x: bool | None = None
    log_y: bool = False
    title: str | None = None


class SweepFile(_Strict):
    """The keys of a sweep file (see the module docstring)."""

    base: str = Field(min_length=1)
    changes: dict[str, Any] = Field(default_factory=dict, alias="set")
    grid: dict[str, list[Any]] = Field(default_factory=dict)
    runs: list[RunEntry] = Field(default_factory=list)
    collect: dict[str, str] = Field(default_factory=dict)
    labels: dict[str, str] = Field(default_factory=dict)
    plot: PlotEntry | None = None


_ALLOWED = {
    "base": "the path of a scene file, relative to the folder of the sweep file",
    "set": "a mapping {dotted.path: value}, e.g. contact.normal.stiffness: 1.0e+5",
    "grid": "a mapping {dotted.path: [value, ...]}, e.g. contact.normal.stiffness: [1.0e+4, 1.0e+5]",
    "runs": "a list of {name: ..., set: {dotted.path: value}}",
    "runs.name": f"a run name: {_NAME_ALLOWED}",
    "runs.set": "a mapping {dotted.path: value}",
    "collect": "a mapping {column: dotted path into summary.json}, e.g. restitution: probes.restitution",
    "labels": "a mapping {dotted.path: short name}",
    "grid.value": "a list of values, e.g. [1.0e+4, 1.0e+5]",
    "collect.value": "a dotted path into summary.json (a string), e.g. probes.restitution",
    "labels.value": f"a short name (a string of {_NAME_ALLOWED})",
    "plot": "a mapping with keys x, y, group, log_x, log_y, title; or false for no plot",
    "plot.x": "a varied path, its label or a column",
    "plot.group": "a varied path, its label or a column",
    "plot.y": "a list of columns, e.g. [restitution]",
    "plot.log_x": "true or false",
    "plot.log_y": "true or false",
    "plot.title": "a string",
}
_KEYS = {"": ("base", "set", "grid", "runs", "collect", "labels", "plot"),
         "runs": ("name", "set"), "plot": ("x", "y", "group", "log_x", "log_y", "title")}


class _Where:
    """One-line SceneErrors naming the sweep file, the entry (and its line), the value and
    what is allowed, in the style of the scene's (``ddaframe.scene.build``)."""

    def __init__(self, path: Path, lines: dict):
        self.name, self.lines = path.name, lines

    def error(self, loc: tuple, problem: str, value: Any = ..., allowed: str = "",
              more: int = 0) -> SceneError:
        text = _show_loc(loc) if loc else ""
        for end in range(len(loc), 0, -1):
            if loc[:end] in self.lines:
                text += f" (line {self.lines[loc[:end]]})"
                break
        text += f": {problem}" if text else problem
        if value is not ...:
            text += f"; got {_short(value)}"
        if allowed:
            text += f"; allowed: {allowed}"
        if more:
            text += f" (and {more} more errors)"
        return SceneError(" ".join(f"{self.name}: {text}".split()))


def _show_loc(loc: tuple) -> str:
    """``("grid", "contact.normal.stiffness")`` -> ``grid[contact.normal.stiffness]``."""
    text, parent = "", None
    for part in loc:
        if isinstance(part, int):
            text += f"[{part}]"
        elif parent in ("set", "grid", "collect", "labels") and text:
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
        parent = part if isinstance(part, str) else parent
    return text or "sweep file"


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _schema_key(loc: tuple) -> str:
    """The ``_ALLOWED`` key of a pydantic loc: ("runs", 2, "name") -> "runs.name"."""
    if not loc:
        return ""
    if loc[0] in ("grid", "collect", "labels") and len(loc) == 2:
        return f"{loc[0]}.value"
    if loc[0] in ("runs", "plot"):
        rest = [p for p in loc[1:] if isinstance(p, str)]
        if rest and rest[0] in _KEYS[loc[0]]:
            return f"{loc[0]}.{rest[0]}"
    return str(loc[0])


def _validation_error(err: ValidationError, where: _Where) -> SceneError:
    errors = err.errors(include_url=False)
    first = errors[0]
    loc = tuple(p for p in first["loc"] if p != "[key]")
    value = first.get("input", ...)
    kind = first["type"]
    key = _schema_key(loc)
    allowed = _ALLOWED.get(key, "")
    if "[key]" in first["loc"]:
        problem, allowed = "a key must be a string", "string keys (dotted paths or names)"
    elif kind == "extra_forbidden":
        parent = _schema_key(loc[:-1]) if len(loc) > 1 else ""
        problem, allowed = "unknown key", "keys " + ", ".join(_KEYS.get(parent, ()))
    elif kind == "missing":
        problem, value = "required key is missing", ...
    elif kind == "too_short":
        problem = "must not be empty"
    elif kind.endswith("_type") or kind.endswith("_parsing"):
        problem = f"wrong type ({type(value).__name__})"
    else:
        problem = first["msg"][:1].lower() + first["msg"][1:]
    return where.error(loc, problem, value, allowed, more=len(errors) - 1)


def _load_file(path: Path) -> tuple[dict, dict]:
    """The sweep file's mapping and the line of each entry; SceneError when unreadable."""
    import yaml

    from .scene.loader import _parse, _yaml_error_message
    name = path.name
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise SceneError(f"{name}: cannot read the sweep file: {' '.join(str(err).split())}") from None
    try:
        data, lines = _parse(text, name)
    except yaml.MarkedYAMLError as err:
        raise SceneError(_yaml_error_message(name, err)) from None
    except yaml.YAMLError as err:
        raise SceneError(f"{name}: YAML error: {' '.join(str(err).split())}") from None
    if not isinstance(data, dict):
        got = "an empty document" if data is None else type(data).__name__
        raise SceneError(f"{name}: line 1: the top level must be a mapping of sweep keys; got {got}; "
                         f"allowed: a mapping with keys {', '.join(_KEYS[''])}")
    return data, lines


# ======================================================================== the plan


@dataclass
class Run:
    """One run of a sweep: its name, its changes and where it writes."""

    index: int
    name: str
    where: tuple                 # its entry in the sweep file (for messages)
    varied: dict[str, Any]       # the varied paths it sets (the CSV's override columns)
    assignments: list            # every (dotted path, value) change: the sweep's set, then its own
    dir: Path
    resolved: dict | None = None     # its scene with the defaults filled in (JSON form)
    columns: dict[str, Any] = field(default_factory=dict)   # value of every override column

    def record(self, sweep: Path, base: Path) -> dict:
        """The content of ``sweep_run.json``."""
        return {"name": self.name, "index": self.index, "sweep": str(sweep), "base": str(base),
                "set": _jsonable([list(a) for a in self.assignments]),
                "overrides": _jsonable(self.varied)}


@dataclass
class Plan:
    """A validated sweep, nothing written yet (``plan``); ``execute`` runs it."""

    path: Path
    base: Path
    out: Path
    runs: list[Run]
    override_columns: list[str]
    labels: dict[str, str]
    collect: dict[str, str]
    plot: dict | None
    scheduler: str | None
    workers: int | None
    reused: dict[str, dict] = field(default_factory=dict)    # run name -> its summary.json
    plot_off: bool = False                                    # plot: false
    warnings: list[str] = field(default_factory=list)

    @property
    def columns(self) -> list[str]:
        """The CSV's columns, in order."""
        return (["name", *self.override_columns, "status", "reused", "wall_s", *self.collect,
                 "message"])

    @property
    def todo(self) -> list[Run]:
        return [r for r in self.runs if r.name not in self.reused]


def plan(sweep_path, out=None, scheduler: str | None = None, workers: int | None = None) -> Plan:
    """Read and check a sweep file and every run's scene; raises SceneError (one line) on
    any bad input. Writes nothing and starts no cluster."""
    from .model import Model
    from .scene.overrides import apply_assignments
    from .scene.loader import load_yaml
    _check_cluster_args(scheduler, workers)
    path = Path(sweep_path)
    data, lines = _load_file(path)
    where = _Where(path, lines)
    plot_off = data.get("plot") is False
    if isinstance(data.get("plot"), bool):
        data = {k: v for k, v in data.items() if k != "plot"}
    try:
        spec = SweepFile.model_validate(data)
    except ValidationError as err:
        raise _validation_error(err, where) from None

    base = (path.parent / spec.base).resolve()
    if not base.is_file():
        raise where.error(("base",), f"the scene file {base} does not exist", spec.base,
                          _ALLOWED["base"])
    for loc, mapping in ([(("set",), spec.changes), (("grid",), spec.grid),
                          (("labels",), spec.labels)]
                         + [(("runs", i, "set"), r.changes) for i, r in enumerate(spec.runs)]):
        for key in mapping:
            if not key.strip() or any(not p.strip() for p in key.split(".")):
                raise where.error(loc + (key,), "the path has an empty part", key,
                                  "names and list indices joined by dots, e.g. discs.0.radius")
    for key, values in spec.grid.items():
        if not values:
            raise where.error(("grid", key), "the list of values is empty", values,
                              "one value or more")
        if key in spec.changes:
            raise where.error(("grid", key), "the path is also in set", key,
                              "each path either in set or in grid")
    if not spec.grid and not spec.runs:
        raise where.error((), "the sweep has no runs", ..., "a grid: {dotted.path: [values]} "
                          "and/or runs: [{name: ..., set: {...}}]")

    # the runs, their names and their override columns
    varied = list(spec.grid)
    for r in spec.runs:
        varied += [k for k in r.changes if k not in varied]
    labels = _labels(varied, spec.labels, where)
    entries: list[tuple[tuple, dict, str | None]] = []
    if spec.grid:
        keys = list(spec.grid)
        for combo in itertools.product(*(spec.grid[k] for k in keys)):
            entries.append((("grid",), dict(zip(keys, combo)), None))
    names_given: dict[str, int] = {}
    for i, r in enumerate(spec.runs):
        if r.name is not None:
            if not _NAME_RE.match(r.name):
                raise where.error(("runs", i, "name"), "not a usable run name", r.name,
                                  _ALLOWED["runs.name"])
            if r.name in names_given:
                raise where.error(("runs", i, "name"), f"the name of runs[{names_given[r.name]}] too",
                                  r.name, "a different name for each run")
            names_given[r.name] = i
        entries.append((("runs", i), dict(r.changes), r.name))
    width = max(2, len(str(len(entries) - 1)))
    out_dir = Path(out) if out is not None else Path.cwd() / path.stem
    _check_out(out_dir)
    runs = []
    for index, (loc, changes, name) in enumerate(entries):
        desc = name if name is not None else _describe(changes, labels)
        run_name = f"{index:0{width}d}_{desc}" if desc else f"{index:0{width}d}"
        assignments = list(spec.changes.items()) + list(changes.items())
        runs.append(Run(index, run_name, loc, changes, assignments,
                        (out_dir / "runs" / run_name)))

    # collect: column names and paths
    taken = set(FIXED_COLUMNS) | set(varied)
    for column, target in spec.collect.items():
        if column in taken or not column.strip():
            raise where.error(("collect", column), "the column name is taken", column,
                              f"a name other than {', '.join(FIXED_COLUMNS)} and the varied paths "
                              f"(wall_s is always a column)")
        parts = target.split(".")
        if parts[0] not in SUMMARY_KEYS:
            raise where.error(("collect", column), "not a key of summary.json", target,
                              "a dotted path starting with one of " + ", ".join(SUMMARY_KEYS))
        if parts[0] in _SCALAR_KEYS and len(parts) > 1:
            raise where.error(("collect", column), f"summary.json's {parts[0]} is one value, it "
                              f"has no {'.'.join(parts[1:])!r}", target, parts[0])
        if parts[0] == "stopped" and (len(parts) != 2 or parts[1] not in _STOPPED_KEYS):
            raise where.error(("collect", column), "not a key of summary.json's stopped", target,
                              ", ".join(f"stopped.{k}" for k in _STOPPED_KEYS))
        if parts[0] in ("probes", "energy") and len(parts) != 2:
            raise where.error(("collect", column), f"a path into {parts[0]} needs one name after "
                              f"it", target, f"{parts[0]}.<name>, e.g. "
                              + ("probes.restitution" if parts[0] == "probes" else "energy.total"))

    # every run's scene is built: a bad change is bad input, found before anything runs
    base_data = load_yaml(base)[0]
    warnings: list[str] = []
    energy_keys = None
    for run in runs:
        label = f"run {run.name} ({_show_loc(run.where)})"
        try:
            apply_assignments(base_data, run.assignments, option="set")
            model = Model.from_yaml(base, run.assignments)
        except DdaError as exc:
            text = str(exc).replace("(from --set)", "(changed by the sweep)")
            raise SceneError(f"{path.name}: {label}: {text}") from None
        for line in model.scene.warnings:
            text = f"{path.name}: {base.name}: {line}"
            if text not in warnings:
                warnings.append(text)
        run.resolved = _jsonable(model.scene.raw)
        if energy_keys is None:
            energy_keys = list(model.energy())
        probes = [p.name for p in model.scene.probes]
        for column, target in spec.collect.items():
            head, _, rest = target.partition(".")
            if head == "probes" and rest not in probes:
                raise where.error(("collect", column), f"run {run.name} has no probe {rest!r}", target,
                                  ", ".join(f"probes.{p}" for p in probes) or
                                  "none: the scene has no probes (add them to the base scene)")
            if head == "energy" and rest not in energy_keys:
                raise where.error(("collect", column), "not an energy of summary.json", target,
                                  ", ".join(f"energy.{k}" for k in energy_keys))
        run.columns = {p: (run.varied[p] if p in run.varied else _lookup(run.resolved, p))
                       for p in varied}

    plot = None if plot_off else _plot(spec.plot, runs, varied, labels, spec.collect, where)
    result = Plan(path=path.resolve(), base=base, out=out_dir, runs=runs, override_columns=varied,
                  labels=labels, collect=dict(spec.collect), plot=plot, scheduler=scheduler,
                  workers=workers, warnings=warnings, plot_off=plot_off)
    for run in runs:
        summary = _finished_before(run)
        if summary is not None:
            result.reused[run.name] = summary
    if (result.todo or scheduler) and not _has_distributed():
        raise SceneError("sweep: needs Dask's distributed package, which is not installed; "
                         f"allowed: install it with  {_INSTALL}  (or pip install 'dask[distributed]')")
    return result


def _labels(varied: list[str], given: dict[str, str], where: _Where) -> dict[str, str]:
    """A short name for every varied path: the given one, else the shortest unique tail
    of the path that does not start with a list index (``discs.0.velocity.0`` ->
    ``velocity.0``)."""
    for path, label in given.items():
        if path not in varied:
            raise where.error(("labels", path), "not a varied path", path,
                              "a path of grid or of a run's set: " + ", ".join(varied)
                              if varied else "none (nothing varies)")
        if not _NAME_RE.match(label):
            raise where.error(("labels", path), "not a usable label", label, _NAME_ALLOWED)
    out = {}
    for path in varied:
        if path in given:
            out[path] = given[path]
            continue
        parts = path.split(".")
        for n in range(1, len(parts) + 1):
            tail = ".".join(parts[-n:])
            if parts[-n].isdigit():
                continue
            if not any(o != path and (o == tail or o.endswith("." + tail)) for o in varied):
                break
        out[path] = tail
    seen: dict[str, str] = {}
    for path, label in out.items():
        if label in seen:
            raise where.error(("labels",), f"{seen[label]} and {path} have the same label", label,
                              "a different label for each varied path")
        seen[label] = path
    return out


def _describe(changes: dict, labels: dict[str, str]) -> str:
    """``{contact.normal.stiffness: 1e5, discs.0.velocity.0: 2}`` -> ``stiffness=1e5_velocity.0=2``."""
    parts = [f"{labels.get(p, p)}={_value_text(v)}" for p, v in changes.items()]
    text = re.sub(r"[^A-Za-z0-9._=,+-]", "-", "_".join(parts))
    return text[:_MAX_DESCRIPTION].rstrip("_")


def _value_text(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return str(v).lower()
    if isinstance(v, float):
        text = f"{v:g}"
        m = re.match(r"^(-?[0-9.]+)e([+-])0*([0-9]+)$", text)
        return f"{m.group(1)}e{'-' if m.group(2) == '-' else ''}{m.group(3)}" if m else text
    if isinstance(v, (list, tuple)):
        return ",".join(_value_text(x) for x in v)
    if isinstance(v, dict):
        return ",".join(f"{k}-{_value_text(x)}" for k, x in v.items())
    return str(v)


def _lookup(data: Any, path: str) -> Any:
    """The value at a dotted path of a mapping, or None."""
    node = data
    for part in path.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.lstrip("-").isdigit() and -len(node) <= int(part) < len(node):
            node = node[int(part)]
        else:
            return None
    return node


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _plot(spec: PlotEntry | None, runs: list[Run], varied: list[str], labels: dict[str, str],
          collect: dict[str, str], where: _Where) -> dict | None:
    """The checked plot settings (the defaults filled in), or None when nothing can be plotted."""
    spec = spec or PlotEntry()
    by_label = {label: path for path, label in labels.items()}
    columns = [*varied, "wall_s", *collect]

    def column(name: str | None, key: str) -> str | None:
        if name is None:
            return None
        if name not in columns:             # a column's own name first, then a label
            name = by_label.get(name, name)
        if name not in columns:
            raise where.error(("plot", key), "not a column of the sweep", name,
                              ", ".join([*varied, *by_label, "wall_s", *collect]))
        return name

    numeric = [p for p in varied if all(_is_number(r.columns.get(p)) for r in runs)]
    x = column(spec.x, "x")
    if x is None:
        if not numeric:
            return None
        x = numeric[0]
    elif x in varied and x not in numeric:
        bad = next(r.columns.get(x) for r in runs if not _is_number(r.columns.get(x)))
        raise where.error(("plot", "x"), f"the values of {x} are not all numbers", bad,
                          "a varied path of numbers (a list item by its index, e.g. "
                          "discs.0.velocity.0) or a collected column")
    group = column(spec.group, "group")
    if spec.group is None:
        group = next((p for p in varied if p != x and len({json.dumps(r.columns.get(p), default=str)
                                                            for r in runs}) > 1), None)
    ys = [column(y, "y") for y in spec.y] if spec.y else (list(collect) or ["wall_s"])
    log_x = spec.log_x
    if log_x is None:
        xs = [r.columns.get(x) for r in runs] if x in varied else []
        log_x = bool(xs) and all(_is_number(v) and v > 0 for v in xs) and max(xs) >= 50 * min(xs)
    return {"x": x, "y": ys, "group": group, "log_x": log_x, "log_y": spec.log_y,
            "title": spec.title, "labels": labels}


def _check_out(out: Path) -> None:
    if out.exists() and not out.is_dir():
        raise SceneError(f"--out: {out} exists and is not a directory; allowed: a new or empty "
                         f"directory, or the output directory of an earlier run of the sweep")
    if out.is_dir() and any(out.iterdir()) and not ((out / "sweep.json").is_file()
                                                    or (out / "runs").is_dir()):
        raise SceneError(f"--out: {out} holds files and is not the output of a sweep (no "
                         f"sweep.json, no runs/); allowed: a new or empty directory, or the output "
                         f"directory of an earlier run of the sweep (its finished runs are reused)")


def _check_cluster_args(scheduler: str | None, workers: int | None) -> None:
    if workers is not None:
        if scheduler is not None:
            raise SceneError(f"--workers {workers}: only for the local cluster; with --scheduler "
                             f"the workers of that cluster run the sweep; allowed: one of the two")
        if workers < 1:
            raise SceneError(f"--workers: must be >= 1; got {workers}")
    if scheduler is not None and not scheduler.strip():
        raise SceneError("--scheduler: empty address; allowed: the address a running dask "
                         "scheduler prints, e.g. tcp://192.168.1.5:8786")


def _has_distributed() -> bool:
    try:
        return importlib.util.find_spec("distributed") is not None
    except (ImportError, ValueError):
        return False


def _jsonable(data: Any) -> Any:
    """``data`` as it reads back from JSON (tuples as lists, numpy as Python numbers)."""
    def default(o):
        import numpy as np
        if isinstance(o, np.ndarray):
            return o.tolist()
        if isinstance(o, (np.floating, np.integer)):
            return o.item()
        if isinstance(o, Path):
            return str(o)
        raise TypeError(type(o))
    return json.loads(json.dumps(data, default=default))


def _finished_before(run: Run) -> dict | None:
    """The summary of a finished earlier run with the same changes and scene, or None."""
    d = run.dir
    try:
        manifest = json.loads((d / "manifest.json").read_text())
        record = json.loads((d / RUN_FILE).read_text())
        summary = json.loads((d / "summary.json").read_text())
        resolved = json.loads((d / "scene.resolved.json").read_text())
    except (OSError, ValueError):
        return None
    same = (isinstance(manifest, dict) and manifest.get("finished") is True
            and isinstance(record, dict)
            and record.get("set") == _jsonable([list(a) for a in run.assignments])
            and resolved == run.resolved)
    return summary if same and isinstance(summary, dict) else None


# ===================================================================== one run


def collect(summary: dict, paths: dict[str, str]) -> dict[str, Any]:
    """``{column: value at the dotted path of summary}``; None where the summary has none."""
    return {column: _lookup(summary, target) for column, target in paths.items()}


def run_one(task: dict) -> dict:
    """Run one sweep run into its directory and return what the CSV needs; never raises.

    ``task``: ``base`` (scene path), ``assignments`` ([path, value] changes), ``dir`` (its
    output directory, cleared first), ``record`` (written to sweep_run.json), ``collect``
    ({column: summary path}). Returns ``name``, ``status`` (finished | stopped | failed),
    ``wall_s`` (the time loop), ``values`` (the collected ones) and ``message``. This is
    what the Dask workers run; it sets no signal handler (workers run it in a thread)."""
    from .model import Model
    from .output import write_json
    from .runner import run_to_directory
    out = Path(task["dir"])
    result = {"name": task["name"], "status": "failed", "wall_s": None, "values": {},
              "message": ""}
    try:
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        write_json(out / RUN_FILE, task["record"])
        model = Model.from_yaml(task["base"], [tuple(a) for a in task["assignments"]])
        probes = None
        if model.scene.probes:
            from .probes import ProbeRecorder
            probes = ProbeRecorder(model)
        outcome = run_to_directory(model, out, scene_path=Path(task["base"]), probes=probes,
                                   handle_signals=False)
        result.update(status="stopped" if outcome.stop is not None else "finished",
                      wall_s=outcome.wall_s, values=collect(outcome.summary, task["collect"]),
                      message=str(outcome.stop) if outcome.stop is not None else "")
    except HealthStop as exc:
        result.update(status="stopped", message=_one_line(str(exc)))
    except Exception as exc:    # a failed run is reported, never raised: the others go on
        result["message"] = _one_line(f"{type(exc).__name__}: {exc}")
        try:
            (out / "error.txt").write_text(traceback.format_exc())
        except OSError:
            pass
    return result


def _one_line(text: str) -> str:
    return " ".join(text.split())


# ===================================================================== the sweep


@dataclass
class SweepResult:
    plan: Plan
    rows: list[dict]
    wall_s: float
    cluster: str
    written: list[str]
    notes: list[str] = field(default_factory=list)    # e.g. why sweep.png was not written

    @property
    def counts(self) -> dict[str, int]:
        out = {s: sum(r["status"] == s for r in self.rows) for s in STATUSES}
        out["reused"] = sum(bool(r["reused"]) for r in self.rows)
        return out

    @property
    def all_finished(self) -> bool:
        return all(r["status"] == "finished" for r in self.rows)

    def summary_line(self) -> str:
        c = self.counts
        return (f"sweep: {len(self.rows)} runs: {c['finished']} finished ({c['reused']} reused from "
                f"an earlier sweep), {c['stopped']} stopped, {c['failed']} failed; wall "
                f"{self.wall_s:.1f} s "
                + (f"({self.cluster})" if self.cluster.startswith("no cluster") else f"on {self.cluster}")
                + f"; outputs in {self.plan.out} "
                f"({', '.join(self.written)})")


def _row(plan: Plan, run: Run, status: str, wall_s, values: dict, message: str,
         reused: bool) -> dict:
    return {"name": run.name, **run.columns, "status": status, "reused": reused, "wall_s": wall_s,
            **{c: values.get(c) for c in plan.collect}, "message": message}


def execute(plan: Plan, progress: Callable[[str], None] | None = None) -> SweepResult:
    """Run the plan's unfinished runs on Dask and write sweep.csv, sweep.json, sweep.png.

    A local cluster (``distributed.LocalCluster``, one thread per worker process) unless
    ``plan.scheduler`` names a running one. A cluster that cannot be started or reached
    raises SceneError before anything is written."""
    t0 = time.perf_counter()
    rows: dict[str, dict] = {}
    for run in plan.runs:
        if run.name in plan.reused:
            s = plan.reused[run.name]
            rows[run.name] = _row(plan, run, "finished", s.get("wall_s"), collect(s, plan.collect),
                                  "", reused=True)
        else:
            rows[run.name] = _row(plan, run, "pending", None, {}, "", reused=False)
    todo = plan.todo
    cluster_text = "no cluster, every run had finished earlier"
    if progress is not None and plan.reused:
        progress(f"{len(plan.reused)} of {len(plan.runs)} runs finished earlier; reused")
    if todo:
        with _cluster(plan, len(todo)) as (client, cluster_text):
            if progress is not None and plan.scheduler is not None \
                    and not client.scheduler_info().get("workers"):
                progress(f"the cluster at {plan.scheduler} has no workers yet; the runs start "
                         f"when workers join (dask worker {plan.scheduler})")
            plan.out.mkdir(parents=True, exist_ok=True)
            (plan.out / "runs").mkdir(exist_ok=True)
            by_name = {r.name: r for r in todo}
            last_write = time.perf_counter()
            try:
                from distributed import as_completed
                futures = {}
                for run in todo:
                    task = {"name": run.name, "base": str(plan.base), "dir": str(run.dir.resolve()),
                            "assignments": [list(a) for a in run.assignments],
                            "record": run.record(plan.path, plan.base), "collect": plan.collect}
                    futures[client.submit(run_one, task, pure=False, retries=0,
                                          key=f"ddaframe-sweep-{run.name}-{os.urandom(4).hex()}")] = run.name
                for done, fut in enumerate(as_completed(futures), start=1):
                    name = futures[fut]
                    try:
                        res = fut.result()
                    except Exception as exc:       # the worker was lost, or the task could not run
                        res = {"status": "failed", "wall_s": None, "values": {},
                               "message": _one_line(f"{type(exc).__name__}: {exc}")}
                    rows[name] = _row(plan, by_name[name], res["status"], res["wall_s"],
                                      res["values"], res["message"], reused=False)
                    if progress is not None:
                        progress(_progress_line(done, len(todo), rows[name], plan))
                    if time.perf_counter() - last_write > 2.0:
                        _write_table(plan, list(rows.values()), time.perf_counter() - t0, cluster_text)
                        last_write = time.perf_counter()
            finally:        # an interrupted sweep leaves its table with the pending runs
                _write_table(plan, list(rows.values()), time.perf_counter() - t0, cluster_text)
    else:
        plan.out.mkdir(parents=True, exist_ok=True)
    wall = time.perf_counter() - t0
    table = list(rows.values())
    written = _write_table(plan, table, wall, cluster_text)
    notes = []
    if plan.plot is None:
        if not plan.plot_off:
            notes.append("no sweep.png: nothing to plot (no varied path of numbers and no plot.x)")
    elif importlib.util.find_spec("matplotlib") is None:
        notes.append("no sweep.png: matplotlib is not installed (pip install 'ddaframe[plots]')")
    else:
        from . import plots
        plots.sweep_plot(table, plan.out / "sweep.png", **plan.plot)
        written.append("sweep.png")
    return SweepResult(plan, table, wall, cluster_text, written, notes)


def _progress_line(done: int, total: int, row: dict, plan: Plan) -> str:
    w = len(str(total))
    text = f"[{done:>{w}}/{total}] {row['name']}: {row['status']}"
    if row["wall_s"] is not None:
        text += f", wall {row['wall_s']:.2f} s"
    values = [f"{c}={_fmt_short(row[c])}" for c in plan.collect if row[c] is not None]
    if values:
        text += "; " + ", ".join(values)
    if row["message"]:
        text += f"; {row['message']}"
    return text


def _fmt_short(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


class _cluster:
    """``with _cluster(plan, n) as (client, text)``: a Dask client on a new local cluster or
    on ``plan.scheduler``; failing to get one is bad input (SceneError)."""

    def __init__(self, plan: Plan, n_runs: int):
        self.plan, self.n_runs = plan, n_runs
        self.cluster = self.client = None

    def __enter__(self):
        import logging
        try:
            from distributed import Client, LocalCluster
        except ImportError as exc:
            raise SceneError(f"sweep: cannot import Dask's distributed package ({exc}); "
                             f"allowed: install it with  {_INSTALL}") from None
        if self.plan.scheduler is not None:
            try:
                self.client = Client(self.plan.scheduler)
            except Exception as exc:
                raise SceneError(f"--scheduler {self.plan.scheduler}: cannot connect "
                                 f"({type(exc).__name__}: {_one_line(str(exc))}); allowed: the "
                                 f"address a running dask scheduler prints, e.g. "
                                 f"tcp://192.168.1.5:8786") from None
            n = len(self.client.scheduler_info().get("workers", {}))
            return self.client, f"the cluster at {self.plan.scheduler} ({n} workers when it started)"
        workers = self.plan.workers or max(1, min(os.cpu_count() or 1, self.n_runs))
        try:
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        except Exception as exc:
            self.__exit__(None, None, None)
            raise SceneError(f"sweep: cannot start a local Dask cluster of {workers} workers "
                             f"({type(exc).__name__}: {_one_line(str(exc))})") from None
        return self.client, f"{workers} local worker{'s' if workers != 1 else ''}"

    def __exit__(self, *exc):
        for thing in (self.client, self.cluster):
            if thing is not None:
                try:
                    thing.close()
                except Exception:
                    pass
        return False


# ===================================================================== the table


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, dict)):
        return json.dumps(v, separators=(",", ":"))
    return str(v)


def _write_table(plan: Plan, rows: list[dict], wall: float, cluster: str) -> list[str]:
    """sweep.csv and sweep.json (each written whole, then moved into place)."""
    from .output import write_json
    columns = plan.columns
    tmp = plan.out / "sweep.csv.tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for row in rows:
            w.writerow([_cell(row.get(c)) for c in columns])
    tmp.replace(plan.out / "sweep.csv")
    counts = {s: sum(r["status"] == s for r in rows) for s in (*STATUSES, "pending")}
    info = {"sweep": str(plan.path), "base": str(plan.base), "out": str(plan.out.resolve()),
            "cluster": cluster, "wall_s": wall, "runs_total": len(rows),
            "counts": {**counts, "reused": sum(bool(r["reused"]) for r in rows)},
            "columns": columns, "override_columns": plan.override_columns, "labels": plan.labels,
            "collect": plan.collect,
            "plot": {k: v for k, v in plan.plot.items() if k != "labels"} if plan.plot else None,
            "runs": [{**{k: row[k] for k in ("name", "status", "reused", "wall_s", "message")},
                      "dir": str(Path("runs") / row["name"]),
                      "overrides": {p: row[p] for p in plan.override_columns},
                      "values": {c: row[c] for c in plan.collect}} for row in rows]}
    tmp = plan.out / "sweep.json.tmp"
    write_json(tmp, info)
    tmp.replace(plan.out / "sweep.json")
    return ["sweep.csv", "sweep.json"]
