"""Wall times of benchmark runs repeated in turn, the median of each kept.

A shared machine has slow phases that last seconds to minutes: one run per setting puts a
phase on whichever run it falls on, and a ratio of two such runs moves with it (10 to
20 % between campaigns here). Repeating the runs in turn (1, 2, ..., n, then 1, 2, ...
again) spreads a phase over all of them, and the median of each run's repeats drops the
repeat a phase fell on.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence


def round_robin(calls: Sequence[Callable[[], dict]], repeats: int, same: Sequence[str] = ("steps",),
                rerun: Callable[[dict], bool] = lambda first: True) -> list[dict]:
    """Each call's run (a dict with ``wall_s``), the calls made ``repeats`` times in turn:
    its first repeat's dict with ``wall_s`` the median repeat's wall time (the lower median
    of an even count) and ``walls`` every repeat's. Only the runs whose first repeat
    ``rerun`` accepts are repeated (e.g. the cheap ones). The runs are deterministic: the
    keys in ``same`` must agree between repeats (RuntimeError if not)."""
    first = [call() for call in calls]
    walls = [[r["wall_s"]] for r in first]
    again = [k for k, r in enumerate(first) if rerun(r)]
    for _ in range(repeats - 1):
        for k in again:
            r = calls[k]()
            differ = [key for key in same if r.get(key) != first[k].get(key)]
            if differ:
                raise RuntimeError(f"a repeat of a run gave other {', '.join(differ)}: "
                                   f"{[first[k].get(key) for key in differ]} then {[r.get(key) for key in differ]}")
            walls[k].append(r["wall_s"])
    out = []
    for r, w in zip(first, walls):
        out.append(dict(r, wall_s=sorted(w)[(len(w) - 1) // 2], walls=w))
    return out
