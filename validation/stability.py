"""Stability campaign: where each integrator finishes a run and where it stops.

    python -m ddaframe_validation.stability --json validation/stability.json \\
        --doc docs/stability.md --figures docs/figures [--jobs 2] [--family map ...]
    python -m ddaframe_validation.stability --from-json validation/stability.json \\
        --doc docs/stability.md --figures docs/figures      # page and figures only

Every run is a small scene (4 to 25 discs) run with one integrator (``shi``,
``trapezoidal`` or the explicit ``central_difference``) at one time step, under the
default health thresholds of the scene schema (nothing is tuned here). A run *finishes*
when it completes its steps; it *stops* when a health monitor raises ``HealthStop``
(the message says which check and why). A run is *stable* when it finished with finite
state, energy growth and penetration below the default thresholds.

Families (``FAMILIES``), one section each in docs/stability.md:

* ``map``: contact stiffness kp / E x dt for all three integrators (the stability map);
* ``limit``, ``limit_long``: the map's column at dt = f x dt_crit, f from 0.25 to 2,
  over 300 and 3000 steps (where the explicit scheme stops);
* ``contrast``: a miniature of the paper's rock fall with the lining's E from 1 to 1e6 x
  the sand's;
* ``impact``: impact speed 1-100 m/s x contact stiffness;
* ``radius``: small discs (r = R / 1 ... R / 100) falling on a big fixed disc;
* ``poisson``: the paper's 1D wave with nu from -0.9 to 0.49;
* ``mass``: a column of alternating heavy and light discs, density ratio 1-1e6.

This module holds the scenes, the families, one run (``run_case``) and the campaign
(``plan``, ``run_campaign``, the JSON). The page is written from the JSON by
``ddaframe_validation.stability_report.build_doc`` and the figures by
``ddaframe_validation.stability_plots.write_figures``.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import time
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ddaframe import HealthStop, Model, NumericalError, spectrum
from ddaframe.scene.schema import ContactDetection, Health, Solver

from . import scenes

INTEGRATORS = ("shi", "trapezoidal", "generalized_alpha", "conserving", "central_difference")
#: the schema's health thresholds, used unchanged by every run of the campaign
DEFAULTS = Health().model_dump()

# materials of the paper's Table 4 (t/m^3, kN/m^2)
SAND = {"density": 1.8, "young": 1.0e4, "poisson": 0.35}
ROCK = {"density": 2.0, "young": 1.0e6, "poisson": 0.25}
LINING = {"density": 2.5, "young": 3.0e6, "poisson": 0.20}
R = 0.05            # the paper's sand disc radius
G = [0.0, -9.8]


# ------------------------------------------------------------------------- scenes

def map_scene(stiffness_ratio: float) -> dict:
    """A column of four sand discs (r = 0.05) under gravity on a base disc tied to its
    centre by a fixed spring; the top disc moves down at 1 m/s; frictionless.
    kp = stiffness_ratio x E (E = 1e4, the paper's sand); the base spring has kp too, so
    that the whole column scales with the contact."""
    kp = stiffness_ratio * SAND["young"]
    discs = [{"center": [0.0, 2 * R * k], "radius": R, "material": "sand"} for k in range(5)]
    discs[-1]["velocity"] = [0.0, -1.0]
    return {"time": {"dt": 1e-4, "steps": 1}, "gravity": G, "materials": {"sand": dict(SAND)},
            "discs": discs, "contact": {"normal": {"stiffness": kp}},
            "fixed_springs": [{"disc": 0, "stiffness": kp}]}


def contrast_scene(contrast: float) -> dict:
    """The paper's rock fall in miniature: a lining row of 8 discs (r = 0.05, fixed springs
    1e6 at their centres), two rows of 8 sand discs (edge discs on fixed springs), a rock
    of r = 0.15 at 10 m/s touching the top row; kp = 1e4, the paper's shear law (mu = 0.5),
    gravity. The lining's E is `contrast` x the sand's (the paper: 3e6 / 1e4 = 300)."""
    n = 8
    x0 = -R * (n - 1)
    top = 2 * 2 * R
    rock_r = 0.15
    rock_y = top + math.sqrt((R + rock_r) ** 2 - R ** 2)
    lining = dict(LINING, young=contrast * SAND["young"])
    edges = [n, 2 * n - 1, 2 * n, 3 * n - 1]
    return {"time": {"dt": 1e-4, "steps": 1}, "gravity": G,
            "materials": {"sand": dict(SAND), "lining": lining, "rock": dict(ROCK)},
            "discs": [{"row": {"start": [x0, 0.0], "count": n, "radius": R, "material": "lining",
                               "group": "lining"}},
                      {"square_lattice": {"origin": [x0, 2 * R], "rows": 2, "columns": n, "radius": R,
                                          "material": "sand", "group": "sand"}},
                      {"center": [0.0, rock_y], "radius": rock_r, "material": "rock",
                       "velocity": [0.0, -10.0], "group": "rock"}],
            "contact": {"normal": {"stiffness": 1.0e4}, "shear": {"law": "shear_contact", "friction": 0.5}},
            "fixed_springs": [{"group": "lining", "stiffness": 1.0e6},
                              {"discs": edges, "stiffness": 1.0e6}]}


def impact_scene(speed: float, stiffness_ratio: float) -> dict:
    """A rock disc (r = 0.05, E = 1e6) at `speed` hits a free row of four touching sand
    discs head on; no gravity, frictionless; kp = stiffness_ratio x the sand's E."""
    discs = [{"center": [0.0, 0.0], "radius": R, "material": "rock", "velocity": [speed, 0.0]},
             {"row": {"start": [2 * R, 0.0], "count": 4, "radius": R, "material": "sand"}}]
    return {"time": {"dt": 1e-4, "steps": 1}, "materials": {"sand": dict(SAND), "rock": dict(ROCK)},
            "discs": discs, "contact": {"normal": {"stiffness": stiffness_ratio * SAND["young"]}}}


def radius_scene(ratio: float) -> dict:
    """Three small sand discs of r = 0.5 / ratio, stacked on a big fixed sand disc of
    R = 0.5 (springs 1e6 at its centre and at its edge), the column 10 degrees off the top
    so that it slides and rolls; gravity; the top small disc moves down at 1 m/s; kp = 1e4,
    the paper's shear law (mu = 0.5)."""
    big, r = 0.5, 0.5 / ratio
    a = math.radians(10.0)
    c = np.array([math.sin(a), math.cos(a)]) * (big + r)
    discs = [{"center": [0.0, 0.0], "radius": big, "material": "sand"}]
    discs += [{"center": [float(c[0]), float(c[1] + 2 * r * k)], "radius": r, "material": "sand"}
              for k in range(3)]
    discs[-1]["velocity"] = [0.0, -1.0]
    return {"time": {"dt": 1e-4, "steps": 1}, "gravity": G, "materials": {"sand": dict(SAND)},
            "discs": discs,
            "contact": {"normal": {"stiffness": 1.0e4}, "shear": {"law": "shear_contact", "friction": 0.5}},
            "fixed_springs": [{"disc": 0, "stiffness": 1.0e6},
                              {"disc": 0, "stiffness": 1.0e6, "point": [big, 0.0]}]}


def poisson_scene(poisson: float) -> dict:
    """The paper's 1D wave (validation/scenes/wave_1d.yaml: impact disc at 3 m/s on a row
    of 11 discs, r = 0.5, kp = 1e4) with nu of both materials set to `poisson`."""
    base = scenes.load("wave_1d")
    base.pop("probes", None)
    return scenes.changed(base, {"materials.impactor.poisson": poisson, "materials.medium.poisson": poisson})


def mass_scene(density_ratio: float) -> dict:
    """A column on a base disc (fixed spring 1e6): light, heavy, light, heavy discs
    (r = 0.05; heavy: the paper's rock, light: rock with density / `density_ratio`),
    the top one moving down at 1 m/s; gravity, frictionless, kp = 1e4."""
    light = dict(ROCK, density=ROCK["density"] / density_ratio)
    kinds = ["rock", "light", "rock", "light", "rock"]
    discs = [{"center": [0.0, 2 * R * k], "radius": R, "material": m} for k, m in enumerate(kinds)]
    discs[-1]["velocity"] = [0.0, -1.0]
    return {"time": {"dt": 1e-4, "steps": 1}, "gravity": G,
            "materials": {"rock": dict(ROCK), "light": light}, "discs": discs,
            "contact": {"normal": {"stiffness": 1.0e4}},
            "fixed_springs": [{"disc": 0, "stiffness": 1.0e6}]}


# ----------------------------------------------------------------------- families

@dataclass(frozen=True)
class Family:
    title: str
    build: object                   # **params -> scene dict
    grid: dict                      # parameter -> values
    dts: tuple
    end: float                      # physical time of a run (s); steps = min(end / dt, max_steps)
    max_steps: int
    labels: dict = field(default_factory=dict)     # parameter -> column label
    #: when given, the time steps are these multiples of each case's dt_crit (``dts`` unused)
    dt_factors: tuple | None = None

    def steps(self, dt: float) -> int:
        if math.isinf(self.end):
            return self.max_steps
        return max(1, min(self.max_steps, int(round(self.end / dt))))

    def cases(self) -> list[dict]:
        combos = [{}]
        for k, values in self.grid.items():
            combos = [dict(c, **{k: v}) for c in combos for v in values]
        return combos


KP = {"stiffness_ratio": "kp / E"}
FAMILIES = {
    "map": Family("Contact stiffness x time step (stability map)", map_scene,
                  {"stiffness_ratio": (1e0, 1e2, 1e4, 1e6, 1e8, 1e10, 1e12)},
                  (1e-6, 1e-5, 1e-4, 1e-3, 1e-2), math.inf, 300, KP),
    "limit": Family("Explicit limit: dt just below and above 2 / omega_max (column of the map)", map_scene,
                    {"stiffness_ratio": (1e0, 1e4, 1e8)}, (), math.inf, 300, KP,
                    dt_factors=(0.5, 0.9, 0.98, 1.02, 1.1, 2.0)),
    "limit_long": Family("Explicit limit over longer runs (3000 steps)", map_scene,
                         {"stiffness_ratio": (1e0, 1e4)}, (), math.inf, 3000, KP,
                         dt_factors=(0.25, 0.5, 0.9)),
    "contrast": Family("Stiffness contrast between materials (lining against sand)", contrast_scene,
                       {"contrast": (1.0, 3e2, 1e4, 1e6)}, (1e-4, 1e-5), 0.01, 400,
                       {"contrast": "E_lining / E_sand"}),
    "impact": Family("Impact speed", impact_scene,
                     {"speed": (1.0, 10.0, 30.0, 100.0), "stiffness_ratio": (1e0, 1e2, 1e4)},
                     (1e-3, 1e-4, 1e-5), 0.005, 500, {"speed": "v (m/s)", **KP}),
    "radius": Family("Radius ratio", radius_scene, {"ratio": (1.0, 10.0, 30.0, 100.0)},
                     (1e-3, 1e-4, 1e-5), 0.02, 500, {"ratio": "R / r"}),
    "poisson": Family("Poisson's ratio", poisson_scene,
                      {"poisson": (-0.9, -0.5, 0.0, 0.3, 0.45, 0.49)}, (1e-4, 1e-3, 3e-3), 0.1, 400,
                      {"poisson": "nu"}),
    "mass": Family("Heavy and very light discs together", mass_scene,
                   {"density_ratio": (1.0, 1e2, 1e4, 1e6)}, (1e-4, 1e-5, 1e-6), 0.01, 500,
                   {"density_ratio": "rho_heavy / rho_light"}),
}


def _family(name: str) -> Family:
    try:
        return FAMILIES[name]
    except KeyError:
        raise ValueError(f"family: unknown {name!r}; allowed: {', '.join(FAMILIES)}") from None


def scene(family: str, integrator: str = "shi", dt: float = 1e-4, steps: int | None = None,
          health: dict | None = None, **params) -> dict:
    """The scene dict of one run: the family's scene with integrator, dt, steps (default:
    the family's) and, if given, health settings changed from the defaults."""
    fam = _family(family)
    out = fam.build(**params)
    out["integrator"] = integrator
    out["time"] = {"dt": float(dt), "steps": fam.steps(dt) if steps is None else int(steps)}
    if health:
        out["health"] = dict(health)
    return out


def dts(family: str, **params) -> list[float]:
    """The time steps a family runs for one parameter set."""
    fam = _family(family)
    if fam.dt_factors is None:
        return list(fam.dts)
    crit = spectrum.critical_time_step(scenes.model(scene(family, "shi", 1e-4, 1, **params)))
    return [float(f * crit) for f in fam.dt_factors]


# ---------------------------------------------------------------------------- run

def _finite(x) -> float | None:
    return float(x) if x is not None and math.isfinite(x) else None


def estimates(model: Model) -> dict:
    """Condition of the system the integrator solves, omega_max and dt_crit = 2 / omega_max
    at the model's current (initial) state, touching contacts closed."""
    omega = spectrum.max_frequency(model)
    if model.integrator.explicit:
        cond = spectrum.mass_condition(model)
    else:
        cond = spectrum.condition_estimate(spectrum.step_matrix(model))
    return {"condition": cond, "omega_max": omega, "dt_crit": 2.0 / omega if omega > 0 else math.inf}


class _Watch:
    """The step callback: health values of every accepted step, reduced over the run."""

    def __init__(self, model: Model):
        self.closed = [model.last_stats.closed]
        self.growth, self.iters = [], []
        self.pen = self.disp = self.residual = self.backward = 0.0
        self.cap = self.cuts = 0

    def __call__(self, model: Model) -> None:
        s = model.last_stats
        self.closed.append(s.closed)
        self.growth.append(s.energy_growth)
        self.iters.append(s.contact_iterations)
        self.pen = max(self.pen, s.penetration_ratio)
        self.disp = max(self.disp, s.displacement_ratio)
        self.residual = max(self.residual, s.residual)
        self.backward = max(self.backward, s.backward_error)
        self.cap += int(not s.converged)
        self.cuts += s.cuts


def run_case(family: str, integrator: str, dt: float, steps: int | None = None,
             health: dict | None = None, *, diagnose: bool = True, **params) -> dict:
    """Run one case to its end or to a ``HealthStop``; the record of what happened.

    ``steps`` (default: the family's) and ``health`` (changes to the schema's defaults)
    go into the scene; ``params`` are the family's scene parameters.

    Keys: family, integrator, dt, steps (planned), steps_done, params, discs, finished,
    stable, check / message / stop_step / stop_value (None when finished), nan,
    max_energy_growth ((total - total0) / largest energy seen, largest over the accepted
    steps and, for an energy stop, the failing one), final_energy_growth,
    max_penetration_ratio, max_displacement_ratio, max_contact_iterations,
    mean_contact_iterations, iteration_cap_steps, max_residual (relative residual) and
    max_backward_error of the linear solves (0 for the explicit scheme), cuts (step cuts
    of the accepted steps), condition, omega_max, dt_crit, dt_over_crit, closed_changes
    (steps in which the number of closed contacts changed), energy_end (for a stopped run,
    the energies at the last good state, kinetic energy split into translation, rotation
    and strain rate), energy_diagnosis (with ``diagnose``, for an energy-growth stop: see
    ``energy_diagnosis``), wall_s (building and running the model; the spectral estimates
    and the diagnosis are not timed).
    """
    data = scene(family, integrator, dt, steps, health, **params)
    t0 = time.perf_counter()
    model = scenes.model(data)
    build = time.perf_counter() - t0
    est = estimates(model)
    n = data["time"]["steps"]
    watch = _Watch(model)
    stop = None
    t0 = time.perf_counter()
    try:
        model.run(n, callback=watch)
    except HealthStop as exc:
        stop = exc
    except NumericalError as exc:         # not expected: HealthStop covers solver failures
        stop = HealthStop(str(exc), step=model.step_count + 1, check="error")
    wall = build + time.perf_counter() - t0
    finished = stop is None
    check = None if finished else stop.check
    s = model.state
    nan = not all(np.all(np.isfinite(a)) for a in (s.position, s.rate, s.strain))
    growth = max(watch.growth, default=None)
    if check == "energy_growth" and math.isfinite(stop.value):
        growth = max(growth if growth is not None else -math.inf, stop.value)
    pen = watch.pen
    if check == "penetration_ratio":
        pen = max(pen, stop.value)
    elif model.step_count == 0:
        pen = None                        # stopped in the first step: no accepted step to measure
    solves = model.step_count > 0
    stable = (finished and not nan and (growth or 0.0) <= DEFAULTS["max_energy_growth"]
              and (pen or 0.0) <= DEFAULTS["max_penetration_ratio"])
    return {
        "family": family, "integrator": integrator, "dt": float(dt), "steps": n,
        "steps_done": model.step_count, "params": {k: float(v) for k, v in params.items()},
        "discs": s.count, "finished": finished, "stable": bool(stable), "check": check,
        "message": None if finished else str(stop), "stop_step": None if finished else int(stop.step),
        "stop_value": None if finished else _finite(stop.value), "nan": bool(nan),
        "max_energy_growth": _finite(growth),
        "final_energy_growth": _finite(watch.growth[-1]) if watch.growth else 0.0,
        "max_penetration_ratio": _finite(pen),
        "max_displacement_ratio": _finite(watch.disp) if solves else None,
        "max_contact_iterations": max(watch.iters, default=None),
        "mean_contact_iterations": float(np.mean(watch.iters)) if watch.iters else None,
        "iteration_cap_steps": watch.cap,
        "max_residual": _finite(watch.residual) if solves else None,
        "max_backward_error": _finite(watch.backward) if solves else None,
        "cuts": watch.cuts,
        "condition": _finite(est["condition"]), "omega_max": _finite(est["omega_max"]),
        "dt_crit": _finite(est["dt_crit"]),
        "dt_over_crit": _finite(dt / est["dt_crit"]) if est["dt_crit"] else None,
        "closed_changes": int(np.count_nonzero(np.diff(watch.closed[1:]))),
        "energy_end": None if finished else energy_split(model),
        "energy_diagnosis": energy_diagnosis(data, stop.step) if diagnose and check == "energy_growth" else None,
        "wall_s": wall,
    }


def energy_split(model: Model) -> dict:
    """The model's energies, its kinetic energy split into translation, rotation and strain rate."""
    s = model.state
    k = 0.5 * s.mass_diagonal() * s.rate ** 2
    e = model.energy()
    return {"kinetic_translation": float(k[:, :2].sum()), "kinetic_rotation": float(k[:, 2].sum()),
            "kinetic_strain": float(k[:, 3].sum()), "strain": e["strain"], "contact": e["contact"],
            "spring": e["spring"], "gravity": e["gravity"], "total": e["total"]}


def _closed_pairs(model: Model) -> set:
    c = model.contacts
    return {tuple(int(x) for x in p) for p, st in zip(c.pairs, c.state) if st != "open"}


def energy_diagnosis(data: dict, stop_step: int) -> dict:
    """For an energy-growth stop: the run again without the energy check up to the failing
    step; the contacts that opened and closed in that step and where the energy went
    (``energy_split`` after minus before)."""
    quiet = dict(data, health=dict(data.get("health", {}), max_energy_growth=None))
    model = scenes.model(quiet)
    try:
        model.run(int(stop_step) - 1)
        before, e0 = _closed_pairs(model), energy_split(model)
        model.step()
    except HealthStop:
        return {"reproduced": False}
    after, e1 = _closed_pairs(model), energy_split(model)
    return {"reproduced": True, "opened": len(before - after), "closed": len(after - before),
            "energy_change": {k: e1[k] - e0[k] for k in e0}}


# ----------------------------------------------------------------------- campaign

def plan(families=None) -> list[tuple]:
    """(family, integrator, dt, params) of every run of the campaign, in table order."""
    out = []
    for name in families or FAMILIES:
        for params in _family(name).cases():
            for dt in dts(name, **params):
                out += [(name, integ, dt, params) for integ in INTEGRATORS]
    return out


def _run_planned(job) -> dict:
    name, integ, dt, params = job
    return run_case(name, integ, dt, **params)


#: what is tried on every run of an implicit scheme that stopped: (name, applies to the
#: stopped record, changes to run_case's arguments); dt / 10 keeps the physical time
REMEDIES = (
    ("step_cuts = 4", lambda r: True, lambda job: {"health": {"step_cuts": 4}}),
    ("dt / 10", lambda r: True,
     lambda job: {"dt": job[2] / 10.0, "steps": min(10 * _family(job[0]).steps(job[2]), 3000)}),
    ("kp x 100", lambda r: r["check"] == "penetration_ratio" and "stiffness_ratio" in r["params"],
     lambda job: {"params": {"stiffness_ratio": 100.0 * job[3]["stiffness_ratio"]}}),
)


def _remedy(args) -> dict:
    job, k, stopped = args
    fam, integ, dt, params = job
    name, _, change = REMEDIES[k]
    change = change(job)
    params = dict(params, **change.pop("params", {}))
    rec = run_case(fam, integ, change.pop("dt", dt), diagnose=False, **change, **params)
    rec.update(remedy=name, of_dt=dt, of_params={key: float(v) for key, v in job[3].items()},
               of_check=stopped["check"], of_stop_step=stopped["stop_step"])
    return rec


def run_campaign(families=None, jobs: int = 1, progress=None, remedies: bool = True) -> dict:
    """All runs (and the remedies of the implicit schemes' stops); the JSON's content."""
    say = progress or (lambda msg: None)
    todo = plan(families)
    t0 = time.perf_counter()
    runs = _map(_run_planned, todo, jobs, say, "run")
    fixes = []
    if remedies:
        again = [(job, k, r) for job, r in zip(todo, runs) if r["integrator"] != "central_difference"
                 and not r["stable"] for k, (_, applies, _) in enumerate(REMEDIES) if applies(r)]
        fixes = _map(_remedy, again, jobs, say, "remedy")
    return {"generated_by": "python -m ddaframe_validation.stability", "jobs": jobs,
            "wall_s": time.perf_counter() - t0, "health_defaults": DEFAULTS,
            "iteration_cap": ContactDetection().max_iterations, "solver": Solver().name,
            "integrators": list(INTEGRATORS), "remedy_names": [name for name, _, _ in REMEDIES],
            "families": {k: _family_meta(k) for k in (families or FAMILIES)},
            "runs": runs, "remedies": fixes}


def _map(fn, items, jobs: int, say, what: str) -> list:
    out = []
    with ProcessPoolExecutor(max_workers=jobs) if jobs > 1 else nullcontext() as pool:
        for rec in (pool.map(fn, items, chunksize=1) if pool else map(fn, items)):
            out.append(rec)
            say(f"{what} {len(out)}/{len(items)}: {_tag(rec)}")
    return out


def _tag(r: dict) -> str:
    p = ", ".join(f"{k}={v:g}" for k, v in r["params"].items())
    res = "ok" if r["stable"] else f"stop {r['check']} @ {r['stop_step']}"
    return f"{r['family']} {p} {r['integrator']} dt={r['dt']:g}: {res} ({r['wall_s']:.2f} s)"


def _family_meta(name: str) -> dict:
    fam = _family(name)
    return {"title": fam.title, "grid": {k: list(v) for k, v in fam.grid.items()}, "dts": list(fam.dts),
            "dt_factors": None if fam.dt_factors is None else list(fam.dt_factors),
            "end": None if math.isinf(fam.end) else fam.end, "max_steps": fam.max_steps,
            "labels": fam.labels, "description": " ".join(fam.build.__doc__.split())}


def explicit_limit_curve(ratios=None) -> dict:
    """dt_crit = 2 / omega_max of the map scene over a fine grid of kp / E."""
    ratios = np.logspace(-1, 13, 57) if ratios is None else np.asarray(ratios, float)
    crit = [spectrum.critical_time_step(scenes.model(scene("map", "central_difference", 1e-4, 1,
                                                           stiffness_ratio=float(k))))
            for k in ratios]
    return {"stiffness_ratio": [float(x) for x in ratios], "dt_crit": crit}


# --------------------------------------------------------------------------- JSON

def _rounded(x, digits: int = 6):
    """Floats to ``digits`` significant digits, recursively (the JSON stays small)."""
    if isinstance(x, float):
        return float(f"{x:.{digits}g}") if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: _rounded(v, digits) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_rounded(v, digits) for v in x]
    return x


def dumps(data: dict) -> str:
    """The JSON text (floats to 6 significant digits): top-level keys one a line, every run
    record on a line of its own."""
    parts = []
    for key, value in _rounded(data).items():
        if isinstance(value, list) and value and isinstance(value[0], dict):
            body = ",\n".join("  " + json.dumps(x) for x in value)
            parts.append(f" {json.dumps(key)}: [\n{body}\n ]")
        else:
            parts.append(f" {json.dumps(key)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(parts) + "\n}\n"


def main(argv=None) -> int:
    from . import stability_plots, stability_report

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", help="write the campaign's records here")
    ap.add_argument("--from-json", help="read the records from here instead of running")
    ap.add_argument("--doc", help="write the page (markdown) here")
    ap.add_argument("--figures", help="write the figures into this directory")
    ap.add_argument("--family", action="append", choices=list(FAMILIES), help="run only these families")
    ap.add_argument("--jobs", type=int, default=1, help="processes (default 1)")
    ap.add_argument("--no-remedies", action="store_true", help="skip the reruns of stopped implicit runs")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    say = (lambda msg: None) if args.quiet else (lambda msg: print(msg, flush=True))
    t0 = time.perf_counter()
    if args.from_json:
        data = json.loads(Path(args.from_json).read_text())
    else:
        data = run_campaign(args.family, args.jobs, say, not args.no_remedies)
        if "map" in data["families"]:
            data["explicit_limit"] = explicit_limit_curve()
        text = dumps(data)
        data = json.loads(text)          # the page and figures come from what the JSON holds
        if args.json:
            Path(args.json).write_text(text)
            say(f"written {args.json}")
    if args.figures:
        for path in stability_plots.write_figures(data, args.figures):
            say(f"written {path}")
    if args.doc:
        figs = None
        if args.figures:
            figs = os.path.relpath(Path(args.figures).resolve(), Path(args.doc).resolve().parent)
        Path(args.doc).write_text(stability_report.build_doc(data, figs))
        say(f"written {args.doc}")
    say(f"total wall time {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
