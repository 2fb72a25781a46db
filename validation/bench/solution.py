"""Time to solution: the wall time ddaframe and LAMMPS (explicit DEM, GRANULAR package) each
need to reach a stated error on the same physics (``ddaframe bench --solution``).

Dynamic cases (``CASES``): each code runs a ladder of time steps (ddaframe one per
integrator, and ladders of error tolerances, ``time.tolerance``); the error of a run is
that of a smooth quantity against the converged value, the mean of LAMMPS's two finest
runs (their spread is reported: it bounds how converged the reference is). A code's time
to solution is the wall time of its cheapest run within the stated error whose finer runs
on the same ladder (one integrator, fixed steps or tolerances) are all within it too (so a
lucky coarse run does not count).

- ``column_soft`` / ``column_stiff``: the shared 20 x 20 column collapse
  (``column_collapse_stiff.yaml``, 0.4 s; soft: contact springs 1e4 and rigid discs), the
  mean x displacement of the column's discs at 0.4 s, stated error 5 %;
- ``rockfall_stiff``: the shared rigid-disc rockfall Case 1 with stiff contacts
  (``rockfall_case1_rigid_stiff.yaml``), the rock's displacement at 25 ms, stated error 2 %.

Quasi-static case (``settle``): the benchmark's square-lattice bed (``scene.py``, about
400 and 4,000 discs: ``SETTLE_SIZES``; no rock, rigid discs, friction 0.5, contact springs
``SETTLE_STIFFNESS``),
touching with no overlap at t = 0 (the whole weight unbalanced), brought to rest until
the largest out-of-balance force on a mobile disc is below 1e-4 of a disc's weight.
ddaframe: ``shi`` with ``integrator.dynamics: 0`` (each step from rest) at a ladder of dt,
the out-of-balance force ``Model.unbalanced_forces`` checked after every step. LAMMPS:
global viscous damping (``fix viscous``, the usual way to settle a packing in LAMMPS) at
a ladder of coefficients around critical damping of the bed's slowest mode and two time
steps; the out-of-balance force is the per-atom force less the damping force (exact:
f + gamma v at the half step), checked every ``SETTLE_CHECK`` steps. The fastest setting
of each is its time to solution.

Timing: one thread; only the run is timed (LAMMPS: after ``run 0``; ddaframe: after the
model is built and the compiled kernels are loaded by a warm-up). The checks of the
quasi-static runs are inside the timed loop for both codes; each settling run is repeated
``SETTLE_REPEATS`` times and its median wall time kept, for both codes; a dynamic run shorter
than ``DYNAMIC_REPEAT_BELOW`` seconds is made ``DYNAMIC_REPEATS`` times, the case's runs in
turn, and its median wall time kept.

    python -m ddaframe_validation.bench.solution [--cases settle,rockfall_stiff,column_soft,column_stiff]
        [--json FILE] [--doc FILE] [--quick]
"""
from __future__ import annotations

import json
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter

import numpy as np

#: the two stiff-contact scenes the issues measure on, bundled (validation/scenes/)
SHARED = Path(__file__).resolve().parents[1] / "scenes"
SETTLE_STIFFNESS = (1.0e4, 1.0e8)
SETTLE_SIZES = (400, 4000)       # the benchmark bed's disc counts (18 and 60 rows)
SETTLE_DTS = (0.1, 0.3, 1.0, 3.0)    # ddaframe's quasi-static steps (a fictitious time: dt only
                                     # sets the inertia spring 2 m / dt^2 that ties a disc to its
                                     # start; a disc that touches nothing falls g dt^2 / 2 per step)
SETTLE_TOLERANCE = 1.0e-4        # largest out-of-balance force / a disc's weight
SETTLE_CHECK = 50                # LAMMPS steps between checks
SETTLE_MAX_STEPS = 400           # ddaframe quasi-static steps before giving up
SETTLE_LAMMPS_MAX_STEPS = 200_000
#: each settling run is repeated and its median wall time kept: a run of a few milliseconds
#: varies by 10 to 20 % between repeats (three single-run campaigns of the 400-disc bed
#: with springs 1e8 gave ddaframe 2.19 to 2.69 ms and LAMMPS 6.95 to 7.26 ms)
SETTLE_REPEATS = 5
#: the dynamic cases' runs shorter than DYNAMIC_REPEAT_BELOW seconds (the candidates for
#: the cheapest run within the error; the long ones are far from it) are made
#: DYNAMIC_REPEATS times in turn and their median wall time kept (validation/repeats.py):
#: single runs moved the soft column's ratio from 13.5 to 15.2 between two campaigns of
#: the same build, and the stiff rockfall's adaptive-to-fixed ratio from 2.1 to 2.4
DYNAMIC_REPEATS = 3
DYNAMIC_REPEAT_BELOW = 5.0


@dataclass(frozen=True)
class Case:
    name: str
    scene: str                   # file name under the shared scenes folder
    sets: tuple                  # (dotted path, value) changes of the scene
    end: float
    quantity: str                # "column_mean_x" | "rock_y"
    error: float                 # the stated relative error
    ddaframe: tuple              # ("integrator", dt, tolerance) runs
    lammps: tuple                # LAMMPS time steps, coarse to fine; the last two are the reference
    description: str
    fixed_springs: float | None = None   # every fixed spring's stiffness set to this (None: as given)
    note: str = ""               # what the page says of the case's runs (no numbers: the table has them)


#: a column run whose mean displacement stays below this fraction of the converged one has
#: (nearly) stood: it is named on the page
STANDING = 0.05

CASES = {
    "column_soft": Case(
        "column_soft", "column_collapse_stiff.yaml",
        (("contact.normal.stiffness", 1.0e4), ("contact.shear.stiffness", 1.0e4),
         ("materials.sand.rigid", True)), 0.4, "column_mean_x", 0.05,
        (("generalized_alpha", 4e-4, None), ("generalized_alpha", 2e-4, None),
         ("generalized_alpha", 1e-4, None), ("generalized_alpha", 1e-4, 1e-2),
         ("generalized_alpha", 1e-4, 1e-3), ("trapezoidal", 1.6e-3, None), ("trapezoidal", 8e-4, None),
         ("trapezoidal", 4e-4, None), ("trapezoidal", 2e-4, None)),
        (8e-4, 4e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5),
        "20 x 20 column collapse, contact springs 1e4, rigid discs, fixed springs 1e6 (100 x the contact "
        "spring, as in the stiff scene), 0.4 s; mean x displacement of the column", fixed_springs=1.0e6,
        note="The normal springs' omega dt is about 1 at dt 8e-4 here (kn 1e4 on discs of 0.014 t; the "
             "stick springs' rotation mode, which sets the explicit limit above, is faster: every disc of the "
             "lattice turning the same way stretches each of its four stick springs by 2 r phi, "
             "omega = 4 sqrt(ks / m) with I = m r^2 / 2), where "
             "`trapezoidal`, which damps nothing, is stable and second order, and where "
             "`generalized_alpha` (rho_infinity 0) damps the collisions and shortens the runout "
             "(docs/accuracy.md advises `trapezoidal` only where every contact's omega dt is well below 1; "
             "at about 1 these runs stayed stable). "
             "At dt 1.6e-3 the trapezoidal runout is short too. The implicit step within the error is "
             "not much longer than an explicit one can be (the explicit limit above): what is left is "
             "the cost of a step."),
    "column_stiff": Case(
        "column_stiff", "column_collapse_stiff.yaml", (), 0.4, "column_mean_x", 0.05,
        (("generalized_alpha", 1e-4, None), ("generalized_alpha", 1e-4, 1e-2),
         ("generalized_alpha", 1e-5, None), ("conserving", 1e-4, None), ("conserving", 3e-5, None)),
        (1e-5, 5e-6, 2e-6, 1e-6, 5e-7),
        "20 x 20 column collapse, contact springs 1e8 (the shared scene), 0.4 s; mean x displacement of the column",
        note="The collapse is a cascade of collisions between undamped contacts (no contact damping: "
             "elastic in LAMMPS) whose normal springs have omega dt of about 12 at dt 1e-4 and 1.2 at 1e-5 "
             "(their stick springs' rotation mode, the explicit limit above, is faster), so its runout "
             "depends on how each scheme treats a collision it does not resolve. `generalized_alpha` "
             "(rho_infinity 0) damps those modes, which makes the collisions inelastic: its runout is "
             "short at every dt of the ladder, still well short at dt 1e-5 (LAMMPS's coarsest step). "
             "`conserving` damps nothing and approaches the reference from "
             "above, at several times `generalized_alpha`'s cost per step (Newton in every step where "
             "contacts open, close or slide). `conserving` reaches the stated error at dt 3e-5, 5 times "
             "the contacts' explicit limit, but at many times LAMMPS's cost (the table): on this scene the "
             "implicit step buys nothing."),
    "rockfall_stiff": Case(
        "rockfall_stiff", "rockfall_case1_rigid_stiff.yaml", (), 0.025, "rock_y", 0.02,
        (("generalized_alpha", 1e-4, 1e-2), ("generalized_alpha", 1e-4, 3e-3),
         ("generalized_alpha", 3e-5, None), ("generalized_alpha", 1e-5, None)),
        (1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2.5e-7),
        "rigid-disc rockfall Case 1, springs 1e8 (the shared scene), 25 ms; the rock's displacement"),
}


# ------------------------------------------------------------------ quantities


def _quantity(kind: str, x0: np.ndarray, x: np.ndarray, group: np.ndarray, radius: np.ndarray) -> float:
    if kind == "column_mean_x":
        sel = group == "column"
        return float(np.mean(x[sel, 0] - x0[sel, 0]))
    rock = int(np.argmax(radius))
    return float(x[rock, 1] - x0[rock, 1])


def _sets(case: Case) -> list:
    """The case's changes of its shared scene."""
    sets = list(case.sets)
    if case.fixed_springs is not None:
        import yaml
        springs = yaml.safe_load((SHARED / case.scene).read_text())["fixed_springs"]
        sets.append(("fixed_springs", [dict(f, stiffness=case.fixed_springs) for f in springs]))
    return sets


def _model(case: Case, extra=()):
    from ddaframe import Model
    return Model.from_yaml(SHARED / case.scene, _sets(case) + list(extra))


def _warm_up() -> None:
    """Load the compiled kernels (and their caches) before anything is timed, those of the
    rigid discs' reduced system too; keep freed memory for reuse, as the ddaframe command
    does (ddaframe/memory.py)."""
    from ddaframe import Model
    from ddaframe.memory import keep_freed_memory
    from .scene import rockfall_scene
    keep_freed_memory()
    Model.from_dict(rockfall_scene(100, steps=3)).run()
    settle_ddaframe(SETTLE_STIFFNESS[-1], SETTLE_DTS[-1], 100)     # rigid discs: the reduced layout


def ddaframe_run(case: Case, integrator: str, dt: float, tolerance: float | None) -> dict:
    from ddaframe.errors import HealthStop
    extra = [("integrator", {"name": integrator}), ("time.dt", dt), ("time.end", case.end),
             ("time.steps", None), ("output.every", int(round(case.end / dt)))]
    if tolerance is not None:
        extra.append(("time.tolerance", tolerance))
    m = _model(case, extra)
    x0 = m.state.position.copy()
    rounds, stopped = 0, None
    t0 = perf_counter()
    try:
        while not m.finished:
            m.step()
            rounds += m.last_stats.contact_iterations
    except HealthStop as exc:
        stopped = str(exc)
    wall = perf_counter() - t0
    value = _quantity(case.quantity, x0, m.state.position, m.state.group, m.state.radius)
    return {"code": "ddaframe", "integrator": integrator, "dt": dt, "tolerance": tolerance,
            "steps": m.step_count, "rounds_per_step": rounds / max(m.step_count, 1),
            "wall_s": wall, "value": None if stopped else value, "stopped": stopped}


def lammps_run(case: Case, dt: float) -> dict:
    from . import lammps_scene
    m = _model(case)
    lmp, _ = lammps_scene.build(m, dt)
    x0 = lammps_scene.positions(lmp, m.state.count)
    steps = int(round(case.end / dt))
    t0 = perf_counter()
    lmp.command(f"run {steps} pre no post no")
    wall = perf_counter() - t0
    x = lammps_scene.positions(lmp, m.state.count)
    lmp.close()
    value = _quantity(case.quantity, x0, x, m.state.group, m.state.radius)
    return {"code": "lammps", "dt": dt, "steps": steps, "wall_s": wall,
            "value": value if np.all(np.isfinite(x)) else None, "stopped": None}


def time_to_solution(runs: list[dict], reference: float, error: float) -> dict | None:
    """The cheapest run within ``error`` of ``reference`` whose finer runs (smaller dt, or
    smaller tolerance at the same dt, on the same ladder: the runs of one integrator at
    fixed steps, or its runs with a tolerance) are all within it too."""
    def err(r):
        return abs(r["value"] - reference) / abs(reference) if r["value"] is not None else math.inf

    def key(r):
        return (r.get("tolerance") is not None, r["dt"] if r.get("tolerance") is None else r["tolerance"])

    best = None
    ladders = {(r.get("integrator"), r.get("tolerance") is not None) for r in runs}
    for ladder in sorted(ladders, key=str):   # one ladder: one integrator, fixed dt or tolerances
        rows = sorted((r for r in runs if (r.get("integrator"), r.get("tolerance") is not None) == ladder),
                      key=key)
        ok = True
        for r in rows:                    # fine to coarse
            ok = ok and err(r) <= error
            if ok and (best is None or r["wall_s"] < best["wall_s"]):
                best = r
    return best


def dynamic_case(case: Case, quick: bool, log) -> dict:
    from ..repeats import round_robin
    dts = case.lammps
    specs = case.ddaframe[:2] if quick else case.ddaframe

    def logged(text, r):
        log(f"  {text}: {r['steps']} steps {r['wall_s']:.2f} s"
            + (f" rounds {r['rounds_per_step']:.2f}" if "rounds_per_step" in r else "") + f" value {r['value']}")
        return r
    calls = ([lambda dt=dt: logged(f"lammps dt {dt:g}", lammps_run(case, dt)) for dt in dts]
             + [lambda i=i, dt=dt, tol=tol: logged(f"ddaframe {i} dt {dt:g} tol {tol}",
                                                   ddaframe_run(case, i, dt, tol))
                for i, dt, tol in specs])
    runs = round_robin(calls, DYNAMIC_REPEATS, same=("steps", "value", "stopped"),
                       rerun=lambda first: first["wall_s"] < DYNAMIC_REPEAT_BELOW)
    lmp_runs, dda_runs = runs[:len(dts)], runs[len(dts):]
    refs = [r["value"] for r in lmp_runs[-2:] if r["value"] is not None]
    reference = float(np.mean(refs))
    spread = float(abs(refs[0] - refs[-1]) / abs(reference)) if len(refs) == 2 else math.nan
    for r in lmp_runs + dda_runs:
        r["error"] = (None if r["value"] is None else (r["value"] - reference) / abs(reference))
    # LAMMPS's reference runs are not candidates for its own time to solution
    best_l = time_to_solution(lmp_runs[:-2], reference, case.error)
    best_d = time_to_solution(dda_runs, reference, case.error)
    from .lammps_scene import explicit_limits
    return {"case": case.name, "description": case.description, "stated_error": case.error,
            "reference": reference, "reference_spread": spread, "reference_dts": list(dts[-2:]),
            "explicit_limits": explicit_limits(SHARED / case.scene, _sets(case)),
            "lammps": lmp_runs, "ddaframe": dda_runs, "best_lammps": best_l, "best_ddaframe": best_d,
            "ratio": (best_d["wall_s"] / best_l["wall_s"]) if best_l and best_d else None}


# ------------------------------------------------------------------ quasi-static


def settle_scene(stiffness: float, dt: float, discs: int = 400) -> dict:
    from .scene import rockfall_scene
    s = rockfall_scene(discs, steps=SETTLE_MAX_STEPS, rigid=True)
    s["discs"] = s["discs"][:4]                      # lining, side columns, sand: no rock
    s["contact"] = {"normal": {"stiffness": stiffness},
                    "shear": {"law": "shear_contact", "friction": 0.5, "stiffness": stiffness}}
    s["fixed_springs"] = [{"group": g, "stiffness": 100.0 * stiffness} for g in ("lining", "walls")]
    s["time"] = {"dt": dt, "steps": SETTLE_MAX_STEPS}
    s["integrator"] = {"name": "shi", "dynamics": 0.0}
    s["health"] = {"max_energy_growth": None}
    return s


def _disc_weight(model) -> float:
    g = model.scene.gravity
    sand = model.state.group == "sand"
    return float(np.mean(model.state.mass[sand])) * float(np.hypot(g[0], g[1]))


def settle_ddaframe(stiffness: float, dt: float, discs: int = 400) -> dict:
    from ddaframe import Model
    m = Model.from_dict(settle_scene(stiffness, dt, discs))
    mobile, weight = m.state.group == "sand", _disc_weight(m)
    from ddaframe.errors import HealthStop
    rounds, worst, stopped = 0, math.inf, None
    t0 = perf_counter()
    try:
        for _ in range(SETTLE_MAX_STEPS):
            m.step()
            rounds += m.last_stats.contact_iterations
            f = m.unbalanced_forces()
            worst = float(np.hypot(f[mobile, 0], f[mobile, 1]).max()) / weight
            if worst <= SETTLE_TOLERANCE:
                break
    except HealthStop as exc:
        stopped = str(exc)
    return {"code": "ddaframe", "dt": dt, "steps": m.step_count, "rounds": rounds,
            "wall_s": perf_counter() - t0, "unbalanced": worst, "stopped": stopped,
            "settled": stopped is None and worst <= SETTLE_TOLERANCE}


def settle_lammps(stiffness: float, dt_factor: float, damping_factor: float, max_steps: int,
                  discs: int = 400) -> dict:
    from ddaframe import Model

    from . import lammps_scene
    m = Model.from_dict(settle_scene(stiffness, 1e-2, discs))
    mobile, weight = m.state.group == "sand", _disc_weight(m)
    mass = float(np.mean(m.state.mass[mobile]))
    rows = int(np.max(np.round(m.state.position[mobile, 1] / 0.1)))
    dt = dt_factor * math.sqrt(mass / stiffness)
    # the bed's slowest mode: a chain of ``rows`` springs fixed at the bottom, free at the top
    omega_min = 2.0 * math.sqrt(stiffness / mass) * math.sin(math.pi / (2 * (2 * rows + 1)))
    gamma = damping_factor * 2.0 * mass * omega_min
    lmp, _ = lammps_scene.build(m, dt, viscous=gamma)
    n = m.state.count
    rmass = lammps_scene.per_disc(lmp, n, "rmass")
    steps, worst = 0, math.inf
    t0 = perf_counter()
    while steps < max_steps:
        lmp.command(f"run {SETTLE_CHECK} pre no post no")
        steps += SETTLE_CHECK
        f, v = lammps_scene.per_disc(lmp, n, "f"), lammps_scene.per_disc(lmp, n, "v")
        # the viscous force was -gamma v(t + dt/2), v(t + dt/2) = v(t + dt) - dt/2 f / m
        out = f + gamma * (v - 0.5 * dt * f / rmass[:, None])
        worst = float(np.hypot(out[mobile, 0], out[mobile, 1]).max()) / weight
        if worst <= SETTLE_TOLERANCE:
            break
    wall = perf_counter() - t0
    lmp.close()
    return {"code": "lammps", "dt": dt, "dt_factor": dt_factor, "damping_factor": damping_factor,
            "gamma": gamma, "steps": steps, "wall_s": wall, "unbalanced": worst,
            "settled": worst <= SETTLE_TOLERANCE}


def _median_run(run) -> dict:
    """``run()`` (a settling run: the same steps every time) made ``SETTLE_REPEATS`` times:
    its median wall time, with every repeat's (``walls``; ``repeats.round_robin``)."""
    from ..repeats import round_robin
    return round_robin([run], SETTLE_REPEATS)[0]


def settle_case(quick: bool, log) -> dict:
    out = []
    # the 4,000-disc bed with the stiff springs only: with springs 1e4 its 60-row lattice does
    # not come to rest in LAMMPS (still 104 W out of balance after 200,000 steps, 159 s, at 1 x
    # critical damping), nor in ddaframe at dt 0.1 (a penetration stop at step 31); probably
    # the tall soft lattice is not a stable equilibrium (not examined further)
    combos = [(400, k) for k in SETTLE_STIFFNESS] + [(n, SETTLE_STIFFNESS[-1]) for n in SETTLE_SIZES[1:]]
    for n, k in combos[-1:] if quick else combos:
        dda = []
        for dt in SETTLE_DTS:
            r = _median_run(lambda: settle_ddaframe(k, dt, n))
            dda.append(r)
            log(f"  settle {n} discs k {k:g} ddaframe dt {dt:g}: {r['steps']} steps {r['rounds']} rounds "
                f"{r['wall_s']:.3f} s unbalanced {r['unbalanced']:.2e}")
        lmp = []
        # the full ladder on the 400-disc bed; on the 4,000-disc one its best dt and damping
        # there and their neighbours (each LAMMPS run there is up to a minute or two)
        ladder = ([(dtf, df) for dtf in (0.2, 0.5) for df in (0.5, 1.0, 2.0, 4.0)] if n <= 400
                  else [(0.5, 1.0), (0.5, 2.0)])
        for dtf, df in ladder:
            r = _median_run(lambda: settle_lammps(k, dtf, df, SETTLE_LAMMPS_MAX_STEPS, n))
            lmp.append(r)
            log(f"  settle {n} discs k {k:g} lammps dt {r['dt']:.3g} gamma x{df:g}: {r['steps']} steps "
                f"{r['wall_s']:.3f} s unbalanced {r['unbalanced']:.2e}")
        best_d = min((r for r in dda if r["settled"]), key=lambda r: r["wall_s"], default=None)
        best_l = min((r for r in lmp if r["settled"]), key=lambda r: r["wall_s"], default=None)
        out.append({"discs": n, "stiffness": k, "ddaframe": dda, "lammps": lmp, "best_ddaframe": best_d,
                    "best_lammps": best_l,
                    "ratio": best_d["wall_s"] / best_l["wall_s"] if best_d and best_l else None})
    return {"case": "settle", "tolerance": SETTLE_TOLERANCE, "runs": out,
            "description": "the benchmark's square-lattice bed (about 400 and 4,000 discs: 18 and 60 rows; no "
                           "rock, rigid discs, friction 0.5) from touching to rest under gravity"}


# ------------------------------------------------------------------ report


def _fmt_run(r: dict) -> str:
    if r["code"] == "lammps":
        return f"LAMMPS dt {r['dt']:g}"
    if r.get("tolerance") is not None:
        return f"{r['integrator']} tolerance {r['tolerance']:g}"
    return f"{r['integrator']} dt {r['dt']:g}"


def page(data: dict) -> str:
    lines = ["# Time to solution against an explicit DEM code", "",
             "Generated by `python -m ddaframe_validation.bench.solution --json docs/solution.json "
             "--doc docs/time-to-solution.md` (the same as `ddaframe bench --solution`), one thread; "
             "LAMMPS is the `lammps` wheel (`pip install \"lammps[mpi]\"`), GRANULAR package, on the "
             "same physics (validation/bench/lammps_scene.py says what is carried over).", "",
             __doc__.split("\n\n")[1].replace("\n", " "), ""]
    summary = ["| case | stated error | LAMMPS: run, wall s | ddaframe: run, wall s | ddaframe / LAMMPS |",
               "|---|---|---|---|---|"]
    detail = []
    for c in data["cases"]:
        if c["case"] == "settle":
            for s in c["runs"]:
                bl, bd = s["best_lammps"], s["best_ddaframe"]
                summary.append(
                    f"| settle, {s.get('discs', 400):,} discs, springs {s['stiffness']:g} (quasi-static) | out-of-balance force "
                    f"< {c['tolerance']:g} W | "
                    + (f"dt {bl['dt']:.3g}, fix viscous {bl['damping_factor']:g} x critical, "
                       f"{bl['steps']} steps, {bl['wall_s']:.3f}" if bl else "not settled")
                    + " | " + (f"shi dynamics 0, dt {bd['dt']:g}, {bd['steps']} step{'s' if bd['steps'] != 1 else ''} "
                               f"({bd['rounds']} rounds), {bd['wall_s']:.3f}" if bd else "not settled")
                    + " | " + (f"{s['ratio']:.2g}" if s["ratio"] else "-") + " |")
            continue
        bl, bd = c["best_lammps"], c["best_ddaframe"]
        summary.append(
            f"| {c['case']} | {100 * c['stated_error']:g} % | "
            + (f"{_fmt_run(bl)}, {bl['wall_s']:.2f}" if bl else "none within") + " | "
            + (f"{_fmt_run(bd)}, {bd['wall_s']:.2f}" if bd else "none within") + " | "
            + (f"{c['ratio']:.3g}" if c["ratio"] else "-") + " |")
        detail += [f"## {c['case']}", "", c["description"] + ".", "",
                   f"Reference: {c['reference']:.5g} (mean of LAMMPS at dt {c['reference_dts'][0]:g} "
                   f"and {c['reference_dts'][1]:g}; they differ by {100 * c['reference_spread']:.2g} %).", ""]
        if c.get("explicit_limits"):
            detail += [_limits_text(c), ""]
        repeated = [len(r["walls"]) for r in c["lammps"] + c["ddaframe"] if len(r.get("walls", ())) > 1]
        if repeated:
            detail += [f"Wall times of the runs under {DYNAMIC_REPEAT_BELOW:g} s: the median of "
                       f"{min(repeated)} repeats, the case's runs made in turn (every repeat's time is "
                       "in the JSON, `walls`).", ""]
        detail += ["| run | steps | rounds / step | wall s | value | error |", "|---|---|---|---|---|---|"]
        for r in c["lammps"] + c["ddaframe"]:
            val = "stopped" if r["value"] is None else f"{r['value']:.5g}"
            err = "-" if r.get("error") is None else f"{100 * r['error']:+.2f} %"
            rounds = f"{r['rounds_per_step']:.2f}" if "rounds_per_step" in r else "-"
            detail.append(f"| {_fmt_run(r)} | {r['steps']} | {rounds} | {r['wall_s']:.2f} | {val} | {err} |")
        detail.append("")
        note = CASES[c["case"]].note if c["case"] in CASES else ""
        if note:
            detail += [note, ""]
        still = [r for r in c["ddaframe"] if r["value"] is not None
                 and abs(r["value"]) < STANDING * abs(c["reference"])]
        if still:
            mean = ", ".join(f"{1e3 * _mean_step(c, r):.2g} ms" for r in still)
            detail += [", ".join(_fmt_run(r) for r in still) + " ended with the column (nearly) standing "
                       f"(its discs moved by less than {100 * STANDING:g} % of the reference; mean step {mean}), "
                       "where the finer runs collapse. A square lattice of frictional discs can stand: "
                       "what sets this one off is a disturbance, and the damped longer steps evidently "
                       "remove it (the settling's stress waves are the likely candidate). The error "
                       "estimate, which is local to each step, cannot tell that the trajectory hangs "
                       "on it.", ""]
    for c in data["cases"]:
        if c["case"] != "settle":
            continue
        repeats = {len(r["walls"]) if "walls" in r else 1 for s in c["runs"] for r in s["ddaframe"] + s["lammps"]}
        timing = ([f"Wall times: the median of {min(repeats)} repeats of each run, for both codes "
                   "(every repeat's time is in the JSON, `walls`).", ""] if min(repeats) > 1 else [])
        detail += ["## settle (quasi-static)", "", c["description"] + ".", ""] + timing + [
                   "| discs | springs | run | steps | wall s | largest out-of-balance force / W |",
                   "|---|---|---|---|---|---|"]
        for s in c["runs"]:
            for r in s["ddaframe"]:
                state = (f"{r['unbalanced']:.2e}" if not r.get("stopped")
                         else f"stopped at step {r['steps'] + 1}: " + r["stopped"].split(": ", 1)[-1].split(";")[0])
                detail.append(f"| {s.get('discs', 400):,} | {s['stiffness']:g} | ddaframe shi dynamics 0 dt {r['dt']:g} "
                              f"({r['rounds']} rounds) | {r['steps']} | {r['wall_s']:.3f} | {state} |")
            for r in s["lammps"]:
                detail.append(f"| {s.get('discs', 400):,} | {s['stiffness']:g} | LAMMPS dt {r['dt']:.3g}, fix viscous "
                              f"{r['damping_factor']:g} x critical | {r['steps']} | {r['wall_s']:.3f} | "
                              f"{r['unbalanced']:.2e} |")
        detail += ["", "The 4,000-disc bed is measured with springs 1e8 only. With springs 1e4 its 60-row "
                   "lattice did not come to rest in LAMMPS (still 104 W out of balance after 200,000 steps, "
                   "159 s, at 1 x critical damping), and ddaframe at dt 0.1 stopped on a penetration check "
                   "at step 31 (at dt 1 it settles in 2 steps); probably the tall soft lattice is not a "
                   "stable equilibrium. This was not examined further.", ""]
    return "\n".join(lines + summary + [""] + _verdict(data) + [""] + detail)


def _mean_step(case: dict, r: dict) -> float:
    """A run's dt, or its mean step (error-controlled)."""
    return r["dt"] if r.get("tolerance") is None else CASES[case["case"]].end / r["steps"]


def _limits_text(c: dict) -> str:
    """The case's explicit limits (``lammps_scene.explicit_limits``) and where the runs are."""
    lim = c["explicit_limits"]
    frozen = lim["frozen"]
    text = (f"Explicit limit 2 / omega_max (`ddaframe.spectrum.critical_time_step` of the initial state, "
            f"every candidate pair closed and every stick spring sticking): {frozen:.3g} s for LAMMPS's "
            f"model of the scene (rigid discs, the fixed-spring discs frozen), which is the contacts' "
            f"limit, and {lim['scene']:.3g} s for the scene as ddaframe runs it (its fixed springs and "
            "its discs' strain modes are among its modes).")
    above = [r["dt"] for r in c["lammps"] if r["dt"] > frozen]
    if above:
        text += (" LAMMPS's runs at dt " + ", ".join(f"{dt:g}" for dt in above)
                 + " are above the contacts' limit (they finished: LAMMPS checks no energy).")
    for who, r in (("LAMMPS", c["best_lammps"]), ("ddaframe", c["best_ddaframe"])):
        if r:
            step = _mean_step(c, r)
            kind = "dt" if r.get("tolerance") is None else "mean step"
            text += (f" {who}'s cheapest run within the error: {kind} {step:.3g} s, "
                     f"{step / frozen:.2g} times the contacts' limit.")
    return text


def _num(x: float) -> str:
    """Two significant digits, without an exponent below 10,000."""
    return f"{x:.2g}" if abs(x) < 100 else f"{round(x, -1):.0f}"


def _step_costs(data: dict) -> dict:
    """Ranges over the dynamic cases' runs: a LAMMPS step (us), a ddaframe open-close round
    (ms), a ddaframe step over a LAMMPS step (the median runs of each case), and the mean
    step of ddaframe's cheapest run within the error over LAMMPS's (cases both reach)."""
    lammps_step, rounds, step_ratio, dt_ratio = [], [], [], []
    for c in data["cases"]:
        if c["case"] == "settle":
            continue
        lmp = [r["wall_s"] / r["steps"] for r in c["lammps"] if r["steps"]]
        dda = [r["wall_s"] / r["steps"] for r in c["ddaframe"] if r["steps"]]
        lammps_step += lmp
        rounds += [r["wall_s"] / (r["steps"] * r["rounds_per_step"]) for r in c["ddaframe"]
                   if r["steps"] and r["rounds_per_step"]]
        if lmp and dda:
            step_ratio.append(float(np.median(dda) / np.median(lmp)))
        bd, bl = c.get("best_ddaframe"), c.get("best_lammps")
        if bd and bl:
            end = bl["steps"] * bl["dt"]
            dt_ratio.append(end / bd["steps"] / bl["dt"])

    def span(v, scale=1.0):
        return (min(v) * scale, max(v) * scale) if v else (math.nan, math.nan)
    return {"lammps_step_us": span(lammps_step, 1e6), "round_ms": span(rounds, 1e3),
            "step_ratio": span(step_ratio), "dt_ratio": span(dt_ratio)}


def _verdict(data: dict) -> list[str]:
    """What the table says, in words, from its own numbers (so it stays true when the page
    is regenerated)."""
    faster, slower = [], []
    for c in data["cases"]:
        pairs = ([(f"settle, {s.get('discs', 400):,} discs, springs {s['stiffness']:g}", s["ratio"]) for s in c["runs"]]
                 if c["case"] == "settle" else [(c["case"], c["ratio"])])
        for name, ratio in pairs:
            if ratio is None:
                slower.append(f"{name} (ddaframe did not reach the error on its ladder)")
            elif ratio > 1.0:
                slower.append(f"{name} ({ratio:.3g} times LAMMPS's time)")
            else:
                faster.append(f"{name} ({1.0 / ratio:.3g} times faster than LAMMPS)")
    out = ["## Where the explicit code is the better tool", ""]
    if slower:
        cost = _step_costs(data)
        out.append("LAMMPS reaches the stated error first on: " + "; ".join(slower) + ". "
                   "On these scenes an explicit DEM code is the better tool. Why the implicit step "
                   f"does not pay here (the dynamic cases' runs above): a LAMMPS step of these "
                   f"400-500 particles costs {cost['lammps_step_us'][0]:.2g} to "
                   f"{cost['lammps_step_us'][1]:.2g} us, a ddaframe open-close round "
                   f"{cost['round_ms'][0]:.2g} to {cost['round_ms'][1]:.2g} ms (assembly, a sparse "
                   "factorisation or a cg solve, judging the contacts; under `conserving` also its "
                   "Newton iterations), and a stiff step needs several rounds "
                   "(the rounds / step column), so a ddaframe step costs "
                   f"{_num(cost['step_ratio'][0])} to {_num(cost['step_ratio'][1])} LAMMPS steps "
                   "while the accuracy asked for allows ddaframe steps (its cheapest run within the "
                   f"error) only {_num(cost['dt_ratio'][0])} to {_num(cost['dt_ratio'][1])} times as "
                   "long as LAMMPS's (its cheapest run within it).")
    if faster:
        out += ["", "ddaframe reaches it first on: " + "; ".join(faster) + "."]
    out += ["", "The quasi-static settling is the classic job of DDA: one implicit step with a large dt "
            "is one relaxation step towards static equilibrium, whatever the contact stiffness. The first "
            "trial of a step closes the contacts that touch, for the normal law only (docs/formulation.md "
            "§6.2), so the weight of a touching bed reaches its floor in the first solve; without that it "
            "moved one row further down per round (a bed of N rows needed N + 1 rounds). LAMMPS, with its "
            "damping set near the critical value of the bed's slowest mode (the best of the ladder, which "
            "a user would have to find), needs a number of steps that does not depend on the stiffness "
            "but grows with the number of rows: "]
    rows = []
    for c in data["cases"]:
        if c["case"] != "settle":
            continue
        for s in c["runs"]:
            bl, bd = s["best_lammps"], s["best_ddaframe"]
            if bl and bd:
                rows.append(f"{s.get('discs', 400):,} discs, springs {s['stiffness']:g}: LAMMPS {bl['steps']} "
                            f"steps, ddaframe {bd['steps']} step{'s' if bd['steps'] != 1 else ''} and "
                            f"{bd['rounds']} rounds")
    out[-1] += "; ".join(rows) + "."
    spread = []
    for c in data["cases"]:
        if c["case"] == "settle":
            for s in c["runs"]:
                done = [r for r in s["ddaframe"] if r["settled"]]
                if len(done) > 1:
                    lo, hi = min(done, key=lambda r: r["wall_s"]), max(done, key=lambda r: r["wall_s"])
                    spread.append(f"{s.get('discs', 400):,} discs, springs {s['stiffness']:g}: dt {lo['dt']:g} "
                                  f"{lo['wall_s'] * 1e3:.2g} ms ({lo['rounds']} rounds), dt {hi['dt']:g} "
                                  f"{hi['wall_s'] * 1e3:.2g} ms ({hi['rounds']} rounds)")
    if spread:
        out[-1] += (" ddaframe's ladder of dt is its counterpart of LAMMPS's ladder of damping: a step leaves "
                    "the out-of-balance force of its inertia spring, 2 m d / dt^2 for the step's displacement "
                    "d (docs/walls.md), so a short step leaves the bed further from rest and a long one "
                    "nearer, but its rounds do not fall steadily with dt (a second step's small motions "
                    "move contacts near their friction limit or the closing band, and they may take "
                    "several rounds), so the cheapest and the dearest dt that settle differ: "
                    + "; ".join(spread) + ". A larger dt is no risk to a touching bed; a disc "
                    "that touches nothing would fall g dt^2 / 2 in one step.")
    return out


def main(argv=None) -> int:
    from ddaframe.cli import Parser      # (one-line errors, as the other commands)
    p = Parser(prog="ddaframe bench --solution", error_prefix="ddaframe bench --solution", description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default="settle,rockfall_stiff,column_soft,column_stiff")
    p.add_argument("--quick", action="store_true", help="fewer runs per case (a smoke test)")
    p.add_argument("--json", metavar="FILE")
    p.add_argument("--doc", metavar="FILE")
    p.add_argument("--from-json", metavar="FILE", help="do not measure: build --doc from this JSON")
    a = p.parse_args(argv)
    names = [c.strip() for c in a.cases.split(",") if c.strip()]
    bad = [c for c in names if c not in CASES and c != "settle"]
    if bad:
        print(f"ddaframe bench --solution: error: --cases: unknown {bad[0]!r}; allowed: settle, "
              f"{', '.join(CASES)}", file=sys.stderr)
        return 2
    if a.from_json:
        data = json.loads(Path(a.from_json).read_text())
    else:
        # one thread: LAMMPS (in this process) and OpenMP read these when they start; the
        # kernels are told directly (numpy's OpenBLAS read its variable at import)
        for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
            os.environ.setdefault(var, "1")
        from ddaframe import kernels
        kernels.set_threads(1)
        from .lammps_baseline import _lammps
        _lammps()
        _warm_up()
        log = lambda s: print(s, flush=True)       # noqa: E731
        cases = []
        for name in names:
            log(f"{name}:")
            cases.append(settle_case(a.quick, log) if name == "settle" else dynamic_case(CASES[name], a.quick, log))
        data = {"cases": cases}
    if a.json:
        Path(a.json).write_text(json.dumps(data, indent=1) + "\n")
    text = page(data)
    if a.doc:
        Path(a.doc).write_text(text)
    else:
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
