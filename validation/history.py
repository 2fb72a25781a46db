"""Per-step record of the disc state during a validation run."""
from __future__ import annotations

import numpy as np


class History:
    """Stacks time, positions, velocities and strains after every step (and step 0).

    ``snapshot_steps`` additionally keeps full configurations (position, radius, strain)
    at those step numbers, for the deformed-shape and strain-field figures. ``on_step``
    hooks ``fn(model)`` whose results are stacked under their name (e.g. contact forces).
    """

    def __init__(self, model, snapshot_steps=(), on_step=None):
        self.snapshot_steps = set(int(s) for s in snapshot_steps)
        self.on_step = dict(on_step or {})
        self._t, self._pos, self._vel, self._strain = [], [], [], []
        self._extra = {k: [] for k in self.on_step}
        self.snapshots: dict[int, dict] = {}
        self(model)

    def __call__(self, model) -> None:
        s = model.state
        self._t.append(model.time)
        self._pos.append(s.position.copy())
        self._vel.append(s.velocity.copy())
        self._strain.append(s.strain.copy())
        for k, fn in self.on_step.items():
            self._extra[k].append(fn(model))
        if model.step_count in self.snapshot_steps:
            self.snapshots[model.step_count] = {"time": model.time, "position": s.position.copy(),
                                                "radius": s.radius.copy(), "strain": s.strain.copy()}

    @property
    def time(self) -> np.ndarray:
        return np.array(self._t)

    @property
    def position(self) -> np.ndarray:        # (steps + 1, n, 2)
        return np.array(self._pos)

    @property
    def velocity(self) -> np.ndarray:        # (steps + 1, n, 2)
        return np.array(self._vel)

    @property
    def strain(self) -> np.ndarray:          # (steps + 1, n)
        return np.array(self._strain)

    def extra(self, name: str) -> np.ndarray:
        return np.array(self._extra[name])
