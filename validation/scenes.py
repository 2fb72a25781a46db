"""The validation scenes (YAML in validation/scenes/) and changes applied to them."""
from __future__ import annotations

import copy
from pathlib import Path

from ddaframe import Model
from ddaframe.scene.loader import load_yaml

SCENES = Path(__file__).resolve().parent / "scenes"


def load(name: str) -> dict:
    """The scene ``validation/scenes/<name>.yaml`` as a dict in the core schema."""
    return load_yaml(SCENES / f"{name}.yaml")[0]


def changed(scene: dict, changes: dict) -> dict:
    """A deep copy of ``scene`` with ``changes`` applied; keys are dotted paths
    ("contact.normal.stiffness", "materials.medium.young"), a value None deletes the key."""
    out = copy.deepcopy(scene)
    for path, value in changes.items():
        *head, last = path.split(".")
        node = out
        for k in head:
            node = node[int(k)] if isinstance(node, list) else node.setdefault(k, {})
        if value is None:
            node.pop(last, None)
        elif isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
    return out


def model(scene: dict) -> Model:
    return Model.from_dict(scene, base_dir=SCENES)
