"""Quasi-static analysis (``integrator.dynamics``, Shi's dynamic ratio) against closed forms.

With dynamics 0 every step starts at rest: Shi's inertia term (K = 2 M / dt^2, F = 2 M V0 /
dt, tests/step/test_analytic.py) keeps only its stiffness c = 2 m / dt^2, a spring tying
each disc to where the step starts. A step is then one relaxation step towards the static
solution: an error mode of stiffness lambda shrinks by c / (c + lambda) per step, so a large
dt reaches equilibrium in a few steps, and what it converges to (K x = F) has no dt in it.
An unbalanced force F moves a free body by F dt^2 / (2 m) per step.

Units t, m, s, kN; rigid discs (no strain unknown); the direct solver (its round-off, not
cg's 1e-10 tolerance, is what the tolerances allow). The bonded pairs use the parallel_bond
plugin loaded by file path (discs to discs only: ``bond_walls`` is 0). Needs plugins/cundall_strack
installed (the history shear spring).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import REPO
from ddaframe import Model

EPS = np.finfo(float).eps
BOND_PLUGIN = str(REPO / "plugins" / "parallel_bond" / "ddaframe_parallel_bond.py")
G, R, RHO = 9.81, 0.5, 2.0
DISC_MASS = RHO * math.pi * R * R
KN = KS = 1.0e7


def materials():
    return {"rock": {"density": RHO, "young": 1e9, "poisson": 0.3, "rigid": True},
            "steel": {"density": 1.0, "young": 1e9, "poisson": 0.3}}


# ================================================================ bonded pair on a slope

def slope_pair_scene(theta_deg, mu, dt, steps, bond, dynamics=0.0):
    """Two bonded discs lying along a slope wall of angle theta (so the pair cannot roll),
    their contacts at the static penetration of their own weight."""
    th = math.radians(theta_deg)
    t = np.array([math.cos(th), -math.sin(th)])
    n = np.array([math.sin(th), math.cos(th)])
    c0 = (R - DISC_MASS * G * math.cos(th) / KN) * n
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G], "plugins": [BOND_PLUGIN],
        "materials": materials(),
        "discs": [{"center": (c0 + 2 * R * k * t).tolist(), "radius": R, "material": "rock"}
                  for k in range(2)],
        "walls": [{"name": "slope", "points": [(-5 * t).tolist(), (50 * t).tolist()], "material": "steel"}],
        "contact": {
            "normal": {"stiffness": KN},
            "shear": {"law": "cundall_strack", "friction": mu, "stiffness": KS},
            "cohesion": {"law": "parallel_bond", "parameters": {
                "normal_stiffness": bond, "shear_stiffness": bond,
                "tensile_strength": 1e15, "shear_strength": 1e15}},
        },
        "integrator": {"name": "shi", "dynamics": dynamics}, "solver": "direct",
        "health": {"max_energy_growth": None},
    }


def along_slope(theta_deg, scene):
    """Run the scene; the pair's mean displacement along the slope after every step."""
    th = math.radians(theta_deg)
    t = np.array([math.cos(th), -math.sin(th)])
    m = Model.from_dict(scene)
    x0 = m.state.position.copy()
    out = []
    m.run(callback=lambda model: out.append(float(np.mean((model.state.position - x0) @ t))))
    return m, np.array(out)


def test_bonded_pair_stays_at_rest_below_the_friction_angle():
    # theta = 20 deg, mu = 0.5 (friction angle 26.6 deg). Static closed form of a rigid
    # pair on its two contact springs: the friction forces F = M g sin(theta), applied at
    # the arm l = r - delta/2 below the centroid, shift normal force down the slope,
    # N = M g cos(theta)/2 -+ F l / (2r), and tilt the pair by F l / (2 kn r^2). The upper
    # contact's share of F (F/2 = 5.27 kN with equal springs) exceeds mu N_up = 4.60 kN,
    # so it slips at mu N_up and the lower one holds the rest:
    #   u = (F - mu N_up) / ks + F l^2 / (2 kn r^2) = 1.1206e-6 m along the slope.
    # The closed form takes the bonds as rigid: measured u / u_closed - 1 = 3.5e-2, 3.5e-3,
    # 3.5e-4, 3.5e-5 for bond stiffnesses 1e8, 1e9, 1e10, 1e11 kN/m^3 (1 / kb); at 1e11
    # tolerance 1e-4 (also on the contact forces). At rest: the last steps move by
    # round-off (measured 1.8e-17 m a step; allowed 4 eps, the coordinates being ~1 m).
    theta, mu = 20.0, 0.5
    assert math.tan(math.radians(theta)) < mu
    m, u = along_slope(theta, slope_pair_scene(theta, mu, 0.01, 60, bond=1e11))
    th = math.radians(theta)
    mass = 2 * DISC_MASS
    f = mass * G * math.sin(th)
    delta = DISC_MASS * G * math.cos(th) / KN
    arm = R - delta / 2
    n_up = mass * G * math.cos(th) / 2 - f * arm / (2 * R)
    assert f / 2 > mu * n_up                                  # partial slip, as derived
    u_closed = (f - mu * n_up) / KS + f * arm**2 / (2 * KN * R * R)
    assert u[-1] == pytest.approx(u_closed, rel=1e-4)
    assert np.max(np.abs(np.diff(u[-10:]))) <= 4 * EPS
    c = m.contacts                     # disc 0 is the upper one
    wall = c.pairs[:, 1] == -1
    np.testing.assert_allclose(c.normal_force[wall], [n_up, mass * G * math.cos(th) - n_up], rtol=1e-4)
    # the upper contact at its friction limit (at rest there, it may report stick or slip)
    np.testing.assert_allclose(np.abs(c.shear_force[wall]), [mu * n_up, f - mu * n_up], rtol=1e-4)


def test_bonded_pair_slides_above_the_friction_angle():
    # theta = 35 deg > 26.6 deg: the unbalanced force M g (sin - mu cos) moves the pair,
    # started from rest each step, by g (sin(theta) - mu cos(theta)) dt^2 / 2 = 8.044e-5 m
    # every step (dt = 0.01), from the first step on (the shear springs' stretch at the
    # limit, mu N / ks = 7e-7 m, is far below one step's slide; at dt = 1e-3 it is not,
    # and the first step falls 17 % short). What is left is round-off: the friction mu N
    # comes from a penetration delta = 1.4e-6 m that is a difference of ~1 m coordinates,
    # eps / delta = 1.5e-10 relative, and the net force is 0.4 of mu N: 4e-10 relative on
    # the step. Measured max 1.0e-9 (bond stiffness 1e7, 1e9 and 1e11 kN/m^3 alike: the
    # translation is rigid); tolerance 1e-8.
    theta, mu, dt = 35.0, 0.5, 0.01
    th = math.radians(theta)
    assert math.tan(th) > mu
    m, u = along_slope(theta, slope_pair_scene(theta, mu, dt, 40, bond=1e9))
    step = G * (math.sin(th) - mu * math.cos(th)) * dt * dt / 2
    np.testing.assert_allclose(np.diff(np.concatenate([[0.0], u])), step, rtol=1e-8)
    c = m.contacts
    assert list(c.state[c.pairs[:, 1] == -1]) == ["slip", "slip"]


# ================================================================ settled column

COLUMN = 5
WEIGHT = DISC_MASS * G


def column_scene(dt, steps, dynamics):
    """COLUMN rigid discs stacked on a floor wall, touching, no penetration: at t = 0 the
    whole weight is unbalanced."""
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G], "materials": materials(),
        "discs": [{"center": [0.0, R + 2 * R * q], "radius": R, "material": "rock"} for q in range(COLUMN)],
        "walls": [{"name": "floor", "points": [[-2.0, 0.0], [2.0, 0.0]], "material": "steel"}],
        "contact": {"normal": {"stiffness": KN}},
        "integrator": {"name": "shi", "dynamics": dynamics}, "solver": "direct",
        "health": {"max_energy_growth": None},
    }


def column_forces(model):
    """Normal forces of contacts q = 1..COLUMN counted from the top (q = COLUMN: the floor)."""
    c = model.contacts
    out = np.zeros(COLUMN)
    for (i, j), f in zip(c.pairs.tolist(), c.normal_force):
        out[COLUMN - 1 if j == -1 else COLUMN - 2 - min(i, j)] = f
    return out


STATIC = WEIGHT * np.arange(1, COLUMN + 1)          # contact q carries q W (penetration q W / kn)


def steps_to_static(dt, dynamics, steps, tol=1e-6):
    """Steps after which max_q |F_q - q W| stays below tol W (None: not within ``steps``),
    and the model at the end."""
    m = Model.from_dict(column_scene(dt, steps, dynamics))
    err = []
    m.run(callback=lambda model: err.append(np.max(np.abs(column_forces(model) - STATIC)) / WEIGHT))
    above = np.flatnonzero(np.array(err) >= tol)
    if not above.size:
        return 1, m
    return (None if above[-1] == steps - 1 else int(above[-1]) + 2), m


def relaxation_steps(dt, tol=1e-6):
    """Steps the quasi-static relaxation needs: the slowest mode of the column (a chain of
    kn springs, fixed at the floor, free at the top: lambda_min = 2 kn (1 - cos(pi /
    (2k + 1)))) shrinks by rho = c / (c + lambda_min) per step, from an error of up to
    COLUMN W."""
    c = 2 * DISC_MASS / dt**2
    lam = 2 * KN * (1 - math.cos(math.pi / (2 * COLUMN + 1)))
    return math.ceil(math.log(tol / COLUMN) / math.log(c / (c + lam)))


def test_column_reaches_the_static_forces_in_fewer_steps_than_the_dynamic_run():
    # Static: contact q from the top carries q W. Steps until max |F_q - q W| < 1e-6 W for
    # good (measured; the direct solver):
    #   quasi-static (dynamics 0): dt = 0.01: 5 steps, dt = 0.1: 2 steps, as the
    #     relaxation rate predicts (relaxation_steps: rho = 0.037 and 3.9e-4 per step);
    #   dynamic (dynamics 1, Shi's numerical damping alone): dt = 0.01: 1280 steps (its
    #     stiff modes, w dt = 7 to 32, decay slowly: the scheme's spectral radius tends to
    #     1 as w dt grows); its fastest dt of 5e-4, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3, 0.01 is
    #     2e-3 with 82 steps (490, 131, 82, 169, 278, 406, 1280).
    # The dynamic run here uses its best dt, 2e-3 (the 1280 steps at 0.01 take ~2 s).
    for dt, expected in ((0.01, 5), (0.1, 2)):
        steps, m = steps_to_static(dt, 0.0, 40)
        assert steps == relaxation_steps(dt) == expected
        np.testing.assert_allclose(m.contacts.penetration[m.contacts.pairs[:, 1] == -1],
                                   COLUMN * WEIGHT / KN, rtol=1e-9)
    dynamic, _ = steps_to_static(2e-3, 1.0, 200)
    assert dynamic is not None and 60 <= dynamic <= 100       # measured 82
    assert dynamic > 10 * 5


def test_converged_static_forces_do_not_depend_on_dt():
    # What the relaxation converges to is the solution of K x = F (gravity), which has no
    # dt in it. 40 steps put the transient below 1e-50 at both dts (rho^40); what is left
    # is round-off: a contact force is kn times a penetration of ~1e-6 m obtained from
    # coordinates up to 5 m: kn eps 5 m = 1.1e-8 kN, 7e-10 W. Measured differences from
    # q W: 8.7e-13 W (dt = 0.01), 9.0e-15 W (dt = 0.1).
    _, a = steps_to_static(0.01, 0.0, 40)
    _, b = steps_to_static(0.1, 0.0, 40)
    tol = KN * EPS * 2 * R * COLUMN
    np.testing.assert_allclose(column_forces(a), column_forces(b), rtol=0, atol=tol)
    np.testing.assert_allclose(column_forces(a), STATIC, rtol=0, atol=tol)
    np.testing.assert_allclose(a.state.velocity, 0.0, atol=1e-12)


# ================================================================ touching lattice, first trial

def lattice_scene(rows, columns, dt, steps):
    """A touching square lattice of rigid discs on a floor between two walls, friction 0.5
    (the history shear spring): at t = 0 nothing is closed and the whole weight is unbalanced."""
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G], "materials": materials(),
        "discs": [{"square_lattice": {"origin": [R, R], "rows": rows, "columns": columns,
                                      "radius": R, "material": "rock"}}],
        "walls": [{"name": "floor", "points": [[-1.0, 0.0], [2 * R * columns + 1.0, 0.0]], "material": "steel"},
                  {"name": "left", "points": [[0.0, 0.0], [0.0, 2 * R * rows + 1.0]], "material": "steel"},
                  {"name": "right", "points": [[2 * R * columns, 2 * R * rows + 1.0], [2 * R * columns, 0.0]],
                   "material": "steel"}],
        "contact": {"normal": {"stiffness": KN},
                    "shear": {"law": "cundall_strack", "friction": 0.5, "stiffness": KS}},
        "integrator": {"name": "shi", "dynamics": 0.0}, "solver": "direct",
        "health": {"max_energy_growth": None},
    }


def test_a_touching_lattice_takes_its_weight_in_the_first_solve():
    # The first trial closes the contacts that touch (normal only, ``NormalContact.judge``):
    # the weight reaches the floor in the first solve, and the side contacts, which carry
    # nothing, open in the second round. Without it the weight moves one row per round
    # (rows + 1 rounds; docs/index.md, Known limits). Measured: 2 rounds, then 1 per step
    # (the side contacts are remembered as judged open, ``judged_open``).
    rows, columns = 12, 4
    m = Model.from_dict(lattice_scene(rows, columns, 1.0, 3))
    m.step()
    assert m.last_stats.contact_iterations == 2 < rows
    m.step()
    assert m.last_stats.contact_iterations == 1
    # the static answer: each column a chain, contact q from the top carrying q W; the side
    # contacts (and the walls' sides) open. dt = 1 s: c = 2 m / dt^2 = 3.1 against the
    # chain's slowest mode lambda = 2 kn (1 - cos(pi / 25)) = 3.2e5, so each step leaves
    # 1e-5 of the error: after 2 steps the forces are within 1e-9 of q W (measured 5e-10)
    c = m.contacts
    x = m.state.position
    floor = (c.pairs[:, 1] == -1) & (c.wall == 0)          # the floor is wall segment 0
    discs = c.pairs[:, 1] >= 0
    vertical = floor | discs & np.isclose(x[c.pairs[:, 0], 0], x[np.maximum(c.pairs[:, 1], 0), 0], atol=0.01)
    assert np.all((c.normal_force > 0) == vertical) and np.all(c.state[~vertical] == "open")
    # rows above a vertical contact: its upper disc's row counted from the top, plus itself
    lower = np.where(floor, -1, np.round((np.minimum(x[c.pairs[:, 0], 1], x[np.maximum(c.pairs[:, 1], 0), 1]) - R)
                                         / (2 * R)))
    above = rows - 1 - lower[vertical]
    np.testing.assert_allclose(c.normal_force[vertical], above * WEIGHT, rtol=2e-9)
