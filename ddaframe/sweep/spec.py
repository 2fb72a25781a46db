"""The sweep file: its pydantic models, reading the YAML, and the one-line messages of
a wrong sweep file (the format: ``ddaframe.sweep``, docs/sweeps.md)."""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import SceneError

#: a run name is a folder name (``runs/NN_<name>``): file systems allow 255 bytes
NAME_LENGTH = 200
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._=,+-]{0,%d}$" % (NAME_LENGTH - 1))
_NAME_ALLOWED = (f"letters, digits and . _ = , + - (starting with a letter or digit), at most "
                 f"{NAME_LENGTH} characters")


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
    """The keys of a sweep file (see the docstring of ``ddaframe.sweep``)."""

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
    from ..scene.loader import load_yaml
    return load_yaml(path, kind="sweep", allowed=f"a mapping with keys {', '.join(_KEYS[''])}")
