"""Docs that are generated from the code must match it."""
from pathlib import Path

from ddaframe.scene.reference import generate

ROOT = Path(__file__).resolve().parents[1]


def test_scene_reference_is_up_to_date():
    committed = (ROOT / "docs" / "scene-reference.md").read_text()
    assert committed == generate(), "run: python -m ddaframe.scene.reference > docs/scene-reference.md"


def test_every_registered_term_is_documented_in_formulation():
    from ddaframe.terms import registered_terms
    text = (ROOT / "docs" / "formulation.md").read_text()
    missing = [name for name in registered_terms() if f"`{name}`" not in text]
    assert not missing, f"docs/formulation.md does not describe: {missing}"
