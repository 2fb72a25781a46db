r"""Linear parallel bond (Potyondy & Cundall 2004), 2D with unit thickness: a cohesion law.

A ddaframe plugin (slot ``cohesion``): found through the entry-point group ``ddaframe.terms``
once installed (``python -m pip install -e ./plugins/parallel_bond``), or by listing this
file under ``plugins:`` in a scene:

    contact:
      normal: {stiffness: 1.0e+6}
      cohesion:
        law: parallel_bond
        parameters: {normal_stiffness: 1.0e+6, shear_stiffness: 4.0e+5,
                     tensile_strength: 1.0e+3, shear_strength: 1.0e+3}

A bond is a strip of cement of half-width R_b = lambda min(r_i, r_j) (natural radii) across
the contact of two discs, centred on the contact point of the shear kinematics (docs/
formulation.md §4.8): area A = 2 R_b, second moment I = 2 R_b^3 / 3 (unit thickness),
stiffnesses per area kn_b, ks_b (kN/m^3). Its normal approach is the contact's, from the
geometry: un = dn0 - dn_b, with dn0 the normal approach of the step's start (positive in
compression, like the penetration) and dn_b the one the bond was made at, so a pair that
turns keeps its bond length (accumulating E.D instead, a rigid turn by dphi would add
L (1 - cos dphi) per step: a spurious compression of kn_b A L w^2 dt t / 2). The shear
displacement and the relative rotation are accumulated since the bond was made (us,
theta), frozen at the start of a step.
With E.D = dn - dn0 and G.D = ds the step's contact-frame displacements and
dtheta = (D_i3 - D_j3) / l = dphi_i - dphi_j (the rotation unknown is l dphi):

    Pi = A kn_b/2 (un + E.D)^2 + A ks_b/2 (us + G.D)^2 + I kn_b/2 (theta + dtheta)^2,
    K  = A kn_b E^T E + A ks_b G^T G + (I kn_b / l^2) r^T r,
    F  = -A kn_b un E^T - A ks_b us G^T - (I kn_b theta / l) r^T,

r = e_3 - e_7 (8-vector: +1 on disc i's rotation, -1 on disc j's). K is 8x8 (the rotation
part is outside the contact frame), symmetric positive semidefinite, and the energy is
unchanged by rigid motions (E.D = G.D = dtheta = 0).

The bond acts in tension and compression whatever the normal law's ``closed``; on a closed
contact it is in parallel with the normal spring (normal stiffness kp + A kn_b). Forces of
the trial state: Fn = A kn_b (un + E.D) (compression positive), Fs = A ks_b (us + G.D),
M = I kn_b (theta + dtheta); stresses (tension positive)

    sigma = -Fn / A + |M| R_b / I,   tau = |Fs| / A.

A bond whose trial stress exceeds a strength (sigma > sigma_c or tau > tau_c) breaks for
good: ``judge`` sets bonded = False and reports a change, so the step is solved again
without it. Only trial states solved with the bond count: the kinematic predictor the stage
judges before the first solve does not break bonds (``shi``'s stiff modes make its velocity
alternate, which would break bonds that hold). ``commit`` adds the step's G.D and dtheta to
us and theta, keeps un + E.D as the committed approach (the report and the stored energy),
and breaks any bond still over its strength (the explicit scheme, which judges before it
applies K, and an open-close iteration stopped at its cap).

Bonds are made at the start of the run (``start_step`` at ctx.step == 0 and ctx.time == 0:
the initial state and the first step, not the second half of a cut first step) between
the listed pairs with dn0 >= -gap min(r_i, r_j) (``gap`` default 1e-6: touching or
overlapping), stress-free in that state. A broken bond never re-forms: ``bonded`` starts
False for every pair that is new to the contact set. Bonds cannot be listed in the
parameters (scene parameters are numbers, not lists of pairs).

The contact stage keeps a pair's state only while the pair is in its pair list; this law
keeps its bonded pairs listed (``keep_listed``), however far apart their discs move, so a
bond is lost only by breaking. Under ``policy: paper``
only overlapping pairs are candidates, so a bond in tension would be dropped at once: the
law refuses that policy.
"""
from __future__ import annotations


import numpy as np

from ddaframe.errors import SceneError
from ddaframe.terms import CohesionLaw, LawInputs, Param, StateField, register

_FIELDS = ("bond_normal_displacement", "bond_shear_displacement", "bond_rotation")


@register
class ParallelBond(CohesionLaw):
    r"""Linear parallel bond (Potyondy & Cundall 2004), 2D, unit thickness.

    Bond: R_b = lambda min(r_i, r_j), A = 2 R_b, I = 2 R_b^3 / 3; kn_b, ks_b per area.
    State: bonded, dn_b (the approach at bonding: un = dn0 - dn_b), us and theta
    accumulated since bonding (frozen in the step).
    Bonded contacts:
        Pi = A kn_b/2 (un + E.D)^2 + A ks_b/2 (us + G.D)^2 + I kn_b/2 (theta + dtheta)^2,
        dtheta = (D_i3 - D_j3) / l,  r = e_3 - e_7,
        K = A kn_b E^T E + A ks_b G^T G + I kn_b / l^2 r^T r,
        F = -A kn_b un E^T - A ks_b us G^T - I kn_b theta / l r^T;
    unbonded contacts contribute nothing. Breaks for good when -Fn/A + |M| R_b/I > sigma_c
    or |Fs|/A > tau_c on a solved trial state; made at the first step between pairs with
    dn0 >= -gap min(r_i, r_j).
    """

    name = "parallel_bond"
    paper_equation = "addition: linear parallel bond (Potyondy & Cundall 2004)"
    contact_frame = False           # the rotation part is outside the contact frame
    acts_open = True                # in tension too: its force stays when the normal spring opens
    report_units = {"bonded": "-", "bond_normal_force": "kN", "bond_shear_force": "kN", "bond_moment": "kN m"}
    parameters = {
        "normal_stiffness": Param("bond normal stiffness per area kn_b", low=0.0, open_low=True,
                                  sample=(1.0, 1e4), unit="kN/m^3"),
        "shear_stiffness": Param("bond shear stiffness per area ks_b", low=0.0, open_low=True,
                                 sample=(1.0, 1e4), unit="kN/m^3"),
        "tensile_strength": Param("bond tensile strength sigma_c", low=0.0, open_low=True,
                                  sample=(1.0, 1e3), unit="kPa"),
        "shear_strength": Param("bond shear strength tau_c", low=0.0, open_low=True,
                                sample=(1.0, 1e3), unit="kPa"),
        "radius_multiplier": Param("bond radius multiplier lambda: R_b = lambda min(r_i, r_j)",
                                   default=1.0, low=0.0, open_low=True, high=1.0,
                                   sample=(0.1, 1.0), unit="-"),
        "gap": Param("pairs with dn0 >= -gap min(r_i, r_j) at the start are bonded",
                     default=1e-6, low=0.0, high=0.01, sample=(0.0, 1e-3), unit="-"),
        "bond_walls": Param("1: discs touching a wall at the start are bonded to it too; 0: "
                            "only discs to discs", default=0.0, low=0.0, high=1.0,
                            choices=(0.0, 1.0), unit="-"),
    }
    state_fields = {
        "bonded": StateField("bool", False, values=(False, True),
                             description="the bond holds (made at the start, never re-formed)"),
        "bond_initial_approach": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="dn_b, the contact's normal approach when the bond was made (stress-free there)"),
        "bond_normal_displacement": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="un of the committed state, dn0 + E.D - dn_b (compression positive): the "
                        "report's and the stored energy's"),
        "bond_shear_displacement": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="us, shear displacement accumulated since bonding"),
        "bond_rotation": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="theta, rotation of disc i relative to disc j since bonding (rad)"),
    }

    def __init__(self, **params):
        super().__init__(**params)

    @classmethod
    def from_scene(cls, scene, state):
        law = super().from_scene(scene, state)
        if law is not None and scene.contact.detection.policy == "paper":
            raise SceneError(_PAPER_POLICY)
        return law

    # --- the bond's geometry and trial forces -----------------------------------------
    def section(self, ctx):
        """(R_b, A, I) per contact (m,): half-width, area and second moment of the bond."""
        g, r = ctx.contacts.geometry, self.bodies(ctx).radius      # inf on a wall
        rb = self.param(ctx, "radius_multiplier") * np.minimum(r[g.i], r[g.j])
        return rb, 2.0 * rb, 2.0 * rb**3 / 3.0

    def _rigidities(self, ctx):
        """(A kn_b, A ks_b, I kn_b) on bonded contacts, zero on the others."""
        _, area, inertia = self.section(ctx)
        b = ctx.contacts.state["bonded"]
        kn, ks = self.param(ctx, "normal_stiffness"), self.param(ctx, "shear_stiffness")
        return kn * area * b, ks * area * b, kn * inertia * b

    def _approach(self, ctx):
        """(m,) un of the step's start: the contact's normal approach less the bond's."""
        return ctx.contacts.geometry.dn0 - ctx.contacts.state["bond_initial_approach"]

    def _displacements(self, ctx, d):
        """(un + E.d, us + G.d, theta + dtheta) of local increments d (m, 8)."""
        c = ctx.contacts
        st = c.state
        dtheta = (d[:, 2] - d[:, 6]) / ctx.length
        return (self._approach(ctx) + c.normal_increment(d),
                st["bond_shear_displacement"] + c.shear_increment(d),
                st["bond_rotation"] + dtheta)

    def stresses(self, ctx, d):
        """(sigma, tau) (m,) of the trial state d: tension positive, of every contact as if bonded."""
        rb, _, _ = self.section(ctx)
        un, us, theta = self._displacements(ctx, d)
        kn, ks = self.param(ctx, "normal_stiffness"), self.param(ctx, "shear_stiffness")
        # sigma = -Fn/A + |M| R_b/I with Fn = A kn un, M = I kn theta
        return -kn * un + kn * np.abs(theta) * rb, ks * np.abs(us)

    def _over(self, ctx, d):
        sigma, tau = self.stresses(ctx, d)
        return ctx.contacts.state["bonded"] & ((sigma > self.param(ctx, "tensile_strength"))
                                               | (tau > self.param(ctx, "shear_strength")))

    # --- the stage's hooks -------------------------------------------------------------
    def start_step(self, ctx, inputs):
        if ctx.policy == "paper":
            raise SceneError(_PAPER_POLICY)
        c = ctx.contacts
        g = c.geometry
        if ctx.step == 0 and ctx.time == 0.0:
            bodies = self.bodies(ctx)
            r = bodies.radius
            bonded = g.dn0 >= -self.param(ctx, "gap") * np.minimum(r[g.i], r[g.j])
            # wall segments are the bodies n..; bond_walls per contact (a material pair's own)
            bonded &= (g.j < bodies.n_discs) | (self.param(ctx, "bond_walls") != 0.0)
            c.state["bonded"] = bonded
            c.state["bond_initial_approach"] = np.where(bonded, g.dn0, 0.0)
            for name in _FIELDS:
                c.state[name] = 0.0

    def keep_listed(self, committed):
        return committed["bonded"]

    def blocks(self, ctx, inputs: LawInputs = LawInputs()):
        c = ctx.contacts
        m = c.count
        if not c.state["bonded"].any():
            return None, np.zeros((m, 8))
        st, u = c.state, c.geometry.U
        e, g = u[:, 0], u[:, 1]
        kn, ks, kr = self._rigidities(ctx)
        k = (kn[:, None, None] * e[:, :, None] * e[:, None, :]
             + ks[:, None, None] * g[:, :, None] * g[:, None, :])
        w = kr / ctx.length**2
        k[:, 2, 2] += w
        k[:, 6, 6] += w
        k[:, 2, 6] -= w
        k[:, 6, 2] -= w
        f = (-(kn * self._approach(ctx))[:, None] * e
             - (ks * st["bond_shear_displacement"])[:, None] * g)
        moment = kr * st["bond_rotation"] / ctx.length
        f[:, 2] -= moment
        f[:, 6] += moment
        return k, f

    def energy(self, ctx, d, inputs: LawInputs = LawInputs()):
        kn, ks, kr = self._rigidities(ctx)
        un, us, theta = self._displacements(ctx, d)
        return 0.5 * (kn * un * un + ks * us * us + kr * theta * theta)

    def judge(self, ctx, d, inputs):
        if ctx.contacts.predicting:   # the kinematic predictor: no solve with the bond yet
            return np.zeros(ctx.contacts.count, dtype=bool)
        over = self._over(ctx, d)
        ctx.contacts.state["bonded"] = ctx.contacts.state["bonded"] & ~over
        return over

    def commit(self, ctx, d, inputs):
        c = ctx.contacts
        bonded = c.state["bonded"] & ~self._over(ctx, d)
        for name, value in zip(_FIELDS, self._displacements(ctx, d)):
            c.state[name] = np.where(bonded, value, 0.0)
        c.state["bond_initial_approach"] = np.where(bonded, c.state["bond_initial_approach"], 0.0)
        c.state["bonded"] = bonded

    def stored_energy(self, ctx):
        st = ctx.contacts.state.committed
        _, area, inertia = self.section(ctx)
        kn, ks = self.param(ctx, "normal_stiffness"), self.param(ctx, "shear_stiffness")
        un, us, theta = (st[name] for name in _FIELDS)
        return np.where(st["bonded"], 0.5 * (kn * area * un * un + ks * area * us * us
                                             + kn * inertia * theta * theta), 0.0)

    def report(self, ctx):
        """Committed bond outputs: ``bonded``; ``bond_normal_force`` A kn_b un (compression
        positive, as ``normal_force``); ``bond_shear_force`` -A ks_b us and ``bond_moment``
        -I kn_b theta (on disc i, as the shear laws' ``shear_force``)."""
        st = ctx.contacts.state.committed
        _, area, inertia = self.section(ctx)
        kn, ks = self.param(ctx, "normal_stiffness"), self.param(ctx, "shear_stiffness")
        b = st["bonded"]
        return {"bonded": b,
                "bond_normal_force": np.where(b, kn * area * st["bond_normal_displacement"], 0.0),
                "bond_shear_force": np.where(b, -ks * area * st["bond_shear_displacement"], 0.0),
                "bond_moment": np.where(b, -kn * inertia * st["bond_rotation"], 0.0)}


_PAPER_POLICY = ("contact.cohesion: law 'parallel_bond' needs contact.detection.policy "
                 "'open_close'; under 'paper' only overlapping pairs are candidates, so a "
                 "bond in tension would be dropped")
