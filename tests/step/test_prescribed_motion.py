"""Moving boundaries against closed forms: a bonded block on a shaken base (sticking and
slipping), a piston of prescribed discs compressing a chain against a wall, a disc rolling
on an accelerating floor.

Units t, m, s, kN. Every disc here is rigid (``materials.<name>.rigid``), so the only
compliance is that of the contact springs (and of the bonds, far stiffer). The block is a
2 x 3 cluster of touching discs bonded by the parallel_bond plugin, loaded by file path.
parallel_bond bonds the discs touching at t = 0 (not to the walls: ``bond_walls`` is 0), so
the block rests on the base by the contact laws alone.

Needs plugins/cundall_strack installed (its shear law is the history spring these closed
forms assume; see tests/step/test_analytic.py).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq

from conftest import REPO
from ddaframe import Model

EPS = np.finfo(float).eps
BOND_PLUGIN = str(REPO / "plugins" / "parallel_bond" / "ddaframe_parallel_bond.py")

G = 9.81
R, RHO = 0.5, 2.0
DISC_MASS = RHO * math.pi * R * R
KN = KS = 1.0e7                         # contact springs, kN/m
BOND = 1.0e10                           # bond stiffnesses per area, kN/m^3 (A kn_b = 1e10 kN/m)
ROWS, COLS = 2, 3


def materials():
    return {"rock": {"density": RHO, "young": 1e9, "poisson": 0.3, "rigid": True},
            "steel": {"density": 1.0, "young": 1e9, "poisson": 0.3}}


# ================================================================ block on a shaken base

def shaken_block_scene(amplitude, frequency, mu, dt, steps):
    """The 2 x 3 block on a horizontal base wall x_b(t) = A sin(2 pi f t). The floor
    contacts start at their static penetration (each carries the weight of a column of
    ROWS discs) and the block at the base's initial velocity A w, so a rigid block that
    sticks follows x_b(t) from t = 0."""
    delta = ROWS * DISC_MASS * G / KN
    v0 = amplitude * 2 * math.pi * frequency
    discs = [{"center": [2 * R * j, R - delta + 2 * R * i], "radius": R, "material": "rock",
              "velocity": [v0, 0.0]} for i in range(ROWS) for j in range(COLS)]
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G], "plugins": [BOND_PLUGIN],
        "materials": materials(), "discs": discs,
        "walls": [{"name": "base", "points": [[-5.0, 0.0], [10.0, 0.0]], "material": "steel",
                   "motion": {"displacement": [
                       {"sine": {"amplitude": amplitude, "frequency": frequency}}, 0.0]}}],
        "contact": {
            "normal": {"stiffness": KN},
            # disc-disc friction 1 (the bonds hold anyway); disc-base friction mu
            "shear": {"law": "cundall_strack", "friction": 1.0, "stiffness": KS},
            "cohesion": {"law": "parallel_bond", "parameters": {
                "normal_stiffness": BOND, "shear_stiffness": BOND,
                "tensile_strength": 1e12, "shear_strength": 1e12}},
            "pairs": [{"materials": ["rock", "steel"], "shear": {"friction": mu}}],
        },
        "integrator": {"name": "shi"}, "solver": "direct",
        "health": {"max_energy_growth": None},
    }


def block_on_springs():
    """The block as a rigid body on its 3 base contacts: (M, C, w_low).

    Coordinates: u, the horizontal translation of the point of the base line under the
    centroid, and theta, the rotation; the centroid is at height h = 2R - delta ~ 1 m,
    so it moves by u + h theta. The shear springs (3 ks) resist u, the normal springs
    (kn at x = -2R, 0, 2R from the centroid) resist theta: K_theta = kn sum d^2. A
    horizontal load F at the centroid deflects it by C F, C = 1/(3 ks) + h^2/K_theta.
    w_low: the lower natural frequency of the two modes (mass matrix of u, theta)."""
    mass = ROWS * COLS * DISC_MASS
    h = 2 * R
    xs = 2 * R * (np.arange(COLS) - (COLS - 1) / 2)
    ys = 2 * R * (np.arange(ROWS) - (ROWS - 1) / 2)
    inertia_c = mass * R * R / 2 + DISC_MASS * sum(x * x + y * y for x in xs for y in ys)
    k_theta = KN * float(np.sum(xs**2))
    compliance = 1 / (COLS * KS) + h * h / k_theta
    mass_matrix = np.array([[mass, mass * h], [mass * h, inertia_c + mass * h * h]])
    w2 = scipy.linalg.eigh(np.diag([COLS * KS, k_theta]), mass_matrix, eigvals_only=True)
    return mass, compliance, math.sqrt(w2[0])


def block_history(scene):
    """Times, mean x displacement and mean x velocity of the block (equal disc masses:
    the centroid's), and per step whether every base contact sticks / slips."""
    m = Model.from_dict(scene)
    x0 = m.state.position[:, 0].copy()
    out = {"t": [], "x": [], "v": [], "stick": [], "slip": []}

    def record(model):
        c = model.contacts
        base = c.state[c.pairs[:, 1] == -1]
        out["t"].append(model.time)
        out["x"].append(float(np.mean(model.state.position[:, 0] - x0)))
        out["v"].append(float(np.mean(model.state.velocity[:, 0])))
        out["stick"].append(bool(np.all(base == "stick")))
        out["slip"].append(bool(np.all(base == "slip")))

    m.run(callback=record)
    return {k: np.array(v) for k, v in out.items()}


def test_block_on_a_shaken_base_sticks_and_follows_the_base():
    # A (2 pi f)^2 = 0.395 m/s^2 < mu g = 4.9 m/s^2: a rigid block sticks and x = x_b(t).
    # The block on its contact springs lags by the quasi-static deflection under its
    # inertia load -M a_b: x - x_b = -C M a_b(t) = C M A w^2 sin(w t), C from
    # block_on_springs() (C M A w^2 = 3.10e-7 m, 3.1e-5 of A). What is left:
    # * the transient started at t = 0, where the lag grows at the rate C M A w^3 that the
    #   block's initial velocity does not have: amplitude C M A w^3 / w_low = 2.08e-9 m;
    # * the integrator's error: measured max residual 2.40e-9 m at dt = 1e-3 and 2.10e-9 m
    #   at dt = 5e-4 (the late-time part, 9.7e-10 and 4.9e-10 m at t = 0.5 s, halves with
    #   dt); max |x - x_b| = 3.1025e-7 m at dt = 1e-3 and 5e-4 alike;
    # * the bonds' compliance: A kn_b = 1e10 kN/m against kn = 1e7: 1e-3 of the lag, and
    #   measured so (kb = 1e8 gave a residual of 1.7e-8 m, 1e10 and 1e12 the same 2.4e-9 m).
    # Bound: twice the transient amplitude, 4.2e-9 m (1.4e-2 of the lag, 4.2e-7 of A).
    a, f, mu, dt = 0.01, 1.0, 0.5, 1e-3
    w = 2 * math.pi * f
    assert a * w * w < mu * G
    h = block_history(shaken_block_scene(a, f, mu, dt, 1000))
    mass, compliance, w_low = block_on_springs()
    x_base = a * np.sin(w * h["t"])
    lag = compliance * mass * a * w * w * np.sin(w * h["t"])
    transient = compliance * mass * a * w**3 / w_low
    assert np.max(np.abs(h["x"] - x_base - lag)) <= 2 * transient
    assert np.max(np.abs(h["x"] - x_base)) <= compliance * mass * a * w * w + 2 * transient
    assert h["stick"].all()


def rigid_block_velocity(amplitude, frequency, mu, t_end, scan=1e-3):
    """Exact velocity v(t) of a rigid block on the base x_b = A sin(w t) with Coulomb
    friction mu, starting with the base's velocity, and its phases [(t0, t1, kind)].

    Stick: v = v_b while |a_b| <= mu g. Slip: dv/dt = mu g s, s = sign(v_b - v) (the sign
    of a_b where the stick ended), until v_b - v changes sign; then it sticks if |a_b| <=
    mu g there, else slips the other way. The switching times are roots of smooth
    functions, bracketed on a grid of ``scan`` s (shorter than any phase) and found by
    brentq to 1e-15 s, so v is exact to round-off."""
    w, limit = 2 * math.pi * frequency, mu * G

    def vb(t):
        return amplitude * w * np.cos(w * t)

    def ab(t):
        return -amplitude * w * w * np.sin(w * t)

    def root(fn, t0, s0):
        """The first time after t0 where fn, of sign s0 just after t0, changes sign (None:
        not before t_end)."""
        u = t0
        while u < t_end:
            if np.sign(fn(u + scan)) != s0:
                return brentq(fn, u, u + scan, xtol=1e-15, rtol=4 * EPS)
            u += scan
        return None

    phases, t = [], 0.0
    kind, v0, sign = "stick", vb(0.0), 0.0
    while t < t_end:
        if kind == "stick":
            t1 = root(lambda u: abs(ab(u)) - limit, t, -1.0)
            end = t_end if t1 is None else t1
            phases.append((t, end, "stick", None))
            if t1 is None:
                break
            kind, v0, sign = "slip", vb(t1), float(np.sign(ab(t1)))
        else:
            start, v_start, s = t, v0, sign
            t1 = root(lambda u, v1=v_start, s=s, t0=start: vb(u) - (v1 + s * limit * (u - t0)), t, s)
            end = t_end if t1 is None else t1
            phases.append((t, end, "slip", (v_start, s)))
            if t1 is None:
                break
            v0 = vb(t1)
            if abs(ab(t1)) <= limit:
                kind = "stick"
            else:
                sign = float(np.sign(ab(t1)))
        t = end

    def velocity(times):
        out = np.empty_like(times)
        for t0, t1, k, data in phases:
            sel = (times >= t0) & (times <= t1)
            out[sel] = vb(times[sel]) if k == "stick" else data[0] + data[1] * limit * (times[sel] - t0)
        return out

    return velocity, [(t0, t1, k) for t0, t1, k, _ in phases]


def test_block_on_a_shaken_base_slips_as_the_rigid_block_friction_law():
    # A (2 pi f)^2 = 1.58 m/s^2 > mu g = 0.981 m/s^2: the block sticks until |a_b| = mu g
    # (t = 0.107 s), slips, sticks again at 0.551 s, ... (rigid_block_velocity: phases
    # stick 0-0.107, slip -0.551, stick -0.607, slip -1.051, stick -1.107, slip -1.2 s).
    # Bound on |v - v_ref|, from the two effects of a stick/slip switch:
    # * timing: the discrete switch falls within a step of the exact one, and the block's
    #   acceleration differs by at most 2 mu g between the two sides of a switch (from
    #   +mu g to -mu g, or from mu g s to a_b with |a_b| <= mu g): 2 mu g dt;
    # * contact elasticity: the base force steps by up to 2 mu M g at a switch, which sets
    #   the block ringing on its springs with a velocity amplitude up to 2 mu g / w_low
    #   (w_low = 936 rad/s, block_on_springs()).
    # Bound 2 mu g (dt + 1/w_low) = 4.06e-3 m/s (1.6e-2 of A w). Measured max |v - v_ref|
    # 1.30e-3 (dt = 2e-3), 7.98e-4 (dt = 1e-3, at the re-stick at 1.051 s), 8.59e-4
    # (dt = 5e-4) m/s: the elastic ringing, not the step, dominates; the mean over the run
    # is 1.6e-5 m/s. Slip begins at the less loaded contact first (the friction's moment
    # shifts normal force across the base: up to 17 steps of partial slip before 0.107 s),
    # so the contact states are checked well inside each phase only.
    a, f, mu, dt, t_end = 0.04, 1.0, 0.1, 1e-3, 1.2
    w = 2 * math.pi * f
    assert a * w * w > mu * G
    h = block_history(shaken_block_scene(a, f, mu, dt, round(t_end / dt)))
    velocity, phases = rigid_block_velocity(a, f, mu, t_end)
    assert [k for *_, k in phases] == ["stick", "slip"] * 3
    _, _, w_low = block_on_springs()
    bound = 2 * mu * G * (dt + 1 / w_low)
    assert np.max(np.abs(h["v"] - velocity(h["t"]))) <= bound
    for t0, t1, kind in phases:
        inside = (h["t"] > t0 + 0.25 * (t1 - t0)) & (h["t"] < t1 - 0.25 * (t1 - t0))
        assert inside.any() and h[kind][inside].all(), (t0, t1, kind)


# ================================================================ piston and chain

PISTON_V = 0.01        # m/s
CHAIN = 4              # discs between the piston and the wall


def piston_scene(dt, steps, dynamics, kn=1e6):
    """Two piston discs (group piston) at x = 0, 1 pushed at PISTON_V, CHAIN free discs
    at x = 2 .. 2 + CHAIN - 1, a fixed wall at x = CHAIN + 1.5; all touching, no gravity,
    normal contact only."""
    discs = [{"center": [2 * R * i, 0.0], "radius": R, "material": "rock", "group": "piston"}
             for i in range(2)]
    discs += [{"center": [2 * R * (2 + i), 0.0], "radius": R, "material": "rock"} for i in range(CHAIN)]
    x_wall = 2 * R * (1 + CHAIN) + R
    return {
        "time": {"dt": dt, "steps": steps}, "materials": materials(), "discs": discs,
        "walls": [{"name": "end", "points": [[x_wall, -2.0], [x_wall, 2.0]], "material": "steel"}],
        "prescribed_motion": [{"group": "piston", "velocity": [PISTON_V, 0.0]}],
        "contact": {"normal": {"stiffness": kn}},
        "integrator": {"name": "shi", "dynamics": dynamics}, "solver": "direct",
        "health": {"max_energy_growth": None},
    }


@pytest.mark.parametrize("dynamics", [0.0, 1.0])
def test_piston_discs_follow_their_motion(dynamics):
    # The piston's translation per step is the exact integral of its velocity, imposed on
    # its unknowns: x(t) = x0 + v t up to the round-off of summing 200 increments
    # (200 eps |x|, |x| <= 1 m), its velocity v exactly (the velocity function's value),
    # its rotation held at 0.
    steps = 200
    m = Model.from_dict(piston_scene(0.01, steps, dynamics))
    x0 = m.state.position.copy()
    m.run()
    np.testing.assert_allclose(m.state.position[:2, 0], x0[:2, 0] + PISTON_V * m.time, rtol=0, atol=steps * EPS)
    np.testing.assert_array_equal(m.state.position[:2, 1], x0[:2, 1])
    np.testing.assert_array_equal(m.state.velocity[:2], [[PISTON_V, 0.0]] * 2)
    np.testing.assert_array_equal(m.state.rotation[:2], 0.0)
    assert np.all(m.state.position[2:, 0] > x0[2:, 0])      # the chain is pushed along


def chain_forces(model):
    """Normal forces of the contacts piston-chain, chain-chain, ..., chain-wall (q = 1..k+1)."""
    c = model.contacts
    by_pair = {tuple(p): f for p, f in zip(c.pairs.tolist(), c.normal_force)}
    n = 2 + CHAIN
    return np.array([by_pair[(i, i + 1)] for i in range(1, n - 1)] + [by_pair[(n - 1, -1)]])


def test_piston_compresses_the_chain_to_the_series_spring_force():
    # Quasi-static (dynamics 0): every step starts at rest, so Shi's inertia term is a
    # spring c = 2 m / dt^2 tying each chain disc to where the step starts, and the step
    # is the static solve of the chain with those springs added. When the transient is
    # gone (it shrinks by c / (c + lambda_min) = 0.040 per step, lambda_min =
    # 2 kn (1 - cos(pi / (k + 1))) of the chain between two fixed ends: 1e-280 after
    # 200 steps) every disc moves the same increment each step, d_q = v dt (k + 1 - q) /
    # (k + 1) (all k + 1 contacts close by the same v dt / (k + 1)), and disc q carries
    # F_q - F_{q+1} = c d_q. With sum_q F_q / kn = v t (the contacts' compressions add up
    # to the piston's travel):
    #   F_wall = (kn v t - c sum_p p d_p) / (k + 1),  F_q = F_wall + c sum_{p >= q} d_p,
    # which tends to the series-spring force kn v t / (k + 1) as dt grows (c d -> 0):
    # here 4000 kN; F_wall <= it <= F_1 = F_wall + c sum d (6.3 kN, 1.6e-3 of it). Tolerance: the forces are kn
    # times penetrations of 4e-3 m obtained from positions of up to 5 m over 200 steps,
    # 200 eps 5 / 4e-3 = 5.5e-11 relative (measured 1.1e-13).
    dt, steps, kn, k = 0.01, 200, 1e6, CHAIN
    m = Model.from_dict(piston_scene(dt, steps, 0.0, kn=kn)).run()
    t = m.time
    c = 2 * DISC_MASS / dt**2
    d = PISTON_V * dt * (k + 1 - np.arange(1, k + 1)) / (k + 1)
    f_wall = (kn * PISTON_V * t - c * np.sum(np.arange(1, k + 1) * d)) / (k + 1)
    expected = f_wall + c * np.array([d[q:].sum() for q in range(k + 1)])
    np.testing.assert_allclose(chain_forces(m), expected, rtol=steps * EPS * 5 / 4e-3)
    series = kn * PISTON_V * t / (k + 1)
    assert np.all(np.abs(chain_forces(m) - series) <= c * d.sum())   # within the total drag
    assert m.contacts.normal_force[0] == 0.0                       # piston discs move together


# ================================================================ accelerating floor

def test_disc_on_an_accelerating_floor_rolls_at_a_third_of_its_acceleration():
    # A floor moving with velocity a t (a ramp to 10 a at 10 s) under a rigid disc that
    # rolls without slipping (friction needed m a_c = 0.52 kN < mu W = 7.7 kN): with the
    # contact at arm l below the centre, v_c + w l = v_floor and m a_c l = I dw/dt give
    #   a_c = a I / (I + m l^2),  I = m r^2 / 2,
    # a / 3 for l = r. ddaframe's arm is the middle of the overlap, l = r - delta / 2
    # (delta = W / kn = 1.5e-6 m, contact/walls.py), so a_c = (a / 3) (1 + 2.05e-6):
    # the a / 3 of a contact at the rim is off by that much, not more. The shear spring
    # starts unloaded and rings (the contact's mode, w dt = 4.4) for a few steps: the
    # acceleration's relative error is 9.7e-7 at step 20 and at round-off from step 50 on
    # (the direct solve; cg's 1e-10 tolerance would leave 4e-7). After it the step
    # reproduces a constant acceleration exactly (Newmark does, test_analytic.py):
    # relative error of (v_{n+1} - v_n) / dt from step 200 on measured 2.8e-12 (its mean
    # 2.8e-13), the round-off of velocity differences eps |v| / (a_c dt) = 1.3e-13
    # amplified by the solve; tolerance 1e-10.
    a, r, kn, mu, dt = 1.0, R, 1e7, 0.5, 1e-3
    weight = DISC_MASS * G
    delta = weight / kn
    scene = {
        "time": {"dt": dt, "steps": 600}, "gravity": [0.0, -G], "materials": materials(),
        "discs": [{"center": [0.0, r - delta], "radius": r, "material": "rock"}],
        "walls": [{"name": "floor", "points": [[-20.0, 0.0], [20.0, 0.0]], "material": "steel",
                   "motion": {"velocity": [{"ramp": {"start_time": 0.0, "end_time": 10.0,
                                                     "start_value": 0.0, "end_value": 10.0 * a}}, 0.0]}}],
        "contact": {"normal": {"stiffness": kn},
                    "shear": {"law": "cundall_strack", "friction": mu, "stiffness": 1e7}},
        "integrator": {"name": "shi"}, "solver": "direct", "health": {"max_energy_growth": None},
    }
    m = Model.from_dict(scene)
    v, w = [], []
    m.run(callback=lambda model: (v.append(model.state.velocity[0, 0]),
                                  w.append(model.state.angular_velocity[0])))
    v, w = np.array(v), np.array(w)
    l = r - delta / 2
    a_c = a * (r * r / 2) / (r * r / 2 + l * l)
    np.testing.assert_allclose(np.diff(v[200:]) / dt, a_c, rtol=1e-10)
    assert a_c / (a / 3) - 1 == pytest.approx(4 / 3 * delta / (2 * r), rel=1e-5)
    # rolling: the contact point moves with the floor, v_c + w l = a t (the spring keeps
    # a constant stretch m a_c / ks = 5.2e-8 m, which adds nothing to velocities);
    # measured 2.4e-15 relative, round-off of velocities summed over 600 steps (600 eps =
    # 1.3e-13); tolerance 1e-12
    t = dt * np.arange(1, 601)
    np.testing.assert_allclose((v + w * l)[200:], a * t[200:], rtol=1e-12)
    assert list(m.contacts.state) == ["stick"]


@pytest.mark.parametrize("where", ["wall", "disc"])
@pytest.mark.parametrize("function, value", [(0.1, "0.1"),
                                             ({"sine": {"amplitude": 0.1, "frequency": 2.0, "phase": math.pi / 2}}, "0.1"),
                                             ({"table": {"times": [0.0, 0.1], "values": [0.2, 0.3]}}, "0.2")])
def test_a_displacement_that_is_not_zero_at_the_start_is_refused(where, function, value):
    """A displacement is from the initial position; one that is f(0) != 0 at t = 0 was taken
    as f(t) - f(0) (a constant never moved the body, a cosine shook it about x0 - A). It is
    refused, naming the component and its value at t = 0."""
    from ddaframe.errors import SceneError
    motion = {"displacement": [function, 0.0]}
    data = {"time": {"dt": 1e-2, "steps": 2},
            "materials": {"a": {"density": 2.0, "young": 1e5, "poisson": 0.3}},
            "discs": [{"center": [1.0, 1.0], "radius": 0.5, "material": "a"}]}
    if where == "wall":
        data["walls"] = [{"points": [[-5.0, 0.0], [5.0, 0.0]], "material": "a", "motion": motion}]
        data["contact"] = {"normal": {"stiffness": 1e5}}
        field = "walls[0].motion.displacement[0]"
    else:
        data["prescribed_motion"] = [{"disc": 0, **motion}]
        field = "prescribed_motion[0].displacement[0]"
    with pytest.raises(SceneError) as err:
        Model.from_dict(data)
    text = str(err.value)
    assert field in text and "at t = 0 it is 0" in text and f"got {value}" in text and "\n" not in text, text


def _struck(integrator: str, dt: float) -> tuple[float, float]:
    """(x, strain of the striker) at 0.06 s: an elastic disc moved at a prescribed 1.5 m/s
    strikes one at rest across a gap of 0.02 m (kn 1e4)."""
    data = {"time": {"dt": dt, "end": 0.06}, "integrator": integrator,
            "materials": {"elastic": {"density": 2.0, "young": 1.0e4, "poisson": 0.3}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "elastic"},
                      {"center": [1.02, 0.0], "radius": 0.5, "material": "elastic"}],
            "prescribed_motion": [{"disc": 0, "velocity": [1.5, 0.0]}],
            "contact": {"normal": {"stiffness": 1.0e4}}}
    model = Model.from_dict(data)
    model.run()
    return float(model.state.position[1, 0]), float(model.state.strain[0])


def test_the_free_strain_of_a_moved_disc_keeps_its_acceleration_in_every_scheme():
    """A prescribed motion holds a disc's translation and rotation; its strain is free. The
    step after it zeroed all four accelerations, the strain's too, so the schemes that
    carry a0 converged to other limits than shi's, apart by 6e-5 m at every dt (trapezoidal
    1.094273, generalized_alpha 1.094333 at dt 1e-5 and 2e-6; the striker's strain of the
    wrong sign under generalized_alpha). At dt 1e-5 they now agree to 2e-8 m (measured;
    1.8e-6 at 1e-4: second order), bounded here by 1e-7 m, and shi, first order, is within
    its step's error of them."""
    fine = {name: _struck(name, 1e-5) for name in ("trapezoidal", "generalized_alpha", "central_difference")}
    xs = [x for x, _ in fine.values()]
    assert max(xs) - min(xs) <= 1e-7, fine
    assert all(strain < 0.0 for _, strain in fine.values()), fine      # the striker is compressed
    shi, _ = _struck("shi", 1e-5)
    assert abs(shi - xs[0]) <= 1e-5, (shi, xs[0])       # (first order: 6.6e-7 at dt 2e-6, measured)


def _heavy_strike(solver: str) -> float:
    """The struck disc's velocity at 0.06 s when the striker of the scene above is free
    and 1e4 times heavier (trapezoidal, dt 1e-5)."""
    data = {"time": {"dt": 1e-5, "end": 0.06}, "integrator": "trapezoidal", "solver": solver,
            "materials": {"elastic": {"density": 2.0, "young": 1.0e4, "poisson": 0.3},
                          "heavy": {"density": 2.0e4, "young": 1.0e4, "poisson": 0.3}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "heavy", "velocity": [1.5, 0.0]},
                      {"center": [1.02, 0.0], "radius": 0.5, "material": "elastic"}],
            "contact": {"normal": {"stiffness": 1.0e4}}}
    model = Model.from_dict(data)
    model.run()
    return float(model.state.velocity[1, 0])


def test_auto_solves_a_scene_of_a_large_mass_ratio_as_the_direct_solver_does():
    """cg stops at a relative residual of 1e-10 of the whole system, which the heavy disc
    dominates: the light disc's velocity was 1.3e-3 off (3.00052 against 2.99664; 1.4e-2 at
    a ratio of 1e5) with no warning. ``auto``'s forward-error bound now counts the mass
    ratio in K's condition (solvers.AUTO_FORWARD_ERROR), so it solves this one directly;
    the bound asks for 1e-6 of the direct solve's answer."""
    direct = _heavy_strike("direct")
    assert _heavy_strike("auto") == pytest.approx(direct, rel=1e-6)
