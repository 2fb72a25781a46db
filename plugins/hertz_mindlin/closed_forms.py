"""Closed-form checks of the hertz law: a head-on impact of two rigid discs.

For a power-law contact F = k delta^n between bodies of reduced mass m* meeting at v0,
energy conservation gives the largest overlap delta_max = ((n + 1) m* v0^2 / (2 k))^(1/(n+1))
and the contact duration

    t_c = 2 (delta_max / v0) B(1/(n+1), 1/2) / (n + 1)        (B the Beta function),

and the restitution is 1. Run from the repository root:

    python plugins/hertz_mindlin/closed_forms.py

(about 10 s): the duration's error at a dt ladder with both implicit integrators, the
observed orders, and |e - 1| against the trapezoidal rule's bound (7/6) kt_max dt^2 / m*
(ddaframe.testing.check_conservation).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.special import beta

PLUGIN = str(Path(__file__).resolve().with_name("ddaframe_hertz_mindlin.py"))
K = 2.0e4                       # kN/m^1.5
RADIUS, DENSITY, SPEED = 0.5, 2.0, 1.0
DTS = (8e-4, 4e-4, 2e-4, 1e-4, 5e-5)


def closed_form():
    """(t_c, delta_max, m*) of the impact."""
    m_star = DENSITY * np.pi * RADIUS**2 / 2.0
    n = 1.5
    delta_max = ((n + 1) * m_star * SPEED**2 / (2.0 * K)) ** (1.0 / (n + 1))
    return 2.0 * delta_max / SPEED * beta(1.0 / (n + 1), 0.5) / (n + 1), delta_max, m_star


def run(dt: float, integrator: str) -> dict:
    from ddaframe import Model
    from ddaframe.probes import ProbeRecorder
    from ddaframe.testing import impact_scene
    scene = impact_scene("hertz", {"parameters": {"coefficient": K}}, dt, SPEED, plugins=[PLUGIN])
    scene["integrator"] = integrator
    scene["probes"] = [{"name": "tc", "kind": "contact_duration", "discs": [0, 1]},
                       {"name": "e", "kind": "restitution", "discs": [0, 1]}]
    model = Model.from_dict(scene)
    rec, newton = ProbeRecorder(model), [0]

    def after(m):
        rec(m)
        newton[0] += m.last_stats.newton_iterations

    model.run(callback=after)
    return {**rec.values(), "newton": newton[0], "steps": model.step_count}


def observed_orders(dts, errors):
    return [None] + [float(np.log(abs(a / b)) / np.log(da / db))
                     for a, b, da, db in zip(errors, errors[1:], dts, dts[1:])]


def table() -> list[dict]:
    tc, _, m_star = closed_form()
    kt_max = 1.5 * K * np.sqrt(closed_form()[1])
    rows = []
    for integrator in ("trapezoidal", "shi"):
        runs = [run(dt, integrator) for dt in DTS]
        errors = [(r["tc"] - tc) / tc for r in runs]
        for dt, r, err, order in zip(DTS, runs, errors, observed_orders(DTS, errors)):
            rows.append({"quantity": f"contact duration ({integrator})", "value": r["tc"], "reference": tc,
                         "error": err, "dt": dt, "order": order})
        e_err = [r["e"] - 1.0 for r in runs]
        for dt, r, err, order in zip(DTS, runs, e_err, observed_orders(DTS, e_err)):
            bound = 7.0 / 6.0 * kt_max * dt * dt / m_star
            what = f"bound {bound:.2g}" if integrator == "trapezoidal" else "dissipative"
            rows.append({"quantity": f"restitution ({integrator}; {what})", "value": r["e"], "reference": 1.0,
                         "error": err, "dt": dt, "order": None if integrator == "trapezoidal" else order})
    return rows


def markdown(rows: list[dict]) -> str:
    from ddaframe.testing import markdown_table
    return markdown_table(rows)


if __name__ == "__main__":
    print(markdown(table()))
