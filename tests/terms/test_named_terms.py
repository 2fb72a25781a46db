"""Step terms a scene names (``terms:``, ``Term.reads = "terms"``): a plugin's disc term
takes part, with its parameters, only where a scene asks for it; and what ``register``
refuses of a term's declarations."""
from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from ddaframe import Model, PluginError
from ddaframe.errors import SceneError
from ddaframe.health import energy_scale
from ddaframe.terms import Phase, Support, Term, register, registry

#: the plugin of docs/plugin-guide.md, step 10 (its snippet ``step_term``)
_GUIDE = Path(__file__).resolve().parents[2] / "docs" / "plugin-guide.md"
TIE = re.search(r"^<!-- snippet: step_term -->\n\n```python\n(.*?)^```$", _GUIDE.read_text(encoding="utf-8"),
                re.M | re.S).group(1)
RADIUS, DENSITY, K, DT, STEPS = 0.5, 1.0, 50.0, 1e-3, 200


@pytest.fixture
def plugin(tmp_path):
    (tmp_path / "tie.py").write_text(TIE)
    with registry.isolated():
        yield tmp_path / "tie.py"


def scene(plugin, terms) -> dict:
    data = {"time": {"dt": DT, "steps": STEPS}, "integrator": "trapezoidal", "solver": "direct",
            "materials": {"m": {"density": DENSITY, "young": 1e4, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": [0.0, 0.0], "radius": RADIUS, "material": "m", "velocity": [1.0, 0.0]}],
            "plugins": [str(plugin)]}
    if terms is not None:
        data["terms"] = terms
    return data


def test_a_named_term_is_composed_with_its_parameters(plugin):
    """The tied disc is a spring-mass x'' = -w^2 x, w^2 = k / (rho pi r^2), from x = 0 at
    v0 = 1: the trapezoidal rule keeps the amplitude v0 / w and turns at Omega with
    tan(Omega dt / 2) = w dt / 2, so x_n = sin(Omega n dt) / w, to round-off (1e-12 of the
    amplitude). The energy ledger holds its stored energy (`spring`, near its largest after
    a quarter period): the total is constant to round-off."""
    m = Model.from_dict(scene(plugin, {"tie_for_test": {"stiffness": K}}))
    assert m.active_terms[-1] == "tie_for_test"
    e0 = m.energy()["total"]
    m.run()
    w = math.sqrt(K / (DENSITY * math.pi * RADIUS ** 2))
    omega = 2.0 * math.atan(0.5 * w * DT) / DT
    x = math.sin(omega * STEPS * DT) / w
    assert m.state.position[0, 0] == pytest.approx(x, abs=1e-12 / w)
    e = m.energy()
    assert e["spring"] > 0.1 * e0 and e["total"] == pytest.approx(e0, rel=1e-12)


def test_a_loaded_term_takes_no_part_where_the_scene_does_not_name_it(plugin):
    """Loaded (the plugin in `plugins:`), not named: not composed; the disc flies free.
    (A term that reads a built-in part, "discs", is composed wherever its from_scene says:
    in every scene of the process, or of every process where its plugin is installed.)"""
    m = Model.from_dict(scene(plugin, None)).run()
    assert "tie_for_test" not in m.active_terms
    assert m.state.position[0, 0] == pytest.approx(STEPS * DT, rel=1e-12)


@pytest.mark.parametrize("terms, field, fragment", [
    ({"tie_for_test": {"stiffness": -1.0}}, "terms.tie_for_test.stiffness", "must be >= 0; got -1.0"),
    ({"tie_for_test": {"stiff": 1.0}}, "terms.tie_for_test.stiff", "unknown parameter of term 'tie_for_test'; "
                                                                   "got 1.0; allowed: stiffness"),
    ({"tie_for_test": {}}, "terms.tie_for_test", "required parameter 'stiffness' of term 'tie_for_test' is missing"),
    ({"tie_for_test": None}, "terms.tie_for_test", "required parameter 'stiffness'"),
    ({"elastic": {}}, "terms.elastic", "term 'elastic' is composed from discs, not named; got 'elastic'; "
                                       "allowed: tie_for_test"),
    ({"nope": {}}, "terms.nope", "unknown term; got 'nope'; allowed: tie_for_test"),
])
def test_a_bad_terms_entry_is_one_line_naming_it(plugin, terms, field, fragment):
    with pytest.raises(SceneError) as err:
        Model.from_dict(scene(plugin, terms))
    text = str(err.value)
    assert text.startswith(field) and fragment in text and "\n" not in text, text


def _term(**declared):
    body = {"__doc__": "Pi = 0, K = 0, F = 0.", "name": "declared_for_test", "support": Support.DISC,
            "phase": Phase.STEP, **declared}
    return type("Declared", (Term,), body)


@pytest.mark.parametrize("declared, fragment", [
    ({"reads": "disc"}, "reads 'disc', which no scene has; allowed: discs, gravity"),
    ({"reads": "contact"}, "reads 'contact'; allowed: 'contact' for a contact law and only for one"),
    ({"stored_energy_key": "centrifugal"}, "stored_energy_key 'centrifugal'; allowed: strain, contact, spring"),
])
def test_register_refuses_a_part_or_energy_bucket_that_does_not_exist(declared, fragment):
    """A `reads` no scene has was never composed (the term silently took no part), and a
    stored-energy bucket of its own stopped Model.energy() with a KeyError."""
    with registry.isolated():
        with pytest.raises(PluginError, match=fragment):
            register(_term(**declared))


def test_the_energy_scale_counts_a_negative_stored_energy_by_its_size():
    """A potential below zero in a bucket (a centrifugal field's) made the scale small or
    negative, and the growth of a correct run was read as e.g. 4.9e288 at step 1."""
    e = {"kinetic": 1.0, "strain": 0.5, "contact": 0.0, "spring": -2.0, "gravity": -0.25, "work": 0.0}
    assert energy_scale(e) == 3.75


def test_a_named_term_that_is_not_a_step_term_is_a_line_naming_it(plugin):
    """A term that reads 'terms' in the iteration phase is refused where the scene names it,
    with its line (it was refused later, at composition, without one)."""
    iteration = type("Later", (Term,), {"__doc__": "Pi = 0, K = 0, F = 0.", "name": "later_for_test",
                                        "support": Support.DISC, "phase": Phase.ITERATION, "reads": "terms"})
    register(iteration)
    with pytest.raises(SceneError) as err:
        Model.from_dict(scene(plugin, {"later_for_test": {}}))
    assert str(err.value).startswith("terms.later_for_test: term 'later_for_test' is not a step-phase term"), err.value
