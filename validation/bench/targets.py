"""The performance targets of the benchmark and their judgement from its records."""
from __future__ import annotations

CASE4_STEPS = 250
TARGETS = {
    "us_per_disc_step_at_40k": 1.0,       # whole step, implicit solve included
    "scaling_160k_over_4k": 1.5,
    "peak_bytes_per_disc_at_160k": 2000.0,
    "case4_250_steps_s": 1.0,
    "stiff_rockfall_ms_per_step": 3.0,     # the shared stiff scenes (worker.STIFF_SCENES)
    "stiff_column_ms_per_step": 5.0,
    "thread_speedup_at_160k_on_2": 1.7,    # 2 threads against 1, the same results
    "ratio_to_lammps_multi_at_40k": 2.5,   # us/disc-step over LAMMPS multi, alternating processes
}


def evaluate(data: dict) -> dict:
    """Each target: its limit, the measured value and whether it is met (None: not measured)."""
    fast = {r["discs_requested"]: r for r in data["runs"] if r["kernels"] == data["kernels"]}
    out = {}

    def put(key, value, ok):
        out[key] = {"limit": TARGETS[key], "value": value, "met": ok}

    r40, r4, r160 = fast.get(40_000), fast.get(4_000), fast.get(160_000)
    v = r40["us_per_disc_step"] if r40 else None
    put("us_per_disc_step_at_40k", v, None if v is None else v <= TARGETS["us_per_disc_step_at_40k"])
    v = r160["us_per_disc_step"] / r4["us_per_disc_step"] if (r160 and r4) else None
    put("scaling_160k_over_4k", v, None if v is None else v <= TARGETS["scaling_160k_over_4k"])
    v = r160["peak_bytes_per_disc"] if r160 else None
    put("peak_bytes_per_disc_at_160k", v, None if v is None else v <= TARGETS["peak_bytes_per_disc_at_160k"])
    c4 = [r for r in data.get("case4", []) if r["kernels"] == data["kernels"] and r["solver"] == "auto"]
    v = c4[0]["s_per_step"] * CASE4_STEPS if c4 else None
    put("case4_250_steps_s", v, None if v is None else v < TARGETS["case4_250_steps_s"])
    for name in ("stiff_rockfall", "stiff_column"):
        key = f"{name}_ms_per_step"
        rs = [r for r in data.get("stiff", []) if r["scene"] == name and r.get("ldl", True)]
        v = rs[0]["s_per_step"] * 1e3 if rs else None
        put(key, v, None if v is None else v <= TARGETS[key])
    tr = [r for r in data.get("thread_runs", []) if r["discs_requested"] == 160_000 and r["threads"] == 2]
    v = tr[0]["speedup"] if tr else None
    put("thread_speedup_at_160k_on_2", v, None if v is None else v >= TARGETS["thread_speedup_at_160k_on_2"]
        and tr[0]["identical"])
    lp = data.get("lammps_pairs")
    v = lp["ratio"] if lp else None
    put("ratio_to_lammps_multi_at_40k", v, None if v is None else v <= TARGETS["ratio_to_lammps_multi_at_40k"])
    return out
