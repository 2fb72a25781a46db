"""Error against run time for the five cases of docs/accuracy.md, and the page itself.

    python -m ddaframe_validation.accuracy --json docs/accuracy.json --figures docs/figures
    python -m ddaframe_validation.accuracy --doc docs/accuracy.md --from-json docs/accuracy.json

The first command runs the studies (1.5 minutes on one core of the development machine,
`/usr/bin/time`) and draws one work-precision diagram per case (``--case NAME``,
repeatable, runs only those and keeps the JSON file's other cases); the second writes the
page from the JSON only, so every number in it is a measured one (a test regenerates it
and compares).
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import ddaframe
from ddaframe.study import run_study

HERE = Path(__file__).resolve().parent
BUNDLED = Path(ddaframe.__file__).resolve().parent / "scenes"
ROOT = HERE.parent          # the repository, when run from a checkout
LADDER = (1e-3, 5e-4, 2e-4, 1e-4, 5e-5)
ALL_INTEGRATORS = ("shi", "trapezoidal", "generalized_alpha", "conserving", "central_difference")
#: the lines also run with error-controlled steps (time.tolerance; first step the largest dt)
TOLERANCE_LINES = (("generalized_alpha", "cg"),)

#: name -> how the study is run and what the page says about the case
STUDIES = {
    "two_disc_collision": dict(
        scene=BUNDLED / "two_disc_collision.yaml", dts=LADDER, end=None,
        tolerances=(1e-3, 1e-4, 1e-5, 1e-6),
        title="Two-disc collision",
        about="Two equal discs (r 0.5 m, E 1e4, kp 1e4), head on at 1 m/s. Closed forms: the "
              "contact duration and the restitution of the linear contact with the discs' "
              "uniform strain (`validation/closed_forms.py`)."),
    "sliding_disc": dict(
        scene=HERE / "scenes" / "sliding_disc.yaml", dts=LADDER, end=None,
        tolerances=(1e-1, 1e-2, 1e-3),
        title="Disc sliding to rolling",
        about="A disc started sliding at 1 m/s on a flat support (Coulomb friction 0.5, stick "
              "spring 1e10). Closed forms: the rolling speed v0 q/(1+q) and spin -v/l "
              "(q = 2 (l/r)^2, l the lever to the contact point), averaged from 0.08 s on."),
    "wave_1d": dict(
        scene=HERE / "scenes" / "wave_1d.yaml", dts=LADDER, end=None,
        tolerances=(1e-2, 1e-3, 1e-4, 1e-5),
        title="1D wave (paper section 3.1, basic case)",
        about="Impact at 3 m/s on a row of 11 discs. No closed form for the discrete chain's "
              "arrival speed and peak strain: the reference is a finer run."),
    "rockfall_case2": dict(
        scene=HERE / "scenes" / "rockfall_case2.yaml", dts=LADDER + (2e-5,), end=0.025,
        tolerances=(1e-1, 3e-2, 1e-2, 3e-3, 1e-3),
        title="Rockfall Case 2 (paper section 4): settlement at 25 ms",
        about="436 discs: rock at 10 m/s on a hexagonal sand bed over the lining. The reference "
              "is a finer run; the paper's 0.143 m is compared in docs/validation.md."),
    "rockfall_case2_history": dict(
        scene=HERE / "scenes" / "rockfall_case2_history.yaml", dts=LADDER + (2e-5,), end=0.025,
        tolerances=(1e-1, 1e-2, 1e-3),
        title="Rockfall Case 2 with a history shear law",
        about="Case 2 with `cundall_strack` (a stick spring kept from step to step, ks = kn, "
              "friction 0.5) in place of the paper's `shear_contact`, whose stick spring acts on "
              "each step's increment only (section *What dt changes in Case 2* below). The "
              "reference is a finer run."),
}


def run_all(names, json_path: Path | None, figures: Path | None, progress=print,
            merge: bool = False) -> dict:
    """Run the studies ``names``; with ``merge`` the other cases of an existing ``json_path``
    are kept (in the order of ``STUDIES``), so that one case can be run again alone."""
    out = {}
    for name in names:
        spec = STUDIES[name]
        progress(f"study {name}")
        result = run_study(spec["scene"], list(spec["dts"]), ALL_INTEGRATORS, ("direct", "cg"),
                           end=spec["end"], progress=lambda m: progress(f"  {m}"),
                           tolerances=spec["tolerances"], tolerance_lines=TOLERANCE_LINES)
        out[name] = result.to_dict()
        out[name]["scene"] = _rel(out[name]["scene"])
        if figures is not None:
            from ddaframe import plots
            figures.mkdir(parents=True, exist_ok=True)
            plots.work_precision(result, figures / f"accuracy_{name}.png", title=spec["title"])
    out = _jsonable(out)        # NaN -> null, as in the file
    if merge and json_path is not None and json_path.is_file():
        kept = json.loads(json_path.read_text())
        kept.update(out)
        out = {n: kept[n] for n in STUDIES if n in kept}
    if json_path is not None:
        json_path.write_text(json.dumps(out, indent=1) + "\n")
    return out


def _jsonable(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, Path):
        return str(o)
    return o


# ---------------------------------------------------------------------------- the page


def _g(v) -> str:
    return "-" if v is None else f"{v:.3g}"


def _rel(path: str) -> str:
    """A scene path as the JSON and the page show it: relative to the repository. A
    relative path (the JSON's) is kept as it is, wherever ddaframe_validation is installed."""
    p = Path(path)
    if not p.is_absolute():
        return p.as_posix()
    try:
        return str(p.resolve().relative_to(ROOT))
    except ValueError:
        return p.name


def _line(r) -> str:
    return f"{r['integrator']}/{r['solver']}" + (" tolerance" if r.get("tolerance") else "")


def _step(r) -> str:
    """dt, or the tolerance of an error-controlled run."""
    return f"tolerance {r['tolerance']:g}" if r.get("tolerance") else f"{r['dt']:g}"


def probe_names(study: dict) -> list[str]:
    """The scene's own probes (the energy balance is reported, not used to choose)."""
    return [p for p in study["probes"] if p != "energy_balance"]


def cheapest(study: dict, level: float, controlled: bool | None = None):
    """The finished run of least wall time whose probe errors are all <= level (only the
    error-controlled runs, or only the fixed-step ones, when ``controlled`` says so)."""
    ok = [r for r in study["runs"] if not r["stopped"]
          and (controlled is None or bool(r.get("tolerance")) == controlled)
          and all(r["errors"][p] is not None and r["errors"][p] <= level for p in probe_names(study))]
    return min(ok, key=lambda r: r["wall_s"]) if ok else None


def study_section(name: str, study: dict) -> str:
    spec = STUDIES[name]
    names = study["probes"]
    out = [f"## {spec['title']}", "", spec["about"], "",
           f"Scene `{_rel(study['scene'])}`, simulated time {study['end']:g} s. "
           f"![work-precision {name}](figures/accuracy_{name}.png)", ""]
    out.append("| probe | reference | source | error |")
    out.append("|---|---|---|---|")
    for p in names:
        ref = study["references"][p]
        unit = study["units"].get(p) or ""
        out.append(f"| `{p}` | {ref['value']:.6g} {unit} | {ref['source']} | "
                   f"{'relative' if ref['relative'] else 'absolute'} |")
    out.append("")
    head = ["integrator/solver", "dt [s] or tolerance", "steps", "wall [s]", "contact it.", "solver it."]
    head += [f"err `{p}`" for p in names]
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + "|".join("---" for _ in head) + "|")
    for r in study["runs"]:
        errs = ["stopped" if r["stopped"] else _g(r["errors"][p]) for p in names]
        out.append(f"| {_line(r)} | {_step(r)} | {r['steps']} | {r['wall_s']:.3f} | "
                   f"{r['contact_iterations']} | {r['solver_iterations']} | " + " | ".join(errs) + " |")
    out.append("")
    out.append("Observed order (least-squares slope of log error against log dt, finished runs; "
               "for a tolerance line, against log tolerance: 1 when the error follows it):")
    out.append("")
    out.append("| integrator/solver | " + " | ".join(f"`{p}`" for p in names) + " |")
    out.append("|---|" + "|".join("---" for _ in names) + "|")
    for line, orders in study["orders"].items():
        out.append(f"| {line} | " + " | ".join(_g(orders[p]) for p in names) + " |")
    stops = [r for r in study["runs"] if r["stopped"]]
    if stops:
        out.append("")
        out.append(f"Stopped runs ({len(stops)}), each with its health message:")
        out.append("")
        for r in stops:
            setting = _step(r) if r.get("tolerance") else f"dt = {r['dt']:g}"
            out.append(f"- {_line(r)}, {setting}: {r['stopped']}")
    out.append("")
    out.append("Cheapest setting that reaches a given error in every probe of the case:")
    out.append("")
    out.append("| error at most | integrator/solver | dt [s] or tolerance | wall [s] |")
    out.append("|---|---|---|---|")
    for level in (1e-2, 1e-3, 1e-4):
        best = cheapest(study, level)
        if best is None:
            out.append(f"| {level:g} | none of the runs | - | - |")
        else:
            out.append(f"| {level:g} | {_line(best)} | {_step(best)} | {best['wall_s']:.3f} |")
    out.append("")
    if any(r.get("tolerance") for r in study["runs"]):
        out += ["Error-controlled against fixed steps (the cheapest run of each kind that reaches "
                "the error; the ratio is fixed wall / error-controlled wall, > 1 when the "
                "error-controlled run is cheaper):", "",
                "| error at most | cheapest fixed dt | cheapest tolerance | ratio |", "|---|---|---|---|"]
        for level in (1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4):
            fixed, ctl = cheapest(study, level, False), cheapest(study, level, True)
            if fixed is None and ctl is None:
                continue
            ratio = f"{fixed['wall_s'] / ctl['wall_s']:.2f}" if fixed and ctl else "-"
            out.append(f"| {level:g} | {_setting(fixed)} | {_setting(ctl)} | {ratio} |")
        out.append("")
    return "\n".join(out)


def _median(values):
    v = sorted(x for x in values if x is not None)
    return v[len(v) // 2] if v else None


def _fixed(study: dict) -> list[dict]:
    """The runs with steps of dt (not error-controlled)."""
    return [r for r in study["runs"] if not r.get("tolerance")]


def _order(study: dict, integrator: str):
    """Median observed order of the case's probes over the lines of one integrator."""
    return _median([o for line, od in study["orders"].items()
                    if line.startswith(integrator + "/") and not line.endswith("tolerance")
                    for p, o in od.items() if p in probe_names(study)])


def _floor(study: dict):
    """The error level when no line improves by 3x over the dt ladder (else None)."""
    spans = []
    for line in (x for x in study["orders"] if not x.endswith("tolerance")):
        errs = [max(r["errors"][p] for p in probe_names(study)) for r in study["runs"]
                if _line(r) == line and not r["stopped"]]
        if len(errs) >= 2:
            spans.append((errs[0] / errs[-1], errs[-1]))
    if spans and all(ratio < 3 for ratio, _ in spans):
        return _median([e for _, e in spans])
    return None


def _cg_agreement(study: dict):
    """Largest relative difference of a probe value between cg and direct, same integrator and dt."""
    by = {(r["integrator"], r["solver"], r["dt"]): r for r in _fixed(study) if not r["stopped"]}
    diffs = []
    for (integ, solver, dt), r in by.items():
        other = by.get((integ, "direct", dt))
        if solver == "cg" and other is not None:
            for p in probe_names(study):
                a, b = r["values"][p], other["values"][p]
                diffs.append(abs(a - b) / max(abs(b), 1e-300))
    return max(diffs) if diffs else None


def _cg_speedup(study: dict):
    """Median wall-time ratio direct / cg over the runs of the same integrator and dt."""
    by = {(r["integrator"], r["solver"], r["dt"]): r for r in _fixed(study) if not r["stopped"]}
    return _median([by[(i, "direct", dt)]["wall_s"] / r["wall_s"] for (i, solver, dt), r in by.items()
                    if solver == "cg" and (i, "direct", dt) in by])


def _largest_dt(study: dict, integrator: str, level: float):
    """Largest dt of an integrator's finished runs with every probe error <= level."""
    ok = [r["dt"] for r in _fixed(study) if r["integrator"] == integrator and not r["stopped"]
          and all(r["errors"][p] is not None and r["errors"][p] <= level for p in probe_names(study))]
    return max(ok) if ok else None


def explicit_limit(scene_path) -> float:
    """dt_crit = 2 / omega_max of the scene's initial state (ddaframe.spectrum)."""
    from ddaframe import Model, spectrum
    return spectrum.critical_time_step(Model.from_yaml(scene_path))


def _stiff_limits(stiff: dict) -> str:
    """The stiff rockfall's explicit limits, as its JSON has them."""
    lim = stiff.get("explicit_limits")
    if lim is None:
        return "explicit limit not recorded"
    return (f"explicit limit of its contacts {lim['frozen']:.2g} s (2 / omega_max with every stick spring "
            "sticking, `validation/bench/lammps_scene.py`'s `explicit_limits`: the rotation mode of the bed, "
            f"4 sqrt(ks / m), is the fastest; with the normal springs alone, {lim['frozen_normal']:.2g} s), "
            f"{lim['scene']:.2g} s with the discs' strain modes")


def _setting(run) -> str:
    if not run:
        return "not reached"
    step = _step(run) if run.get("tolerance") else f"dt {run['dt']:g}"
    return f"{_line(run)}, {step} ({run['wall_s']:.2f} s)"


def advice(data: dict) -> str:
    """The recommendation, from the measured tables."""
    out = ["## Which integrator and dt", "",
           "| case | median observed order " + " / ".join(ALL_INTEGRATORS) + " | cheapest for error <= 1e-2 | "
           "cheapest implicit for error <= 1e-2 | cheapest for error <= 1e-3 |",
           "|---|---|---|---|---|"]
    for name, study in data.items():
        implicit = dict(study, runs=[r for r in study["runs"] if r["integrator"] != "central_difference"])
        orders = " / ".join(_g(_order(study, i)) for i in ALL_INTEGRATORS)
        out.append(f"| {STUDIES[name]['title']} | {orders} | {_setting(cheapest(study, 1e-2))} | "
                   f"{_setting(cheapest(implicit, 1e-2))} | {_setting(cheapest(study, 1e-3))} |")
    out.append("")
    for name, study in data.items():
        floor = _floor(study)
        if floor is not None:
            out.append(f"- {STUDIES[name]['title']}: the error does not fall with dt (about {floor:.2g} at "
                       "every step); it is the closed form's own model error (see the case), so the "
                       "observed orders there mean nothing.")
    for name, study in data.items():
        cd = [r for r in study["runs"] if r["integrator"] == "central_difference"]
        stopped = [r["dt"] for r in cd if r["stopped"]]
        finished = [r["dt"] for r in cd if not r["stopped"]]
        if stopped:
            out.append(f"- {STUDIES[name]['title']}: `central_difference` stopped at dt >= {min(stopped):g} "
                       f"({len(stopped)} of {len(cd)} runs; each by the energy-growth monitor, with a "
                       "message, not NaN)" + (f" and finished at dt <= {max(finished):g}." if finished else "."))
    impl = [(name, r) for name, s in data.items() for r in s["runs"]
            if r["integrator"] != "central_difference" and r["stopped"]]
    total = sum(1 for s in data.values() for r in s["runs"] if r["integrator"] != "central_difference")
    out.append(f"- The implicit schemes finished {total - len(impl)} of their {total} runs.")
    agree = _median([_cg_agreement(s) for s in data.values()])
    worst = max((x for x in (_cg_agreement(s) for s in data.values()) if x is not None), default=None)
    rock = data.get("rockfall_case2")
    speed = _cg_speedup(rock) if rock else None
    out.append(f"- `cg` and `direct` solve the same system: their probe values agree to {_g(worst)} "
               f"(median case {_g(agree)}; the open-close iteration can take a different path when "
               "the solutions differ at the solver tolerance)"
               + (f"; on the 436-disc rockfall `cg` is {speed:.1f}x faster (median over the ladder)." if speed else "."))
    out += ["", "What to choose, from these numbers:", ""]
    smooth = [n for n in ("two_disc_collision", "wave_1d") if n in data]
    for name in smooth:
        study = data[name]
        big = {i: _largest_dt(study, i, 1e-3) for i in ALL_INTEGRATORS}
        finest = min(r["dt"] for r in study["runs"])
        out.append(f"- **{STUDIES[name]['title']}** (smooth, no friction): error <= 1e-3: "
                   + ", ".join(f"dt <= {_g(big[i])} with `{i}`" if big[i]
                               else f"`{i}` does not reach it down to dt {finest:g}"
                               for i in ALL_INTEGRATORS)
                   + ". A second-order scheme is the choice; the explicit one is cheapest per step "
                   "while dt is below its limit.")
    if rock:
        shi = {r["dt"]: r["errors"]["settlement_25ms"] for r in rock["runs"]
               if _line(r) == "shi/cg" and not r["stopped"]}
        limit = explicit_limit(STUDIES["rockfall_case2"]["scene"])
        cd = [r for r in rock["runs"] if r["integrator"] == "central_difference"]
        cd_stop = min((r["dt"] for r in cd if r["stopped"]), default=None)
        cd_ok = max((r["dt"] for r in cd if not r["stopped"]), default=None)
        hist = data.get("rockfall_case2_history")
        law = ""
        if hist is not None:
            herr = {r["integrator"]: r["errors"]["settlement_25ms"] for r in hist["runs"]
                    if _line(r) in ("trapezoidal/cg", "generalized_alpha/cg") and r["dt"] == 1e-4 and not r["stopped"]}
            rerr = {r["integrator"]: r["errors"]["settlement_25ms"] for r in rock["runs"]
                    if _line(r) in ("trapezoidal/cg", "generalized_alpha/cg") and r["dt"] == 1e-4 and not r["stopped"]}
            spread = {i: [r["errors"]["settlement_25ms"] for r in hist["runs"] if _line(r) == f"{i}/cg"
                          and not r["stopped"]] for i in ("generalized_alpha", "conserving")}
            law = (" With a shear law that keeps its spring the same scene is " + ", ".join(
                f"{100 * herr[i]:.2f} % off at dt 1e-4 with `{i}` (paper's law {100 * rerr[i]:.2f} %)"
                for i in ("trapezoidal", "generalized_alpha") if i in herr and i in rerr)
                + f" (*Rockfall Case 2 with a history shear law*); its order with `trapezoidal` is "
                f"{_g(_order(hist, 'trapezoidal'))}, and " + " and ".join(
                    f"`{i}` is {100 * min(e):.2f} to {100 * max(e):.2f} % off"
                    for i, e in spread.items() if e)
                + f" at every dt from {max(r['dt'] for r in hist['runs']):g} to "
                f"{min(r['dt'] for r in hist['runs']):g}, not falling with dt (the bed's path; their "
                "observed orders there mean nothing).")
        out.append("- **Impact on a granular bed with friction** (the rockfall): every scheme converges "
                   "at order below 1 with the paper's shear law, because that law's stick spring is a "
                   "dashpot ks dt that changes with dt (section *What dt changes in Case 2*), so the "
                   f"second order buys little. `shi` at the paper's dt 1e-4 is {100 * shi[1e-4]:.1f} % off the "
                   f"settlement, at 2e-5 {100 * shi[2e-5]:.1f} %.{law} `central_difference` is bounded by "
                   f"dt_crit = 2/omega_max = {limit:.2g} s of the initial state (`ddaframe.spectrum`); it "
                   f"stopped at dt {_g(cd_stop)} and ran at dt {_g(cd_ok)}.")
    out.append("- **Stiff contacts and springs, strong contrasts**: `shi`, `generalized_alpha` (default "
               "rho_infinity 0) or `conserving`, which added energy in no run of the stability campaign "
               "(docs/stability.md); `generalized_alpha` and `conserving` are second order where `shi` is "
               "first. `conserving` damps nothing (its contacts do their energy change or a frictional "
               "loss), so at a fixed dt well above the explicit limit it keeps more of an impact's rebound "
               "than `generalized_alpha` (the stiff rockfall below), at the price of Newton iterations in "
               "every step where contacts open or close. `trapezoidal` only where every contact's omega dt "
               "is well below 1. `ddaframe check SCENE --explicit-limit` prints the scene's explicit limit "
               "2 / omega_max and omega_max dt (with every candidate pair closed and every stick spring "
               "sticking: a stick spring's rotation mode, 4 sqrt(ks / m) in a square lattice, can be twice "
               "as fast as the normal springs' modes).")
    out.append("")
    return "\n".join(out)


HEADER = """# Accuracy: error against run time

Generated from `docs/accuracy.json` by
`python -m ddaframe_validation.accuracy --doc docs/accuracy.md --from-json docs/accuracy.json`;
do not edit by hand. The runs and the figures come from

    python -m ddaframe_validation.accuracy --json docs/accuracy.json --figures docs/figures

(1.5 minutes on one core of the development machine, `/usr/bin/time`). Each case is one `ddaframe study` (see its `--help`): for
example the first one is

    ddaframe study ddaframe/scenes/two_disc_collision.yaml --dt 1e-3,5e-4,2e-4,1e-4,5e-5 \\
        --integrator shi,trapezoidal,generalized_alpha,central_difference --solver direct,cg \\
        --tolerance 1e-3,1e-4,1e-5,1e-6 --plot wp.png

(the study runs the `--tolerance` ladder on every line; the page's runs have it on
`generalized_alpha/cg` only). The page's `conserving` lines are the same study with
`--integrator conserving` and no `--tolerance`: that integrator has no error estimate, and a
study that asks for one with it is refused.

Errors are against the reference named in each table: a closed form where the case has
one, otherwise a finer run (trapezoidal, direct solver, the smallest dt / 4). Wall time is
the time loop of one run on one core of the build machine, set-up excluded; ratios between
lines are what carries over to another machine. The energy balance is (total energy at
the end - at the start) / largest energy seen; its reference is 0 for a scene without
dissipation.
"""


#: the error-controlled studies' committed results (docs/accuracy.md's last sections)
TOLERANCE_JSON = ROOT / "docs" / "tolerance.json"
STIFF_JSON = ROOT / "docs" / "stiff_rockfall.json"
#: time to solution against LAMMPS (``ddaframe bench --solution``, docs/time-to-solution.md)
SOLUTION_JSON = ROOT / "docs" / "solution.json"
#: what dt changes in Case 2 (``python -m ddaframe_validation.case2_law``)
CASE2_LAW_JSON = ROOT / "docs" / "case2_law.json"


def _read(path: Path):
    return json.loads(path.read_text()) if path.is_file() else None


def _stiff_best(stiff: dict, level: float, controlled: bool):
    """The stiff rockfall's cheapest run of one kind within ``level`` of the reference."""
    ok = [r for r in stiff["runs"] + stiff["reference_runs"]     # (these define the reference)
          if not r["stopped"] and bool(r.get("tolerance")) == controlled
          and abs(r["uy"] - stiff["reference"]) <= level * abs(stiff["reference"])]
    return min(ok, key=lambda r: r["wall_s"]) if ok else None


def _stiff_setting(r) -> str:
    if r is None:
        return "not reached"
    step = f"tolerance {r['tolerance']:g}" if r.get("tolerance") else f"dt {r['dt']:g}"
    return f"{r['integrator']}, {step} ({r['wall_s']:.1f} s, {r['steps']} steps)"


def tolerance_section(tol: dict | None, stiff: dict | None) -> str:
    from ddaframe_validation import tolerance as tolerance_study
    out = ["## Error-controlled steps", "",
           "`time: {dt, end, tolerance}` chooses every step from the local error estimate of the "
           "scheme in use (derivation: docs/formulation.md §5.7): the tolerance is the displacement "
           "error allowed at the end, as a fraction of the smallest disc radius. Each case below has a "
           "`generalized_alpha/cg tolerance` line beside its fixed-dt lines (first step: the largest "
           "dt of the ladder) and a table of the cheapest run of each kind at equal error.", ""]
    if tol is not None:
        out += ["**Does the error follow the tolerance?** The error the tolerance names (root mean "
                "square over the discs of the position error at the end, / the smallest radius), "
                "against a trapezoidal run with a fine fixed step (for the sliding disc, whose "
                "fixed steps converge at first order because its slip stop lands on a step's end, "
                "Richardson's extrapolation of two such runs); "
                "`python -m ddaframe_validation.tolerance --json docs/tolerance.json` (about 20 s). "
                "tests/step/test_stepsize.py checks these runs: error / tolerance within a factor 2 "
                "of the measured range (0.13-1.5 for the second-order schemes, 0.06-0.1 for `shi`) "
                "and a slope within 0.25 of 1; for the sliding disc, error <= tolerance, a ratio above "
                "half its smallest measured one (0.018) and a slope of at least 1/2.", "",
                tolerance_study.table(tol), "",
                "The second-order schemes land between 1/8 and 1.5 times the tolerance over three decades "
                "(the estimate is of the leading term only, and the local errors of an oscillation "
                "partly cancel); `shi` lands 10-17 times below it (its velocity error is bounded as "
                "if it acted for the whole rest of the run). The sliding disc's error stays below the "
                "tolerance at every tolerance because its slip stop is located (docs/formulation.md §5.7, "
                "\"Slip stops\"): the step is redone to end where the slip velocity reaches 0 when the "
                "stop's error alone exceeds the step's share. It falls with the tolerance less regularly "
                "than in the smooth cases (slope 0.59): where the stop's error is within the share, the "
                "stop stays where the scheme puts it, and a slide through the stop and the slide back "
                "that follows partly cancel (error / tolerance 0.018 at 1e-3). Without location the "
                "error jumps with the step, to 6 times the tolerance at 3e-5 (the same ladder with "
                "`Model._event` returning None). Before the reference was extrapolated, a trapezoidal "
                "run at dt 2.5e-5, its own first-order error (5.9e-6 radii) hid everything below 1e-5.", "",
                "**Where the tolerance does not control the error** (measured on small scenes, "
                "`generalized_alpha` unless said; not part of the tests above):", "",
                "- *A jump of a force* (a point load switched on, a table with a step): the steps end on "
                "the points of the scene's tables and ramps (docs/formulation.md §5.7, stops), so no step "
                "spans one; a free disc with a load switched on at 0.0123 s is then exact to the table's "
                "rise with `trapezoidal` (up to 3.5 times the tolerance when steps spanned it) and takes "
                "12 steps with `shi` (which went down to `dt_min`), but `generalized_alpha`, whose "
                "algorithmic acceleration takes the jump over several steps, is up to 4.6 times the "
                "tolerance (1e-3 to 1e-7). A jump the scene does not declare (a contact that closes) is "
                "not a stop: under `shi` the ratio of a jump does not fall with dt, so the steps go down "
                "to `dt_min` there (a column of five discs with friction took 47,449 steps against 200 at "
                "a fixed dt), and to `shi` the contacts that close, rest or chatter in a granular scene are "
                "such jumps too (seven discs falling on a floor, tolerance 0.1: 53,661 steps of about 3e-6 s "
                "in 20 s, 0.16 s of the 0.25 s simulated, against 250 steps with `generalized_alpha`; "
                "`ddaframe check` warns). For scenes with jumps: a second-order integrator, or a fixed dt.",
                "- *Friction decided at a closing*: whether an oblique impact's contact slips in the step it "
                "closes in depends on where in the step it closes, which no estimate sees. Two rigid "
                "discs, 0.2 m off centre, friction 0.3, against `trapezoidal` at dt 1e-6: with "
                "`coulomb_friction` the error stays at about 1.7e-3 radii (error / tolerance 1.6, 7.4, 175 "
                "and 1,749 at tolerances 1e-3 to 1e-6); with `cundall_strack` it follows the tolerance "
                "(0.72, 0.92, 1.2 and 2.8), where before the return mapping of its slip "
                "(docs/formulation.md §4.11) it stayed at 2.5e-4 radii too.",
                "- *A bond that breaks* (`parallel_bond`) is not an event the steps are shortened to: the "
                "break time of a cantilever was off by 2.9 and 3.3 times the tolerance (1e-3, 1e-4).",
                "- *Quasi-static runs* (`integrator.dynamics` < 1): refused with `shi`, whose estimate "
                "then held every step at `dt_min`; the advice below is a fixed dt.", ""]
    if stiff is not None:
        out += ["**The stiff rockfall** (the shared `rockfall_case1_rigid_stiff.yaml`: 401 rigid discs, "
                "contact springs 1e8, `cundall_strack`, rock at 10 m/s; the rock's rebound "
                "displacement at 25 ms; " + _stiff_limits(stiff) + "; reference "
                f"{stiff['reference']:.5f} m, the mean of `trapezoidal` and `generalized_alpha` at dt "
                "5e-6). `python -m ddaframe_validation.stiff_rockfall "
                "validation/scenes/rockfall_case1_rigid_stiff.yaml --json docs/stiff_rockfall.json` "
                f"({sum(r['wall_s'] for r in stiff['runs'] + stiff['reference_runs']):.0f} s of runs, "
                "one thread):", "",
                "| integrator | dt [s] or tolerance | steps (rejected) | wall [s] | open-close rounds / step | "
                "error against the reference |", "|---|---|---|---|---|---|"]
        for r in stiff["runs"] + stiff["reference_runs"]:
            step = f"tolerance {r['tolerance']:g}" if r.get("tolerance") else f"{r['dt']:g}"
            err = ("stopped: " + r["stopped"] if r["stopped"] else
                   f"{100 * (r['uy'] - stiff['reference']) / abs(stiff['reference']):+.2f} %")
            out.append(f"| {r['integrator']} | {step} | {r['steps']} ({r.get('rejected', 0)}) | "
                       f"{r['wall_s']:.1f} | {r['rounds']:.2f} | {err} |")
        out += ["", "| error at most | cheapest fixed dt | cheapest tolerance | ratio |", "|---|---|---|---|"]
        for level in (0.05, 0.02, 0.005):
            fixed, ctl = _stiff_best(stiff, level, False), _stiff_best(stiff, level, True)
            ratio = f"{fixed['wall_s'] / ctl['wall_s']:.1f}" if fixed and ctl else "-"
            out.append(f"| {100 * level:g} % | {_stiff_setting(fixed)} | {_stiff_setting(ctl)} | {ratio} |")
        out += ["", "The error-controlled run takes large steps where the bed is quiet and short ones "
                "through the impact; errors below about 0.3 % are within the spread of the two "
                "reference runs.", ""]
    return "\n".join(out)


def _instability_row(solution: dict | None) -> str | None:
    """The advice row for flows that an instability sets off, from the stiff column of
    docs/solution.json (a fixed-dt run that collapses beside an error-controlled one that
    stands), or None when that file has no such pair."""
    case = next((c for c in (solution or {}).get("cases", []) if c.get("case") == "column_stiff"), None)
    if case is None:
        return None
    from ddaframe_validation.bench.solution import STANDING
    runs = [r for r in case.get("ddaframe", []) if r.get("stopped") is None]
    ref = case["reference"]
    fixed = min((r for r in runs if r.get("tolerance") is None), key=lambda r: abs(r["value"] - ref),
                default=None)            # the fixed dt that comes closest: it collapses
    ctl = next((r for r in runs if r.get("tolerance") is not None), None)
    if fixed is None or ctl is None or abs(ctl["value"]) >= STANDING * abs(ref):
        return None
    return ("| flow set off by an instability (a lattice column or slope that may stand) | a fixed dt, "
            "checked against a second, smaller one: the error estimate is local to each step and "
            "cannot tell that the trajectory hangs on a disturbance, which longer, damped steps remove "
            f"| {case['description'].split(';')[0]}: `{fixed['integrator']}` at dt {fixed['dt']:g} "
            f"collapses (mean x displacement {fixed['value']:.3g} m, converged runs {case['reference']:.3g} m), "
            f"`{ctl['integrator']}` at tolerance {ctl['tolerance']:g} (nearly) stands ({ctl['value']:.2g} m) "
            "(docs/time-to-solution.md) |")


def scene_advice(data: dict, stiff: dict | None, solution: dict | None = None) -> str:
    """Kind by kind: the integrator and tolerance to choose, each with its measured row."""
    out = ["## Which integrator and tolerance, by kind of scene", "",
           "Each row: the cheapest run that reaches the error, of all fixed-dt runs, of "
           "`generalized_alpha` at a fixed dt, and of `generalized_alpha` with a tolerance; the "
           "ratio is the wall time of the best fixed `generalized_alpha` run over the "
           "error-controlled one (> 1: the tolerance is cheaper).", "",
           "| kind of scene | choose | measured |", "|---|---|---|"]

    def best(study, level, controlled, integrator=None):
        runs = [r for r in study["runs"] if integrator is None or r["integrator"] == integrator]
        return cheapest(dict(study, runs=runs), level, controlled)

    def row(kind, choice, name, level):
        study = data.get(name)
        if study is None:
            return
        anyfixed = best(study, level, False)
        fixed, ctl = best(study, level, False, "generalized_alpha"), best(study, level, True)
        ratio = f"; ratio {fixed['wall_s'] / ctl['wall_s']:.2f}" if fixed and ctl else ""
        out.append(f"| {kind} | {choice} | {STUDIES[name]['title']}, error <= {level:g}: "
                   f"{_setting(anyfixed)}; {_setting(fixed)}; {_setting(ctl)}{ratio} |")

    row("impact of a few bodies, smooth contact", "a second-order scheme; `generalized_alpha` with "
        "`time.tolerance` (1e-4 to 1e-6) to ask for an accuracy instead of choosing dt, at somewhat "
        "more than the cost of its best fixed dt (the ratio: rejected steps, and a displacement "
        "tolerance is not the probes' error); `central_difference` is cheaper per step while dt is "
        "below its limit", "two_disc_collision", 1e-3)
    row("stress waves in a chain or bed", "the same: `generalized_alpha` with `time.tolerance`, or "
        "a fixed dt from this page", "wave_1d", 1e-3)
    row("granular impact with friction, soft contacts (the paper's shear law)", "`generalized_alpha` "
        "or `shi` at a fixed dt near the paper's, and the dt reported with the result: the paper's "
        "`shear_contact` makes the scene depend on dt (its stick spring is a dashpot ks dt, section "
        "*What dt changes in Case 2*), which no error estimate sees, so the tolerance only adds "
        "rejected steps", "rockfall_case2", 2e-2)
    row("granular impact with friction, a history shear law (`cundall_strack`)", "`generalized_alpha` "
        "or `conserving` at a coarse fixed dt: the cheapest run within the error is the coarsest step "
        "of the ladder, which a tolerance cannot undercut (its first steps are rejected ones)",
        "rockfall_case2_history", 1e-2)
    if stiff is not None:
        fixed, ctl = _stiff_best(stiff, 0.02, False), _stiff_best(stiff, 0.02, True)
        ratio = f"; ratio {fixed['wall_s'] / ctl['wall_s']:.1f}" if fixed and ctl else ""
        cons = sorted((r for r in stiff["runs"] if r["integrator"] == "conserving" and not r["stopped"]
                       and not r.get("tolerance")), key=lambda r: -r["dt"])
        cons_text = "".join(f"; `conserving` at dt {r['dt']:g}: "
                            f"{100 * (r['uy'] - stiff['reference']) / abs(stiff['reference']):+.1f} % "
                            f"({r['wall_s']:.1f} s)" for r in cons[:2])
        out.append("| stiff rock, stiff contacts (omega dt >> 1) | `generalized_alpha` with "
                   "`time.tolerance` 1e-2 (`trapezoidal` stops on energy growth at large dt, `shi` "
                   "damps the rebound); for a fixed dt far above the explicit limit, `conserving` "
                   "(the cheapest fixed dt within 2 % here, costlier than the tolerance run by the "
                   "ratio shown: Newton where contacts open, close or slide; no error estimate) "
                   f"| stiff rockfall (below), error <= 2 %: fixed "
                   f"{_stiff_setting(fixed)}; {_stiff_setting(ctl)}{ratio}{cons_text} |")
    out.append("| quasi-static (bring a packing or slope to rest) | `shi` with `integrator.dynamics: 0` "
               "and a large fixed dt, no tolerance (the estimate measures transient accuracy, which "
               "a relaxation does not need) | column of 5 discs on a floor: 5 steps to an unbalanced "
               "force of 1e-6 W at dt 0.01 s, 2 at dt 0.1 s, against 82 dynamic steps at the best dt "
               "(docs/walls.md, tests/step/test_quasi_static.py) |")
    instability = _instability_row(solution)
    if instability is not None:
        out.append(instability)
    out.append("")
    return "\n".join(out)


def write_doc(data: dict, path: Path) -> None:
    tol, stiff = _read(TOLERANCE_JSON), _read(STIFF_JSON)
    from ddaframe_validation import case2_law
    law = case2_law.section(_read(CASE2_LAW_JSON), data.get("rockfall_case2_history"))
    parts = ([HEADER, advice(data), scene_advice(data, stiff, _read(SOLUTION_JSON))]
             + [study_section(n, s) for n, s in data.items()] + ([law] if law else [])
             + [tolerance_section(tol, stiff)])
    path.write_text("\n".join(parts).rstrip() + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m ddaframe_validation.accuracy")
    ap.add_argument("--json", type=Path, help="run the studies and write their JSON here")
    ap.add_argument("--figures", type=Path, help="write the work-precision diagrams here")
    ap.add_argument("--case", action="append", choices=list(STUDIES),
                    help="only this case (repeatable); with --json, the file's other cases are kept")
    ap.add_argument("--doc", type=Path, help="write the page (from --from-json or the runs)")
    ap.add_argument("--from-json", type=Path, help="JSON of an earlier run for --doc")
    args = ap.parse_args(argv)
    if args.from_json is not None:
        data = json.loads(args.from_json.read_text())
    else:
        data = run_all(args.case or list(STUDIES), args.json, args.figures, merge=bool(args.case))
    if args.doc is not None:
        write_doc(data, args.doc)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
