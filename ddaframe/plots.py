"""Figures of ddaframe results (matplotlib, an optional extra: ``pip install 'ddaframe[plots]'``).

The one plotting module: ``ddaframe plot DIR`` (``run_figures``: the energy budget, the
probe histories, the contact statistics and the force chains of a run's output directory,
every file read and checked by ``read_run`` before a figure is written), ``ddaframe
study --plot`` (``work_precision``), and the validation figures (``ddaframe_validation``
draws through ``pyplot`` and ``save``).

matplotlib is imported inside the functions, so ``import ddaframe`` stays light.
"""
from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import SceneError, one_line


def pyplot():
    """matplotlib.pyplot with the non-interactive Agg backend."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


_pyplot = pyplot


def available() -> bool:
    """Whether matplotlib is installed (without importing it)."""
    import importlib.util
    return importlib.util.find_spec("matplotlib") is not None


def save(fig, path: Path, dpi: int = 120) -> Path:
    """Write the figure and close it."""
    path = Path(path)
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return path


# ------------------------------------------------------------------ a run's figures
ENERGY_TERMS = ("kinetic", "strain", "contact", "spring", "gravity")


def energy_budget(history: dict, units: dict, path: Path, title: str = "") -> Path:
    """Top: each energy of the history against time, the work of the loads (as -work,
    the budget's sign) and the total; bottom: the total's change since the start over
    the largest energy seen (0 for a conservative system; docs/formulation.md §5.4)."""
    plt = pyplot()
    t = history["time"]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.3]})
    for name in ENERGY_TERMS:
        if np.any(history[name] != 0):
            ax.plot(t, history[name], label=name)
    if np.any(history["work"] != 0):
        ax.plot(t, -history["work"], label="-work of loads")
    ax.plot(t, history["total"], "k", lw=1.6, label="total")
    ax.set_ylabel(f"energy [{units['total']}]")
    ax.legend(fontsize=8, ncol=3)
    ax.grid(True, alpha=0.3)
    scale = max(max(np.max(np.abs(history[n])) for n in ENERGY_TERMS + ("work",)), np.finfo(float).tiny)
    ax2.plot(t, (history["total"] - history["total"][0]) / scale, "k")
    ax2.set_ylabel("(total - total0) / max |E|", fontsize=8)
    ax2.set_xlabel(f"time [{units['time']}]")
    ax2.grid(True, alpha=0.3)
    ax.set_title(title or "energy budget", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def probe_histories(history: dict, units: dict, probes: dict, path: Path, title: str = "") -> Path | None:
    """One panel per probe signal column (``probe.NAME.SIGNAL``) against time, titled
    with the probe's value from summary.json (``probes``); None when the run has none."""
    cols = [c for c in history if c.startswith("probe.")]
    if not cols:
        return None
    plt = pyplot()
    ncol = min(len(cols), 2)
    nrow = -(-len(cols) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(5.2 * ncol, 3.0 * nrow), squeeze=False)
    t = history["time"]
    for ax, col in zip(axes.flat, cols):
        _, name, signal = col.split(".", 2)
        ax.plot(t, history[col])
        value = probes.get(name)
        ax.set_title(f"{name}" + (f" = {value:.6g}" if isinstance(value, (int, float)) else ""), fontsize=9)
        ax.set_ylabel(f"{signal} [{units[col]}]", fontsize=8)
        ax.set_xlabel(f"time [{units['time']}]", fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(cols):]:
        ax.axis("off")
    fig.suptitle(title or "probe histories", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def contact_statistics(history: dict, units: dict, path: Path, title: str = "") -> Path:
    """Top: closed, slipping and candidate contacts; middle: open-close and solver
    iterations of the last step of each row; bottom: the largest overlap over the smaller
    radius (the health monitor's penetration ratio)."""
    plt = pyplot()
    t = history["time"]
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for name in ("contacts", "slipping", "candidates"):
        axes[0].plot(t, history[name], label=name)
    axes[0].set_ylabel("pairs")
    axes[0].legend(fontsize=8)
    axes[1].plot(t, history["contact_iterations"], label="open-close iterations")
    axes[1].plot(t, history["solver_iterations"], label="solver iterations")
    axes[1].set_ylabel("per step")
    axes[1].legend(fontsize=8)
    axes[2].plot(t, history["penetration_ratio"], "k")
    axes[2].set_ylabel("max overlap / r", fontsize=8)
    axes[2].set_xlabel(f"time [{units['time']}]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[0].set_title(title or "contacts", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


def force_chains(discs, contacts, path: Path, title: str = "") -> Path:
    """A frame of the ParaView series drawn flat: discs (radius r (1 + eps), grey) and the
    closed contacts as lines between centres (a disc-wall contact: to its wall point),
    width and colour by the normal force."""
    plt = pyplot()
    from matplotlib.collections import EllipseCollection, LineCollection
    xy = discs.points[:, :2]
    d = 2 * discs.point_data["current_radius"]
    lo, hi = (xy - d[:, None] / 2).min(axis=0), (xy + d[:, None] / 2).max(axis=0)
    aspect = float((hi[1] - lo[1]) / max(hi[0] - lo[0], np.finfo(float).tiny))
    fig, ax = plt.subplots(figsize=(8, min(max(8 * aspect, 2.5), 10) + 1.0))
    ax.add_collection(EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=xy,
                                        offset_transform=ax.transData, facecolors="0.88",
                                        edgecolors="0.6", linewidths=0.3))
    cd = {k: v[0] for k, v in contacts.cell_data.items()}
    closed = cd["state"] > 0
    lines = contacts.cells[0].data[closed]
    fn = cd["normal_force"][closed]
    if lines.size:
        top = max(float(np.max(np.abs(fn))), np.finfo(float).tiny)
        ends = contacts.points[:, :2]       # the disc centres, then the walls' contact points
        lc = LineCollection(ends[lines], linewidths=0.3 + 3.0 * np.abs(fn) / top, cmap="viridis",
                            array=fn)
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, label="normal force [kN]", orientation="horizontal", shrink=0.6,
                     pad=0.18)
    ax.set_aspect("equal")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or "force chains", fontsize=10)
    fig.tight_layout()
    return save(fig, path)


#: the history columns the energy budget and the contact statistics draw
FIGURE_COLUMNS = ("time", *ENERGY_TERMS, "work", "total", "candidates", "contacts", "slipping",
                  "contact_iterations", "solver_iterations", "penetration_ratio")


@dataclass
class RunFiles:
    """What the figures of a run's output directory are drawn from, read and checked
    (``read_run``)."""

    name: str                   # the scene file's name (in the titles)
    history: dict               # history.csv: {column: values}
    units: dict                 # {column: unit}
    probes: dict                # summary.json's probe values ({} without a summary)
    frame: tuple | None         # the series' last frame: (time, discs, contacts meshes); None: no series


def run_figures(run_dir: Path, out: Path) -> list[Path]:
    """The figures of a run's output directory (history.csv and summary.json) into
    ``out``: energy.png, contacts.png, probes.png when the scene has probes, and
    force_chains.png (the last frame) when the run wrote a ParaView series.

    Every input is read and checked first (``read_run``, and ``out`` can be a directory):
    a damaged file is a one-line SceneError naming it, and no figure is written."""
    out = Path(out)
    check_figure_dir(out)
    run = read_run(run_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SceneError(f"plot: cannot make the directory {out}: {exc.strerror}; allowed: a "
                         f"directory for the figures (made if missing)") from None
    name = run.name
    written = [energy_budget(run.history, run.units, out / "energy.png", f"{name}: energy budget"),
               contact_statistics(run.history, run.units, out / "contacts.png", f"{name}: contacts")]
    probes = probe_histories(run.history, run.units, run.probes, out / "probes.png",
                             f"{name}: probe histories")
    written += [probes] if probes is not None else []
    if run.frame is not None:
        t, discs, contacts = run.frame
        written.append(force_chains(discs, contacts, out / "force_chains.png",
                                    f"{name}: force chains at t = {t:.6g} s"))
    return written


def check_figure_dir(out: Path) -> None:
    """A SceneError unless ``out`` is a directory for the figures or can be made one
    (``output.folder_problem``)."""
    from .output import folder_problem
    problem = folder_problem(out)
    if problem is not None:
        raise SceneError(f"plot: {problem}; allowed: a directory for the figures (made if missing)")


def read_run(run_dir: Path) -> RunFiles:
    """Read and check every file the figures of a run's output directory draw from:
    history.csv (the figures' columns and at least one row), summary.json if there (a
    mapping, its scene a string and its probes a mapping) and, with a series.pvd, the discs
    and contacts of its last frame. A problem is a one-line SceneError naming the file and
    what is wrong with it."""
    run_dir = Path(run_dir)
    history, units = _read_history(run_dir)
    summary = _read_summary(run_dir / "summary.json")
    pvd = run_dir / "series.pvd"
    frame = _read_last_frame(pvd) if pvd.is_file() else None
    return RunFiles(Path(summary.get("scene", run_dir.name)).name, history, units,
                    summary.get("probes", {}), frame)


def _read_history(run_dir: Path) -> tuple[dict, dict]:
    """history.csv with the columns the figures draw (and probe columns named
    ``probe.NAME.SIGNAL``) and at least one row."""
    from .output import read_history
    path = run_dir / "history.csv"
    if not path.is_file():
        raise SceneError(f"plot: {run_dir} holds no history.csv; allowed: the output directory of "
                         f"ddaframe run (with output.history true)")
    try:
        history, units = read_history(path)
    except (ValueError, OSError, csv.Error) as exc:
        raise SceneError(f"plot: {path} cannot be read: {one_line(exc)}; allowed: a history "
                         f"written by ddaframe run") from None
    missing = [c for c in FIGURE_COLUMNS if c not in history]
    if missing:
        raise SceneError(f"plot: {path} has no column {missing[0]!r}; allowed: a history written by "
                         f"ddaframe run")
    probe = next((c for c in history if c.startswith("probe.") and c.count(".") < 2), None)
    if probe is not None:
        raise SceneError(f"plot: {path} has the column {probe!r}; allowed: probe columns named "
                         f"probe.NAME.SIGNAL, as ddaframe run writes them")
    if history["time"].size == 0:
        raise SceneError(f"plot: {path} has no rows, only its header; allowed: a history with a "
                         f"row at least (ddaframe run writes one at step 0)")
    return history, units


def _read_summary(path: Path) -> dict:
    """summary.json as a mapping ({} when there is none)."""
    if not path.exists():
        return {}
    allowed = "allowed: the summary.json written by ddaframe run"
    try:
        summary = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise SceneError(f"plot: {path} is not readable JSON ({one_line(exc)}); {allowed}") from None
    if not isinstance(summary, dict):
        raise SceneError(f"plot: {path} holds a {type(summary).__name__}, not a mapping; {allowed}")
    if not isinstance(summary.get("scene", ""), str):
        raise SceneError(f"plot: {path}: scene is {summary['scene']!r}, not a file name; {allowed}")
    if not isinstance(summary.get("probes", {}), dict):
        raise SceneError(f"plot: {path}: probes is {summary['probes']!r}, not a mapping of probe "
                         f"values; {allowed}")
    return summary


def _read_last_frame(pvd: Path) -> tuple:
    """(time, discs mesh, contacts mesh) of the last step of a series, each block read and
    holding the data force_chains draws."""
    import xml.etree.ElementTree as ET

    from .series import read_pvd
    allowed = "allowed: a series written by ddaframe run (output.series_every)"
    try:
        entries = read_pvd(pvd)
    except (ET.ParseError, OSError, ValueError, IndexError, TypeError) as exc:
        raise SceneError(f"plot: {pvd} cannot be read: {one_line(exc)}; {allowed}") from None
    if not entries:
        raise SceneError(f"plot: {pvd} lists no frame; {allowed}")
    last = max(e["step"] for e in entries)
    blocks = {e["name"]: e for e in entries if e["step"] == last}
    for block in ("discs", "contacts"):
        if block not in blocks:
            raise SceneError(f"plot: {pvd}: the last frame (step {last}) has no {block} block; {allowed}")
    discs = _read_frame_block(pvd.parent / blocks["discs"]["file"], "point", ("current_radius",), allowed)
    contacts = _read_frame_block(pvd.parent / blocks["contacts"]["file"], "cell",
                                 ("state", "normal_force"), allowed)
    return blocks["discs"]["time"], discs, contacts


def _read_frame_block(path: Path, kind: str, keys: tuple[str, ...], allowed: str):
    """The mesh of one VTU file of a frame, holding ``keys`` in its point or cell data
    (``kind``); cell data comes with its cells (the contact lines)."""
    from .series import read_vtu
    if not path.is_file():
        raise SceneError(f"plot: {path} does not exist (series.pvd lists it); {allowed}")
    try:
        mesh = read_vtu(path)
    except Exception as exc:  # noqa: BLE001 (meshio raises many kinds)
        raise SceneError(f"plot: {path} cannot be read as a VTU file ({one_line(exc)}); "
                         f"{allowed}") from None
    data = mesh.point_data if kind == "point" else mesh.cell_data
    missing = [k for k in keys if k not in data]
    if missing:
        raise SceneError(f"plot: {path} has no {kind} data {missing[0]!r}; {allowed}")
    if kind == "cell" and not mesh.cells:
        raise SceneError(f"plot: {path} has no cells; {allowed}")
    return mesh


MARKERS = {"shi": "o", "trapezoidal": "s", "conserving": "v", "central_difference": "^"}
STYLES = {"direct": "-", "cg": "--"}


def work_precision(result, path: Path, title: str | None = None) -> Path:
    """Error against wall time, log-log, one panel per probe and one line per
    integrator/solver (a work-precision diagram); points labelled with their dt, the
    lines of error-controlled runs (dotted, open markers) with their tolerance."""
    plt = _pyplot()
    names = result.probes
    cols = min(len(names), 3)
    rows = -(-len(names) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        ref = result.references[name]
        for line, runs in result.lines().items():
            integ, solver = line.split(" ")[0].split("/")
            controlled = line.endswith("tolerance")
            pts = [(r.wall_s, r.errors[name], r.tolerance if controlled else r.dt) for r in runs
                   if not r.stopped and np.isfinite(r.errors[name]) and r.errors[name] > 0]
            stopped = [r for r in runs if r.stopped]
            if pts:
                w, e, dts = zip(*pts)
                style = ":" if controlled else STYLES.get(solver, "-")
                ax.loglog(w, e, style, marker=MARKERS.get(integ, "o"), label=line,
                          mfc="none" if controlled else None)
                for wi, ei, di in zip(w, e, dts):
                    ax.annotate(f"tol {di:g}" if controlled else f"{di:g}", (wi, ei), fontsize=6,
                                xytext=(3, 2), textcoords="offset points")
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


def sweep_plot(rows: list[dict], path: Path, *, x: str, y: list[str], group: str | None = None,
               log_x: bool = False, log_y: bool = False, title: str | None = None,
               labels: dict | None = None) -> Path:
    """The figure of a parameter sweep (``ddaframe sweep``, docs/sweeps.md): one panel per
    column of ``y`` against column ``x``, one line per value of column ``group``.

    ``rows`` are the sweep's table rows (``{column: value}`` with a ``status``); only
    finished runs with finite numbers are drawn, the others are counted in the panel title.
    ``labels`` maps varied paths to their short names for the axes and the legend."""
    import json
    import math

    plt = _pyplot()
    labels = labels or {}

    def number(v):
        return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) \
            and math.isfinite(v) else None

    def key(v):
        return json.dumps(v, sort_keys=True, default=str)

    cols = min(len(y), 3)
    nrows = -(-len(y) // cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(4.4 * cols, 3.4 * nrows), squeeze=False)
    for ax, column in zip(axes.flat, y):
        lines: dict[str, list] = {}
        names: dict[str, str] = {}
        left_out = 0
        for row in rows:
            px, py = number(row.get(x)), number(row.get(column))
            if row.get("status") != "finished" or px is None or py is None \
                    or (log_x and px <= 0) or (log_y and py <= 0):
                left_out += 1
                continue
            g = row.get(group) if group else None
            lines.setdefault(key(g), []).append((px, py))
            names[key(g)] = f"{labels.get(group, group)} = {g}" if group else column
        xs = set()
        for n, (k, pts) in enumerate(lines.items()):
            pts.sort()
            xs.update(p[0] for p in pts)
            # markers and dashes differ, so lines that lie on each other stay visible
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="os^Dv<>p"[n % 8],
                    linestyle=("-", "--", ":", "-.")[n % 4], ms=max(2.5, 6.5 - 1.0 * n),
                    mfc="none" if n % 2 else None, label=names[k])
        ax.set_xscale("log" if log_x else "linear")
        ax.set_yscale("log" if log_y else "linear")
        if 0 < len(xs) <= 8:            # few x values: tick exactly those
            from matplotlib.ticker import NullFormatter
            ax.set_xticks(sorted(xs), [f"{v:g}" for v in sorted(xs)], fontsize=7)
            ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(labels.get(x, x), fontsize=8)
        ax.set_ylabel(column, fontsize=8)
        note = f" ({left_out} run{'s' if left_out != 1 else ''} not shown)" if left_out else ""
        ax.set_title(column + note, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        if group and lines:
            ax.legend(fontsize=6)
    for ax in list(axes.flat)[len(y):]:
        ax.axis("off")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
