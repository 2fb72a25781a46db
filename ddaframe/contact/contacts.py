"""The contact set of one step: geometry (fixed in the step), the laws' state
(trial/committed), the pairs' connectivity and the chattering count of the open-close
iteration. Owned by the contact stage; the laws read it through ``ctx.contacts``."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import kernels
from .geometry import ContactGeometry
from .state import ContactState
from .topology import PairTopology


class FrameOnly:
    """What ``Contacts.local`` gives for the local increments (m, 8) of a solve when no law
    of the step reads them itself (``ContactLaw.reads_local_increments``): a key to their
    contact-frame components (``Contacts.frame_increments``, ``normal_increment``,
    ``shear_increment``), which it carries; the (m, 8) gather is not formed."""

    __slots__ = ("shape", "frame")

    def __init__(self, frame: np.ndarray):
        self.frame = frame                   # (m, 2): E . d, G . d
        self.shape = (frame.shape[0], 8)

    def __len__(self) -> int:
        return self.shape[0]

    def _refuse(self, *args, **kwargs):
        raise TypeError("the local increments (m, 8) were not gathered: a contact law that reads "
                        "them itself (not only through normal_increment / shear_increment) must "
                        "set reads_local_increments = True")

    __getitem__ = __array__ = __iter__ = _refuse


@dataclass
class Contacts:
    geometry: ContactGeometry
    state: ContactState
    topology: PairTopology
    #: state changes of each contact during this step's open-close iteration
    flips: np.ndarray = field(default=None)
    #: local increments (m, 8) at which nonlinear laws linearise (None: D = 0, the start of
    #: the step); set by the contact stage's Newton iteration
    linearised_at: np.ndarray | None = field(default=None)
    #: the laws are judging the kinematic predictor (before any solve of the step)
    predicting: bool = False
    #: (m,) the contacts the first trial closes only because they touch (to within the
    #: closing band; the normal law's ``judge`` under ``predicting``): closed for the normal
    #: law, open for the laws after it, until the next judgement; None: none
    touching: np.ndarray | None = None
    #: both sides' properties (discs, then wall segments: ``contact.bodies``); None: the
    #: discs' (contacts built outside a stage, e.g. by the property tests)
    bodies: object = None
    #: (S, 4) the step's increments of the wall segments (bodies n.. of the pairs), which
    #: follow the discs' in every gather of local increments; None: no walls
    prescribed: np.ndarray | None = None
    #: the step is the ``conserving`` integrator's: the laws give their energy-consistent
    #: end shares and start forces (docs/formulation.md §5.8)
    conserving: bool = False
    #: gather the local increments (m, 8) of a solve: some law reads them itself; else
    #: ``local`` gives a ``FrameOnly`` stand-in and only their (dn - dn0, ds) are formed
    gathers_local: bool = True
    #: (local increments, their (dn - dn0, ds)) of the last frame_increments call
    _frame_cache: tuple = field(default=(None, None), repr=False, compare=False)
    #: (global increments, their local (m, 8) gather) of the last local() call
    _local_cache: tuple = field(default=(None, None), repr=False, compare=False)

    #: after this many changes in one step a contact may only move towards the more
    #: constrained state (open -> closed, slip -> stick), so the iteration terminates
    LOCK_AFTER = 2

    def __post_init__(self):
        m = self.geometry.count
        if self.flips is None:
            self.flips = np.zeros(m, dtype=np.int64)

    @property
    def count(self) -> int:
        return self.geometry.count

    @property
    def pairs(self) -> np.ndarray:
        return self.topology.pairs

    @property
    def locked(self) -> np.ndarray:
        return kernels.active().at_least(self.flips, self.LOCK_AFTER)

    def linearisation(self) -> np.ndarray:
        """The local increments (m, 8) nonlinear laws linearise at (zeros at the start)."""
        return np.zeros((self.count, 8)) if self.linearised_at is None else self.linearised_at

    def local(self, d: np.ndarray) -> np.ndarray:
        """(m, 8) increments of each pair's discs from the global (n, 4) or (4n,) d; the
        last result is kept (the solve's increments are gathered once for all users)."""
        last, dl = self._local_cache
        if d is not last:
            x = np.ascontiguousarray(self.with_walls(d)).reshape(-1)
            # the laws will ask for (dn - dn0, ds) of these increments: one kernel pass
            z = kernels.active().frame_displacements(self.topology, self.geometry, x)
            dl = self.topology.gather(x) if self.gathers_local else FrameOnly(z)
            self._local_cache = (d, dl)
            self._frame_cache = (dl, z)
        return dl

    def with_walls(self, d: np.ndarray) -> np.ndarray:
        """Flat increments of all bodies: the discs' d, then the walls' prescribed ones."""
        if self.prescribed is None:
            return d
        return np.concatenate([np.ascontiguousarray(d).reshape(-1), self.prescribed.reshape(-1)])

    def frame_rates(self, x: np.ndarray, dt: float | None = None) -> np.ndarray:
        """(m, 2) (E . x, G . x) of every contact of the discs' (n, 4) rates or
        accelerations x: the relative normal and shear rate of its two sides, a wall side
        moving at its step's mean velocity (its prescribed increment / ``dt``) or, with
        ``dt`` None, at rest (a wall's acceleration is not known: 0)."""
        x = np.ascontiguousarray(x).reshape(-1)
        if self.prescribed is not None:
            walls = self.prescribed.reshape(-1)
            x = np.concatenate([x, walls / dt if dt is not None else np.zeros_like(walls)])
        return kernels.active().frame_displacements(self.topology, self.geometry, x)

    def forget_increments(self) -> None:
        """Drop the kept local increments (after commit; they are not needed again)."""
        self._local_cache = self._frame_cache = (None, None)

    def frame_increments(self, d: np.ndarray) -> np.ndarray:
        """(m, 2) normal and shear displacement increments (E . d, G . d) of local
        increments d (m, 8). Every law asks for them on the same d after a solve, so the
        last result is kept (local increment arrays are never modified in place)."""
        last, z = self._frame_cache
        if d is not last:
            if isinstance(d, FrameOnly):
                return d.frame
            z = np.einsum("mki,mi->mk", self.geometry.U, d)
            self._frame_cache = (d, z)
        return z

    def normal_increment(self, d: np.ndarray) -> np.ndarray:
        """E . d for local increments d (m, 8)."""
        return self.frame_increments(d)[:, 0]

    def shear_increment(self, d: np.ndarray) -> np.ndarray:
        """G . d for local increments d (m, 8)."""
        return self.frame_increments(d)[:, 1]
