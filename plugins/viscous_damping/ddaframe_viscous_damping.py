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

    Its force is -c times the approach speed E.V at the time the scheme balances its
    forces, in the form of the viscosity term (eqs. 18-20 and formulation.md §4.5):
    * ``shi`` (beta = 1/2, gamma = 1), the paper's form: the step's mean speed E.D / dt,
        C_nn = c / dt,  f_n = 0;
    * the other Newmark schemes, the end speed of their own relations,
      E.V1 = (gamma / (beta dt)) E.D + (1 - gamma / beta) E.V0 + dt (1 - gamma / (2 beta)) E.a0
      (the mean speed lags it by dt / 2: first order on a lasting contact):
        C_nn = (gamma / (beta dt)) c,  f_n = -c ((1 - gamma / beta) E.V0 + dt (1 - gamma / (2 beta)) E.a0);
    on closed contacts (``inputs.normal.closed``):
        Pi = C_nn/2 (E.D)^2 - f_n E.D,   K_ab = C_nn E_a^T E_b,   F = f_n E^T
    (contact frame: C = [[C_nn, 0], [0, 0]], f = (f_n, 0)); open contacts contribute
    nothing. V0, a0: the discs' start velocities and accelerations; a wall side moves at
    its step's mean velocity. Its force in the start state, -c E.V0 (``start_loads``), is
    what the start acceleration holds.
    c = 2 zeta sqrt(kn m*), m* = m_i m_j / (m_i + m_j), zeta = -ln e / sqrt(pi^2 + ln^2 e),
    kn the normal law's tangent stiffness ``inputs.normal.tangent`` (clipped at 0). With
    the linear ``normal_contact`` kn = kp, and two rigid discs part with exactly e times
    their approach speed. With a nonlinear normal law kn is its tangent at the overlap it
    linearises at: for fn = k dn^(3/2) (Hertz-type), kn = 3/2 k dn^(1/2) and
    c = sqrt(6) zeta sqrt(m* k) dn^(1/4), the form of Tsuji et al. (1992) with their
    alpha replaced by sqrt(6) zeta(e), the linear oscillator's value; the restitution is
    then not exactly e (docs/plugin-guide.md gives it). The later laws are given the
    normal response with C_nn added to its tangent and f_n to its force (friction sees
    spring + dashpot). No state of its own, no stored energy: the dashpot dissipates. It
    pulls while the contact separates and is still closed (-c v, the Kelvin-Voigt tension
    at the end of a rebound: measured up to c e v0, a quarter of the peak push of an
    e = 0.5 impact, over its last steps); contacts.csv's normal force is the normal law's
    and does not include it.
    """

    name = "viscous_damping"
    paper_equation = "beside 24-26, a dashpot in the form of 18-20"
    dissipative = True          # the dashpot takes energy out (ddaframe study knows then)
    parameters = {
        "restitution": Param("coefficient of restitution e of a linear spring and this dashpot "
                             "(two rigid discs)", low=0.0, open_low=True, high=1.0,
                             sample=(0.05, 1.0), unit="-"),
    }

    def dashpot(self, ctx, normal):
        """c of every contact (m,), zero where the normal law holds it open."""
        mass, g = self.bodies(ctx).mass, ctx.contacts.geometry
        mi, mj = mass[g.i], mass[g.j]          # mj infinite on a wall: the disc's mass
        log_e = np.log(self.param(ctx, "restitution"))
        zeta = -log_e / np.sqrt(np.pi**2 + log_e**2)            # damping ratio
        kn = np.maximum(normal.tangent, 0.0)                    # the normal law's tangent
        with np.errstate(invalid="ignore"):
            km = np.where(np.isinf(mj), kn * mi, kn * mi * mj / (mi + mj))
        return np.where(normal.closed, 2.0 * zeta * np.sqrt(km), 0.0)

    def dashpot_terms(self, ctx, normal):
        """(C_nn, f_n) of every contact (m,): the dashpot's stiffness in the step and its
        force at D = 0, from the scheme's velocity relation (the docstring)."""
        c, dt, beta, gamma = self.dashpot(ctx, normal), ctx.dt, ctx.beta, ctx.gamma
        if beta == 0.5 and gamma == 1.0:                         # shi: the mean speed E.D / dt
            return c / dt, np.zeros_like(c)
        contacts = ctx.contacts
        v0 = contacts.frame_rates(ctx.discs.rate, dt)[:, 0]      # E.V0 (walls: their speed)
        a0 = contacts.frame_rates(ctx.discs.accel)[:, 0]         # E.a0
        history = (1.0 - gamma / beta) * v0 + dt * (1.0 - gamma / (2.0 * beta)) * a0
        return c * gamma / (beta * dt), -c * history

    def pass_on(self, ctx, inputs):
        """The normal response with the dashpot added: the later laws (friction) are given
        fn = fn0 + f_n + (kn + C_nn) E.D, spring and dashpot."""
        normal = inputs.normal
        rate, force = self.dashpot_terms(ctx, normal)
        return dataclasses.replace(inputs, normal=dataclasses.replace(
            normal, tangent=normal.tangent + rate, force0=normal.force0 - force))

    contact_frame = True        # K and F given in the contact frame (normal, shear)

    def frame_blocks(self, ctx, inputs):
        """C (m, 2, 2) and f (m, 2): K = U^T C U, F = U^T f with U = [E; G]."""
        m = ctx.contacts.count
        cf, f = np.zeros((m, 2, 2)), np.zeros((m, 2))
        rate, force = self.dashpot_terms(ctx, inputs.normal)
        cf[:, 0, 0], f[:, 0] = rate, force                       # C_nn, f_n
        return cf, f

    def start_loads(self, ctx, inputs):
        """(m, 8) its force in the start state, -c E.V0 along E (F at D = 0 holds the
        scheme's V0 and a0 terms instead): what the start acceleration holds."""
        start = np.zeros((ctx.contacts.count, 2))
        start[:, 0] = -self.dashpot(ctx, inputs.normal) * ctx.contacts.frame_rates(ctx.discs.rate, ctx.dt)[:, 0]
        return np.einsum("mai,ma->mi", ctx.contacts.geometry.U, start)

    def energy(self, ctx, d, inputs):
        """Pi (m,) of the local increments d (m, 8), exactly quadratic in d."""
        step = ctx.contacts.normal_increment(d)                  # E.D
        rate, force = self.dashpot_terms(ctx, inputs.normal)
        return 0.5 * rate * step**2 - force * step
