"""The integrators on a stiff-contact scene: the rock's displacement at 25 ms against a
converged run, with steps and wall time.

    python -m ddaframe_validation.stiff_rockfall SCENE.yaml [--runs shi:1e-4,generalized_alpha:3e-5,...]
        [--reference trapezoidal:5e-6,generalized_alpha:5e-6]

SCENE is the rigid-disc rockfall Case 1 with stiff contacts (the shared
rockfall_case1_rigid_stiff.yaml: 401 discs, springs 1e8, the cundall_strack law, rock of
r = 0.3 at 10 m/s); the rock is the last disc and its rebound displacement at 25 ms is the
measured value. The reference is the mean of the reference runs (their spread says how far
they are converged). One thread; a run that stops on a health check is reported with its
step and check. Prints a Markdown table.
"""
from __future__ import annotations

import argparse
import sys
from time import perf_counter

END = 0.025


def run(scene: str, integrator: str, dt: float) -> dict:
    """One run to 25 ms: the rock's upward displacement, steps, wall time, open-close
    rounds per step, or where it stopped."""
    from ddaframe import Model
    from ddaframe.errors import HealthStop
    m = Model.from_yaml(scene, [("integrator", {"name": integrator}), ("time.dt", dt)])
    y0 = float(m.state.position[-1, 1])
    steps, rounds, stopped = int(round(END / dt)), 0, None
    t0 = perf_counter()
    try:
        for _ in range(steps):
            m.step()
            rounds += m.last_stats.contact_iterations
    except HealthStop as exc:
        stopped = str(exc).split(" exceeds ")[0]        # "step k (t = ...): energy grew by ..."
    return {"integrator": integrator, "dt": dt, "steps": m.step_count, "wall_s": perf_counter() - t0,
            "rounds": rounds / max(m.step_count, 1), "uy": float(m.state.position[-1, 1]) - y0,
            "stopped": stopped}


def _pairs(text: str) -> list[tuple[str, float]]:
    out = []
    for item in filter(None, text.split(",")):
        name, _, dt = item.partition(":")
        out.append((name.strip(), float(dt)))
    return out


def table(rows: list[dict], reference: float) -> str:
    lines = ["| integrator | dt [s] | steps | wall [s] | open-close rounds / step | rock uy at 25 ms [m] | "
             "error against the reference |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["stopped"]:
            lines.append(f"| {r['integrator']} | {r['dt']:g} | {r['steps']} | {r['wall_s']:.1f} | {r['rounds']:.2f} | "
                         f"- | stopped: {r['stopped']} |")
        else:
            err = (r["uy"] - reference) / abs(reference)
            lines.append(f"| {r['integrator']} | {r['dt']:g} | {r['steps']} | {r['wall_s']:.1f} | {r['rounds']:.2f} | "
                         f"{r['uy']:.4f} | {100 * err:+.1f} % |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m ddaframe_validation.stiff_rockfall",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("scene")
    p.add_argument("--runs", default="shi:1e-4,trapezoidal:1e-4,generalized_alpha:1e-4,trapezoidal:3e-5,"
                   "generalized_alpha:3e-5,shi:1e-5,trapezoidal:1e-5,generalized_alpha:1e-5")
    p.add_argument("--reference", default="trapezoidal:5e-6,generalized_alpha:5e-6")
    a = p.parse_args(argv)
    refs = [run(a.scene, i, dt) for i, dt in _pairs(a.reference)]
    good = [r["uy"] for r in refs if not r["stopped"]]
    if not good:
        print("every reference run stopped", file=sys.stderr)
        return 3
    reference = sum(good) / len(good)
    rows = [run(a.scene, i, dt) for i, dt in _pairs(a.runs)]
    used = ", ".join(f"{r['integrator']} dt {r['dt']:g}: {r['uy']:.5f}" for r in refs)
    print(f"reference: {reference:.5f} m (mean of {used})\n")
    print(table(rows + refs, reference))
    return 0


if __name__ == "__main__":
    sys.exit(main())
