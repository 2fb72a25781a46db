"""The Model composes only the terms a scene needs, and ``import ddaframe`` stays light."""
from __future__ import annotations


import pytest

from conftest import loaded, modules_after, small_scene
from ddaframe import Model

BASE_TERMS = ["inertia", "elastic", "normal_contact"]


def test_frictionless_gravity_free_scene_builds_only_three_terms():
    data = small_scene()
    assert "gravity" not in data and "shear" not in data["contact"]
    assert Model.from_dict(data).active_terms == BASE_TERMS


def _gravity(d):
    d["gravity"] = [0.0, -9.8]


def _zero_gravity(d):
    d["gravity"] = [0.0, 0.0]


def _friction(mu, law=None):
    def edit(d):
        d["contact"]["shear"] = {"friction": mu, **({"law": law} if law else {})}
    return edit


def _viscosity(eta):
    def edit(d):
        d["materials"]["rock"]["viscosity"] = eta
    return edit


def _fixed_spring(d):
    d["fixed_springs"] = [{"disc": 1, "stiffness": 1.0e5}]


def _point_load(d):
    d["point_loads"] = [{"disc": 0, "force": [1.0, 0.0]}]


def _no_contact(d):
    del d["contact"]


#: edit of the small scene -> (terms added, terms removed) relative to BASE_TERMS.
CASES = {
    "gravity": (_gravity, {"body_force"}, set()),
    "zero-gravity": (_zero_gravity, set(), set()),
    "friction-0.5": (_friction(0.5), {"shear_contact"}, set()),
    "friction-0.5-coulomb": (_friction(0.5, "coulomb_friction"), {"coulomb_friction"}, set()),
    "friction-0": (_friction(0.0), set(), set()),
    "viscosity": (_viscosity(0.5), {"viscosity"}, set()),
    "viscosity-0": (_viscosity(0.0), set(), set()),
    "fixed-spring": (_fixed_spring, {"fixed_spring"}, set()),
    "point-load": (_point_load, {"point_load"}, set()),
    "no-contact": (_no_contact, set(), {"normal_contact"}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_each_scene_feature_adds_exactly_its_term(case):
    edit, added, removed = CASES[case]
    data = small_scene()
    edit(data)
    terms = Model.from_dict(data).active_terms
    assert len(terms) == len(set(terms)), terms                 # no term twice
    assert set(terms) == (set(BASE_TERMS) | added) - removed, terms


def test_everything_at_once():
    data = small_scene()
    for edit in (_gravity, _friction(0.5), _viscosity(0.5), _fixed_spring, _point_load):
        edit(data)
    terms = Model.from_dict(data).active_terms
    assert sorted(terms) == sorted(BASE_TERMS + ["body_force", "shear_contact", "viscosity",
                                                 "fixed_spring", "point_load"])


def test_scene_without_contact_has_no_pair_term_and_runs():
    data = small_scene()
    del data["contact"]
    model = Model.from_dict(data)
    assert model.contact_laws == []
    model.step(2)
    assert len(model.contacts) == 0


@pytest.mark.parametrize("code, heavy", [
    # numba loads at the first kernel call, meshio at the first frame, dask in a sweep
    ("import ddaframe; ddaframe.Model",
     ("matplotlib", "meshio", "numba", "dask", "distributed", "ddaframe_validation")),
    # the validation package loads only when `ddaframe validate` or `bench` runs (or shows
    # its help): the parser does not need it, and `ddaframe run` works without it
    ("import ddaframe.cli, ddaframe.sweep; ddaframe.cli.build_parser()",
     ("matplotlib", "dask", "distributed", "ddaframe_validation")),
])
def test_import_does_not_pull_plotting_mesh_cluster_or_validation_code(code, heavy):
    modules = modules_after(code)
    assert "ddaframe.model" in modules                      # the probe did import the package
    for name in heavy:
        assert not loaded(modules, name), name


@pytest.mark.parametrize("bad", [-1, 1.5, "3", True])
def test_step_counts_are_checked(bad):
    from ddaframe import Model, SceneError
    m = Model.from_dict({"time": {"dt": 1e-3, "steps": 1},
                         "materials": {"m": {"density": 1.0, "young": 1.0, "poisson": 0.0}},
                         "discs": [{"center": [0.0, 0.0], "radius": 1.0, "material": "m"}]})
    with pytest.raises(SceneError, match="must be a whole number"):
        m.step(bad)
    with pytest.raises(SceneError, match="must be a whole number"):
        m.run(bad)
