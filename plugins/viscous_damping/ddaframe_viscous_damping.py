r"""A viscous dashpot beside the normal contact law, set by a coefficient of restitution.

A ddaframe plugin for the contact's ``damping`` slot: found through the entry-point group
``ddaframe.terms`` once installed (``python3 -m pip install -e ./plugins/viscous_damping``),
or by listing this file under ``plugins:`` in a scene. docs/plugin-guide.md derives it
step by step.

The paper's normal spring (eqs. 24-26) gives back all the energy of an impact. This law
puts a dashpot c in parallel with the scene's normal law, set by the coefficient of
restitution e that spring and dashpot give two rigid discs: the usual input of
granular-impact simulations.
"""
import dataclasses

import numpy as np

from ddaframe.terms import DampingLaw, Param, register


@register
class ViscousDamping(DampingLaw):
    r"""Dashpot c in parallel with the normal law, on the contacts that law holds closed.

    Its force is c times the step's mean approach speed E.D / dt (D / dt = (V0 + V1) / 2
    for both implicit Newmark schemes), in the form of the viscosity term (eqs. 18-20).
    On closed contacts (``inputs.normal.closed``):
        Pi = c/(2 dt) (E.D)^2,   K_ab = (c/dt) E_a^T E_b,   F = 0
    (contact frame: C_nn = c/dt, f = 0); open contacts contribute nothing.
    c = 2 zeta sqrt(kn m*), m* = m_i m_j / (m_i + m_j), zeta = -ln e / sqrt(pi^2 + ln^2 e),
    kn the normal law's tangent stiffness ``inputs.normal.tangent`` (clipped at 0). With
    the linear ``normal_contact`` kn = kp, and two rigid discs part with exactly e times
    their approach speed. With a nonlinear normal law kn is its tangent at the overlap it
    linearises at: for fn = k dn^(3/2) (Hertz-type), kn = 3/2 k dn^(1/2) and
    c = sqrt(6) zeta sqrt(m* k) dn^(1/4), the form of Tsuji et al. (1992) with their
    alpha replaced by sqrt(6) zeta(e), the linear oscillator's value; the restitution is
    then not exactly e (docs/plugin-guide.md gives it). The later laws are given the
    normal response with c/dt added to its tangent (friction sees spring + dashpot).
    No state of its own, no stored energy: the dashpot dissipates
    (c/dt) (E.D)^2 >= 0 in every step. It pulls while the contact separates and is still
    closed (-c v, the Kelvin-Voigt tension at the end of a rebound: measured up to c e v0,
    a quarter of the peak push of an e = 0.5 impact, over its last steps); contacts.csv's
    normal force is the normal law's and does not include it.
    """

    name = "viscous_damping"
    paper_equation = "beside 24-26, a dashpot in the form of 18-20"
    dissipative = True          # the dashpot takes energy out (ddaframe study knows then)
    parameters = {
        "restitution": Param("coefficient of restitution e of a linear spring and this dashpot "
                             "(two rigid discs)", low=0.0, open_low=True, high=1.0,
                             sample=(0.05, 1.0), unit="-"),
    }

    def dashpot_rate(self, ctx, normal):
        """c / dt of every contact (m,), zero where the normal law holds it open."""
        mass, g = self.bodies(ctx).mass, ctx.contacts.geometry
        mi, mj = mass[g.i], mass[g.j]          # mj infinite on a wall: the disc's mass
        log_e = np.log(self.param(ctx, "restitution"))
        zeta = -log_e / np.sqrt(np.pi**2 + log_e**2)            # damping ratio
        kn = np.maximum(normal.tangent, 0.0)                    # the normal law's tangent
        with np.errstate(invalid="ignore"):
            km = np.where(np.isinf(mj), kn * mi, kn * mi * mj / (mi + mj))
        c = 2.0 * zeta * np.sqrt(km)
        return np.where(normal.closed, c / ctx.dt, 0.0)

    def pass_on(self, ctx, inputs):
        """The normal response with c/dt added to its tangent: the later laws (friction)
        are given fn = fn0 + (kn + c/dt) E.D, spring and dashpot."""
        normal = inputs.normal
        tangent = normal.tangent + self.dashpot_rate(ctx, normal)
        return dataclasses.replace(inputs, normal=dataclasses.replace(normal, tangent=tangent))

    contact_frame = True        # K and F given in the contact frame (normal, shear)

    def frame_blocks(self, ctx, inputs):
        """C (m, 2, 2) and f (m, 2): K = U^T C U, F = U^T f with U = [E; G]."""
        m = ctx.contacts.count
        cf = np.zeros((m, 2, 2))
        cf[:, 0, 0] = self.dashpot_rate(ctx, inputs.normal)     # C_nn = c/dt
        return cf, np.zeros((m, 2))                              # f = 0: no force at D = 0

    def energy(self, ctx, d, inputs):
        """Pi (m,) of the local increments d (m, 8), exactly quadratic in d."""
        step = ctx.contacts.normal_increment(d)                  # E.D
        return 0.5 * self.dashpot_rate(ctx, inputs.normal) * step**2
