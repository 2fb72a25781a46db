"""The linear system K D = F of one step, kept in the pieces it is made of.

* ``kdiag`` (4n,): the diagonal of the terms whose K is diagonal (``Term.diagonal``:
  inertia, elastic, viscosity); fixed within the step and assembled once.
* ``frame``: the contact laws that give their K in the contact frame (``contact_frame``
  laws), as the shared geometry's rows U = [E; G] (m, 2, 8) and the laws' summed C
  (m, 2, 2), so K_contacts = sum U^T C U. It is re-formed at each open-close iteration.
* ``local``: any other term (fixed springs, contact laws without the contact-frame form),
  as local blocks (n_e, 4k, 4k) with its entity-to-DOF map.

``matvec`` applies K without assembling it (all that CG and the explicit scheme need), in
the kernels of ``ddaframe.kernels``; ``assembled`` builds the BSR matrix for a direct
solve or a spectrum. ``rhs`` is F, (n, 4).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from . import kernels
from .assembly import BlockPattern, add_vector


@dataclass(frozen=True)
class LocalBlocks:
    """Local matrices (n_e, 4k, 4k) of one term on entities (n_e, k) of discs."""
    entities: np.ndarray
    k: np.ndarray

    @cached_property
    def dofs(self) -> np.ndarray:
        """(n_e, 4k) unknowns of each entity (formed once: every matvec of cg uses them)."""
        n_e, kk = self.entities.shape
        return (4 * self.entities[:, :, None] + np.arange(4)).reshape(n_e, 4 * kk)

    def add_product(self, x: np.ndarray, y: np.ndarray) -> None:
        """y += (these blocks) x, for flat x and y (4n,)."""
        kernels.active().local_product(self.dofs, self.k, x, y)

    def add_diagonal(self, y: np.ndarray) -> None:
        kernels.active().scatter_local(self.dofs, np.diagonal(self.k, axis1=1, axis2=2), y)

    def add_abs_row_sums(self, y: np.ndarray) -> None:
        kernels.active().scatter_local(self.dofs, self.abs_row_sums, y)

    @cached_property
    def abs_row_sums(self) -> np.ndarray:
        """(n_e, 4k) sums of |K| along each local row (formed once: the blocks of the
        step-fixed terms are shared by every open-close round of the step)."""
        return np.abs(self.k).sum(axis=2)

    @cached_property
    def kernel_parts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dofs, K, absolute row sums) as the kernels' ``small_pcg`` takes them."""
        return (self.dofs.astype(np.int64, copy=False), np.ascontiguousarray(self.k, dtype=float),
                self.abs_row_sums)


_NO_BLOCKS = LocalBlocks(np.zeros((0, 1), dtype=np.int64), np.zeros((0, 4, 4)))


def stiffness_ratio(diagonal: np.ndarray, mass: np.ndarray | None) -> float:
    """max over unknowns of (K_aa - mass_a) / mass_a of a system's diagonal and its inertia's
    (``StepSystem.stiffness_ratio``); inf without inertia."""
    if mass is None:
        return np.inf
    return max(kernels.active().largest_quotient(diagonal, mass, 1.0) - 1.0, 0.0)


#: a frame of at least this many contacts of which at most a quarter have a nonzero C
#: gives its matrix-free products on those alone (``Frame.products``)
COMPACT_FROM = 4096


@dataclass(frozen=True)
class Frame:
    """Contact laws in the contact frame: K = sum over contacts of U^T C U."""
    topology: object          # contact.topology.PairTopology
    geometry: object          # contact.geometry.ContactGeometry (U = [E; G], (m, 2, 8))
    C: np.ndarray             # (m, 2, 2)

    @property
    def products(self) -> "Frame":
        """The frame the matrix-free products, diagonal and row sums use: on a long list
        with most candidates open (their C is 0 and adds nothing: a bed under an impact),
        the contacts with a nonzero C alone, in their order, so that every entry adds the
        same terms in the same order (the same bits) at a fraction of the passes; else
        this frame."""
        return self._closed_only or self

    @cached_property
    def _closed_only(self) -> "Frame | None":
        """``products``' frame of the closed contacts, or None where this frame is used
        whole (formed once per system; None, not the frame itself, is kept: a frame that
        held itself would be a reference cycle, its arrays freed only by the collector)."""
        m = self.topology.count
        if m < COMPACT_FROM:
            return None
        keep = kernels.active().nonzero_frames(self.C)
        if 4 * keep.shape[0] > m:
            return None
        return Frame(self.topology.subset(keep), self.geometry.subset(keep), self.C[keep])


@dataclass(frozen=True)
class StepSystem:
    n: int
    kdiag: np.ndarray                         # (4n,) diagonal of the diagonal terms' K
    rhs: np.ndarray                           # (n, 4)
    frame: Frame | None = None
    local: tuple[LocalBlocks, ...] = field(default=())
    mass: np.ndarray | None = None            # (4n,) diagonal of the inertial terms' K (> 0)

    def stiffness_ratio(self) -> float:
        """max over unknowns of (K_aa - mass_a) / mass_a: how far the inertia dominates the
        diagonal (about (omega dt)^2 of the stiffest mode); inf without inertia."""
        return stiffness_ratio(self.diagonal_entries, self.mass)

    @property
    def size(self) -> int:
        return 4 * self.n

    def padded(self, bodies: int) -> "StepSystem":
        """This system on ``bodies`` >= n bodies: the extra ones (wall segments) with no
        term of their own yet (zero rows; the contact parts couple them, the constraints
        prescribe them)."""
        extra = bodies - self.n
        if extra <= 0:
            return self
        mass = None if self.mass is None else np.concatenate([self.mass, np.ones(4 * extra)])
        return replace(self, n=bodies, kdiag=np.concatenate([self.kdiag, np.zeros(4 * extra)]),
                       rhs=np.concatenate([self.rhs, np.zeros((extra, 4))]), mass=mass)

    def restrict(self, d: np.ndarray) -> np.ndarray:
        """The solver's unknowns (4n,) of increments d (n, 4) (all of them: no constraint)."""
        return d.reshape(-1)

    def expand(self, x: np.ndarray) -> np.ndarray:
        """Increments (n, 4) of the solver's unknowns x."""
        return x.reshape(self.n, 4)

    def with_parts(self, rhs: np.ndarray, frame: Frame | None = None, local=()) -> "StepSystem":
        """This system plus contact parts (the step-fixed parts are shared, not copied)."""
        return replace(self, rhs=rhs, frame=frame, local=self.local + tuple(local))

    # matrix-free ------------------------------------------------------------------
    def matvec(self, x: np.ndarray) -> np.ndarray:
        """K x for x of shape (4n,)."""
        y = kernels.active().diagonal_product(self.kdiag, x)
        if self.frame is not None and self.frame.topology.count:
            f = self.frame.products
            kernels.active().frame_product(f.topology, f.geometry, f.C, x, y)
        for part in self.local:
            part.add_product(x, y)
        return y

    def kernel_operator(self):
        """K's pieces as the kernels' ``small_pcg`` takes them: (kdiag, the frame's dofs,
        normal, arms and C, the local blocks' dofs, K and absolute row sums as tuples);
        None without a frame."""
        if self.frame is None or not self.frame.topology.count:
            return None
        f = self.frame.products
        parts = [p.kernel_parts for p in self.local or (_NO_BLOCKS,)]   # (one empty part:
        # the kernel's tuples are typed)
        dofs, k, abs_sums = zip(*parts)
        return self.kdiag, f.topology.dofs, f.geometry.normal, f.geometry.arms, f.C, dofs, k, abs_sums

    @cached_property
    def diagonal_entries(self) -> np.ndarray:
        """(4n,) diagonal of K (computed once per system)."""
        return self.diagonal()

    def diagonal(self) -> np.ndarray:
        """(4n,) diagonal of K."""
        d = kernels.active().copy(self.kdiag)
        if self.frame is not None and self.frame.topology.count:
            f = self.frame.products
            kernels.active().frame_diagonal(f.topology, f.geometry, f.C, d)
        for part in self.local:
            part.add_diagonal(d)
        return d

    def norm_inf_bound(self) -> float:
        """An upper bound of ||K||_inf: contributions of different contacts to the same
        diagonal block are summed in absolute value (exact when they do not cancel)."""
        rows = np.abs(self.kdiag)
        if self.frame is not None and self.frame.topology.count:
            f = self.frame.products
            kernels.active().frame_abs_row_sums(f.topology, f.geometry, f.C, rows)
        for part in self.local:
            part.add_abs_row_sums(rows)
        return kernels.active().largest_abs(rows)       # (rows >= 0: their largest)

    # assembled ----------------------------------------------------------------------
    def assembled(self) -> sp.bsr_matrix:
        """K as a BSR matrix (4x4 blocks)."""
        pairs = [] if self.frame is None else [self.frame.topology.pairs]
        others = [p.entities for p in self.local if p.entities.shape[1] >= 2]
        if others or not pairs:
            pattern = BlockPattern(self.n, _all_pairs(pairs + others))
        else:
            pattern = self.frame.topology.block_pattern
        data = pattern.diagonal_data(self.kdiag)
        if self.frame is not None and self.frame.topology.count:
            t = self.frame.topology
            smap = t.block_map if pattern is t.block_pattern else pattern.scatter_map(t.pairs)
            pattern.add_frame(data, smap, self.frame.geometry.U, self.frame.C)
        for part in self.local:
            pattern.add(data, pattern.scatter_map(part.entities), part.k)
        return pattern.matrix(data)


def _all_pairs(entity_lists) -> np.ndarray:
    """Every (a, b), a < b, of discs that share an entity."""
    out = [np.zeros((0, 2), dtype=np.int64)]
    for ents in entity_lists:
        k = ents.shape[1]
        for a in range(k):                 # loop over the entity's local discs (k <= 2 or so)
            for b in range(a + 1, k):
                lo, hi = np.minimum(ents[:, a], ents[:, b]), np.maximum(ents[:, a], ents[:, b])
                out.append(np.stack([lo, hi], axis=1)[lo != hi])
    return np.concatenate(out)


# ------------------------------------------------------------------- building


def _add_rows(target: np.ndarray, discs: np.ndarray, values: np.ndarray, all_discs) -> None:
    """target[discs] += values, summing repeated discs (a plain add when discs are all the
    discs in order, ``DiscState.all_discs``)."""
    if discs is all_discs:
        kernels.active().add_into(target, values)
    else:
        add_vector(target, discs, values.reshape(discs.shape[0], -1))


def fixed_system(n: int, terms, ctx, kept: dict | None = None) -> tuple[StepSystem, list]:
    """The step-fixed part: every term's blocks and loads, added once per step.

    Returns (system, [(term, entities, F)]) -- the loads are kept for the work of loads.
    ``kept``: a dict the caller keeps between steps; the summed diagonal and mass are then
    reused while every diagonal term returns the same (kept, read-only) K array as at the
    last step (the inertia and elastic terms keep theirs while dt does not change).
    """
    rhs, local, loads, diagonal = kernels.active().zeros((n, 4)), [], [], []
    every = ctx.discs.all_discs
    for term in terms:
        ents = term.entities(ctx)
        if term.diagonal:
            kd, f = term.diagonal_blocks(ctx)
            if kd is not None:
                diagonal.append((term, ents, kd))
        else:
            k, f = term.blocks(ctx)
            if k is not None:
                local.append(LocalBlocks(ents, k))
        _add_rows(rhs, ents, f, every)
        loads.append((term, ents, f))
    last = None if kept is None else kept.get("diagonal")
    if last is not None and last[0] == n and len(last[1]) == len(diagonal) and all(
            a[0] is b[0] and a[1] is b[1] and a[2] is b[2] and not b[2].flags.writeable
            for a, b in zip(last[1], diagonal)):
        kdiag, mass = last[2], last[3]
    else:
        kdiag, mass = _diagonal_sum(n, diagonal, every)
        if kept is not None:
            kept["diagonal"] = (n, diagonal, kdiag, mass)
    return StepSystem(n, kdiag, rhs, local=tuple(local), mass=mass), loads


def _diagonal_sum(n: int, diagonal, every) -> tuple[np.ndarray, np.ndarray | None]:
    """(4n,) the summed K diagonal of the diagonal terms, and that of the inertial ones
    (None without inertia, or when a disc has no mass); read-only."""
    kdiag, mass = np.zeros((n, 4)), None
    for term, ents, kd in diagonal:
        _add_rows(kdiag, ents, kd, every)
        if term.inertial:
            mass = np.zeros((n, 4)) if mass is None else mass
            _add_rows(mass, ents, kd, every)
    if mass is not None and not np.all(mass > 0.0):
        mass = None                            # a disc without mass: no inertia to compare with
    kdiag = kdiag.reshape(-1)
    kdiag.flags.writeable = False
    if mass is not None:
        mass = mass.reshape(-1)
        mass.flags.writeable = False
    return kdiag, mass


def with_contact_parts(base: StepSystem, topology, geometry, frame_c, frame_f, pair_blocks=(),
                       pair_f=None) -> StepSystem:
    """``base`` plus the contact laws' parts of the current trial state (formed by the
    contact stage): the summed contact-frame C (m, 2, 2) or None and f (m, 2), and the
    8x8 blocks (m, 8, 8) and loads (m, 8) of laws without the contact-frame form."""
    rhs = kernels.active().copy(base.rhs)
    kernels.active().frame_loads(topology, geometry, frame_f, rhs.reshape(-1))
    if pair_f is not None:
        rhs += topology.scatter_add(pair_f).reshape(base.n, 4)
    frame = Frame(topology, geometry, frame_c) if frame_c is not None else None
    return base.with_parts(rhs, frame, [_active_blocks(topology.pairs, k) for k in pair_blocks])


def _active_blocks(pairs: np.ndarray, k: np.ndarray) -> LocalBlocks:
    """The 8x8 blocks of the contacts where they are not zero (a law's blocks are zero on its
    open contacts, most of the candidates): every product then touches only those."""
    active = np.flatnonzero(np.abs(k).reshape(k.shape[0], -1).max(axis=1, initial=0.0) > 0.0)
    return LocalBlocks(pairs[active], k[active])
