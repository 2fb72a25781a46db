"""plugins/viscous_damping: the dashpot of the contact's damping slot against closed forms.

The collisions are those of plugins/viscous_damping/closed_forms.py (two equal discs head
on, ``normal_contact`` + ``viscous_damping``): rigid discs (E = 1e10) for e = 0.3, 0.5, 0.9
against e and pi / omega_d, and the example's elastic discs against the closed form of
spring and dashpot with the uniform strain in series (docs/plugin-guide.md, step 7). The
plugin is loaded from its file inside ``registry.isolated()``, so it does not stay
registered for other tests.
"""
from __future__ import annotations

import copy
import importlib.util
import math
import re

import numpy as np
import pytest
import yaml

from conftest import REPO
from ddaframe import Model
from ddaframe.terms import get_term, load_plugin, registry
from ddaframe.testing import check_term

PLUGIN_DIR = REPO / "plugins" / "viscous_damping"
PLUGIN_FILE = PLUGIN_DIR / "ddaframe_viscous_damping.py"
NAME = "viscous_damping"
GUIDE = REPO / "docs" / "plugin-guide.md"

_spec = importlib.util.spec_from_file_location("viscous_damping_closed_forms", PLUGIN_DIR / "closed_forms.py")
cf = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cf)


@pytest.fixture
def own_registry():
    with registry.isolated():
        yield


def broken_copy(tmp_path, old: str, new: str, tag: str) -> tuple[str, str]:
    """A copy of the plugin with one exact piece of its source replaced and the law renamed
    ``viscous_damping_<tag>``: (its file, its name)."""
    source = PLUGIN_FILE.read_text()
    assert source.count(old) == 1, old
    name = f"{NAME}_{tag}"
    path = tmp_path / f"broken_{tag}.py"
    path.write_text(source.replace(old, new).replace(f'name = "{NAME}"', f'name = "{name}"'))
    return str(path), name


# ======================================================================= the harness


def test_harness_passes_on_200_seeds(own_registry):
    load_plugin(str(PLUGIN_FILE))
    law = get_term(NAME)
    assert law.slot == "damping" and law.contact_frame and law.dissipative and not law.state_fields
    for seed in range(200):
        check_term(law, seed)


def test_harness_fails_on_the_sign_flipped_dashpot(tmp_path, own_registry):
    path, name = broken_copy(tmp_path, "cf[:, 0, 0] = self.dashpot_rate(ctx, inputs.normal)",
                             "cf[:, 0, 0] = -self.dashpot_rate(ctx, inputs.normal)", "flipped")
    load_plugin(path)
    with pytest.raises(AssertionError, match=re.escape(f"{name}: Pi(D) != Pi(0) - F.D + 1/2 D.K.D")):
        check_term(get_term(name), 0)


# ============================================================ collisions: closed forms

#: C in |relative error| <= 1.5 C dt, per (case, integrator, quantity): the largest
#: |error| / dt (1/s) of the measured dt-convergence study (dt = 4e-4, 2e-4, 1e-4, 5e-5,
#: 2.5e-5 s; ``python plugins/viscous_damping/closed_forms.py --all``). Both integrators
#: are first order here (the dashpot's force jumps when the contact opens at the end of a
#: step; fitted orders 0.92 to 1.51), and where in a step the contact opens makes the
#: error of one dt scatter about C dt, hence the margin of 1.5. The rigid discs' strain
#: moves their closed form by at most 4e-7 relative (closed_forms.RIGID_YOUNG), below a
#: hundredth of every error measured.
MEASURED_C = {      # (restitution, contact_duration, energy_balance), rounded up
    "rigid e=0.3": {"shi": (72.9, 11.8, 14.4), "trapezoidal": (38.0, 17.3, 7.53)},
    "rigid e=0.5": {"shi": (80.2, 6.83, 53.3), "trapezoidal": (40.0, 11.6, 26.9)},
    "rigid e=0.9": {"shi": (87.3, 1.50, 742.0), "trapezoidal": (5.21, 1.86, 44.5)},
    "elastic e=0.5": {"shi": (76.7, 2.08, 151.0), "trapezoidal": (26.3, 5.63, 30.8)},
}


@pytest.fixture(scope="module")
def study_rows():
    """The closed-form study of closed_forms.py (4 cases x 2 integrators x 5 dt, ~13 s)."""
    return cf.convergence()


def test_the_closed_forms_of_the_example_are_its_references():
    scene = yaml.safe_load((PLUGIN_DIR / "example.yaml").read_text())
    references = {p["name"]: p["reference"] for p in scene["probes"]}
    assert cf.elastic_collision(0.5) == pytest.approx(references, rel=1e-9)
    for e in (0.3, 0.5, 0.9):       # the strain's share at RIGID_YOUNG (E = 1e10)
        assert cf.elastic_collision(e, young=cf.RIGID_YOUNG) == pytest.approx(cf.rigid_collision(e), rel=4e-7)


def test_collisions_converge_to_their_closed_forms_at_first_order(study_rows):
    assert len(study_rows) == 4 * 2 * 3
    for row in study_rows:
        c = MEASURED_C[row["case"]][row["integrator"]][cf.QUANTITIES.index(row["quantity"])]
        label = (row["case"], row["integrator"], row["quantity"])
        for dt, error in row["errors"].items():
            assert abs(error) <= 1.5 * c * dt, (label, dt, error)
        # first order: the fitted slope of log |error| over the five dt (measured 0.92 to 1.51)
        assert 0.5 <= row["order"] <= 2.0, (label, row["order"])


def test_trapezoidal_rigid_restitution_within_one_step_of_dashpot_impulse(study_rows):
    # derived bound: the step in which the overlap reaches zero is solved either without the
    # contact or with it for the whole step, so the separation speed misses or gains at
    # most the dashpot's impulse over one step, c v dt / m* = 2 zeta omega0 dt relative;
    # trapezoidal adds its second-order error, bounded here by (omega0 dt)^2
    omega0 = math.sqrt(cf.KP / (cf.mass() / 2))
    rows = [r for r in study_rows if r["case"].startswith("rigid") and r["integrator"] == "trapezoidal"
            and r["quantity"] == "restitution"]
    assert len(rows) == 3
    for row in rows:
        zeta = cf.damping_ratio(row["reference"])
        for dt, error in row["errors"].items():
            assert abs(error) <= 2 * zeta * omega0 * dt + (omega0 * dt) ** 2, (row["case"], dt, error)


def test_the_guide_prints_this_table(study_rows):
    text = GUIDE.read_text(encoding="utf-8")
    block = re.search(r"^<!-- table: closed-forms -->\n\n((?:\|.*\n)+)", text, re.M).group(1)
    quoted = [line.split("|")[1:-1] for line in block.splitlines()[2:]]
    rows = cf.table(study_rows)
    assert [q[0].strip() for q in quoted] == [r["quantity"] for r in rows]
    for q, r in zip(quoted, rows):
        value, reference, error, dt, order = (float(x) for x in q[1:])
        # to the printed digits: 6 significant (value, reference), 3 (error, order 2 decimals)
        assert value == pytest.approx(r["value"], rel=1e-5) and reference == pytest.approx(r["reference"], rel=1e-5)
        assert error == pytest.approx(r["error"], rel=6e-3) and dt == r["dt"]
        assert abs(order - r["order"]) <= 0.006, r["quantity"]


def test_a_wrong_dashpot_coefficient_fails_the_rigid_restitution(tmp_path, own_registry):
    # the factor 2 of c = 2 zeta sqrt(kn m*) dropped: half the damping, a restitution
    # near 0.7 instead of 0.5, far outside the first-order bound of the test above
    path, name = broken_copy(tmp_path, "c = 2.0 * zeta * np.sqrt(", "c = zeta * np.sqrt(", "half")
    data = cf.scene(0.5, cf.RIGID_YOUNG, 5e-5)
    data["plugins"], data["contact"]["damping"]["law"] = [path], name
    error = cf.measure(data)["restitution"] / 0.5 - 1
    assert abs(error) > 10 * 1.5 * MEASURED_C["rigid e=0.5"]["shi"][0] * 5e-5, error


# ============================================================ what friction is given


def friction_mismatch(plugin: str, law: str) -> tuple[float, int]:
    """An oblique impact in gross slip (the example's discs, the left one also moving at
    3 m/s across the line of centres; the paper's shear_contact, mu = 0.5, a stick spring
    stiff enough that every closed step slips): the largest difference, relative to the
    largest friction force, between the committed friction force and mu/2 times the
    step's total normal force kp dn + c (E.D) / dt, and the number of slipping steps."""
    data = cf.scene(0.5, cf.ELASTIC_YOUNG, 1e-4)
    data["plugins"], data["contact"]["damping"]["law"] = [plugin], law
    data["discs"][0]["velocity"] = [1.0, 3.0]
    data["contact"]["shear"] = {"law": "shear_contact", "friction": 0.5, "stiffness": 1.0e8}
    del data["probes"]
    mu, kp, dt = 0.5, cf.KP, 1e-4
    c = 2 * cf.damping_ratio(0.5) * math.sqrt(kp * cf.mass() / 2)
    rows = []

    def record(model):
        report = model.contacts
        if len(report) and report.state[0] != "open":
            dn0 = model.contact_stage.current.geometry.dn0[0]       # this step's start
            rows.append((report.state[0], dn0, report.penetration[0], report.shear_force[0]))

    with registry.isolated():
        Model.from_dict(data).run(callback=record)
    states, dn0, dn, shear = (np.array(x) for x in zip(*rows))
    assert set(states) == {"slip"}, set(states)
    expected = 0.5 * mu * np.maximum(kp * dn + c * (dn - dn0) / dt, 0.0)
    return float(np.max(np.abs(np.abs(shear) - expected)) / np.max(np.abs(shear))), len(rows)


def test_friction_sees_spring_and_dashpot():
    # the paper's slip friction is mu/2 of the linearised normal force that the shear law
    # is given (formulation 4.9), and viscous_damping passes on spring + dashpot; the
    # identity holds to round-off (1e-12 of the largest force)
    mismatch, steps = friction_mismatch(str(PLUGIN_FILE), NAME)
    assert steps > 200 and mismatch < 1e-12, mismatch


def test_a_pass_on_that_forgets_the_dashpot_fails_the_friction_test(tmp_path, own_registry):
    path, name = broken_copy(tmp_path, "tangent = normal.tangent + self.dashpot_rate(ctx, normal)",
                             "tangent = normal.tangent", "forgetful")
    load_plugin(path)
    for seed in range(20):              # the harness does not see it ...
        check_term(get_term(name), seed)
    mismatch, _ = friction_mismatch(path, name)
    assert mismatch > 0.1, mismatch     # ... the friction forces do (the dashpot is c v ~ 40 kN)


def test_pass_on_adds_the_dashpot_rate_to_the_normal_tangent(own_registry):
    model = Model.from_dict(cf.scene(0.5, cf.ELASTIC_YOUNG, 1e-4)).step(20)    # in contact
    stage = model.contact_stage
    normal = stage.normal.response(model.context(stage.current))     # what the damping law is given
    damped = stage.inputs.normal                                     # what the shear law would be
    c = 2 * cf.damping_ratio(0.5) * math.sqrt(cf.KP * cf.mass() / 2)
    assert normal.closed.all() and np.array_equal(damped.closed, normal.closed)
    assert np.array_equal(damped.force0, normal.force0)
    assert damped.tangent == pytest.approx(normal.tangent + c / 1e-4, rel=1e-14)


# ================================================================ state and bookkeeping


def test_a_restart_mid_impact_is_bitwise(own_registry):
    data = cf.scene(0.5, cf.ELASTIC_YOUNG, 1e-4)
    straight = Model.from_dict(data).step(300)
    first = Model.from_dict(data).step(150)           # the contact lasts 320 steps
    saved = copy.deepcopy(first.state_dict())
    again = Model.from_dict(data)
    again.load_state_dict(saved)
    again.step(150)
    for field in ("position", "rotation", "strain", "rate"):
        assert np.array_equal(getattr(again.state, field), getattr(straight.state, field)), field


def test_study_treats_the_damping_law_as_dissipative(own_registry):
    from ddaframe.study import conservative
    load_plugin(str(PLUGIN_FILE))
    from ddaframe.scene.build import build_scene
    data = yaml.safe_load((PLUGIN_DIR / "example.yaml").read_text())
    assert not conservative(build_scene(data, source=PLUGIN_DIR / "example.yaml"))
