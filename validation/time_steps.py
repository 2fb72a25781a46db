"""Time per step of the bundled rockfall scene and of a 10,000-disc packing.

    python validation/time_steps.py [--steps 20] [--solver direct|cg|both]

Prints set-up time, median and mean wall time per step of the time loop, contact
counts and iterations. One process, the machine's default BLAS threads; for a
controlled single-thread figure run it with OMP_NUM_THREADS=1.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from ddaframe import Model
from ddaframe.solvers import make_solver

ROOT = Path(__file__).resolve().parents[1]


def packing_scene(rows: int = 100, columns: int = 100, steps: int = 20, solver: str = "direct") -> dict:
    """rows x columns hexagonal sand bed (r = 0.05) on a fixed lining row, gravity, friction."""
    r = 0.05
    return {
        "time": {"dt": 1e-4, "steps": steps},
        "gravity": [0.0, -9.8],
        "materials": {"sand": {"density": 1.8, "young": 1e4, "poisson": 0.35},
                      "lining": {"density": 2.5, "young": 3e6, "poisson": 0.2}},
        "discs": [
            {"row": {"start": [0.0, 0.0], "count": columns, "radius": r, "material": "lining",
                     "group": "lining"}},
            {"hexagonal": {"origin": [0.0, 2 * r], "rows": rows, "columns": columns, "radius": r,
                           "material": "sand", "alternate": "same"}},
        ],
        "contact": {"normal": {"stiffness": 1e4}, "shear": {"friction": 0.5}},
        "fixed_springs": [{"group": "lining", "stiffness": 1e6}],
        "solver": solver,
    }


def time_model(make, steps: int) -> dict:
    t0 = time.perf_counter()
    model = make()
    setup = time.perf_counter() - t0
    per_step, iters = [], []
    for _ in range(steps):
        t = time.perf_counter()
        model.step()
        per_step.append(time.perf_counter() - t)
        iters.append(model.last_stats.contact_iterations)
    return {"discs": model.state.count, "setup_s": setup, "median_s": float(np.median(per_step)),
            "mean_s": float(np.mean(per_step)), "contacts": model.last_stats.closed,
            "mean_iterations": float(np.mean(iters))}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--solver", choices=["direct", "cg", "both"], default="both")
    args = ap.parse_args()
    solvers = ["direct", "cg"] if args.solver == "both" else [args.solver]
    print(f"{'scene':<28} {'solver':<7} {'discs':>6} {'setup s':>8} {'median s/step':>14} "
          f"{'mean s/step':>12} {'us/disc-step':>13} {'contacts':>9} {'iters':>6}")
    for solver in solvers:
        def bundled():
            m = Model.from_yaml(ROOT / "ddaframe" / "scenes" / "rockfall_case2.yaml")
            m.solver = make_solver(solver)
            return m
        for name, make in [("rockfall_case2 (bundled)", bundled),
                           ("hexagonal packing 10,000", lambda: Model.from_dict(packing_scene(solver=solver)))]:
            r = time_model(make, args.steps)
            print(f"{name:<28} {solver:<7} {r['discs']:>6} {r['setup_s']:>8.2f} {r['median_s']:>14.4f} "
                  f"{r['mean_s']:>12.4f} {1e6 * r['median_s'] / r['discs']:>13.1f} {r['contacts']:>9} "
                  f"{r['mean_iterations']:>6.1f}")


if __name__ == "__main__":
    main()
