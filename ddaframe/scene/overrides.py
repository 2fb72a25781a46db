"""Changes to a scene mapping addressed by dotted paths ("contact.normal.stiffness").

``with_changes`` is the plain operation (used by the validation variants and sweeps);
``parse_assignment``, ``as_pairs`` and ``apply_assignments`` are the checked form behind the
command line's ``--set key.path=value`` and ``Model.from_yaml``'s changes, whose mistakes
are one-line ``SceneError`` s.
"""
from __future__ import annotations

import copy
from typing import Any

import yaml

from ..errors import SceneError


def null_is_a_value(path: str) -> bool:
    """Whether null at the dotted ``path`` is a value of its own, not the key's default:
    a field of the schema that takes null and has another default (the health limits:
    null = not checked). There a change to None sets null; elsewhere it deletes the key,
    so that the default applies (null is no value of theirs)."""
    import typing

    from pydantic import BaseModel

    from .schema import Scene

    def models(annotation):
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            yield annotation
        for arg in typing.get_args(annotation):
            yield from models(arg)

    def takes_none(annotation) -> bool:
        return annotation is type(None) or any(takes_none(a) for a in typing.get_args(annotation))

    parts, level = path.split("."), [Scene]
    for k, part in enumerate(parts):
        found = [m.model_fields[part] for m in level if part in m.model_fields]
        if not found:              # a list index or a mapping's own key (materials.NAME):
            continue               # the models below are those of this level
        field = found[0]
        if k == len(parts) - 1:
            return (not field.is_required() and field.default is not None
                    and takes_none(field.annotation))
        level = list(models(field.annotation))
        if not level:
            return False
    return False


def with_changes(scene: dict, changes: dict) -> dict:
    """A deep copy of ``scene`` with ``changes`` applied; keys are dotted paths
    ("contact.normal.stiffness", "materials.medium.young", "discs.0.radius"), list items
    by index; a value None deletes the key (the default applies), or sets null where null
    is a value of its own (``null_is_a_value``: a health limit not checked)."""
    out = copy.deepcopy(scene)
    for path, value in changes.items():
        *head, last = path.split(".")
        node = out
        for k in head:
            node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
        if value is None and not null_is_a_value(path):
            node.pop(last, None)
        elif isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return out


def parse_assignment(text: str, option: str = "--set") -> tuple[str, Any]:
    """``"contact.normal.stiffness=1e7"`` -> ``("contact.normal.stiffness", 1e7)``.

    The value is read as YAML, as in a scene file (``1e7`` is a number, ``[0, -9.8]`` a
    list, ``'1'`` a string; ``null`` deletes the key, so that its default applies, except
    where null is a value of its own: ``null_is_a_value``)."""
    from .loader import _parse
    path, sep, raw = text.partition("=")
    path = path.strip()
    if not sep or not path:
        example = (f"{option} contact.normal.stiffness=1e7" if option.startswith("--")
                   else "'contact.normal.stiffness=1e7'")
        raise SceneError(f"{option} {text!r}: expected key.path=value; allowed: e.g. {example}")
    parts = path.split(".")
    if any(p == "" for p in parts):
        raise SceneError(f"{option} {text!r}: the key path {path!r} has an empty part; allowed: "
                         f"names and list indices joined by dots, e.g. discs.0.radius")
    try:
        value, _ = _parse(raw, option) if raw.strip() else (None, {})
    except yaml.YAMLError as err:
        first = str(err).strip().splitlines()[0]
        raise SceneError(f"{option} {path}: the value {raw!r} is not valid YAML ({first}); allowed: a "
                         f"YAML value, e.g. 1e7, [0, -9.81], {{stiffness: 1e6}} or 'text'") from None
    if not raw.strip():
        raise SceneError(f"{option} {path}: no value after '='; allowed: a YAML value, or null to "
                         f"delete the key")
    return path, value


def as_pairs(assignments, option: str = "assignments") -> list[tuple[str, Any]]:
    """The ``(dotted path, value)`` pairs of a list of changes, each given as such a pair or
    as a ``"path=value"`` string (``parse_assignment``, the form of ``--set``); a mapping
    ``{path: value}`` is its items, None no change. Anything else is a one-line SceneError
    naming the item."""
    if assignments is None:
        return []
    if isinstance(assignments, dict):
        assignments = list(assignments.items())
    allowed = ("(dotted path, value) pairs or 'path=value' strings, e.g. "
               "[('time.steps', 3)] or ['time.steps=3']")
    if isinstance(assignments, (str, bytes)) or not hasattr(assignments, "__iter__"):
        raise SceneError(f"{option}: {assignments!r} is not a list of changes; allowed: a list of {allowed}")
    pairs = []
    for index, item in enumerate(assignments):
        if isinstance(item, str):
            pairs.append(parse_assignment(item, f"{option}[{index}]"))
            continue
        if not isinstance(item, (tuple, list)) or len(item) != 2 or not isinstance(item[0], str):
            raise SceneError(f"{option}[{index}]: {item!r} is not a change; allowed: {allowed}")
        path = item[0].strip()
        if not path or any(p == "" for p in path.split(".")):
            raise SceneError(f"{option}[{index}]: the key path {item[0]!r} has an empty part; "
                             f"allowed: names and list indices joined by dots, e.g. discs.0.radius")
        pairs.append((path, item[1]))
    return pairs


def apply_assignments(scene: dict, assignments: list[tuple[str, Any]],
                      option: str = "--set") -> dict:
    """``with_changes`` that checks each path against the scene: list items must exist
    (by index) and a path may not go through a number or a string. Keys that do not exist
    in a mapping are added and then checked by the schema like any scene key.
    ``assignments``: as ``as_pairs`` takes them."""
    out = copy.deepcopy(scene)
    for path, value in as_pairs(assignments, option):
        *head, last = path.split(".")
        node, walked = out, []
        for k in head + [last]:
            at = ".".join(walked) or "the scene"
            is_last = len(walked) == len(head)
            if isinstance(node, list):
                if not k.isdigit() or not int(k) < len(node):     # (no index from the end)
                    raise SceneError(f"{option} {path}: {at} is a list of {len(node)} items, so "
                                     f"{k!r} is not one of its indices; allowed: 0 to {len(node) - 1}")
                if is_last:
                    node[int(k)] = value
                else:
                    node = node[int(k)]
            elif isinstance(node, dict):
                if is_last:
                    if value is None and not null_is_a_value(path):
                        node.pop(k, None)
                    else:
                        node[k] = value
                else:
                    node = node.setdefault(k, {})
            else:
                raise SceneError(f"{option} {path}: {at} is {node!r}, not a mapping or a list, so it "
                                 f"has no key {k!r}; allowed: {at}=value, or a path through mappings "
                                 f"and lists (docs/scene-reference.md)")
            walked.append(k)
    return out
