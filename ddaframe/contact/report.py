"""What a run reports of its contacts: the last step's pairs with the laws' outputs."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np


@dataclass
class ContactReport:
    pairs: np.ndarray          # (m, 2) disc ids; the second is -1 on a wall (see ``wall``)
    normal_force: np.ndarray   # (m,) compression positive
    shear_force: np.ndarray    # (m,) zero without a tangential law
    state: np.ndarray          # (m,) "open" | "stick" | "slip"
    penetration: np.ndarray    # (m,) dn at the end of the last step
    #: the laws' other committed outputs by name (e.g. rolling_moment, bonded), (m,) each
    outputs: dict = field(default_factory=dict)
    #: the unit of each of ``outputs`` (``ContactLaw.report_units``)
    units: dict = field(default_factory=dict)
    #: (m,) the wall segment of a disc-wall contact, -1 for two discs; None: no walls
    wall: np.ndarray | None = None
    #: (m, 2) the nearest point of the wall segment to the disc centre (NaN for two discs)
    wall_point: np.ndarray | None = None
    #: (m, 2) the last step's contact normal n, from disc i to disc j (or to the wall): the
    #: contact's force on disc i is -normal_force n + shear_force t, t = (-n_y, n_x)
    normal: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    def forces_on_first(self) -> np.ndarray:
        """(m, 2) each contact's force on its first disc (i) in x and y; on the second, minus it."""
        n = self.normal
        t = np.column_stack([-n[:, 1], n[:, 0]])
        return -self.normal_force[:, None] * n + self.shear_force[:, None] * t

    #: the outputs that have their own fields (and the state)
    STANDARD: ClassVar[tuple[str, ...]] = ("closed", "normal_force", "slipping", "shear_force")

    def __len__(self) -> int:
        return int(self.pairs.shape[0])

    @classmethod
    def empty(cls) -> "ContactReport":
        z = np.zeros(0)
        return cls(np.zeros((0, 2), dtype=np.int64), z, z, np.zeros(0, dtype="<U5"), z, normal=np.zeros((0, 2)))
