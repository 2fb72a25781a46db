r"""Elastic-plastic rolling resistance (Ai, Chen, Rotter & Ooi 2011, model C, no dashpot).

A ddaframe plugin for the contact's ``rolling`` slot: found through the entry-point group
``ddaframe.terms`` once installed (``python3 -m pip install -e ./plugins/rolling_resistance``),
or by listing this file under ``plugins:`` in a scene. docs/formulation.md (section 4,
``rolling_resistance``) derives it; plugins/rolling_resistance/closed_forms.py measures it.

The discs of the paper roll without any resistance: a disc on a slope of any angle rolls
away, and a rolling disc on a flat never stops. This law puts a rotational spring k_r
between the two discs of a contact, on their relative rotation since the contact
closed, capped at a limiting moment M_max = mu_r R* fn (full mobilisation), beyond which
the contact transmits the constant moment M_max against the rolling: Ai et al.'s
elastic-plastic spring-dashpot model ("model C") without its viscous dashpot.

Parametrisation (that of LAMMPS ``pair granular ... rolling sds k_roll gamma_roll mu_roll``
with gamma_roll = 0): ``stiffness`` k_roll (kN/m), the spring on the rolling displacement
R* theta_r, so k_r = k_roll R*^2 (kN m/rad); ``friction`` mu_r (dimensionless), the cap
|k_roll R* theta_r| <= mu_r fn, i.e. M_max = mu_r R* fn. R* = r_i r_j / (r_i + r_j) of
the natural radii.
"""
import numpy as np

from ddaframe.terms import LawInputs, Param, RollingLaw, StateField, elastic_plastic_judge, register


@register
class RollingResistance(RollingLaw):
    r"""Rolling spring k_r on the relative rotation, capped at M_max = mu_r R* fn0.

    theta = (D_i3 - D_j3) / l, the step's relative rotation (disc i's rotation minus disc
    j's, counter-clockwise positive: for a disc i on a fixed disc j, i's own rotation);
    theta0 its value kept since the contact closed (state ``rolling_rotation``).
    k_r = k_roll R*^2, R* = r_i r_j / (r_i + r_j) (natural radii), M_max = mu_r R* fn0
    with fn0 = max(fn at D = 0, 0) the normal law's start-of-step force
    (``inputs.normal.compressive0``). On closed contacts, b = (e_3 - e_7) / l (local dofs):
    * elastic:  Pi = k_r/2 (theta0 + theta)^2,  K = k_r b b^T,  F = -k_r theta0 b;
    * plastic (|k_r (theta0 + theta)| > M_max):  Pi = s M_max theta,  s = the rolling sign,
      K = 0,  F = -s M_max b  (a constant moment against the rolling, as Shi-type friction);
    open contacts contribute nothing. Moments act on the rotation unknowns only: no force,
    and a rigid rotation of both discs gives theta = 0. Elastic -> plastic when the trial
    moment exceeds M_max (not for a contact locked by chattering); plastic -> elastic when
    the trial moment is back within M_max, a plastic spring taking the sign of
    theta0 + theta (the return mapping, ``elastic_plastic_judge`` with history). Commit:
    theta0 += theta (elastic, kept within M_max / k_r), theta0 = s M_max / k_r (plastic),
    theta0 = 0 when the contact is open.
    """

    name = "rolling_resistance"
    paper_equation = "none (Ai et al. 2011 model C without dashpot, on the rotations of eq. 1)"
    dissipative = True          # the plastic moment takes energy out
    report_units = {"rolling_plastic": "-", "rolling_moment": "kN m"}
    parameters = {
        "stiffness": Param("rolling stiffness k_roll (LAMMPS rolling sds): k_r = k_roll R*^2",
                           low=0.0, open_low=True, sample=(1.0, 1e4), unit="kN/m"),
        "friction": Param("rolling friction coefficient mu_r: M_max = mu_r R* fn",
                          low=0.0, sample=(0.0, 0.5), unit="-"),
    }
    state_fields = {
        "rolling_rotation": StateField(
            "float64", 0.0, sample=(-0.01, 0.01),
            description="theta0, relative rotation of the rolling spring since the contact closed (rad)"),
        "rolling_plastic": StateField("bool", False, values=(False, True),
                                      description="rolling resistance fully mobilised (plastic)"),
        "rolling_sign": StateField("float64", 1.0, values=(-1.0, 1.0),
                                   description="sign of the rolling while plastic"),
    }

    # --- per-contact constants ---------------------------------------------------------
    def effective_radius(self, ctx) -> np.ndarray:
        """R* = r_i r_j / (r_i + r_j) of the natural radii (m,) (r_i on a wall)."""
        return self.bodies(ctx).effective_radius(ctx.contacts.geometry)

    def rolling_stiffness(self, ctx) -> np.ndarray:
        """k_r = k_roll R*^2 (m,), kN m / rad."""
        return self.param(ctx, "stiffness") * self.effective_radius(ctx) ** 2

    def limit(self, ctx, normal) -> np.ndarray:
        """M_max = mu_r R* fn0 (m,), fn0 the start-of-step compressive normal force."""
        return self.param(ctx, "friction") * self.effective_radius(ctx) * normal.compressive0

    @staticmethod
    def rotation_increment(ctx, d) -> np.ndarray:
        """theta = (D_i3 - D_j3) / l of local increments d (m, 8)."""
        return (d[:, 2] - d[:, 6]) / ctx.discs.length

    def _masks(self, ctx, normal):
        plastic = ctx.contacts.state["rolling_plastic"]
        return normal.closed & ~plastic, normal.closed & plastic

    # --- the stage's hooks --------------------------------------------------------------
    def start_step(self, ctx, inputs):
        ctx.contacts.state["rolling_plastic"] &= inputs.normal.closed

    def blocks(self, ctx, inputs=LawInputs()):
        c, normal, length = ctx.contacts, inputs.normal, ctx.discs.length
        elastic, plastic = self._masks(ctx, normal)
        kr = np.where(elastic, self.rolling_stiffness(ctx), 0.0)
        moment = kr * c.state["rolling_rotation"] + np.where(
            plastic, c.state["rolling_sign"] * self.limit(ctx, normal), 0.0)
        k = np.zeros((c.count, 8, 8))
        kl = kr / (length * length)
        k[:, 2, 2] = k[:, 6, 6] = kl
        k[:, 2, 6] = k[:, 6, 2] = -kl
        f = np.zeros((c.count, 8))
        f[:, 2] = -moment / length
        f[:, 6] = moment / length
        return k, f

    def energy(self, ctx, d, inputs=LawInputs()):
        c, normal = ctx.contacts, inputs.normal
        elastic, plastic = self._masks(ctx, normal)
        theta = self.rotation_increment(ctx, d)
        total = c.state["rolling_rotation"] + theta
        return (np.where(elastic, 0.5 * self.rolling_stiffness(ctx) * total * total, 0.0)
                + np.where(plastic, c.state["rolling_sign"] * self.limit(ctx, normal) * theta, 0.0))

    def judge(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        theta = self.rotation_increment(ctx, d)
        total = c.state["rolling_rotation"] + theta
        exceeds = self.rolling_stiffness(ctx) * np.abs(total) > self.limit(ctx, normal)
        plastic, sign, changed = elastic_plastic_judge(
            normal.closed, c.locked, c.state["rolling_plastic"].copy(), c.state["rolling_sign"].copy(),
            exceeds, total, theta, history=True)
        c.state["rolling_plastic"] = plastic
        c.state["rolling_sign"] = sign
        return changed

    def commit(self, ctx, d, inputs):
        c, normal = ctx.contacts, inputs.normal
        elastic, plastic = self._masks(ctx, normal)
        bound = self.limit(ctx, normal) / self.rolling_stiffness(ctx)
        total = c.state["rolling_rotation"] + self.rotation_increment(ctx, d)
        # (an elastic spring the open-close iteration left above its cap is kept at the cap)
        c.state["rolling_rotation"] = np.where(elastic, np.clip(total, -bound, bound),
                                               np.where(plastic, c.state["rolling_sign"] * bound, 0.0))

    def stored_energy(self, ctx):
        theta0 = ctx.contacts.state.committed["rolling_rotation"]
        return 0.5 * self.rolling_stiffness(ctx) * theta0 * theta0

    def report(self, ctx):
        st = ctx.contacts.state.committed
        return {"rolling_plastic": st["rolling_plastic"],
                "rolling_moment": -self.rolling_stiffness(ctx) * st["rolling_rotation"]}
