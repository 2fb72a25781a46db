"""Contact laws: the sub-models of one contact, called by the contact stage in a declared order.

Every contact law is a pair term in the iteration phase: its blocks are re-formed at each
open-close iteration from the step's fixed geometry (``ContactGeometry``: dn0, E, G,
shared by all laws) and the trial contact state. The contact stage
(``ddaframe.contact.stage``) is the only caller; it runs the laws in the order of their
``slot`` (``SLOTS``): first the normal law, whose closing rule is the only one and whose
linearised force ``NormalResponse`` it then hands to every later law as an argument
(``LawInputs``), so that no law reads what another left on a shared object. Each law
declares the per-contact state it keeps (``state_fields``); the stage carries it from step
to step (trial / commit / revert) and through checkpoints.

The hooks a law implements (all vectorised over the contacts):

* ``start_step(ctx, inputs)``: the trial state at the start of a step, before any solve
  (the normal law's closing rule; the tangential laws clear slip on open contacts);
* ``frame_blocks(ctx, inputs)`` (capability flag ``contact_frame``) or ``blocks(ctx, inputs)``;
* ``energy(ctx, d, inputs)`` of the local increments d (m, 8);
* ``judge(ctx, d, inputs)``: re-judge the trial state on a trial solution, return changed;
* ``commit(ctx, d, inputs)``: accept the step (kept history, reported forces);
* ``stored_energy(ctx)`` (of the committed state) and ``report(ctx)`` (committed outputs by
  name: ``closed``, ``normal_force``, ``slipping``, ``shear_force``).

The normal law also gives ``response(ctx)``: fn = fn0 + kn (E . D) on its closed contacts.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .. import kernels
from ..assembly import frame_to_local
from ..contact.events import ContactEvents
from .base import Param, Phase, StateField, Support, Term
from .registry import register


#: a contact closes when dn > CLOSE_TOLERANCE * L: penetrations at round-off level
#: (discs that exactly touch) do not flip the state back and forth
CLOSE_TOLERANCE = 1e-10

#: the slots of a contact, in the order the contact stage calls them, with what each holds;
#: the scene key of each slot is ``contact.<slot>``. Only ``normal`` is required.
SLOT_LAWS = {
    "normal": "a normal contact law",
    "damping": "a damping law (a dashpot beside the normal law)",
    "shear": "a shear (tangential) contact law",
    "rolling": "a rolling-resistance law",
    "cohesion": "a cohesion or bond law",
}
SLOTS = tuple(SLOT_LAWS)


@dataclass(frozen=True)
class NormalResponse:
    """The normal law's linearised force of the trial state, handed to the later laws.

    On closed contacts fn = force0 + tangent (E . D); zero on open ones.
    """
    closed: np.ndarray     # (m,) bool: the normal spring acts
    force0: np.ndarray     # (m,) fn at D = 0 (compression positive)
    tangent: np.ndarray    # (m,) d fn / d (E . D)

    @property
    def compressive0(self) -> np.ndarray:
        """max(fn0, 0): the start-of-step normal force of Shi-type friction loads (a contact
        that closes during the step, dn0 < 0, carries no friction load in that step)."""
        return np.maximum(self.force0, 0.0)

    def trial_force(self, dn_increment: np.ndarray) -> np.ndarray:
        """Linearised normal force fn0 + kn E.D of a trial solution (zero on open contacts)."""
        return np.where(self.closed, self.force0 + self.tangent * dn_increment, 0.0)


@dataclass(frozen=True)
class LawInputs:
    """What the contact stage hands a law from the laws called before it (each law's
    ``pass_on`` makes the inputs of the next)."""
    normal: NormalResponse | None = None


def elastic_plastic_judge(closed, locked, old_plastic, old_sign, exceeds, total, increment, history=False):
    """The state change of an elastic-plastic (stick/slip) spring after a trial solve, for
    all contacts at once: elastic -> plastic where the spring's trial force ``exceeds`` its
    cap (not on a contact ``locked`` by chattering), with the sign of the spring's ``total``
    displacement. Plastic -> elastic: for a spring on the step's increment alone (Shi's
    friction, the paper's shear law) where the ``increment`` reverses the sliding; for a
    spring with ``history`` (``total`` = kept + increment: Cundall & Strack's, a rolling
    spring) where the trial spring is back within its cap, a plastic one taking the sign
    of ``total`` (the return mapping: a slide whose cap shrinks faster than its spring
    unloads slides on). Returns new arrays (plastic, sign, changed); the inputs are not
    changed. Shared by the tangential and rolling laws; one pass of the active kernels
    (``elastic_plastic``)."""
    return kernels.active().elastic_plastic(closed, locked, old_plastic, old_sign, exceeds, total, increment,
                                            history)


def has_conserving_form(law_or_class) -> bool:
    """Whether the law's own class declares the ``conserving`` capability: a subclass that
    changes the physics (a Hertz spring on ``normal_contact``, a varying ks on a history law)
    must declare it again, so it does not inherit a form that is not its own."""
    cls = law_or_class if isinstance(law_or_class, type) else type(law_or_class)
    return bool(vars(cls).get("conserving", False))


def adds_frame_blocks(law) -> bool:
    """Whether the law's contact-frame blocks come from its ``add_frame_blocks`` (the first
    class of its MRO that defines one of the two defines that), not from a
    ``frame_blocks`` of its own (e.g. a plugin that subclasses a built-in law)."""
    for cls in type(law).__mro__:
        if cls is ContactLaw:
            return False
        if "add_frame_blocks" in vars(cls):
            return True
        if "frame_blocks" in vars(cls):
            return False
    return False


class ContactLaw(Term):
    """Base of contact laws: entities are the candidate pairs of ``ctx.contacts``.

    A law whose energy depends on D only through the contact frame's displacements
    dn - dn0 = E . D and ds = G . D (U = [E; G], shared geometry) sets the capability flag
    ``contact_frame`` and implements ``frame_blocks``: C (m, 2, 2) and f (m, 2) with
    K = U^T C U and F = U^T f. The solvers then apply it as U^T (C (U D)) without forming
    the 8x8 blocks; ``blocks`` (the registry's common interface) is derived from it. A
    law that only implements ``blocks`` is assembled from its 8x8 blocks.

    ``slot`` names the scene key the law is chosen in (``contact.<slot>.law``) and its place
    in the order of ``SLOTS``; the law is composed from that part of the scene.
    """

    support = Support.PAIR
    phase = Phase.ITERATION
    objective = True
    stored_energy_key = "contact"
    contact_frame: ClassVar[bool] = False
    #: capability flag: the energy is not quadratic in the step's increments. Its blocks are
    #: then the linearisation at ``ctx.contacts.linearised_at`` (local increments d_k):
    #: K = the Hessian of Pi at d_k, F = K d_k - grad Pi(d_k), so that K D - F is the
    #: gradient's linearisation; the step runs Newton on the total energy (docs/formulation.md §6.5)
    nonlinear: ClassVar[bool] = False
    #: capability flag: the law acts on a contact whose normal spring is open (a bond), so
    #: its start force stays in a0 when the contact opens in a step (the integrators that
    #: take an opening contact's start force out of a0, ``opening_free``; §5.6)
    acts_open: ClassVar[bool] = False
    #: the law's force at the start of a step follows from its committed state (a spring's
    #: overlap or kept stretch), so the start acceleration that ``conserving`` forms holds
    #: it (§5.8). A law whose force is made within each step (a stick/slip law without
    #: history) keeps its committed state in that integrator's first trial, which is
    #: predicted on an a0 without its force (§6.2)
    keeps_force: ClassVar[bool] = True
    slot: ClassVar[str] = ""
    #: capability flag: the law's hooks read the local increments d (m, 8) themselves (e.g.
    #: the rotations d[:, 2], d[:, 6]). Laws that use d only through its contact-frame
    #: components (``ctx.contacts.normal_increment(d)``, ``shear_increment(d)``) set it
    #: False; when every law of a scene does, the step forms only those components
    reads_local_increments: ClassVar[bool] = True
    #: the parameters the slot's own scene keys give (``contact.<slot>.stiffness``, ...);
    #: the others come from ``contact.<slot>.parameters``
    slot_keys: ClassVar[tuple[str, ...]] = ()
    #: the unit of each output of ``report`` beyond the standard ones (closed,
    #: normal_force, slipping, shear_force): contacts.csv's header says ``name [unit]``
    #: ("-" for a flag); the registry's harness checks that every such output has one
    report_units: ClassVar[dict[str, str]] = {}

    reads = "contact"

    # --- composition ---------------------------------------------------------------
    @classmethod
    def from_scene(cls, scene, state):
        """The law of its slot, when the scene names it there (``contact.<slot>.law``)."""
        spec = getattr(scene.contact, cls.slot, None) if scene.contact is not None else None
        if spec is None or spec.law != cls.name:
            return None
        return cls(**cls.scene_parameters(spec, scene.contact))

    @classmethod
    def scene_parameters(cls, spec, contact) -> dict:
        """The constructor parameters from the slot's resolved spec: its own keys
        (``slot_keys``) and its ``parameters``."""
        return {**{key: getattr(spec, key) for key in cls.slot_keys}, **spec.parameters}

    @classmethod
    def describe(cls) -> dict:
        """``Term.describe`` and the contact law's own: its slot and capability flags."""
        return {**super().describe(), "slot": cls.slot, "contact_frame": cls.contact_frame,
                "nonlinear": cls.nonlinear, "conserving": has_conserving_form(cls), "acts_open": cls.acts_open,
                "reads_local_increments": cls.reads_local_increments, "report_units": dict(cls.report_units)}

    def __init__(self, **params):
        super().__init__(**params)
        #: per-material-pair values {parameter: (n_materials, n_materials) table}, from the
        #: scene's ``contact.pairs`` (``ddaframe.composition``); empty: one value for all
        self.pair_tables: dict[str, np.ndarray] = {}

    def pair_parameters(self, slots: dict, contact) -> dict:
        """The values this law takes for one material pair from its ``contact.pairs`` entry
        (``slots``: slot -> {parameter: value}); by default its own slot's."""
        return dict(slots.get(self.slot, {}))

    def param(self, ctx, name: str):
        """The parameter ``name`` of every contact: the law's value, or (m,) values of the
        contacts' material pairs where the scene overrides it for some pairs."""
        table = self.pair_tables.get(name)
        if table is None:
            return self.params[name]
        g, material = ctx.contacts.geometry, self.bodies(ctx).material
        return table[material[g.i], material[g.j]]

    @staticmethod
    def bodies(ctx):
        """Both sides' properties of the contacts (``ddaframe.contact.bodies.Bodies``:
        discs, then wall segments); the discs' when the contacts come without them."""
        b = ctx.contacts.bodies
        if b is None:
            from ..contact.bodies import Bodies
            b = Bodies.of(ctx.discs)
        return b

    # --- the stage's hooks -----------------------------------------------------------
    def entities(self, ctx) -> np.ndarray:
        return ctx.contacts.pairs

    def start_step(self, ctx, inputs: LawInputs) -> None:
        """Set the trial state at the start of a step (before any solve)."""

    def frame_blocks(self, ctx, inputs: LawInputs) -> tuple[np.ndarray | None, np.ndarray]:
        """(C (m, 2, 2) or None, f (m, 2)) in the (normal, shear) frame of each contact.
        A law implements this or ``add_frame_blocks``; from the latter it is derived (also
        for a subclass's ``super().frame_blocks``)."""
        if type(self).add_frame_blocks is ContactLaw.add_frame_blocks:
            raise NotImplementedError
        m = ctx.contacts.count
        c, f = np.zeros((m, 2, 2)), np.zeros((m, 2))
        has = self.add_frame_blocks(ctx, inputs, c, f)
        return (c if has else None), f

    def add_frame_blocks(self, ctx, inputs: LawInputs, c: np.ndarray, f: np.ndarray) -> bool:
        """Add this law's contact-frame C and f (``frame_blocks``) into c (m, 2, 2) and f
        (m, 2), the sums over the laws that the contact stage forms; return whether the
        law has a C. The built-in laws add in place (no arrays of their own); by default
        ``frame_blocks`` is added."""
        own_c, own_f = self.frame_blocks(ctx, inputs)
        if own_c is not None:
            c += own_c
        f += own_f
        return own_c is not None

    def blocks(self, ctx, inputs: LawInputs = LawInputs()):
        if not self.contact_frame:
            raise NotImplementedError
        c, f = self.frame_blocks(ctx, inputs)
        u = ctx.contacts.geometry.U
        k = None if c is None else frame_to_local(u, c)
        return k, np.einsum("mai,ma->mi", u, f)

    def loads(self, ctx, inputs: LawInputs = LawInputs()) -> np.ndarray:
        """(m, 8) the F of ``blocks`` alone (the laws' forces at D = 0), without forming K."""
        if not self.contact_frame:
            return self.blocks(ctx, inputs)[1]
        _, f = self.frame_blocks(ctx, inputs)
        return np.einsum("mai,ma->mi", ctx.contacts.geometry.U, f)

    def start_loads(self, ctx, inputs: LawInputs = LawInputs()) -> np.ndarray:
        """(m, 8) the law's force on the discs in the start state of the step, from which
        the start acceleration a0 is formed (``Model._forces``; the ``conserving``
        integrator asks ``start_frame_force`` instead). By default ``loads``, the F at
        D = 0; a law whose F holds terms of its integrator (a dashpot on the end velocity
        of the Newmark relations holds V0 and a0 in it) gives its start force here."""
        return self.loads(ctx, inputs)

    def energy(self, ctx, d: np.ndarray, inputs: LawInputs = LawInputs()) -> np.ndarray:
        raise NotImplementedError

    def judge(self, ctx, d: np.ndarray, inputs: LawInputs) -> np.ndarray:
        """Update the trial state from the trial solution; return (m,) bool changed."""
        return np.zeros(ctx.contacts.count, dtype=bool)

    def commit(self, ctx, d: np.ndarray, inputs: LawInputs) -> None:
        """Accept the step: update kept history from the converged increments."""

    def pass_on(self, ctx, inputs: LawInputs) -> LawInputs:
        """What the laws after this one are given, from what this one was given and its
        trial state (the normal law gives its ``NormalResponse``; a damping law adds its
        dashpot to it). By default: the same inputs."""
        return inputs

    def stored_energy(self, ctx) -> np.ndarray:
        """Energy held in the committed state; laws that keep nothing between steps hold none."""
        return np.zeros(ctx.contacts.count)

    def report(self, ctx) -> dict[str, np.ndarray]:
        """Committed per-contact outputs by name (``contacts.csv``, the series): the normal
        law's ``closed`` and ``normal_force``, the tangential law's ``slipping`` and
        ``shear_force``; any other name becomes an extra column of ``contacts.csv``."""
        return {}

    def events(self, ctx, start: dict, motion, dt: float, inputs: LawInputs):
        """The step's switches that change this law's force at once, for the error control
        to locate (``ddaframe.contact.events.ContactEvents``), or None: none. ``start``: the
        committed state fields at the start of the step; ``motion``: the contacts' relative
        ``FrameMotion`` of the step; the trial state is the step's end state."""
        return None

    #: capability flag: the law has the energy-consistent form of the ``conserving``
    #: integrator (``ctx.contacts.conserving``; docs/formulation.md §5.8): its blocks give
    #: the end share 2 f_avg - f_start of a force f_avg averaged over the step whose work is
    #: the law's energy change or a loss, and ``start_frame_force`` gives f_start. Not
    #: inherited: each class declares it (``has_conserving_form``)
    conserving: ClassVar[bool] = False

    def start_frame_force(self, ctx, inputs: LawInputs) -> np.ndarray:
        """(m, 2) under the ``conserving`` integrator: the contact-frame force on the discs of
        the committed start state (the load convention of ``frame_blocks``' f), from which
        the step's a0 is formed."""
        raise NotImplementedError

    def keep_listed(self, committed: dict) -> np.ndarray | None:
        """(m,) bool: contacts (of the committed state) the pair list must keep when it is
        rebuilt, however far apart their discs have moved (e.g. bonds); None: none."""
        return None


def discrete_gradient_share(kp, dn0, dn1):
    """(2 f_avg, d(2 f_avg)/d dn1) of the spring V(dn) = kp/2 max(dn, 0)^2 over a step from
    the penetration dn0 to dn1: f_avg = (V(dn1) - V(dn0)) / (dn1 - dn0), the discrete
    gradient, whose work f_avg (dn1 - dn0) is the energy change exactly, also where the
    contact opens or closes in the step (docs/formulation.md §5.8). Case by case so that no
    difference cancels: both closed kp (dn0 + dn1); opening (dn0 > 0 >= dn1) kp dn0 r with
    r = dn0 / (dn0 - dn1); closing (dn0 <= 0 < dn1) kp dn1 r with r = dn1 / (dn1 - dn0)."""
    kp = np.broadcast_to(kp, np.shape(dn0))
    share, tangent = np.zeros_like(dn0), np.zeros_like(dn0)
    both = (dn0 > 0.0) & (dn1 > 0.0)
    share[both], tangent[both] = kp[both] * (dn0[both] + dn1[both]), kp[both]
    opening = (dn0 > 0.0) & (dn1 <= 0.0)
    a, b, k = dn0[opening], dn1[opening], kp[opening]
    r = a / (a - b)
    share[opening], tangent[opening] = k * a * r, k * r * r
    closing = (dn0 <= 0.0) & (dn1 > 0.0)
    a, b, k = dn0[closing], dn1[closing], kp[closing]
    r = b / (b - a)
    share[closing], tangent[closing] = k * b * r, k * r * (2.0 - r)
    return share, tangent


def slide_share(ks, s0, ds, sigma, cap):
    """(2 f_avg - f_start, -d/d ds of it) of a tangential spring with history that slides
    in direction sigma (+-1) over a step of shear displacement ds: from s0 the spring is
    loaded to the Coulomb cap (force ``cap`` >= 0), then the contact slides, so that f_avg ds
    is the work of that path exactly: with the force gap a = max(cap - sigma ks s0, 0) and
    W = sigma ks ds, f_avg = -sigma (cap - a^2 / (2 W)) for W >= a (f_start = -ks s0,
    docs/formulation.md §5.8). For W < a the spring has not reached the cap: the stick
    spring's share -ks (s0 + ds), slope ks, which it meets with value and slope at W = a. With
    a = 0 (sliding from the cap, or the cap fell below the spring) it is the constant slide
    -2 sigma cap + ks s0 for every ds. The derivative is ks (a / W)^2, between 0 and ks."""
    gap = np.maximum(cap - sigma * ks * s0, 0.0)
    w = sigma * ks * ds
    width = np.maximum(w, gap)
    r = np.divide(gap, width, out=np.zeros_like(width), where=width > 0.0)      # in [0, 1]
    spring = (w < gap) & (gap > 0.0)          # still on the spring's path to the cap
    share = np.where(spring, -ks * (s0 + ds), -2.0 * sigma * cap + ks * s0 + sigma * gap * r)
    return share, ks * r * r


class NormalLaw(ContactLaw):
    """Base of normal laws: the closing rule and the linearised normal force."""

    role = "normal"
    slot = "normal"
    slot_keys = ("stiffness",)

    def response(self, ctx) -> NormalResponse:
        """fn = fn0 + kn (E . D) of the trial state, for the laws after this one."""
        raise NotImplementedError

    def close(self, ctx, mask: np.ndarray) -> None:
        """Hold exactly the contacts of ``mask`` closed in the trial state."""
        raise NotImplementedError

    def pass_on(self, ctx, inputs):
        return LawInputs(normal=self.response(ctx))


class DampingLaw(ContactLaw):
    """Base of damping laws (slot ``damping``): given the normal law's response, they add
    a dashpot and pass the normal response on with their tangent added."""

    role = "damping"
    slot = "damping"


class RollingLaw(ContactLaw):
    """Base of rolling-resistance laws (slot ``rolling``), given the normal response."""

    role = "rolling"
    slot = "rolling"


class CohesionLaw(ContactLaw):
    """Base of cohesion and bond laws (slot ``cohesion``), called last."""

    role = "cohesion"
    slot = "cohesion"


@register
class NormalContact(NormalLaw):
    r"""Linear penalty spring kp on the penetration (eqs. 24-26, corrected).

    dn = dn0 + E_i D_i + E_j D_j (see contact/geometry.py), penetration positive.
    Closed contacts:  Pi_k = kp / 2 dn^2,  K_ab = kp E_a^T E_b,  F_a = -kp dn0 E_a^T
    (contact frame: C = [[kp, 0], [0, 0]], f = [-kp dn0, 0]); open contacts contribute nothing. Normal force kp dn (compression positive).
    Policy ``paper``: closed when dn0 >= 0 at the start of the step, not revised.
    Policy ``open_close``: closed at the start when dn0 > 1e-10 L; after each solve, closed
    iff dn > 1e-10 L (Shi's open-close check); a contact that has changed state
    ``Contacts.LOCK_AFTER`` times in the step stays closed.
    Under the ``conserving`` integrator (docs/formulation.md §5.8) every candidate, whatever
    its state, gives the end share 2 f_avg - kp max(dn0, 0) of the discrete gradient
    f_avg = (V(dn) - V(dn0)) / (dn - dn0), V = kp/2 max(., 0)^2 (``discrete_gradient_share``),
    linearised at the Newton iterate; its start force is kp max(dn0, 0).
    """

    name = "normal_contact"
    paper_equation = "24-26"
    reads_local_increments = False
    parameters = {"stiffness": Param("contact spring constant kp", low=0.0, open_low=True,
                                     sample=(1.0, 1e4), unit="kN/m")}
    state_fields = {
        "closed": StateField("bool", False, values=(False, True), description="normal spring active"),
        "normal_force": StateField("float64", 0.0, description="kp * dn at the end of the step"),
        "judged_open": StateField("bool", False, values=(False, True),
                                   description="judged open on the step's last solve: the next first trial "
                                               "does not close it for touching"),
    }
    contact_frame = True
    conserving = True

    def start_step(self, ctx, inputs):
        c, g = ctx.contacts, ctx.contacts.geometry
        c.state["closed"] = (g.dn0 >= 0.0 if ctx.policy == "paper"
                             else kernels.active().penetrating(g.dn0, g.distance, CLOSE_TOLERANCE))

    def close(self, ctx, mask):
        ctx.contacts.state["closed"] = mask

    def response(self, ctx):
        c = ctx.contacts
        # closed less the touching ones (closed for this law only, ``judge``); fn0 = kp dn0
        # and kn = kp on them
        return NormalResponse(*kernels.active().normal_response(self.param(ctx, "stiffness"), c.state["closed"],
                                                                c.touching, c.geometry.dn0))

    def add_frame_blocks(self, ctx, inputs, c, f):
        cs = ctx.contacts
        g = cs.geometry
        if cs.conserving:
            # every candidate: the end share 2 f_avg - kp max(dn0, 0) of the discrete gradient,
            # whatever its state, linearised at d_k (Newton; docs/formulation.md §5.8)
            kp = self.param(ctx, "stiffness")
            x = cs.normal_increment(cs.linearisation())
            share, tangent = discrete_gradient_share(kp, g.dn0, g.dn0 + x)
            c[:, 0, 0] += tangent
            f[:, 0] += tangent * x - share + kp * np.maximum(g.dn0, 0.0)
            return True
        kernels.active().add_normal_frame(self.param(ctx, "stiffness"), cs.state["closed"], g.dn0, c, f)
        return True

    def start_frame_force(self, ctx, inputs):
        dn0 = ctx.contacts.geometry.dn0
        out = np.zeros((dn0.shape[0], 2))
        out[:, 0] = -self.param(ctx, "stiffness") * np.maximum(dn0, 0.0)
        return out

    def energy(self, ctx, d, inputs=LawInputs()):
        c = ctx.contacts
        dn = c.geometry.dn0 + c.normal_increment(d)
        return np.where(c.state["closed"], 0.5 * self.param(ctx, "stiffness") * dn * dn, 0.0)

    def judge(self, ctx, d, inputs):
        c = ctx.contacts
        closed = c.state["closed"]
        if ctx.policy == "paper":
            return np.zeros(c.count, dtype=bool)
        # closed iff dn > band (1e-10 L), a chattering contact (``locked``) staying closed.
        # The first trial (``predicting``) also closes the contacts that touch to within the
        # band at the start of the step and in the prediction (they carry no force, closed
        # or open), unless a solve found them open in an earlier step: normal-only, so that
        # a load on touching discs (a lattice under gravity) passes down in the first solve
        # instead of one contact further per round; the laws after this one see them open
        # (no stick spring between touching neighbours that carry nothing) until the next
        # judgement. A judgement on a solve is remembered (``judged_open``) for the next
        # step's first trial.
        new, opened, touching, changed = kernels.active().normal_judge(
            c.geometry.dn0, c.frame_increments(d), c.geometry.distance, CLOSE_TOLERANCE, c.locked, closed,
            c.state.committed["judged_open"], c.predicting)
        c.touching = touching
        if opened is not None:
            c.state["judged_open"] = opened
        c.state["closed"] = new
        return changed

    def commit(self, ctx, d, inputs):
        c = ctx.contacts
        if c.conserving:        # the force of the energy kp/2 max(dn, 0)^2, whatever the state
            dn = c.geometry.dn0 + c.normal_increment(d)
            c.state["normal_force"] = self.param(ctx, "stiffness") * np.maximum(dn, 0.0)
            return
        c.state["normal_force"] = kernels.active().normal_force(self.param(ctx, "stiffness"), c.state["closed"],
                                                                 c.geometry.dn0, c.frame_increments(d))

    def stored_energy(self, ctx):
        return kernels.active().spring_energy(ctx.contacts.state.committed["normal_force"],
                                              self.param(ctx, "stiffness"))

    def report(self, ctx):
        st = ctx.contacts.state.committed
        return {"closed": st["closed"], "normal_force": st["normal_force"]}


class ShearLaw(ContactLaw):
    """Common stick/slip logic. Stick: a spring ks on the step's shear displacement ds,
    Pi = ks/2 ds^2, K_ab = ks G_a^T G_b, F = 0 (eq. 32-33). Slip: law-specific.

    Depends on the normal law's ``NormalResponse`` (``inputs.normal``): its closed contacts
    and linearised force. Stick -> slip when ks |ds| > c mu fn (c = the law's
    ``coefficient_factor``); slip -> stick when the sliding reverses (sign(ds) !=
    slip_sign); for a law with ``history`` (its spring on s0 + ds) the return mapping
    instead (``elastic_plastic_judge``). A contact that has changed state
    ``Contacts.LOCK_AFTER`` times in a step may no longer start slipping.
    """

    role = "shear"
    slot = "shear"
    slot_keys = ("friction", "stiffness")
    reads_local_increments = False
    coefficient_factor = 1.0
    #: the stick spring keeps its displacement from step to step (``spring_displacement``
    #: is s0 + ds): slip is judged by the return mapping, not by the reversal of ds
    history = False

    @property
    def keeps_force(self) -> bool:
        """A stick spring with history keeps its force from step to step; one on the step's
        increment alone makes it within the step (``ContactLaw.keeps_force``)."""
        return self.history
    parameters = {
        "friction": Param("friction coefficient mu", low=0.0, sample=(0.0, 1.0), unit="-"),
        "stiffness": Param("shear (stick) spring constant ks", low=0.0, open_low=True,
                           sample=(1.0, 1e4), unit="kN/m"),
    }
    state_fields = {
        "slipping": StateField("bool", False, values=(False, True), description="in slip (else stick)"),
        "slip_sign": StateField("float64", 1.0, values=(-1.0, 1.0), description="sign of ds while slipping"),
        "shear_force": StateField("float64", 0.0, description="tangential force at the end of the step"),
    }

    @classmethod
    def from_scene(cls, scene, state):
        """A friction of 0 needs no shear law at all."""
        spec = scene.contact.shear if scene.contact is not None else None
        if spec is None or spec.law != cls.name or not spec.friction:
            return None
        return cls(**cls.scene_parameters(spec, scene.contact))

    @classmethod
    def scene_parameters(cls, spec, contact) -> dict:
        ks = spec.stiffness if spec.stiffness is not None else contact.normal.stiffness
        return {"friction": spec.friction, "stiffness": ks, **spec.parameters}

    def pair_parameters(self, slots, contact):
        """ks follows the normal stiffness of the pair where it follows the normal stiffness."""
        out = super().pair_parameters(slots, contact)
        normal = slots.get("normal", {})
        if ("stiffness" in self.slot_keys and contact.shear.stiffness is None and "stiffness" not in out
                and "stiffness" in normal):
            out["stiffness"] = normal["stiffness"]
        return out

    def stiffness(self, ctx):
        """ks: the stick spring's stiffness, a number or one per contact (m,); by default the
        parameter ``stiffness``."""
        return self.param(ctx, "stiffness")

    def _stick_mask(self, c, normal: NormalResponse):
        return normal.closed & ~c.state["slipping"]

    def _slip_mask(self, c, normal: NormalResponse):
        return normal.closed & c.state["slipping"]

    def limit(self, ctx, d, normal: NormalResponse) -> np.ndarray:
        """Friction limit c mu fn of the trial solution: fn the linearised fn0 + kn E.D, or
        under the ``conserving`` integrator the start force fn0 (docs/formulation.md §5.8)."""
        c = ctx.contacts
        fn = normal.force0 if c.conserving else normal.trial_force(c.normal_increment(d))
        return self.coefficient_factor * self.param(ctx, "friction") * np.maximum(fn, 0.0)

    def stick_frame(self, ctx, normal: NormalResponse) -> np.ndarray:
        """(m, 2, 2) contact-frame stiffness of the stick spring: C_ss = ks on sticking contacts."""
        out = np.zeros((ctx.contacts.count, 2, 2))
        self.add_stick_frame(ctx, normal, out)
        return out

    def add_stick_frame(self, ctx, normal: NormalResponse, c: np.ndarray, factor: float = 1.0) -> None:
        """c (m, 2, 2) += the contact-frame stiffness of the stick spring: C_ss = ks on
        sticking contacts (times ``factor``)."""
        c[:, 1, 1] += (factor * self.stiffness(ctx)) * self._stick_mask(ctx.contacts, normal)

    def add_memoryless_conserving(self, ctx, normal: NormalResponse, c: np.ndarray, f: np.ndarray,
                                  slip_factor: np.ndarray) -> None:
        """The ``conserving`` form of a law that keeps no force from step to step (its start
        force is 0; docs/formulation.md §5.8): the end share is twice the force it acts with
        over the step, the stick spring's -ks ds and the slide's constant -s c mu fn0 (the
        start normal force; no coupling to the normal increment): C_ss = 2 ks, f_s = -2 s c mu fn0."""
        self.add_stick_frame(ctx, normal, c, 2.0)
        f[:, 1] += -2.0 * slip_factor * normal.compressive0

    def start_frame_force(self, ctx, inputs):
        """A law without tangential history holds no force at the start of a step."""
        return np.zeros((ctx.contacts.count, 2))

    def spring_displacement(self, c, d) -> np.ndarray:
        """Displacement the stick spring acts on: the step's ds (laws with history add s0)."""
        return c.shear_increment(d)

    def start_step(self, ctx, inputs):
        ctx.contacts.state["slipping"] &= inputs.normal.closed

    def judge(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        ds = c.shear_increment(d)
        s = self.spring_displacement(c, d)
        if type(self).limit is ShearLaw.limit:     # the Coulomb cap: one pass of the kernels
            # (as ``limit``: under conserving at the start normal force, no tangent)
            tangent = np.zeros_like(normal.tangent) if c.conserving else normal.tangent
            slip, sign, changed = kernels.active().friction_judge(
                normal.closed, normal.force0, tangent, c.normal_increment(d),
                self.coefficient_factor * self.param(ctx, "friction"), self.stiffness(ctx), s, ds,
                c.locked, c.state["slipping"], c.state["slip_sign"], self.history)
        else:
            exceeds = self.stiffness(ctx) * np.abs(s) > self.limit(ctx, d, normal)
            slip, sign, changed = elastic_plastic_judge(normal.closed, c.locked, c.state["slipping"],
                                                        c.state["slip_sign"], exceeds, s, ds, self.history)
        c.state["slipping"] = slip
        c.state["slip_sign"] = sign
        return changed

    def commit(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        if type(self).limit is ShearLaw.limit and not c.conserving:     # one pass of the kernels
            c.state["shear_force"] = kernels.active().friction_force(
                self.stiffness(ctx), self.coefficient_factor * self.param(ctx, "friction"), normal.closed,
                c.state["slipping"], c.state["slip_sign"], normal.force0, normal.tangent, c.frame_increments(d))
            return
        ds = c.shear_increment(d)
        stick = -self.stiffness(ctx) * ds
        slip = -c.state["slip_sign"] * self.limit(ctx, d, normal)
        c.state["shear_force"] = np.where(self._stick_mask(c, normal), stick,
                                          np.where(self._slip_mask(c, normal), slip, 0.0))

    def events(self, ctx, start, motion, dt, inputs):
        r"""Slip stops. A contact sliding at the start of the step (sign s, slip velocity
        w0 = s G.V0 > 0) stops when its slip velocity reaches 0: at t_c = w0 / -alpha0 with
        alpha0 = s G.A0 < 0 if the friction decelerates it as at the start. The scheme puts
        the stop at a step's end:

        * stopped in the step (stuck at its end): stuck from the step's start, so the
          contact misses the slide w0 t_c / 2 before t_c (the stick impulse still stops the
          slip, so the end velocities are right): displacement error w0 t_c / 2, at t_c;
        * slid through the stop (still sliding at the end with w1 = s G.V1 < 0): it slides
          back from t_c = dt w0 / (w0 - w1) (the secant of the slip velocity) to the end,
          |w1| (dt - t_c) / 2, and the next step, which sticks from its start, takes the
          slide back out over about as long again: displacement error |w1| (dt - t_c), no
          lasting velocity error.
        """
        c, normal = ctx.contacts, inputs.normal
        sliding, sign = start.get("slipping"), start.get("slip_sign")
        if sliding is None or not sliding.any():
            return None
        w0, alpha0, w1 = (sign * x[:, 1] for x in (motion.rate0, motion.accel0, motion.rate1))
        was = sliding & normal.closed & (w0 > 0.0)
        stopped = was & ~c.state["slipping"]
        through = was & c.state["slipping"] & (w1 < 0.0)
        where = np.flatnonzero(stopped | through)
        if not where.size:
            return None
        w0, alpha0, w1, stop = w0[where], alpha0[where], w1[where], stopped[where]
        with np.errstate(divide="ignore", invalid="ignore"):
            t_start = np.where(alpha0 < 0.0, w0 / -alpha0, dt)
            t_secant = dt * w0 / (w0 - w1)
        time = np.clip(np.where(stop, t_start, t_secant), 0.0, dt)
        back = np.maximum(-w1, 0.0)
        displacement = np.where(stop, 0.5 * w0 * time, back * (dt - time))
        return ContactEvents(where, time, displacement, np.zeros_like(time))

    def stick_energy(self, ctx, d, normal: NormalResponse):
        c = ctx.contacts
        ds = c.shear_increment(d)
        return np.where(self._stick_mask(c, normal), 0.5 * self.stiffness(ctx) * ds * ds, 0.0)

    def report(self, ctx):
        st = ctx.contacts.state.committed
        return {"slipping": st["slipping"], "shear_force": st["shear_force"]}


@register
class ShearContact(ShearLaw):
    r"""The paper's stick/slip shear law (eqs. 27-33, corrected).

    Slip: average friction f_s = -sgn(ds) (mu/2) fn over the step, fn = fn0 + kn E.D the
    normal law's linearised force (kp dn for the linear spring), with the energy
        Pi_s = s (mu/2) (fn0 + kn E.D)(G.D),  s = sgn(ds)   (= f0 dn ds, f0 = s mu kp/2)
    K_ab = s (mu/2) kn (G_a^T E_b + E_a^T G_b),  F_a = -s (mu/2) fn0 G_a^T
    (contact frame: C_ns = C_sn = s (mu/2) kn, f_s = -s (mu/2) fn0; stick C_ss = ks).
    This is Coulomb friction with coefficient mu/2 and its K is indefinite (the inertia
    term keeps the system positive definite). The print uses kp ds for dn in eq. 28.
    Stick (ks |ds| <= (mu/2) fn): Pi = ks/2 ds^2 on the step's ds only (eqs. 31-33).
    """

    name = "shear_contact"
    coefficient_factor = 0.5
    positive_semidefinite = False
    paper_equation = "27-33"
    contact_frame = True

    def _slip_factor(self, ctx, normal):
        c = ctx.contacts
        return self._slip_mask(c, normal) * c.state["slip_sign"] * 0.5 * self.param(ctx, "friction")

    conserving = True

    def add_frame_blocks(self, ctx, inputs, c, f):
        normal = inputs.normal
        if ctx.contacts.conserving:
            self.add_memoryless_conserving(ctx, normal, c, f, self._slip_factor(ctx, normal))
            return True
        # C_ss += ks (stick); slipping, a = s (mu/2): C_ns = C_sn += a kn, f_s += -a fn0
        kernels.active().add_slip_stick_frame(self.stiffness(ctx), self.param(ctx, "friction"), 0.5, normal.closed,
                                              ctx.contacts.state["slipping"], ctx.contacts.state["slip_sign"],
                                              normal.force0, normal.tangent, c, f)
        return True

    def energy(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        fn = normal.force0 + normal.tangent * c.normal_increment(d)
        return self.stick_energy(ctx, d, normal) + self._slip_factor(ctx, normal) * fn * c.shear_increment(d)


@register
class CoulombFriction(ShearLaw):
    r"""Shi-type Coulomb friction (Shi's original DDA), coefficient mu.

    Slip: a friction load of magnitude mu fn0 (fn0 = max(kp dn0, 0), the normal force at
    the start of the step; zero for a contact that closes during the step) opposite to
    the sliding:
        Pi = s mu fn0 (G.D),  s = sgn(ds):  F_a = -s mu fn0 G_a^T,  K = 0.
    Stick (ks |ds| <= mu fn): Pi = ks/2 ds^2,  K_ab = ks G_a^T G_b,  F = 0, as in the paper.
    """

    name = "coulomb_friction"
    paper_equation = "31-33 (stick); Shi 1988 (slip)"
    contact_frame = True

    def _slip_factor(self, ctx, normal):
        c = ctx.contacts
        return self._slip_mask(c, normal) * c.state["slip_sign"] * self.param(ctx, "friction")

    conserving = True

    def add_frame_blocks(self, ctx, inputs, c, f):
        normal = inputs.normal
        if ctx.contacts.conserving:
            self.add_memoryless_conserving(ctx, normal, c, f, self._slip_factor(ctx, normal))
            return True
        f[:, 1] += -self._slip_factor(ctx, normal) * normal.compressive0
        self.add_stick_frame(ctx, normal, c)
        return True

    def energy(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        return (self.stick_energy(ctx, d, normal)
                + self._slip_factor(ctx, normal) * normal.compressive0 * c.shear_increment(d))


class HistoryShearLaw(ShearLaw):
    r"""Base of tangential springs with history (Cundall & Strack 1979) and a Coulomb cap.

    The paper's stick spring acts on the shear displacement of the current step only, so a
    constant tangential load makes the contact creep like a dashpot of ks*dt. These laws
    keep s0, the tangential displacement accumulated since the contact closed (a state
    field carried from step to step), so that a stuck contact holds a static load. With
    ds = G.D the step's shear displacement and fn the normal law's linearised force:

    * stick:  Pi = ks/2 (s0 + ds)^2,   K_ab = ks G_a^T G_b,   F_a = -ks s0 G_a^T
      (contact frame: C_ss = ks, f_s = -ks s0);
    * slip (|ks (s0 + ds)| > mu fn):  Pi = s mu fn0 ds,  s = sgn(s0 + ds), fn0 = max(fn0, 0):
      F_a = -s mu fn0 G_a^T, K = 0 (Shi-type friction load), and on commit s0 = s mu fn / ks,
      the spring at the cap;
    * slip -> stick when the trial spring is back within the cap (the return mapping,
      ``history``; not when ds reverses); a stuck spring is committed within the cap;
    * when the contact opens, s0 = 0.

    Under the ``conserving`` integrator (docs/formulation.md §5.8): start force -ks s0; stick
    f_avg = -ks (s0 + ds/2) (end share -ks (s0 + ds), as above); slip: the spring's path to
    the cap of the start normal force, then the slide, f_avg = -s (mu fn0 - a^2 / (2 ks s ds))
    with a = max(mu fn0 - s ks s0, 0) (end share 2 f_avg + ks s0, nonlinear in ds: Newton),
    judged and committed at that cap (a slide still under it keeps its spring); open at the
    end: end share ks s0.

    ks is ``stiffness(ctx)`` (the parameter, or one per contact for laws that derive it).
    """

    state_fields = {
        **ShearLaw.state_fields,
        "tangential_displacement": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="s0, shear displacement accumulated since the contact closed"),
    }
    contact_frame = True

    history = True

    def _s0(self, c):
        return c.state["tangential_displacement"]

    conserving = True

    def add_frame_blocks(self, ctx, inputs, c, f):
        contacts, normal = ctx.contacts, inputs.normal
        stick, sliding = self._stick_mask(contacts, normal), self._slip_mask(contacts, normal)
        ks, s0, sign = self.stiffness(ctx), self._s0(contacts), contacts.state["slip_sign"]
        if contacts.conserving:
            # end share 2 f_avg - f_start, f_start = -ks s0: stick f_avg = -ks (s0 + ds/2) (the
            # usual end force -ks (s0 + ds)); slip: the spring's path to the cap, then the
            # slide (``slide_share``), linearised at the Newton iterate; open f_avg = 0
            at = contacts.linearisation()                  # the Newton iterate
            ds = contacts.shear_increment(at)
            share, tangent = slide_share(ks, s0, ds, sign, self.limit(ctx, at, normal))
            f[:, 1] += np.where(stick, -ks * s0, np.where(sliding, share + tangent * ds, ks * s0))
            c[:, 1, 1] += np.where(sliding, tangent, 0.0)
        else:
            slip = sliding * sign * self.param(ctx, "friction")
            f[:, 1] += -((stick * ks * s0) + slip * normal.compressive0)
        self.add_stick_frame(ctx, normal, c)
        return True

    def start_frame_force(self, ctx, inputs):
        out = np.zeros((ctx.contacts.count, 2))
        out[:, 1] = -self.stiffness(ctx) * ctx.contacts.state.committed["tangential_displacement"]
        return out

    def energy(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        ds = c.shear_increment(d)
        s = self._s0(c) + ds
        stick = np.where(self._stick_mask(c, normal), 0.5 * self.stiffness(ctx) * s * s, 0.0)
        slip = (self._slip_mask(c, normal) * c.state["slip_sign"] * self.param(ctx, "friction")
                * normal.compressive0 * ds)
        return stick + slip

    def spring_displacement(self, c, d):
        """The spring acts on s0 + ds (stick -> slip when ks |s0 + ds| > mu fn)."""
        return self._s0(c) + c.shear_increment(d)

    def commit(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        ks = self.stiffness(ctx)
        trial = self._s0(c) + c.shear_increment(d)
        limit = self.limit(ctx, d, normal)
        bound = np.divide(limit, ks, out=np.zeros_like(limit), where=ks > 0)
        cap = c.state["slip_sign"] * bound
        if c.conserving:      # a slide still under the cap keeps its spring (§5.8)
            cap = np.where(np.abs(trial) < np.abs(cap), trial, cap)
        # a stuck spring is kept within the cap too: one the open-close iteration left above
        # it (locked by chattering, or at the iteration cap) would carry the excess on
        stuck = np.clip(trial, -bound, bound)
        s = np.where(self._stick_mask(c, normal), stuck, np.where(self._slip_mask(c, normal), cap, 0.0))
        s = np.where(ks > 0, s, 0.0)        # no spring (ks = 0, e.g. no overlap yet): no history
        c.state["tangential_displacement"] = s
        c.state["shear_force"] = -ks * s

    def stored_energy(self, ctx):
        s = ctx.contacts.state.committed["tangential_displacement"]
        return 0.5 * self.stiffness(ctx) * s * s
