"""The contact stage: the one owner of each step's contact work.

The Model and the step system call the stage, never a contact law. In a step:

1. ``begin_step(ctx)``: the Verlet list gives the candidate pairs (rebuilt only when discs
   have moved far enough), the geometry all laws share is computed once, the committed
   contact state is carried over (by pair key after a rebuild) and each law sets its
   start-of-step trial state: first the normal law (its closing rule is the only one),
   then, with the normal law's linearised force, the later laws;
2. ``predict(ctx, d)`` and ``judge(ctx, d)`` in the open-close iteration: every law
   re-judges its trial state on a trial solution, in the declared order (the normal law,
   then the laws that depend on its force, each given that force as an argument);
3. ``system(base, ctx)``: the laws' blocks of the trial state added to the step system;
4. ``commit(ctx, d)``: the laws accept the step, in the same order; ``state_dict`` and
   ``load_state_dict`` are the stage's whole state (committed law state, last contact
   set, Verlet list) for step cuts, checkpoints and resume.

The laws' order is that of their slots (``ddaframe.terms.contact_terms.SLOTS``: normal,
damping, shear, rolling, cohesion; only the normal law is required). What a law is given
(``LawInputs``) is what the laws before it pass on (``ContactLaw.pass_on``): the normal
law its linearised force, a damping law that force with its dashpot added. Each law
declares the state fields it keeps; the stage owns the arrays.
"""
from __future__ import annotations

from dataclasses import fields as dataclass_fields
from functools import partial

import numpy as np

from .. import kernels
from ..assembly import add_vector
from ..errors import SceneError
from ..terms.registry import registered_terms
from ..terms.contact_terms import (SLOTS, ContactLaw, LawInputs, NormalLaw, adds_frame_blocks,
                                   has_conserving_form)
from .contacts import Contacts
from .detection import VerletList
from .events import ContactEvents, FrameMotion
from .geometry import ContactGeometry, contact_geometry
from .report import ContactReport
from .state import ContactState
from .topology import PairTopology
from .walls import WallList, nearest_point, wall_frame

_NO_INPUTS = LawInputs()


def _merged(i, j, wi, wj, bodies: int) -> tuple[np.ndarray, np.ndarray]:
    """Disc-disc pairs (i, j) and disc-wall pairs (wi, wj) in one list sorted by key."""
    keys = np.concatenate([i.astype(np.int64) * bodies + j, wi.astype(np.int64) * bodies + wj])
    keys.sort()
    return keys // bodies, keys % bodies


class ContactStage:
    def __init__(self, laws, detection, radius: np.ndarray | None = None, walls=None, bodies=None):
        """``walls``: a ``motion.WallSet`` (None: no walls); ``bodies``: both sides'
        properties (``contact.bodies.Bodies``; None: those of the discs in the step)."""
        laws = tuple(sorted(laws, key=lambda law: SLOTS.index(law.slot)))
        if not laws or not isinstance(laws[0], NormalLaw):
            raise SceneError("contact: a normal law is required before any other contact law")
        if len({law.slot for law in laws}) != len(laws):
            raise SceneError(f"contact: one law per slot; got {[law.name for law in laws]}")
        self.normal, self.laws = laws[0], laws
        #: a law's energy is not quadratic in the step: the step runs Newton (``linearise``)
        self.nonlinear = any(law.nonlinear for law in laws)
        #: some law reads the local increments (m, 8) themselves: the solves' are gathered
        self.gathers_local = self.nonlinear or any(law.reads_local_increments for law in laws)
        #: how each contact-frame law adds its C and f into the stage's sums: its own
        #: add_frame_blocks, or its frame_blocks added (where a subclass defines that nearer)
        self._add_frame = [law.add_frame_blocks if adds_frame_blocks(law)
                           else partial(ContactLaw.add_frame_blocks, law) for law in laws]
        self.detection = detection
        self._fields = {}
        for law in laws:
            for key, spec in law.state_fields.items():
                if key in self._fields:
                    raise SceneError(f"contact laws: state field {key!r} is declared by two laws "
                                     f"({[x.name for x in laws if key in x.state_fields]}); "
                                     f"allowed: each field declared by one law")
                self._fields[key] = spec
        self.current: Contacts | None = None
        # what each law is given (its earlier laws' ``pass_on``), of the trial state; the
        # last entry is what the last law passes on
        self._given: list[LawInputs] = [_NO_INPUTS] * (len(laws) + 1)
        self._committed = ContactState(self._fields, np.zeros(0, dtype=np.int64))
        skin = detection.skin
        if skin is None:
            skin = 0.5 * float(np.median(radius)) if radius is not None and radius.size else 0.0
        self.verlet = VerletList(skin)
        self.walls = walls if walls is not None and walls.count else None
        self.wall_list = WallList(skin) if self.walls is not None else None
        self.bodies = bodies
        #: (S, 4) the current step's increments of the wall segments (None: no walls)
        self.wall_increments: np.ndarray | None = None
        self._topology: PairTopology | None = None
        self._active: tuple | None = None     # (listed topology, active mask, its subset)
        #: keep each step's start forces per contact (``opening_forces``; the integrators
        #: that take an opening contact's force out of a0 set it)
        self.keep_start_forces = False
        self._start: tuple | None = None      # (closed at the start (m,), local forces (m, 8))
        #: the laws take their energy-consistent form (``use_conserving``)
        self.conserving = False
        self._radius_mean: tuple | None = None    # (radius array, its mean), see margin
        self._start_fields: dict = {}       # the committed state fields at the step's start

    # --- one step ------------------------------------------------------------------
    def margin(self, discs, dt: float) -> float:
        """Search distance: given, or wide enough for any pair that can close this step."""
        if self.detection.policy == "paper":
            return 0.0
        if self.detection.search_distance is not None:
            return self.detection.search_distance
        speed = float(kernels.active().max_speed(discs.rate, discs.radius, float(discs.length)))
        return 4.0 * dt * speed + 0.01 * self._mean_radius(discs.radius)

    def _mean_radius(self, radius: np.ndarray) -> float:
        """The mean natural radius (kept: the radii do not change in a run)."""
        kept = self._radius_mean
        if kept is None or kept[0] is not radius:
            kept = self._radius_mean = (radius, float(radius.mean()))
        return kept[1]

    def begin_step(self, ctx) -> Contacts:
        """The step's contact set, with every law's start-of-step trial state; sets
        ``ctx.contacts``."""
        discs = ctx.discs
        margin = max(self.margin(discs, ctx.dt), 1e-300)
        radius = discs.current_radius
        i, j, rebuilt = self.verlet.pairs(discs.position, radius, margin)
        bodies = discs.count
        if self.walls is not None:
            start, end = self.walls.segments(ctx.time)
            self.wall_increments = self.walls.increments(ctx.time, ctx.time + ctx.dt)
            # the walls' own travel in the step widens their search (twice it: a margin)
            travel = float(np.hypot(self.wall_increments[:, 0], self.wall_increments[:, 1]).max(initial=0.0))
            wi, ws, wall_rebuilt = self.wall_list.pairs(discs.position, radius, start, end,
                                                        margin + 2.0 * travel)
            bodies += self.walls.count
            if rebuilt or wall_rebuilt:
                i, j = _merged(i, j, wi, discs.count + ws, bodies)
            rebuilt |= wall_rebuilt
        if rebuilt or self._topology is None or self._topology.n != bodies:
            i, j = self._with_kept(i, j, bodies)
            self._topology = PairTopology(bodies, i, j)
        topo = self._topology
        if self.walls is None:
            geom, active = contact_geometry(discs.position, discs.radius, discs.strain, discs.length,
                                            topo.i, topo.j, topo.keys), None
        else:
            geom, active = self._geometry_with_walls(discs, topo, start, end)
        if self.detection.policy == "paper":      # only the pairs overlapping now
            active = (geom.dn0 >= 0.0) if active is None else active & (geom.dn0 >= 0.0)
        if active is not None and not np.all(active):
            geom, topo = geom.subset(active), self._subset(topo, active)
        keys = self._committed.keys
        if keys is topo.keys or np.array_equal(keys, topo.keys):
            state = self._committed.next_step()
        else:
            state = self._committed.carry_over(topo.keys)
        self.current = ctx.contacts = Contacts(geom, state, topo, bodies=self.bodies,
                                               prescribed=self.wall_increments,
                                               gathers_local=self.gathers_local,
                                               conserving=self.conserving)
        self._start_fields = state.committed      # (shared: commit replaces, never mutates)
        for k, law in enumerate(self.laws):
            law.start_step(ctx, self._given[k])
            self._given[k + 1] = law.pass_on(ctx, self._given[k])
        if self.keep_start_forces and self.current.count:
            # the start forces of the laws that end with the normal spring (not a bond's)
            local = np.zeros((self.current.count, 8))
            for law, inputs in zip(self.laws, self._given):
                if not law.acts_open:
                    local += law.start_loads(ctx, inputs)
            self._start = (self.inputs.normal.closed.copy(), local)
        else:
            self._start = None
        return self.current

    def use_conserving(self) -> None:
        """The laws take their energy-consistent form (the ``conserving`` integrator;
        docs/formulation.md §5.8): each gives its end share of a force averaged over the step
        and its physical start force; the normal spring's is nonlinear in D, so the step runs
        Newton. A law without that form (capability flag ``conserving``) is refused."""
        refused = [law.name for law in self.laws if not has_conserving_form(law)]
        if refused:
            allowed = sorted(name for name, cls in registered_terms().items()
                             if issubclass(cls, ContactLaw) and has_conserving_form(cls))
            raise SceneError(f"integrator: 'conserving' has no energy-consistent form of the contact "
                             f"law(s) {', '.join(refused)}; allowed: {', '.join(allowed)}")
        self.conserving = self.nonlinear = True

    def opening_forces(self, ctx) -> np.ndarray | None:
        """(n, 4) start-of-step forces on the discs of the contacts closed at the start of
        the step that the trial state holds open (None when there are none): what an
        integrator takes out of the start acceleration, so an opening contact's force does
        not act on in the step it opens in (docs/formulation.md §5.6)."""
        if self._start is None:
            return None
        closed0, local = self._start
        opening = closed0 & ~self.inputs.normal.closed
        if not opening.any():
            return None
        topo = ctx.contacts.topology
        out = np.zeros((topo.n, 4))
        add_vector(out, topo.pairs[opening], local[opening])
        return out[:ctx.discs.count]

    def _geometry_with_walls(self, discs, topo: PairTopology, start, end):
        """The geometry of disc-disc and disc-wall candidates (pairs j >= n are walls),
        and which candidates are active (a shared wall vertex counts once)."""
        n = discs.count
        wall = topo.j >= n
        dd, dw = np.flatnonzero(~wall), np.flatnonzero(wall)
        m = topo.count
        dist, dn0, normal, arms = np.empty(m), np.empty(m), np.empty((m, 2)), np.empty((m, 4))
        if dd.size:
            g = contact_geometry(discs.position, discs.radius, discs.strain, discs.length,
                                 topo.i[dd], topo.j[dd], topo.keys[dd])
            dist[dd], dn0[dd], normal[dd], arms[dd] = g.distance, g.dn0, g.normal, g.arms
        active = np.ones(m, dtype=bool)
        if dw.size:
            out = wall_frame(discs.position, discs.radius, discs.strain, discs.length, topo.i[dw],
                             topo.j[dw] - n, start, end)
            dist[dw], dn0[dw], normal[dw], arms[dw], active[dw] = out
        geom = ContactGeometry(i=topo.i, j=topo.j, distance=dist, dn0=dn0, normal=normal, arms=arms,
                               keys=topo.keys)
        return geom, active

    def _subset(self, topo: PairTopology, active: np.ndarray) -> PairTopology:
        """The listed pairs where ``active``, kept while the list and the mask are the same
        (its scatter maps are then reused)."""
        last = self._active
        if last is not None and last[0] is topo and np.array_equal(last[1], active):
            return last[2]
        sub = topo.subset(active)
        self._active = (topo, active, sub)
        return sub

    def _with_kept(self, i: np.ndarray, j: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The listed pairs plus the committed ones a law keeps listed (``keep_listed``),
        sorted by key, without repeats."""
        st = self._committed
        kept = [law.keep_listed(st.committed) for law in self.laws]
        kept = [k for k in kept if k is not None and np.any(k)]
        if not kept or not st.keys.size:
            return i, j
        keys = st.keys[np.logical_or.reduce(kept)]
        keys = np.union1d(i.astype(np.int64) * n + j, keys)
        return keys // n, keys % n

    def _pass_on(self, ctx) -> None:
        """Re-derive what every law is given (after a change of state or linearisation)."""
        for k in range(len(self.laws)):
            self._given[k + 1] = self.laws[k].pass_on(ctx, self._given[k])

    @property
    def inputs(self) -> LawInputs:
        """What the last law passes on, of the trial state (the normal response and what
        the later laws added to it)."""
        return self._given[-1]

    def judge(self, ctx, d: np.ndarray) -> bool:
        """Every law re-judges its trial state on the local increments d (m, 8)
        (``_judge_in_order``); True when any contact changed (each change counts towards
        the chattering lock)."""
        changed = self._judge_in_order(ctx, d)
        kernels.active().count_changes(ctx.contacts.flips, changed)
        return bool(changed.any())

    def _judge_in_order(self, ctx, d: np.ndarray, keeps=lambda law: False):
        """Every law but those ``keeps`` names re-judges its trial state on d, in order, each
        given what the laws before it pass on after their judgement; the contacts that
        changed (None when no law judged)."""
        changed = None
        for k, law in enumerate(self.laws):
            if not keeps(law):
                c = law.judge(ctx, d, self._given[k])
                changed = c if changed is None else changed | c
            self._given[k + 1] = law.pass_on(ctx, self._given[k])
        return changed

    def predict(self, ctx, d: np.ndarray) -> None:
        """First trial states: those of the predicted increments d (m, 8); these changes do
        not count towards the chattering lock. Under ``conserving`` a law that does not
        keep its force from step to step (``keeps_force``) keeps its committed state: the
        prediction's a0 lacks its force, so it would move a sticking contact as if free."""
        ctx.contacts.predicting = True
        try:
            self._judge_in_order(ctx, d, lambda law: self.conserving and not law.keeps_force)
        finally:
            ctx.contacts.predicting = False
        ctx.contacts.flips[...] = 0

    def linearise(self, ctx, d: np.ndarray) -> None:
        """Nonlinear laws linearise at the local increments d (m, 8) from now on; what the
        laws pass on (the normal response) is re-derived there."""
        ctx.contacts.linearised_at = d
        self._pass_on(ctx)

    def close(self, ctx, mask: np.ndarray) -> None:
        """Make the normal law treat exactly ``mask`` as closed (the spectrum's worst case)."""
        self.normal.close(ctx, mask)
        self._pass_on(ctx)

    def system(self, base, ctx, exclude=()):
        """``base`` plus every law's blocks of the trial state (but those named in ``exclude``)."""
        from ..system import with_contact_parts
        contacts = ctx.contacts
        topo, geom = contacts.topology, contacts.geometry
        m = topo.count
        if m == 0:
            return base
        base = base.padded(topo.n)         # wall segments are bodies n.. of the pairs
        # the contact-frame laws add their C and f into the sums, in slot order
        kern = kernels.active()
        c_sum, f_frame, f_local, local = kern.zeros((m, 2, 2)), kern.zeros((m, 2)), None, []
        has_c = False
        for law, inputs, add in zip(self.laws, self._given, self._add_frame):
            if law.name in exclude:
                continue
            if law.contact_frame:
                has_c |= bool(add(ctx, inputs, c_sum, f_frame))
            else:
                k, f = law.blocks(ctx, inputs)
                if k is not None:
                    local.append(k)
                f_local = f if f_local is None else f_local + f
        return with_contact_parts(base, topo, geom, c_sum if has_c else None, f_frame, local, f_local)

    def energy(self, ctx, d: np.ndarray) -> np.ndarray:
        """(m,) summed energy of the laws for local increments d (m, 8) of the trial state."""
        return sum(law.energy(ctx, d, inputs) for law, inputs in zip(self.laws, self._given))

    def start_forces(self, ctx, f: np.ndarray) -> None:
        """f (n, 4) += the laws' forces at D = 0 (their F; the K blocks give nothing at D = 0)."""
        contacts = ctx.contacts
        if contacts is None or not contacts.count:
            return
        out = np.zeros((contacts.topology.n, 4)) if contacts.topology.n > f.shape[0] else f
        for law, inputs in zip(self.laws, self._given):
            if contacts.conserving:     # the physical force of the start state (§5.8)
                local = np.einsum("mai,ma->mi", contacts.geometry.U, law.start_frame_force(ctx, inputs))
            else:
                local = law.start_loads(ctx, inputs)
            add_vector(out, contacts.pairs, local)
        if out is not f:
            f += out[:f.shape[0]]          # the walls' reactions are not forces on discs

    def events(self, ctx, rate0: np.ndarray, accel0: np.ndarray, rate1: np.ndarray) -> ContactEvents:
        """The step's contact events (``contact.events``), after its commit: the laws'
        switches that change a force at once, from the discs' rates (n, 4) at the start and
        the end and the start acceleration the step used (walls move at their step's mean
        velocity)."""
        contacts = ctx.contacts
        if contacts is None or not contacts.count:
            return ContactEvents.none()
        dt = ctx.dt
        motion = FrameMotion(lambda x, wall: contacts.frame_rates(x, dt if wall else None),
                             rate0, accel0, rate1)
        return ContactEvents.merged(law.events(ctx, self._start_fields, motion, dt, inputs)
                                    for law, inputs in zip(self.laws, self._given))

    def commit(self, ctx, d: np.ndarray) -> None:
        """Accept the step with the global increments d (n, 4)."""
        contacts = ctx.contacts
        dl = contacts.local(d)
        for law, inputs in zip(self.laws, self._given):
            law.commit(ctx, dl, inputs)
        self._accept(contacts)

    def initial(self, ctx) -> Contacts:
        """The contacts of the initial state, committed with the normal force of any initial
        overlap (the normal law's commit of zero increments), so its energy counts from the start."""
        contacts = self.begin_step(ctx)
        self.normal.commit(ctx, np.zeros((contacts.count, 8)), _NO_INPUTS)
        self._accept(contacts)
        return contacts

    def _accept(self, contacts: Contacts) -> None:
        contacts.state.commit()
        self._committed = contacts.state
        contacts.forget_increments()

    # --- results ---------------------------------------------------------------------
    @property
    def closed(self) -> np.ndarray:
        """(m,) bool: the contacts the normal law holds closed in the trial state."""
        return self.inputs.normal.closed

    def outputs(self, ctx) -> dict[str, np.ndarray]:
        """The laws' committed per-contact outputs by name (``ContactLaw.report``)."""
        out = {}
        for law in self.laws:
            out.update(law.report(ctx))
        return out

    def stored_energies(self, ctx) -> dict[str, float]:
        """Energy the laws hold in the committed state, by ``stored_energy_key``."""
        out: dict[str, float] = {}
        for law in self.laws:
            key = law.stored_energy_key
            if key is not None:
                out[key] = out.get(key, 0.0) + kernels.active().total(law.stored_energy(ctx))
        return out

    def report(self, ctx, last_d: np.ndarray) -> ContactReport:
        """The contacts of the last step, with the laws' committed outputs."""
        c = self.current
        out = self.outputs(ctx)
        zero = np.zeros(c.count)
        closed = out.get("closed", np.zeros(c.count, dtype=bool))
        slipping = out.get("slipping", np.zeros(c.count, dtype=bool))
        state = np.where(~closed, "open", np.where(slipping, "slip", "stick"))
        dl = c.topology.gather(c.with_walls(last_d))
        extra = {k: v.copy() for k, v in out.items() if k not in ContactReport.STANDARD}
        pairs, wall, point = c.pairs.copy(), None, None
        if self.walls is not None:
            n = ctx.discs.count
            on_wall = pairs[:, 1] >= n
            wall = np.where(on_wall, pairs[:, 1] - n, -1)
            pairs[on_wall, 1] = -1
            point = np.full((c.count, 2), np.nan)
            start, end = self.walls.segments(ctx.time)
            k, s = pairs[on_wall, 0], wall[on_wall]
            point[on_wall] = nearest_point(ctx.discs.position[k], start[s], end[s])
        units = {k: u for law in self.laws for k, u in law.report_units.items() if k in extra}
        return ContactReport(pairs, out.get("normal_force", zero).copy(),
                             out.get("shear_force", zero).copy(), state,
                             c.geometry.dn0 + c.normal_increment(dl), extra, units, wall, point,
                             c.geometry.normal.copy())

    # --- state ------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """The stage's whole state: committed law state, the last step's contact set and the
        Verlet list. The arrays are shared, not copied: the stage replaces them at each
        commit and rebuild and never changes them in place."""
        st = self._committed
        sd = {"keys": st.keys, "fields": dict(st.committed), "verlet": self.verlet.state_dict()}
        if self._topology is not None:       # the pair list: the Verlet list's and the kept pairs
            sd["listed"] = {"i": self._topology.i, "j": self._topology.j}
        if self.current is not None:
            g = self.current.geometry
            sd["current"] = {f.name: getattr(g, f.name) for f in dataclass_fields(ContactGeometry)}
        if self.walls is not None:
            sd["walls"] = self.wall_list.state_dict()
            if self.wall_increments is not None:
                sd["wall_increments"] = self.wall_increments
        return sd

    def state_problem(self, sd) -> str | None:
        """What makes ``sd`` not a ``state_dict()`` of this stage (one phrase starting with
        "contact state:"), or None: its parts, its laws' fields and its walls."""
        if not isinstance(sd, dict):
            return f"contact state: of type {type(sd).__name__}, not a mapping"
        absent = [k for k in ("keys", "fields", "verlet") if k not in sd]
        if absent:
            return f"contact state: no {absent[0]!r}"
        missing = sorted(set(self._fields) - set(sd["fields"]))
        if missing:
            return f"contact state: fields {missing} missing; the saved state is of other contact laws"
        if ("walls" in sd) != (self.walls is not None):
            return ("contact state: " + ("it has walls, this scene has none" if "walls" in sd
                                         else "it has no walls, this scene has walls"))
        return None

    def load_state_dict(self, sd: dict, n_discs: int) -> None:
        """Back to a ``state_dict()`` (a cut step, a checkpoint); a state of other contact
        laws or walls is a SceneError (``state_problem``)."""
        problem = self.state_problem(sd)
        if problem is not None:
            raise SceneError(problem)
        st = ContactState(self._fields, np.asarray(sd["keys"]))
        st.committed = {k: np.asarray(sd["fields"][k]) for k in self._fields}
        st.revert()
        self._committed = st
        self.verlet.load_state_dict(sd["verlet"])
        bodies = n_discs
        if self.walls is not None:
            self.wall_list.load_state_dict(sd["walls"])
            w = sd.get("wall_increments")
            self.wall_increments = None if w is None else np.asarray(w)
            bodies += self.walls.count
        i, j = ((np.asarray(sd["listed"]["i"]), np.asarray(sd["listed"]["j"])) if "listed" in sd
                else self.verlet.listed)
        t = self._topology
        if t is None or t.n != bodies or not (np.array_equal(t.i, i) and np.array_equal(t.j, j)):
            self._topology = PairTopology(bodies, i, j)
        self.current = None
        self._given = [_NO_INPUTS] * (len(self.laws) + 1)
        if "current" in sd:
            geom = ContactGeometry(**{k: np.asarray(v) for k, v in sd["current"].items()})
            listed = self._topology
            same = geom.count == listed.count and np.array_equal(geom.keys, listed.keys)
            topo = listed if same else PairTopology(bodies, geom.i, geom.j)
            self.current = Contacts(geom, st, topo, bodies=self.bodies, prescribed=self.wall_increments,
                                    gathers_local=self.gathers_local, conserving=self.conserving)
