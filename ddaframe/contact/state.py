"""Per-contact state with trial / commit / revert (as OpenSees materials do).

The iteration writes the *trial* arrays; ``commit`` accepts them at the end of a step,
``revert`` throws them away (e.g. when a step is cut and retried). ``carry_over`` moves
the committed state to the candidate pairs of the next step by pair key; pairs that are
new start from each field's initial value. The fields are those the contact laws declare
(``Term.state_fields``); this container knows none of them.
"""
from __future__ import annotations

import numpy as np

from .. import kernels
from ..terms.base import StateField


class ContactState:
    """Each trial array is copied from its committed one when it is first read after a
    ``revert`` (copy on write, field by field); a field first written whole is not copied
    (a law that sets a field before reading it, as the normal force at commit, costs one
    pass). ``commit`` hands the trial arrays over as the committed ones (the fields the
    step did not touch stay shared), which are never changed after that."""

    def __init__(self, fields: dict[str, StateField], keys: np.ndarray):
        self.fields = dict(fields)
        self.keys = keys
        m = keys.shape[0]
        self.committed = {k: np.full(m, f.initial, dtype=f.dtype) for k, f in self.fields.items()}
        self.revert()

    def __getitem__(self, name: str) -> np.ndarray:
        trial = self._trial.get(name)
        if trial is None:
            trial = self._trial[name] = kernels.active().copy(self.committed[name])
        return trial

    def __setitem__(self, name: str, value) -> None:
        trial = self._trial.get(name)
        if trial is None:
            old = self.committed[name]
            trial = self._trial[name] = np.empty(old.shape, dtype=old.dtype)
        kernels.active().assign(trial, value)

    def commit(self) -> None:
        for array in self._trial.values():     # committed: shared (state dicts, the next
            array.flags.writeable = False      # step), so a law that wrote one in place fails
        self.committed, self._trial = {**self.committed, **self._trial}, {}

    def revert(self) -> None:
        self._trial = {}

    def next_step(self) -> "ContactState":
        """State for the next step on the same pairs: the committed arrays are shared (commit
        replaces them, never mutates them); the trial arrays are made as they are touched."""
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
