"""dt-convergence study behind the tolerances of the fast validation tests.

    python -m ddaframe_validation.convergence [--write]

Runs the 1D wave basic case and rockfall Case 2 cut to 10 ms at dt, dt/2 and dt/4
(dt = 1e-4 s, the paper's step) and prints, for each measured quantity, the three
values, the observed order p = log2(|q(dt) - q(dt/2)| / |q(dt/2) - q(dt/4)|) and the
tolerance used by tests/validation/test_validation.py: tol = |q(dt) - q(dt/2)|, the change halving
the step makes, i.e. the first-order estimate of the discretisation error of q(dt).
A change of q(dt) smaller than that is within the method's own error at the paper's dt;
a larger one is a change of the physics and must be looked at. ``--write`` stores the
table in validation/convergence.json, which the tests read.
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path


from . import rockfall, scenes, wave

FILE = Path(__file__).resolve().parent / "convergence.json"
DT = 1.0e-4
REDUCED_STEPS = 100          # rockfall Case 2 cut to 10 ms
#: the observed order above which |q(dt) - q(dt/2)| is of the order of q(dt)'s own error,
#: so that the fast validation tests may assert q(dt) within it (tests/validation)
MIN_TESTED_ORDER = 0.5


def wave_quantities(dt: float) -> dict:
    r = wave.run(scenes.changed(wave.basic_scene(), {"time.dt": dt}))
    return {"c_v": r.c_v, "c_e": r.c_e, "peak_velocity_mean": r.peak_velocity_mean,
            "peak_strain_mean": r.peak_strain_mean}


def rockfall_reduced_scene(dt: float = DT) -> dict:
    steps = int(round(REDUCED_STEPS * DT / dt))
    return scenes.changed(rockfall.case_scene(2), {"time.dt": dt, "time.steps": steps})


def rockfall_quantities(dt: float) -> dict:
    r = rockfall.run(rockfall_reduced_scene(dt), 2)
    return {"settlement_10ms": r.settlement, "rock_force_peak": float(r.rock_force.max()),
            "top_strain_peak": float(r.column_peak_strain[-1])}


def study() -> dict:
    out = {"dt": DT, "note": "tol = |q(dt) - q(dt/2)|; written by python -m ddaframe_validation.convergence --write",
           "cases": {}}
    for case, fn in (("wave_1d", wave_quantities), ("rockfall_case2_10ms", rockfall_quantities)):
        runs = [fn(DT / k) for k in (1, 2, 4)]
        table = {}
        for q in runs[0]:
            a, b, c = (r[q] for r in runs)
            d1, d2 = abs(a - b), abs(b - c)
            order = math.log2(d1 / d2) if d1 > 0 and d2 > 0 else None
            table[q] = {"dt": a, "dt/2": b, "dt/4": c, "order": order, "tol": d1}
        out["cases"][case] = table
    return out


def load() -> dict:
    return json.loads(FILE.read_text())


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", action="store_true", help=f"store the result in {FILE.name}")
    args = p.parse_args(argv)
    res = study()
    for case, table in res["cases"].items():
        print(case)
        for q, row in table.items():
            order = "-" if row["order"] is None else f"{row['order']:.2f}"
            print(f"  {q:<20} {row['dt']:.8g} {row['dt/2']:.8g} {row['dt/4']:.8g}  order {order}  "
                  f"tol {row['tol']:.3g} ({100 * row['tol'] / abs(row['dt']):.3f} %)")
    if args.write:
        FILE.write_text(json.dumps(res, indent=2) + "\n")
        print(f"written {FILE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
