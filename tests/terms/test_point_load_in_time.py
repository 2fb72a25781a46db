"""Point loads varying in time (``point_loads[k].force`` with functions of time).

The cases are one disc held at its centre by a fixed spring of stiffness k, loaded at its
centre, with no gravity and no contact: the force and the spring act on the translation
only, so x(t) is that of the undamped spring-mass m x'' + k x = f(t), m = rho pi r^2, with
natural period T0 = 2 pi sqrt(m / k) (here 1 s). Every tolerance is the integrator's error,
measured by halving dt (``error_estimate``), plus what is derived in the test.
"""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.context import StepContext

RADIUS, DENSITY = 0.5, 1.0
MASS = DENSITY * np.pi * RADIUS ** 2
T0 = 1.0                                    # natural period, s
OMEGA = 2.0 * np.pi / T0
STIFFNESS = MASS * OMEGA ** 2               # kN/m
F = 2.0                                     # kN
STATIC = F / STIFFNESS                      # static deflection F / k, m


def spring_scene(force, dt: float, steps: int, integrator: str = "trapezoidal", **extra) -> dict:
    return {"time": {"dt": dt, "steps": steps}, "integrator": integrator, "solver": "direct",
            "materials": {"m": {"density": DENSITY, "young": 1.0e4, "poisson": 0.2}},
            "discs": [{"center": [0.0, 0.0], "radius": RADIUS, "material": "m"}],
            "fixed_springs": [{"disc": 0, "stiffness": STIFFNESS}],
            "point_loads": [{"disc": 0, "force": force}], **extra}


def run_x(force, dt: float, end: float, integrator: str = "trapezoidal", patch=None, **extra):
    """(times, x of the disc centre) at every step from t = 0 to ``end``."""
    model = Model.from_dict(spring_scene(force, dt, round(end / dt), integrator, **extra))
    if patch is not None:
        patch(model)
    t, x = [0.0], [0.0]
    model.run(callback=lambda m: (t.append(m.time), x.append(m.state.position[0, 0])))
    return np.array(t), np.array(x)


def error_estimate(x_dt: np.ndarray, x_half: np.ndarray) -> float:
    """Bound on the largest error of the run at dt, from the run at dt / 2 (its every other
    sample is at the same times). For a scheme of order p >= 1, err(dt) ~ C dt^p, so
    x_dt - x_half ~ err(dt) (1 - 2^-p) and err(dt) <= 2 |x_dt - x_half|."""
    return 2.0 * float(np.max(np.abs(x_dt - x_half[::2])))


# ================================================================================= ramp


@pytest.mark.parametrize("duration", [2.5 * T0, 2.0 * T0])
def test_ramped_load_reaches_the_static_deflection(duration):
    r"""A ramp f(t) = F t / T for t < T, F after, from rest.

    During the ramp x(t) = (F/k) (t/T - sin(w t) / (w T)) (the particular solution F t / (k T)
    plus the free vibration that starts it at rest), so at t = T
        x(T) - F/k = -(F/k) sin(w T) / (w T),   v(T) = (F/k) (1 - cos(w T)) / T.
    After the ramp x - F/k is a free vibration of amplitude
        sqrt((x(T) - F/k)^2 + (v(T) / w)^2) = (F/k) sqrt(2 - 2 cos(w T)) / (w T)
                                           = (F/k) |sin(pi T / T0)| / (pi T / T0),
    about F/k: its mean over whole periods is F/k. T = 2.5 T0 leaves a residual of
    0.127 F/k; T = 2 T0 (a whole number of periods) leaves none.

    Checked, with e the integrator's error (halving dt) at dt = T0/200: the mean of the samples
    over 3 periods after the ramp is F/k within e (the samples of 3 whole periods of a sine
    sum to 0 exactly); the largest |x - F/k| after the ramp is the residual amplitude within
    e plus the sampling of the peak (the samples miss the peak by at most dt/2, a relative
    (w dt)^2 / 8).
    """
    dt, after = T0 / 200, 3.0 * T0
    force = [{"ramp": {"end_time": duration, "end_value": F}}, 0.0]
    t, x = run_x(force, dt, duration + after)
    _, x_half = run_x(force, dt / 2, duration + after)
    e = error_estimate(x, x_half)
    assert e < 1e-3 * STATIC                       # the check below is not vacuous
    residual = STATIC * abs(np.sin(np.pi * duration / T0)) / (np.pi * duration / T0)
    window = (t >= duration - dt / 2) & (t < duration + after - dt / 2)
    assert np.count_nonzero(window) == 600
    assert abs(np.mean(x[window]) - STATIC) <= e
    deviation = np.max(np.abs(x[t >= duration - dt / 2] - STATIC))
    sampling = residual * (OMEGA * dt) ** 2 / 8
    assert residual - sampling - e <= deviation <= residual + e, (deviation, residual, e)


def test_a_table_through_the_ramps_points_is_the_ramp():
    """A table with the points of a ramp is the same function: identical results."""
    ramp = [{"ramp": {"start_time": 0.1, "end_time": 0.6, "start_value": 0.5, "end_value": F}}, 0.0]
    table = [{"table": {"times": [0.1, 0.6], "values": [0.5, F]}}, 0.0]
    _, x_ramp = run_x(ramp, T0 / 100, 1.0)
    _, x_table = run_x(table, T0 / 100, 1.0)
    assert np.array_equal(x_ramp, x_table)


# ================================================================================= sine


def sine_response(t: np.ndarray, ratio: float) -> np.ndarray:
    r"""x(t) of m x'' + k x = F sin(W t), x(0) = x'(0) = 0, W = ratio w (ratio != 1):
    the particular solution (F/k) sin(W t) / (1 - ratio^2) plus the free vibration
    -(F/k) ratio sin(w t) / (1 - ratio^2) that makes the initial velocity 0."""
    return STATIC / (1.0 - ratio ** 2) * (np.sin(ratio * OMEGA * t) - ratio * np.sin(OMEGA * t))


SINE_RATIO = 0.6
SINE = [{"sine": {"amplitude": F, "frequency": SINE_RATIO / T0}}, 0.0]


def sine_errors(dts, patch=None, **extra) -> list[float]:
    """Largest |x - closed form| over 3 T0, for each dt."""
    out = []
    for dt in dts:
        t, x = run_x(SINE, dt, 3.0 * T0, patch=patch, **extra)
        out.append(float(np.max(np.abs(x - sine_response(t, SINE_RATIO)))))
    return out


def test_sine_load_follows_the_closed_form_forced_response():
    """Trapezoidal rule, load at the end of each step: the error against the closed form is
    within the halving estimate, and falls 4 times per halving of dt (second order; the
    ratio is within 10 % of 4 from dt = T0/200 on, as measured)."""
    dt = T0 / 200
    t, x = run_x(SINE, dt, 3.0 * T0)
    _, x_half = run_x(SINE, dt / 2, 3.0 * T0)
    error = np.max(np.abs(x - sine_response(t, SINE_RATIO)))
    e = error_estimate(x, x_half)
    assert error <= e < 1e-3 * STATIC / (1.0 - SINE_RATIO)     # 0.1 % of the bound on |x|
    errors = sine_errors([dt, dt / 2, dt / 4])
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    np.testing.assert_allclose(ratios, 4.0, rtol=0.1)


def test_a_load_taken_at_the_start_of_the_step_would_be_first_order():
    """Why the end of the step (docs/formulation.md §4.2): the same run with the force of
    each step taken at its start, f(t), lags the load by dt and loses an order (the error
    halves per halving of dt, within 10 %), and is 30 times less accurate at T0/200."""
    def start_of_step(model):
        term = model.term("point_load")
        term.force = lambda ctx: term.force_at(ctx.time)
    dts = [T0 / 200, T0 / 400, T0 / 800]
    lagged = sine_errors(dts, patch=start_of_step, health={"max_energy_growth": None})
    ratios = np.array(lagged[:-1]) / np.array(lagged[1:])
    np.testing.assert_allclose(ratios, 2.0, rtol=0.1)
    assert lagged[0] > 30 * sine_errors(dts[:1])[0]


# ================================================================= evaluation, constants


def test_the_force_of_a_step_is_its_end_of_step_value():
    model = Model.from_dict(spring_scene([{"sine": {"amplitude": F, "frequency": 0.7}},
                                          {"ramp": {"end_time": 2.0, "end_value": -F}}], 0.01, 1))
    term = model.term("point_load")
    ctx = StepContext(model.state, dt=0.1, time=0.3)
    expected = [F * np.sin(2 * np.pi * 0.7 * 0.4), -F * 0.4 / 2.0]
    np.testing.assert_allclose(term.force(ctx), [expected], rtol=1e-15)
    np.testing.assert_allclose(term.blocks(ctx)[1], [[*expected, 0.0, 0.0]], rtol=1e-15)   # at the centre


def contact_scene(force_a, force_b) -> dict:
    """Two discs in contact (friction, gravity, a fixed spring), loads on both: every step
    term and a contact law take part."""
    return {"time": {"dt": 1e-3, "steps": 60}, "gravity": [0.0, -9.8],
            "materials": {"m": {"density": 2.0, "young": 1.0e4, "poisson": 0.3, "viscosity": 0.1}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"},
                      {"center": [0.0, 0.999], "radius": 0.5, "material": "m", "velocity": [0.1, 0.0]}],
            "contact": {"normal": {"stiffness": 1.0e4}, "shear": {"friction": 0.3}},
            "fixed_springs": [{"disc": 0, "stiffness": 1.0e5}],
            "point_loads": [{"disc": 1, "point": [0.2, 1.3], "force": force_a},
                            {"disc": 0, "force": force_b}]}


def history(data: dict) -> np.ndarray:
    """Positions, rotations, strains, rates and the work of the loads after every step."""
    rows = []
    model = Model.from_dict(data)
    model.run(callback=lambda m: rows.append(np.concatenate([
        m.state.position.ravel(), m.state.rotation, m.state.strain, m.state.rate.ravel(),
        [m.work_of_loads]])))
    return np.array(rows)


@pytest.mark.parametrize("written", [
    ([{"constant": 1}, {"constant": 2}], [-0.5, {"constant": 0.25}]),
    ([1.0, {"constant": 2.0}], [{"constant": -0.5}, 0.25]),
    # a function that varies in form only: through the per-step path, the same numbers
    ([{"table": {"times": [0, 1], "values": [1, 1]}}, 2], [-0.5, {"ramp": {"end_time": 1.0,
                                                                          "start_value": 0.25,
                                                                          "end_value": 0.25}}]),
])
def test_constant_forces_written_as_functions_give_bitwise_identical_histories(written):
    plain = history(contact_scene([1, 2], [-0.5, 0.25]))
    assert np.array_equal(history(contact_scene(*written)), plain)


def test_constant_loads_cost_nothing_per_step():
    model = Model.from_dict(spring_scene([{"constant": 1.0}, 2], 0.01, 1))
    term = model.term("point_load")
    assert term.functions == () and model.scene.point_loads.varying.size == 0
    assert term.force_at(5.0) is term.params["force"]
    np.testing.assert_array_equal(term.params["force"], [[1.0, 2.0]])


# ================================================================= the start acceleration


def free_ramp_scene(integrator: str, time: dict) -> dict:
    """A free disc (no spring, no gravity) pushed from rest by f(t) = RATE t along x."""
    return {"time": time, "integrator": integrator, "solver": "direct",
            "materials": {"m": {"density": DENSITY, "young": 1.0e4, "poisson": 0.2}},
            "discs": [{"center": [0.0, 0.0], "radius": RADIUS, "material": "m"}],
            "point_loads": [{"disc": 0, "force": [{"ramp": {"end_time": 1.0, "end_value": RATE}}, 0.0]}]}


RATE = 2.0e3            # kN/s


@pytest.mark.parametrize("integrator", ["trapezoidal", "generalized_alpha", "central_difference"])
def test_the_start_acceleration_is_of_the_load_at_the_start(integrator):
    """a0 is the force of the initial state, f(0) = 0 (``Term.start_force``), not the first
    step's end-of-step load f(dt), which it was. With a0 = 0 the first step's velocity is
    v1 = gamma dt a1 with (1 - alpha_m) a1 = f(dt) / m (the inertia at the weighted
    acceleration; alpha_m = 0 but for the Bossak member): for the trapezoidal rule and
    central differences dt f(dt) / (2 m) = RATE dt^2 / (2 m), exact for a force linear in
    time. With f(dt) in a0 they gave twice that (the Bossak member 1.33 times its own). Tolerance:
    round-off of a few operations, 1e-12. (Central differences do not move the disc in
    this step, D = dt^2 a0 / 2 = 0: their work of a load is the scheme's own, the mean load
    times dt (V0 + V1) / 2, else the energy monitor read a growth of 1 here and stopped.)"""
    dt = 1e-3
    model = Model.from_dict(free_ramp_scene(integrator, {"dt": dt, "steps": 1}))
    np.testing.assert_array_equal(model.state.accel, 0.0)
    model.step()
    integ = model.integrator
    expected = integ.gamma * dt * RATE * dt / ((1.0 - integ.alpha_m) * MASS)
    assert model.state.rate[0, 0] == pytest.approx(expected, rel=1e-12)


def test_an_error_controlled_run_of_a_ramp_from_rest_keeps_its_steps():
    """With a0 of f(dt) the first step of an error-controlled run was rejected, and so was
    every retry: a shorter retry kept the longer step's a0, so its error grew as the step
    shrank, down to dt_min, and the run stopped on energy growth at t = 1e-9 s (tolerance
    1e-5). Now the first step is accepted after at most a few rejections, as for any
    smooth start (here 1, measured: 199 steps in all), and the run ends."""
    model = Model.from_dict(free_ramp_scene("generalized_alpha",
                                            {"dt": 1e-3, "end": 0.05, "tolerance": 1e-5}))
    model.step()
    assert model.stepper.rejected <= 5
    model.run()
    assert model.finished
    # the disc's path x = RATE t^3 / (6 m): measured 4.5e-4 off (4.8e-5 radii, 5 times the
    # tolerance: the estimate is of the local error); the bound is about twice that
    exact = RATE * model.time ** 3 / (6 * MASS)
    assert model.state.position[0, 0] == pytest.approx(exact, rel=1e-3)


@pytest.mark.parametrize("integrator", ["central_difference", "trapezoidal", "conserving", "shi"])
def test_the_work_of_a_load_is_the_kinetic_energy_it_gives_a_free_disc(integrator):
    """A free disc pushed at its centre from rest by a ramp, then a table and a sine: the work of the load
    is the disc's kinetic energy at every step to round-off, so the energy balance is 0.
    Per step: the trapezoidal rule (and ``conserving``) changes V by dt (f(t) + f(t + dt)) /
    (2 m) over D = dt (V0 + V1) / 2, so the work is the mean load . D (it was f(t + dt) . D,
    off at first order in dt since a0 holds f(t): -1.3e-2 of the work here under
    ``conserving``); central differences the same with dt (V0 + V1) / 2 in place of D (their
    D = dt V0 + dt^2 a0 / 2 is 0 in the first step from rest); ``shi`` (gamma = 1) changes V
    by dt f(t + dt) / m over D = dt (V0 + V1) / 2, so f(t + dt) . D, as before."""
    data = free_ramp_scene(integrator, {"dt": 1e-3, "steps": 200})
    data["point_loads"][0]["force"] = [{"table": {"times": [0.0, 0.05, 0.2], "values": [0.0, RATE * 0.05, -5.0]}},
                                       {"sine": {"amplitude": 30.0, "frequency": 7.0}}]
    model, worst = Model.from_dict(data), 0.0

    def check(m):
        nonlocal worst
        e = m.energy()
        worst = max(worst, abs(e["kinetic"] - e["work"]) / e["kinetic"])

    model.run(callback=check)
    assert worst < 1e-12


def _total_change(data: dict) -> tuple[float, float]:
    """(change of energy()["total"] over the run, the kinetic energy at its end)."""
    model = Model.from_dict(data)
    e0 = model.energy()["total"]
    model.run()
    e = model.energy()
    return e["total"] - e0, e["kinetic"]


@pytest.mark.parametrize("integrator", ["central_difference", "trapezoidal", "conserving"])
def test_loads_on_prescribed_unknowns_balance_their_reactions(integrator):
    """A load on a prescribed unknown does the work of the imposed D, f(t + dt) . D, which its
    reaction (``Constraint.work``, from the step's right-hand side) cancels; the mean load
    applies to the free unknowns only. Three cases where nothing can change the energy:
    a disc held still under gravity with an upward load below its weight (beside a free
    falling disc); a disc moved at a prescribed 1 m/s and pushed by a ramp; a free rigid
    disc pushed off centre (its strain is prescribed). Booking the mean load on all of them
    stopped the first two on energy growth (0.92 at step 1 under central differences, 0.505
    at step 4 under trapezoidal; ``conserving`` also had its prescribed a0 of the loads, now
    0 as after every step) and drifted the third by 0.2 of its energy. Tolerance: round-off
    of the sums, 1e-9 of the kinetic energy."""
    material = {"density": 1.0, "young": 1.0e4, "poisson": 0.2}
    held = {"time": {"dt": 1e-3, "steps": 200}, "integrator": integrator, "solver": "direct",
            "gravity": [0.0, -9.81], "materials": {"m": material},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"},
                      {"center": [10.0, 0.0], "radius": 0.05, "material": "m"}],
            "prescribed_motion": [{"disc": 0, "velocity": [0.0, 0.0]}],
            "point_loads": [{"disc": 0, "force": [0.0, 5.0]}]}
    moved = {"time": {"dt": 1e-2, "steps": 100}, "integrator": integrator, "solver": "direct",
             "materials": {"m": material},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [1.0, 0.0]}],
             "prescribed_motion": [{"disc": 0, "velocity": [1.0, 0.0]}],
             "point_loads": [{"disc": 0, "force": [{"ramp": {"end_time": 10.0, "end_value": 2.0e4}}, 0.0]}]}
    rigid = {"time": {"dt": 1e-3, "steps": 200}, "integrator": integrator, "solver": "direct",
             "materials": {"m": dict(material, rigid=True)},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"}],
             "point_loads": [{"disc": 0, "point": [0.4, 0.0], "force": [50.0, 0.0]}]}
    for data in (held, moved, rigid):
        change, kinetic = _total_change(data)
        assert abs(change) <= 1e-9 * kinetic, (change, kinetic)


@pytest.mark.parametrize("rho_infinity", [0.0, 0.5])
def test_the_work_of_a_load_under_generalized_alpha_is_of_higher_order(rho_infinity):
    """The Bossak member changes a free disc's velocity by its algorithmic acceleration, so
    no load quadrature is exact; its work is the step's mean load . D, the trapezoidal
    quadrature of the work, whose error is O(dt^3) a step, so the energy balance of a free
    disc under a sine is at least second order (derived); measured 3.0 (2.4e-5, 3.1e-6,
    3.9e-7 at dt 1e-2, 5e-3, 2.5e-3 for rho 0), where f(t + dt) . D was first order
    (3.1e-3, 1.6e-3, 7.9e-4)."""
    errors = []
    for dt in (1e-2, 5e-3, 2.5e-3):
        data = free_ramp_scene({"name": "generalized_alpha", "rho_infinity": rho_infinity},
                               {"dt": dt, "end": 1.0})
        data["point_loads"][0]["force"] = [{"sine": {"amplitude": 1.0, "frequency": 1.0}}, 0.0]
        model = Model.from_dict(data).run()
        errors.append(abs(model.energy()["total"]))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders >= 1.9), (errors, orders)
