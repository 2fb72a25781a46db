"""The plan of a sweep: its runs (names, labels, changes, directories) and the checks
of everything before anything runs (the runs' scenes, the collected paths, the plot,
``--out``, ``--workers``, ``--scheduler``)."""
from __future__ import annotations

import importlib.util
import itertools
import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..errors import DdaError, SceneError
from ..stepsize import COUNT_KEYS
from ..timing import PHASES
from .spec import (_ALLOWED, _NAME_ALLOWED, _NAME_RE, PlotEntry, SweepFile, _load_file, _show_loc,
                   _validation_error, _Where)
from .worker import _finished_before, _jsonable, _lookup

#: first parts of a ``collect`` path: the keys of summary.json (``runner.run_to_directory``)
SUMMARY_KEYS = ("steps", "time", "wall_s", "compile_s", "s_per_step", "discs", "energy", "probes", "stopped",
                "phases_s", "stepping", "terms", "kernels", "threads", "solver", "scene", "unsettled_steps",
                "resumed_from_step")
#: summary keys holding one value (a path may not go below them; terms: the list of names)
_SCALAR_KEYS = ("steps", "time", "wall_s", "compile_s", "s_per_step", "discs", "terms", "kernels", "threads", "solver",
                "scene", "unsettled_steps", "resumed_from_step")
_STOPPED_KEYS = ("message", "step", "check", "value", "limit", "discs", "signal")
#: the keys below the summary's mappings of fixed names (stepping: empty for fixed steps)
_NAMED_KEYS = {"stopped": _STOPPED_KEYS, "phases_s": PHASES, "stepping": COUNT_KEYS}
#: the CSV columns every sweep has, around the varied paths and the collected columns
FIXED_COLUMNS = ("name", "status", "reused", "wall_s", "message")
_MAX_DESCRIPTION = 80
_INSTALL = "pip install 'ddaframe[sweep]'"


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
    input_files: dict = field(default_factory=dict)    # the files its scene reads -> SHA-256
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
    from ..model import Model
    from ..scene.overrides import apply_assignments
    from ..scene.loader import load_yaml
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
        named = _NAMED_KEYS.get(parts[0])
        if named is not None and (len(parts) != 2 or parts[1] not in named):
            raise where.error(("collect", column), f"not a key of summary.json's {parts[0]}", target,
                              ", ".join(f"{parts[0]}.{k}" for k in named))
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
        run.input_files = dict(model.scene.input_files)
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
    if "group" not in spec.model_fields_set:    # (group: null is no group)
        group = next((p for p in varied if p != x and _makes_lines(p, runs)), None)
    ys = [column(y, "y") for y in spec.y] if spec.y else (list(collect) or ["wall_s"])
    log_x = spec.log_x
    if log_x is None:
        xs = [r.columns.get(x) for r in runs] if x in varied else []
        log_x = bool(xs) and all(_is_number(v) and v > 0 for v in xs) and max(xs) >= 50 * min(xs)
    return {"x": x, "y": ys, "group": group, "log_x": log_x, "log_y": spec.log_y,
            "title": spec.title, "labels": labels}


def _makes_lines(path: str, runs: list[Run]) -> bool:
    """Whether grouping by ``path`` draws lines: it takes more than one value, and some value
    more than one run (a path set anew in every run, as a time.end that follows the swept
    parameter, gives one point per line)."""
    values = [json.dumps(r.columns.get(path), default=str) for r in runs]
    return 1 < len(set(values)) < len(values)


def _check_out(out: Path) -> None:
    from ..output import folder_problem
    problem = folder_problem(out)      # (a file, a name the file system refuses, no write access)
    if problem is not None:
        raise SceneError(f"--out: {problem}; allowed: a new or empty directory, or the output "
                         f"directory of an earlier run of the sweep")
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
            raise SceneError(f"--workers: {workers} is not allowed; allowed: a whole number >= 1 (worker processes)")
    if scheduler is not None and not scheduler.strip():
        raise SceneError("--scheduler: empty address; allowed: the address a running dask "
                         "scheduler prints, e.g. tcp://192.168.1.5:8786")


def _has_distributed() -> bool:
    try:
        return importlib.util.find_spec("distributed") is not None
    except (ImportError, ValueError):
        return False
