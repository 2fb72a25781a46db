"""Wall time per phase of the step (contact detection, assembly, solve, update), less the
time numba spent compiling or loading kernels within it (``kernels.compile_seconds``: a
first run after an install compiles for seconds inside whichever phase calls a kernel
first; ``summary.json``'s ``compile_s`` reports it)."""
from __future__ import annotations

from contextlib import contextmanager
from time import perf_counter

from .kernels import compile_seconds

PHASES = ("detection", "assembly", "solve", "update")


class PhaseTimes:
    """Accumulated seconds per phase; ``update`` is whatever of a step is not in the others."""

    def __init__(self):
        self.seconds = dict.fromkeys(PHASES, 0.0)

    @contextmanager
    def phase(self, name: str):
        t0, c0 = perf_counter(), compile_seconds()
        try:
            yield
        finally:
            self.seconds[name] += perf_counter() - t0 - (compile_seconds() - c0)

    def start(self) -> tuple[float, float, float]:
        """The mark a step starts from, for ``add_rest``."""
        return perf_counter(), self.measured(), compile_seconds()

    def add_rest(self, name: str, mark: tuple[float, float, float]) -> None:
        """Add to phase ``name`` the time since ``mark`` that no timed phase holds, less the
        compiling in it."""
        t0, measured0, c0 = mark
        self.seconds[name] += perf_counter() - t0 - (self.measured() - measured0) - (compile_seconds() - c0)

    def measured(self) -> float:
        """Seconds in the phases timed directly (all but ``update``)."""
        return self.seconds["detection"] + self.seconds["assembly"] + self.seconds["solve"]

    def reset(self) -> None:
        self.seconds = dict.fromkeys(PHASES, 0.0)
