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
    path, name = broken_copy(tmp_path, "cf[:, 0, 0], f[:, 0] = rate, force",
                             "cf[:, 0, 0], f[:, 0] = -rate, force", "flipped")
    load_plugin(path)
    with pytest.raises(AssertionError, match=re.escape(f"{name}: Pi(D) != Pi(0) - F.D + 1/2 D.K.D")):
        check_term(get_term(name), 0)


# ============================================================ collisions: closed forms

#: C in |relative error| <= 1.5 C dt^p, per (case, integrator, quantity): the largest
#: |error| / dt^p of the measured dt-convergence study (dt = 4e-4, 2e-4, 1e-4, 5e-5,
#: 2.5e-5 s; ``python plugins/viscous_damping/closed_forms.py --all``), p = 1 but for the
#: ``trapezoidal`` contact duration of the rigid discs, p = 2 (``SECOND_ORDER``). The
#: restitution and the energy balance are first order under both integrators (the
#: dashpot's force jumps when the contact opens at the end of a step; fitted orders 0.78
#: to 1.38), and where in a step the contact opens makes the error of one dt scatter about
#: C dt, hence the margin of 1.5. ``shi``'s contact duration is first order (its scheme);
#: ``trapezoidal``'s is second order for rigid discs (the dashpot on the Newmark end
#: velocity; fitted 1.94 to 2.00) and first order for the example's elastic ones (1.24:
#: their strain mode takes part in the opening). The rigid discs' strain moves their
#: closed form by at most 4e-7 relative (closed_forms.RIGID_YOUNG), below a hundredth of
#: every error measured but the second-order durations' at the smallest dt (9e-7 > 4e-7:
#: that row is bounded by its C dt^2 plus 4e-7).
MEASURED_C = {      # (restitution, contact_duration, energy_balance), rounded up
    "rigid e=0.3": {"shi": (72.9, 11.8, 14.4), "trapezoidal": (52.5, 1276.0, 10.4)},
    "rigid e=0.5": {"shi": (80.2, 6.83, 53.3), "trapezoidal": (28.0, 1453.0, 18.7)},
    "rigid e=0.9": {"shi": (87.3, 1.50, 742.0), "trapezoidal": (5.63, 1314.0, 48.0)},
    "elastic e=0.5": {"shi": (76.7, 2.08, 151.0), "trapezoidal": (35.8, 1.14, 37.1)},
}
SECOND_ORDER = {(case, "trapezoidal", "contact_duration") for case in MEASURED_C if case.startswith("rigid")}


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


def test_collisions_converge_to_their_closed_forms_at_their_order(study_rows):
    assert len(study_rows) == 4 * 2 * 3
    for row in study_rows:
        c = MEASURED_C[row["case"]][row["integrator"]][cf.QUANTITIES.index(row["quantity"])]
        label = (row["case"], row["integrator"], row["quantity"])
        second = label in SECOND_ORDER
        for dt, error in row["errors"].items():
            assert abs(error) <= 1.5 * c * dt ** (2 if second else 1) + (4e-7 if second else 0.0), (label, dt, error)
        # the fitted slope of log |error| over the five dt (measured 0.78 to 1.38; 1.94 to 2.00)
        low, high = (1.9, 2.1) if second else (0.5, 2.0)
        assert low <= row["order"] <= high, (label, row["order"])


def _settling(dt: float, integrator: str) -> float:
    """x(T) / its closed form - 1 of a rigid disc released at rest touching a floor under
    gravity with the dashpot (e = 0.5): a contact that never opens (zeta = 0.2155, the
    overshoot stays below the static overlap), m x'' + c x' + kp x = m g, x(0) = x'(0) = 0,
    x = x_eq (1 - e^(-zeta w t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t)) at T = 0.05 s."""
    r, rho, kp, g, e, end = 0.5, 2.0, 1.0e4, 10.0, 0.5, 0.05
    m = rho * math.pi * r * r
    zeta = cf.damping_ratio(e)
    w = math.sqrt(kp / m)
    wd = w * math.sqrt(1.0 - zeta**2)
    exact = m * g / kp * (1 - math.exp(-zeta * w * end) * (math.cos(wd * end) + zeta / math.sqrt(1 - zeta**2)
                                                            * math.sin(wd * end)))
    data = {"plugins": [str(PLUGIN_FILE)], "time": {"dt": dt, "steps": int(round(end / dt))},
            "integrator": integrator, "gravity": [0.0, -g],
            "materials": {"disc": {"density": rho, "young": 1e6, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": [0.0, r], "radius": r, "material": "disc"}],
            "walls": [{"name": "floor", "points": [[-5.0, 0.0], [5.0, 0.0]], "material": "disc"}],
            "contact": {"normal": {"stiffness": kp},
                        "damping": {"law": NAME, "parameters": {"restitution": e}}}}
    with registry.isolated():
        model = Model.from_dict(data)
        model.run()
    return (r - float(model.state.position[0, 1])) / exact - 1.0


#: |error| <= 1.5 C dt^2 with C the largest |error| / dt^2 measured at dt = 4e-4 to 5e-5
#: (orders 1.99 to 2.02), rounded up
SETTLING_C = {"trapezoidal": 621.0, "generalized_alpha": 3629.0, "central_difference": 541.0}


@pytest.mark.parametrize("integrator", sorted(SETTLING_C))
def test_a_lasting_damped_contact_is_second_order_under_the_second_order_schemes(integrator):
    """The dashpot takes the approach speed at the time the scheme balances its forces, the
    end velocity of its Newmark relations: on the step's mean speed it lagged by dt / 2 and
    a contact that never opens was first order under every scheme (trapezoidal: -3.4e-3,
    -1.7e-3, -8.7e-4 at dt 4e-4, 2e-4, 1e-4)."""
    errors = [_settling(dt, integrator) for dt in (2e-4, 1e-4, 5e-5)]
    for dt, error in zip((2e-4, 1e-4, 5e-5), errors):
        assert abs(error) <= 1.5 * SETTLING_C[integrator] * dt**2, (dt, error)
    for coarse, fine in zip(errors, errors[1:]):
        assert math.log2(abs(coarse / fine)) >= 1.9, errors


def test_a_lasting_damped_contact_under_shi_is_first_order_as_its_scheme():
    """``shi`` keeps the paper's form (the mean speed, eq. 20) and its own first order."""
    errors = [_settling(dt, "shi") for dt in (2e-4, 1e-4, 5e-5)]
    for coarse, fine in zip(errors, errors[1:]):
        assert 0.9 <= math.log2(abs(coarse / fine)) <= 1.1, errors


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
    path, name = broken_copy(tmp_path, "2.0 * zeta * np.sqrt(km)", "zeta * np.sqrt(km)", "half")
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
    path, name = broken_copy(tmp_path, "normal, tangent=normal.tangent + rate, force0=normal.force0 - force))",
                             "normal))", "forgetful")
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


def test_the_start_acceleration_holds_the_dashpots_start_force(own_registry):
    """The step's F holds the scheme's V0 and a0 terms, not the dashpot's force in the start
    state; ``start_loads`` gives -c E.V0. The example's discs overlapping by 1e-4 m (closed
    from the start) and approaching at 1 m/s: the start acceleration along x is
    -(kp dn + c v0) / m on the left disc and the opposite on the right one (with the F of
    the step's system in its place, the dashpot's share would have had the wrong sign under
    trapezoidal: (1 - gamma / beta) E.V0 = -E.V0)."""
    data = cf.scene(0.5, cf.RIGID_YOUNG, 1e-4, "trapezoidal")
    data["plugins"] = [str(PLUGIN_FILE)]
    overlap = 1e-4
    data["discs"][1]["center"][0] -= overlap
    model = Model.from_dict(data)
    c = 2 * cf.damping_ratio(0.5) * math.sqrt(cf.KP * cf.mass() / 2)
    push = (cf.KP * overlap + c * cf.V0) / cf.mass()
    assert model.state.accel[:, 0] == pytest.approx([-push, push], rel=1e-9)
    assert np.abs(model.state.accel[:, 1:3]).max() == 0.0
