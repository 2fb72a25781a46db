"""Closed-form cases. Each tolerance is derived in the test from the scheme's error
or from float64 round-off; none is tuned.

Needs plugins/cundall_strack installed (pip install -e ./plugins/cundall_strack, part of
the README's test command): the friction-law cases also run its cundall_strack law, found
through its entry point."""
import numpy as np
import pytest

from ddaframe import Model

EPS = np.finfo(float).eps


def material(density=2.0, young=1e4, poisson=0.3, viscosity=0.0):
    return {"density": density, "young": young, "poisson": poisson, "viscosity": viscosity}


def free_disc_scene(steps, dt=1e-3, integrator="shi", **disc):
    d = {"center": [0.0, 0.0], "radius": 0.5, "material": "m"}
    d.update(disc)
    return {"time": {"dt": dt, "steps": steps}, "materials": {"m": material()}, "discs": [d],
            "integrator": integrator}


def history(model, steps, fn):
    out = []
    for _ in range(steps):
        model.step()
        out.append(fn(model))
    return np.array(out)


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal"])
def test_free_flight_under_gravity_is_exact(integrator):
    # Newmark integrates a constant acceleration exactly (any beta, gamma): the only error
    # is round-off, about steps * eps relative.
    scene = free_disc_scene(1000, velocity=[1.0, 2.0], angular_velocity=3.0)
    scene["gravity"] = [0.0, -9.8]
    scene["integrator"] = integrator
    m = Model.from_dict(scene).run()
    t = m.time
    np.testing.assert_allclose(m.state.position[0], [t, 2 * t - 4.9 * t * t], rtol=2000 * EPS)
    np.testing.assert_allclose(m.state.velocity[0], [1.0, 2.0 - 9.8 * t], rtol=2000 * EPS)
    np.testing.assert_allclose(m.state.rotation[0], 3.0 * t, rtol=2000 * EPS)
    assert m.state.strain[0] == 0.0
    assert m.active_terms == ["inertia", "elastic", "body_force"]


def test_point_load_at_the_centre_accelerates_uniformly():
    f = np.array([3.0, -1.0])
    scene = free_disc_scene(500)
    scene["point_loads"] = [{"disc": 0, "force": f.tolist()}]
    m = Model.from_dict(scene).run()
    mass = 2.0 * np.pi * 0.25
    t = m.time
    # constant acceleration: exact up to round-off
    np.testing.assert_allclose(m.state.position[0], 0.5 * f / mass * t * t, rtol=1000 * EPS)
    # work of the load = kinetic energy gained
    e = m.energy()
    np.testing.assert_allclose(e["work"], e["kinetic"], rtol=1e-12)


def test_tangential_point_load_at_the_rim_spins_the_disc():
    # load (F, 0) at the top of the rim: torque -F r, I = m r^2 / 2. The point rotates with
    # the disc, so the lever changes by O(phi^2): with phi_end ~ 1e-3 the relative error
    # of phi(t) = tau t^2 / (2 I) is below 1e-6 (tolerance 1e-5).
    r, dens, force = 0.5, 2.0, 1e-3
    scene = free_disc_scene(100, dt=1e-2)
    scene["point_loads"] = [{"disc": 0, "point": [0.0, r], "force": [force, 0.0]}]
    m = Model.from_dict(scene).run()
    mass = dens * np.pi * r * r
    inertia = 0.5 * mass * r * r
    t = m.time
    phi_expected = -force * r / inertia * t * t / 2
    assert abs(phi_expected) > 1e-4
    np.testing.assert_allclose(m.state.rotation[0], phi_expected, rtol=1e-5)
    np.testing.assert_allclose(m.state.position[0, 0], force / mass * t * t / 2, rtol=1e-5)


def resting_scene(dt=0.01, steps=400):
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -9.8],
        "materials": {"m": material(), "base": material(density=2.0, young=1e5)},
        "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "base"},
                  {"center": [0.0, 1.0], "radius": 0.5, "material": "m"}],
        "contact": {"normal": {"stiffness": 1e4}},
        "fixed_springs": [{"disc": 0, "stiffness": 1e5}],
    }


def test_disc_resting_on_a_fixed_disc():
    # static answer: kp dn = W and 2 pi r^2 E/(1-nu) eps = -W r  =>  eps = -W (1-nu)/(2 pi r E).
    # The paper's scheme damps a mode with complex amplification eigenvalues by
    # |lambda|^2 = 1/(1 + (w dt)^2/2) per step: the contact mode (w dt = 0.8) by 0.87 and the
    # base spring mode (w dt = 2.5) by 0.49 in amplitude, so after 400 steps the transient
    # is < 1e-20 of the start and only round-off is left (relative 1e-9 is far above it).
    # (A much stiffer base spring, w dt >> 1, gives real eigenvalues near -1: the scheme's
    # spectral radius tends to 1 as w dt -> infinity, so such modes ring for long.)
    m = Model.from_dict(resting_scene()).run()
    w = 2.0 * np.pi * 0.25 * 9.8
    c = m.contacts
    assert list(c.state) == ["stick"]   # closed (frictionless contacts report stick)
    np.testing.assert_allclose(c.penetration, [w / 1e4], rtol=1e-9)
    np.testing.assert_allclose(c.normal_force, [w], rtol=1e-9)
    np.testing.assert_allclose(m.state.strain[1], -w * 0.7 / (2 * np.pi * 0.5 * 1e4), rtol=1e-9)
    # the base disc carries the same contact force on its rim
    np.testing.assert_allclose(m.state.strain[0], -w * 0.7 / (2 * np.pi * 0.5 * 1e5), rtol=1e-9)
    np.testing.assert_allclose(m.state.velocity, 0.0, atol=1e-12)


@pytest.mark.parametrize("shear", [None, "coulomb_friction", "shear_contact"])
@pytest.mark.parametrize("integrator", ["shi", "trapezoidal"])
def test_two_disc_collision_conserves_momentum(shear, integrator):
    # contact forces are equal and opposite (checked per term by the harness), so total
    # momentum changes only by the round-off of a direct solve: |dp| <= steps * 10 eps |p0|
    # (cg would add its residual, 1e-10 of the load, per step).
    scene = {
        "time": {"dt": 1e-4, "steps": 600}, "integrator": integrator, "solver": "direct",
        "materials": {"a": material(), "b": material(density=3.0, young=3e4)},
        "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "a", "velocity": [1.0, 0.3],
                   "angular_velocity": 2.0},
                  {"center": [1.0005, 0.4], "radius": 0.6, "material": "b", "velocity": [-0.5, 0.0]}],
        "contact": {"normal": {"stiffness": 1e4}},
        "health": {"max_initial_overlap": 0.05},   # the discs start 22.5 mm (4.5 %) into each other
    }
    if shear:
        scene["contact"]["shear"] = {"law": shear, "friction": 0.5, "stiffness": 1e4}
    m = Model.from_dict(scene)
    mass = m.state.mass
    p0 = mass @ m.state.velocity
    closed = history(m, 600, lambda mm: mm.last_stats.closed)
    assert closed.max() == 1 and closed[-1] == 0, "the discs must touch and separate"
    p = mass @ m.state.velocity
    np.testing.assert_allclose(p, p0, rtol=0, atol=600 * 10 * EPS * np.abs(p0).max())
    if shear:
        assert abs(m.state.angular_velocity[1]) > 1e-3, "friction must spin the second disc"


def breathing_frequency(young=1e4, poisson=0.3, density=2.0, r=0.5):
    return np.sqrt(4 * young / ((1 - poisson) * density * r * r))


def zero_crossings(t, x):
    s = np.signbit(x)
    k = np.flatnonzero(s[1:] != s[:-1])
    return t[k] - x[k] * (t[k + 1] - t[k]) / (x[k + 1] - x[k])


def test_breathing_period_trapezoidal():
    # trapezoidal rule: discrete frequency W with tan(W dt / 2) = w dt / 2 (exact for a
    # linear oscillator); its period differs from 2 pi / w by about (w dt)^2 / 12.
    w = breathing_frequency()
    period = 2 * np.pi / w
    dt = period / 200
    m = Model.from_dict(free_disc_scene(2000, dt=dt, integrator="trapezoidal", strain_rate=1e-3))
    eps = np.concatenate([[0.0], history(m, 2000, lambda mm: mm.state.strain[0])])
    t = dt * np.arange(eps.size)
    zc = zero_crossings(t[1:], eps[1:])
    measured = 2 * np.mean(np.diff(zc))
    discrete = np.pi * dt / np.arctan(w * dt / 2)
    # linear interpolation of crossings of a sampled sine: error O((w dt)^3 dt), < 1e-6 T
    assert abs(measured - discrete) / discrete < 1e-6
    assert abs(measured - period) / period < 1.2 * (w * dt) ** 2 / 12
    # no numerical dissipation: amplitude kept to the same order
    assert abs(np.abs(eps[-400:]).max() / np.abs(eps[:400]).max() - 1) < (w * dt) ** 2


def test_breathing_decay_of_the_paper_scheme():
    # Newmark(1/2, 1): det of the amplification matrix = 1/(1 + h), h = (w dt)^2 / 2, so the
    # amplitude decays by (1 + h)^(-1/2) per step. Peaks located by parabolic interpolation
    # (error O((w dt)^4)); tolerance 1e-4 relative.
    w = breathing_frequency()
    dt = 2 * np.pi / w / 100
    n = 1500
    m = Model.from_dict(free_disc_scene(n, dt=dt, strain_rate=1e-3))
    eps = history(m, n, lambda mm: mm.state.strain[0])
    k = np.flatnonzero((eps[1:-1] > eps[:-2]) & (eps[1:-1] >= eps[2:])) + 1
    a, b, c = eps[k - 1], eps[k], eps[k + 1]
    off = 0.5 * (a - c) / (a - 2 * b + c)
    peak = b - 0.25 * (a - c) * off
    tpk = k + off
    h = (w * dt) ** 2 / 2
    ratio = peak[-1] / peak[0]
    expected = (1 + h) ** (-(tpk[-1] - tpk[0]) / 2)
    assert expected < 0.9, "the test needs visible damping"
    assert abs(ratio / expected - 1) < 1e-4


def test_viscous_decay():
    # shi + viscosity: V1 = V0 (2M - eta dt)/(2M + eta dt) exactly; the continuous answer
    # exp(-eta t / M) differs by t (eta/M) x^2 / 12 relative, x = eta dt / M.
    eta, dens, dt, n = 4.0, 2.0, 1e-2, 100
    scene = free_disc_scene(n, dt=dt, velocity=[1.0, -2.0], angular_velocity=1.0)
    scene["materials"]["m"]["viscosity"] = eta
    m = Model.from_dict(scene)
    assert "viscosity" in m.active_terms
    v = history(m, n, lambda mm: mm.state.velocity[0].copy())
    q = (2 * dens - eta * dt) / (2 * dens + eta * dt)
    np.testing.assert_allclose(v[1:] / v[:-1], q, rtol=100 * EPS)
    np.testing.assert_allclose(m.state.angular_velocity[0], q**n, rtol=n * 10 * EPS)
    x = eta * dt / dens
    t = n * dt
    cont = np.exp(-eta * t / dens)
    assert abs(v[-1, 0] / cont - 1) < 1.1 * t * eta / dens * x * x / 12


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal", "conserving", "generalized_alpha",
                                        "central_difference"])
def test_viscous_decay_is_second_order_in_every_scheme(integrator):
    """v' = -(eta / rho) v of a free disc, v(1 s) against exp(-eta / rho): second order in
    every scheme (each is on a linear ODE). Measured at dt 1e-2, 5e-3, 2.5e-3: 6.7e-5,
    1.7e-5, 4.2e-6 (shi, trapezoidal, conserving), 2.7e-4 ... (generalized_alpha), 3.4e-4 ...
    (central_difference), orders 2.00. Before, the drag of the other schemes acted on the
    step's mean velocity (first order: 1.0e-2 at dt 1e-2), and ``conserving``'s start
    acceleration, rebuilt from the start forces, held none of it: half the drag (v(1 s)
    = e^-1 against e^-2: 2.72 times the closed form, at every dt)."""
    eta, dens = 4.0, 2.0
    errors = []
    for dt in (1e-2, 5e-3, 2.5e-3):
        n = round(1.0 / dt)
        scene = free_disc_scene(n, dt=dt, velocity=[1.0, -2.0], angular_velocity=1.0)
        scene["materials"]["m"]["viscosity"] = eta
        scene["integrator"] = integrator
        m = Model.from_dict(scene).run()
        errors.append(abs(m.state.velocity[0, 0] / np.exp(-eta / dens) - 1.0))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders >= 1.9) and errors[0] < 1e-3, (errors, orders)


def rolling_scene(law, dt, steps, v0=1.0, mu=0.5, ks=1e10):
    # a disc on a fixed support disc of radius 1000 (flat over the 0.1 m travelled: slope
    # < 1e-4), started at its static penetration so it does not bounce.
    r, dens, kp, big = 0.5, 2.0, 1e4, 1000.0
    w = dens * np.pi * r * r * 9.8
    return {
        "time": {"dt": dt, "steps": steps}, "gravity": [0.0, -9.8],
        "materials": {"ball": material(dens, 1e6), "ground": material(1e-6, 1e8)},
        "discs": [{"center": [0.0, -big], "radius": big, "material": "ground"},
                  {"center": [0.0, r - w / kp], "radius": r, "material": "ball", "velocity": [v0, 0.0]}],
        "contact": {"normal": {"stiffness": kp}, "shear": {"law": law, "friction": mu, "stiffness": ks}},
        "fixed_springs": [{"disc": 0, "stiffness": 1e9}, {"disc": 0, "stiffness": 1e9, "point": [big / 2, -big]}],
    }


@pytest.mark.parametrize("law", ["coulomb_friction", "cundall_strack"])
def test_sliding_disc_reaches_rolling_at_two_thirds(law):
    # Coulomb friction mu m g at lever l (contact point in the middle of the overlap,
    # l = r - W/(2 kp)), I = m r^2 / 2: rolling (v = w l) starts at
    # t = v0 / (mu g (1 + 2 (l/r)^2)) with v = v0 2 (l/r)^2 / (1 + 2 (l/r)^2)  (2/3 v0 at l = r).
    # The stick spring must be much stiffer than m / dt^2 (FORMULATION.md), here ks = 1e10.
    # Tolerances: the transition falls inside one step, so t within dt and v within
    # mu g dt / v0 relative.
    dt, v0, mu, g, r = 1e-4, 1.0, 0.5, 9.8, 0.5
    m = Model.from_dict(rolling_scene(law, dt, 1000))
    lever = r - 2.0 * np.pi * r * r * g / (2 * 1e4)
    q = 2 * (lever / r) ** 2
    rows = history(m, 1000, lambda mm: (mm.state.velocity[1, 0], mm.state.angular_velocity[1], mm.time))
    v, w, t = rows.T
    slip = v + w * lever
    # the stiff stick spring rings after the transition (w dt >> 1, see the resting test),
    # so rolling starts at the first sign change of the slip velocity and the final speed
    # is averaged over the last 200 steps
    k = int(np.argmax(slip <= 0.0))
    assert k > 0 and np.all(slip[:k] > 0)
    t_roll = t[k - 1] + slip[k - 1] / (slip[k - 1] - slip[k]) * dt
    assert abs(t_roll - v0 / (mu * g * (1 + q))) <= 1.5 * dt
    v_end = v[-200:].mean()
    assert abs(v_end / (v0 * q / (1 + q)) - 1) < mu * g * dt / v0
    assert abs(v_end / v0 - 2 / 3) < 2e-3     # 2/3 up to the lever correction (1.5e-3)
