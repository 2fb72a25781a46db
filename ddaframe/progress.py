"""Progress of a run: a tqdm bar on stderr and/or one JSON line per report.

A report is made every ``every`` steps (and at the last step); each JSON line holds
``event`` ("start", "report" or "end"), ``step``, ``time`` (simulated, s), ``wall_s``
(since the start of this run), ``steps_per_s``, ``eta_s``, ``contacts`` (closed),
``candidates``, ``slipping``, ``contact_iterations`` and ``solver_iterations`` (of the
last step); the "end" line adds ``status`` (finished | stopped | signalled) and
``message``.

An error-controlled run (``time.tolerance``) has no planned number of steps: its bar runs
over the simulated time to ``time.end`` and its ETA (``eta_s``) is the wall time left at
the simulated time per wall second so far. The first step it accepts at ``time.dt_min``
with its error above the tolerance is reported when it happens, on the bar's stream and
as a "warning" line with ``message`` (the run goes on; ``ddaframe run`` warns again at
its end with the count): a tolerance the steps cannot meet shows in the first minutes,
not after hours at dt_min.
"""
from __future__ import annotations

import json
import sys
import time
from pathlib import Path


class Progress:
    def __init__(self, total_steps: int | None, bar: bool = True, log_json: Path | None = None,
                 every: int = 1):
        """``total_steps``: None when unknown (error-controlled steps): no ETA then."""
        self.total = None if total_steps is None else int(total_steps)
        self.every = max(1, int(every))
        self._want_bar = bar
        self._bar = None
        self._end = None                    # an error-controlled run's (start, end) time, s
        self._warned = False
        self.log_path = log_json            # (the run's manifest lists it when it is in the run's folder)
        self._log = open(log_json, "a", buffering=1) if log_json is not None else None
        self._t0 = time.perf_counter()
        self._done = 0

    def _record(self, model, event: str) -> dict:
        wall = time.perf_counter() - self._t0
        rate = self._done / wall if wall > 0 and self._done else None
        left = None if self.total is None else max(self.total - self._done, 0)
        eta = left / rate if rate and left is not None else None
        if self._end is not None and model.time > self._end[0]:     # at the simulated time's pace
            start, end = self._end
            eta = wall * max(end - model.time, 0.0) / (model.time - start)
        s = model.last_stats
        return {"event": event, "step": model.step_count, "time": model.time, "wall_s": wall,
                "steps_per_s": rate, "eta_s": eta,
                "contacts": s.closed, "candidates": s.candidates, "slipping": s.slipping,
                "contact_iterations": s.contact_iterations,
                "solver_iterations": s.solver_iterations}

    def _emit(self, record: dict) -> None:
        if self._log is not None:
            self._log.write(json.dumps(record) + "\n")

    def start(self, model) -> None:
        if self.total is None and model.stepper is not None:
            self._end = (model.time, model.scene.stepping.end)
        if self._want_bar:
            try:
                from tqdm import tqdm
            except ImportError:                 # tqdm is a dependency; stay quiet without it
                tqdm = None
            if tqdm is not None and self._end is not None:
                start, end = self._end
                self._bar = tqdm(total=end, initial=start, unit="s", dynamic_ncols=True, file=sys.stderr,
                                 bar_format="{l_bar}{bar}| t = {n:.4g}/{total:.4g} s "
                                            "[{elapsed}<{remaining}{postfix}]")
            elif tqdm is not None:
                self._bar = tqdm(total=self.total, unit="step", dynamic_ncols=True, file=sys.stderr)
        self._t0 = time.perf_counter()
        self._emit(self._record(model, "start") | {"steps_planned": self.total})

    def _warn_tolerance(self, model) -> None:
        """Once: the first step accepted at dt_min above the tolerance."""
        stepper = model.stepper
        if self._warned or stepper is None or not stepper.at_minimum:
            return
        self._warned = True
        message = (f"time.tolerance: step {model.step_count} (t = {model.time:.6g} s) was accepted at "
                   f"time.dt_min = {model.scene.stepping.dt_min:g} s with its error above the tolerance "
                   f"{model.scene.stepping.tolerance:g}; the run goes on, its steps at dt_min while their error "
                   f"is above it; allowed: a smaller dt_min, a larger tolerance, or a fixed dt")
        line = f"ddaframe: warning: {message}"
        if self._bar is not None:
            self._bar.write(line, file=sys.stderr)
        else:
            print(line, file=sys.stderr)
        self._emit(self._record(model, "warning") | {"message": message})

    def step(self, model) -> None:
        """After every step."""
        self._done += 1
        last = self._done == self.total if self.total is not None else model.finished
        if self._bar is not None:
            if self._end is not None:
                self._bar.update(model.time - self._bar.n)
            else:
                self._bar.update(1)
            if self._done % 10 == 0 or last:
                s = model.last_stats
                where = {"step": model.step_count} if self._end is not None else {"t": f"{model.time:.4g}s"}
                self._bar.set_postfix(**where, contacts=s.closed, iters=s.contact_iterations,
                                      refresh=False)
        self._warn_tolerance(model)
        if model.step_count % self.every == 0 or last:
            self._emit(self._record(model, "report"))

    def close(self, model, status: str = "finished", message: str | None = None) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
        if self._log is not None:
            self._emit(self._record(model, "end") | {"status": status, "message": message})
            self._log.close()
            self._log = None


def truncate_log(path: Path, step: int) -> None:
    """Keep the lines of a ``--log-json`` file up to ``step`` (``ddaframe resume`` from a
    checkpoint of that step appends to it): whole JSON lines of a step <= ``step``; what a
    kill left after them (lines of later steps, a torn line) goes. No file: nothing."""
    from .output import rewrite_lines

    def kept(line: bytes) -> bool:
        try:
            record = json.loads(line) if line.endswith(b"\n") else None
        except ValueError:
            return False
        return isinstance(record, dict) and isinstance(record.get("step"), int) and record["step"] <= step

    if path.is_file():
        rewrite_lines(path, lambda lines: [ln for ln in lines if kept(ln)])
