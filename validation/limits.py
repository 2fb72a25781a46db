"""The measured known limits of docs/index.md ("Known limits of this version"): the paper's
slip blocks launching a sliding disc, and the first order of a lever arm that turns
within a step.

    python -m ddaframe_validation.limits          # both tables (Markdown), about 30 s

The sliding disc: a rigid disc (r = 0.5 m, density 2 t/m^3) on a floor wall under gravity,
started in its equilibrium overlap at 2 m/s, friction 0.3, stick spring 1e10, `shi`; it
is airborne at a step where its floor contact is open. The spinning disc: a free rigid
disc (no gravity) spinning at 2 rad/s, held by a fixed spring at a point off its centre
(or at its centre), `trapezoidal`; its state after 0.1 s against a run at dt/32.
"""
from __future__ import annotations

import argparse
import math

import numpy as np

G, R, RHO = 9.81, 0.5, 2.0
MASS = RHO * math.pi * R * R
WEIGHT = MASS * G


def sliding_scene(kn: float, dt: float, steps: int, law: str = "shear_contact") -> dict:
    return {"time": {"dt": dt, "steps": steps}, "gravity": [0.0, -G],
            "materials": {"rock": {"density": RHO, "young": 1e9, "poisson": 0.3, "rigid": True},
                          "steel": {"density": 7.8, "young": 2e8, "poisson": 0.3}},
            "discs": [{"center": [0.0, R - WEIGHT / kn], "radius": R, "material": "rock", "velocity": [2.0, 0.0]}],
            "walls": [{"points": [[-50.0, 0.0], [50.0, 0.0]], "material": "steel"}],
            "contact": {"normal": {"stiffness": kn}, "shear": {"law": law, "friction": 0.3, "stiffness": 1e10}},
            "health": {"max_energy_growth": None}}


def slide(kn: float, dt: float, steps: int, law: str = "shear_contact") -> dict:
    """Airborne steps, the speed at the end, and the mean deceleration over the run in
    units of (mu/2) g (the paper's law's friction coefficient) while the speed stays above 0."""
    from ddaframe import Model
    m = Model.from_dict(sliding_scene(kn, dt, steps, law))
    airborne = [0]

    def watch(model):
        airborne[0] += int(not np.any(model.contacts.penetration > 0))

    m.run(callback=watch)
    v = float(m.state.velocity[0, 0])
    decel = (2.0 - v) / (steps * dt)
    return {"kn": kn, "dt": dt, "steps": steps, "overlaps_per_step": 2.0 * dt * kn / WEIGHT,
            "airborne": airborne[0], "speed": v, "deceleration_over_half_mu_g": decel / (0.15 * G)}


def spinning_scene(dt: float, end: float, off_centre: bool) -> dict:
    point = [0.25, 0.0] if off_centre else [0.0, 0.0]
    return {"time": {"dt": dt, "end": end}, "integrator": "trapezoidal", "solver": "direct",
            "materials": {"rock": {"density": RHO, "young": 1e9, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": [0.0, 0.0], "radius": R, "material": "rock", "angular_velocity": 2.0,
                       "velocity": [0.3, 0.0]}],
            "fixed_springs": [{"disc": 0, "stiffness": 50.0, "point": point}]}


def spin_errors(off_centre: bool, dts=(4e-3, 2e-3, 1e-3, 5e-4), end: float = 0.1) -> list[float]:
    """Largest |state - reference| (centre and rotation) after ``end`` at each dt; the
    reference at the finest dt / 4."""
    from ddaframe import Model

    def state(dt):
        m = Model.from_dict(spinning_scene(dt, end, off_centre)).run()
        return np.r_[m.state.position[0], m.state.rotation[0]]

    ref = state(dts[-1] / 4)
    return [float(np.abs(state(dt) - ref).max()) for dt in dts]


def main(argv=None) -> int:
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args(argv)
    print("| kn [kN/m] | dt [s] | static overlaps slid per step | airborne steps | speed at the end [m/s] | "
          "mean deceleration / ((mu/2) g) |")
    print("|---|---|---|---|---|---|")
    for kn, dt in ((1e7, 1e-4), (1e6, 1e-4), (1e7, 1e-5), (1e4, 1e-4)):
        steps = round(0.05 / dt)
        r = slide(kn, dt, steps)
        print(f"| {kn:g} | {dt:g} | {r['overlaps_per_step']:.3g} | {r['airborne']} of {steps} | "
              f"{r['speed']:.3f} | {r['deceleration_over_half_mu_g']:.2f} |")
    print()
    dts = (4e-3, 2e-3, 1e-3, 5e-4)
    print("| fixed spring | " + " | ".join(f"error at dt {dt:g}" for dt in dts) + " | orders |")
    print("|---|" + "---|" * (len(dts) + 1))
    for off in (True, False):
        e = spin_errors(off, dts)
        orders = [math.log2(e[k] / e[k + 1]) for k in range(len(e) - 1)]
        print(f"| {'off centre' if off else 'at the centre'} | " + " | ".join(f"{x:.2g}" for x in e)
              + " | " + ", ".join(f"{o:.2f}" for o in orders) + " |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
