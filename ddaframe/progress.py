"""Progress of a run: a tqdm bar on stderr and/or one JSON line per report.

A report is made every ``every`` steps (and at the last step); each JSON line holds
``event`` ("start", "report" or "end"), ``step``, ``time`` (simulated, s), ``wall_s``
(since the start of this run), ``steps_per_s``, ``eta_s``, ``contacts`` (closed),
``candidates``, ``slipping``, ``contact_iterations`` and ``solver_iterations`` (of the
last step); the "end" line adds ``status`` (finished | stopped | signalled) and
``message``.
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
        self._bar = None
        if bar:
            try:
                from tqdm import tqdm
            except ImportError:                 # tqdm is a dependency; stay quiet without it
                tqdm = None
            if tqdm is not None:
                self._bar = tqdm(total=self.total, unit="step", dynamic_ncols=True, file=sys.stderr)
        self.log_path = log_json            # (the run's manifest lists it when it is in the run's folder)
        self._log = open(log_json, "a", buffering=1) if log_json is not None else None
        self._t0 = time.perf_counter()
        self._done = 0

    def _record(self, model, event: str) -> dict:
        wall = time.perf_counter() - self._t0
        rate = self._done / wall if wall > 0 and self._done else None
        left = None if self.total is None else max(self.total - self._done, 0)
        s = model.last_stats
        return {"event": event, "step": model.step_count, "time": model.time, "wall_s": wall,
                "steps_per_s": rate, "eta_s": left / rate if rate and left is not None else None,
                "contacts": s.closed, "candidates": s.candidates, "slipping": s.slipping,
                "contact_iterations": s.contact_iterations,
                "solver_iterations": s.solver_iterations}

    def _emit(self, record: dict) -> None:
        if self._log is not None:
            self._log.write(json.dumps(record) + "\n")

    def start(self, model) -> None:
        self._t0 = time.perf_counter()
        self._emit(self._record(model, "start") | {"steps_planned": self.total})

    def step(self, model) -> None:
        """After every step."""
        self._done += 1
        last = self._done == self.total if self.total is not None else model.finished
        if self._bar is not None:
            self._bar.update(1)
            if self._done % 10 == 0 or last:
                s = model.last_stats
                self._bar.set_postfix(t=f"{model.time:.4g}s", contacts=s.closed,
                                      iters=s.contact_iterations, refresh=False)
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
