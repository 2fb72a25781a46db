"""Command line: ``ddaframe run | resume | plot | check | pack | terms | validate | study | sweep | bench``.

Invalid input (scene or arguments) prints one line ``ddaframe: error: ...`` and exits 2,
writing nothing; a numerical failure exits 3.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from .errors import DdaError, NumericalError, one_line

EXIT_INPUT = 2
EXIT_NUMERICAL = 3
#: the compile time (summary.json's compile_s) the run's last line names: a first run
#: after an install compiles for seconds (12 s for the bundled Case 2 on the 2-core
#: test machine); a cached load takes about 0.05 s
COMPILE_NOTED_S = 1.0
#: checkpoints kept by default (--keep)
KEEP = 3


def _load(path: str, assignments=()):
    from .model import Model
    model = Model.from_yaml(Path(path), assignments)
    for line in model.scene.warnings:
        print(f"ddaframe: warning: {Path(path).name}: {line}", file=sys.stderr)
    return model


def cmd_check(args) -> int:
    from .terms import registered_terms
    model = _load(args.scene)
    s = model.scene
    # code that can run: the scene's plugins above, and the terms of installed packages
    # (entry-point group ddaframe.terms), named with where they come from
    installed = [f"{name} ({cls.origin})" for name, cls in registered_terms().items()
                 if cls.origin.startswith("entry point")]
    steps = (f"{s.steps} steps of dt={s.dt:g}" if s.stepping is None else
             f"steps to t={s.stepping.end:g} s chosen by tolerance {s.stepping.tolerance:g} "
             f"(first dt={s.dt:g})")
    print(f"ok: {args.scene}: {model.state.count} discs, {steps}, "
          f"terms: {', '.join(model.active_terms)}"
          + (f", plugins: {', '.join(s.plugins)}" if s.plugins else "")
          + (f", installed plugin terms: {', '.join(installed)}" if installed else "")
          + (f", probes: {', '.join(p.name for p in s.probes)}" if s.probes else "")
          + "".join(f", {x}" for x in _uses(model)))
    if args.explicit_limit:
        print(_explicit_limit(model))
    return 0


def _explicit_limit(model) -> str:
    """The central-difference limit of the scene's initial state and where its dt is."""
    from .spectrum import critical_time_step
    limit, dt = critical_time_step(model), model.scene.dt
    where = ("nothing in the scene is stiff" if limit == float("inf") else
             f"explicit limit 2 / omega_max = {limit:.3g} s; dt={dt:g} is {dt / limit:.3g} times it "
             f"(omega_max dt = {2.0 * dt / limit:.3g})")
    return (f"{where} (the initial state linearised: every candidate pair closed with its linear "
            "springs, every stick spring sticking; central_difference needs dt below the limit, "
            "trapezoidal omega_max dt well below 1; shi, generalized_alpha and conserving are not "
            "bound by it)")


def _uses(model) -> list[str]:
    """What else the scene uses, one phrase each (nothing for a scene without it)."""
    s, out = model.scene, []
    if s.walls.count:
        moving = sum(m is not None for m in s.walls.motion)
        out.append(f"walls: {len(s.walls.names)} ({s.walls.count} segments"
                   + (f", {moving} moving)" if moving else ")"))
    if s.prescribed_motion:
        k = sum(m.discs.shape[0] for m in s.prescribed_motion)
        out.append(f"prescribed motion: {k} discs in {len(s.prescribed_motion)} entries")
    rigid = model.kinematics.rigid.shape[0]
    if rigid:
        out.append(f"rigid discs: {rigid} of {model.state.count}")
    if s.point_loads.varying.size:
        out.append(f"point loads varying in time: {s.point_loads.varying.size}")
    if s.dynamics != 1.0:
        out.append(f"dynamics: {s.dynamics:g}" + (" (quasi-static)" if s.dynamics == 0.0 else ""))
    return out


def cmd_terms(args) -> int:
    from .terms import registered_terms
    from .terms.registry import broken_entry_points
    terms = registered_terms()
    for line in broken_entry_points():
        print(f"ddaframe: warning: {line}; its terms are not listed", file=sys.stderr)
    if args.json:
        from .output import json_text       # (the bounds' infinities as null)
        print(json_text([cls.describe() for cls in terms.values()]))
        return 0
    rows = [("name", "support", "phase", "slot", "origin", "parameters")]
    for name, cls in terms.items():
        params = ", ".join(f"{k} ({v.description})" for k, v in cls.parameters.items()) or "-"
        rows.append((name, cls.support.value, cls.phase.value, getattr(cls, "slot", "") or "-", cls.origin,
                     params))
    w = [max(len(r[i]) for r in rows) for i in range(5)]
    for r in rows:
        print("  ".join(f"{r[i]:<{w[i]}}" for i in range(5)) + "  " + r[5])
    return 0


def cmd_run(args) -> int:
    assignments = [_assignment(a) for a in args.set or []]
    model = _load(args.scene, assignments)   # everything is validated before anything is written
    if args.steps is not None:
        from .scene.schema import MAX_COUNT
        if not 0 <= args.steps <= MAX_COUNT:
            raise_input(f"--steps: {args.steps} is not allowed; allowed: a whole number >= 0 and <= {MAX_COUNT:.0e} "
                        f"(as time.steps)")
        model.steps_planned = args.steps
    _check_run_args(args)
    out = Path(args.out)
    _check_output_dir("--out", out)
    _check_log_is_not_an_input(args, model, Path(args.scene), out)
    if out.is_dir() and any(out.iterdir()) and not args.overwrite:
        raise_input(f"--out: {out} exists and is not empty; allowed: a new or empty directory, "
                    f"or --overwrite to write over its outputs")
    _make_output_dir("--out", out)
    if args.overwrite:                  # the earlier run's outputs go, none is left to mix in
        from .output import clear_outputs
        clear_outputs(out)
    if args.log_json is not None:
        Path(args.log_json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.log_json).unlink(missing_ok=True)
    return _execute(model, out, args, Path(args.scene).resolve(), resumed=False)


def _assignment(text: str):
    from .scene.overrides import parse_assignment
    return parse_assignment(text, "--set")


def cmd_resume(args) -> int:
    from . import checkpoint
    from .model import Model
    out = Path(args.dir)
    _check_run_args(args)
    from .output import finished_run
    if finished_run(out):        # its outputs stay as they are (a run killed after the
        if not args.quiet:       # checkpoint of its last step has no manifest: resumed, it
            print(f"{out}: the run finished; nothing to resume")      # writes its outputs)
        return 0
    found = checkpoint.latest(out / "checkpoints")
    if found is None:
        written = sorted((out / "checkpoints").glob("step_*.json")) if (out / "checkpoints").is_dir() else []
        if written:         # (there are checkpoints: none can be used)
            raise_input(f"resume: none of the {len(written)} checkpoints in {out / 'checkpoints'} is complete "
                        f"(each is torn, corrupt, of another checkpoint format, or its metadata is not a "
                        f"checkpoint's); allowed: a checkpoint written by ddaframe run --checkpoint-every of "
                        f"this version")
        raise_input(f"resume: no complete checkpoint in {out / 'checkpoints'}; allowed: the output "
                    f"directory of a run started with --checkpoint-every")
    meta, arrays = found
    _check_same_run(out, meta)
    if args.checkpoint_every is None:         # go on checkpointing as the run did
        args.checkpoint_every = meta.get("checkpoint_every")
    if args.keep is None:
        args.keep = meta.get("keep")
    logged = meta.get("log_json")
    if args.log_json is None and isinstance(logged, str):      # go on writing the run's log
        args.log_json = logged
        if args.log_every is None:
            args.log_every = meta.get("log_every")
    if not isinstance(meta.get("scene_path"), str):
        raise_input(f"resume: the newest checkpoint in {out / 'checkpoints'} (step {meta['step']}) was "
                    f"not written by ddaframe run (it names no scene file); allowed: the output "
                    f"directory of a run started with --checkpoint-every")
    scene_path = Path(meta["scene_path"])
    model = Model.from_dict(meta["scene"], source=scene_path)      # (errors name the scene file)
    if model.scene.output.history and not (out / "history.csv").is_file():
        raise_input(f"resume: {out / 'history.csv'} is missing: the resumed history would have no rows "
                    f"before step {meta['step']}; allowed: the output directory of the interrupted run, "
                    f"its history.csv in it")
    model.steps_planned = meta["steps_planned"]
    probes = _probes(model)
    checkpoint.restore(model, meta, arrays, probes)
    if args.log_json is not None and isinstance(logged, str) and Path(args.log_json).resolve() == Path(logged):
        from .progress import truncate_log     # (after every refusal: nothing is written before)
        truncate_log(Path(logged), meta["step"])      # its lines after the checkpoint are redone
    (out / "manifest.json").unlink(missing_ok=True)     # the directory is a run in progress again
    if not args.quiet:
        print(f"resuming {out} from step {meta['step']} (t = {meta['time']:.6g} s)")
    return _execute(model, out, args, scene_path, resumed=True, probes=probes)


def _check_log_is_not_an_input(args, model, scene: Path, out: Path) -> None:
    """An input error when the --log-json file, which a run replaces, is the scene or a
    file it reads (it was deleted and written over with the log), or another existing file
    outside the output directory without --overwrite."""
    if args.log_json is None:
        return
    log = Path(args.log_json).resolve()
    inputs = {scene.resolve(), *(Path(f).resolve() for f in model.scene.input_files)}
    if log in inputs:
        raise_input(f"--log-json: {args.log_json} is a file the scene reads (the run would write its "
                    f"log over it); allowed: another file")
    if log.is_file() and not args.overwrite and not log.is_relative_to(out.resolve()):
        raise_input(f"--log-json: {args.log_json} exists; allowed: a new file, or --overwrite to "
                    f"replace it")


def _check_same_run(out: Path, meta: dict) -> None:
    """An input error when the checkpoint is of another scene than the run in ``out`` (its
    scene.resolved.json, written by a run stopped by a signal or a health check): a
    checkpoint copied from another run resumed silently into this run's outputs. A warning
    when it was written by another version of ddaframe: the resumed outputs are then not
    guaranteed to be those of a run not interrupted."""
    import json
    from . import __version__
    from .output import json_text
    resolved = out / "scene.resolved.json"
    if resolved.is_file():
        try:
            run_scene = json.loads(resolved.read_text())
        except (OSError, ValueError):
            run_scene = None
        if run_scene is not None and run_scene != json.loads(json_text(meta["scene"])):
            raise_input(f"resume: the newest checkpoint in {out / 'checkpoints'} (step {meta['step']}) is of "
                        f"another scene than the run in {out} ({resolved.name}); allowed: the checkpoints "
                        f"this run wrote")
    if meta.get("ddaframe") != __version__:
        print(f"ddaframe: warning: resume: the checkpoint was written by ddaframe {meta.get('ddaframe')}, "
              f"this is {__version__}: the resumed outputs may differ from those of a run not "
              f"interrupted", file=sys.stderr)


def _check_run_args(args) -> None:
    if args.checkpoint_every is not None and args.checkpoint_every < 1:
        raise_input(f"--checkpoint-every: {args.checkpoint_every} is not allowed; allowed: a whole number >= 1 (steps)")
    if args.keep is not None and args.keep < 1:
        raise_input(f"--keep: {args.keep} is not allowed; allowed: a whole number >= 1 (checkpoints kept)")
    if args.log_every is not None and args.log_every < 1:
        raise_input(f"--log-every: {args.log_every} is not allowed; allowed: a whole number >= 1 (steps)")
    if args.log_json is not None:
        log = Path(args.log_json)
        if log.is_dir():
            raise_input(f"--log-json: {log} is a directory; allowed: a file path")
        out = Path(getattr(args, "out", None) or getattr(args, "dir", None) or ".").resolve()
        parent = log.resolve().parent
        if not parent.is_dir() and not parent.is_relative_to(out):
            raise_input(f"--log-json: directory {parent} does not exist; allowed: a file in an "
                        f"existing directory or in the output directory")
        if parent.is_dir():
            _check_writable("--log-json", parent)


def _check_writable(option: str, folder: Path) -> None:
    """An input error unless a file can be made in the existing directory ``folder``
    (``output.writable_problem``), before the command writes anything."""
    from .output import writable_problem
    problem = writable_problem(folder)
    if problem is not None:
        raise_input(f"{option}: {problem}; allowed: a directory you can write in")


def _check_output_dir(option: str, out: Path) -> None:
    """An input error unless the directory ``out`` exists or can be made and written in
    (``output.folder_problem``)."""
    from .output import folder_problem
    problem = folder_problem(out)
    if problem is not None:
        raise_input(f"{option}: {problem}; allowed: a directory path you can write in")


def _make_output_dir(option: str, out: Path) -> None:
    """Make the directory ``out`` (with its parents), which ``_check_output_dir`` passed; an
    input error, with nothing made, where the file system still refuses."""
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise_input(f"{option}: cannot make directory {out} ({exc.strerror or exc}); allowed: a "
                    f"directory path that can be made")


def _check_output_file(option: str, value, example: str = "") -> None:
    """An input error unless ``value`` can be a new file: not a directory, in a directory
    that exists."""
    path = Path(value)
    allowed = "a file path" + (f", {example}" if example else "") + " in an existing directory"
    if path.is_dir():
        raise_input(f"{option}: {value} is a directory; allowed: {allowed}")
    parent = path.resolve().parent
    if not parent.is_dir():
        what = "is a file, not a directory" if parent.exists() else "does not exist"
        raise_input(f"{option}: directory {parent} {what}; allowed: {allowed}")
    _check_writable(option, parent)


def _probes(model):
    if not model.scene.probes:
        return None
    from .probes import ProbeRecorder
    return ProbeRecorder(model)


def _execute(model, out: Path, args, scene_path: Path, resumed: bool, probes=None) -> int:
    """``runner.run_to_directory`` with the command line's progress, messages and exit status."""
    from .progress import Progress
    from .runner import run_to_directory
    if probes is None:
        probes = _probes(model)
    left = None if model.steps_planned is None else model.steps_planned - model.step_count
    progress = Progress(left, bar=not args.quiet,
                        log_json=Path(args.log_json) if args.log_json else None,
                        every=args.log_every or model.scene.output.every)
    outcome = run_to_directory(model, out, scene_path=scene_path, probes=probes, resumed=resumed,
                               progress=progress, checkpoint_every=args.checkpoint_every,
                               keep=KEEP if args.keep is None else args.keep, handle_signals=True)
    if model.unsettled_steps:
        print(f"ddaframe: warning: {_unsettled(model)}", file=sys.stderr)
    if model.stepper is not None and model.stepper.at_minimum:
        print(f"ddaframe: warning: {_tolerance_not_met(model)}", file=sys.stderr)
    if outcome.signalled is not None:
        print(f"ddaframe: {outcome.signalled}; its outputs are in {out} "
              f"(continue with: ddaframe resume {out})", file=sys.stderr)
        return 128 + outcome.signalled.signum
    if outcome.stop is not None:
        stop = outcome.stop
        stop.args = (f"{stop}; its outputs are in {out}",)
        raise stop
    if not args.quiet:
        per_step = outcome.summary["s_per_step"]       # (after a resume: of the steps it took)
        per = f", {1e3 * per_step:.2f} ms/step" if per_step is not None else ""
        compiled = outcome.summary["compile_s"]
        if compiled >= COMPILE_NOTED_S:     # (the ms/step leave it out)
            per += f", of the wall time {compiled:.1f} s compiling the kernels (once after an install)"
        print(f"done: {model.step_count} steps, t = {model.time:.6g} s, {model.state.count} discs, "
              f"wall {outcome.wall_s:.2f} s{per}; outputs in {out}")
    return 0


def _tolerance_not_met(model) -> str:
    """The warning of an error-controlled run with steps accepted at dt_min above the
    tolerance (``stepping.at_dt_min`` of summary.json)."""
    c, t = model.stepper, model.scene.stepping
    return (f"time.tolerance: {c.at_minimum} of {c.accepted} steps were accepted at time.dt_min = "
            f"{t.dt_min:g} s with their error above the tolerance {t.tolerance:g} (largest error ratio "
            f"{c.largest_ratio:.3g}), so the run's error may exceed it; allowed: a smaller dt_min, a "
            f"larger tolerance, or a fixed dt")


def _unsettled(model) -> str:
    """The warning of a run with steps accepted at the open-close cap."""
    cap = model.scene.contact.detection.max_iterations
    shorter = "lower time.dt_max or time.tolerance" if model.stepper is not None else "shorten time.dt"
    return (f"{model.unsettled_steps} of {model.step_count} steps ended at the open-close cap "
            f"(contact.detection.max_iterations = {cap}) without settling; their contact states "
            f"are the last round's. Set health.stop_at_iteration_cap: true to stop at the first, "
            f"or {shorter} (docs/reliability.md)")


def cmd_plot(args) -> int:
    """The figures of a run's output directory: energy budget, probes, contacts, force
    chains. Every input is read and checked before a figure is written (``plots.run_figures``)."""
    from . import plots
    if not plots.available():
        raise_input("plot: needs matplotlib, which is not installed; allowed: install it with  "
                    "pip install 'ddaframe[plots]'")
    run_dir = Path(args.dir)
    out = Path(args.out) if args.out else run_dir / "plots"
    written = plots.run_figures(run_dir, out)
    if not args.quiet:
        for path in written:
            print(path)
    return 0


def _validation(module: str = "", option: str = "validate"):
    """The package ddaframe_validation (the repository's validation/ folder, installed
    beside ddaframe), or one of its modules; a one-line input error when it is missing
    (e.g. ddaframe run from a source tree that was never installed)."""
    import importlib
    name = "ddaframe_validation" + (f".{module}" if module else "")
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name != "ddaframe_validation":
            raise
        raise _InputError(f"{option}: needs the package ddaframe_validation (the validation/ "
                          f"folder of the repository), which is not installed; allowed: install "
                          f"ddaframe with  pip install .  from the repository root") from None


def case_names() -> tuple[str, ...]:
    """The case names of ``ddaframe validate --case`` (ddaframe_validation.CASE_NAMES)."""
    return tuple(_validation().CASE_NAMES)


def cmd_validate(args) -> int:
    """Run the validation set and print one table (see docs/validation.md)."""
    import importlib.util
    allowed = case_names()             # checked here, not in the parser: see build_parser
    cases = args.case or list(allowed)
    for c in cases:
        if c not in allowed:
            raise_input(f"--case: unknown {c!r}; allowed: {', '.join(allowed)}")
    if args.plots is not None:
        if importlib.util.find_spec("matplotlib") is None:
            raise_input("--plots: needs matplotlib, which is not installed; "
                        "allowed: install it with  pip install 'ddaframe[plots]'  or drop --plots")
        _check_output_dir("--plots", Path(args.plots))
    if args.json is not None:
        _check_output_file("--json", args.json)
    suite = _validation("suite")
    format_table = _validation("records").format_table
    say = None if args.quiet else (lambda msg: print(f"running {msg}", file=sys.stderr, flush=True))
    t0 = time.perf_counter()
    runs = suite.run_suite(cases, quick=args.quick, progress=say)
    wall = time.perf_counter() - t0
    records = [r for run in runs for r in run.records]
    print(format_table(records))
    print(f"{len(records)} numbers from {len(cases)} cases ({'quick' if args.quick else 'full'}), "
          f"wall {wall:.1f} s")
    if args.json is not None:
        from . import output
        output.write_json(Path(args.json), [r.to_dict() for r in records])
    if args.plots is not None:
        plots = _validation("plots")
        written = plots.write_figures(runs, Path(args.plots))
        print(f"{len(written)} figures in {args.plots}")
    return 0


def cmd_study(args) -> int:
    """Error against run time over a ladder of dt, integrators and solvers."""
    import importlib.util
    from . import study
    if args.dt is None and args.tolerance is None:
        raise_input("--dt: give --dt or --tolerance (or both); allowed: comma-separated positive numbers")
    dts = study.parse_list(args.dt, "--dt", number=True) if args.dt is not None else []
    tolerances = (study.parse_list(args.tolerance, "--tolerance", number=True)
                  if args.tolerance is not None else [])
    if any(t >= 1 for t in tolerances):
        raise_input(f"--tolerance: {max(tolerances):g} is not below 1; allowed: fractions of the "
                    "smallest disc radius in (0, 1)")
    from .scene.schema import SMALLEST_STEP
    if args.first_dt is not None and not SMALLEST_STEP <= args.first_dt < float("inf"):
        raise_input(f"--first-dt: {args.first_dt:g} is not allowed; allowed: a finite number >= "
                    f"{SMALLEST_STEP:g} (s, the smallest step)")
    integrators = study.parse_list(args.integrator, "--integrator", study.allowed_integrators())
    if tolerances:          # the ladder runs on every line: each needs an error estimate
        from .integrators import with_error_estimate
        without = [name for name in integrators if name not in with_error_estimate()]
        if without:
            raise_input(f"--tolerance: integrator {without[0]} has no error estimate; allowed with "
                        f"--tolerance: {', '.join(with_error_estimate())}")
    solvers = study.parse_list(args.solver, "--solver", study.SOLVERS)
    if args.end is not None and not 0 < args.end < float("inf"):
        raise_input(f"--end: {args.end:g} is not allowed; allowed: a finite number > 0 (s)")
    if args.reference_dt is not None and not 0 < args.reference_dt < float("inf"):
        raise_input(f"--reference-dt: {args.reference_dt:g} is not allowed; allowed: a finite number > 0 (s) "
                    f"that divides the run time")
    if args.plot is not None and importlib.util.find_spec("matplotlib") is None:
        raise_input("--plot: needs matplotlib, which is not installed; "
                    "allowed: install it with  pip install 'ddaframe[plots]'  or drop --plot")
    for opt, value in (("--json", args.json), ("--plot", args.plot)):
        if value is not None:
            _check_output_file(opt, value)
    if args.first_dt is not None and not tolerances:
        raise_input(f"--first-dt: {args.first_dt:g} without --tolerance; allowed: the first step of "
                    f"the --tolerance runs, given with --tolerance")
    scene = study.Study(args.scene, args.end)  # validate the scene and the steps before running
    for dt in dts:
        scene.steps(dt, "--dt")
    if args.reference_dt is not None:
        scene.steps(args.reference_dt, "--reference-dt")
    say = None if args.quiet else (lambda msg: print(f"running {msg}", file=sys.stderr, flush=True))
    result = study.run_study(args.scene, dts, integrators, solvers, end=args.end,
                             reference_dt=args.reference_dt, progress=say, tolerances=tolerances,
                             tolerance_dt=args.first_dt)
    print(study.format_study(result))
    if args.json is not None:
        from . import output
        output.write_json(Path(args.json), result.to_dict())
    if args.plot is not None:
        from . import plots
        plots.work_precision(result, Path(args.plot))
        print(f"work-precision diagram: {args.plot}")
    return 0


def cmd_sweep(args) -> int:
    """A scene over a grid or list of changes on Dask (ddaframe.sweep, docs/sweeps.md).
    Exit 0 when every run finished, 3 when one stopped or failed (the others' outputs,
    the CSV and the plot are written all the same)."""
    from . import sweep
    plan = sweep.plan(args.sweep, out=args.out, scheduler=args.scheduler, workers=args.workers)
    for line in plan.warnings:
        print(f"ddaframe: warning: {line}", file=sys.stderr)
    say = None if args.quiet else (lambda msg: print(msg, flush=True))
    result = sweep.execute(plan, progress=say)
    for line in result.notes:
        print(f"ddaframe: note: {line}", file=sys.stderr)
    if not args.quiet:
        print(result.summary_line())
    if not result.all_finished:
        c = result.counts
        print(f"ddaframe: sweep: {c['stopped'] + c['failed']} of {len(result.rows)} runs did not "
              f"finish ({c['stopped']} stopped, {c['failed']} failed); see "
              f"{plan.out / 'sweep.csv'}", file=sys.stderr)
        return EXIT_NUMERICAL
    return 0


def cmd_pack(args) -> int:
    """Deposit a scene's discs under gravity until they settle, then write them as a disc
    file (ddaframe.packing, docs/packings.md). Not settled within the steps: exit 3, nothing
    written."""
    if not 0 < args.kinetic_fraction < 1:
        raise_input(f"--kinetic-fraction: {args.kinetic_fraction:g} is not allowed; allowed: a number > 0 and < 1")
    if args.max_steps is not None and args.max_steps < 1:
        raise_input(f"--max-steps: {args.max_steps} is not allowed; allowed: a whole number >= 1")
    out = Path(args.out)
    _check_output_file("--out", out, "e.g. deposit.csv")
    if out.exists() and not args.overwrite:
        raise_input(f"--out: {out} exists; allowed: a new file, or --overwrite to replace it")
    model = _load(args.scene)
    import numpy as np
    from . import packing
    from .progress import Progress
    select = None
    if args.group:
        known = sorted(set(model.state.group.tolist()) - {""})
        for g in args.group:
            if g not in known:
                raise_input(f"--group: no disc in group {g!r}; allowed: "
                            + (", ".join(map(repr, known)) if known else "none (no disc has a group)"))
        select = np.flatnonzero(np.isin(model.state.group, args.group))
    regions = packing.packing_regions(model.scene)
    inside = regions[0][1].contains(model.state.position) if regions else None
    steps = model.steps_planned if args.max_steps is None else args.max_steps
    progress = Progress(steps, bar=not args.quiet)
    try:
        result = packing.deposit(model, args.kinetic_fraction, steps, callback=progress.step, discs=select)
    finally:
        progress.close(model)
    if not result.settled:
        if result.kinetic_fraction > args.kinetic_fraction:
            held = packing.kinetic_holders(model, discs=select)
            why = (f"kinetic fraction {result.kinetic_fraction:.3g} > --kinetic-fraction "
                   f"{args.kinetic_fraction:g}" + (f" ({held})" if held else ""))
        else:       # within the fraction, but too few steps to judge
            why = (f"kinetic fraction {result.kinetic_fraction:.3g} is within --kinetic-fraction "
                   f"{args.kinetic_fraction:g}, but settling is judged from step {packing.SETTLE_MIN_STEPS} "
                   f"on, over {packing.SETTLE_HOLD_STEPS} steps in a row")
        print(f"ddaframe: pack: not settled after {result.steps} steps (t = {model.time:.6g} s): {why}; "
              f"nothing written; allowed: more steps (--max-steps, default the scene's, or as many as "
              f"reach its time.end under time.tolerance) or a larger "
              f"--kinetic-fraction", file=sys.stderr)
        return EXIT_NUMERICAL
    s = model.state
    overlap, _ = packing.largest_overlap(*(a if select is None else a[select]
                                           for a in (s.position, s.radius, s.strain)))
    packing.write_disc_file(out, model, select=select, comment=(
        f"ddaframe pack {Path(args.scene).name}: {result.steps} steps (t = {model.time:.6g} s), "
        f"kinetic fraction {result.kinetic_fraction:.3g}"))
    limit = model.scene.health.max_initial_overlap
    if limit is not None and overlap > limit:
        print(f"ddaframe: warning: {out.name}: its discs overlap by up to {overlap:.3g} of the "
              f"smaller radius, above health.max_initial_overlap = {limit:g}: a scene starting "
              f"from it needs health.max_initial_overlap >= {overlap:.3g} (or stiffer contacts)",
              file=sys.stderr)
    if not args.quiet:
        fraction = "no packing region"
        if regions:
            phi = packing.deposit_solid_fraction(model, regions[0][1], inside)
            fraction = (f"solid fraction {phi:.3f} in the region of discs[{regions[0][0]}] below "
                        f"the top of the deposit" if phi is not None else "deposit too thin to measure")
        count = s.count if select is None else select.size
        print(f"packed: {count} discs written to {out}; settled in {result.steps} steps "
              f"(t = {model.time:.6g} s), kinetic fraction {result.kinetic_fraction:.3g} of the "
              f"largest (step {result.peak_step}); {fraction}; largest overlap {overlap:.3g} of "
              f"the smaller radius; wall {result.wall_s:.2f} s")
    return 0


class _InputError(DdaError):
    pass


def raise_input(msg: str):
    raise _InputError(msg)


#: what an option of a type argparse checks allows (its message names only the value)
_TYPE_ALLOWED = {"invalid int value": "a whole number", "invalid float value": "a number"}


class Parser(argparse.ArgumentParser):
    """One-line errors that say what is allowed (exit status 2; also the parsers of
    ``ddaframe bench``); ``epilog_from``: a function giving the epilog, called only when the
    help is shown (so that building the parser imports nothing for it)."""

    def __init__(self, *args, epilog_from=None, error_prefix: str = "ddaframe", **kwargs):
        super().__init__(*args, **kwargs)
        self._epilog_from = epilog_from
        self._error_prefix = error_prefix

    def format_help(self):
        if self._epilog_from is not None:
            self.epilog = self._epilog_from()
        return super().format_help()

    def error(self, message):
        allowed = next((f"; allowed: {a}" for k, a in _TYPE_ALLOWED.items() if k in message), "")
        print(f"{self._error_prefix}: error: {message}{allowed} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(EXIT_INPUT)


def _validate_epilog() -> str:
    try:
        return "cases (--case): " + ", ".join(case_names())
    except _InputError as exc:
        return f"cases (--case): none; {exc}"


def build_parser() -> argparse.ArgumentParser:
    # Imports nothing beyond argparse: the validation package in particular is not loaded
    # here (tests/run/test_lean.py); `validate` checks its --case names when it runs, and its
    # --help lists them.
    p = Parser(prog="ddaframe", description="DDA with elastic circular elements")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    r = sub.add_parser("run", help="run a scene and write its outputs")
    r.add_argument("scene")
    r.add_argument("--out", required=True, help="output directory")
    r.add_argument("--quiet", action="store_true", help="no progress bar or summary line")
    r.add_argument("--steps", type=int, help="override the scene's number of steps")
    r.add_argument("--overwrite", action="store_true",
                   help="write into an output directory that already holds files")
    r.add_argument("--set", action="append", metavar="KEY.PATH=VALUE",
                   help="change a scene value (repeatable), e.g. --set contact.normal.stiffness=1e7 "
                        "--set discs.0.velocity=[0,-5]; the value is YAML; the resolved scene is "
                        "written to OUT/scene.resolved.json")
    rs = sub.add_parser("resume", help="continue a run from the newest complete checkpoint in its "
                                       "output directory")
    for parser in (r, rs):
        parser.add_argument("--checkpoint-every", type=int, metavar="N",
                            help="write a checkpoint every N steps (into OUT/checkpoints; resume: "
                                 "by default the interrupted run's)")
        parser.add_argument("--keep", type=int, help=f"checkpoints kept (default {KEEP}; resume: the "
                                                     f"interrupted run's)")
        parser.add_argument("--log-json", metavar="FILE",
                            help="write one JSON line per report (step, time, steps/s, ETA, "
                                 "contacts, iterations) to FILE")
        parser.add_argument("--log-every", type=int, metavar="N",
                            help="steps between reports (default: the scene's output.every)")
    rs.add_argument("dir", help="the output directory of the interrupted run")
    rs.add_argument("--quiet", action="store_true", help="no progress bar or summary line")
    rs.set_defaults(func=cmd_resume)
    r.set_defaults(func=cmd_run)
    pl = sub.add_parser("plot", help="figures of a run's output directory: energy budget, probe "
                                     "histories, contact statistics, and the force chains of a run "
                                     "with a series (needs matplotlib)")
    pl.add_argument("dir", help="the output directory of ddaframe run")
    pl.add_argument("--out", help="directory for the figures (default: DIR/plots)")
    pl.add_argument("--quiet", action="store_true", help="do not list the figures written")
    pl.set_defaults(func=cmd_plot)
    c = sub.add_parser("check", help="validate a scene without running it")
    c.add_argument("scene")
    c.add_argument("--explicit-limit", action="store_true",
                   help="also print the explicit (central-difference) limit 2 / omega_max of the initial "
                        "state and where dt is against it (an eigenvalue problem: seconds for a large scene)")
    c.set_defaults(func=cmd_check)
    pk = sub.add_parser("pack", help="deposit a scene's discs under gravity until they settle and "
                                     "write them as a disc file ({file: ...} in a scene; "
                                     "docs/packings.md)")
    pk.add_argument("scene")
    pk.add_argument("--out", required=True, metavar="FILE.csv", help="the disc file to write")
    pk.add_argument("--kinetic-fraction", type=float, default=1e-3, metavar="F",
                    help="settled when the kinetic energy is at most F times the largest seen, "
                         "at 5 consecutive steps from step 10 on (default 1e-3)")
    pk.add_argument("--max-steps", type=int, metavar="N",
                    help="steps at most (default: the scene's); not settled by then: exit 3, "
                         "nothing written")
    pk.add_argument("--group", action="append", metavar="NAME",
                    help="write only the discs of this group (repeatable; default all discs)")
    pk.add_argument("--overwrite", action="store_true", help="replace an existing FILE.csv")
    pk.add_argument("--quiet", action="store_true", help="no progress bar or summary line")
    pk.set_defaults(func=cmd_pack)
    t = sub.add_parser("terms", help="list the registered terms")
    t.add_argument("--json", action="store_true", help="full metadata of every term as JSON")
    t.set_defaults(func=cmd_terms)
    v = sub.add_parser("validate", help="reproduce the paper's sections 3-4 and closed forms; "
                                        "one table with error and run time",
                       epilog_from=_validate_epilog)
    v.add_argument("--quick", action="store_true",
                   help="baseline of every case only (no variants); about 10 to 25 s on 2 cores")
    v.add_argument("--case", action="append", metavar="NAME",
                   help="run only this case (repeatable; the cases are listed below)")
    v.add_argument("--json", metavar="FILE", help="write the records as a JSON list")
    v.add_argument("--plots", metavar="DIR", help="write the figures (PNG) to this directory")
    v.add_argument("--quiet", action="store_true", help="no progress lines")
    v.set_defaults(func=cmd_validate)
    sub.add_parser("bench", add_help=False,
                   help="performance benchmark: scaled rockfall scenes and Case 4 on one thread, "
                        "the large beds also on every core (ddaframe bench --help)")
    st = sub.add_parser("study", help="error against run time over a ladder of time steps, "
                                      "integrators and solvers (work-precision)")
    st.add_argument("scene")
    st.add_argument("--dt", help="comma-separated time steps, e.g. 1e-3,5e-4,2e-4")
    st.add_argument("--tolerance", help="comma-separated tolerances of error-controlled steps "
                    "(time.tolerance), e.g. 1e-2,1e-3,1e-4; drawn beside the --dt ladder")
    st.add_argument("--first-dt", type=float, help="first step of the --tolerance runs (default: "
                    "the largest --dt, or the run time / 100)")
    st.add_argument("--integrator", default="shi",
                    help="comma-separated: shi, trapezoidal, generalized_alpha, conserving, central_difference "
                         "(default shi)")
    st.add_argument("--solver", default="direct", help="comma-separated: auto, direct, cg (default direct)")
    st.add_argument("--end", type=float, help="simulated time in s (default: the scene's)")
    st.add_argument("--reference-dt", type=float,
                    help="dt of the finer reference run for probes without a closed form "
                         "(default: the smallest --dt / 4; with --tolerance alone, the runs' smallest "
                         "mean step / 4)")
    st.add_argument("--json", metavar="FILE", help="write the runs, references and orders as JSON")
    st.add_argument("--plot", metavar="FILE", help="write the work-precision diagram (PNG)")
    st.add_argument("--quiet", action="store_true", help="no progress lines")
    st.set_defaults(func=cmd_study)
    sw = sub.add_parser("sweep", help="run a scene over a grid or list of changes on Dask (a local "
                                      "cluster or --scheduler): one output directory per run, one "
                                      "CSV and plot (docs/sweeps.md)")
    sw.add_argument("sweep", metavar="SWEEP.yaml", help="the sweep file: base scene, set, grid, "
                                                        "runs, collect, labels, plot")
    sw.add_argument("--out", metavar="DIR",
                    help="output directory (default: ./NAME in the current directory, NAME being "
                         "the sweep file's name without .yaml); running the sweep again into it "
                         "reuses its finished runs")
    sw.add_argument("--scheduler", metavar="ADDRESS",
                    help="run on the Dask cluster whose scheduler is at ADDRESS (e.g. "
                         "tcp://192.168.1.5:8786) instead of a local cluster")
    sw.add_argument("--workers", type=int, metavar="N",
                    help="worker processes of the local cluster, one thread each (default: the "
                         "number of CPUs, at most the number of runs to do)")
    sw.add_argument("--quiet", action="store_true", help="no progress lines or summary line")
    sw.set_defaults(func=cmd_sweep)
    for parser in (r, rs, v, st, pk):
        parser.add_argument("--threads", type=int, metavar="N",
                            help="threads of the compiled kernels (default: NUMBA_NUM_THREADS, else "
                                 "OMP_NUM_THREADS, else every core); the results are the same for "
                                 "every count")
    return p


def cmd_bench(argv) -> int:
    try:
        bench = _validation("bench.run", option="bench")
    except _InputError as exc:
        print(f"ddaframe: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    return bench.main(argv)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv and argv[0] == "bench":              # its own options (validation/bench/run.py)
        return cmd_bench(argv[1:])
    args = build_parser().parse_args(argv)
    from .memory import keep_freed_memory
    keep_freed_memory()        # freed arrays stay in the process for the next step (memory.py)
    try:
        from . import kernels
        kernels.check_choice()
        if getattr(args, "threads", None) is not None:
            try:
                kernels.set_threads(args.threads)
            except kernels.ThreadsError as exc:      # named as the option it came from
                raise_input("--" + str(exc))
        # a blow-up is reported by the health checks, in one line (NumericalError below);
        # numpy's floating-point warnings on the way there (overflow, invalid) would print
        # source lines before it. Silenced here only: the API keeps numpy's settings.
        import numpy as np
        with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
            return args.func(args)
    except NumericalError as exc:
        print(f"ddaframe: numerical stop: {exc}", file=sys.stderr)
        return EXIT_NUMERICAL
    except DdaError as exc:
        print(f"ddaframe: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("ddaframe: interrupted", file=sys.stderr)
        return 130
    except MemoryError as exc:   # (numpy's _ArrayMemoryError names the array it could not make)
        print(f"ddaframe: out of memory: {one_line(exc) or 'an allocation failed'}; a scene whose discs "
              f"crowd into a few contact cells (many at one point, or a huge contact.detection.skin) "
              f"makes a candidate pair of every two of them", file=sys.stderr)
        return 1
    except BrokenPipeError:      # the reader of the output left (ddaframe terms --json | head):
        import os                # quiet, as a program killed by SIGPIPE (128 + 13); the
        devnull = os.open(os.devnull, os.O_WRONLY)     # flush at exit goes nowhere
        os.dup2(devnull, sys.stdout.fileno())
        return 141


if __name__ == "__main__":
    sys.exit(main())
