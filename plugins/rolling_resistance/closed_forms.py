r"""Closed-form checks of the ``rolling_resistance`` law (docs/formulation.md, its section).

The scene: a disc (radius r) resting on the top of a much larger ground disc (radius
R_b = 2e4 r) held by three stiff fixed springs (one at its centre, two off-centre
against its rotation) and carrying a point load at its centre that cancels its own weight (so the
springs do not sag). Its top is a flat to within the curvature 1/R_b; a slope of angle
theta is made by tilting gravity, g (sin theta, -cos theta) in the ground's frame.
Tangential law ``cundall_strack`` (mu = 1: the disc rolls without sliding and the
contact holds a static tangential load).

DDA kinematics (docs/formulation.md §4.7-4.8): the contact point is at the middle of the
overlap, at the lever arm a = r (1 + eps) - dn / 2 from the disc's centre; no slip is
ds = 0, i.e. v = -a omega exactly; the rotation unknown's inertia is I = m r^2 / 2
(eq. 17, natural radius). With N = m g cos theta the normal force, M_max = mu_r R* N:

* at rest (elastic rolling spring): F_t = -m g sin theta, M = a m g sin theta, possible
  while M <= M_max, i.e. below the critical slope tan theta_c = mu_r R* / a; the disc then
  moves by x_s = m g sin theta (a^2 / k_r + 1 / k_s + L l_j / k_rot) (rolling spring
  k_r = k_roll R*^2 in series with the stick spring k_s and the ground's rotation), its
  rotation -a m g sin theta / k_r; the disc at rest is viscous, so that the transient
  dies within the run (the static state does not depend on the viscosity);
* above it, rolling with the constant moment M_max:
  acc = g (sin theta - mu_r (R*/a) cos theta) / (1 + I / (m a^2));
* on a flat, from speed v0: stop distance s = v0^2 (1 + I / (m a^2)) / (2 g mu_r R* / a)
  (a resolved elastic start would add a theta_e / 2, theta_e = M_max / k_r; at these dt
  the first step rotates more than theta_e and is plastic throughout).

``study()`` runs these scenes at the three time steps of ``DTS`` (shi; the stop also with
trapezoidal), ``table()`` gives one row per quantity (value and error at the finest dt,
observed order over DTS); ``python closed_forms.py`` prints it as Markdown with its run
time (12 to 18 s on one core).
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

PLUGIN = str(Path(__file__).resolve().parent / "ddaframe_rolling_resistance.py")

G = 9.81
R, RHO, YOUNG, NU = 0.5, 2.0, 1.0e6, 0.3          # the rolling disc
R_B, RHO_B, YOUNG_B, NU_B = 2.0e4 * R, 1.0e-4, 1.0e10, 0.3  # the ground disc
KP, KS, MU = 1.0e6, 1.0e6, 1.0                     # normal, stick spring (cundall_strack)
K_ROLL, MU_R = 1.0e5, 0.1                          # the rolling law
K_SPRING = 1.0e11                                  # fixed springs of the ground
VISCOSITY = 400.0                                  # of the disc at rest (eta / rho = 200 /s)

MASS = RHO * math.pi * R * R
INERTIA = MASS * R * R / 2.0
R_STAR = R * R_B / (R + R_B)
K_R = K_ROLL * R_STAR**2


def statics(theta: float) -> dict:
    """Static overlap, strains and lever arm of the disc on the slope theta."""
    n = MASS * G * math.cos(theta)
    dn = n / KP
    eps = -n * (1 - NU) / (2 * math.pi * R * YOUNG)
    eps_b = -n * (1 - NU_B) / (2 * math.pi * R_B * YOUNG_B)
    arm = R * (1 + eps) - dn / 2
    return {"normal": n, "dn": dn, "eps": eps, "eps_b": eps_b, "arm": arm,
            "distance": R_B * (1 + eps_b) + R * (1 + eps) - dn}


def critical_slope() -> float:
    """theta_c: tan theta_c = mu_r R* / a (a at theta_c; a fixed point, a depends on N)."""
    theta = math.atan(MU_R * R_STAR / R)
    for _ in range(50):
        theta = math.atan(MU_R * R_STAR / statics(theta)["arm"])
    return theta


def acceleration(theta: float) -> float:
    """Rolling acceleration down the slope theta > theta_c (m/s^2)."""
    a = statics(theta)["arm"]
    return G * (math.sin(theta) - MU_R * R_STAR / a * math.cos(theta)) / (1 + INERTIA / (MASS * a * a))


def static_displacement(theta: float) -> float:
    """Displacement of the disc's centre relative to the ground's down the slope
    theta < theta_c at rest: the rolling spring k_r (arm a), the stick spring k_s and the
    ground's rotation under the torque of the tangential force at its arm l_j (the two
    off-centre springs, k_rot = 2 k (R_b/2)^2; 2e-6 of the total)."""
    st = statics(theta)
    a, l_j = st["arm"], R_B * (1 + st["eps_b"]) - st["dn"] / 2
    k_rot = 2 * K_SPRING * (R_B / 2) ** 2
    return MASS * G * math.sin(theta) * (a * a / K_R + 1.0 / KS + st["distance"] * l_j / k_rot)


def static_moment(theta: float) -> float:
    """Rolling moment holding the disc at rest on the slope (kN m)."""
    return statics(theta)["arm"] * MASS * G * math.sin(theta)


def stop_distance(v0: float, elastic_start: bool = True) -> float:
    """Distance rolled on the flat from speed v0 until the disc stops."""
    a = statics(0.0)["arm"]
    s = v0 * v0 * (1 + INERTIA / (MASS * a * a)) / (2 * G * MU_R * R_STAR / a)
    return s + (a * MU_R * R_STAR * MASS * G / K_R / 2 if elastic_start else 0.0)


def scene(theta: float, dt: float, steps: int, v0: float = 0.0, start_arc: float = 0.0,
          integrator: str = "shi", viscosity: float = 0.0) -> dict:
    """The disc at arc length ``start_arc`` from the ground's top, rolling at v0 (without
    slip), gravity tilted by theta; started in its static normal state."""
    st = statics(theta)
    alpha = start_arc / st["distance"]
    centre = [st["distance"] * math.sin(alpha), st["distance"] * math.cos(alpha) - R_B]
    tangent = [math.cos(alpha), -math.sin(alpha)]
    g = [G * math.sin(theta), -G * math.cos(theta)]
    ground_weight = RHO_B * math.pi * R_B**2
    mat = lambda rho, e, nu: {"density": rho, "young": e, "poisson": nu}   # noqa: E731
    return {
        "plugins": [PLUGIN],
        "time": {"dt": dt, "steps": steps},
        "gravity": g,
        "characteristic_length": R,
        "integrator": integrator,
        "solver": "direct",
        "materials": {"ball": {**mat(RHO, YOUNG, NU), "viscosity": viscosity},
                      "ground": mat(RHO_B, YOUNG_B, NU_B)},
        "discs": [
            {"center": centre, "radius": R, "material": "ball", "strain": st["eps"],
             "velocity": [v0 * tangent[0], v0 * tangent[1]], "angular_velocity": -v0 / st["arm"]},
            {"center": [0.0, -R_B], "radius": R_B, "material": "ground", "strain": st["eps_b"]},
        ],
        "contact": {
            "normal": {"stiffness": KP},
            "shear": {"law": "cundall_strack", "friction": MU, "stiffness": KS},
            "rolling": {"law": "rolling_resistance",
                        "parameters": {"stiffness": K_ROLL, "friction": MU_R}},
        },
        "fixed_springs": [{"disc": 1, "stiffness": K_SPRING},
                          {"disc": 1, "stiffness": K_SPRING, "point": [R_B / 2, -R_B]},
                          {"disc": 1, "stiffness": K_SPRING, "point": [-R_B / 2, -R_B]}],
        "point_loads": [{"disc": 1, "point": [0.0, -R_B],
                         "force": [-ground_weight * g[0], -ground_weight * g[1]]}],
    }


def run(scene_dict: dict) -> dict:
    """Run a scene; per step: time, arc length s rolled along the ground since the start
    (the centre's angle about the ground's centre times the centre distance), tangential
    velocity, the disc's rotation and the committed rolling moment on it."""
    from ddaframe import Model
    model = Model.from_dict(scene_dict)
    law = next(x for x in model.contact_laws if x.name == "rolling_resistance")
    dist = statics(0.0)["distance"]

    def angle(m):
        p = m.state.position[0] - m.state.position[1]
        return math.atan2(p[0], p[1])

    alpha0, rows = angle(model), []

    def record(m):
        alpha = angle(m)
        v = m.state.velocity[0]
        rep = law.report(m.context(m.contact_stage.current))
        moment, plastic = rep["rolling_moment"], rep["rolling_plastic"]
        rows.append((m.time, dist * (alpha - alpha0), v[0] * math.cos(alpha) - v[1] * math.sin(alpha),
                     m.state.rotation[0], float(moment[0]) if moment.size else 0.0,
                     bool(plastic[0]) if plastic.size else False))

    model.run(callback=record)
    t, s, v, phi, moment, plastic = map(np.array, zip(*rows))
    return {"t": t, "s": s, "v": v, "phi": phi, "moment": moment, "plastic": plastic,
            "model": model}


# ------------------------------------------------------------------ measured quantities

#: the three time steps of the convergence study
DTS = (2e-3, 1e-3, 5e-4)
BELOW = 0.8             # slope at rest: theta = 0.8 theta_c (the viscous disc's overshoot of
                        # the static moment, 16 %, stays below the cap)
ABOVE = (1.25, 2.0)     # rolling slopes: tan theta = 1.25 and 2 tan theta_c
V0 = 0.5                # launch speed on the flat (m/s)
REST_TIME, ROLL_TIME = 0.5, 0.4


def at_rest(dt: float, ratio: float = BELOW) -> dict:
    """Viscous disc (eta / rho = 200 /s: the transient dies within the run; the static
    state does not depend on it) from rest on the slope ratio * theta_c: its final
    displacement, largest displacement, final rolling moment and speed, and whether the
    rolling spring ever reached the cap (plastic)."""
    theta = ratio * critical_slope()
    out = run(scene(theta, dt, round(REST_TIME / dt), viscosity=VISCOSITY))
    return {"theta": theta, "final": float(out["s"][-1]), "peak": float(np.max(np.abs(out["s"]))),
            "moment": float(out["moment"][-1]), "speed": float(abs(out["v"][-1])),
            "plastic": bool(np.any(out["plastic"]))}


def rolling(dt: float, ratio: float) -> dict:
    """Disc on the slope tan theta = ratio tan theta_c, from rest: its acceleration, the
    slope of a least-squares line through v(t) over the last 3/4 of the run (the start-up
    transient excluded). The ground's curvature changes the slope along the way, by
    kappa = g (cos theta + mu_r (R*/a) sin theta) / ((1 + I/(m a^2)) L) per metre rolled;
    the disc starts at the arc s_start before the top for which that first-order change
    adds nothing to the fitted slope: with s = s_start + acc t^2 / 2, the fit of
    kappa (s_start t + acc t^3 / 6) has slope 0."""
    theta = math.atan(ratio * math.tan(critical_slope()))
    steps = round(ROLL_TIME / dt)
    t = dt * np.arange(1, steps + 1)
    keep = t > ROLL_TIME / 4
    s_start = -acceleration(theta) / 6 * float(np.polyfit(t[keep], t[keep] ** 3, 1)[0])
    out = run(scene(theta, dt, steps, start_arc=s_start))
    slope = float(np.polyfit(out["t"][keep], out["v"][keep], 1)[0])
    return {"theta": theta, "acceleration": slope, "distance": float(out["s"][-1]),
            "all_plastic_after": bool(np.all(out["plastic"][keep]))}


def stopping(dt: float, integrator: str = "shi") -> dict:
    """Disc launched at V0 (rolling without slip) on the flat, started half the stop
    distance before the ground's top, so that the ground's curvature adds no work to
    second order: the largest distance rolled, and the final distance and speed."""
    s_ref = stop_distance(V0)
    steps = round(1.3 * stop_time(V0) / dt)
    out = run(scene(0.0, dt, steps, v0=V0, start_arc=-s_ref / 2, integrator=integrator))
    k = int(np.argmax(out["s"]))
    return {"distance": float(out["s"][k]), "time": float(out["t"][k]),
            "final": float(out["s"][-1]), "speed": float(abs(out["v"][-1]))}


def stop_time(v0: float) -> float:
    """Time to roll to a stop on the flat from v0: v0 / (g mu_r (R*/a) / (1 + I/(m a^2)))."""
    a = statics(0.0)["arm"]
    return v0 * (1 + INERTIA / (MASS * a * a)) / (G * MU_R * R_STAR / a)


def study() -> dict:
    """Every measurement at every dt of ``DTS``: {dt: {"rest": ..., "roll": {ratio: ...},
    "stop": ..., "stop_trapezoidal": ...}} (integrator shi but for the last)."""
    return {dt: {"rest": at_rest(dt), "roll": {q: rolling(dt, q) for q in ABOVE},
                 "stop": stopping(dt), "stop_trapezoidal": stopping(dt, "trapezoidal")}
            for dt in DTS}


def quantities(results: dict) -> list[tuple[str, list[float], float]]:
    """(quantity, [measured value at each dt of DTS], reference) of a ``study()``."""
    theta_b = BELOW * critical_slope()
    per_dt = [results[dt] for dt in DTS]
    rows = [
        (f"displacement at rest, theta = {BELOW} theta_c (m): m g sin(theta) (a^2/k_r + 1/k_s + L l_j/k_rot)",
         [r["rest"]["final"] for r in per_dt], static_displacement(theta_b)),
        (f"rolling moment at rest, theta = {BELOW} theta_c (kN m): a m g sin(theta)",
         [abs(r["rest"]["moment"]) for r in per_dt], static_moment(theta_b)),
    ]
    for q in ABOVE:
        theta = math.atan(q * math.tan(critical_slope()))
        rows.append((f"acceleration, tan(theta) = {q} tan(theta_c) (m/s^2): "
                     "g (sin - mu_r R*/a cos) / (1 + I/(m a^2))",
                     [r["roll"][q]["acceleration"] for r in per_dt], acceleration(theta)))
    rows.append((f"stop distance from v0 = {V0} m/s on the flat (m): "
                 "v0^2 (1 + I/(m a^2)) / (2 g mu_r R*/a)",
                 [r["stop"]["distance"] for r in per_dt], stop_distance(V0, elastic_start=False)))
    rows.append(("stop distance, integrator trapezoidal (m): the same closed form",
                 [r["stop_trapezoidal"]["distance"] for r in per_dt],
                 stop_distance(V0, elastic_start=False)))
    return rows


def observed_order(errors: list[float]) -> float | None:
    """log2 of the ratio of the errors at the two finest dt; None when the error does not
    fall with dt (by less than 10 %: it is then not a time-step error)."""
    e1, e2 = abs(errors[-2]), abs(errors[-1])
    if e2 <= 0 or e1 <= 1.1 * e2:
        return None
    return math.log(e1 / e2) / math.log(DTS[-2] / DTS[-1])


def table(results: dict | None = None) -> list[dict]:
    """One row per quantity: the value at the finest dt, its reference and relative error,
    and the observed order over ``DTS``."""
    results = study() if results is None else results
    rows = []
    for quantity, values, ref in quantities(results):
        errors = [(v - ref) / ref for v in values]
        rows.append({"quantity": quantity, "value": values[-1], "reference": ref,
                     "error": errors[-1], "dt": DTS[-1], "order": observed_order(errors),
                     "errors": dict(zip(DTS, errors))})
    return rows


def markdown(rows: list[dict]) -> str:
    head = " | ".join(f"error dt={dt:g}" for dt in DTS)
    lines = [f"| quantity | value | reference | error | dt | order | {head} |",
             "|---|---|---|---|---|---|" + "---|" * len(DTS)]
    for r in rows:
        order = "- (no dt dependence)" if r["order"] is None else f"{r['order']:.2f}"
        errs = " | ".join(f"{r['errors'][dt]:.2e}" for dt in DTS)
        lines.append(f"| {r['quantity']} | {r['value']:.9g} | {r['reference']:.9g} | "
                     f"{r['error']:.2e} | {r['dt']:g} | {order} | {errs} |")
    return "\n".join(lines)


if __name__ == "__main__":
    start = time.perf_counter()
    rows = table()
    print(markdown(rows))
    theta_c = critical_slope()
    print(f"\ntheta_c = {math.degrees(theta_c):.6f} deg, tan(theta_c) = mu_r R*/a = "
          f"{math.tan(theta_c):.9f} (mu_r = {MU_R}, R* = {R_STAR:.9f} m, a = "
          f"{statics(theta_c)['arm']:.9f} m); run time {time.perf_counter() - start:.1f} s")
