"""Contact events of a step: the switches whose time the error control locates.

A law's state switch inside a step happens, in the scheme, at a step's end. Where the
switch changes the contact force at once (a sliding contact that stops: the friction
force jumps from mu fn to whatever sticking needs), the error of placing it at the step's
end is of first order in the distance to the true switch time, and the step's error
estimate (from a1 - a0, ``ddaframe.stepsize``) does not see it. A law that has such
switches reports them (``ContactLaw.events``) with the error they make when they are not
located; the step controller redoes a step that ends past such an event, at the event
(docs/formulation.md §5.7, "Slip stops").
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np


class FrameMotion:
    """Relative motion of each contact's two sides in its (normal, shear) frame, from the
    discs' rates and accelerations of one step: (E . x, G . x) of each pair, each (m, 2),
    computed when a law first asks for it. ``frame(x, walls_move)``: the frame values of
    the discs' x (n, 4), with the walls moving at their step's velocity or at rest."""

    def __init__(self, frame, rate0: np.ndarray, accel0: np.ndarray, rate1: np.ndarray):
        self._frame, self._rate0, self._accel0, self._rate1 = frame, rate0, accel0, rate1

    @cached_property
    def rate0(self) -> np.ndarray:
        """(m, 2) at the start of the step."""
        return self._frame(self._rate0, True)

    @cached_property
    def accel0(self) -> np.ndarray:
        """(m, 2) of the start acceleration the step used (the algorithmic a0)."""
        return self._frame(self._accel0, False)

    @cached_property
    def rate1(self) -> np.ndarray:
        """(m, 2) at the end of the step."""
        return self._frame(self._rate1, True)


@dataclass(frozen=True)
class ContactEvents:
    """Events of one step: contact ``index`` switched at ``time`` (s from the step's start,
    estimated); left where the scheme put it, it makes a relative ``displacement`` and
    ``velocity`` error at the contact (both >= 0)."""

    index: np.ndarray          # (k,) contacts of the step's set
    time: np.ndarray           # (k,) s
    displacement: np.ndarray   # (k,) length
    velocity: np.ndarray       # (k,) length / s

    @classmethod
    def none(cls) -> "ContactEvents":
        e = np.zeros(0)
        return cls(np.zeros(0, dtype=np.int64), e, e, e)

    @property
    def count(self) -> int:
        return int(self.index.shape[0])

    @classmethod
    def merged(cls, parts) -> "ContactEvents":
        parts = [p for p in parts if p is not None and p.count]
        if not parts:
            return cls.none()
        return cls(*(np.concatenate([getattr(p, f) for p in parts])
                     for f in ("index", "time", "displacement", "velocity")))
