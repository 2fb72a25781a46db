"""The performance benchmark: scaled rockfall scenes and the paper's Case 4, timed per
disc and per step on one thread.

    python -m ddaframe_validation.bench [--sizes 400,4k,40k,160k] [--repeats 3]
        [--baseline-sizes 400,4k,40k] [--json FILE] [--doc FILE] [--plot FILE]
    ddaframe bench ...                     (the same)
    python -m ddaframe_validation.bench --from-json docs/performance.json --doc docs/performance.md

Every measurement runs in its own process (``worker.py``) with OMP_NUM_THREADS,
OPENBLAS_NUM_THREADS, MKL_NUM_THREADS and NUMBA_NUM_THREADS set to 1 before numpy loads,
so each size's peak memory is its own. Only the time loop is timed (the scene's set-up
and the first step, which compiles or loads the kernels, are reported separately); each
repeat is a fresh model, and the repeat with the median wall time is reported whole
(its phase split and iteration counts). The baseline, measured in the same run, is the
pure-numpy kernel path on the same scenes. The ``--thread-sizes`` beds run once more with
NUMBA_NUM_THREADS = ``--threads`` (every other variable 1), alternating with one-thread
runs, and the end states of all of them are compared by their SHA-256.
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from pathlib import Path

from ddaframe.errors import one_line

from .scene import SIZES
from .targets import CASE4_STEPS, evaluate
from .worker import THREAD_VARIABLES

class BenchError(Exception):
    """Bad arguments (one line, exit 2)."""


def parse_sizes(text: str, name: str) -> list[int]:
    out = []
    for part in (p.strip() for p in text.split(",") if p.strip()):
        if part in SIZES:
            out.append(SIZES[part])
            continue
        try:
            value = int(float(part))
        except ValueError:
            raise BenchError(f"{name}: {part!r} is not a size; allowed: {', '.join(SIZES)} or a "
                             f"disc count >= 20") from None
        if value < 20:
            raise BenchError(f"{name}: {part!r} is too small; allowed: a disc count >= 20")
        from ddaframe.scene.build import MAX_DISCS
        if value > MAX_DISCS:
            raise BenchError(f"{name}: {part!r} is too large; allowed: a disc count <= {MAX_DISCS:,} "
                             f"(the most a scene holds)")
        out.append(value)
    if not out and name == "--sizes":
        raise BenchError(f"{name}: empty; allowed: comma-separated sizes such as 400,4k,40k")
    return out


def steps_for(discs: int) -> int:
    """Steps per repeat: about 4e6 disc-steps, between 10 and 250."""
    return int(min(250, max(10, 4_000_000 // max(discs, 1))))


def run_worker(args: list[str], threads: int = 1) -> dict:
    """One measurement in its own process: every thread variable 1, except NUMBA_NUM_THREADS
    (the compiled kernels' pool) = ``threads``."""
    env = dict(os.environ, **{v: "1" for v in THREAD_VARIABLES})
    env["NUMBA_NUM_THREADS"] = str(threads)
    proc = subprocess.run([sys.executable, "-m", "ddaframe_validation.bench.worker", *args],
                          capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"benchmark worker failed ({' '.join(args)}):\n{proc.stderr.strip()}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def run_ceiling(threads: int) -> dict:
    """``ceiling.measure`` in its own process, numba's pool of ``threads`` threads."""
    env = dict(os.environ, **{v: "1" for v in THREAD_VARIABLES})
    env["NUMBA_NUM_THREADS"] = str(threads)
    proc = subprocess.run([sys.executable, "-m", "ddaframe_validation.bench.ceiling", "--threads",
                           str(threads)], capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"benchmark ceiling failed:\n{proc.stderr.strip()}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def machine() -> dict:
    import numpy
    import scipy
    info = {"python": platform.python_version(), "numpy": numpy.__version__, "scipy": scipy.__version__,
            "platform": platform.platform(), "cpus": os.cpu_count()}
    try:
        with open("/proc/cpuinfo") as f:
            names = [line.split(":", 1)[1].strip() for line in f if line.startswith("model name")]
        info["cpu"] = names[0] if names else platform.processor()
    except OSError:
        info["cpu"] = platform.processor()
    try:
        import numba
        info["numba"] = numba.__version__
    except ImportError:
        info["numba"] = None
    return info


def cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def bed_args(discs: int, repeats: int, kernels: str, laws: str, rigid: bool, *extra: str) -> list[str]:
    """The worker's arguments for the rockfall bed of ``discs`` discs (its steps_for steps)."""
    return (["--discs", str(discs), "--steps", str(steps_for(discs)), "--repeats", str(repeats),
             "--kernels", kernels, "--laws", laws] + (["--rigid"] if rigid else []) + list(extra))


def measure_threads(sizes, threads: int, repeats: int, kernels: str, laws: str, rigid: bool, log=print) -> list:
    """One thread against ``threads`` threads at each size, in alternating worker processes
    (1, N, 1, N: the machine's drift falls on both), each the median of ``repeats``; the
    speed-up is the ratio of the means of the two pairs' times."""
    out = []
    for n in sizes:
        args = bed_args(n, repeats, kernels, laws, rigid)
        runs = {1: [], threads: []}
        for _ in range(2):
            for t in (1, threads):
                runs[t].append(run_worker(args, threads=t))
        one, many = (min(runs[t], key=lambda r: r["s_per_step"]) for t in (1, threads))
        t1 = sorted(r["s_per_step"] for r in runs[1])
        tn = sorted(r["s_per_step"] for r in runs[threads])
        row = {"discs": one["discs"], "discs_requested": n, "threads": threads, "steps": one["steps"],
               "s_per_step_1": t1, "s_per_step_n": tn,
               "speedup": (sum(t1) / len(t1)) / (sum(tn) / len(tn)),
               "phases_1": one["phases_s_per_step"], "phases_n": many["phases_s_per_step"],
               "kernel_threads": [one["kernel_threads"], many["kernel_threads"]],
               "identical": len({r["state_sha256"] for r in runs[1] + runs[threads]}) == 1}
        out.append(row)
        log(f"  threads {threads} at {row['discs']:>7d} discs: speed-up {row['speedup']:.2f} "
            f"({row['s_per_step_1'][0] * 1e3:.1f} -> {row['s_per_step_n'][0] * 1e3:.1f} ms/step), "
            f"state {'identical' if row['identical'] else 'DIFFERS'}")
    return out


def measure_all(sizes, baseline_sizes, repeats: int, case4: bool, lammps_sizes, log=print,
                laws: str = "default", rigid: bool = False, loaded_sizes=(), stiff_steps: int = 0,
                thread_sizes=(), threads: int = 1) -> dict:
    from ddaframe import kernels
    fast = "numba" if "numba" in kernels.available() else "numpy"
    data = {"machine": machine(), "kernels": fast, "baseline_kernels": "numpy", "repeats": repeats,
            "threads": {v: "1" for v in THREAD_VARIABLES}, "laws": laws, "rigid": rigid, "runs": [], "case4": [],
            "lammps": [], "loaded": [], "stiff": []}
    plan = [(n, fast) for n in sizes]
    if fast != "numpy":
        plan += [(n, "numpy") for n in baseline_sizes]
    for n, kern in plan:
        r = run_worker(bed_args(n, repeats, kern, laws, rigid))
        r["discs_requested"] = n
        data["runs"].append(r)
        log(f"  {kern:6s} {r['discs']:>7d} discs: {r['us_per_disc_step']:.3f} us/disc-step "
            f"({r['s_per_step'] * 1e3:.2f} ms/step, {r['steps']} steps x {repeats})")
    for n in loaded_sizes:        # the settled, loaded bed beside the open one
        try:
            r = run_worker(bed_args(n, repeats, fast, laws, rigid, "--bed", "loaded"))
        except RuntimeError as exc:   # (a settling that stops on a health check)
            reason = str(exc).strip().splitlines()[-1]
            data.setdefault("not_measured", []).append({"bed": "loaded", "discs_requested": n, "reason": reason})
            log(f"  loaded {n:>7d} discs: not measured: {reason}")
            continue
        r["discs_requested"] = n
        data["loaded"].append(r)
        log(f"  loaded {r['discs']:>7d} discs: {r['us_per_disc_step']:.3f} us/disc-step "
            f"({r['s_per_step'] * 1e3:.2f} ms/step, {r['closed']} of {r['contacts']} contacts closed)")
    if stiff_steps:              # the shared stiff scenes, beside SuperLU's LU for the direct solves
        from .worker import STIFF_SCENES
        for name in STIFF_SCENES:
            for ldl in (True, False):
                r = run_worker(["--scene", name, "--steps", str(stiff_steps), "--repeats",
                                str(min(repeats, 3)), "--kernels", fast] + ([] if ldl else ["--no-ldl"]))
                data["stiff"].append(r)
                w = r["solver_work_per_step"]
                log(f"  {name} ({r['direct_method']}): {r['s_per_step'] * 1e3:.2f} ms/step, "
                    f"{r['contact_iterations_per_step']:.2f} rounds, {w['factorizations']:.2f} factorizations, "
                    f"{w['cg_attempts']:.2f} cg attempts per step")
    if case4:
        for kern, solver in [(fast, "auto"), (fast, "direct")] + ([("numpy", "auto")] if fast != "numpy" else []):
            r = run_worker(["--scene", "case4", "--steps", str(CASE4_STEPS), "--repeats", str(repeats),
                            "--kernels", kern, "--solver", solver])
            data["case4"].append(r)
            log(f"  case 4 {kern}/{solver}: {r['s_per_step'] * CASE4_STEPS:.3f} s for {CASE4_STEPS} steps")
    data["thread_runs"] = []
    if thread_sizes and threads > 1 and fast != "numpy":
        data["thread_runs"] = measure_threads(thread_sizes, threads, repeats, fast, laws, rigid, log)
        data["ceiling"] = run_ceiling(threads)
        log(f"  this machine on {threads} threads: compute-bound loop {data['ceiling']['compute_speedup']:.2f}x, "
            f"streaming loop {data['ceiling']['stream_speedup']:.2f}x")
    elif thread_sizes:
        log(f"  threads: not measured ({'one core' if threads <= 1 else 'no compiled kernels'})")
    if lammps_sizes:
        data["lammps"] = _lammps(lammps_sizes, log)
        if 40_000 in lammps_sizes and data["lammps"]:
            data["lammps_pairs"] = lammps_pairs(40_000, 2, repeats, fast, laws, rigid, log)
    data["targets"] = evaluate(data)
    return data


def _lammps_run(sizes, neighbor: str) -> list | None:
    """LAMMPS at ``sizes`` in its own process (one thread), or None when it failed."""
    import tempfile
    env = dict(os.environ, **{v: "1" for v in THREAD_VARIABLES})
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "lammps.json"
        proc = subprocess.run([sys.executable, "-m", "ddaframe_validation.bench.lammps_baseline",
                               "--sizes", ",".join(str(n) for n in sizes), "--neighbor", neighbor,
                               "--json", str(path)], capture_output=True, text=True, env=env)
        if proc.returncode != 0 or not path.is_file():
            return None
        return json.loads(path.read_text())


def lammps_pairs(discs: int, pairs: int, repeats: int, kernels: str, laws: str, rigid: bool, log=print) -> dict | None:
    """ddaframe and LAMMPS (``multi``) at one size in alternating processes (D, L, D, L):
    the machine's drift within a run falls on both, so their ratio is the one to judge."""
    try:
        import lammps  # noqa: F401
    except ImportError:
        return None
    ours, theirs = [], []
    for _ in range(pairs):
        r = run_worker(bed_args(discs, repeats, kernels, laws, rigid))
        ours.append(r["us_per_disc_step"])
        rows = _lammps_run([discs], "multi")
        if rows is None:
            return None
        theirs.append(rows[0]["us_per_particle_step"])
    ratio = (sum(ours) / len(ours)) / (sum(theirs) / len(theirs))
    log(f"  alternating at {discs} discs: ddaframe {', '.join(f'{v:.3f}' for v in ours)}, LAMMPS multi "
        f"{', '.join(f'{v:.3f}' for v in theirs)} us per disc-step: ratio {ratio:.2f}")
    return {"discs_requested": discs, "ddaframe_us_per_disc_step": ours,
            "lammps_multi_us_per_particle_step": theirs, "ratio": ratio}


def _lammps(sizes, log) -> list:
    """The explicit DEM baseline (lammps_baseline.py), when the LAMMPS Python module is
    installed (pip install 'lammps[mpi]'): both neighbour-list styles, one thread."""
    try:
        import lammps  # noqa: F401
    except ImportError:
        log("  lammps: not installed (pip install 'lammps[mpi]'); no explicit-DEM baseline")
        return []
    out = []
    for neighbor in ("bin", "multi"):
        rows = _lammps_run(sizes, neighbor)
        if rows is None:
            log(f"  lammps ({neighbor}): failed")
            continue
        for r, n in zip(rows, sizes):
            r["neighbor"], r["discs_requested"] = neighbor, n
            out.append(r)
            log(f"  lammps {neighbor:5s} {r['discs']:>7d} particles: {r['us_per_particle_step']:.3f} us/particle-step")
    return out


#: the keys of a bench JSON (``--json``) that the page and the figure read
MEASUREMENT_KEYS = ("machine", "kernels", "baseline_kernels", "runs", "lammps")


def _read_measurements(path: str) -> dict:
    """The measurements of a ``--json`` file, or a BenchError naming what is wrong with it."""
    if not Path(path).is_file():
        raise BenchError(f"--from-json: no such file {path!r}")
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise BenchError(f"--from-json: {path!r} is not a JSON file ({one_line(exc)}); allowed: the "
                         f"--json file of a ddaframe bench run") from None
    missing = [k for k in MEASUREMENT_KEYS if k not in data] if isinstance(data, dict) else list(MEASUREMENT_KEYS)
    if missing:
        raise BenchError(f"--from-json: {path!r} has no {missing[0]!r}; allowed: the --json file of a "
                         f"ddaframe bench run")
    return data


def main(argv=None) -> int:
    from ddaframe.cli import Parser      # (one-line errors, as the other commands)
    argv = list(sys.argv[1:] if argv is None else argv)
    if "--solution" in argv:            # time to solution against LAMMPS: its own options
        from . import solution
        argv.remove("--solution")
        return solution.main(argv)
    p = Parser(prog="ddaframe bench", error_prefix="ddaframe bench", description=__doc__.split("\n\n")[0])
    p.add_argument("--solution", action="store_true",
                   help="time to solution against LAMMPS on the same physics instead "
                        "(validation/bench/solution.py; ddaframe bench --solution --help)")
    p.add_argument("--sizes", default="400,4k,40k,160k",
                   help="comma-separated disc counts (400, 4k, 40k, 160k or numbers)")
    p.add_argument("--baseline-sizes", default="400,4k,40k",
                   help="sizes also run on the pure-numpy kernels (the baseline); '' for none")
    p.add_argument("--repeats", type=int, default=5, help="repeats per size; the median is reported")
    p.add_argument("--no-case4", action="store_true", help="skip the paper's Case 4 (553 sand discs)")
    p.add_argument("--lammps", default="", help="sizes to time LAMMPS on, if installed (e.g. 4k,40k)")
    p.add_argument("--loaded-sizes", default="4k,40k",
                   help="sizes also run with the bed settled under gravity first (every contact that "
                        "carries weight closed); '' for none")
    p.add_argument("--stiff-steps", type=int, default=100,
                   help="timed steps of each shared stiff scene (validation/scenes/: the stiff rockfall "
                        "from the impact, the stiff column mid-collapse), with and without the L D L^T "
                        "direct solve; 0 for none")
    p.add_argument("--laws", default="default", choices=("default", "hertz_mindlin"),
                   help="contact laws of the rockfall scenes: the paper's linear laws, or hertz + "
                   "mindlin + rolling_resistance (plugins/)")
    p.add_argument("--rigid", action="store_true",
                   help="every disc of the rockfall scenes rigid (materials.*.rigid: 3 unknowns per disc)")
    p.add_argument("--thread-sizes", default="40k,160k",
                   help="sizes also run on --threads threads, alternating with one-thread runs; '' for none")
    p.add_argument("--threads", type=int, default=cores(),
                   help=f"threads of the --thread-sizes runs (default: the cores, here {cores()})")
    p.add_argument("--json", metavar="FILE", help="write the measurements as JSON")
    p.add_argument("--doc", metavar="FILE", help="write the performance page (Markdown)")
    p.add_argument("--plot", metavar="FILE", help="write the us/disc-step against size figure")
    p.add_argument("--from-json", metavar="FILE", help="do not measure: build --doc/--plot from this JSON")
    a = p.parse_args(argv)
    try:
        sizes = parse_sizes(a.sizes, "--sizes")
        baseline = parse_sizes(a.baseline_sizes, "--baseline-sizes")
        lammps_sizes = parse_sizes(a.lammps, "--lammps")
        loaded_sizes = parse_sizes(a.loaded_sizes, "--loaded-sizes")
        thread_sizes = parse_sizes(a.thread_sizes, "--thread-sizes")
        if a.threads < 1:
            raise BenchError(f"--threads: must be >= 1; got {a.threads}")
        if a.repeats < 1:
            raise BenchError(f"--repeats: must be >= 1; got {a.repeats}")
        if a.stiff_steps < 0:
            raise BenchError(f"--stiff-steps: must be >= 0; got {a.stiff_steps}")
        for opt, path in (("--json", a.json), ("--doc", a.doc), ("--plot", a.plot)):
            if path and Path(path).is_dir():
                raise BenchError(f"{opt}: {path!r} is a directory; allowed: a file path")
            if path and not Path(path).resolve().parent.is_dir():
                raise BenchError(f"{opt}: directory of {path!r} does not exist")
        if a.plot:
            try:
                import matplotlib  # noqa: F401
            except ImportError:
                raise BenchError("--plot: needs matplotlib (pip install 'ddaframe[plots]')") from None
        if a.from_json:
            data = _read_measurements(a.from_json)
            if not (a.json or a.doc or a.plot):
                raise BenchError("--from-json: nothing to write; allowed: with --doc, --plot or --json")
    except BenchError as exc:
        print(f"ddaframe bench: error: {exc}", file=sys.stderr)
        return 2
    from . import report
    if not a.from_json:
        print(f"benchmark: one thread ({a.threads} for --thread-sizes), {a.repeats} repeats, median")
        data = measure_all(sizes, baseline, a.repeats, not a.no_case4, lammps_sizes, laws=a.laws,
                           rigid=a.rigid, loaded_sizes=loaded_sizes, stiff_steps=a.stiff_steps,
                           thread_sizes=thread_sizes, threads=a.threads)
        print(report.table(data))
    if a.json:
        Path(a.json).write_text(json.dumps(data, indent=1) + "\n")
    if a.plot:
        report.plot(data, a.plot)
    if a.doc:
        figure = os.path.relpath(Path(a.plot).resolve(), Path(a.doc).resolve().parent) if a.plot else None
        Path(a.doc).write_text(report.page(data, figure))
    return 0
