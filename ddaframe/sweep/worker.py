"""One run of a sweep, as the Dask workers run it (``run_one``), the collected numbers of
its summary, and the check that an earlier sweep finished it already. Light on
purpose: Dask pickles ``run_one`` by reference, so each worker imports this module."""
from __future__ import annotations

import json
import shutil
import traceback
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import HealthStop, one_line

if TYPE_CHECKING:
    from .planning import Run

RUN_FILE = "sweep_run.json"
STATUSES = ("finished", "stopped", "failed")


def _lookup(data: Any, path: str) -> Any:
    """The value at a dotted path of a mapping, or None."""
    node = data
    for part in path.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif isinstance(node, list) and part.lstrip("-").isdigit() and -len(node) <= int(part) < len(node):
            node = node[int(part)]
        else:
            return None
    return node


def _jsonable(data: Any) -> Any:
    """``data`` as it reads back from the JSON the outputs write (tuples as lists, numpy as
    Python numbers, numbers that are not finite as None)."""
    from ..output import json_text
    return json.loads(json_text(data))


def _finished_before(run: Run) -> dict | None:
    """The summary of a finished earlier run with the same changes and scene, whose files
    (disc files, series frames, tables, plugin files) had the contents they have now, or None."""
    from ..output import read_manifest
    d = run.dir
    manifest = read_manifest(d)
    if manifest is None or manifest.get("finished") is not True:
        return None
    try:
        record = json.loads((d / RUN_FILE).read_text())
        summary = json.loads((d / "summary.json").read_text())
        resolved = json.loads((d / "scene.resolved.json").read_text())
    except (OSError, ValueError):
        return None
    same = (isinstance(record, dict)
            and record.get("set") == _jsonable([list(a) for a in run.assignments])
            and resolved == run.resolved
            and manifest.get("input_files", {}) == run.input_files)
    return summary if same and isinstance(summary, dict) else None


def collect(summary: dict, paths: dict[str, str]) -> dict[str, Any]:
    """``{column: value at the dotted path of summary}``; None where the summary has none,
    or where its number is not finite: the values of summary.json as written (a NaN probe
    is null there), so a run collected as it ends and reused later gives the same cell."""
    from ..output import json_ready
    summary = json_ready(summary)
    return {column: _lookup(summary, target) for column, target in paths.items()}


def run_one(task: dict) -> dict:
    """Run one sweep run into its directory and return what the CSV needs; never raises.

    ``task``: ``base`` (scene path), ``assignments`` ([path, value] changes), ``dir`` (its
    output directory, cleared first), ``record`` (written to sweep_run.json), ``collect``
    ({column: summary path}). Returns ``name``, ``status`` (finished | stopped | failed),
    ``wall_s`` (the time loop), ``values`` (the collected ones) and ``message``. This is
    what the Dask workers run; it sets no signal handler (workers run it in a thread)."""
    from ..model import Model
    from ..output import write_json
    from ..runner import run_to_directory
    out = Path(task["dir"])
    result = {"name": task["name"], "status": "failed", "wall_s": None, "values": {},
              "message": ""}
    try:
        if out.exists():
            shutil.rmtree(out)
        out.mkdir(parents=True)
        write_json(out / RUN_FILE, task["record"])
        model = Model.from_yaml(task["base"], [tuple(a) for a in task["assignments"]])
        probes = None
        if model.scene.probes:
            from ..probes import ProbeRecorder
            probes = ProbeRecorder(model)
        outcome = run_to_directory(model, out, scene_path=Path(task["base"]), probes=probes,
                                   handle_signals=False)
        result.update(status="stopped" if outcome.stop is not None else "finished",
                      wall_s=outcome.wall_s, values=collect(outcome.summary, task["collect"]),
                      message=str(outcome.stop) if outcome.stop is not None else "")
    except HealthStop as exc:
        result.update(status="stopped", message=one_line(str(exc)))
    except Exception as exc:    # a failed run is reported, never raised: the others go on
        result["message"] = one_line(f"{type(exc).__name__}: {exc}")
        try:
            (out / "error.txt").write_text(traceback.format_exc())
        except OSError:
            pass
    return result
