"""The contact stage of a step: detection, shared geometry, state carried between steps.

``begin_step`` runs the broad and narrow phase once per step, computes the geometry that
all contact laws share, and carries the committed contact state over to the new
candidate pairs by pair key. The laws then iterate on the trial state.
"""
from __future__ import annotations

import numpy as np

from ..scene.built import Detection
from ..terms.contact_terms import CLOSE_TOLERANCE
from .contacts import Contacts
from .detection import candidate_pairs
from .geometry import contact_geometry
from .state import ContactState


class ContactStage:
    def __init__(self, laws: list, detection: Detection):
        self.laws = laws                     # normal law first, then tangential laws
        self.detection = detection
        fields = {}
        for law in laws:
            fields.update(law.state_fields)
        self._fields = fields
        self.current: Contacts | None = None
        self._state = ContactState(fields, np.zeros(0, dtype=np.int64))

    def margin(self, discs, dt: float) -> float:
        """Search distance: given, or wide enough for any pair that can close this step."""
        if self.detection.policy == "paper":
            return 0.0
        if self.detection.search_distance is not None:
            return self.detection.search_distance
        speed = np.linalg.norm(discs.rate[:, :2], axis=1) + np.abs(discs.rate[:, 3]) * discs.radius / discs.length
        return 4.0 * dt * float(speed.max(initial=0.0)) + 0.01 * float(discs.radius.mean())

    def begin_step(self, discs, dt: float) -> Contacts:
        margin = self.margin(discs, dt)
        i, j = candidate_pairs(discs.position, discs.current_radius, max(margin, 1e-300))
        geom = contact_geometry(discs.position, discs.radius, discs.strain, discs.length, i, j)
        if self.detection.policy == "paper":
            geom = geom.subset(geom.dn0 >= 0.0)
        state = self._state.carry_over(geom.keys)
        state["closed"] = (geom.dn0 >= 0.0 if self.detection.policy == "paper"
                           else geom.dn0 > CLOSE_TOLERANCE * geom.distance)
        state["slipping"] &= state["closed"]
        self.current = Contacts(geom, state)
        return self.current

    def commit(self) -> None:
        self.current.state.commit()
        self._state = self.current.state

    def revert(self) -> None:
        self.current.state.revert()

    def snapshot(self) -> tuple:
        """The committed contact state and set (commit replaces, never mutates, them)."""
        return self._state, self.current

    def restore(self, snap: tuple) -> None:
        """Back to a ``snapshot()``: a failed step is thrown away whole."""
        self._state, self.current = snap
        if self.current is not None:
            self.current.state.revert()
