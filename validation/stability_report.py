"""Write docs/stability.md from the stability campaign's JSON (validation/stability.json).

    python -m ddaframe_validation.stability --from-json validation/stability.json \\
        --doc docs/stability.md --figures docs/figures

``build_doc(data, figs)`` is the page: ``data`` is the JSON as loaded, ``figs`` the
figure directory relative to the page (None: no figures). Every number in the page
comes from ``data``, so the page cannot drift from what the campaign measured; the
text around the numbers says only what those numbers show.
"""
from __future__ import annotations

import math

import numpy as np

EPS = float(np.finfo(float).eps)
SHORT = {"shi": "shi", "trapezoidal": "trap", "generalized_alpha": "GA", "conserving": "cons",
         "central_difference": "CD"}
IMPLICIT = ("shi", "trapezoidal", "generalized_alpha", "conserving")
#: letter of each HealthStop check in the matrices of the map and limit families
LETTERS = {"energy_growth": ("E", "energy growth"), "penetration_ratio": ("P", "penetration"),
           "backward_error": ("B", "backward error"), "solver": ("S", "solver failure"),
           "non_finite": ("N", "non-finite"), "displacement_ratio": ("D", "displacement"),
           "iteration_cap": ("I", "iteration cap"), "error": ("X", "error")}


# ------------------------------------------------------------------------ helpers

def _g(v, digits: int = 3) -> str:
    if v is None:
        return "-"
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return f"{v:.{digits}g}"


def _span(values, digits: int = 2) -> str:
    """'lo to hi' (or one value) of a non-empty list."""
    lo, hi = _g(min(values), digits), _g(max(values), digits)
    return lo if lo == hi else f"{lo} to {hi}"


def _table(header, rows) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def _params(r: dict, key: str = "params") -> str:
    return ", ".join(f"{v:g}" for v in r[key].values())


def _where(r: dict) -> str:
    return f"{r['family']} ({_params(r)}, dt = {r['dt']:.3g})"


def _case(r: dict) -> tuple:
    return r["family"], tuple(sorted(r["params"].items()))


def _count(rs, key: str = "check") -> str:
    counts = {}
    for r in rs:
        counts[r[key]] = counts.get(r[key], 0) + 1
    return ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: (-kv[1], kv[0])))


def _of(k: int, n: int) -> str:
    """'k of these n'; 'this' when the only one, 'all n of these' when every one."""
    if k == n:
        return "this" if n == 1 else f"all {n} of these"
    return f"{k} of these {n}"


def _count_ok(runs, integ: str) -> str:
    sel = [r for r in runs if r["integrator"] == integ]
    return f"{sum(r['stable'] for r in sel)} of {len(sel)}"


def _result(r: dict) -> str:
    if r["stable"]:
        return "finished"
    if r["finished"]:
        return "finished, not stable"
    return f"**stop** {r['check']} (step {r['stop_step']})"


def _figure(figs, name: str, caption: str) -> str:
    if figs is None:
        return ""
    return f"![{caption}]({figs}/{name})\n\n*{caption}*\n"


# ------------------------------------------------------------------------- tables

RUN_HEADER = ("dt (s)", "dt / dt_crit", "integrator", "result", "max energy growth", "max pen. / r",
              "iterations max (mean)", "max backward error", "max residual", "condition", "steps", "wall s")


def _iters(r: dict) -> str:
    if r["max_contact_iterations"] is None:
        return "-"
    return f"{r['max_contact_iterations']} ({r['mean_contact_iterations']:.2f})"


def _run_rows(runs) -> list:
    return [(_params(r), f"{r['dt']:.3g}", _g(r["dt_over_crit"]), SHORT[r["integrator"]], _result(r),
             _g(r["max_energy_growth"], 2), _g(r["max_penetration_ratio"], 2), _iters(r),
             _g(r["max_backward_error"], 2), _g(r["max_residual"], 2), _g(r["condition"], 2),
             f"{r['steps_done']}/{r['steps']}", f"{r['wall_s']:.2f}") for r in runs]


def _cell(r: dict | None) -> str:
    if r is None:
        return ""
    return "ok" if r["stable"] else LETTERS.get(r["check"], ("X",))[0]


def _legend(runs, integrators) -> str:
    checks = sorted({r["check"] for r in runs if not r["stable"] and r["check"]})
    names = ", ".join(" ".join(LETTERS.get(c, ("X", c))) for c in checks)
    return (f"Each cell: {' / '.join(SHORT[i] for i in integrators)}, `ok` or the check that stopped the run"
            + (f" ({names})" if names else "") + ":\n")


def _matrix(runs, integrators, column, label) -> str:
    """kp / E x ``column`` (a key function of a run), one cell per pair: the integrators' results."""
    ks = sorted({r["params"]["stiffness_ratio"] for r in runs})
    cols = sorted({column(r) for r in runs})
    by = {(r["params"]["stiffness_ratio"], column(r), r["integrator"]): r for r in runs}
    crit = {}
    for r in runs:
        crit.setdefault(r["params"]["stiffness_ratio"], r["dt_crit"])
    rows = [[f"{k:g}", _g(crit[k], 2)] + [" / ".join(_cell(by.get((k, c, i))) for i in integrators)
                                          for c in cols] for k in ks]
    return _table(["kp / E", "dt_crit (s)"] + [f"{label} = {c:g}" for c in cols], rows)


# ------------------------------------------------------------------------ summary

def _explicit_summary(runs) -> list[str]:
    cd = [r for r in runs if r["integrator"] == "central_difference" and r["dt_over_crit"] is not None]
    if not cd:
        return []
    above = [r for r in cd if r["dt_over_crit"] > 1.0]
    below = [r for r in cd if r["dt_over_crit"] <= 1.0]
    fail_above = [r for r in above if not r["stable"]]
    ok_above = [r for r in above if r["stable"]]
    fail_below = [r for r in below if not r["stable"]]
    out = [f"* **`central_difference`** ({len(cd)} runs): {len(fail_above)} of the {len(above)} runs with "
           f"dt / dt_crit > 1 stopped ({_count(fail_above)}); {len(below) - len(fail_below)} of the "
           f"{len(below)} runs with dt / dt_crit <= 1 finished stable."]
    if fail_above:
        first = [r["stop_step"] for r in fail_above]
        out.append(f"  Above the limit the stop comes fast: at step {min(first)}-{max(first)} "
                   f"(median {int(np.median(first))}).")
    if ok_above:
        out.append("  Finished although dt / dt_crit > 1: " + "; ".join(
            f"{_where(r)}, dt / dt_crit = {_g(r['dt_over_crit'])}, {r['closed_changes']} steps in which "
            f"the closed-contact count changed" for r in ok_above)
            + ". dt_crit is that of the initial state with every touching contact closed; a run whose "
              "stiffest contacts open (or never close) does not have that mode.")
    implicit_pen = {_case(r) for r in runs if r["integrator"] in IMPLICIT and r["check"] == "penetration_ratio"}
    for check in sorted({r["check"] for r in fail_below}):
        rs = [r for r in fail_below if r["check"] == check]
        line = (f"  Stopped by `{check}` although dt / dt_crit <= 1: " + "; ".join(
            f"{_where(r)}, dt / dt_crit = {_g(r['dt_over_crit'])}, step {r['stop_step']}" for r in rs) + ".")
        if check == "penetration_ratio":
            shared = sum(_case(r) in implicit_pen for r in rs)
            line += (f" The implicit schemes stop on penetration in {_of(shared, len(rs))} "
                     f"case{'s' if len(rs) > 1 else ''} as well.")
        elif check == "energy_growth":
            line += " See the limit families below."
        out.append(line)
    ok = [r["dt_over_crit"] for r in cd if r["stable"]]
    bad = [r["dt_over_crit"] for r in cd if not r["stable"] and r["check"] != "penetration_ratio"]
    out.append(f"  Largest dt / dt_crit at which it finished stable: {_g(max(ok, default=None))}; smallest at "
               f"which it stopped (penetration stops left out): {_g(min(bad, default=None))}.")
    return out


def _breathing_share(e: dict) -> float:
    """Share of the mechanical energy (kinetic + stored) in the discs' breathing mode."""
    mech = (e["kinetic_translation"] + e["kinetic_rotation"] + e["kinetic_strain"] + e["strain"]
            + e["contact"] + e["spring"])
    return (e["strain"] + e["kinetic_strain"]) / mech if mech > 0 else 0.0


def _diagnosed(rs, key: str) -> int:
    """How many of the runs' energy diagnoses saw a contact open (``key`` 'opened') or close."""
    return sum(1 for r in rs if (r.get("energy_diagnosis") or {}).get(key, 0) > 0)


def _limit_text(runs) -> list[str]:
    out = []
    for fam in ("limit", "limit_long"):
        sel = [r for r in runs if r["family"] == fam]
        cd = [r for r in sel if r["integrator"] == "central_difference"]
        if not cd:
            continue
        parts = []
        for k in sorted({r["params"]["stiffness_ratio"] for r in cd}):
            rs = sorted((r for r in cd if r["params"]["stiffness_ratio"] == k), key=lambda r: r["dt_over_crit"])
            ok = [f"{r['dt_over_crit']:.3g}" for r in rs if r["stable"]]
            bad = [f"{r['dt_over_crit']:.3g} (step {r['stop_step']})" for r in rs if not r["stable"]]
            parts.append(f"kp / E = {k:g}: finished at {', '.join(ok) or '-'}, stopped at {', '.join(bad) or '-'}")
        line = f"* `{fam}` ({cd[0]['steps']} steps), CD at dt / dt_crit = f: " + "; ".join(parts) + "."
        below = [r for r in cd if not r["stable"] and r["dt_over_crit"] < 1.0]
        if below:
            share = [100 * _breathing_share(r["energy_end"]) for r in below]
            safe = max((r["dt_over_crit"] for r in cd
                        if all(q["stable"] for q in cd if q["dt_over_crit"] <= r["dt_over_crit"])), default=None)
            line += (f" The {len(below)} stops below the limit come late (step "
                     f"{_span([r['stop_step'] for r in below], 6)}) in runs whose contacts open and close "
                     f"({_span([r['closed_changes'] for r in below], 6)} steps with a change of the closed-contact "
                     f"count); a contact closed in the failing step in {_diagnosed(below, 'closed')} of them, and at "
                     f"the last good state {_span(share, 2)} % of the mechanical energy is in the discs' breathing "
                     "(strain energy and strain-rate kinetic energy). The explicit scheme judges the contact states "
                     "once per step, on the predicted increments, so the energy error of each contact event does "
                     f"not cancel, and near the limit nothing damps it: every CD run of `{fam}` finished up to "
                     f"dt / dt_crit = {_g(safe)}.")
        out.append(line)
        imp = [r for r in sel if r["integrator"] in IMPLICIT]
        if imp:
            out.append(f"  The implicit schemes on the same runs: {_count_ok(imp, 'shi')} (shi) and "
                       f"{_count_ok(imp, 'trapezoidal')} (trapezoidal) finished stable.")
    return out


def _implicit_summary(runs) -> list[str]:
    out = []
    for integ in IMPLICIT:
        sel = [r for r in runs if r["integrator"] == integ]
        if not sel:
            continue
        bad = [r for r in sel if not r["stable"]]
        above = [r for r in sel if (r["dt_over_crit"] or 0) > 1.0]
        top = max((r["dt_over_crit"] for r in above if r["stable"]), default=None)
        out.append(f"* **`{integ}`** ({len(sel)} runs): {len(sel) - len(bad)} finished stable, "
                   f"{sum(r['stable'] for r in above)} of them of the {len(above)} with dt / dt_crit > 1 "
                   f"(up to dt / dt_crit = {_g(top)}).")
        for check in sorted({r["check"] for r in bad}):
            rs = [r for r in bad if r["check"] == check]
            out.append(f"  - `{check}`: {len(rs)} stops ({_count(rs, 'family')}), at dt / dt_crit "
                       f"{_span([r['dt_over_crit'] for r in rs])}, step {_span([r['stop_step'] for r in rs], 6)}.")
    return out


# ----------------------------------------------------------- why implicit runs stop

def _rescued(fixes, check: str, remedy: str) -> str:
    rs = [r for r in fixes if r["of_check"] == check and r["remedy"] == remedy]
    return f"{sum(r['stable'] for r in rs)} of {len(rs)}" if rs else "-"


def _penetration(imp, runs, fixes) -> str:
    pen = [r for r in imp if r["check"] == "penetration_ratio"]
    cases = {_case(r) for r in pen}
    cd = [r for r in runs if r["integrator"] == "central_difference" and _case(r) in cases]
    cd_pen = [r for r in cd if r["check"] == "penetration_ratio"]
    return (f"* **Penetration** ({len(pen)} stops: " + "; ".join(f"{SHORT[r['integrator']]} {_where(r)}" for r in pen)
            + f"). Central differences stop on penetration in {len(cd_pen)} of its {len(cd)} runs of the same "
            f"cases (at dt / dt_crit {_span([r['dt_over_crit'] for r in cd_pen]) if cd_pen else '-'}): the contact "
            "is too soft for the impact (a linear spring needs an overlap of about v sqrt(m / kp) to stop a disc "
            f"of mass m arriving at v), whatever the integrator. Of the reruns below, "
            f"{_rescued(fixes, 'penetration_ratio', 'dt / 10')} finished stable at dt / 10 and "
            f"{_rescued(fixes, 'penetration_ratio', 'kp x 100')} with kp x 100.")


def _shi_energy(imp) -> str:
    n = sum(1 for r in imp if r["integrator"] == "shi" and r["check"] == "energy_growth")
    top = max((r["max_energy_growth"] for r in imp if r["integrator"] == "shi"
               and r["max_energy_growth"] is not None), default=None)
    return (f"it stops on energy in {n} runs" if n else
            f"it never stops on energy in this campaign (largest energy growth {_g(top, 2)})")


def _sinks(rs) -> str:
    """Where the energy of the failing steps went, summed over the runs (largest buckets)."""
    tot = {}
    for r in rs:
        for k, v in ((r.get("energy_diagnosis") or {}).get("energy_change") or {}).items():
            if k != "total":
                tot[k] = tot.get(k, 0.0) + v
    gain = sum(v for v in tot.values() if v > 0)
    if gain <= 0:
        return "-"
    top = sorted(((v, k) for k, v in tot.items() if v > 0), reverse=True)[:3]
    return ", ".join(f"{k.replace('_', ' ')} {100 * v / gain:.0f} %" for v, k in top)


def _energy(imp) -> str:
    eg = [r for r in imp if r["check"] == "energy_growth"]
    ok_t = [r["dt_over_crit"] for r in imp if r["integrator"] == "trapezoidal" and r["stable"]]
    steps = [r["stop_step"] for r in eg]
    return (f"* **Energy growth** ({len(eg)} stops, {', '.join(sorted({r['integrator'] for r in eg}))}; at "
            f"dt / dt_crit {_span([r['dt_over_crit'] for r in eg])}, while trapezoidal finished up to "
            f"dt / dt_crit = {_g(max(ok_t, default=None))} elsewhere). The stops come early (step "
            f"{_span(steps, 6)}, median {int(np.median(steps))}), with an energy growth of "
            f"{_span([r['stop_value'] for r in eg])} of the largest energy seen in the failing step. Run again up "
            f"to the failing step without the energy check, a contact opened in that step in "
            f"{_diagnosed(eg, 'opened')} of the {len(eg)}, and the energy went to {_sinks(eg)}. The mechanism: "
            "the trapezoidal rule averages the end-of-step acceleration of the previous step into the next one, "
            "V1 = V0 + dt/2 (a0 + a1); when a contact with omega dt >> 1 opens within the step, the contact force "
            "in a0 acts for another half step, the contact's impulse is delivered about twice and the energy "
            "about doubles (a growth of 0.5 of the largest energy). No numerical dissipation removes it. `shi` "
            f"(gamma = 1) does not use a0: {_shi_energy(imp)}. This is a property of the scheme with "
            "unresolved contacts, not an instability of the linear system; it needs omega dt of order 1 at the "
            "contacts (dt near dt_crit), or `shi`.")


def _solve(imp, threshold) -> str:
    """Backward error and relative residual of the linear solves; stops on them, if any."""
    stops = [r for r in imp if r["check"] in ("backward_error", "solver")]
    fin = [r for r in imp if r["finished"] and r["max_backward_error"] is not None]
    if not fin:
        return ""
    worst = max(fin, key=lambda r: r["max_residual"])
    above = [r for r in fin if r["max_residual"] > threshold]
    above_be = max((r["max_backward_error"] for r in above), default=None)
    conds = [r["condition"] for r in imp if r["condition"]]
    ratio = max(r["max_residual"] / (EPS * r["condition"]) for r in fin if r["condition"])
    text = (f"* **Linear solve** (check: normwise backward error |K D - F| / (|K| |D| + |F|), inf-norms, "
            f"at most {threshold:g}): ")
    if stops:
        text += (f"{len(stops)} stops (" + "; ".join(f"{SHORT[r['integrator']]} {_where(r)}: `{r['message']}`"
                                                     for r in stops) + "). ")
    else:
        text += "no implicit run stopped on it. "
    best = max(r["max_backward_error"] for r in fin)
    text += (f"The largest backward error of a finished implicit run is {_g(best, 2)} (machine epsilon "
             f"{EPS:.2g}). The relative residual |K D - F| / |F| grows with the condition of the step matrix, "
             f"whose condition numbers at the start range from {_g(min(conds), 2)} to {_g(max(conds), 2)}: over "
             f"the finished implicit runs it is at most {_g(ratio, 2)} x epsilon x (the condition at the start), "
             f"and reaches {_g(worst['max_residual'], 2)} in the {worst['integrator']} run of {_where(worst)}, "
             f"at condition {_g(worst['condition'], 2)} and backward error {_g(worst['max_backward_error'], 2)}. "
             f"{len(above)} finished implicit runs have a relative residual above {threshold:g}")
    if above:
        text += (f" and a backward error of at most {_g(above_be, 2)}: a check on the residual at that "
                 "threshold would stop solves that are exact to rounding")
    return text + "."


def _iteration_trend(imp) -> str:
    sel = [r for r in imp if r["family"] == "map" and r["integrator"] == "shi" and r["mean_contact_iterations"]]
    ks = sorted({r["params"]["stiffness_ratio"] for r in sel})
    if not ks:
        return ""
    means = [np.mean([r["mean_contact_iterations"] for r in sel if r["params"]["stiffness_ratio"] == k]) for k in ks]
    return (" Mean open-close iterations per step of shi in the map, over its dts: "
            + ", ".join(f"{m:.2f} at kp / E = {k:g}" for k, m in zip(ks, means)) + ".")


def _iterations(imp, cap: int) -> str:
    hit = [r for r in imp if r["iteration_cap_steps"]]
    listed = ", ".join(f"{SHORT[r['integrator']]} {_where(r)}: {r['iteration_cap_steps']} steps" for r in hit[:10])
    return (f"* **Open-close iteration**: {len(hit)} implicit runs had steps that reached the cap of {cap}"
            + (f" ({listed}{' ...' if len(hit) > 10 else ''})" if hit else "")
            + f"; the largest count in a step was {max((r['max_contact_iterations'] or 0) for r in imp)}. "
            "Stiff resting contacts take more iterations (a contact whose static overlap W / kp is below "
            "the closing tolerance 1e-10 L starts each step open, flips, and is locked closed after two "
            "changes)." + _iteration_trend(imp))


def _reading(data) -> list[str]:
    """Why the implicit schemes stop, with the numbers."""
    runs, fixes = data["runs"], data.get("remedies", [])
    imp = [r for r in runs if r["integrator"] in IMPLICIT]
    if not imp:
        return []
    out = []
    if any(r["check"] == "penetration_ratio" for r in imp):
        out.append(_penetration(imp, runs, fixes))
    if any(r["check"] == "energy_growth" for r in imp):
        out.append(_energy(imp))
    out.append(_solve(imp, data["health_defaults"]["max_backward_error"]))
    out.append(_iterations(imp, data["iteration_cap"]))
    return out


# ----------------------------------------------------------------------- remedies

def _step_cuts(fixes, name: str, threshold: float) -> str:
    """What the step-cut reruns did at the step where the uncut run had stopped, and after."""
    cut = [r for r in fixes if r["remedy"] == name]
    if not cut:
        return ""
    past = [r for r in cut if r["finished"] or r["stop_step"] > r["of_stop_step"]]
    same = [r for r in cut if not r["finished"] and r["stop_step"] == r["of_stop_step"]]
    done = [r for r in past if r["stable"]]
    later = [r for r in past if not r["finished"]]
    text = (f" **Step cuts** (`{name}`): in {len(past)} of the {len(cut)} reruns the step where the uncut run "
            f"stopped was accepted after cuts ({_count(past, 'of_check')}; {sum(r['cuts'] for r in past)} cuts "
            f"in the accepted steps of these runs)")
    if done:
        text += (f"; {len(done)} of them finished stable, with a largest energy growth of "
                 f"{_span([r['max_energy_growth'] for r in done if r['max_energy_growth'] is not None])} "
                 f"(threshold {threshold:g}): a cut step is accepted once its own attempts keep the growth "
                 "since the start under the threshold, and the growth already gained stays")
    if later:
        delay = [r["stop_step"] - r["of_stop_step"] for r in later]
        text += (f"; {len(later)} stopped again later ({_count(later)}, at step "
                 f"{_span([r['stop_step'] for r in later], 6)}, {_span(delay, 6)} steps after the first stop)")
    text += "."
    if same:
        text += (f" In the other {len(same)} ({_count(same, 'of_check')}) every cut attempt of the failing step "
                 "failed as well, down to the deepest cut.")
    return text


def _smaller_dt(fixes, name: str) -> str:
    rs = [r for r in fixes if r["remedy"] == name and r["of_check"] == "energy_growth"]
    ok = [r["dt_over_crit"] for r in rs if r["stable"]]
    bad = [r["dt_over_crit"] for r in rs if not r["stable"]]
    if not rs:
        return ""
    return (f" **{name}** on the energy stops: finished stable in {len(ok)} of {len(rs)}, at dt / dt_crit "
            f"{_span(ok) if ok else '-'}; stopped again at dt / dt_crit {_span(bad) if bad else '-'}.")


def _remedies(data) -> str:
    fixes, names = data.get("remedies", []), data["remedy_names"]
    if not fixes:
        return ""
    groups = {}
    for r in fixes:
        groups.setdefault((r["integrator"], r["of_check"]), {}).setdefault(r["remedy"], []).append(r)
    rows = []
    for (integ, check), by in groups.items():
        cells = ["-" if name not in by else f"{sum(r['stable'] for r in by[name])} of {len(by[name])}"
                 for name in names]
        done = [r["max_energy_growth"] for v in by.values() for r in v if r["stable"]
                and r["max_energy_growth"] is not None]
        rows.append((f"`{integ}`", f"`{check}`", max(len(v) for v in by.values()), *cells,
                     f"{_g(min(done), 2)} to {_g(max(done), 2)}" if done else "-"))
    detail = _table(("family", "parameters", "integrator", "dt (s)", "stopped by", "change", "result",
                     "max energy growth", "max pen. / r", "cuts", "steps"),
                    [(r["family"], _params(r, "of_params"), SHORT[r["integrator"]], f"{r['of_dt']:.3g}",
                      r["of_check"], r["remedy"], _result(r), _g(r["max_energy_growth"], 2),
                      _g(r["max_penetration_ratio"], 2), r["cuts"], f"{r['steps_done']}/{r['steps']}")
                     for r in fixes])
    threshold = data["health_defaults"]["max_energy_growth"]
    cut = next((n for n in names if n.startswith("step_cuts")), None)
    smaller = next((n for n in names if n.startswith("dt /")), None)
    return ("\n**What moves the stops of the implicit schemes.** Every stopped `shi` or `trapezoidal` run was "
            "run again with one change: `health.step_cuts = 4` (a failed step is retried as two of dt/2, up "
            "to 4 halvings deep; each attempt is checked on its own), dt / 10 (the same physical time, at most "
            "3000 steps) and, for penetration stops, kp x 100. Runs that then finished stable:\n\n"
            + _table(("integrator", "stopped by", "runs") + tuple(names)
                     + ("max energy growth of the reruns that finished",), rows)
            + "\n\n" + (_step_cuts(fixes, cut, threshold) + _smaller_dt(fixes, smaller)).lstrip()
            + "\n\n<details><summary>Every rerun</summary>\n\n" + detail + "\n\n</details>\n")


# ----------------------------------------------------------------------- families

def _stops(runs) -> str:
    sel = [r for r in runs if not r["stable"] and r["message"] and r["integrator"] in IMPLICIT]
    cd = [r for r in runs if not r["stable"] and r["message"] and r["integrator"] == "central_difference"]
    out = []
    if sel:
        out.append("Stop messages of the implicit schemes:\n\n" + "\n".join(
            f"* {SHORT[r['integrator']]}, {_params(r)}, dt = {r['dt']:.3g}: `{r['message']}`" for r in sel))
    if cd:
        r = cd[0]
        out.append(f"Example stop message of the explicit scheme ({_params(r)}, dt = {r['dt']:.3g}): "
                   f"`{r['message']}`")
    return "\n\n".join(out) + "\n" if out else ""


def _family_notes(name: str, runs) -> str:
    """A sentence or two computed from one family's runs."""
    out = []
    if name == "contrast":
        at = [r for r in runs if r["params"].get("contrast") == 300.0 and r["dt"] == 1e-4]
        if at:
            ratio = at[0]["dt_over_crit"]
            out.append(f"At the paper's settings (E_lining / E_sand = 300, dt = 1e-4) dt / dt_crit = {_g(ratio)}: "
                       + ", ".join(f"{SHORT[r['integrator']]} {_result(r)}" for r in at) + "."
                       + (" With the paper's materials, its time step is beyond the explicit limit."
                          if ratio and ratio > 1 else ""))
    key = next(iter(runs[0]["params"]), None)
    if key is not None and len({r["params"][key] for r in runs}) > 1 and name not in ("map", "limit", "limit_long"):
        dt0 = min(r["dt"] for r in runs)
        sel = [r for r in runs if r["integrator"] == "shi" and r["dt"] == dt0]
        if len(sel) > 1:
            out.append(f"Condition number of the shi step matrix at dt = {dt0:g}: " + ", ".join(
                f"{_g(r['condition'], 2)} ({_params(r)})" for r in sel) + "; dt_crit: " + ", ".join(
                f"{_g(r['dt_crit'], 2)} s" for r in sel) + ".")
    return " ".join(out)


def _family_section(k: int, name: str, meta: dict, sel, integrators, figs) -> list[str]:
    length = (f"{meta['max_steps']} steps at every dt" if meta["end"] is None else
              f"{meta['end'] * 1e3:g} ms of physical time, at most {meta['max_steps']} steps")
    steps_of = (f"dt = f x dt_crit of each case, f in {', '.join(f'{f:g}' for f in meta['dt_factors'])}"
                if meta.get("dt_factors") else f"dt in {', '.join(f'{d:g}' for d in meta['dts'])} s")
    label = ", ".join(meta["labels"].get(key, key) for key in meta["grid"])
    crit = [r["dt_crit"] for r in sel if r["dt_crit"]]
    p = [f"## {k}. {meta['title']} (`{name}`)\n\n{meta['description']}\n\nRun length: {length}; "
         f"{steps_of}; dt_crit of these scenes {_span(crit) + ' s' if crit else '-'}. Finished stable: "
         + ", ".join(f"{SHORT[i]} {_count_ok(sel, i)}" for i in integrators) + ".\n"]
    notes = _family_notes(name, sel)
    if notes:
        p.append(notes + "\n")
    if name == "map":
        p.append(_figure(figs, "stability_map.png", "Stability map: finished and stable (o) or the check "
                         "that stopped the run, over kp / E and dt, with the explicit limit "
                         "dt = 2 / omega_max (dashed)."))
        p.append(_legend(sel, integrators))
        p.append(_matrix(sel, integrators, lambda r: r["dt"], "dt") + "\n")
        p.append("<details><summary>Every run of the map</summary>\n")
    elif meta.get("dt_factors"):
        p.append(_legend(sel, integrators))
        p.append(_matrix(sel, integrators, lambda r: round(r["dt_over_crit"], 3), "dt / dt_crit") + "\n")
    p.append(_table((label,) + RUN_HEADER, _run_rows(sel)) + "\n")
    if name == "map":
        p.append("</details>\n")
    p.append(_stops(sel))
    return p


# --------------------------------------------------------------------------- page

def _header(data) -> str:
    runs, fixes = data["runs"], data.get("remedies", [])
    h = data["health_defaults"]
    discs = [r["discs"] for r in runs]
    summed = sum(r["wall_s"] for r in runs + fixes)
    cuts = "no step cuts" if not h["step_cuts"] else f"step_cuts = {h['step_cuts']}"
    return f"""# Stability campaign

This page is generated by `python -m ddaframe_validation.stability` from
`validation/stability.json`; edit the generator (the campaign in `validation/stability.py`,
the page in `validation/stability_report.py`, the figures in `validation/stability_plots.py`),
not the page. To reproduce it (matplotlib is needed for the figures: `pip install ".[plots]"`):

```bash
python -m ddaframe_validation.stability --json validation/stability.json \\
    --doc docs/stability.md --figures docs/figures --jobs {data['jobs']}
# the page and figures again from the stored JSON, without running:
python -m ddaframe_validation.stability --from-json validation/stability.json \\
    --doc docs/stability.md --figures docs/figures
```

{len(runs) + len(fixes)} runs ({len(runs)} of the campaign and {len(fixes)} reruns of stopped
implicit runs), wall time {data['wall_s']:.0f} s with {data['jobs']} process(es) on the
2-core development machine ({summed:.0f} s summed over the runs). `run_case(family,
integrator, dt, steps=None, health=None, **params)` in `validation/stability.py` runs one of
them and returns its record (a row of the JSON).

**What is run.** Small scenes ({min(discs)}-{max(discs)} discs, described in each section) with
each of the five integrators: `shi` (Newmark 1/2, 1: the paper's, first order,
dissipative), `trapezoidal` (Newmark 1/4, 1/2: second order, no numerical dissipation),
`generalized_alpha` (GA below; Bossak's generalized-alpha at its default rho_infinity = 0:
second order, the highest modes damped out, the force of a contact opening within a step
taken out of the start acceleration; docs/formulation.md §5.6), `conserving` (cons below;
the trapezoidal rule with a0 from the start state and the contacts' energy-consistent forms:
the discrete gradient of the normal springs, implicit friction; docs/formulation.md §5.8)
and `central_difference` (CD below; explicit velocity Verlet on the same terms: no
solve, stable only for dt < 2 / omega_max). The health monitors keep the schema's
**defaults** (nothing is tuned for this page): max_penetration_ratio =
{h['max_penetration_ratio']:g}, max_energy_growth = {h['max_energy_growth']:g},
max_backward_error = {h['max_backward_error']:g}, {cuts}, open-close
iteration cap {data['iteration_cap']} (reaching it is counted, not a stop), the `{data['solver']}` solver. A run
*finished* when it did all its steps; otherwise it *stopped* with a `HealthStop`, whose
check is the reason and whose message is kept in the JSON (and listed below for the
implicit schemes). *Stable* = finished, finite state, energy growth and penetration
below the thresholds.

**Columns.** *dt / dt_crit*: dt over the explicit limit dt_crit = 2 / omega_max, omega_max
the highest frequency of the linearised system at the initial state with every touching
contact closed (`ddaframe.spectrum.max_frequency`: sqrt of the largest eigenvalue of
(M S)^-1 K, K the step matrix without the inertia term). *Max energy growth*: the
largest (total - initial total) / (largest energy seen) over the run, total = kinetic +
strain + contact + spring + gravity - work of loads, i.e. growth beyond the work put in
(negative: dissipated; for an energy stop, the value of the failing step). *Max pen. / r*:
largest pair overlap over the smaller radius. *Iterations*: open-close iterations of a
step, largest and mean (1 for CD: the states are judged once). *Max backward error*:
largest normwise backward error |K D - F|_inf / (|K|_inf |D|_inf + |F|_inf) of a linear
solve, the checked quantity; *max residual*: largest relative residual |K D - F| / |F|,
reported only (both 0 for CD). *Condition*: 2-norm condition number of the step matrix at
the start (`ddaframe.spectrum.condition_estimate`; for CD that of the diagonal mass M S,
the only "system" it solves). *Steps*: done / planned. "-": not measured (the run stopped
in its first step).

## Summary
"""


def build_doc(data: dict, figs: str | None = "figures") -> str:
    """The page docs/stability.md, from the campaign's JSON only."""
    runs = data["runs"]
    integrators = data["integrators"]
    p = [_header(data)]
    p += _explicit_summary(runs)
    p += _limit_text(runs)
    p += _implicit_summary(runs)
    p.append("\nWhy the implicit schemes stop:\n")
    p += _reading(data)
    p.append("")
    p.append(_remedies(data))
    p.append(_figure(figs, "stability_runs.png", "Every run against dt / dt_crit, one row per family: CD "
                     "stops right of the dashed line; the implicit schemes finish far beyond it, except for "
                     "the stops listed above."))
    for k, (name, meta) in enumerate(data["families"].items(), start=1):
        sel = [r for r in runs if r["family"] == name]
        if sel:
            p += _family_section(k, name, meta, sel, integrators, figs)
    return "\n".join(x for x in p if x)
