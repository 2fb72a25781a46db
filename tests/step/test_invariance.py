"""Results do not depend on the characteristic length l nor on the order of the discs.

l only scales the rotation and strain unknowns (D = (u, v, l phi, l eps)), a change of
variables: the trajectories are the same for every l up to round-off. Likewise the disc
order only permutes the rows and columns of the system.

Tolerance. Each quantity q (position as displacement from the start, rotation, strain,
velocity, angular velocity) is compared over the whole 200-step trajectory as
    max |q_a - q_b| <= RTOL * max |q_b|.
Measured maxima of the left side divided by max |q_b|, over every case below (2 shear laws
x 2 policies x 2 integrators, l in {0.01, 20} against l = 0.5, and two permutations):
    l:            position 7.5e-14, rotation 6.9e-14, strain 1.2e-13, velocity 6.9e-14,
                  angular velocity 1.4e-13  (trapezoidal; shi cases <= 7e-14)
    permutation:  position 7.5e-14, rotation 5.3e-14, strain 2.5e-14, velocity 2.7e-14,
                  angular velocity 1.0e-13
That is a few hundred ulps: the round-off of one solve (~1e-16 times the condition number
of K, which grows as l moves away from the disc size because the rotation/strain columns
scale as 1/l^2) amplified over 200 steps. RTOL = 1e-10 leaves a margin of ~700. An error
in how l enters a term changes the results at first order (the rotations and strains are
1e-4 to 1e-1 here and the couplings are O(1)), and test_the_comparison_sees_a_tiny_change
shows that a 1e-6 change of one input already gives differences far above RTOL.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

from conftest import TRAJECTORY_FIELDS, permute_scene, pile_scene, trajectory
from ddaframe import Model

RTOL = 1e-10
STEPS = 200
LAWS = ("shear_contact", "coulomb_friction")
POLICIES = ("open_close", "paper")
INTEGRATORS = ("shi", "trapezoidal")
LENGTHS = (0.01, 20.0)          # compared with REFERENCE_LENGTH; discs have radii 0.3 - 0.55
REFERENCE_LENGTH = 0.5


@lru_cache(maxsize=None)
def run(law: str, policy: str, integrator: str, length: float | None,
        order: tuple[int, ...] | None = None, spin: float = 6.0) -> dict:
    scene = pile_scene(length=length, shear_law=law, policy=policy, integrator=integrator,
                       steps=STEPS)
    scene["discs"][5]["angular_velocity"] = spin
    scene["solver"] = "direct"    # RTOL is the round-off of a backward-stable solve (above);
    # cg stops at a relative residual of 1e-10 (tests/step/test_kernels.py compares the solvers)
    if order is not None:
        scene = permute_scene(scene, order)
    return trajectory(Model.from_dict(scene), STEPS)


def initial_position() -> np.ndarray:
    return np.array([d["center"] for d in pile_scene()["discs"]])


def relative_differences(a: dict, b: dict) -> dict[str, float]:
    """max |a - b| / max |b| per quantity (positions as displacements from the start)."""
    p0 = initial_position()
    out = {}
    for k in TRAJECTORY_FIELDS:
        qa, qb = a[k], b[k]
        if k == "position":
            qa, qb = qa - p0, qb - p0
        out[k] = float(np.max(np.abs(qa - qb)) / np.max(np.abs(qb)))
    return out


def assert_same_trajectories(a: dict, b: dict) -> None:
    diff = relative_differences(a, b)
    assert all(v <= RTOL for v in diff.values()), diff
    # the open/closed and stick/slip decisions are discrete: they must be identical
    np.testing.assert_array_equal(a["closed"], b["closed"])
    np.testing.assert_array_equal(a["slipping"], b["slipping"])


def assert_non_trivial(t: dict) -> None:
    """Every disc rotates and strains, and contacts both stick and slip, so a mistake in
    the l scaling of any term (rotation, strain, their rates, the point offsets of springs
    and loads, the friction coupling) would show in the comparison."""
    final = {k: t[k][-1] for k in TRAJECTORY_FIELDS}
    assert np.all(np.abs(final["rotation"]) > 1e-5), final["rotation"]
    assert np.all(np.abs(final["strain"]) > 1e-5), final["strain"]
    assert np.all(np.abs(final["angular_velocity"]) > 1e-3), final["angular_velocity"]
    assert np.max(np.abs(final["rotation"])) > 0.05                 # the spinning disc
    assert np.max(np.abs(t["position"][-1] - initial_position())) > 1e-3
    assert np.any(t["slipping"] > 0)
    assert np.any(t["closed"] > t["slipping"])                      # some contact sticks
    assert t["closed"].max() >= 5


@pytest.mark.parametrize("integrator", INTEGRATORS)
@pytest.mark.parametrize("policy", POLICIES)
@pytest.mark.parametrize("law", LAWS)
def test_characteristic_length_does_not_change_the_trajectories(law, policy, integrator):
    reference = run(law, policy, integrator, REFERENCE_LENGTH)
    assert_non_trivial(reference)
    for length in LENGTHS:
        assert_same_trajectories(run(law, policy, integrator, length), reference)


ORDERS = {"reversed": (6, 5, 4, 3, 2, 1, 0), "shuffled": (3, 0, 6, 1, 5, 2, 4)}


@pytest.mark.parametrize("order", list(ORDERS))
@pytest.mark.parametrize("law,policy,integrator", [
    ("shear_contact", "open_close", "shi"),
    ("shear_contact", "paper", "shi"),
    ("coulomb_friction", "open_close", "shi"),
    ("coulomb_friction", "paper", "trapezoidal"),
])
def test_disc_order_does_not_change_the_trajectories(law, policy, integrator, order):
    """Permute the discs (springs and loads follow their disc) with the default l."""
    perm = ORDERS[order]
    reference = run(law, policy, integrator, None)
    assert_non_trivial(reference)
    permuted = run(law, policy, integrator, None, perm)
    back = np.argsort(perm)               # permuted disc i is original disc perm[i]
    unpermuted = {k: (v[:, back] if k in TRAJECTORY_FIELDS else v) for k, v in permuted.items()}
    assert_same_trajectories(unpermuted, reference)


def test_the_comparison_sees_a_tiny_change():
    """A relative change of 1e-6 in one initial angular velocity is well above RTOL, so the
    tolerance cannot hide a real dependence on l or on the disc order."""
    reference = run("shear_contact", "open_close", "shi", REFERENCE_LENGTH)
    nudged = run("shear_contact", "open_close", "shi", REFERENCE_LENGTH, spin=6.0 * (1 + 1e-6))
    diff = relative_differences(nudged, reference)
    assert min(diff[k] for k in ("rotation", "angular_velocity")) > 1000 * RTOL, diff
