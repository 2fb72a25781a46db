r"""Tangential contact law with history (Cundall & Strack 1979) and a Coulomb cap.

A ddaframe plugin: it uses only the public API (``ddaframe.terms``) and is found through
the entry-point group ``ddaframe.terms`` once installed (``pip install plugins/cundall_strack``),
or by listing this file under ``plugins:`` in a scene.

The paper's stick spring acts on the shear displacement of the current step only, so a
constant tangential load makes the contact creep like a dashpot of ks*dt. This law keeps
s0, the tangential displacement accumulated since the contact closed (a per-contact
state carried from step to step), so that a stuck contact holds a static load.

With ds = G_i D_i + G_j D_j the step's shear displacement (shared geometry) and fn the
normal law's linearised force (``inputs.normal``, handed over by the contact stage):

* stick:  Pi = ks/2 (s0 + ds)^2,   K_ab = ks G_a^T G_b,   F_a = -ks s0 G_a^T
  (in the contact frame: C_ss = ks, f_s = -ks s0);
* slip (|ks (s0 + ds)| > mu fn):  Pi = s mu fn0 ds,  s = sgn(s0 + ds), fn0 = max(kp dn0, 0):
  F_a = -s mu fn0 G_a^T,
  K = 0 (Shi-type friction load), and on commit s0 = s mu fn / ks, the spring at the cap;
* when the contact opens, s0 = 0.

Stick -> slip when the trial spring force exceeds mu fn; slip -> stick when the sliding
reverses (s ds <= 0).
"""
import numpy as np

from ddaframe.terms import ShearLaw, StateField, register


@register
class CundallStrack(ShearLaw):
    r"""Tangential spring on the shear displacement accumulated since the contact closed.

    Stick: Pi = ks/2 (s0 + ds)^2, K_ab = ks G_a^T G_b, F_a = -ks s0 G_a^T.
    Slip (|ks (s0 + ds)| > mu fn): Pi = s mu fn0 ds, F_a = -s mu fn0 G_a^T, K = 0;
    on commit s0 = s mu fn / ks (Coulomb cap). s0 = 0 when the contact opens.
    """

    name = "cundall_strack"
    paper_equation = "replaces 31-33 (stick spring with history)"
    state_fields = {
        **ShearLaw.state_fields,
        "tangential_displacement": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="s0, shear displacement accumulated since the contact closed"),
    }

    def _s0(self, c):
        return c.state["tangential_displacement"]

    contact_frame = True        # K and F given in the contact frame (normal, shear)

    def frame_blocks(self, ctx, inputs):
        c, normal = ctx.contacts, inputs.normal
        stick = self._stick_mask(c, normal)
        slip = self._slip_mask(c, normal) * c.state["slip_sign"] * self.params["friction"]
        ks = self.params["stiffness"]
        f = np.zeros((c.count, 2))
        f[:, 1] = -((stick * ks * self._s0(c)) + slip * normal.compressive0)
        return self.stick_frame(c, normal), f

    def energy(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        ds = c.shear_increment(d)
        s = self._s0(c) + ds
        stick = np.where(self._stick_mask(c, normal), 0.5 * self.params["stiffness"] * s * s, 0.0)
        slip = (self._slip_mask(c, normal) * c.state["slip_sign"] * self.params["friction"]
                * normal.compressive0 * ds)
        return stick + slip

    def spring_displacement(self, c, d):
        """The spring acts on s0 + ds (stick -> slip when ks |s0 + ds| > mu fn)."""
        return self._s0(c) + c.shear_increment(d)

    def commit(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        ks = self.params["stiffness"]
        cap = c.state["slip_sign"] * self.limit(c, d, normal) / ks
        s = np.where(self._stick_mask(c, normal), self._s0(c) + c.shear_increment(d),
                     np.where(self._slip_mask(c, normal), cap, 0.0))
        c.state["tangential_displacement"] = s
        c.state["shear_force"] = -ks * s

    def stored_energy(self, ctx):
        s = ctx.contacts.state.committed["tangential_displacement"]
        return 0.5 * self.params["stiffness"] * s * s
