"""Figures of the stability campaign, drawn from its JSON (validation/stability.json).

Written by ``python -m ddaframe_validation.stability --figures DIR`` (:func:`write_figures`):

* ``stability_map.png`` (family ``map``): finished and stable, or the check that stopped
  the run, over kp / E and dt, one panel per integrator, with the explicit limit
  dt = 2 / omega_max of the JSON's ``explicit_limit`` curve;
* ``stability_runs.png``: every run of the campaign against dt / dt_crit, one row per
  family, one panel per integrator.

matplotlib is an optional dependency (``pip install 'ddaframe[plots]'``): it is imported
inside the functions only, with the non-interactive Agg backend.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ddaframe.plots import pyplot as _pyplot, save

DPI = 110
#: marker of each HealthStop check in the map
MARKERS = {"energy_growth": "x", "penetration_ratio": "v", "non_finite": "*", "backward_error": "s",
           "solver": "s", "displacement_ratio": "^", "iteration_cap": "D", "error": "P"}


def _save(plt, fig, path: Path) -> Path:
    return save(fig, path, dpi=DPI)


def map_figure(data: dict, path: Path) -> Path | None:
    runs = [r for r in data["runs"] if r["family"] == "map"]
    if not runs:
        return None
    plt = _pyplot()
    from matplotlib.lines import Line2D
    integrators = data["integrators"]
    checks = sorted({r["check"] for r in runs if not r["stable"] and r["check"]})
    fig, axes = plt.subplots(1, len(integrators), figsize=(13, 4.9), sharey=True)
    curve = data.get("explicit_limit")
    for ax, integ in zip(axes, integrators):
        sel = [r for r in runs if r["integrator"] == integ]
        ok = [r for r in sel if r["stable"]]
        ax.scatter([r["params"]["stiffness_ratio"] for r in ok], [r["dt"] for r in ok], s=60,
                   marker="o", facecolors="none", edgecolors="green")
        for check in checks:
            bad = [r for r in sel if not r["stable"] and r["check"] == check]
            ax.scatter([r["params"]["stiffness_ratio"] for r in bad], [r["dt"] for r in bad], s=60,
                       marker=MARKERS.get(check, "P"), color="red")
        if curve:
            ax.plot(curve["stiffness_ratio"], curve["dt_crit"], "k--", lw=1)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(0.2, 5e12)
        ax.set_ylim(3e-7, 3e-2)
        ax.set_title(integ)
        ax.set_xlabel("contact stiffness kp / E")
        ax.grid(True, which="major", alpha=0.3)
    axes[0].set_ylabel("time step dt (s)")
    handles = [Line2D([], [], ls="", marker="o", mfc="none", mec="green", ms=8, label="finished, stable")]
    handles += [Line2D([], [], ls="", marker=MARKERS.get(c, "P"), color="red", ms=8, label=f"stopped: {c}")
                for c in checks]
    if curve:
        handles.append(Line2D([], [], ls="--", color="k", label="explicit limit dt = 2 / omega_max"))
    fig.legend(handles=handles, loc="lower center", ncol=len(handles), fontsize=9, frameon=False)
    steps = data["families"]["map"]["max_steps"]
    fig.suptitle(f"Stability map (family map: column of 5 discs, {steps} steps, default health thresholds)")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return _save(plt, fig, path)


def runs_figure(data: dict, path: Path) -> Path:
    plt = _pyplot()
    fams = list(data["families"])
    integrators = data["integrators"]
    fig, axes = plt.subplots(1, len(integrators), figsize=(13, 0.5 * len(fams) + 1.6), sharey=True)
    for ax, integ in zip(axes, integrators):
        for y, fam in enumerate(fams):
            sel = [r for r in data["runs"] if r["family"] == fam and r["integrator"] == integ and r["dt_over_crit"]]
            jitter = np.linspace(-0.28, 0.28, max(len(sel), 1))
            good = [(r["dt_over_crit"], y + dy) for r, dy in zip(sel, jitter) if r["stable"]]
            bad = [(r["dt_over_crit"], y + dy) for r, dy in zip(sel, jitter) if not r["stable"]]
            if good:
                ax.scatter(*zip(*good), s=16, marker="o", color="green")
            if bad:
                ax.scatter(*zip(*bad), s=22, marker="x", color="red")
        ax.axvline(1.0, color="k", ls="--", lw=1)
        ax.set_xscale("log")
        ax.set_yticks(range(len(fams)))
        ax.set_yticklabels(fams)
        ax.set_ylim(len(fams) - 0.5, -0.5)
        ax.set_title(integ)
        ax.set_xlabel("dt / dt_crit  (dt_crit = 2 / omega_max)")
        ax.grid(True, axis="x", alpha=0.3)
    fig.suptitle("Every run of the campaign: finished and stable (green o) or stopped (red x)")
    fig.tight_layout()
    return _save(plt, fig, path)


def write_figures(data: dict, directory) -> list[Path]:
    """Both figures into ``directory``; the paths written."""
    out_dir = Path(directory)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = [map_figure(data, out_dir / "stability_map.png"), runs_figure(data, out_dir / "stability_runs.png")]
    return [p for p in written if p is not None]
