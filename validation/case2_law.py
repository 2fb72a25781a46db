"""What the time step changes in rockfall Case 2: the paper's shear law, not the integrator.

    python -m ddaframe_validation.case2_law --json docs/case2_law.json

(about 15 s on one core). The paper's ``shear_contact`` keeps no spring from one step to the
next: its stick force is ks times the step's tangential increment, a dashpot of coefficient
ks dt (docs/formulation.md section 4.9). So the scene it defines changes with dt. If that is
what moves Case 2's settlement with dt, a run at dt with ks is the same as one at dt' with
ks dt / dt': the runs below halve (or divide) ks at the paper's dt 1e-4 instead of dt, and
compare each with the run at the smaller dt and the paper's ks. docs/accuracy.md shows the
table (``section``); ``rockfall_case2_history`` there is the same scene with a history law.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from ddaframe_validation import stiff_rockfall

HERE = Path(__file__).resolve().parent
SCENE = HERE / "scenes" / "rockfall_case2.yaml"
END = stiff_rockfall.END        # 25 ms, the paper's settlement time
INTEGRATOR = "trapezoidal"
#: the paper's dt and shear stiffness (= the normal one, 1e4 kN/m)
DT, KS = 1e-4, 1e4
#: the products ks dt compared: each once with dt changed (ks = KS), once with ks (dt = DT)
PRODUCTS = (10.0, 0.5, 0.2, 0.1)


def settlement(dt: float, ks: float, scene: Path = SCENE, integrator: str = INTEGRATOR) -> dict:
    """The rock's (the last disc's) vertical displacement at 25 ms of Case 2 at dt with shear
    stiffness ks (``stiff_rockfall.run`` on this scene)."""
    r = stiff_rockfall.run(str(scene), integrator, dt, extra=[("time.steps", None), ("solver", "cg"),
                                                              ("contact.shear.stiffness", ks)])
    if r["stopped"]:
        raise RuntimeError(f"Case 2 at dt {dt:g}, ks {ks:g} stopped: {r['stopped']}")
    return {"dt": dt, "ks": ks, "ks_dt": ks * dt, "uy": r["uy"], "wall_s": r["wall_s"]}


def run(progress=print) -> dict:
    base = settlement(DT, KS)
    progress(f"dt {DT:g}, ks {KS:g}: {base['uy']:.6g} m")
    pairs = []
    for p in PRODUCTS:
        by_dt, by_ks = settlement(p / KS, KS), settlement(DT, p / DT)
        progress(f"ks dt {p:g}: dt {by_dt['dt']:g} -> {by_dt['uy']:.6g} m, ks {by_ks['ks']:g} -> {by_ks['uy']:.6g} m")
        pairs.append({"ks_dt": p, "by_dt": by_dt, "by_ks": by_ks})
    return {"scene": "validation/scenes/rockfall_case2.yaml", "integrator": INTEGRATOR, "end": END,
            "base": base, "pairs": pairs}


def _pct(x: float) -> str:
    return f"{100 * x:+.2f} %"


def section(data: dict | None, history: dict | None = None) -> str:
    """docs/accuracy.md's section (``history``: the study of rockfall_case2_history, if run)."""
    if data is None:
        return ""
    b = data["base"]["uy"]
    out = ["## What dt changes in Case 2: the paper's shear law", "",
           "Generated from `docs/case2_law.json` (`python -m ddaframe_validation.case2_law --json "
           "docs/case2_law.json`). The paper's `shear_contact` keeps no spring from step to step: its "
           "stick force is ks times the step's tangential increment, a dashpot of coefficient ks dt "
           "(docs/formulation.md §4.9), so the scene it defines changes with dt. Below, Case 2 "
           f"(`{data['integrator']}`, solver cg) is run at the paper's dt {DT:g} and ks {KS:g} "
           f"(settlement {b:.6g} m), then with the product ks dt changed once through dt (ks kept) "
           "and once through ks (dt kept at the paper's):", "",
           "| ks dt | dt changed: dt, settlement | ks changed: ks, settlement | move from ks dt = 1 "
           "(dt changed) | the two runs differ by | difference / move |", "|---|---|---|---|---|---|"]
    share = {}
    for p in data["pairs"]:
        u1, u2 = p["by_dt"]["uy"], p["by_ks"]["uy"]
        share[p["ks_dt"]] = abs(u2 - u1) / abs(u1 - b)
        out.append(f"| {p['ks_dt']:g} | {p['by_dt']['dt']:g}, {u1:.6g} m | {p['by_ks']['ks']:g}, {u2:.6g} m "
                   f"| {_pct((u1 - b) / abs(b))} | {_pct((u2 - u1) / abs(u1))} | {share[p['ks_dt']]:.2f} |")
    near = [k for k in sorted(share) if share[k] <= 0.25]
    far = [k for k in sorted(share) if share[k] > 0.25]
    out += ["", "Where *difference / move* is small the settlement is a function of ks dt alone: "
            "changing ks moves it as changing dt does. That holds at ks dt = "
            + ", ".join(f"{k:g} ({share[k]:.2f})" for k in near)
            + (", not at " + ", ".join(f"{k:g} ({share[k]:.2f})" for k in far) if far else "")
            + ". So near the paper's dt the slow convergence of Case 2 in dt (below order 1 for every "
            "integrator, above) is mostly the law's dashpot changing with dt, a change of the scene "
            "and not an integration error, and no time-step error estimate can see it: the estimate "
            "measures how well a step integrates the scene it is given. Where ks dt is small the "
            "dashpot is weak and the integrators' own error and the slide take over."]
    if history is not None:
        errs = {(r["integrator"], r["dt"]): r["errors"]["settlement_25ms"] for r in history["runs"]
                if not r.get("tolerance") and r["solver"] == "cg" and not r["stopped"]}
        row = ", ".join(f"`{i}` {100 * errs[(i, DT)]:.2f} %" for i in ("shi", "trapezoidal", "generalized_alpha",
                                                                     "conserving") if (i, DT) in errs)
        out += ["", "With a shear law that keeps its spring (`cundall_strack`, ks = kn, the case "
                "*Rockfall Case 2 with a history shear law* above), the same scene at dt 1e-4 is off its "
                f"finer run by {row}."]
    out.append("")
    return "\n".join(out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ddaframe_validation.case2_law")
    ap.add_argument("--json", type=Path, required=True, help="write the runs here")
    args = ap.parse_args(argv)
    data = run()
    args.json.write_text(json.dumps(data, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
