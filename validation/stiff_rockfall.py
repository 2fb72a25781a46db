"""The integrators on a stiff-contact scene: the rock's displacement at 25 ms against a
converged run, with steps and wall time.

    python -m ddaframe_validation.stiff_rockfall SCENE.yaml [--runs shi:1e-4,generalized_alpha:3e-5,...]
        [--tolerances generalized_alpha@1e-2,...] [--reference trapezoidal:5e-6,generalized_alpha:5e-6]
        [--set KEY=VALUE ...] [--repeats 3]

SCENE is the rigid-disc rockfall Case 1 with stiff contacts (the shared
rockfall_case1_rigid_stiff.yaml: 401 discs, springs 1e8, the cundall_strack law, rock of
r = 0.3 at 10 m/s); the rock is the last disc and its rebound displacement at 25 ms is the
measured value. ``integrator:dt`` is a run with steps of dt, ``integrator@tolerance`` one
with error-controlled steps (``time.tolerance``, first step 1e-4 s, no output time in
between to land on). The reference is the mean of the reference runs (their spread says
how far they are converged). ``--set`` changes the scene of every run, as ``ddaframe run
--set`` does. One thread; a run that stops on a health check is reported with its
step and check. Every run is made ``--repeats`` times in turn and its median wall time
kept (``ddaframe_validation.repeats``). Prints a Markdown table.
"""
from __future__ import annotations

import argparse
import sys
from time import perf_counter

END = 0.025


FIRST_DT = 1e-4


def run(scene: str, integrator: str, dt: float | None, tolerance: float | None = None,
        extra=()) -> dict:
    """One run to 25 ms (steps of dt, or error-controlled with ``tolerance``): the rock's
    upward displacement, steps, rejected steps, wall time, open-close rounds per step, or
    where it stopped. ``extra``: more (key, value) assignments of the scene."""
    from ddaframe import Model
    from ddaframe.errors import HealthStop
    sets = [("integrator", {"name": integrator}), ("time.dt", dt), ("time.end", END)]
    if tolerance is not None:
        sets = [("integrator", {"name": integrator}), ("time.dt", FIRST_DT), ("time.end", END),
                ("time.tolerance", tolerance), ("output.every", int(round(END / FIRST_DT)))]
    m = Model.from_yaml(scene, sets + list(extra))
    y0 = float(m.state.position[-1, 1])
    rounds, rejected, stopped = 0, 0, None
    t0 = perf_counter()
    try:
        while not m.finished:
            m.step()
            rounds += m.last_stats.contact_iterations
            rejected += m.last_stats.rejected
    except HealthStop as exc:
        stopped = str(exc).split(" exceeds ")[0]        # "step k (t = ...): energy grew by ..."
    return {"integrator": integrator, "dt": dt, "tolerance": tolerance, "steps": m.step_count,
            "rejected": rejected, "wall_s": perf_counter() - t0,
            "rounds": rounds / max(m.step_count, 1), "uy": float(m.state.position[-1, 1]) - y0,
            "stopped": stopped}


def _pairs(text: str) -> list[tuple[str, float | None, float | None]]:
    """'shi:1e-4,generalized_alpha@1e-2' -> [(name, dt, None), (name, None, tolerance)]."""
    out = []
    for item in filter(None, text.split(",")):
        if "@" in item:
            name, _, tol = item.partition("@")
            out.append((name.strip(), None, float(tol)))
        else:
            name, _, dt = item.partition(":")
            out.append((name.strip(), float(dt), None))
    return out


def table(rows: list[dict], reference: float) -> str:
    lines = ["| integrator | dt [s] or tolerance | steps (rejected) | wall [s] | open-close rounds / step | "
             "rock uy at 25 ms [m] | error against the reference |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        setting = f"tolerance {r['tolerance']:g}" if r.get("tolerance") else f"{r['dt']:g}"
        head = (f"| {r['integrator']} | {setting} | {r['steps']} ({r.get('rejected', 0)}) | {r['wall_s']:.1f} | "
                f"{r['rounds']:.2f} | ")
        if r["stopped"]:
            lines.append(head + f"- | stopped: {r['stopped']} |")
        else:
            err = (r["uy"] - reference) / abs(reference)
            lines.append(head + f"{r['uy']:.4f} | {100 * err:+.2f} % |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m ddaframe_validation.stiff_rockfall",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("scene")
    p.add_argument("--runs", default="shi:1e-4,trapezoidal:1e-4,generalized_alpha:1e-4,conserving:1e-4,"
                   "trapezoidal:3e-5,generalized_alpha:3e-5,conserving:3e-5,generalized_alpha:2e-5,conserving:2e-5,"
                   "shi:1e-5,trapezoidal:1e-5,generalized_alpha:1e-5,conserving:1e-5,conserving:5e-6")
    p.add_argument("--tolerances", default="generalized_alpha@2e-2,generalized_alpha@1e-2,"
                   "generalized_alpha@5e-3,generalized_alpha@2e-3",
                   help="error-controlled runs, integrator@tolerance, comma-separated")
    p.add_argument("--reference", default="trapezoidal:5e-6,generalized_alpha:5e-6")
    p.add_argument("--json", help="also write the runs and the reference as JSON here")
    p.add_argument("--repeats", type=int, default=3,
                   help="repeats of every run, made in turn; each run's median wall time is kept "
                        "(validation/repeats.py; default 3)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="change the scene of every run (repeatable), e.g. contact.newton.round_tolerance=1e-3")
    a = p.parse_args(argv)
    from ddaframe.errors import SceneError
    from ddaframe.scene.overrides import parse_assignment
    if a.repeats < 1:
        p.error(f"--repeats: {a.repeats} is not a number of repeats; allowed: an integer >= 1")
    from .repeats import round_robin
    references = _pairs(a.reference)
    try:
        extra = [parse_assignment(text) for text in a.set]
        run(a.scene, *references[0], extra=extra + [("time.end", FIRST_DT)])  # (checks the
        # assignments on one step before anything is timed, and loads the kernels)
    except SceneError as exc:         # (a bad value stops the first run, before any output)
        p.error(str(exc))
    specs = references + _pairs(a.runs) + _pairs(a.tolerances)
    done = round_robin([lambda spec=spec: run(a.scene, *spec, extra=extra) for spec in specs], a.repeats,
                       same=("steps", "rejected", "uy", "stopped"))
    refs, rows = done[:len(references)], done[len(references):]
    good = [r["uy"] for r in refs if not r["stopped"]]
    if not good:
        print("every reference run stopped", file=sys.stderr)
        return 3
    reference = sum(good) / len(good)
    used = ", ".join(f"{r['integrator']} dt {r['dt']:g}: {r['uy']:.5f}" for r in refs)
    print(f"reference: {reference:.5f} m (mean of {used})\n")
    print(table(rows + refs, reference))
    if a.json:
        import json
        from .bench.lammps_scene import explicit_limits
        with open(a.json, "w") as f:
            json.dump({"scene": "rockfall_case1_rigid_stiff.yaml", "reference": reference,
                       "reference_runs": refs, "runs": rows,
                       "explicit_limits": explicit_limits(a.scene, extra)}, f, indent=1)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
