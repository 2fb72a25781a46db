"""Figures of the validation runs, to set beside Koike & Mikami (2000).

Written by ``ddaframe validate --plots DIR`` (:func:`write_figures`); each figure is
made only when the cases it needs were run, and only the ``baseline`` result of a case
is drawn (the variants are in the table of numbers). Units are t, m, s, kN; times are
shown in ms; strain is dimensionless, compressive negative.

* ``fig4_wave_histories.png`` (wave_1d; paper Fig. 4): x-velocity and strain history
  of every propagating disc of the one-dimensional row, one colour per disc; the free
  end disc, left out of the measurements, is dashed.
* ``fig5_sweep_spring.png``, ``fig6_sweep_velocity.png``, ``fig7_sweep_diameter.png``
  (sweep_spring / sweep_velocity / sweep_diameter; paper Figs. 5-7): mean peak strain
  (and, for the velocity sweep, mean peak velocity) and the wave speeds c_v, c_e
  measured against the swept setting, with the chain long-wave speed (closed form)
  and the paper's Table 2 speeds at the basic case.
* ``fig9_deformed_case{k}.png`` (rockfall_case{k}, one per case run; paper Fig. 9):
  the discs, drawn with radius r (1 + strain) and coloured by group, at every kept
  snapshot (0, 5, 10, 15, 25 ms).
* ``fig10_strain_field.png`` (rockfall_case1 and/or rockfall_case2; paper Fig. 10):
  the sand coloured by strain at 10 and 15 ms, one row per case, shared colour scale.
* ``fig11_peak_strain_depth.png`` (any rockfall case; paper Fig. 11): peak strain of
  the under-rock disc of every sand row against the row's height above the lining,
  with the paper's bottom-row value of each case.
* ``rockfall_forces.png`` (any rockfall case; not a figure of the paper): vertical
  contact force on the lining and on the rock against time, whose peak ratio is the
  quantity of the CERI falling-weight tests.

matplotlib is an optional dependency (``pip install 'ddaframe[plots]'``): it is imported
inside the functions only, with the non-interactive Agg backend.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ddaframe.plots import pyplot as _pyplot, save

from . import rockfall, suite, wave

DPI = 120
MS = 1.0e3                                   # s -> ms
GROUP_COLORS = {"lining": "0.55", "sand": "tan", "rock": "darkred"}
OTHER_COLOR = "0.55"                         # rock and lining in the strain-field figure
STRAIN_CMAP = "magma"                        # most compressive dark, unstrained light
X_LIMITS = (-2.05, 2.05)
STRAIN_FIELD_STEPS = (100, 150)              # 10 and 15 ms at dt = 1e-4
SWEEP_FIGURES = {"sweep_spring": ("fig5_sweep_spring.png", 5),
                 "sweep_velocity": ("fig6_sweep_velocity.png", 6),
                 "sweep_diameter": ("fig7_sweep_diameter.png", 7)}
LOG_SWEEPS = {"spring", "diameter"}
CASE_COLORS = {1: "C0", 2: "C1", 3: "C2", 4: "C3"}


def _save(fig, path: Path) -> Path:
    return save(fig, path, dpi=DPI)


def _baselines(runs) -> dict:
    """Case name -> baseline result, for the runs that have one."""
    return {run.name: run.results["baseline"] for run in runs if "baseline" in run.results}


def _rockfall_cases(base: dict) -> dict:
    """Case number -> RockfallResult, in case order."""
    out = {}
    for k in sorted(rockfall.CASES):
        if f"rockfall_case{k}" in base:
            out[k] = base[f"rockfall_case{k}"]
    return out


# ---------------------------------------------------------------- discs

def _draw_discs(ax, snap: dict, mask=None, color=None, values=None, cmap=None, norm=None):
    """Draw the discs of a snapshot selected by ``mask`` as circles of radius r (1 + strain).

    Give either ``color`` (one colour or one per disc) or ``values`` with ``cmap`` and
    ``norm`` (colour by value). Returns the collection (a mappable when ``values`` is given).
    """
    from matplotlib.collections import EllipseCollection
    pos, r, eps = snap["position"], snap["radius"], snap["strain"]
    if mask is None:
        mask = np.ones(len(r), dtype=bool)
    d = 2.0 * r[mask] * (1.0 + eps[mask])
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=pos[mask],
                             offset_transform=ax.transData, edgecolors="0.15", linewidths=0.2)
    if values is not None:
        coll.set_array(np.asarray(values)[mask])
        coll.set_cmap(cmap)
        coll.set_norm(norm)
    else:
        coll.set_facecolor(color)
    ax.add_collection(coll)
    return coll


def _scene_frame(ax, res: rockfall.RockfallResult) -> None:
    """Equal aspect, x in X_LIMITS, y from -0.1 to the rock's top at t = 0 plus 0.05."""
    snap = res.snapshots[min(res.snapshots)]
    rock = res.group == "rock"
    top = float(np.max(snap["position"][rock, 1] + snap["radius"][rock]))
    ax.set_xlim(*X_LIMITS)
    ax.set_ylim(-0.1, top + 0.05)
    ax.set_aspect("equal")


def _group_colors(group: np.ndarray) -> list:
    return [GROUP_COLORS.get(g, "0.8") for g in group]


# ---------------------------------------------------------------- 1D wave

def fig_wave_histories(res: wave.WaveResult, path: Path) -> Path:
    """Paper Fig. 4: x-velocity and strain history of every disc of the row."""
    plt = _pyplot()
    from matplotlib.colors import BoundaryNorm
    from matplotlib.cm import ScalarMappable
    n = res.velocity.shape[1]
    cmap = plt.get_cmap("viridis")
    norm = BoundaryNorm(np.arange(0.5, n + 1.5), cmap.N)
    t = MS * res.time
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5), layout="constrained")
    for ax, y, what in ((axes[0], res.velocity, "x-velocity (m/s)"), (axes[1], res.strain, "strain (-)")):
        for k in range(n):
            free = k >= res.measured
            ax.plot(t, y[:, k], color=cmap(norm(k + 1)), lw=1.0, ls="--" if free else "-")
        ax.set_xlabel("time (ms)")
        ax.set_ylabel(what)
        ax.set_xlim(t[0], t[-1])
        ax.grid(alpha=0.3)
    axes[0].set_title("(a) x-velocity of each disc")
    axes[1].set_title("(b) strain of each disc (compression < 0)")
    ticks = np.arange(1, n + 1)
    cb = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=axes, ticks=ticks, pad=0.02, aspect=30)
    cb.set_label("disc number (1 = next to the impactor)")
    if res.measured < n:
        axes[1].plot([], [], color="k", ls="--", label=f"disc {n}: free end, not measured")
        axes[1].legend(loc="lower right", fontsize="small")
    fig.suptitle(f"1D wave in a row of {n} discs: histories (compare paper Fig. 4); "
                 f"c_v = {res.c_v:.1f} m/s, c_e = {res.c_e:.1f} m/s")
    return _save(fig, path)


def _basic_value(sweep: str) -> float:
    """The swept setting's value in the basic case (where the paper's Table 2 applies)."""
    scene = wave.basic_scene()
    p = wave.medium_properties(scene)
    return {"spring": p["kp"], "velocity": float(scene["discs"][0]["velocity"][0]),
            "diameter": 2.0 * p["radius"]}[sweep]


def fig_sweep(res, path: Path, paper_fig: int) -> Path:
    """Paper Figs. 5-7: peak strain (and peak velocity) and wave speed against the swept setting."""
    plt = _pyplot()
    x = np.asarray(res.values, dtype=float)
    xlabel = f"{res.label} ({res.unit})"
    panels = 3 if res.sweep == "velocity" else 2
    fig, axes = plt.subplots(1, panels, figsize=(13 if panels == 3 else 10, 4.5), layout="constrained")
    letters = iter("abc")

    ax = axes[0]
    ax.plot(x, res.series("peak_strain_mean"), "o-", color="C0", label="DDA, mean over discs")
    ax.set_ylabel("mean peak strain (-)")
    ax.set_title(f"({next(letters)}) mean peak strain")
    if res.sweep == "velocity":
        # the linear model makes the peaks proportional to the impact velocity
        ax = axes[1]
        ax.plot(x, res.series("peak_velocity_mean"), "o-", color="C2", label="DDA, mean over discs")
        ax.set_ylabel("mean peak x-velocity (m/s)")
        ax.set_title(f"({next(letters)}) mean peak velocity")
        for a, name in ((axes[0], "peak_strain_mean"), (axes[1], "peak_velocity_mean")):
            y = res.series(name)
            slope = float(np.dot(x, y) / np.dot(x, x))
            xs = np.array([0.0, x.max()])
            a.plot(xs, slope * xs, ":", color="0.4", label="proportional to v0 (least squares)")

    ax = axes[-1]
    ax.plot(x, res.series("c_chain"), "-", color="0.3", label="chain long-wave speed, closed form")
    ax.plot(x, res.series("c_v"), "o", color="C0", label="c_v (velocity peaks)")
    ax.plot(x, res.series("c_e"), "s", color="C3", mfc="none", label="c_e (strain peaks)")
    xb = _basic_value(res.sweep)
    ax.plot([xb], [suite.PAPER_WAVE["c_v"]], "*", color="C0", ms=11, label="paper Table 2, c_v")
    ax.plot([xb], [suite.PAPER_WAVE["c_e"]], "*", color="C3", ms=11, mfc="none", label="paper Table 2, c_e")
    ax.set_ylabel("wave speed (m/s)")
    ax.set_title(f"({next(letters)}) wave speed")
    lo, hi = ax.get_ylim()
    ncol = 2 if panels == 2 else 1                      # the narrower panels take a one-column legend
    ax.set_ylim(lo, hi + (0.4 if ncol == 2 else 0.75) * (hi - lo))   # room for it above the points
    ax.legend(fontsize="small", loc="upper center", ncol=ncol)

    for a in axes:
        a.set_xlabel(xlabel)
        if res.sweep in LOG_SWEEPS:
            a.set_xscale("log")
            a.set_xticks(x, [f"{v:g}" for v in x])
            a.minorticks_off()
        a.grid(alpha=0.3)
    for a in axes[:-1]:
        a.legend(fontsize="small")
    fig.suptitle(f"1D wave, sweep of the {res.label} (compare paper Fig. {paper_fig})")
    return _save(fig, path)


# ---------------------------------------------------------------- rock fall

def fig_deformed(res: rockfall.RockfallResult, path: Path) -> Path:
    """Paper Fig. 9: the deformed discs at every snapshot, coloured by group."""
    plt = _pyplot()
    from matplotlib.patches import Patch
    steps = sorted(res.snapshots)
    cols = 2
    rows = -(-len(steps) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(10, 0.6 + 2.1 * rows), layout="constrained",
                             squeeze=False, sharex=True, sharey=True)
    colors = _group_colors(res.group)
    for ax, step in zip(axes.flat, steps):
        snap = res.snapshots[step]
        _draw_discs(ax, snap, color=colors)
        _scene_frame(ax, res)
        ax.set_title(f"t = {MS * snap['time']:.0f} ms", fontsize="medium")
    for ax in axes[:, 0]:
        ax.set_ylabel("y (m)")
    for ax in axes[-1, :]:
        ax.set_xlabel("x (m)")
    handles = [Patch(facecolor=c, edgecolor="0.15", label=g) for g, c in GROUP_COLORS.items()]
    spare = list(axes.flat[len(steps):])
    if spare:
        for ax in spare:
            ax.axis("off")
        spare[0].legend(handles=handles, loc="center", title="disc group (radius r (1 + strain))")
    else:
        axes.flat[0].legend(handles=handles, loc="upper left", fontsize="small")
    fig.suptitle(f"Rock fall, Case {res.case} ({rockfall.CASES.get(res.case, '')}): "
                 f"deformed discs (compare paper Fig. 9)")
    return _save(fig, path)


def fig_strain_field(cases: dict, path: Path) -> Path:
    """Paper Fig. 10: sand coloured by strain at 10 and 15 ms, one row per case."""
    plt = _pyplot()
    from matplotlib.colors import Normalize
    steps = [s for s in STRAIN_FIELD_STEPS if any(s in r.snapshots for r in cases.values())]
    lo = min(float(r.snapshots[s]["strain"][r.group == "sand"].min())
             for r in cases.values() for s in steps if s in r.snapshots)
    hi = max(0.0, max(float(r.snapshots[s]["strain"][r.group == "sand"].max())
                      for r in cases.values() for s in steps if s in r.snapshots))
    norm = Normalize(vmin=lo, vmax=hi)
    fig, axes = plt.subplots(len(cases), len(steps), figsize=(10, 0.6 + 2.0 * len(cases)),
                             layout="constrained", squeeze=False, sharex=True)
    mappable = None
    for row, (k, res) in zip(axes, cases.items()):
        sand = res.group == "sand"
        for ax, step in zip(row, steps):
            _scene_frame(ax, res)
            if step not in res.snapshots:
                ax.text(0.5, 0.5, f"step {step} not reached", transform=ax.transAxes, ha="center")
                continue
            snap = res.snapshots[step]
            _draw_discs(ax, snap, ~sand, color=OTHER_COLOR)
            mappable = _draw_discs(ax, snap, sand, values=snap["strain"], cmap=STRAIN_CMAP, norm=norm)
            ax.set_title(f"Case {k}, t = {MS * snap['time']:.0f} ms", fontsize="medium")
        row[0].set_ylabel("y (m)")
    for ax in axes[-1, :]:
        ax.set_xlabel("x (m)")
    cb = fig.colorbar(mappable, ax=axes, pad=0.02, aspect=25)
    cb.set_label("strain (-)")
    fig.suptitle("Rock fall: strain of the sand discs, compression < 0 (compare paper Fig. 10)")
    return _save(fig, path)


def fig_peak_strain_depth(cases: dict, path: Path) -> Path:
    """Paper Fig. 11: peak strain under the rock against height above the lining."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    for k, res in cases.items():
        c = CASE_COLORS.get(k)
        ax.plot(res.column_peak_strain, res.column_height, "o-", color=c, label=f"Case {k}")
        paper = suite.PAPER_ROCKFALL.get(k, {}).get("bottom_strain_peak")
        if paper is not None:
            ax.plot([paper], [res.column_height[0]], "D", color=c, mfc="none", ms=8)
    ax.plot([], [], "D", color="k", mfc="none", ms=8, ls="none", label="paper section 4.2, bottom row")
    ax.axvline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("peak strain of the disc under the rock (-), compression < 0")
    ax.set_ylabel("height of the sand row above the lining (m)")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title("Rock fall: peak strain under the rock against height (compare paper Fig. 11)")
    return _save(fig, path)


def fig_rockfall_forces(cases: dict, path: Path) -> Path:
    """Vertical contact force on the lining (solid) and on the rock (dashed) against time."""
    plt = _pyplot()
    from matplotlib.lines import Line2D
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    handles = []
    for k, res in cases.items():
        c = CASE_COLORS.get(k)
        t = MS * res.time
        ax.plot(t, res.lining_force, "-", color=c, lw=1.2)
        ax.plot(t, res.rock_force, "--", color=c, lw=1.2)
        handles.append(Line2D([], [], color=c, label=f"Case {k} (lining / rock peak "
                                                     f"{res.transmitted_ratio:.2f})"))
    handles += [Line2D([], [], color="k", ls="-", label="on the lining (from the sand)"),
                Line2D([], [], color="k", ls="--", label="on the rock")]
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("vertical contact force (kN)")
    ax.set_xlim(left=0.0)
    ax.grid(alpha=0.3)
    ax.legend(handles=handles, fontsize="small")
    ax.set_title("Rock fall: vertical contact forces (not a paper figure; CERI tests: lining / rock about 2)",
                 fontsize="medium")
    return _save(fig, path)


# ---------------------------------------------------------------- all

def write_figures(runs, out_dir) -> list[Path]:
    """Write the PNG figures that can be made from `runs` (a list of suite.CaseRun) into
    out_dir (create it); return the paths written, in order."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    base = _baselines(runs)
    written = []
    if "wave_1d" in base:
        written.append(fig_wave_histories(base["wave_1d"], out / "fig4_wave_histories.png"))
    for name, (fname, paper_fig) in SWEEP_FIGURES.items():
        if name in base:
            written.append(fig_sweep(base[name], out / fname, paper_fig))
    cases = _rockfall_cases(base)
    for k, res in cases.items():
        if res.snapshots:
            written.append(fig_deformed(res, out / f"fig9_deformed_case{k}.png"))
    field = {k: r for k, r in cases.items()
             if k in (1, 2) and any(s in r.snapshots for s in STRAIN_FIELD_STEPS)}
    if field:
        written.append(fig_strain_field(field, out / "fig10_strain_field.png"))
    if cases:
        written.append(fig_peak_strain_depth(cases, out / "fig11_peak_strain_depth.png"))
        written.append(fig_rockfall_forces(cases, out / "rockfall_forces.png"))
    return written
