r"""Hertz normal contact and Mindlin tangential stiffness, with the stiffness from the materials.

A ddaframe plugin (entry points ``hertz`` and ``mindlin`` in the group ``ddaframe.terms``,
or this file under a scene's ``plugins:``). Scene:

    contact:
      normal: {law: hertz}                       # no stiffness: from E, nu and the radii
      shear: {law: mindlin, friction: 0.5}       # optional

**2D convention.** Discs are treated as the equators of spheres of the same radius, the
convention of 2D runs of LAMMPS ``pair granular`` (``hertz/material``, ``mindlin``) and
YADE: F = (4/3) E* sqrt(R*) delta^(3/2), per unit thickness of the model (t = 1 m). A true
line contact of two cylinders has no power law (its force-overlap relation has a
logarithm that depends on the cylinder length); the sphere law is the one granular codes
share, so results compare with theirs, and it is the classic test of a nonlinear law.

With R* = R_i R_j / (R_i + R_j) (natural radii), 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,
1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j (the materials' Young's
moduli and Poisson's ratios, as LAMMPS ``hertz/material`` and ``mindlin``), and
delta = dn0 + E.D the linearised penetration of the step.
"""
import numpy as np

from ddaframe.terms import HistoryShearLaw, NormalContact, NormalResponse, Param, register


_MODULI_CACHE = {}


def _pair_moduli(ctx):
    """(E*, G*, R*) of every candidate pair (m,): a function of the materials and the pairs
    only, so it is kept for the step's geometry (the laws ask for it several times a round)."""
    g = ctx.contacts.geometry
    key = (id(g), id(ctx.discs), id(ctx.contacts.bodies))
    hit = _MODULI_CACHE.get("last")
    if hit is not None and hit[0] == key and hit[1] is g:
        return hit[2]
    out = _compute_moduli(ctx)
    _MODULI_CACHE["last"] = (key, g, out)
    return out


def _compute_moduli(ctx):
    bodies, g = NormalContact.bodies(ctx), ctx.contacts.geometry    # discs, then walls
    e, nu = bodies.young, bodies.poisson
    ei, ej, ni, nj = e[g.i], e[g.j], nu[g.i], nu[g.j]
    e_star = 1.0 / ((1.0 - ni * ni) / ei + (1.0 - nj * nj) / ej)
    g_star = 1.0 / (2.0 * (2.0 - ni) * (1.0 + ni) / ei + 2.0 * (2.0 - nj) * (1.0 + nj) / ej)
    r_star = bodies.effective_radius(g)
    return e_star, g_star, r_star


@register
class Hertz(NormalContact):
    r"""Hertz normal contact: fn = k delta^(3/2), k = (4/3) E* sqrt(R*) (or given), on closed contacts.

    Energy (not quadratic in D: a ``nonlinear`` law, solved by Newton):
        Pi = (2/5) k delta_+^(5/2),   delta = dn0 + E.D,   delta_+ = max(delta, 0).
    Linearised at the local increments d_k (delta_k = dn0 + E.d_k), the blocks are
        K_ab = kt E_a^T E_b,  kt = (3/2) k delta_k+^(1/2)   (the Hessian),
        F_a = (kt E.d_k - k delta_k+^(3/2)) E_a^T           (so K d - F is the gradient)
    (contact frame: C_nn = kt, f_n = kt z_k - fn(delta_k), z_k = E.d_k). The later laws are
    given fn = fn(delta_k) + kt (E.D - z_k). Open-close judgement as ``normal_contact``;
    the committed ``normal_force`` is k delta_+^(3/2) at the end of the step and the stored
    energy (2/5) fn delta.
    """

    name = "hertz"
    nonlinear = True
    slot_keys = ()              # no contact.normal.stiffness
    parameters = {"coefficient": Param(
        "k of fn = k delta^(3/2) in kN/m^1.5; 0 (the default): (4/3) E* sqrt(R*) from the "
        "materials (as LAMMPS hertz/material; a given k as LAMMPS hertz)", default=0.0, low=0.0,
        sample=(0.0, 1e5), unit="kN/m^1.5")}
    paper_equation = "replaces 24-26 (Hertz 1882, sphere convention)"

    def coefficient(self, ctx):
        """k = (4/3) E* sqrt(R*) of every pair (m,)."""
        given = self.param(ctx, "coefficient")
        if np.all(given > 0.0):
            return np.broadcast_to(given, (ctx.contacts.count,)).astype(float)
        e_star, _, r_star = _pair_moduli(ctx)
        return np.where(given > 0.0, given, (4.0 / 3.0) * e_star * np.sqrt(r_star))

    def _linearisation(self, ctx):
        """(z_k, delta_k+, fn(delta_k), kt) at the linearisation point, zero on open contacts."""
        c = ctx.contacts
        z = c.normal_increment(c.linearisation())
        closed = c.state["closed"]
        delta = np.where(closed, np.maximum(c.geometry.dn0 + z, 0.0), 0.0)
        k = self.coefficient(ctx)
        root = np.sqrt(delta)
        return z, delta, k * delta * root, 1.5 * k * root

    def response(self, ctx):
        z, _, fn, kt = self._linearisation(ctx)
        closed = ctx.contacts.state["closed"].copy()
        return NormalResponse(closed, np.where(closed, fn - kt * z, 0.0), kt)

    def frame_blocks(self, ctx, inputs=None):
        z, _, fn, kt = self._linearisation(ctx)
        m = ctx.contacts.count
        c = np.zeros((m, 2, 2))
        c[:, 0, 0] = kt
        f = np.zeros((m, 2))
        f[:, 0] = kt * z - fn
        return c, f

    def energy(self, ctx, d, inputs=None):
        c = ctx.contacts
        delta = np.maximum(c.geometry.dn0 + c.normal_increment(d), 0.0)
        return np.where(c.state["closed"], 0.4 * self.coefficient(ctx) * delta * delta * np.sqrt(delta), 0.0)

    def commit(self, ctx, d, inputs):
        c = ctx.contacts
        delta = np.maximum(c.geometry.dn0 + c.normal_increment(d), 0.0)
        c.state["normal_force"] = np.where(c.state["closed"], self.coefficient(ctx) * delta * np.sqrt(delta), 0.0)

    def stored_energy(self, ctx):
        fn = ctx.contacts.state.committed["normal_force"]
        k = self.coefficient(ctx)
        delta = np.cbrt((fn / k) ** 2)
        return 0.4 * fn * delta


@register
class Mindlin(HistoryShearLaw):
    r"""Mindlin tangential stiffness kt = 8 G* sqrt(R* delta0) with history and a Coulomb cap.

    The spring with history of ``HistoryShearLaw`` (as ``cundall_strack``) with its stiffness
    from the materials and the overlap delta0 = max(dn0, 0) at the start of the step (so the
    energy stays quadratic within the step):
    stick: Pi = kt/2 (s0 + ds)^2, K_ab = kt G_a^T G_b, F_a = -kt s0 G_a^T;
    slip (|kt (s0 + ds)| > mu fn): Pi = s mu fn0 ds, F_a = -s mu fn0 G_a^T, K = 0, and on
    commit s0 = s mu fn / kt. The kept s0 is a displacement, so when kt changes with the
    overlap the force kt s0 follows it (the "no-slip" Mindlin of LAMMPS ``mindlin``, not
    the incremental Mindlin-Deresiewicz history).
    """

    name = "mindlin"
    slot_keys = ("friction",)
    parameters = {"friction": HistoryShearLaw.parameters["friction"]}
    paper_equation = "replaces 31-33 (Mindlin 1949)"

    @classmethod
    def scene_parameters(cls, spec, contact) -> dict:
        return {"friction": spec.friction, **spec.parameters}

    def stiffness(self, ctx):
        _, g_star, r_star = _pair_moduli(ctx)
        return 8.0 * g_star * np.sqrt(r_star * np.maximum(ctx.contacts.geometry.dn0, 0.0))
