"""The contact stage of a step: detection, shared geometry, state carried between steps.

``begin_step`` asks the Verlet list for the candidate pairs (rebuilt only when discs
have moved far enough), computes the geometry that all contact laws share once per
step, and carries the committed contact state over. While the list is unchanged the
pairs, their ``PairTopology`` (scatter maps) and the state arrays are the same from step
to step; after a rebuild the committed state moves to the new pairs by pair key. The
laws then iterate on the trial state.
"""
from __future__ import annotations

import numpy as np

from ..scene.resolved import Detection
from ..terms.contact_terms import CLOSE_TOLERANCE
from .contacts import Contacts
from .detection import VerletList
from .geometry import contact_geometry
from .state import ContactState
from .topology import PairTopology


class ContactStage:
    def __init__(self, laws: list, detection: Detection, radius: np.ndarray | None = None):
        self.laws = laws                     # normal law first, then tangential laws
        self.detection = detection
        fields = {}
        for law in laws:
            fields.update(law.state_fields)
        self._fields = fields
        self.current: Contacts | None = None
        self._state = ContactState(fields, np.zeros(0, dtype=np.int64))
        skin = detection.skin
        if skin is None:
            skin = 0.5 * float(np.median(radius)) if radius is not None and radius.size else 0.0
        self.verlet = VerletList(skin)
        self._topology: PairTopology | None = None

    def margin(self, discs, dt: float) -> float:
        """Search distance: given, or wide enough for any pair that can close this step."""
        if self.detection.policy == "paper":
            return 0.0
        if self.detection.search_distance is not None:
            return self.detection.search_distance
        rate = discs.rate
        speed = np.hypot(rate[:, 0], rate[:, 1]) + np.abs(rate[:, 3]) * (discs.radius / discs.length)
        return 4.0 * dt * float(speed.max(initial=0.0)) + 0.01 * float(discs.radius.mean())

    def begin_step(self, discs, dt: float) -> Contacts:
        margin = max(self.margin(discs, dt), 1e-300)
        i, j, rebuilt = self.verlet.pairs(discs.position, discs.current_radius, margin)
        if rebuilt or self._topology is None or self._topology.n != discs.count:
            self._topology = PairTopology(discs.count, i, j)
        topo = self._topology
        geom = contact_geometry(discs.position, discs.radius, discs.strain, discs.length,
                                topo.i, topo.j, topo.keys)
        if self.detection.policy == "paper":      # only the pairs overlapping now
            keep = geom.dn0 >= 0.0
            geom, topo = geom.subset(keep), topo.subset(keep)
        if np.array_equal(self._state.keys, topo.keys):
            state = self._state.next_step()
        else:
            state = self._state.carry_over(topo.keys)
        state["closed"] = (geom.dn0 >= 0.0 if self.detection.policy == "paper"
                           else geom.dn0 > CLOSE_TOLERANCE * geom.distance)
        state["slipping"] &= state["closed"]
        self.current = Contacts(geom, state, topo)
        return self.current

    def commit(self) -> None:
        self.current.state.commit()
        self._state = self.current.state
        self.current.forget_increments()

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

    def resume(self, state: ContactState, current: Contacts | None, n_discs: int) -> None:
        """Continue from a checkpoint: the committed state, the last step's contact set and
        the pairs of the Verlet list (already loaded into ``self.verlet``)."""
        self._topology = PairTopology(n_discs, self.verlet._i, self.verlet._j)
        self.restore((state, current))
