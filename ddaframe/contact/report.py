"""What a run reports of its contacts: the last step's pairs with the laws' outputs."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class ContactReport:
    pairs: np.ndarray          # (m, 2) disc ids
    normal_force: np.ndarray   # (m,) compression positive
    shear_force: np.ndarray    # (m,) zero without a tangential law
    state: np.ndarray          # (m,) "open" | "stick" | "slip"
    penetration: np.ndarray    # (m,) dn at the end of the last step

    def __len__(self) -> int:
        return int(self.pairs.shape[0])

    @classmethod
    def empty(cls) -> "ContactReport":
        z = np.zeros(0)
        return cls(np.zeros((0, 2), dtype=np.int64), z, z, np.zeros(0, dtype="<U5"), z)
