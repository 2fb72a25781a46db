"""Prescribed translations in time, of walls and of groups of discs.

A motion is a ``MotionSpec`` of the resolved scene: a vector time function (see
``ddaframe.timefunctions``) that is a velocity (m/s) or a displacement from the initial
position (m). What a step needs of it is exact, not sampled:

* the translation over a step [t0, t1]: the integral of the velocity (exact for every
  kind of time function), or the difference of the displacements;
* the velocity a step ends with: the velocity at t1, or, for a displacement, the mean
  velocity of the step (t1 - t0 is the step; a displacement table has no derivative at its
  breakpoints).

A body that follows a motion has no state of its own: its position is a function of time,
so step cuts, checkpoints and resume need nothing but the model's time.
"""
from __future__ import annotations

import numpy as np


def translation(motion, t0: float, t1: float) -> np.ndarray:
    """(2,) translation of a ``MotionSpec`` (None: at rest) from t0 to t1."""
    if motion is None:
        return np.zeros(2)
    f = motion.function
    if motion.kind == "velocity":
        return np.asarray(f.integral(t0, t1), dtype=float)
    return np.asarray(f.value(t1), dtype=float) - np.asarray(f.value(t0), dtype=float)


def end_velocity(motion, t0: float, t1: float) -> np.ndarray:
    """(2,) velocity of a ``MotionSpec`` at the end of the step [t0, t1]."""
    if motion is None:
        return np.zeros(2)
    if motion.kind == "velocity":
        return np.asarray(motion.function.value(t1), dtype=float)
    return translation(motion, t0, t1) / (t1 - t0)


class WallSet:
    """The wall segments of a scene at any time: each wall translated by its motion."""

    def __init__(self, walls):
        self.walls = walls
        self.moving = tuple(k for k, m in enumerate(walls.motion) if m is not None)

    @property
    def count(self) -> int:
        return self.walls.count

    def offsets(self, t0: float, t1: float) -> np.ndarray:
        """(S, 2) translation of every segment from t0 to t1 (zero for walls at rest)."""
        out = np.zeros((self.count, 2))
        for w in self.moving:               # one row per moving wall, not per segment or disc
            out[self.walls.wall == w] = translation(self.walls.motion[w], t0, t1)
        return out

    def segments(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(start, end) (S, 2) of the segments at time t."""
        if not self.moving:
            return self.walls.start, self.walls.end
        off = self.offsets(0.0, t)
        return self.walls.start + off, self.walls.end + off

    def increments(self, t0: float, t1: float) -> np.ndarray:
        """(S, 4) increments of the wall segments as bodies of the step system: the
        translation, no rotation, no strain."""
        out = np.zeros((self.count, 4))
        if self.moving:
            out[:, :2] = self.offsets(t0, t1)
        return out
