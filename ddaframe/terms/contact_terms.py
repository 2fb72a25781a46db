"""Contact laws: one normal law and swappable tangential laws on the shared geometry.

Every contact law is a pair term in the iteration phase: its blocks are re-added at each
open-close iteration, from the step's fixed geometry (``ContactGeometry``: dn0, E, G) and
the trial contact state. The normal law provides, in ``prepare``, the linearised normal
force fn = fn0 + kn (E . D) of each contact, which the tangential laws use.
"""
from __future__ import annotations

import numpy as np

from .base import Param, Phase, StateField, Support, Term
from .registry import register


#: a contact closes when dn > CLOSE_TOLERANCE * L: penetrations at round-off level
#: (discs that exactly touch) do not flip the state back and forth
CLOSE_TOLERANCE = 1e-10


class PairTerm(Term):
    """Base of contact laws: entities are the candidate pairs of ``ctx.contacts``.

    A law whose energy depends on D only through the contact frame's displacements
    dn - dn0 = E . D and ds = G . D (U = [E; G], shared geometry) sets the capability flag
    ``contact_frame`` and implements ``frame_blocks``: C (m, 2, 2) and f (m, 2) with
    K = U^T C U and F = U^T f. The solvers then apply it as U^T (C (U D)) without forming
    the 8x8 blocks; ``blocks`` (the registry's common interface) is derived from it. A
    law that only implements ``blocks`` is assembled from its 8x8 blocks.
    """

    support = Support.PAIR
    phase = Phase.ITERATION
    objective = True
    stored_energy_key = "contact"
    contact_frame: bool = False

    def frame_blocks(self, ctx) -> tuple[np.ndarray | None, np.ndarray]:
        """(C (m, 2, 2) or None, f (m, 2)) in the (normal, shear) frame of each contact."""
        raise NotImplementedError

    def blocks(self, ctx):
        if not self.contact_frame:
            raise NotImplementedError
        c, f = self.frame_blocks(ctx)
        u = ctx.contacts.geometry.U
        k = None if c is None else np.einsum("mai,mab,mbj->mij", u, c, u)
        return k, np.einsum("mai,ma->mi", u, f)

    def stored_energy(self, ctx):
        """Step-only laws keep nothing from one step to the next."""
        return np.zeros(ctx.contacts.count)

    def entities(self, ctx) -> np.ndarray:
        return ctx.contacts.pairs


@register
class NormalContact(PairTerm):
    r"""Linear penalty spring kp on the penetration (eqs. 24-26, corrected).

    dn = dn0 + E_i D_i + E_j D_j (see contact/geometry.py), penetration positive.
    Closed contacts:  Pi_k = kp / 2 dn^2,  K_ab = kp E_a^T E_b,  F_a = -kp dn0 E_a^T
    (contact frame: C = [[kp, 0], [0, 0]], f = [-kp dn0, 0]); open contacts contribute nothing. Normal force kp dn (compression positive).
    Policy ``paper``: closed when dn0 >= 0 at the start of the step, not revised.
    Policy ``open_close``: after each solve, closed iff dn > 1e-10 L (Shi's open-close check);
    a contact that has changed state ``Contacts.LOCK_AFTER`` times in the step stays closed.
    """

    name = "normal_contact"
    role = "normal"
    paper_equation = "24-26"
    parameters = {"stiffness": Param("contact spring constant kp", low=0.0, open_low=True,
                                     sample=(1.0, 1e4), unit="kN/m")}

    def prepare(self, ctx):
        c = ctx.contacts
        kp = self.params["stiffness"]
        closed = c.closed
        c.normal_force0 = np.where(closed, kp * c.geometry.dn0, 0.0)
        c.normal_tangent = np.where(closed, kp, 0.0)

    contact_frame = True

    def frame_blocks(self, ctx):
        g, closed = ctx.contacts.geometry, ctx.contacts.closed
        kp = self.params["stiffness"] * closed
        c = np.zeros((g.count, 2, 2))
        c[:, 0, 0] = kp
        f = np.zeros((g.count, 2))
        f[:, 0] = -kp * g.dn0
        return c, f

    def energy(self, ctx, d):
        c = ctx.contacts
        dn = c.geometry.dn0 + c.normal_increment(d)
        return np.where(c.closed, 0.5 * self.params["stiffness"] * dn * dn, 0.0)

    def judge(self, ctx, d):
        c = ctx.contacts
        if ctx.policy == "paper":
            return np.zeros(c.count, dtype=bool)
        new = c.geometry.dn0 + c.normal_increment(d) > CLOSE_TOLERANCE * c.geometry.distance
        new |= c.locked & c.closed      # a chattering contact stays closed
        changed = new != c.closed
        c.state["closed"] = new
        return changed

    def commit(self, ctx, d):
        c = ctx.contacts
        dn = c.geometry.dn0 + c.normal_increment(d)
        c.state["normal_force"] = np.where(c.closed, self.params["stiffness"] * dn, 0.0)

    def stored_energy(self, ctx):
        fn = ctx.contacts.state.committed["normal_force"]
        return 0.5 * fn * fn / self.params["stiffness"]


class ShearLaw(PairTerm):
    """Common stick/slip logic. Stick: a spring ks on the step's shear displacement ds,
    Pi = ks/2 ds^2, K_ab = ks G_a^T G_b, F = 0 (eq. 32-33). Slip: law-specific.

    Stick -> slip when ks |ds| > c mu fn (c = the law's ``coefficient_factor``);
    slip -> stick when the sliding reverses (sign(ds) != slip_sign). A contact that has
    changed state ``Contacts.LOCK_AFTER`` times in a step may no longer start slipping.
    """

    role = "shear"
    coefficient_factor = 1.0
    parameters = {
        "friction": Param("friction coefficient mu", low=0.0, sample=(0.0, 1.0)),
        "stiffness": Param("shear (stick) spring constant ks", low=0.0, open_low=True,
                           sample=(1.0, 1e4), unit="kN/m"),
    }
    state_fields = {"slip_sign": StateField("float64", 1.0, values=(-1.0, 1.0),
                                            description="sign of ds while slipping")}

    def _stick_mask(self, c):
        return c.closed & ~c.state["slipping"]

    def _slip_mask(self, c):
        return c.closed & c.state["slipping"]

    def limit(self, c, d) -> np.ndarray:
        """Friction limit c mu fn of the trial solution."""
        return self.coefficient_factor * self.params["friction"] * np.maximum(c.trial_normal_force(d), 0.0)

    def stick_frame(self, c) -> np.ndarray:
        """(m, 2, 2) contact-frame stiffness of the stick spring: C_ss = ks on sticking contacts."""
        out = np.zeros((c.count, 2, 2))
        out[:, 1, 1] = self.params["stiffness"] * self._stick_mask(c)
        return out

    def spring_displacement(self, c, d) -> np.ndarray:
        """Displacement the stick spring acts on: the step's ds (laws with history add s0)."""
        return c.shear_increment(d)

    def judge(self, ctx, d):
        c = ctx.contacts
        ds = c.shear_increment(d)
        s = self.spring_displacement(c, d)
        old_slip, old_sign = c.state["slipping"].copy(), c.state["slip_sign"].copy()
        start_slip = ~old_slip & (self.params["stiffness"] * np.abs(s) > self.limit(c, d))
        stop_slip = old_slip & (old_sign * ds <= 0.0)
        start_slip &= ~c.locked         # a chattering contact stays stuck
        slip = c.closed & ((old_slip & ~stop_slip) | start_slip)
        sign = np.where(start_slip, np.where(s >= 0.0, 1.0, -1.0), old_sign)
        c.state["slipping"] = slip
        c.state["slip_sign"] = sign
        return (slip != old_slip) | (slip & (sign != old_sign))

    def commit(self, ctx, d):
        c = ctx.contacts
        ds = c.shear_increment(d)
        stick = -self.params["stiffness"] * ds
        slip = -c.state["slip_sign"] * self.limit(c, d)
        c.state["shear_force"] = np.where(self._stick_mask(c), stick,
                                          np.where(self._slip_mask(c), slip, 0.0))

    def stick_energy(self, c, d):
        ds = c.shear_increment(d)
        return np.where(self._stick_mask(c), 0.5 * self.params["stiffness"] * ds * ds, 0.0)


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

    def frame_blocks(self, ctx):
        c = ctx.contacts
        a = (self._slip_mask(c) * c.state["slip_sign"] * 0.5 * self.params["friction"])
        k = self.stick_frame(c)
        k[:, 0, 1] = k[:, 1, 0] = a * c.normal_tangent
        f = np.zeros((c.count, 2))
        f[:, 1] = -a * c.normal_force0
        return k, f

    def energy(self, ctx, d):
        c = ctx.contacts
        a = self._slip_mask(c) * c.state["slip_sign"] * 0.5 * self.params["friction"]
        fn = c.normal_force0 + c.normal_tangent * c.normal_increment(d)
        return self.stick_energy(c, d) + a * fn * c.shear_increment(d)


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

    def frame_blocks(self, ctx):
        c = ctx.contacts
        a = self._slip_mask(c) * c.state["slip_sign"] * self.params["friction"]
        f = np.zeros((c.count, 2))
        f[:, 1] = -a * c.compressive_force0
        return self.stick_frame(c), f

    def energy(self, ctx, d):
        c = ctx.contacts
        a = self._slip_mask(c) * c.state["slip_sign"] * self.params["friction"]
        return self.stick_energy(c, d) + a * c.compressive_force0 * c.shear_increment(d)
