"""Disc-wall contacts against closed forms: the scenes of tests/contact/test_walls.py and
the table of docs/walls.md.

    python -m ddaframe_validation.walls            # the table (Markdown), about 20 s

Every case is a rigid disc (r = 0.5 m, density 2 t/m^3) under gravity started at rest in
its equilibrium overlap (so no bounce precedes what is measured), linear normal springs
kn, shi at dt = 1e-4 unless said. Shi's update is exact for a constant acceleration, so
what is left is the contact springs' start-up transient.
"""
from __future__ import annotations

import argparse
import math
import sys
from time import perf_counter

import numpy as np

G, R, RHO = 9.81, 0.5, 2.0
WEIGHT = RHO * math.pi * R * R * G


def scene(discs, walls, friction=0.5, kn=1e7, ks=1e7, law="cundall_strack", dt=1e-4, steps=100, **extra) -> dict:
    """A scene of rigid ``discs`` (rock) and ``walls`` (steel) under gravity."""
    out = {"time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G],
           "materials": {"rock": {"density": RHO, "young": 1e9, "poisson": 0.3, "rigid": True},
                         "steel": {"density": 7.8, "young": 2e8, "poisson": 0.3}},
           "discs": discs, "walls": walls,
           "contact": {"normal": {"stiffness": kn}, "shear": {"law": law, "friction": friction, "stiffness": ks}},
           "health": {"max_energy_growth": None}}
    out.update(extra)
    return out


def disc(center, velocity=(0.0, 0.0), radius=R) -> dict:
    return {"center": list(map(float, center)), "radius": radius, "material": "rock",
            "velocity": list(map(float, velocity))}


def incline(theta_deg, friction, law, steps=2000, dt=1e-4, kn=1e7):
    """(fitted acceleration along the slope over the second half of the run, the final
    contact state, the static overlap) of a rigid disc on a slope of ``theta_deg``."""
    from ddaframe import Model
    th = math.radians(theta_deg)
    t = np.array([math.cos(th), -math.sin(th)])
    n = np.array([math.sin(th), math.cos(th)])
    delta = WEIGHT * math.cos(th) / kn
    m = Model.from_dict(scene([disc((R - delta) * n)], [{"points": [(-5 * t).tolist(), (50 * t).tolist()],
                                                           "material": "steel"}],
                              friction=friction, kn=kn, law=law, dt=dt, steps=steps))
    v = np.empty(steps)
    for k in range(steps):
        m.step()
        v[k] = m.state.velocity[0] @ t
    time = dt * np.arange(1, steps + 1)
    return np.polyfit(time[steps // 2:], v[steps // 2:], 1)[0], m.contacts.state[0], delta


def lever_corrected(theta_deg, friction, delta):
    """(rolling acceleration, sliding acceleration, rolls) on a slope with the DDA arm
    l = r - delta / 2 from the centre to the contact point (the middle of the overlap):
    rolling a = g sin / (1 + I / (m l^2)), I = m r^2 / 2, while the friction it needs,
    m (g sin - a), is at most mu m g cos, i.e. tan <= mu (1 + 2 l^2 / r^2) (about 3 mu);
    beyond it the disc slides at a = g (sin - mu cos)."""
    th = math.radians(theta_deg)
    arm = R - 0.5 * delta
    rolling = G * math.sin(th) / (1.0 + R * R / (2.0 * arm * arm))
    sliding = G * (math.sin(th) - friction * math.cos(th))
    return rolling, sliding, math.tan(th) <= friction * (1.0 + 2.0 * arm * arm / (R * R))


def resting(walls, center, steps=200, kn=1e7):
    """The model of a disc at ``center`` on ``walls`` after ``steps`` steps."""
    from ddaframe import Model
    return Model.from_dict(scene([disc(center)], walls, kn=kn, steps=steps)).run()


def roof():
    return [{"points": [[-2, -1], [0, 0], [2, -1]], "material": "steel"}]


def valley(alpha):
    side = [math.sin(alpha), math.cos(alpha)]
    return [{"points": [[-2 * side[0], 2 * side[1]], [0, 0], [2 * side[0], 2 * side[1]]], "material": "steel"}]


def wall_end_bounce(integrator: str, dt: float = 1e-4, kn: float = 1e6):
    """(closed-form restitution, measured rebound speed) of a rigid disc hitting the end of
    a horizontal segment at its height at 1 m/s, no gravity, no friction: 1 for trapezoidal;
    for shi (Newmark gamma = 1) the oscillator's damping ratio zeta = (gamma - 1/2) omega dt / 2
    gives e = exp(-pi zeta / sqrt(1 - zeta^2))."""
    from ddaframe import Model
    wall = [{"points": [[0, 0], [-3, 0]], "material": "steel"}]
    m = Model.from_dict(scene([disc((R + 0.01, 0.0), velocity=(-1.0, 0.0))], wall, kn=kn, friction=0.0,
                              law="coulomb_friction", dt=dt, steps=600, gravity=[0.0, 0.0],
                              integrator=integrator)).run()
    omega = math.sqrt(kn / (RHO * math.pi * R * R))
    zeta = 0.5 * omega * dt / 2.0
    e = 1.0 if integrator == "trapezoidal" else math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta))
    return e, float(m.state.velocity[0, 0])


def moving_floor(steps=300) -> dict:
    """A disc on a floor that accelerates at 10 m/s^2 for 0.1 s, then moves at 1 m/s."""
    wall = {"points": [[-20, 0], [20, 0]], "material": "steel",
            "motion": {"velocity": [{"ramp": {"end_time": 0.1, "end_value": 1.0}}, 0.0]}}
    return scene([disc((0.0, R - WEIGHT / 1e6))], [wall], kn=1e6, ks=1e6, dt=1e-3, steps=steps)


def floor():
    return [{"points": [[-2, 0], [2, 0]], "material": "steel"}]


def rows() -> list[tuple]:
    """(case, quantity, closed form, ddaframe) of every closed-form check."""
    from ddaframe import Model
    kn = 1e7
    delta = WEIGHT / kn
    out = []
    m = resting(floor(), (0.0, R - delta))
    out.append(("disc at rest on a floor", "overlap [m]", delta, R - m.state.position[0, 1]))
    m = resting(roof(), (0.0, R - delta))
    out.append(("disc on a roof apex (a convex vertex: one contact)", "overlap [m]", delta,
                R - m.state.position[0, 1]))
    alpha = math.radians(60.0)
    fn = WEIGHT / (2.0 * math.sin(alpha))
    m = resting(valley(alpha), (0.0, (R - fn / kn) / math.sin(alpha)))
    closed = m.contacts.state != "open"
    out.append(("disc in a 120 degree valley (two contacts)", "normal force each [kN]", fn,
                float(np.mean(m.contacts.normal_force[closed]))))
    for integrator in ("shi", "trapezoidal"):
        e, got = wall_end_bounce(integrator)
        out.append((f"disc hitting a wall end head-on at 1 m/s ({integrator})", "rebound speed [m/s]", e, got))
    m = Model.from_dict(moving_floor())
    m.run()
    arm = R - 0.5 * WEIGHT / 1e6           # rolling without slip: a_c = a I / (I + m l^2)
    out.append(("disc on a floor accelerating at 10 m/s^2 for 0.1 s to 1 m/s (rolls)", "disc speed [m/s]",
                0.5 * R * R / (0.5 * R * R + arm * arm), float(m.state.velocity[0, 0])))
    # shear_contact, the paper's law, misses the sliding closed forms: its slip energy
    # f0 dn ds repels the surfaces by (mu / 2) kp |ds| (docs/formulation.md §4.9)
    for law in ("cundall_strack", "coulomb_friction", "shear_contact"):
        for theta, mu in ((20, 0.5), (55, 0.5), (60, 0.5), (70, 0.3)):
            a, state, d = incline(theta, mu, law)
            rolling, sliding, rolls = lever_corrected(theta, mu, d)
            what = "rolls" if rolls else "slides"
            out.append((f"{law}: slope {theta} deg, mu {mu} ({what}, {state})", "acceleration [m/s^2]",
                        rolling if rolls else sliding, a))
    return out


def markdown(table) -> str:
    lines = ["| case | quantity | closed form | ddaframe | relative error |", "|---|---|---|---|---|"]
    for case, quantity, exact, got in table:
        lines.append(f"| {case} | {quantity} | {exact:.9g} | {got:.9g} | {abs(got - exact) / abs(exact):.1e} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m ddaframe_validation.walls", description=__doc__.split("\n\n")[0])
    p.parse_args(argv)
    t0 = perf_counter()
    print(markdown(rows()))
    print(f"\n({perf_counter() - t0:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
