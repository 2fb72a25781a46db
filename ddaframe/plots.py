"""Figures of ddaframe results (matplotlib, an optional extra: ``pip install 'ddaframe[plots]'``).

matplotlib is imported inside the functions, so ``import ddaframe`` stays light.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


MARKERS = {"shi": "o", "trapezoidal": "s", "central_difference": "^"}
STYLES = {"direct": "-", "cg": "--"}


def work_precision(result, path: Path, title: str | None = None) -> Path:
    """Error against wall time, log-log, one panel per probe and one line per
    integrator/solver (a work-precision diagram); points labelled with their dt."""
    plt = _pyplot()
    names = result.probes
    cols = min(len(names), 3)
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        ref = result.references[name]
        for line, runs in result.lines().items():
            integ, solver = line.split("/")
            pts = [(r.wall_s, r.errors[name], r.dt) for r in runs
                   if not r.stopped and np.isfinite(r.errors[name]) and r.errors[name] > 0]
            stopped = [r for r in runs if r.stopped]
            if pts:
                w, e, dts = zip(*pts)
                ax.loglog(w, e, STYLES.get(solver, "-"), marker=MARKERS.get(integ, "o"), label=line)
                for wi, ei, di in zip(w, e, dts):
                    ax.annotate(f"{di:g}", (wi, ei), fontsize=6, xytext=(3, 2), textcoords="offset points")
            if stopped:
                ax.plot([], [], "x", color="k", label=f"{line}: {len(stopped)} stopped")
        ax.set_title(f"{name} ({'relative' if ref.relative else 'absolute'} error)", fontsize=9)
        ax.set_xlabel("wall time of the time loop [s]", fontsize=8)
        ax.set_ylabel("error", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=6)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    fig.suptitle(title or Path(result.scene).name, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
