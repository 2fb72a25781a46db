"""Error against run time: a scene run over a ladder of time steps (and of tolerances of
error-controlled steps), integrators and solvers.

For every setting the scene's probes (plus the energy balance) are measured and compared
with a reference:

* the probe's ``reference`` when the scene gives one (a closed form);
* 0 for the energy balance of a conservative scene (no friction, viscosity or
  increment-mode springs): energy conservation;
* otherwise a finer run: ``reference_dt`` (default: the smallest dt / 4; with tolerances
  alone, the runs' smallest mean step / 4) with the
  second-order ``trapezoidal`` integrator and the direct solver.

The explicit ``central_difference`` has no linear solve; it runs once per dt, with the
solver reported as ``none``.

The error is relative (|value - reference| / |reference|) unless the reference is 0,
where it is absolute. The observed order is the least-squares slope of log(error)
against log(dt) over the finished runs of one integrator/solver line; for a line of
tolerances (``time.tolerance``, the first step ``tolerance_dt``) it is the slope against
log(tolerance): 1 when the error follows the tolerance.
Wall time counts the time loop only (scene set-up excluded).
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from . import kernels
from .errors import NumericalError, SceneError
from .integrators import INTEGRATORS
from .probes import ProbeRecorder
from .scene.build import build_scene
from .scene.resolved import ProbeSpec
from .scene.loader import load_yaml
from .scene.overrides import with_changes

SOLVERS = ("auto", "direct", "cg")
ENERGY_PROBE = ProbeSpec(name="energy_balance", kind="energy_balance", unit="-")


@dataclass
class Run:
    integrator: str
    solver: str
    dt: float
    steps: int
    wall_s: float
    contact_iterations: int
    solver_iterations: int
    cuts: int
    stopped: str | None
    values: dict[str, float]
    errors: dict[str, float] = field(default_factory=dict)
    newton_iterations: int = 0      # re-linearised solves of nonlinear contact laws
    tolerance: float | None = None  # error-controlled steps (dt: the first step); None: fixed dt
    rejected: int = 0               # error-controlled steps redone shorter

    @property
    def line(self) -> str:
        """The integrator/solver line, with "tolerance" for error-controlled runs."""
        return f"{self.integrator}/{self.solver}" + (" tolerance" if self.tolerance else "")


@dataclass
class Reference:
    value: float
    source: str
    relative: bool          # error relative to the value (False when the value is 0)


@dataclass
class StudyResult:
    scene: str
    end: float
    probes: list[str]
    units: dict[str, str]
    references: dict[str, Reference]
    runs: list[Run]
    reference_run: Run | None
    orders: dict[str, dict[str, float]]     # "integrator/solver" -> probe -> observed order

    def to_dict(self) -> dict:
        return asdict(self)

    def lines(self) -> dict[str, list[Run]]:
        out: dict[str, list[Run]] = {}
        for r in self.runs:
            out.setdefault(r.line, []).append(r)
        return out


def parse_list(text: str, name: str, allowed=None, number=False) -> list:
    """'1e-3,5e-4' -> [0.001, 0.0005]; 'shi,trapezoidal' -> names (checked)."""
    items = [x.strip() for x in text.split(",") if x.strip()]
    if not items:
        raise SceneError(f"{name}: empty list; allowed: comma-separated values")
    if number:
        out = []
        for x in items:
            try:
                v = float(x)
            except ValueError:
                raise SceneError(f"{name}: {x!r} is not a number; allowed: positive numbers, "
                                 "comma-separated") from None
            if not (math.isfinite(v) and v > 0):
                raise SceneError(f"{name}: {x!r} must be a finite number > 0")
            out.append(v)
        return sorted(set(out), reverse=True)
    for x in items:
        if x not in allowed:
            raise SceneError(f"{name}: unknown {x!r}; allowed: {', '.join(allowed)}")
    return list(dict.fromkeys(items))


def conservative(scene) -> bool:
    """No friction (the shear slot's or a material pair's; the slot under either of its
    names), no viscosity, no dynamic ratio below 1, no increment-mode (dashpot-like) springs and no contact law that
    declares itself ``dissipative`` (its plugins loaded first), in the built ``scene``
    (``build_scene``'s)."""
    from .terms import SLOTS, registered_terms
    contact = scene.contact
    if contact is not None:
        terms = registered_terms()
        laws = [getattr(getattr(contact, slot), "law", None) for slot in SLOTS]
        if any(law in terms and terms[law].dissipative for law in laws):
            return False
        frictions = [contact.shear.friction or 0.0] if contact.shear is not None else []
        frictions += [p.slots.get("shear", {}).get("friction", 0.0) for p in contact.pairs]
        if any(frictions):
            return False
    if np.any(scene.materials.viscosity) or scene.dynamics < 1.0:     # (Shi's dynamic ratio damps)
        return False
    return bool(np.all(scene.fixed_springs.restoring))


class Study:
    """A scene and its probes, ready to run at any setting."""

    def __init__(self, scene_path, end: float | None = None):
        self.path = Path(scene_path)
        self.data, lines = load_yaml(self.path)
        for key in ("integrator", "solver"):    # `integrator: shi` is {name: shi} (the schema's reading)
            if isinstance(self.data.get(key), str):
                self.data[key] = {"name": self.data[key]}
        base = build_scene(self.data, source=self.path, lines=lines)    # validates the scene
        self.end = end if end is not None else base.steps * base.dt
        if not self.end > 0:
            raise SceneError(f"end: the study needs a run time > 0; got {self.end!r}")
        from .terms import load_plugin
        for spec in base.plugins:                # their laws say whether they dissipate
            load_plugin(spec)
        probes = list(base.probes)
        if not any(p.kind == "energy_balance" for p in probes):
            probes.append(ENERGY_PROBE)
        self.probes = probes
        self.conservative = conservative(base)

    def steps(self, dt: float, name: str = "dt") -> int:
        """The number of steps of dt in the study's run time; a SceneError (naming ``name``)
        when dt does not divide it, since the probes would then be read at another time."""
        from .scene.schema import MAX_COUNT, SMALLEST_STEP
        if dt < SMALLEST_STEP:
            raise SceneError(f"{name}: {dt:g} is below the smallest step; allowed: steps of at least "
                             f"{SMALLEST_STEP:g} s")
        n = self.end / dt
        if n > MAX_COUNT:
            raise SceneError(f"{name}: {dt:g} gives {n:.3g} steps in the run time {self.end:g} s; allowed: "
                             f"at most {MAX_COUNT:.0e} steps")
        k = round(n)
        if k < 1 or abs(n - k) > 1e-9 * n:
            raise SceneError(f"{name}: {dt:g} does not divide the run time {self.end:g} s ({n:.6g} steps); "
                             f"allowed: the run time over a whole number of steps (e.g. "
                             f"{self.end / max(k, 1):g})")
        return k

    def model(self, dt: float, integrator: str, solver: str, tolerance: float | None = None):
        """The scene at a setting: only the step, the integrator's and the solver's names
        change; the rest of the scene stays (the step bounds dt_min and dt_max of a
        tolerance run, the integrator's dynamics and rho_infinity, the solver's tolerance
        and iterations)."""
        from .model import Model
        if tolerance is None:
            changes = {"time.dt": dt, "time.steps": self.steps(dt), "time.end": None, "time.tolerance": None,
                       "time.dt_min": None, "time.dt_max": None}
        else:                   # output grid: the end only, so it does not bound the steps
            changes = {"time.dt": dt, "time.steps": None, "time.end": self.end, "time.tolerance": tolerance,
                       "output.every": max(1, round(self.end / dt)), "output.series_every": None}
        changes["integrator.name"] = integrator
        if solver != "none":
            changes["solver.name"] = solver
        data = with_changes(self.data, changes)
        scene = build_scene(data, source=self.path)
        return Model(scene)

    def warm_up(self, dt: float, integrator: str, solver: str, tolerance: float | None = None) -> None:
        """Two untimed steps (of a ``tolerance`` run when given: its first step need not
        divide the run time), so that the first timed run of a line does not pay for
        loading its kernels (what the runs compile later is left out of their wall time:
        ``run``); a numerical stop in them is the runs' to report."""
        try:
            model = self.model(dt, integrator, solver, tolerance)
            for _ in range(2):
                if model.finished:   # (a first step of the whole run time: an error-controlled
                    break            # run takes no step past its end)
                model.step()
        except NumericalError:
            pass

    def run(self, dt: float, integrator: str, solver: str, tolerance: float | None = None) -> Run:
        model = self.model(dt, integrator, solver, tolerance)
        rec = ProbeRecorder(model, self.probes)
        totals = {"contact": 0, "solver": 0, "newton": 0, "cuts": 0, "rejected": 0}

        def after(m):
            rec(m)
            s = m.last_stats
            totals["contact"] += s.contact_iterations
            totals["solver"] += s.solver_iterations
            totals["newton"] += s.newton_iterations
            totals["cuts"] += s.cuts
            totals["rejected"] += s.rejected

        stopped = None
        t0 = time.perf_counter()
        with kernels.CompileTime() as compiling:    # (its wall time without the kernels' compile)
            try:
                model.run(callback=after)
            except NumericalError as exc:
                stopped = str(exc)
        wall = time.perf_counter() - t0 - compiling.seconds
        values = rec.values() if stopped is None else {p.name: float("nan") for p in self.probes}
        return Run(integrator, solver, dt, model.step_count, wall, totals["contact"],
                   totals["solver"], totals["cuts"], stopped, values, newton_iterations=totals["newton"],
                   tolerance=tolerance, rejected=totals["rejected"])


#: errors at or below this are of what the solves and Newton resolve (the solver's relative
#: tolerance 1e-10, Newton's 1e-8), not of the scheme: no order is fitted through them (the
#: ``conserving`` integrator's energy balance is of that size at every dt)
RESOLVED_ERROR = 1e-8


def observed_order(dts, errors) -> float:
    """Least-squares slope of log(error) against log(dt) over the errors above
    ``RESOLVED_ERROR``; nan with fewer than 2 such points."""
    pts = [(d, e) for d, e in zip(dts, errors) if np.isfinite(e) and e > RESOLVED_ERROR]
    if len(pts) < 2:
        return float("nan")
    x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def run_study(scene_path, dts, integrators=("shi",), solvers=("direct",), end=None,
              reference_dt=None, progress=None, tolerances=(), tolerance_dt=None,
              tolerance_lines=None) -> StudyResult:
    """Every integrator/solver over ``dts`` (fixed steps) and over ``tolerances``
    (error-controlled steps, first step ``tolerance_dt``, default the largest dt or
    end / 100), the latter only on the (integrator, solver) pairs of ``tolerance_lines``
    when given."""
    study = Study(scene_path, end)
    say = progress or (lambda msg: None)
    first = tolerance_dt if tolerance_dt is not None else (max(dts) if dts else study.end / 100)
    runs = []
    for integ in integrators:
        explicit = INTEGRATORS[integ].explicit
        for solver in (["none"] if explicit else solvers):   # no linear solve to choose
            study.warm_up(max(dts) if dts else first, integ, solver, None if dts else tolerances[0])
            for dt in dts:
                say(f"{integ}/{solver} dt={dt:g}")
                runs.append(study.run(dt, integ, solver))
            if tolerance_lines is not None and (integ, solver) not in tolerance_lines:
                continue
            for tol in tolerances:
                say(f"{integ}/{solver} tolerance={tol:g}")
                runs.append(study.run(first, integ, solver, tol))
    references: dict[str, Reference] = {}
    need_finer = []
    for p in study.probes:
        if p.reference is not None:
            references[p.name] = Reference(p.reference, p.reference_source or "scene: closed form",
                                           p.reference != 0)
        elif p.kind == "energy_balance" and study.conservative:
            references[p.name] = Reference(0.0, "closed form: energy conservation (no dissipation in "
                                           "the scene)", False)
        else:
            need_finer.append(p.name)
    ref_run = None
    if need_finer:
        finest = [r.dt for r in runs if r.tolerance is None] or [   # else the mean steps
            study.end / max(r.steps, 1) for r in runs]
        rdt = reference_dt if reference_dt is not None else min(finest) / 4
        say(f"reference: trapezoidal/direct dt={rdt:g}")
        ref_run = study.run(rdt, "trapezoidal", "direct")
        if ref_run.stopped:
            raise NumericalError(f"the reference run (trapezoidal, dt={rdt:g}) stopped: {ref_run.stopped}")
        for name in need_finer:
            v = ref_run.values[name]
            references[name] = Reference(v, f"finer run: trapezoidal, direct, dt={rdt:g}", v != 0)
    for r in runs:
        for name, ref in references.items():
            v = r.values[name]
            err = abs(v - ref.value)
            r.errors[name] = err / abs(ref.value) if ref.relative else err
    result = StudyResult(str(study.path), study.end, [p.name for p in study.probes],
                         {p.name: p.unit for p in study.probes}, references, runs, ref_run, {})
    for line, rs in result.lines().items():
        x = [r.tolerance if r.tolerance else r.dt for r in rs]
        result.orders[line] = {name: observed_order(x, [r.errors[name] for r in rs])
                               for name in result.probes}
    return result


def _g(v: float) -> str:
    return "-" if v is None or not np.isfinite(v) else f"{v:.3g}"


def format_study(result: StudyResult) -> str:
    """The runs as a text table, the references and the observed orders."""
    names = result.probes
    head = ["integrator", "solver", "dt", "tolerance", "steps", "rejected", "wall s", "contact it",
            "solver it", "newton it", "cuts"]
    head += [f"err {n}" for n in names]
    rows = []
    for r in result.runs:
        row = [r.integrator, r.solver, f"{r.dt:g}", f"{r.tolerance:g}" if r.tolerance else "-",
               str(r.steps), str(r.rejected), f"{r.wall_s:.3f}",
               str(r.contact_iterations), str(r.solver_iterations), str(r.newton_iterations), str(r.cuts)]
        row += ["stopped" if r.stopped else _g(r.errors[n]) for n in names]
        rows.append(row)
    w = [max(len(x) for x in col) for col in zip(head, *rows)]
    out = ["  ".join(h.ljust(k) for h, k in zip(head, w))]
    out += ["  ".join(c.ljust(k) for c, k in zip(row, w)) for row in rows]
    out.append("")
    for n in names:
        ref = result.references[n]
        kind = "relative" if ref.relative else "absolute"
        out.append(f"reference {n} = {ref.value:.6g} {result.units.get(n, '')} ({ref.source}; {kind} error)")
    for line, orders in result.orders.items():
        what = "error against tolerance, slope" if line.endswith("tolerance") else "observed order"
        out.append(f"{what} {line}: " + ", ".join(f"{n} {_g(o)}" for n, o in orders.items()))
    for r in result.runs:
        if r.stopped:
            setting = f"tolerance={r.tolerance:g}" if r.tolerance else f"dt={r.dt:g}"
            out.append(f"stopped {r.line} {setting}: {r.stopped}")
    return "\n".join(out)


def allowed_integrators() -> tuple[str, ...]:
    return tuple(INTEGRATORS)
