"""Safe YAML loading of scene files, with the line number of every entry.

Only ``yaml.SafeLoader`` (through a subclass that adds no constructors) is
used: tags such as ``!!python/object/apply`` are rejected, never executed.
"""
from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from ddaframe.errors import SceneError, one_line

#: Path of an entry in the scene, e.g. ``("discs", 3, "radius")`` -> 1-based line.
PathKey = tuple[Any, ...]
LineMap = dict[PathKey, int | str]   # 1-based line, or where the value came from ("from --set")


#: YAML 1.1's base-60 numbers (``1:30`` is 90, ``1:30.5`` 90.5), which YAML 1.2 dropped
_SEXAGESIMAL = re.compile(r"^[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?$")


class _SceneLoader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e4`` / ``1.0e4`` as floats (as YAML 1.2 does), and
    ``1:30`` as the string it is (as YAML 1.2 does; YAML 1.1 read it as 90, so
    ``steps: 1:30`` ran 90 steps without a word).

    Plain YAML 1.1 (and so PyYAML) reads exponents without a sign or without
    a dot as strings, which would make ``young: 1.0e4`` a string.
    """

    def resolve(self, kind, value, implicit):
        if kind is yaml.ScalarNode and implicit[0] and _SEXAGESIMAL.match(value):
            return "tag:yaml.org,2002:str"
        return super().resolve(kind, value, implicit)


_SceneLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def format_path(path: PathKey) -> str:
    """``("discs", 3, "radius")`` -> ``"discs[3].radius"``; ``()`` -> ``"scene"``."""
    text = ""
    for part in path:
        if isinstance(part, int) and not isinstance(part, bool):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text or "scene"


def load_yaml(path: str | Path, kind: str = "scene",
              allowed: str = "a mapping such as 'time: ...', 'materials: ...', 'discs: ...'"
              ) -> tuple[dict, LineMap]:
    """Read a scene file (or another YAML input of ddaframe: ``kind`` names it in the
    messages, ``allowed`` says what its top level may be); return its top-level mapping
    and the line of each entry.

    Raises SceneError (one line, prefixed by the file name) if the file cannot
    be read, is not valid YAML, has a duplicated key, uses an unsupported tag,
    or its top level is not a mapping.
    """
    path = Path(path)
    name = path.name
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise SceneError(f"{name}: cannot read the {kind} file: {one_line(str(err))}; allowed: a readable "
                         f"UTF-8 text file (YAML)") from None

    try:
        data, lines = _parse(text, name)
    except yaml.MarkedYAMLError as err:
        raise SceneError(_yaml_error_message(name, err)) from None
    except yaml.YAMLError as err:
        raise SceneError(f"{name}: YAML error: {one_line(str(err))}") from None
    except RecursionError:
        raise SceneError(f"{name}: YAML error: the document is nested too deeply") from None

    if not isinstance(data, dict):
        got = "an empty document" if data is None else type(data).__name__
        raise SceneError(
            f"{name}: line 1: the top level must be a mapping of {kind} keys; got {got}; "
            f"allowed: {allowed}"
        )
    return data, lines


def _parse(text: str, name: str) -> tuple[Any, LineMap]:
    """Compose the document safely, map its lines, then construct the data."""
    loader = _SceneLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None, {}
        lines: LineMap = {}
        _walk(node, (), lines, name, set())
        return loader.construct_document(node), lines
    finally:
        loader.dispose()


def _walk(node: yaml.Node, path: PathKey, lines: LineMap, name: str, active: set[int]) -> None:
    """Record the line of every entry below ``node``; reject duplicated keys.

    ``active`` holds the ids of the nodes being walked, so that a recursive
    alias (``&a [*a]``) is not followed forever.
    """
    if id(node) in active:
        return
    active.add(id(node))
    if isinstance(node, yaml.MappingNode):
        first_line: dict[str, int] = {}
        for key_node, value_node in node.value:
            line = key_node.start_mark.line + 1
            key = key_node.value if isinstance(key_node, yaml.ScalarNode) else None
            if key is not None and key != "<<":
                if key in first_line:
                    raise SceneError(
                        f"{name}: line {line}: {format_path(path + (key,))}: duplicate key {key!r} "
                        f"(first at line {first_line[key]}); allowed: each key once per mapping"
                    )
                first_line[key] = line
                lines[path + (key,)] = line
                _walk(value_node, path + (key,), lines, name, active)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            lines[path + (index,)] = item.start_mark.line + 1
            _walk(item, path + (index,), lines, name, active)
    active.discard(id(node))


def _yaml_error_message(name: str, err: yaml.MarkedYAMLError) -> str:
    """One-line message of a PyYAML error, with its line number."""
    mark = err.problem_mark or err.context_mark
    where = f"line {mark.line + 1}: " if mark is not None else ""
    problem = one_line(err.problem or err.context or str(err))
    if isinstance(err, yaml.constructor.ConstructorError):
        return (
            f"{name}: {where}YAML error: {problem}; "
            "allowed: plain YAML (mappings, lists, strings, numbers, booleans, null), no !!python tags"
        )
    return f"{name}: {where}YAML syntax error: {problem}"
