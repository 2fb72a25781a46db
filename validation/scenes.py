"""The validation scenes (YAML in validation/scenes/) and changes applied to them."""
from __future__ import annotations

from pathlib import Path

from ddaframe import Model
from ddaframe.scene.loader import load_yaml
from ddaframe.scene.overrides import with_changes

SCENES = Path(__file__).resolve().parent / "scenes"


def load(name: str) -> dict:
    """The scene ``validation/scenes/<name>.yaml`` as a dict in the core schema."""
    return load_yaml(SCENES / f"{name}.yaml")[0]


def changed(scene: dict, changes: dict) -> dict:
    """A deep copy of ``scene`` with dotted-path ``changes`` applied (see
    ``ddaframe.scene.overrides.with_changes``)."""
    return with_changes(scene, changes)


def model(scene: dict) -> Model:
    return Model.from_dict(scene, base_dir=SCENES)
