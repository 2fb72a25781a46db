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


def test_readme_scene_example_runs(tmp_path):
    import re

    from ddaframe import Model
    block = re.search(r"```yaml\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    path = tmp_path / "readme.yaml"
    path.write_text(block)
    m = Model.from_yaml(path)
    m.step(2)
    assert m.state.count == 396
    assert m.active_terms == ["inertia", "elastic", "body_force", "fixed_spring", "normal_contact",
                              "shear_contact"]


def test_readme_python_example_runs():
    import re

    block = re.search(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S).group(1)
    import os
    cwd = os.getcwd()
    os.chdir(ROOT)
    try:
        exec(compile(block, "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
