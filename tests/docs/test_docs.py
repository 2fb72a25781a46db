"""Docs that are generated from the code must match it."""
import re
from pathlib import Path

import pytest

from ddaframe.scene.reference import generate

ROOT = Path(__file__).resolve().parents[2]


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


def test_validation_page_is_generated_from_the_committed_json():
    import json

    from ddaframe_validation import report
    recs = json.loads((ROOT / "docs" / "validation.json").read_text())
    committed = (ROOT / "docs" / "validation.md").read_text()
    assert committed == report.build(recs, "figures"), \
        "run: python -m ddaframe_validation.report docs/validation.json docs/validation.md"
    for name in re.findall(r"\]\(figures/([^)]+)\)", committed):
        assert (ROOT / "docs" / "figures" / name).is_file(), name


def test_validation_json_matches_the_code():
    # the committed page must come from this code: its wave_1d baseline numbers are
    # reproduced within the dt-discretisation tolerance of validation/convergence.json
    import json

    from ddaframe_validation import convergence, wave
    recs = {(r["case"], r["quantity"], r["variant"]): r["value"]
            for r in json.loads((ROOT / "docs" / "validation.json").read_text())}
    study = convergence.load()["cases"]["wave_1d"]
    r = wave.run(wave.basic_scene())
    for q in ("c_v", "c_e", "peak_velocity_mean", "peak_strain_mean"):
        assert abs(recs[("wave_1d", q, "baseline")] - getattr(r, q)) <= study[q]["tol"], q


def test_accuracy_page_is_generated_from_the_committed_json(tmp_path):
    import json

    from ddaframe_validation import accuracy
    data = json.loads((ROOT / "docs" / "accuracy.json").read_text())
    out = tmp_path / "accuracy.md"
    accuracy.write_doc(data, out)
    committed = (ROOT / "docs" / "accuracy.md").read_text()
    assert committed == out.read_text(), \
        "run: python -m ddaframe_validation.accuracy --doc docs/accuracy.md --from-json docs/accuracy.json"
    for name in re.findall(r"\]\(figures/([^)]+)\)", committed):
        assert (ROOT / "docs" / "figures" / name).is_file(), name


def test_accuracy_json_matches_the_code():
    # the committed study must come from this code: rerunning two of its runs (the
    # same scene, dt and settings; the engine is deterministic) gives the same values
    import json

    from ddaframe.study import Study
    data = json.loads((ROOT / "docs" / "accuracy.json").read_text())["two_disc_collision"]
    study = Study(ROOT / data["scene"])
    for run in data["runs"]:
        if (run["integrator"], run["solver"], run["dt"]) in {("shi", "direct", 1e-4),
                                                              ("central_difference", "none", 1e-4)}:
            fresh = study.run(run["dt"], run["integrator"], run["solver"])
            for name, value in run["values"].items():
                assert fresh.values[name] == pytest.approx(value, rel=1e-9, abs=1e-15), name


def _has_number(tp) -> bool:
    """Whether a field annotation holds an int or a float (also inside lists, mappings, unions)."""
    import typing

    if tp in (int, float):
        return True
    return any(_has_number(a) for a in typing.get_args(tp))


def _schema_models():
    from pydantic import BaseModel

    from ddaframe.scene import schema
    return [obj for obj in vars(schema).values()
            if isinstance(obj, type) and issubclass(obj, BaseModel) and obj.__module__ == schema.__name__]


def test_every_numeric_schema_field_declares_a_unit():
    # docs/scene-reference.md lists each key's unit from Field(json_schema_extra=unit(...))
    import typing

    from ddaframe.scene.reference import unit_of
    models = _schema_models()
    assert len(models) > 15
    missing = []
    for model in models:
        hints = typing.get_type_hints(model, include_extras=True)
        for name, info in model.model_fields.items():
            if _has_number(hints.get(name, info.annotation)) and not unit_of(info):
                missing.append(f"{model.__name__}.{name}")
    assert not missing, f"numeric keys without a unit (json_schema_extra=unit(...)): {missing}"


def test_unit_check_sees_numbers_inside_containers():
    from typing import Annotated, Optional, Union

    from ddaframe.scene.schema import ParameterValue, Vec2
    assert _has_number(Vec2) and _has_number(Optional[list[int]]) and _has_number(ParameterValue)
    assert _has_number(dict[str, ParameterValue]) and _has_number(Annotated[float, "x"])
    assert not _has_number(bool) and not _has_number(Optional[str]) and not _has_number(Union[str, bool])


_TABLE_RULE = re.compile(r"^\s*\|(\s*:?-+:?\s*\|)+\s*$")


def _broken_tables(text: str) -> list[int]:
    """Lines (1-based) of a table's header rule not followed by a table row: a paragraph put
    between a table's header and its rows ends the table there and shows its rows as text."""
    lines = text.split("\n")
    return [i + 1 for i, line in enumerate(lines) if _TABLE_RULE.match(line)
            and not (i + 1 < len(lines) and lines[i + 1].lstrip().startswith("|"))]


def test_broken_table_check_sees_a_paragraph_after_the_header():
    assert _broken_tables("| a | b |\n|---|---|\n| 1 | 2 |\n") == []
    assert _broken_tables("| a | b |\n|---|---|\nA paragraph.\n\n| 1 | 2 |\n") == [2]


@pytest.mark.parametrize("page", sorted(p.relative_to(ROOT).as_posix() for p in
                                        [ROOT / "README.md", *(ROOT / "docs").rglob("*.md")]))
def test_every_table_header_is_followed_by_its_rows(page):
    assert _broken_tables((ROOT / page).read_text()) == [], f"{page}: a table's rows do not follow its header"
