"""The one-line ``SceneError`` messages of the scene builder.

Every problem in a scene is reported on one line::

    [<file>: ]<field path>[ (line N)]: <what is wrong>; got <value>[; allowed: <what is allowed>]

for instance ``case2.yaml: discs[3].radius (line 17): must be > 0; got -0.1;
allowed: number > 0``. The line is that of the entry in the YAML file (or where else
the value came from, e.g. ``from --set``). When pydantic finds several errors the first
one is reported followed by ``(and N more errors)``.

``Reporter`` makes the messages of one scene (``Reporter.error``);
``validation_error`` turns a pydantic ``ValidationError`` into one, describing what
the schema (``ddaframe.scene.schema``) allows at the failing entry.
"""
from __future__ import annotations

import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import annotated_types
from pydantic import BaseModel, ValidationError

from ddaframe.errors import SceneError
from ddaframe.scene import schema
from ddaframe.scene.loader import LineMap, PathKey, format_path

_MAX_VALUE_CHARS = 80


@dataclass(frozen=True)
class Reporter:
    """Makes the one-line SceneError messages of one scene: ``error(path, problem, value,
    allowed)`` is the error to raise, with the file name and the line of ``path``.

    ``source`` is the scene file (None: no file name), ``lines`` the line of each entry
    (``load_yaml``) and ``data`` the scene mapping as given (it tells where a path meets a
    scalar)."""

    source: Path | None
    lines: LineMap
    data: Any

    def error(self, path: PathKey, problem: str, value: Any, allowed: str = "",
              more: int = 0, kind: type[SceneError] = SceneError) -> SceneError:
        """SceneError naming ``path`` (and its line), the problem, the value and what is
        allowed; ``more``: further errors counted at the end; ``kind``: the SceneError
        subclass (e.g. PluginError)."""
        path = self._trim_to_data(path)
        text = format_path(path)
        line = self._line(path)
        if isinstance(line, str):
            text += f" ({line})"
        elif line is not None:
            text += f" (line {line})"
        text += f": {problem}; got {show(value)}"
        if allowed:
            text += f"; allowed: {allowed}"
        if more:
            text += f" (and {more} more errors)"
        if self.source is not None:
            text = f"{self.source.name}: {text}"
        return kind(" ".join(text.split()))

    def _line(self, path: PathKey) -> int | str | None:
        """Line of the longest prefix of ``path`` known in the line map (or where else the
        value came from, e.g. "from --set"); for an error of a whole mapping (one field
        against another) with a value below it from elsewhere, that too ("line 1;
        time.dt_min from --set")."""
        found = None
        for end in range(len(path), 0, -1):
            if path[:end] in self.lines:
                found = self.lines[path[:end]]
                break
        if isinstance(found, str):
            return found
        below = [(k, v) for k, v in self.lines.items()
                 if isinstance(v, str) and len(k) > len(path) and k[:len(path)] == path]
        if below:
            key, where = below[0]
            return ("" if found is None else f"line {found}; ") + f"{format_path(key)} {where}"
        return found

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


def show(value: Any) -> str:
    """Short repr of an offending value."""
    text = repr(value)
    if len(text) > _MAX_VALUE_CHARS:
        text = text[: _MAX_VALUE_CHARS - 3] + "..."
    return text


def validation_error(err: ValidationError, report: Reporter) -> SceneError:
    """The SceneError for the first error pydantic found."""
    errors = err.errors(include_url=False)
    first = errors[0]
    loc = tuple(first["loc"])
    path = _data_path(loc)
    problem, value, allowed = _explain(first, loc)
    return report.error(path, problem, value, allowed, more=len(errors) - 1)


def _data_path(loc: tuple) -> PathKey:
    """Pydantic loc -> path in the scene data: drop the union tag of a discs entry and of a
    function of time."""
    if len(loc) > 2 and loc[0] == "discs" and isinstance(loc[1], int) \
            and loc[2] in schema.DISC_ENTRY_MODELS:
        loc = loc[:2] + loc[3:]
    return tuple(part for part in loc if part != "[key]" and part not in schema.TIME_FUNCTION_TAGS)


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
    if kind == schema.RULE_ERROR:      # (a rule may ask for a mapping to be shown by its keys)
        if ctx.get("show") == "keys" and isinstance(value, dict):
            value = Given(", ".join(map(str, value)))
        return error["msg"], value, str(ctx.get("allowed", ""))
    if "[key]" in loc or kind == "invalid_key":
        return "a key must be a string", value, "string keys"
    if kind == "extra_forbidden":
        return "unknown key", value, "keys " + ", ".join(_keys_at(loc[:-1]))
    allowed = _describe_at(loc)
    if kind == "missing":
        given = ", ".join(map(str, value)) if isinstance(value, dict) else ""
        return "required key is missing", Given(given), allowed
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


class Given(str):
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
        elif part in schema.TIME_FUNCTION_TAGS:
            annotation, constraints = schema.TIME_FUNCTION_TAGS[part], ()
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
        members = typing.get_args(annotation)
        if schema.ConstantFunctionItem in {_unwrap(a)[0] for a in members}:
            return schema.TIME_FUNCTION_ALLOWED
        if set(members) <= {float, int, str}:       # schema.ParameterValue (a string is refused later)
            return "finite number"
        return "a disc mapping or {square_lattice | hexagonal | row | packing: {...}}, " \
            "{file: discs.csv} or {series: {path, frame}}"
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
