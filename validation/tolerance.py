"""Does the global error follow the tolerance? The convergence study of error-controlled
steps (``time.tolerance``), on the smooth cases of docs/accuracy.md.

    python -m ddaframe_validation.tolerance [--json FILE]

The error is the one the tolerance names (``ddaframe.stepsize``): the root mean square
over the discs of the position error at the end, divided by the smallest radius, against
a run of the trapezoidal rule with a fine fixed step. Prints one Markdown table row per
run: tolerance, steps, rejected steps, error, error / tolerance. tests/step/test_stepsize.py
checks the same runs against the bands measured here.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from time import perf_counter

import numpy as np

import ddaframe

HERE = Path(__file__).resolve().parent
BUNDLED = Path(ddaframe.__file__).resolve().parent / "scenes"

#: case -> scene, end time, reference dt (trapezoidal), {integrator: tolerances}
CASES = {
    "two_disc_collision": (BUNDLED / "two_disc_collision.yaml", 0.05, 1e-5,
                           {"generalized_alpha": (1e-3, 1e-4, 1e-5, 1e-6),
                            "trapezoidal": (1e-3, 1e-4, 1e-5, 1e-6),
                            "shi": (1e-1, 1e-2, 1e-3)}),
    "wave_1d": (HERE / "scenes" / "wave_1d.yaml", 0.2, 2e-5,
                {"generalized_alpha": (1e-2, 1e-3, 1e-4, 1e-5)}),
    "sliding_disc": (HERE / "scenes" / "sliding_disc.yaml", 0.1, 2.5e-5,
                     {"generalized_alpha": (1e-2, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5)}),
}
#: cases whose fixed-step reference converges at this order (measured), so that the
#: reference is Richardson's extrapolation of the steps 2 dt and dt: the sliding disc's
#: slip stop lands on a step's end, an error of first order in dt (against an
#: error-controlled run at tolerance 1e-8, the differences at dt 5e-5, 2.5e-5, 1.25e-5,
#: 6.25e-6 are 1.18e-5, 5.88e-6, 2.92e-6, 1.43e-6 radii; the extrapolation from 5e-5 and
#: 2.5e-5, 3.4e-8: docs/accuracy.md, "Error-controlled steps")
EXTRAPOLATED = {"sliding_disc": 1}


def controlled(scene, integrator: str, tolerance: float, end: float, changes=()):
    """The scene with error-controlled steps to ``end`` and no output time in between."""
    from ddaframe import Model
    sets = [("integrator.name", integrator), ("time.steps", None), ("time.end", end),
            ("time.tolerance", tolerance), ("output.every", 10**6), ("output.series_every", None)]
    return Model.from_yaml(scene, sets + list(changes))


def reference(scene, end: float, dt: float) -> np.ndarray:
    """Positions at ``end`` of the trapezoidal rule with steps of dt."""
    from ddaframe import Model
    m = Model.from_yaml(scene, [("integrator.name", "trapezoidal"), ("time.end", None),
                                ("time.dt", dt), ("time.steps", int(round(end / dt)))])
    return m.run().state.position.copy()


def case_reference(case: str) -> np.ndarray:
    """The reference positions of a case of ``CASES`` (extrapolated where ``EXTRAPOLATED``)."""
    scene, end, dt, _ = CASES[case]
    fine = reference(scene, end, dt)
    order = EXTRAPOLATED.get(case)
    if order is None:
        return fine
    coarse = reference(scene, end, 2.0 * dt)
    return fine + (fine - coarse) / (2.0 ** order - 1.0)


def error(model, ref: np.ndarray) -> float:
    """RMS over the discs of |position - reference|, / the smallest radius."""
    e = model.state.position - ref
    return math.sqrt(float(np.mean(np.sum(e * e, axis=1)))) / float(model.state.radius.min())


def follow(scene, integrator: str, tolerances, end: float, ref: np.ndarray) -> list[dict]:
    """One row per tolerance: steps, rejected, wall s, error, error / tolerance."""
    rows = []
    for tol in tolerances:
        m = controlled(scene, integrator, tol, end)
        t0 = perf_counter()
        m.run()
        err = error(m, ref)
        rows.append({"integrator": integrator, "tolerance": tol, "steps": m.step_count,
                     "rejected": m.stepper.rejected, "at_dt_min": m.stepper.at_minimum,
                     "wall_s": perf_counter() - t0, "error": err, "ratio": err / tol,
                     "end": m.time})
    return rows


def slope(rows: list[dict]) -> float:
    """Least-squares slope of log(error) against log(tolerance)."""
    return float(np.polyfit(np.log([r["tolerance"] for r in rows]),
                            np.log([r["error"] for r in rows]), 1)[0])


def run_all(progress=print) -> dict:
    out = {}
    for case, (scene, end, ref_dt, ladders) in CASES.items():
        progress(f"tolerance study {case}")
        ref = case_reference(case)
        out[case] = {"reference_dt": ref_dt, "end": end, "reference_extrapolated": case in EXTRAPOLATED,
                     "runs": [r for integ, tols in ladders.items() for r in follow(scene, integ, tols, end, ref)]}
    return out


def table(data: dict) -> str:
    lines = ["| case | integrator | tolerance | steps (rejected) | wall [s] | error / smallest radius | "
             "error / tolerance |", "|---|---|---|---|---|---|---|"]
    for case, block in data.items():
        for r in block["runs"]:
            lines.append(f"| {case} | {r['integrator']} | {r['tolerance']:g} | {r['steps']} ({r['rejected']}) | "
                         f"{r['wall_s']:.2f} | {r['error']:.3g} | {r['ratio']:.3g} |")
    lines.append("")
    for case, block in data.items():
        how = (f"Richardson's extrapolation of dt {2 * block['reference_dt']:g} and {block['reference_dt']:g}"
               if block.get("reference_extrapolated") else f"dt {block['reference_dt']:g}")
        lines.append(f"- {case}: reference trapezoidal, {how}; slope of log(error) "
                     "against log(tolerance): " + ", ".join(
                         f"`{i}` {slope([r for r in block['runs'] if r['integrator'] == i]):.2f}"
                         for i in dict.fromkeys(r["integrator"] for r in block["runs"])))
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ddaframe_validation.tolerance",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", type=Path, help="write the runs as JSON here")
    a = ap.parse_args(argv)
    data = run_all(progress=lambda m: print(m, file=sys.stderr))
    if a.json is not None:
        a.json.write_text(json.dumps(data, indent=1) + "\n")
    print(table(data))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
