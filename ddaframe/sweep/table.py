"""The outputs of a sweep: sweep.csv and sweep.json (one row per run) and the plot
sweep.png."""
from __future__ import annotations

import csv
import importlib.util
import json
from pathlib import Path
from typing import Any

from .planning import Plan
from .worker import STATUSES


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, dict)):
        return json.dumps(v, separators=(",", ":"))
    return str(v)


def _write_table(plan: Plan, rows: list[dict], wall: float, cluster: str) -> list[str]:
    """sweep.csv and sweep.json (each written whole, then moved into place)."""
    from ..output import write_json
    columns = plan.columns
    tmp = plan.out / "sweep.csv.tmp"
    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(columns)
        for row in rows:
            w.writerow([_cell(row.get(c)) for c in columns])
    tmp.replace(plan.out / "sweep.csv")
    counts = {s: sum(r["status"] == s for r in rows) for s in (*STATUSES, "pending")}
    info = {"sweep": str(plan.path), "base": str(plan.base), "out": str(plan.out.resolve()),
            "cluster": cluster, "wall_s": wall, "runs_total": len(rows),
            "counts": {**counts, "reused": sum(bool(r["reused"]) for r in rows)},
            "columns": columns, "override_columns": plan.override_columns, "labels": plan.labels,
            "collect": plan.collect,
            "plot": {k: v for k, v in plan.plot.items() if k != "labels"} if plan.plot else None,
            "runs": [{**{k: row[k] for k in ("name", "status", "reused", "wall_s", "message")},
                      "dir": str(Path("runs") / row["name"]),
                      "overrides": {p: row[p] for p in plan.override_columns},
                      "values": {c: row[c] for c in plan.collect}} for row in rows]}
    tmp = plan.out / "sweep.json.tmp"
    write_json(tmp, info)
    tmp.replace(plan.out / "sweep.json")
    return ["sweep.csv", "sweep.json"]


def _write_plot(plan: Plan, rows: list[dict]) -> tuple[list[str], list[str]]:
    """sweep.png when there is something to plot and matplotlib is installed: the files
    written and the notes saying why it was not."""
    written, notes = [], []
    if plan.plot is None:
        if not plan.plot_off:
            notes.append("no sweep.png: nothing to plot (no varied path of numbers and no plot.x)")
    elif importlib.util.find_spec("matplotlib") is None:
        notes.append("no sweep.png: matplotlib is not installed (pip install 'ddaframe[plots]')")
    else:
        from .. import plots
        plots.sweep_plot(rows, plan.out / "sweep.png", **plan.plot)
        written.append("sweep.png")
    return written, notes
