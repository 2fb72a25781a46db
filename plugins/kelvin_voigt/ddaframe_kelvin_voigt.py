r"""Normal contact with a viscous dashpot beside the penalty spring (Kelvin-Voigt).

A ddaframe plugin: found through the entry-point group ``ddaframe.terms`` once installed
(``python3 -m pip install -e ./plugins/kelvin_voigt``), or by listing this file under
``plugins:`` in a scene. docs/plugin-guide.md derives it step by step.

The paper's normal spring (eqs. 24-26) gives back all the energy of an impact. This law
adds a dashpot c in parallel, set by the coefficient of restitution e that spring and
dashpot give two rigid discs: the usual input of granular-impact simulations.
"""
import numpy as np

from ddaframe.terms import LawInputs, NormalContact, NormalResponse, Param, register


@register
class KelvinVoigt(NormalContact):
    r"""Penalty spring kp and dashpot c in parallel on the normal displacement.

    Extends eqs. 24-26 (dn = dn0 + E.D, kp) with a dashpot in the form of eqs. 18-20: its
    force is c times the step's mean approach speed E.D / dt (D / dt = (V0 + V1) / 2 for
    both implicit integrators). Closed contacts:
        Pi = kp/2 (dn0 + E.D)^2 + c/(2 dt) (E.D)^2,
        K_ab = (kp + c/dt) E_a^T E_b,   F_a = -kp dn0 E_a^T
    (contact frame: C_nn = kp + c/dt, f_n = -kp dn0); open contacts contribute nothing.
    c = 2 zeta sqrt(kp m*), m* = m_i m_j / (m_i + m_j), zeta = -ln e / sqrt(pi^2 + ln^2 e):
    two rigid discs part with e times their approach speed. The shear laws see the total
    normal force kp dn0 + (kp + c/dt) E.D; the committed ``normal_force`` and the stored
    energy kp/2 dn^2 are the spring's. Open-close and commit: as ``normal_contact``.
    """

    name = "kelvin_voigt"
    paper_equation = "extends 24-26 with a dashpot as in 18-20"
    dissipative = True          # the dashpot takes energy out (ddaframe study knows then)
    parameters = {
        **NormalContact.parameters,
        "restitution": Param("coefficient of restitution e of spring and dashpot (rigid discs)",
                             low=0.0, open_low=True, high=1.0, sample=(0.05, 1.0)),
    }

    def dashpot_rate(self, ctx):
        """c / dt of every contact (m,), zero where the contact is open."""
        contacts, mass = ctx.contacts, ctx.discs.mass
        mi, mj = mass[contacts.geometry.i], mass[contacts.geometry.j]
        log_e = np.log(self.params["restitution"])
        zeta = -log_e / np.sqrt(np.pi**2 + log_e**2)            # damping ratio
        c = 2.0 * zeta * np.sqrt(self.params["stiffness"] * mi * mj / (mi + mj))
        return np.where(contacts.state["closed"], c / ctx.dt, 0.0)

    def response(self, ctx):
        """The linearised normal force fn = fn0 + kn E.D that the later laws are given."""
        contacts, kp = ctx.contacts, self.params["stiffness"]
        closed = contacts.state["closed"].copy()
        return NormalResponse(closed, np.where(closed, kp * contacts.geometry.dn0, 0.0),
                              np.where(closed, kp, 0.0) + self.dashpot_rate(ctx))

    contact_frame = True        # K and F given in the contact frame (normal, shear)

    def frame_blocks(self, ctx, inputs=LawInputs()):
        """C (m, 2, 2) and f (m, 2): K = U^T C U, F = U^T f with U = [E; G]."""
        g, closed = ctx.contacts.geometry, ctx.contacts.state["closed"]
        kp = self.params["stiffness"] * closed
        cf = np.zeros((g.count, 2, 2))
        cf[:, 0, 0] = kp + self.dashpot_rate(ctx)              # C_nn = kp + c/dt
        f = np.zeros((g.count, 2))
        f[:, 0] = -kp * g.dn0                                  # f_n = -kp dn0
        return cf, f

    def energy(self, ctx, d, inputs=LawInputs()):
        """Pi (m,) of the local increments d (m, 8), exactly quadratic in d."""
        contacts = ctx.contacts
        step = contacts.normal_increment(d)                    # E.D
        spring = 0.5 * self.params["stiffness"] * (contacts.geometry.dn0 + step) ** 2
        return np.where(contacts.state["closed"], spring, 0.0) + 0.5 * self.dashpot_rate(ctx) * step**2
