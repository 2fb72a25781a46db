"""Parameter sweeps: one base scene run over a grid or a list of changes, on Dask.

``ddaframe sweep SWEEP.yaml`` (docs/sweeps.md). A sweep file is YAML with these keys:

``base`` (required)
    The scene file, relative to the folder of the sweep file (or absolute).
``set``
    ``{dotted.path: value}``: changes to the base scene made in every run, written as
    ``ddaframe run --set`` writes them (``contact.normal.stiffness``, ``discs.0.velocity``,
    ``discs.0.velocity.0``, ``time.steps``; ``null`` deletes a key).
``grid``
    ``{dotted.path: [value, ...]}``: one run per combination of the values (the cartesian
    product; the first key varies slowest).
``runs``
    ``[{name: ..., set: {dotted.path: value}}, ...]``: runs listed one by one, after the
    grid's runs. ``name`` is optional (default: the changes, as for a grid run); a run's
    ``set`` is applied after the sweep's ``set`` and may change the same paths.
``collect``
    ``{column: dotted path into the run's summary.json}``: the numbers put into the CSV,
    e.g. ``restitution: probes.restitution``, ``energy: energy.total``, ``steps: steps``,
    ``time_s: wall_s``. First parts allowed: ``SUMMARY_KEYS``.
``labels``
    ``{dotted.path: short name}``: the name of a varied path in run names and plot axes
    (default: the shortest unique tail of the path, e.g. ``stiffness``).
``plot``
    ``{x, y, group, log_x, log_y, title}`` or ``false``: the figure ``sweep.png``; ``x`` and
    ``group`` name a varied path (or its label) or a column; ``y`` is a list of columns.
    Defaults: ``x`` the first varied path with numbers, ``group`` the next varied path,
    ``y`` every collected column, ``log_x`` when the x values span a factor 50 or more.

At least one of ``grid`` and ``runs`` must give a run. Runs are named
``<index>_<label>=<value>_...`` (index from 0, zero-padded) or ``<index>_<name>``; each
writes ``OUT/runs/<run name>/`` as ``ddaframe run`` does, plus ``sweep_run.json`` (the
changes of the run; written first) and, for a failed run, ``error.txt`` (the traceback).

What counts as what:

* **bad input** (one line ``ddaframe: error: ...``, exit 2, nothing written, no cluster
  started): a wrong sweep file; a change that makes any run's scene invalid (every run's
  scene is built before anything runs); a ``collect`` path a run cannot have; a plot
  naming unknown columns; a wrong ``--out``, ``--workers`` or ``--scheduler``; Dask's
  ``distributed`` package missing.
* **stopped** run: a health check stopped it (``HealthStop``); its directory holds the
  last good state, the CSV its message.
* **failed** run: anything else raised while it ran (a singular system, a lost worker,
  an unexpected exception); the CSV holds the message, ``error.txt`` the traceback.

Stopped and failed runs do not stop the others. Running the sweep again into the same
directory reuses every run whose directory holds a ``manifest.json`` with ``finished:
true`` and the SHA-256 of the files its scene reads as they are now (``input_files``), a
``sweep_run.json`` with the same changes and a ``scene.resolved.json`` equal to the scene
it would run now (so an edited base scene, disc file, table or plugin reruns its runs);
their files are not touched. Every other run (missing, interrupted, stopped, failed,
changed) is run again into a cleared directory.

Outputs: ``OUT/sweep.csv`` (one row per run, see ``columns``), ``OUT/sweep.json``
(everything of the CSV, with the sweep's settings and counts) and ``OUT/sweep.png``
(when matplotlib is installed). Dask is imported only when a sweep runs.
"""
from __future__ import annotations

from .driver import SweepResult, execute
from .planning import FIXED_COLUMNS, SUMMARY_KEYS, Plan, Run, plan
from .spec import PlotEntry, RunEntry, SweepFile
from .worker import RUN_FILE, STATUSES, collect, run_one

__all__ = ["FIXED_COLUMNS", "RUN_FILE", "STATUSES", "SUMMARY_KEYS", "Plan", "PlotEntry", "Run",
           "RunEntry", "SweepFile", "SweepResult", "collect", "execute", "plan", "run_one"]
