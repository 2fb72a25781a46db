"""The sweep on Dask: the cluster (a new local one or a running one), the runs submitted
and gathered with their progress lines, and the result (``execute``, ``SweepResult``)."""
from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from typing import Any, Callable

from ..errors import SceneError, one_line
from .planning import _INSTALL, Plan, Run
from .table import _write_plot, _write_table
from .worker import STATUSES, collect, run_one


@dataclass
class SweepResult:
    plan: Plan
    rows: list[dict]
    wall_s: float
    cluster: str
    written: list[str]
    notes: list[str] = field(default_factory=list)    # e.g. why sweep.png was not written

    @property
    def counts(self) -> dict[str, int]:
        out = {s: sum(r["status"] == s for r in self.rows) for s in STATUSES}
        out["reused"] = sum(bool(r["reused"]) for r in self.rows)
        return out

    @property
    def all_finished(self) -> bool:
        return all(r["status"] == "finished" for r in self.rows)

    def summary_line(self) -> str:
        c = self.counts
        return (f"sweep: {len(self.rows)} runs: {c['finished']} finished ({c['reused']} reused from "
                f"an earlier sweep), {c['stopped']} stopped, {c['failed']} failed; wall "
                f"{self.wall_s:.1f} s "
                + (f"({self.cluster})" if self.cluster.startswith("no cluster") else f"on {self.cluster}")
                + f"; outputs in {self.plan.out} "
                f"({', '.join(self.written)})")


def _row(plan: Plan, run: Run, status: str, wall_s, values: dict, message: str,
         reused: bool) -> dict:
    return {"name": run.name, **run.columns, "status": status, "reused": reused, "wall_s": wall_s,
            **{c: values.get(c) for c in plan.collect}, "message": message}


def execute(plan: Plan, progress: Callable[[str], None] | None = None) -> SweepResult:
    """Run the plan's unfinished runs on Dask and write sweep.csv, sweep.json, sweep.png.

    A local cluster (``distributed.LocalCluster``, one thread per worker process) unless
    ``plan.scheduler`` names a running one. A cluster that cannot be started or reached
    raises SceneError before anything is written."""
    t0 = time.perf_counter()
    rows: dict[str, dict] = {}
    for run in plan.runs:
        if run.name in plan.reused:
            s = plan.reused[run.name]
            rows[run.name] = _row(plan, run, "finished", s.get("wall_s"), collect(s, plan.collect),
                                  "", reused=True)
        else:
            rows[run.name] = _row(plan, run, "pending", None, {}, "", reused=False)
    todo = plan.todo
    cluster_text = "no cluster, every run had finished earlier"
    if progress is not None and plan.reused:
        progress(f"{len(plan.reused)} of {len(plan.runs)} runs finished earlier; reused")
    if todo:
        with _cluster(plan, len(todo)) as (client, cluster_text):
            if progress is not None and plan.scheduler is not None \
                    and not client.scheduler_info().get("workers"):
                progress(f"the cluster at {plan.scheduler} has no workers yet; the runs start "
                         f"when workers join (dask worker {plan.scheduler})")
            plan.out.mkdir(parents=True, exist_ok=True)
            (plan.out / "runs").mkdir(exist_ok=True)
            by_name = {r.name: r for r in todo}
            last_write = time.perf_counter()
            try:
                from distributed import as_completed
                futures = {}
                for run in todo:
                    task = {"name": run.name, "base": str(plan.base), "dir": str(run.dir.resolve()),
                            "assignments": [list(a) for a in run.assignments],
                            "record": run.record(plan.path, plan.base), "collect": plan.collect}
                    futures[client.submit(run_one, task, pure=False, retries=0,
                                          key=f"ddaframe-sweep-{run.name}-{os.urandom(4).hex()}")] = run.name
                for done, fut in enumerate(as_completed(futures), start=1):
                    name = futures[fut]
                    try:
                        res = fut.result()
                    except Exception as exc:       # the worker was lost, or the task could not run
                        res = {"status": "failed", "wall_s": None, "values": {},
                               "message": one_line(f"{type(exc).__name__}: {exc}")}
                    rows[name] = _row(plan, by_name[name], res["status"], res["wall_s"],
                                      res["values"], res["message"], reused=False)
                    if progress is not None:
                        progress(_progress_line(done, len(todo), rows[name], plan))
                    if time.perf_counter() - last_write > 2.0:
                        _write_table(plan, list(rows.values()), time.perf_counter() - t0, cluster_text)
                        last_write = time.perf_counter()
            finally:        # an interrupted sweep leaves its table with the pending runs
                _write_table(plan, list(rows.values()), time.perf_counter() - t0, cluster_text)
    else:
        plan.out.mkdir(parents=True, exist_ok=True)
    wall = time.perf_counter() - t0
    table = list(rows.values())
    written = _write_table(plan, table, wall, cluster_text)
    plotted, notes = _write_plot(plan, table)
    written += plotted
    return SweepResult(plan, table, wall, cluster_text, written, notes)


def _progress_line(done: int, total: int, row: dict, plan: Plan) -> str:
    w = len(str(total))
    text = f"[{done:>{w}}/{total}] {row['name']}: {row['status']}"
    if row["wall_s"] is not None:
        text += f", wall {row['wall_s']:.2f} s"
    values = [f"{c}={_fmt_short(row[c])}" for c in plan.collect if row[c] is not None]
    if values:
        text += "; " + ", ".join(values)
    if row["message"]:
        text += f"; {row['message']}"
    return text


def _fmt_short(v: Any) -> str:
    return f"{v:.4g}" if isinstance(v, float) else str(v)


class _cluster:
    """``with _cluster(plan, n) as (client, text)``: a Dask client on a new local cluster or
    on ``plan.scheduler``; failing to get one is bad input (SceneError)."""

    def __init__(self, plan: Plan, n_runs: int):
        self.plan, self.n_runs = plan, n_runs
        self.cluster = self.client = None

    def __enter__(self):
        import logging
        try:
            from distributed import Client, LocalCluster
        except ImportError as exc:
            raise SceneError(f"sweep: cannot import Dask's distributed package ({exc}); "
                             f"allowed: install it with  {_INSTALL}") from None
        if self.plan.scheduler is not None:
            try:
                self.client = Client(self.plan.scheduler)
            except Exception as exc:
                raise SceneError(f"--scheduler {self.plan.scheduler}: cannot connect "
                                 f"({type(exc).__name__}: {one_line(str(exc))}); allowed: the "
                                 f"address a running dask scheduler prints, e.g. "
                                 f"tcp://192.168.1.5:8786") from None
            n = len(self.client.scheduler_info().get("workers", {}))
            return self.client, f"the cluster at {self.plan.scheduler} ({n} workers when it started)"
        workers = self.plan.workers or max(1, min(os.cpu_count() or 1, self.n_runs))
        try:
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                        dashboard_address=None, silence_logs=logging.ERROR)
            self.client = Client(self.cluster)
        except Exception as exc:
            self.__exit__(None, None, None)
            raise SceneError(f"sweep: cannot start a local Dask cluster of {workers} workers "
                             f"({type(exc).__name__}: {one_line(str(exc))})") from None
        return self.client, f"{workers} local worker{'s' if workers != 1 else ''}"

    def __exit__(self, *exc):
        for thing in (self.client, self.cluster):
            if thing is not None:
                try:
                    thing.close()
                except Exception:
                    pass
        return False
