"""Per-contact state with trial / commit / revert (as OpenSees materials do).

The iteration writes the *trial* arrays; ``commit`` accepts them at the end of a step,
``revert`` throws them away (e.g. when a step is cut and retried). ``carry_over`` moves
the committed state to the candidate pairs of the next step by pair key; pairs that are
new start from each field's initial value. The fields are those the contact laws declare
(``Term.state_fields``); this container knows none of them.
"""
from __future__ import annotations

import numpy as np

from ..terms.base import StateField


class ContactState:
    """The trial arrays are copied from the committed ones when they are first read or
    written after a ``revert`` (copy on write); ``commit`` hands the trial arrays over as
    the committed ones, which are never changed after that."""

    def __init__(self, fields: dict[str, StateField], keys: np.ndarray):
        self.fields = dict(fields)
        self.keys = keys
        m = keys.shape[0]
        self.committed = {k: np.full(m, f.initial, dtype=f.dtype) for k, f in self.fields.items()}
        self.revert()

    def _own(self) -> dict:
        """The trial arrays, copied from the committed ones first if they are shared."""
        if self._trial is None:
            self._trial = {k: v.copy() for k, v in self.committed.items()}
        return self._trial

    def __getitem__(self, name: str) -> np.ndarray:
        return self._own()[name]

    def __setitem__(self, name: str, value) -> None:
        self._own()[name][...] = value

    def commit(self) -> None:
        self.committed, self._trial = self._own(), None

    def revert(self) -> None:
        self._trial = None

    def next_step(self) -> "ContactState":
        """State for the next step on the same pairs: the committed arrays are shared (commit
        replaces them, never mutates them), the trial arrays are fresh copies."""
        new = ContactState.__new__(ContactState)
        new.fields, new.keys, new.committed = self.fields, self.keys, self.committed
        new.revert()
        return new

    def carry_over(self, new_keys: np.ndarray) -> "ContactState":
        """State for the next step's pairs (sorted keys), keeping committed values."""
        new = ContactState(self.fields, new_keys)
        if self.keys.size and new_keys.size:
            pos = np.searchsorted(self.keys, new_keys)
            pos = np.clip(pos, 0, self.keys.size - 1)
            hit = self.keys[pos] == new_keys
            for k in self.fields:
                new.committed[k][hit] = self.committed[k][pos[hit]]
        new.revert()
        return new
