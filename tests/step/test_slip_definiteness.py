"""When the paper's friction law makes the step's matrix indefinite, and the scene warning
that says so (``ddaframe.scene.build._indefinite_slip``, docs/formulation.md §4.9).

A sliding ``shear_contact`` adds C_ns = C_sn = c = (mu/2) kn in its (normal, shear) frame and
nothing to C_ss. For one contact between two free rigid discs of mass m the step matrix
(inertia (1 - alpha_m) M S / (beta dt^2) plus the contact) is positive definite exactly when
the frame's 2 x 2 block diag(a, b) + [[kn, c], [c, 0]] is, where a and b are the inertia
on the contact's relative normal and shear motions: a = (1 - alpha_m) (m / 2) / (beta dt^2),
b = (1 - alpha_m) (m / 6) / (beta dt^2) (E M^-1 E^T = 2 / m over the translations; G M^-1
G^T = 6 / m with the rotations; E M^-1 G^T = 0). So it is indefinite where c^2 > (a + kn) b,
that is where the ratio R dt^2 = 3 mu^2 kn beta dt^2 / (2 (1 - alpha_m) m) exceeds
1 + a / kn, i.e. from dt*^2 = (1 + sqrt(1 + 3 mu^2)) / (2 R). A disc that slides at several
contacts shares its inertia among them, so a block of sliding discs turns indefinite at a
smaller ratio; split among at most SLIP_CONTACTS = 6 contacts (a hexagonal packing's), each
block stays definite while 6 R dt^2 <= 1, and the warning fires from there.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.system import fixed_system

R_DISC, DENSITY, KN, MU = 0.05, 1.8, 1.0e4, 0.5
MASS = DENSITY * math.pi * R_DISC ** 2


SPACING = 2 * R_DISC - 1e-5              # touching (1e-5 m overlap)
PAIR = [(0.0, 0.0), (SPACING, 0.0)]
BLOCK = [(i * SPACING, j * SPACING) for i in range(3) for j in range(3)]   # 3 x 3, 12 contacts
#: the slip signs of BLOCK's 12 contacts (in the stage's order) that give the smallest
#: eigenvalue at R dt^2 = 0.6: found by trying all 4,096 (-413 there)
BLOCK_SIGNS = (1, -1, -1, -1, 1, 1, 1, -1, 1, -1, -1, 1)


def pair(dt: float, integrator: str = "shi", law: str = "shear_contact", centres=PAIR) -> dict:
    return {"time": {"dt": dt, "steps": 1}, "integrator": integrator,
            "materials": {"m": {"density": DENSITY, "young": 1.0e6, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": list(c), "radius": R_DISC, "material": "m"} for c in centres],
            "contact": {"normal": {"stiffness": KN}, "shear": {"law": law, "friction": MU}}}


def smallest_eigenvalue_sliding(dt: float, integrator: str, centres=PAIR, signs=None) -> float:
    """The smallest eigenvalue of the step matrix with every contact closed and sliding
    (with ``signs``, else all +1)."""
    model = Model.from_dict(pair(dt, integrator, centres=centres))
    stage = model.contact_stage
    ctx = model.context(None, dt)
    contacts = stage.begin_step(ctx)
    contacts.state["slipping"] = np.ones(contacts.count, dtype=bool)
    contacts.state["slip_sign"] = np.ones(contacts.count) if signs is None else np.asarray(signs, float)
    stage.close(ctx, np.ones(contacts.count, dtype=bool))
    system, _ = fixed_system(model.state.count, model.step_terms, ctx)
    system = stage.system(system, ctx)
    constraint = model.kinematics.step(model.time, model.time + dt, None)
    if constraint is not None:              # the rigid discs' strain unknowns are not modes
        system = constraint.reduce(system)
    return float(np.linalg.eigvalsh(system.assembled().toarray()).min())


def rate(integrator: str) -> float:
    """R of the module docstring: the pair's ratio is R dt^2."""
    scheme = Model.from_dict(pair(1e-3, integrator)).integrator
    return 3 * MU ** 2 * KN * scheme.beta / (2 * (1 - scheme.alpha_m) * MASS)


def threshold(integrator: str) -> float:
    """dt* of the module docstring."""
    return math.sqrt((1 + math.sqrt(1 + 3 * MU ** 2)) / (2 * rate(integrator)))


def warned(dt: float, integrator: str = "shi", law: str = "shear_contact") -> bool:
    return any("indefinite" in w for w in Model.from_dict(pair(dt, integrator, law)).scene.warnings)


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal", "generalized_alpha"])
def test_the_sliding_pair_turns_indefinite_at_the_derived_step(integrator):
    """2 % either side of dt*: positive definite below, a negative eigenvalue above (the
    derivation is exact for this pair, so the margin only has to clear round-off)."""
    dt = threshold(integrator)
    assert smallest_eigenvalue_sliding(0.98 * dt, integrator) > 0
    assert smallest_eigenvalue_sliding(1.02 * dt, integrator) < 0


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal", "generalized_alpha"])
def test_the_warning_fires_before_the_matrix_turns_indefinite(integrator):
    """The warning fires from 6 R dt^2 = 1: silent at 0.95 of that step, warned at 1.05."""
    first = math.sqrt(1 / (6 * rate(integrator)))
    assert first < threshold(integrator)
    assert not warned(0.95 * first, integrator)
    assert warned(1.05 * first, integrator)


def test_a_block_of_sliding_discs_turns_indefinite_below_the_pairs_ratio():
    """Discs that slide at several contacts share their inertia: the 3 x 3 block with
    BLOCK_SIGNS is indefinite at R dt^2 = 0.6, where one pair is not (its bound is 1), and
    the warning (from 6 R dt^2 = 1) says so; at 6 R dt^2 = 0.95 the same slide is definite."""
    dt = math.sqrt(0.6 / rate("shi"))
    assert smallest_eigenvalue_sliding(dt, "shi") > 0                       # the pair
    assert smallest_eigenvalue_sliding(dt, "shi", BLOCK, BLOCK_SIGNS) < 0    # the block
    assert warned(dt)
    quiet = math.sqrt(0.95 / (6 * rate("shi")))
    assert smallest_eigenvalue_sliding(quiet, "shi", BLOCK, BLOCK_SIGNS) > 0
    assert not warned(quiet)


def test_no_warning_for_the_laws_whose_slip_adds_no_block():
    """coulomb_friction's slip is a load (K = 0), central differences solve no matrix, and
    under ``conserving`` shear_contact's slide is a load of the start normal force (no C_ns):
    its sliding pair is definite where the trapezoidal rule's is not."""
    dt = 3 * threshold("shi")
    assert warned(dt)
    assert not warned(dt, law="coulomb_friction")
    assert not warned(dt, integrator="central_difference")
    assert not warned(dt, integrator="conserving")
    assert smallest_eigenvalue_sliding(dt, "conserving") > 0 > smallest_eigenvalue_sliding(dt, "trapezoidal")


def test_an_error_controlled_run_is_checked_at_its_largest_step():
    """With time.tolerance the steps grow up to dt_max and land on every output time
    (output.every dt): the warning is for the smaller, not for the first guess dt."""
    small = math.sqrt(0.5 / (6 * rate("generalized_alpha")))       # 6 R dt^2 = 0.5: silent
    data = pair(small, "generalized_alpha")
    data["time"] = {"dt": small, "end": 1.0, "tolerance": 1e-3}
    data["output"] = {"every": 10}
    assert any("indefinite" in w for w in Model.from_dict(data).scene.warnings)
    data["time"]["dt_max"] = small
    assert not any("indefinite" in w for w in Model.from_dict(data).scene.warnings)
    data["time"]["dt_max"], data["output"]["every"] = 100 * small, 1     # the output spacing bounds it
    assert not any("indefinite" in w for w in Model.from_dict(data).scene.warnings)


def test_the_warning_is_for_the_lightest_disc_and_names_the_definite_step():
    """Beside a disc 100 times heavier, the light pair's ratio decides: at 1.05 of its
    first warned step the scene warns, naming a definite step of 1/sqrt(1.05) of that one
    (the heavy disc's ratio is 100 times smaller); with every disc as heavy, silent."""
    first = math.sqrt(1 / (6 * rate("shi")))
    data = pair(1.05 * first)
    data["materials"]["heavy"] = {"density": 100 * DENSITY, "young": 1.0e6, "poisson": 0.3, "rigid": True}
    data["discs"].append({"center": [5.0, 5.0], "radius": R_DISC, "material": "heavy"})
    [warning] = [w for w in Model.from_dict(data).scene.warnings if "indefinite" in w]
    assert "the lightest discs (0.0141 t)" in warning
    assert f"steps below {first * 1.05 / math.sqrt(1.05 ** 2):.3g} s keep it definite" in warning
    for d in data["discs"]:
        d["material"] = "heavy"
    assert not any("indefinite" in w for w in Model.from_dict(data).scene.warnings)


def test_no_warning_for_a_normal_law_whose_stiffness_is_of_the_materials():
    """hertz (no contact.normal.stiffness) is not checked: far above the linear law's first
    warned step, silent."""
    data = pair(10 * math.sqrt(1 / (6 * rate("shi"))))
    data["contact"]["normal"] = {"law": "hertz"}
    data["contact"]["shear"]["stiffness"] = KN
    data["plugins"] = [str(Path(__file__).resolve().parents[2] / "plugins" / "hertz_mindlin" / "ddaframe_hertz_mindlin.py")]
    assert not any("indefinite" in w for w in Model.from_dict(data).scene.warnings)
