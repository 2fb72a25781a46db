"""Generate the YAML reference (docs/scene-reference.md) from the schema.

    python -m ddaframe.scene.reference > docs/scene-reference.md

A test checks that the committed file equals the generated one.
"""
from __future__ import annotations

import sys
import typing

from annotated_types import Ge, Gt, Le, Lt, MaxLen, MinLen
from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from . import schema

HEADER = """# Scene reference (YAML)

Generated from `ddaframe/scene/schema.py` by `python -m ddaframe.scene.reference`; do not
edit by hand. Units are the paper's: t, m, s, kN (density in t/m^3, Young's modulus in
kN/m^2, stiffness in kN/m, force in kN, velocity in m/s, angular velocity in rad/s, time
in s, energy in kN m). The unit column gives the unit of every numeric key: "-" for a
dimensionless number (a ratio, a count, an index), "steps" for a number of time steps,
blank for a key that is not a number. Every mapping is strict: an unknown key is an error.
"""


def _type_name(tp) -> str:
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _type_name(typing.get_args(tp)[0])
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        names = [_type_name(a) for a in args]
        return " or ".join(names) + (" (optional)" if len(args) < len(typing.get_args(tp)) else "")
    if origin is typing.Literal:
        return " | ".join(repr(a) for a in typing.get_args(tp))
    if origin in (list, tuple):
        args = typing.get_args(tp)
        return f"list of {_type_name(args[0])}" if args else "list"
    if origin is dict:
        k, v = typing.get_args(tp)
        return f"mapping {_type_name(k)} -> {_type_name(v)}"
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return f"mapping ({tp.__name__})"
    return getattr(tp, "__name__", str(tp))


def _constraints(info) -> str:
    out = []
    for m in info.metadata:
        for cls, sym in ((Gt, ">"), (Ge, ">="), (Lt, "<"), (Le, "<=")):
            if isinstance(m, cls):
                out.append(f"{sym} {getattr(m, next(iter(m.__dataclass_fields__)))}")
        if isinstance(m, MinLen):
            out.append(f"length >= {m.min_length}")
        if isinstance(m, MaxLen):
            out.append(f"length <= {m.max_length}")
    return ", ".join(out)


def _default(info) -> str:
    if info.is_required():
        return "required"
    if info.default_factory is not None:
        value = info.default_factory()
        if isinstance(value, BaseModel):
            return "see below"
        return repr(value)
    return "" if info.default is PydanticUndefined else repr(info.default)


def unit_of(info) -> str:
    """The unit a field declares (``json_schema_extra={"unit": ...}``); '' if none."""
    extra = info.json_schema_extra
    return str(extra.get("unit", "")) if isinstance(extra, dict) else ""


def _models_in(tp, seen) -> list[type[BaseModel]]:
    found = []
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        if tp not in seen:
            seen.add(tp)
            found.append(tp)
        return found
    for a in typing.get_args(tp):
        found += _models_in(a, seen)
    return found


def generate() -> str:
    lines = [HEADER]
    seen: set = set()
    queue = [schema.Scene]
    seen.add(schema.Scene)
    while queue:
        model = queue.pop(0)
        lines.append(f"\n## {model.__name__}\n\n{(model.__doc__ or '').strip()}\n")
        lines.append("| key | type | default | unit | allowed | description |")
        lines.append("|---|---|---|---|---|---|")
        for name, info in model.model_fields.items():
            hints = typing.get_type_hints(model, include_extras=True)
            tp = hints.get(name, info.annotation)
            cells = [f"`{name}`", _type_name(tp), _default(info), unit_of(info),
                     _constraints(info), info.description or ""]
            lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
            queue += _models_in(tp, seen)
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(generate())
