r"""Closed-form checks of the ``parallel_bond`` plugin: the scenes of
tests/plugins/test_parallel_bond.py, their closed forms, and the table of
docs/formulation.md (plugin ``parallel_bond``).

    python plugins/parallel_bond/closed_forms.py        # prints the table as Markdown

Two problems (units t, m, s, kN; discs of radius 0.5 m, density 2 t/m^3):

**(a) Two bonded discs pulled apart** by opposite point loads +-F at their centres. The bond
(A = 2 R_b = 1 m, kn_b = 1e6 kN/m^3, sigma_c = 1000 kPa) breaks in pure tension at
F_t = sigma_c A = 1000 kN. The discs are made effectively rigid (E = 1e11 kPa): their
uniform strain under the bond's rim force, F (1 - nu) / (2 pi r E) each, is then in
series with the bond with a compliance (1 - nu) / (pi E) = 2.2e-6 of the bond's 1 / (A kn_b),
and holds 2.2e-6 of the bond's energy; the bond's own stretch does not depend on it in
statics (its force is F whatever the discs do).

* *Holds* (F = 0.98 F_t): the relative mode m/2 x'' + c/2 x' + A kn_b x = F is damped
  critically by the discs' viscosity (c = eta pi r^2 = 4 sqrt(A kn_b m / 2)); once settled
  the bond's stretch -un = F / (A kn_b).
* *Breaks* (F = 1.02 F_t): the first step whose trial stretch exceeds sigma_c / kn_b. For
  rigid discs ``shi`` with viscosity is the exact recurrence
  (m/dt^2 + c/(2 dt) + A kn_b) D = m V0 / dt + F - A kn_b x0, V1 = 2 D / dt - V0 (the relative
  coordinate, mass m/2, damping c/2), whose first trial x0 + D above sigma_c / kn_b is the
  step of the break (``pair_break_step``).
* *After the break.* A parallel bond is massless: when it breaks its force vanishes and
  the energy it held, U_b = F^2 / (2 A kn_b), cannot go into the discs' motion; it leaves
  the energy balance (a brittle loss), together with the discs' strain energy
  F^2 (1 - nu) / (2 pi E), which their breathing takes and ``shi`` damps. The discs, at
  rest when it breaks, are then free under the loads: each accelerates at F / m, and
  ``shi`` is exact for a constant force (docs/formulation.md §9.1), so the separation speed
  is 2 F t / m exactly. The scene: the settled state of F1 = 0.98 F_t (above) carried to
  the same pair without viscosity under F2 = 1.1 F_t (``Model.load_state_dict``; the scene
  has no time functions); its first trial stretch exceeds the strength, so the bond breaks
  in the first step.
* *Compression*: the bond and the normal spring act in parallel, so the static approach
  is F / (kp + A kn_b) (tension: F / (A kn_b)).

**(b) A cantilever of N bonded discs** in a row (touching), disc 0 clamped by two springs
kf at (+-a, 0) from its centre, a downward load P at the tip disc's centre. The structure
is statically determinate: bond k (between discs k and k+1, contact point at
x_c = (2k + 1) r) carries the shear force P and the moment M_k = P x_k, x_k = r (2N - 2k - 3)
the lever from its contact point to the load. By the unit-load method the tip deflection
of rigid discs is the discrete sum

    delta = P [ sum_k x_k^2 / (kn_b I) + (N - 1) / (ks_b A) + 1 / (2 kf) + L^2 / (2 kf a^2) ],

rotational springs k_theta = kn_b I, shear springs ks_b A, the clamp's translation and
rotation (L = 2 r (N - 1) from disc 0's centre to the load). The discs' breathing does not
enter: no normal force acts on a bond (to first order) and neither shear nor moment
strains a disc. The static solution is one step of a huge dt (1e4 s): the inertia
2 M S / dt^2 then adds a relative stiffness of about 2 M delta / (P dt^2) < 1e-9. The short
beam is also time-stepped to rest with viscosity (``run_beam_settled``): that checks the
bonds' shear and rotation accumulated over many steps, in contact frames that turn with
the beam; its error is the geometric nonlinearity of the finite motion, second order in
the deflection angle (measured 0.82 (delta / L)^2). The root bond has the largest
bending stress M_0 R_b / I; it breaks at P_b = sigma_c I / (R_b x_0), every bond in shear
at P_s = tau_c A.
"""
from __future__ import annotations

import time
from pathlib import Path

import numpy as np

PLUGIN = Path(__file__).resolve().with_name("ddaframe_parallel_bond.py")

RADIUS, DENSITY, POISSON = 0.5, 2.0, 0.3
MASS = DENSITY * np.pi * RADIUS**2
KN_B, SIGMA_C = 1.0e6, 1.0e3                 # kN/m^3, kPa
CONTACT_KP = 1.0e6                           # normal_contact kp, kN/m

# (a) two discs
PAIR_YOUNG = 1.0e11                          # effectively rigid (see the docstring)
PAIR_KS_B, PAIR_TAU_C = 4.0e5, 1.0e6
PAIR_DT = 1.0e-3                             # omega dt = 1.13 for the relative mode
PAIR_AREA = 2.0 * RADIUS
PAIR_K = PAIR_AREA * KN_B                    # A kn_b
F_T = SIGMA_C * PAIR_AREA                    # tensile breaking force
#: critical damping of the relative mode: c/2 = 2 sqrt(A kn_b m / 2), c = eta pi r^2
PAIR_VISCOSITY = 4.0 * np.sqrt(PAIR_K * MASS / 2.0) / (np.pi * RADIUS**2)
HOLD, BREAK, RELEASE = 0.98, 1.02, 1.1       # F / F_t
SETTLE_STEPS, RELEASE_STEPS = 100, 20

# (b) cantilever
BEAM_YOUNG = 1.0e7
BEAM_KS_B = 1.0e5
BEAM_KF, BEAM_A = 1.0e9, 0.25                # clamp springs and their offset from disc 0's centre
BEAM_DT = 1.0e4                              # one static step
BEAMS = ((10, 1.0), (3, 0.6))                # (N, lambda)
#: the short beam time-stepped to rest: viscosity about critical for its first mode
SETTLE_VISCOSITY, SETTLE_DT, SETTLE_BEAM_STEPS = 240.0, 1.0e-3, 600


def _law(kn=KN_B, ks=PAIR_KS_B, sigma=SIGMA_C, tau=PAIR_TAU_C, lam=1.0) -> dict:
    return {"law": "parallel_bond",
            "parameters": {"normal_stiffness": kn, "shear_stiffness": ks, "tensile_strength": sigma,
                           "shear_strength": tau, "radius_multiplier": lam}}


def pair_scene(force: float, *, dt: float = PAIR_DT, steps: int = SETTLE_STEPS,
               viscosity: float = PAIR_VISCOSITY, young: float = PAIR_YOUNG,
               skin: float | None = None, law: dict | None = None) -> dict:
    """Two touching bonded discs on the x axis, loaded by -+force at their centres
    (force > 0 pulls them apart)."""
    scene = {
        "plugins": [str(PLUGIN)],
        "time": {"dt": dt, "steps": steps},
        "materials": {"m": {"density": DENSITY, "young": young, "poisson": POISSON,
                            "viscosity": viscosity}},
        "discs": [{"center": [0.0, 0.0], "radius": RADIUS, "material": "m"},
                  {"center": [2.0 * RADIUS, 0.0], "radius": RADIUS, "material": "m"}],
        "contact": {"normal": {"stiffness": CONTACT_KP}, "cohesion": law or _law()},
        "point_loads": [{"disc": 0, "force": [-force, 0.0]}, {"disc": 1, "force": [force, 0.0]}],
        "solver": "direct",
    }
    if skin is not None:
        scene["contact"]["detection"] = {"skin": skin}
    return scene


def beam_scene(n: int, load: float, *, lam: float = 1.0, dt: float = BEAM_DT, steps: int = 1,
               sigma: float = SIGMA_C, tau: float = SIGMA_C, young: float = BEAM_YOUNG) -> dict:
    """A cantilever of n touching bonded discs along x, disc 0 clamped by two springs at
    (-+BEAM_A, 0) from its centre, a downward ``load`` at the centre of disc n - 1."""
    return {
        "plugins": [str(PLUGIN)],
        "time": {"dt": dt, "steps": steps},
        "materials": {"m": {"density": DENSITY, "young": young, "poisson": POISSON}},
        "discs": [{"center": [2.0 * RADIUS * k, 0.0], "radius": RADIUS, "material": "m"}
                  for k in range(n)],
        "contact": {"normal": {"stiffness": CONTACT_KP},
                    "cohesion": _law(ks=BEAM_KS_B, sigma=sigma, tau=tau, lam=lam)},
        "fixed_springs": [{"disc": 0, "stiffness": BEAM_KF, "point": [-BEAM_A, 0.0]},
                          {"disc": 0, "stiffness": BEAM_KF, "point": [BEAM_A, 0.0]}],
        "point_loads": [{"disc": n - 1, "force": [0.0, -load]}],
    }


def bond_state(model) -> dict:
    """The committed bond fields (and pair keys) of the model's contact stage."""
    sd = model.contact_stage.state_dict()
    return {"keys": np.asarray(sd["keys"]), **{k: np.asarray(v) for k, v in sd["fields"].items()}}


# ------------------------------------------------------------------------ closed forms
def section(lam: float = 1.0) -> tuple[float, float, float]:
    """(R_b, A, I) of a bond between two discs of RADIUS."""
    rb = lam * RADIUS
    return rb, 2.0 * rb, 2.0 * rb**3 / 3.0


def pair_break_step(force: float, dt: float = PAIR_DT, viscosity: float = PAIR_VISCOSITY,
                    steps: int = 1000) -> tuple[int, float, float]:
    """The step of the break of the rigid pair under +-force from rest (shi, viscosity):
    (step, margin of its trial stretch over the breaking stretch, margin of the step
    before), margins relative to sigma_c / kn_b. The scalar recurrence of the relative
    coordinate (docstring); a reference, not a loop of the law."""
    m_r, c_r, x_t = MASS / 2.0, viscosity * np.pi * RADIUS**2 / 2.0, SIGMA_C / KN_B
    x = v = 0.0
    before = -1.0
    for n in range(1, steps + 1):
        d = (2.0 * m_r * v / dt + force - PAIR_K * x) / (2.0 * m_r / dt**2 + c_r / dt + PAIR_K)
        margin = (x + d - x_t) / x_t
        if margin > 0.0:
            return n, margin, before
        before = max(before, margin)
        v = 2.0 * d / dt - v
        x += d
    raise ValueError(f"no break within {steps} steps")


def pair_strain_energy(force: float, young: float = PAIR_YOUNG) -> float:
    """The two discs' strain energy under the bond's rim force: 2 pi r^2 E/(1-nu) eps^2 with
    eps = force (1 - nu) / (2 pi r E) (docs/formulation.md §9.2)."""
    return force**2 * (1.0 - POISSON) / (2.0 * np.pi * young)


def beam_tip_deflection(n: int, load: float, lam: float = 1.0) -> dict:
    """The cantilever's tip deflection and its parts (bending, shear, clamp)."""
    _, area, inertia = section(lam)
    levers = RADIUS * (2 * n - 2 * np.arange(n - 1) - 3)
    span = 2.0 * RADIUS * (n - 1)
    parts = {"bending": load * float(np.sum(levers**2)) / (KN_B * inertia),
             "shear": load * (n - 1) / (BEAM_KS_B * area),
             "clamp": load * (1.0 / (2 * BEAM_KF) + span**2 / (2 * BEAM_KF * BEAM_A**2))}
    return {"total": sum(parts.values()), **parts}


def beam_breaking_load(n: int, lam: float = 1.0, sigma: float = SIGMA_C) -> float:
    """P_b = sigma_c I / (R_b x_0): the root bond's bending stress reaches sigma_c."""
    rb, _, inertia = section(lam)
    return sigma * inertia / (rb * RADIUS * (2 * n - 3))


# ------------------------------------------------------------------------ the runs
def _model(scene):
    from ddaframe import Model
    return Model.from_dict(scene)


def run_pair_hold(frac: float = HOLD, steps: int = SETTLE_STEPS, **kw):
    """The pair under frac F_t, settled: (model, -un)."""
    model = _model(pair_scene(frac * F_T, steps=steps, **kw)).run()
    return model, -float(bond_state(model)["bond_normal_displacement"][0])


def run_pair_break(frac: float = BREAK, steps: int = SETTLE_STEPS):
    """The pair under frac F_t from rest: the step after which the bond is broken (None: held)."""
    model = _model(pair_scene(frac * F_T, steps=steps))
    broken = []
    model.run(callback=lambda m: broken.append(not bool(bond_state(m)["bonded"][0])))
    return next((k + 1 for k, b in enumerate(broken) if b), None)


def run_pair_release(steps: int = RELEASE_STEPS) -> dict:
    """The settled pair of HOLD F_t carried to RELEASE F_t without viscosity: the energy lost
    in the first step, whether the bond broke in it, the separation speed after ``steps``."""
    held, _ = run_pair_hold()
    model = _model(pair_scene(RELEASE * F_T, steps=steps, viscosity=0.0))
    model.load_state_dict(held.state_dict())
    before = model.energy()["total"]
    model.step(1)
    lost = before - model.energy()["total"]
    broke_first = not bool(bond_state(model)["bonded"][0])
    model.step(steps - 1)
    rate = model.state.rate
    return {"lost": lost, "broke_first": broke_first, "speed": float(rate[1, 0] - rate[0, 0]),
            "time": steps * PAIR_DT, "start_speed": float(held.state.rate[1, 0] - held.state.rate[0, 0])}


def run_pair_static(force: float) -> float:
    """One static step (dt = BEAM_DT) of the pair under +-force: un (approach, compression +)."""
    model = _model(pair_scene(force, dt=BEAM_DT, steps=1, viscosity=0.0))
    model.run()
    return float(bond_state(model)["bond_normal_displacement"][0])


def run_beam(n: int, load: float, **kw):
    """One static step of the cantilever: (model, tip deflection, bond state)."""
    model = _model(beam_scene(n, load, **kw)).run()
    return model, -float(model.state.position[n - 1, 1]), bond_state(model)


def run_beam_settled(n: int = BEAMS[1][0], lam: float = BEAMS[1][1], frac: float = 0.5,
                     viscosity: float = SETTLE_VISCOSITY, dt: float = SETTLE_DT,
                     steps: int = SETTLE_BEAM_STEPS):
    """The cantilever under frac P_b, time-stepped with viscosity until settled: (model,
    tip deflection, its closed form)."""
    load = frac * beam_breaking_load(n, lam)
    scene = beam_scene(n, load, lam=lam, dt=dt, steps=steps)
    scene["materials"]["m"]["viscosity"] = viscosity
    model = _model(scene).run()
    return model, -float(model.state.position[n - 1, 1]), beam_tip_deflection(n, load, lam)["total"]


def _row(quantity, value, reference, dt):
    err = abs(value - reference) / abs(reference) if reference else abs(value)
    return {"quantity": quantity, "value": value, "reference": reference, "error": err,
            "dt": dt, "order": None}


def table() -> list[dict]:
    rows = []
    _, stretch = run_pair_hold()
    rows.append(_row(f"pair: bond stretch at F = {HOLD} F_t, settled (m)", stretch,
                     HOLD * F_T / PAIR_K, PAIR_DT))
    rows.append(_row(f"pair: step of the break at F = {BREAK} F_t", float(run_pair_break()),
                     float(pair_break_step(BREAK * F_T)[0]), PAIR_DT))
    rel = run_pair_release()
    f1, f2 = HOLD * F_T, RELEASE * F_T
    rows.append(_row(f"pair: energy lost at the break, {HOLD} -> {RELEASE} F_t (kN m)", rel["lost"],
                     f1**2 / (2 * PAIR_K) + pair_strain_energy(f1), PAIR_DT))
    rows.append(_row(f"pair: separation speed {RELEASE_STEPS} steps after the break (m/s)",
                     rel["speed"], 2 * f2 * rel["time"] / MASS, PAIR_DT))
    force = 0.1 * F_T
    rows.append(_row("pair: static approach, compression (m)", run_pair_static(-force),
                     force / (CONTACT_KP + PAIR_K), BEAM_DT))
    rows.append(_row("pair: static stretch, tension (m)", -run_pair_static(force), force / PAIR_K, BEAM_DT))
    for n, lam in BEAMS:
        load = 0.5 * beam_breaking_load(n, lam)
        _, tip, _ = run_beam(n, load, lam=lam)
        rows.append(_row(f"cantilever N={n}, lambda={lam}: tip deflection (m)", tip,
                         beam_tip_deflection(n, load, lam)["total"], BEAM_DT))
    _, tip, ref = run_beam_settled()
    n, lam = BEAMS[1]
    rows.append(_row(f"cantilever N={n}, lambda={lam}: tip deflection settled in "
                     f"{SETTLE_BEAM_STEPS} steps with viscosity (m)", tip, ref, SETTLE_DT))
    n, lam = BEAMS[0]
    load = 0.99 * beam_breaking_load(n, lam)
    _, _, st = run_beam(n, load, lam=lam)
    rb, _, _ = section(lam)
    rows.append(_row(f"cantilever N={n}: root bending stress at 0.99 P_b (kPa)",
                     KN_B * abs(float(st["bond_rotation"][0])) * rb, 0.99 * SIGMA_C, BEAM_DT))
    return rows


def markdown(rows: list[dict]) -> str:
    from ddaframe.testing import markdown_table
    return markdown_table(rows)


if __name__ == "__main__":
    t0 = time.perf_counter()
    out = markdown(table())
    print(out)
    print(f"\n({time.perf_counter() - t0:.1f} s)")
