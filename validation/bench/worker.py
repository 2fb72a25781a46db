"""One benchmark measurement, run in its own process (so that the thread counts are set
before numpy loads and the peak memory is this size's alone). Prints one JSON line.

    python -m ddaframe_validation.bench.worker --discs 40000 --steps 50 --repeats 3
"""
from __future__ import annotations

import argparse
import gc
import hashlib
import json
import os
import resource
import statistics
import sys
from time import perf_counter


def _peak_rss_bytes() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024     # Linux: kB


def _current_rss_bytes() -> int:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except OSError:
        return _peak_rss_bytes()


#: the shared stiff-contact scenes (validation/scenes/), and the steps run untimed before the
#: timed ones: the column is timed mid-collapse (t = 0.1 s), the rockfall from the impact
STIFF_SCENES = {"stiff_rockfall": ("rockfall_case1_rigid_stiff.yaml", 0),
                "stiff_column": ("column_collapse_stiff.yaml", 1000)}


def measure(scene: str, discs: int, steps: int, repeats: int, kernels: str, solver: str,
            laws: str = "default", rigid: bool = False, bed: str = "open", ldl: bool = True) -> dict:
    """``bed``: "open" (the bed as built, mostly unloaded) or "loaded" (settled under gravity
    first, ``scene.loaded_scene``; the settling is not timed). ``ldl``: False makes the direct
    solves SuperLU's LU (the baseline of the stiff scenes)."""
    if not ldl:
        os.environ["DDAFRAME_LDL"] = "0"
    import numpy as np      # (loaded here, after the thread counts are set)

    from ddaframe import kernels as kern
    from ddaframe.memory import keep_freed_memory
    from ddaframe.model import Model
    from ddaframe_validation import scenes as validation_scenes
    from .scene import loaded_scene, rockfall_scene

    kern.use(kernels)
    keep_freed_memory()         # as the ddaframe command does (ddaframe/memory.py)
    t0 = perf_counter()
    Model.from_dict(rockfall_scene(100, 2, solver=solver)).run()   # compiles (or loads) the kernels
    first = perf_counter() - t0
    gc.collect()
    baseline = _current_rss_bytes()     # the interpreter and the libraries, kernels loaded

    import shutil
    import tempfile
    folder = tempfile.mkdtemp(prefix="ddaframe-bench-")   # the loaded bed's disc file
    settled = (loaded_scene(discs, folder, steps, solver=solver, laws=laws, rigid=rigid)
               if bed == "loaded" else None)    # (its peak memory then includes the settling)

    start = None
    if scene in STIFF_SCENES:           # its state after the untimed steps, for every repeat
        from pathlib import Path
        file, warm = STIFF_SCENES[scene]
        stiff_path = Path(__file__).resolve().parents[1] / "scenes" / file
        start = Model.from_yaml(stiff_path).step(warm).state_dict() if warm else None

    def build():
        if scene in STIFF_SCENES:
            m = Model.from_yaml(stiff_path)
            if start is not None:
                m.load_state_dict(start)
            return m
        if scene == "case4":      # the paper's Case 4 as validated, with the solver chosen here
            return validation_scenes.model(validation_scenes.changed(
                validation_scenes.load("rockfall_case4"), {"solver": solver}))
        if settled is not None:
            return Model.from_dict(settled)
        return Model.from_dict(rockfall_scene(discs, steps, solver=solver, laws=laws, rigid=rigid))

    walls, setups, phases, solver_its, contact_its, builds, work = [], [], [], [], [], [], []
    model = None
    for _ in range(repeats):      # each repeat: a fresh model, its first ``steps`` steps
        model = None              # (the last repeat's model freed first: the peak is one model's)
        t0 = perf_counter()
        model = build()
        setups.append(perf_counter() - t0)
        counts = [0, 0]

        def count(m):
            counts[0] += m.last_stats.solver_iterations
            counts[1] += m.last_stats.contact_iterations

        t0 = perf_counter()
        model.run(steps, callback=count)
        walls.append(perf_counter() - t0)
        phases.append(dict(model.times.seconds))
        solver_its.append(counts[0] / steps)
        contact_its.append(counts[1] / steps)
        builds.append(model.contact_stage.verlet.builds)
        work.append({k: v / steps for k, v in model.solver.counters().items()})
        setup = statistics.median(setups)
    k = walls.index(statistics.median_low(walls))       # the median repeat, whole
    n = model.state.count
    # ru_maxrss is synced from per-thread RSS counters only every 64 page faults (Linux
    # SPLIT_RSS_COUNTING), so it may lag a resident size read earlier by up to 64 pages per
    # thread; a peak is at least every resident size measured
    peak = max(_peak_rss_bytes(), _current_rss_bytes(), baseline)
    st = model.state      # the end state (every repeat runs the same steps), to compare runs by
    digest = hashlib.sha256(b"".join(np.ascontiguousarray(a).tobytes() for a in (
        st.position, st.rotation, st.strain, st.rate))).hexdigest()
    shutil.rmtree(folder, ignore_errors=True)
    return {
        "scene": scene, "bed": bed, "ldl": ldl, "direct_method": model.solver.direct.method
        if hasattr(model.solver, "direct") else getattr(model.solver, "method", None), "laws": laws, "rigid": rigid, "discs": n, "steps": steps, "repeats": repeats, "kernels": kernels,
        "solver": solver, "setup_s": setup, "kernel_load_s": first,
        "wall_s": walls, "s_per_step": walls[k] / steps, "us_per_disc_step": walls[k] / steps / n * 1e6,
        "us_per_disc_step_min": min(walls) / steps / n * 1e6,
        "phases_s_per_step": {p: v / steps for p, v in phases[k].items()},
        "solver_iterations_per_step": solver_its[k], "contact_iterations_per_step": contact_its[k],
        "solver_work_per_step": work[k],    # solves, cg attempts / failures / iterations, factorizations
        "list_builds": builds[k], "contacts": int(model.last_stats.candidates),
        "closed": int(model.last_stats.closed),
        "peak_rss_bytes": peak, "baseline_rss_bytes": baseline,
        "peak_bytes_per_disc": peak / n, "model_bytes_per_disc": (peak - baseline) / n,
        "threads": {v: os.environ.get(v, "") for v in THREAD_VARIABLES},
        "kernel_threads": kern.threads(), "state_sha256": digest,
    }


THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--scene", default="lattice", choices=("lattice", "case4", *STIFF_SCENES))
    p.add_argument("--discs", type=int, default=4000)
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--kernels", default="numba")
    p.add_argument("--solver", default="auto")
    p.add_argument("--laws", default="default")
    p.add_argument("--rigid", action="store_true")
    p.add_argument("--bed", default="open", choices=("open", "loaded"))
    p.add_argument("--no-ldl", action="store_true", help="direct solves by SuperLU's LU")
    a = p.parse_args(argv)
    print(json.dumps(measure(a.scene, a.discs, a.steps, a.repeats, a.kernels, a.solver, a.laws, a.rigid,
                             a.bed, not a.no_ldl)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
