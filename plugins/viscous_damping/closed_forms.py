"""Closed forms of the ``viscous_damping`` plugin against the engine: a head-on collision of
two equal discs (the scene of ddaframe/scenes/two_disc_collision.yaml) with the linear
``normal_contact`` and ``viscous_damping`` beside it.

* *rigid discs* (Young's modulus ``RIGID_YOUNG``): a linear spring-dashpot oscillator of
  mass m* = m / 2. The overlap returns to zero at t = pi / omega_d with the relative speed
  e v0 (exactly the restitution asked for), and the discs keep (1 + e^2) / 2 of the
  kinetic energy (equal masses);
* *elastic discs* (the example's E = 1e4 kN/m^2): the discs' uniform strain in series
  with spring and dashpot, a linear system in q = (u0, u1, eps0, eps1) solved with a
  matrix exponential until the overlap returns to zero (docs/plugin-guide.md, step 7).

``convergence()`` runs each case with both implicit integrators at the five time steps of
``DTS`` (4e-4 to 2.5e-5 s); ``table()`` gives, per quantity, the value and relative error
at the example's dt (1e-4 s) and the order of convergence observed over the five (a
least-squares slope; both integrators are first order: the dashpot's force jumps when
the contact opens, at the end of a step). ``python closed_forms.py`` prints the table as
Markdown with its run time (about 13 s), ``--all`` also the error at every dt.
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

PLUGIN_FILE = Path(__file__).resolve().parent / "ddaframe_viscous_damping.py"

#: the example's discs and contact (plugins/viscous_damping/example.yaml)
RADIUS, DENSITY, POISSON, KP, V0 = 0.5, 2.0, 0.3, 1.0e4, 1.0
ELASTIC_YOUNG = 1.0e4
END = 0.05              # s: the contact lasts at most 0.033 s in every case here
#: Young's modulus that makes the discs rigid for this test: the strain's compliance in
#: series with kp is (1 - nu) / (2 pi E) per disc (eq. 8 on the radial displacement
#: r eps), (1 - nu) / (pi E) = 2.2e-7 of 1 / kp for the two at 1e10; it moves the closed
#: form by at most 4e-7 relative (``elastic_collision`` at this E against
#: ``rigid_collision``), below a hundredth of every time-step error measured
RIGID_YOUNG = 1.0e10
DTS = (4.0e-4, 2.0e-4, 1.0e-4, 5.0e-5, 2.5e-5)
EXAMPLE_DT = 1.0e-4
INTEGRATORS = ("shi", "trapezoidal")
QUANTITIES = ("restitution", "contact_duration", "energy_balance")


def mass() -> float:
    return DENSITY * math.pi * RADIUS**2


def damping_ratio(e: float) -> float:
    """zeta of the restitution e of a linear spring-dashpot: e = exp(-zeta pi / sqrt(1 - zeta^2))."""
    return -math.log(e) / math.hypot(math.pi, math.log(e))


def rigid_collision(e: float) -> dict[str, float]:
    """Two equal rigid discs, m* = m / 2: e, pi / omega_d and the energy balance (e^2 - 1) / 2."""
    zeta = damping_ratio(e)
    omega0 = math.sqrt(KP / (mass() / 2))
    return {"restitution": e, "contact_duration": math.pi / (omega0 * math.sqrt(1 - zeta**2)),
            "energy_balance": (e * e - 1) / 2}


def elastic_collision(e: float, young: float = ELASTIC_YOUNG) -> dict[str, float]:
    """Two equal elastic discs: spring kp and dashpot c on dn = a . q, a = (1, -1, r, r)
    (eq. 24), the discs' strain stiffness 2 pi r^2 E / (1 - nu) (eq. 8), inertia M S (eq. 17)."""
    from scipy.linalg import expm
    from scipy.optimize import brentq
    r, m = RADIUS, mass()
    inertia = np.array([m, m, m * r**2 / 2, m * r**2 / 2])
    a = np.array([1.0, -1.0, r, r])
    c = 2 * damping_ratio(e) * math.sqrt(KP * m / 2)
    k = KP * np.outer(a, a) + np.diag([0, 0, 1, 1]) * 2 * math.pi * r**2 * young / (1 - POISSON)
    system = np.block([[np.zeros((4, 4)), np.eye(4)],
                       [-k / inertia[:, None], -c * np.outer(a, a) / inertia[:, None]]])
    y0 = np.array([0, 0, 0, 0, V0, 0, 0, 0.0])

    def overlap(t):
        return a @ (expm(system * t) @ y0)[:4]

    grid = np.linspace(0.0, END, 1001)[1:]
    first = int(np.argmax([overlap(t) <= 0 for t in grid]))     # first grid time apart
    t_end = brentq(overlap, grid[first - 1], grid[first], xtol=1e-15)
    y = expm(system * t_end) @ y0
    q, v = y[:4], y[4:]
    kept = 0.5 * v @ (inertia * v) + 0.5 * q @ k @ q
    return {"restitution": (v[1] - v[0]) / V0, "contact_duration": t_end,
            "energy_balance": kept / (0.5 * m * V0**2) - 1}


def hertz_restitution(e: float) -> float:
    """The restitution of two rigid discs under a Hertz-type normal law fn = k dn^(3/2) with
    this dashpot, c = 2 zeta sqrt(kn m*) at the tangent kn = 3/2 k dn^(1/2), i.e.
    c = sqrt(6) zeta sqrt(m* k) dn^(1/4) (Tsuji et al. 1992 with alpha = sqrt(6) zeta(e)):
    m* dn'' + c dn' + k dn^(3/2) = 0 from dn = 0, dn' = v0 to the first zero of dn. It does
    not depend on m*, k or v0 (scale them to 1)."""
    from scipy.integrate import solve_ivp
    alpha = math.sqrt(6.0) * damping_ratio(e)

    def motion(t, y):
        dn = max(y[0], 0.0)
        return [y[1], -dn**1.5 - alpha * dn**0.25 * y[1]]

    def apart(t, y):
        return y[0]
    apart.terminal, apart.direction = True, -1
    sol = solve_ivp(motion, (0.0, 100.0), [0.0, 1.0], events=apart, rtol=1e-11, atol=1e-13)
    return float(-sol.y_events[0][0][1])


def scene(e: float, young: float, dt: float, integrator: str = "shi") -> dict:
    """The collision as a scene dict (the example's, with e, E, dt and the integrator)."""
    probes = [{"name": q, "kind": q, "discs": [0, 1]} for q in QUANTITIES[:2]]
    return {
        "plugins": [str(PLUGIN_FILE)],
        "time": {"dt": dt, "steps": int(round(END / dt))},
        "integrator": integrator,
        "materials": {"disc": {"density": DENSITY, "young": young, "poisson": POISSON}},
        "discs": [{"center": [0.0, 0.0], "radius": RADIUS, "material": "disc", "velocity": [V0, 0.0]},
                  {"center": [2 * RADIUS, 0.0], "radius": RADIUS, "material": "disc"}],
        "contact": {"normal": {"stiffness": KP},
                    "damping": {"law": "viscous_damping", "parameters": {"restitution": e}}},
        "probes": probes + [{"name": "energy_balance", "kind": "energy_balance"}],
    }


def measure(data: dict) -> dict[str, float]:
    """The probes of one run of a scene dict (the plugin is loaded and unloaded again)."""
    from ddaframe import Model
    from ddaframe.probes import ProbeRecorder
    from ddaframe.terms import registry
    with registry.isolated():
        model = Model.from_dict(data)
        recorder = ProbeRecorder(model)
        model.run(callback=recorder)
        return recorder.values()


CASES = {   # name: (restitution e, Young's modulus, closed form)
    "rigid e=0.3": (0.3, RIGID_YOUNG, lambda: rigid_collision(0.3)),
    "rigid e=0.5": (0.5, RIGID_YOUNG, lambda: rigid_collision(0.5)),
    "rigid e=0.9": (0.9, RIGID_YOUNG, lambda: rigid_collision(0.9)),
    "elastic e=0.5": (0.5, ELASTIC_YOUNG, lambda: elastic_collision(0.5)),
}


def study(case: str, integrator: str, dts=DTS) -> dict[float, dict[str, float]]:
    """{dt: probes} of one case and integrator."""
    e, young, _ = CASES[case]
    return {dt: measure(scene(e, young, dt, integrator)) for dt in dts}


def observed_order(errors: dict[float, float]) -> float | None:
    """Least-squares slope of log |error| against log dt over the study (None when an
    error is 0). The error of one dt also depends on where in a step the contact opens,
    so the slope of two neighbouring dts scatters; the fit over all of them does less."""
    dts = np.array(sorted(errors))
    err = np.abs([errors[dt] for dt in dts])
    if not np.all(err > 0):
        return None
    return float(np.polyfit(np.log(dts), np.log(err), 1)[0])


def convergence() -> list[dict]:
    """Per case, integrator and quantity: the reference, the value and the relative error
    at every dt of ``DTS`` ({dt: ...}), and the observed order."""
    out = []
    for case, (_, _, closed) in CASES.items():
        reference = closed()
        for integrator in INTEGRATORS:
            runs = study(case, integrator)
            for q in QUANTITIES:
                errors = {dt: (v[q] - reference[q]) / abs(reference[q]) for dt, v in runs.items()}
                out.append({"case": case, "integrator": integrator, "quantity": q,
                            "reference": reference[q], "values": {dt: v[q] for dt, v in runs.items()},
                            "errors": errors, "order": observed_order(errors)})
    return out


def table(study_rows: list[dict] | None = None, dt: float = EXAMPLE_DT) -> list[dict]:
    """Rows: quantity, value (at ``dt``, the example's), reference, error (relative), dt,
    order (observed over ``DTS``)."""
    return [{"quantity": f"{r['quantity']} ({r['case']}, {r['integrator']})",
             "value": r["values"][dt], "reference": r["reference"], "error": r["errors"][dt],
             "dt": dt, "order": r["order"]}
            for r in (convergence() if study_rows is None else study_rows)]


def markdown(rows: list[dict]) -> str:
    from ddaframe.testing import markdown_table
    return markdown_table(rows)


if __name__ == "__main__":
    import sys
    start = time.perf_counter()
    rows = convergence()
    print(markdown(table(rows)))
    if "--all" in sys.argv:         # the relative error at every dt of the study
        print("\n| case | integrator | quantity | " + " | ".join(f"{dt:g}" for dt in DTS) + " |")
        print("|---|---|---|" + "---|" * len(DTS))
        for r in rows:
            print(f"| {r['case']} | {r['integrator']} | {r['quantity']} | "
                  + " | ".join(f"{r['errors'][dt]:.3e}" for dt in DTS) + " |")
    print(f"\n({time.perf_counter() - start:.1f} s)")
