"""Wall time per phase of the step (contact detection, assembly, solve, update)."""
from __future__ import annotations

from contextlib import contextmanager
from time import perf_counter

PHASES = ("detection", "assembly", "solve", "update")


class PhaseTimes:
    """Accumulated seconds per phase; ``update`` is whatever of a step is not in the others."""

    def __init__(self):
        self.seconds = dict.fromkeys(PHASES, 0.0)

    @contextmanager
    def phase(self, name: str):
        t0 = perf_counter()
        try:
            yield
        finally:
            self.seconds[name] += perf_counter() - t0

    def measured(self) -> float:
        """Seconds in the phases timed directly (all but ``update``)."""
        return self.seconds["detection"] + self.seconds["assembly"] + self.seconds["solve"]

    def reset(self) -> None:
        self.seconds = dict.fromkeys(PHASES, 0.0)
