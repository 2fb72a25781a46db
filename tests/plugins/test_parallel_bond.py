"""The ``parallel_bond`` plugin (plugins/parallel_bond/): the property harness, its closed
forms (plugins/parallel_bond/closed_forms.py, derived in its docstring and in
docs/formulation.md, plugin ``parallel_bond``), creation and breaking of bonds, and the bond
state through checkpoints, resume and Verlet-list rebuilds."""
from __future__ import annotations

import importlib.util
import shutil

import numpy as np
import pytest

from conftest import REPO, run_cli_many
from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe.terms import get_term, registry
from ddaframe.testing import check_term

PLUGIN_DIR = REPO / "plugins" / "parallel_bond"
EXAMPLE = PLUGIN_DIR / "example.yaml"
_spec = importlib.util.spec_from_file_location("parallel_bond_closed_forms", PLUGIN_DIR / "closed_forms.py")
cf = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cf)


@pytest.fixture(autouse=True)
def _isolated_registry():
    """The plugin file, loaded by the scenes, leaves the registry with each test."""
    with registry.isolated():
        yield


def _law():
    registry.load_plugin(str(cf.PLUGIN))
    return get_term("parallel_bond")


# ------------------------------------------------------------------------ the harness
def test_harness_on_200_seeds():
    law = _law()
    for seed in range(200):
        check_term(law, seed)


def test_harness_rejects_a_wrong_sign_of_the_bond_moment():
    """The harness can fail on this law: F's rotation part with the wrong sign (the moment
    pushing the relative rotation further) is not the gradient of the energy."""
    law = _law()

    class WrongMoment(law):
        """Parallel bond with the moment's sign flipped in F. Pi K F."""
        name = "parallel_bond_wrong_moment_for_test"

        def blocks(self, ctx, inputs=None):
            k, f = super().blocks(ctx, inputs)
            f = f.copy()
            moment = self._rigidities(ctx)[2] * ctx.contacts.state["bond_rotation"] / ctx.length
            f[:, 2] += 2 * moment
            f[:, 6] -= 2 * moment
            return k, f

    with pytest.raises(AssertionError, match="F != -dPi/dD|Pi\\(D\\) != Pi\\(0\\)"):
        for seed in range(5):
            check_term(WrongMoment, seed)


# ------------------------------------------------------------------------ (a) two discs
def test_two_bonded_discs_hold_below_the_tensile_strength():
    """0.98 F_t: the critically damped pair settles (decay factor about 0.57 per step, 4e-25
    after 100 steps), so the bond's stretch is F/(A kn_b) to round-off of its 100-step sum."""
    model, stretch = cf.run_pair_hold()
    assert bool(cf.bond_state(model)["bonded"][0])
    assert stretch == pytest.approx(cf.HOLD * cf.F_T / cf.PAIR_K, rel=1e-10)


def test_two_bonded_discs_break_above_the_tensile_strength_at_the_predicted_step():
    """1.02 F_t from rest: the bond breaks in the first step whose trial stretch exceeds
    sigma_c / kn_b, the step of the rigid pair's exact shi recurrence. The discs' strain
    (compliance 2.2e-6 of the bond's) cannot move the break to another step: the trial
    stretches of that step and the step before are further than 1e-3 from the breaking one."""
    step, margin, before = cf.pair_break_step(cf.BREAK * cf.F_T)
    assert margin > 1e-3 and before < -1e-3
    assert step <= 10                           # "in the first steps"
    assert cf.run_pair_break() == step
    assert cf.run_pair_break(cf.HOLD) is None    # the same run at 0.98 F_t holds


def test_energy_released_at_the_break_and_the_separation_speed():
    """The settled pair of 0.98 F_t, loaded with 1.1 F_t and no viscosity, breaks in the first
    step. The bond is massless: the energy it held, F^2/(2 A kn_b), and the discs' strain
    energy leave the balance in that step (to the discs' breathing kinetic energy, which the
    stiff breathing keeps below 4/(omega_b dt)^2 = 4e-6 of the strain energy, itself 2e-6 of
    the bond's: 1e-11); then the loads alone drive the free discs, and shi is exact for a
    constant force, so the relative speed is 2 F t / m to round-off (plus the settled pair's
    residual speed, measured)."""
    rel = cf.run_pair_release()
    assert rel["broke_first"]
    f1, f2 = cf.HOLD * cf.F_T, cf.RELEASE * cf.F_T
    assert rel["lost"] == pytest.approx(f1**2 / (2 * cf.PAIR_K) + cf.pair_strain_energy(f1), rel=1e-9)
    assert abs(rel["start_speed"]) < 1e-12
    assert rel["speed"] == pytest.approx(2 * f2 * rel["time"] / cf.MASS, rel=1e-12)


def test_bond_and_normal_spring_act_in_parallel_in_compression_only():
    """One static step: a closed bonded contact has the normal stiffness kp + A kn_b, an open
    one (tension) A kn_b. Linear statics of rigid discs, so round-off only."""
    force = 0.1 * cf.F_T
    assert cf.run_pair_static(-force) == pytest.approx(force / (cf.CONTACT_KP + cf.PAIR_K), rel=1e-12)
    assert cf.run_pair_static(force) == pytest.approx(-force / cf.PAIR_K, rel=1e-12)


def test_the_predictor_does_not_break_bonds():
    """With omega dt = 20 (shi's stiff limit) the pair's velocity alternates in sign about
    +-2 F/(A kn_b dt) while its stretch stays within 4/(omega dt)^2 = 1 % of the static one.
    The kinematic predictor dt V0 would then predict three times the stretch and break a
    bond loaded to half its strength; only solved trial states may break it."""
    omega = np.sqrt(2 * cf.PAIR_K / cf.MASS)
    model = Model.from_dict(cf.pair_scene(0.5 * cf.F_T, dt=20 / omega, steps=40, viscosity=0.0))
    stretch = []
    model.run(callback=lambda m: stretch.append(-cf.bond_state(m)["bond_normal_displacement"][0]))
    assert bool(cf.bond_state(model)["bonded"][0])
    np.testing.assert_allclose(np.array(stretch[1:]) / (0.5 * cf.SIGMA_C / cf.KN_B), 1.0, atol=0.012)


def test_a_bond_made_at_an_overlap_keeps_its_force_when_the_normal_spring_opens():
    """Two rigid discs bonded at an overlap of 0.01 m (no friction, no damping) swing between
    compression, where the normal spring is closed beside the bond, and tension, where it is
    open and the bond acts alone. ``generalized_alpha`` takes an opening contact's start
    force out of a0 (§5.6); it took the bond's too, which acts on, and the pair gained
    energy at each opening: +10.5, +7.1 and +3.8 % over 0.5 s at dt 4e-4, 2e-4 and 1e-4
    (rho_infinity 0). The bond's force now stays (``ContactLaw.acts_open``): the scheme,
    dissipative, loses energy (measured -4.7e-2, -8.6e-3 and -1.7e-3), falling at about its
    second order."""
    def change(dt: float) -> float:
        m = Model.from_dict({
            "plugins": [str(cf.PLUGIN)], "time": {"dt": dt, "end": 0.5},
            "materials": {"m": {"density": 2.0, "young": 1e10, "poisson": 0.3, "rigid": True}},
            "discs": [{"center": [0, 0], "radius": 0.5, "material": "m"},
                      {"center": [0.99, 0], "radius": 0.5, "material": "m"}],
            "contact": {"normal": {"stiffness": 3e4},
                        "cohesion": {"law": "parallel_bond", "parameters": {
                            "normal_stiffness": 1e4, "shear_stiffness": 1e4,
                            "tensile_strength": 1e9, "shear_strength": 1e9}}},
            "integrator": "generalized_alpha", "solver": "direct",
            "health": {"max_energy_growth": None, "max_initial_overlap": None}})
        e0 = m.energy()["total"]
        m.run()
        return (m.energy()["total"] - e0) / e0
    changes = [change(dt) for dt in (4e-4, 2e-4, 1e-4)]
    assert all(c < 0 for c in changes)                  # no energy gained
    # the loss falls with dt at (about) the scheme's order: each halving at least 3 times
    # (2 ** 2 = 4 for second order; measured 5.5 and 5.2)
    assert changes[0] / changes[1] > 3 and changes[1] / changes[2] > 3


# ------------------------------------------------------------------------ (b) cantilever
@pytest.mark.parametrize("n, lam", cf.BEAMS)
def test_cantilever_tip_deflection(n, lam):
    """One static step (dt = 1e4 s) against the lattice's closed form (bending + shear +
    clamp). Tolerance: the inertia's relative stiffness 2 M delta / (P dt^2) (< 1e-9 for the
    10-disc beam, measured error 2.5e-10)."""
    load = 0.5 * cf.beam_breaking_load(n, lam)
    model, tip, state = cf.run_beam(n, load, lam=lam)
    ref = cf.beam_tip_deflection(n, load, lam)
    assert ref["shear"] > 0.01 * ref["total"]          # the shear springs are tested too
    assert tip == pytest.approx(ref["total"], rel=1e-8)
    assert state["bonded"].all()
    rb, _, inertia = cf.section(lam)
    levers = cf.RADIUS * (2 * n - 2 * np.arange(n - 1) - 3)
    np.testing.assert_allclose(cf.KN_B * inertia * np.abs(state["bond_rotation"]), load * levers, rtol=1e-8)


def test_cantilever_settles_to_the_closed_form_over_many_steps():
    """The short beam with viscosity (eta = 240, about critical for its first mode), 600
    steps of 1 ms: the bond's accumulated shear and rotation, in contact frames that turn
    with the beam, hold the closed-form deflection. Measured: the settled error is
    0.82 (delta/L)^2 (2.4e-8 at 0.05 P_b, 2.4e-6 at 0.5 P_b: the geometric nonlinearity of
    the finite motion, second order), settling leaves less than 1e-9 after 600 steps;
    tolerance 2 (delta/L)^2."""
    n = cf.BEAMS[1][0]
    model, tip, ref = cf.run_beam_settled()
    span = 2 * cf.RADIUS * (n - 1)
    err = abs(tip - ref) / ref
    assert err < 2 * (ref / span) ** 2
    assert cf.bond_state(model)["bonded"].all()


@pytest.mark.parametrize("direction", [-1.0, 1.0])
def test_the_root_bond_breaks_in_bending_above_its_strength(direction):
    """Static steps at 0.99 and 1.01 P_b (the stress is exact to 3e-10, table): below, every
    bond holds; above, exactly the root bond breaks (the others carry less moment). The
    step after the break is the detached beam's free flight (meaningless at this dt): only
    the bond states are read. Both load directions: the stress takes |M|."""
    n = cf.BEAMS[0][0]
    p_b = cf.beam_breaking_load(n)
    _, _, held = cf.run_beam(n, -direction * 0.99 * p_b)
    assert held["bonded"].all()
    _, _, broke = cf.run_beam(n, -direction * 1.01 * p_b)
    assert list(broke["bonded"]) == [False] + [True] * (n - 2)


def test_every_bond_breaks_in_shear_above_the_shear_strength():
    """Shear governs (tau_c = 10 kPa, sigma_c = 1e5 kPa): each bond carries the shear force P,
    so at 1.01 tau_c A all break in one step, at 0.99 none."""
    n, tau = cf.BEAMS[0][0], 10.0
    p_s = tau * cf.section()[1]
    _, _, held = cf.run_beam(n, 0.99 * p_s, sigma=1e5, tau=tau)
    assert held["bonded"].all()
    _, _, broke = cf.run_beam(n, 1.01 * p_s, sigma=1e5, tau=tau)
    assert not broke["bonded"].any()


# ------------------------------------------------------------------------ creation
def test_bonds_are_made_at_the_start_only_and_never_re_form():
    """A disc that starts 1 % of its radius away and closes later is not bonded; a broken
    pair pushed back together (the broken state carried to the same pair under compressive
    loads) closes under the normal law and stays unbonded."""
    scene = cf.pair_scene(0.0, steps=30, viscosity=0.0)
    scene["discs"].append({"center": [-2 * cf.RADIUS - 0.005, 0.0], "radius": cf.RADIUS,
                           "material": "m", "velocity": [1.0, 0.0]})
    model = Model.from_dict(scene)
    assert list(cf.bond_state(model)["keys"]) == [0 * 3 + 1, 0 * 3 + 2]     # pairs (0, 1), (0, 2)
    assert list(cf.bond_state(model)["bonded"]) == [True, False]
    force, bonded = [], []

    def record(m):
        c = m.contacts
        force.append(c.normal_force[(c.pairs[:, 0] == 0) & (c.pairs[:, 1] == 2)].sum())
        st = cf.bond_state(m)
        bonded.append(tuple(st["keys"][st["bonded"]]))
    model.run(callback=record)
    assert max(force) > 0                                       # (0, 2) closed: an impact
    assert set(bonded) == {(1,)}

    broken = Model.from_dict(cf.pair_scene(cf.BREAK * cf.F_T, steps=10)).run()
    assert not cf.bond_state(broken)["bonded"].any()
    back = Model.from_dict(cf.pair_scene(-0.5 * cf.F_T, steps=200))
    back.load_state_dict(broken.state_dict())
    back.run()
    assert back.contacts.normal_force[0] > 0                   # closed again
    assert not cf.bond_state(back)["bonded"].any()


def test_no_bond_is_made_in_the_second_half_of_a_cut_first_step():
    """The first step is cut in two (its increment is above health.max_displacement_ratio,
    its halves are not): a disc that starts 6e-3 m away, outside the bonding gap
    (gap = 0.01 of the radius, 5e-3 m), is within it at dt/2. Bonds are made at t = 0 only."""
    law = cf._law()
    law["parameters"]["gap"] = 0.01
    scene = cf.pair_scene(0.0, dt=4e-3, steps=1, viscosity=0.0, law=law)
    scene["discs"].append({"center": [-2 * cf.RADIUS - 6e-3, 0.0], "radius": cf.RADIUS,
                           "material": "m", "velocity": [1.0, 0.0]})
    scene["health"] = {"max_displacement_ratio": 6e-3, "step_cuts": 1}
    model = Model.from_dict(scene).run()
    assert model.last_stats.cuts == 1
    st = cf.bond_state(model)
    assert list(st["keys"]) == [1, 2] and list(st["bonded"]) == [True, False]


def test_the_explicit_scheme_breaks_bonds_at_commit():
    """central_difference judges the contacts before it applies K D, on the step's own
    increments: the bond acts in that step and breaks at its commit when over its
    strength. Undamped pair of soft discs (E = 1e7: the explicit limit is set by the
    breathing mode, omega_b dt = 1.07 < 2 at dt = 0.1 ms; the bond's omega dt = 0.11): a
    sudden 0.4 F_t stays below F_t (the dynamic peak is about 0.8 F_t), 1.02 F_t breaks
    within the first half period (28 steps)."""
    def run(frac):
        scene = cf.pair_scene(frac * cf.F_T, dt=1e-4, steps=40, viscosity=0.0, young=1e7)
        scene["integrator"] = "central_difference"
        model = Model.from_dict(scene)
        peak = []
        model.run(callback=lambda m: peak.append(-cf.bond_state(m)["bond_normal_displacement"][0]))
        return bool(cf.bond_state(model)["bonded"][0]), max(peak) * cf.KN_B / cf.SIGMA_C
    held, peak = run(0.4)
    assert held and 0.6 < peak < 1.0
    assert not run(1.02)[0]


@pytest.mark.parametrize("value", [0.5, 0.4])
def test_bond_walls_is_a_flag_of_0_or_1(value):
    """bond_walls took any number in [0, 1], 0.5 and up meaning 1: a value that is neither
    flag is now refused, naming the two (``Param.choices``)."""
    scene = _example()
    scene["contact"]["cohesion"]["parameters"]["bond_walls"] = value
    with pytest.raises(SceneError, match=rf"bond_walls: must be one of 0, 1; got {value}; allowed: 0 or 1"):
        Model.from_dict(scene)


def test_policy_paper_is_refused():
    scene = cf.pair_scene(0.5 * cf.F_T)
    scene["contact"]["detection"] = {"policy": "paper"}
    with pytest.raises(SceneError, match="parallel_bond.*open_close"):
        Model.from_dict(scene)


# ------------------------------------------------------------------------ state
def _example(**changes) -> dict:
    import yaml
    scene = yaml.safe_load(EXAMPLE.read_text())
    scene["plugins"] = [str(cf.PLUGIN)]
    for key, value in changes.items():
        scene[key] = value
    return scene


def _snapshot(model) -> dict:
    st = cf.bond_state(model)
    return {"position": model.state.position.copy(), "rate": model.state.rate.copy(),
            "rotation": model.state.rotation.copy(), **st}


def test_the_example_breaks_its_root_bond_at_step_91():
    """The example's documented behaviour (the sudden load's overshoot breaks the root bond)."""
    model = Model.from_dict(_example())
    broken = []
    model.run(callback=lambda m: broken.append(int((~cf.bond_state(m)["bonded"]).sum())))
    assert broken.index(1) + 1 == 91 and broken[-1] == 1


def test_state_dict_resume_is_bitwise():
    """Saved at step 60 (bonds loaded, none broken) and loaded into a new model of the same
    scene: the next 180 steps, with the root bond's break at 91, are the same bits."""
    straight = Model.from_dict(_example())
    straight.step(60)
    saved = straight.state_dict()
    straight.step(180)
    resumed = Model.from_dict(_example())
    resumed.load_state_dict(saved)
    resumed.step(180)
    a, b = _snapshot(straight), _snapshot(resumed)
    assert not a["bonded"][0] and a["bonded"][1:].all()
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert straight.energy() == resumed.energy()


def test_checkpoints_and_resume_through_the_cli(tmp_path):
    """``ddaframe run --checkpoint-every 60`` of the example, then ``ddaframe resume`` from
    its checkpoints of step 60 (before the break) and 120 (after it): the final state,
    contacts and history are those of the straight run, byte for byte."""
    straight = tmp_path / "straight"
    first = run_cli_many({"run": ("run", EXAMPLE, "--out", straight, "--checkpoint-every", "60",
                                  "--keep", "10", "--quiet")})["run"]
    assert first.returncode == 0, first.stderr
    jobs = {}
    for step in (60, 120):
        out = tmp_path / f"from_{step}"
        shutil.copytree(straight, out)
        for meta in (out / "checkpoints").glob("*.json"):
            if int(meta.stem.split("_")[1]) > step:
                meta.unlink()
                meta.with_suffix(".npz").unlink()
        jobs[step] = ("resume", out, "--quiet")
    for step, proc in run_cli_many(jobs).items():
        assert proc.returncode == 0, proc.stderr
        for name in ("final_state.csv", "contacts.csv", "history.csv"):
            resumed = (tmp_path / f"from_{step}" / name).read_bytes()
            assert resumed == (straight / name).read_bytes(), (step, name)


def test_verlet_rebuilds_every_step_keep_the_bonds():
    """skin 0 rebuilds the list at every step (the bonded pairs move to the new list by pair
    key): with a loose disc near the beam (listed by the default skin, not by skin 0) the
    candidate sets differ, and the bonds and the motion are the default's (to round-off: the
    extra listed pair is open and adds nothing)."""
    def run(skin):
        scene = _example()
        scene["point_loads"][0]["force"] = [0.0, -0.3 * cf.beam_breaking_load(6)]
        scene["discs"].append({"center": [2.5, 1.1], "radius": 0.5, "material": "rock"})
        scene["contact"]["detection"] = {"skin": skin} if skin is not None else {}
        model = Model.from_dict(scene)
        builds = model.contact_stage.verlet.builds
        counts = []
        model.run(120, callback=lambda m: counts.append(len(cf.bond_state(m)["keys"])))
        return model, model.contact_stage.verlet.builds - builds, counts

    rebuilt, builds, counts = run(0.0)
    default, default_builds, default_counts = run(None)
    assert builds == 120 and default_builds < 5
    assert max(counts) == 5 and max(default_counts) > 5
    a, b = _snapshot(rebuilt), _snapshot(default)
    assert a["bonded"].sum() == b["bonded"].sum() == 5
    assert np.array_equal(a["keys"][a["bonded"]], b["keys"][b["bonded"]])
    # the round-off bound of tests/step/test_kernels.py: 100 eps per step (measured: 0)
    bound = 120 * 100 * np.finfo(float).eps
    for key in ("position", "rate"):
        assert np.abs(a[key] - b[key]).max() <= bound * np.abs(b[key]).max(), key
    rot_a, rot_b = a["bond_rotation"][a["bonded"]], b["bond_rotation"][b["bonded"]]
    assert np.abs(rot_a - rot_b).max() <= bound * np.abs(rot_b).max()


def test_a_bonded_pair_stays_listed_however_far_it_stretches():
    """The law keeps its bonded pairs in the contact stage's pair list (``keep_listed``):
    with skin 0 the list distance is the search distance (1 % of the mean radius when slow),
    and a soft, unbreakable bond under a steady pull stretches to 4 %, beyond it; the bond
    is kept (before the stage kept such pairs, it was dropped at the next rebuild)."""
    law = cf._law(kn=1e3, sigma=1e9, tau=1e9)
    scene = cf.pair_scene(20.0, steps=200, skin=0.0, law=law,
                          viscosity=4 * np.sqrt(1e3 * cf.MASS / 2) / (np.pi * cf.RADIUS**2))
    model = Model.from_dict(scene)
    model.run()
    assert model.state.position[1, 0] - model.state.position[0, 0] - 1.0 > 0.015
    assert cf.bond_state(model)["bonded"].any()


def test_a_spinning_bonded_pair_keeps_its_bond_length():
    """Two bonded rigid discs (r 0.5, touching: L0 = 1) spinning about their centre at
    w = 3 rad/s for 1 s (`shi`, dt 1e-3, which damps the bond's oscillation about its
    stretched state). The bond must carry the centripetal force m w^2 L / 2 = 7.07 kN, a
    stretch of 7.07e-4 m at A kn_b = 1e4 kN/m. Measured: 6.88e-4 (the oscillation not
    quite damped out), within a tenth of the stretch; the bond's force and the pair's
    distance agree to 0.045 kN, the step's chord term A kn_b L (1 - cos w dt) = 0.045,
    bounded by twice that. The approach accumulated from E.D (before) compressed the bond
    by 45 kN while the pair drifted 5.2 mm apart."""
    w, kb, area, dt = 3.0, 1.0e4, 1.0, 1.0e-3
    scene = {"plugins": [str(cf.PLUGIN)], "integrator": "shi", "time": {"dt": dt, "end": 1.0},
             "materials": {"a": {"density": 2.0, "young": 1.0e9, "poisson": 0.3, "rigid": True}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "a", "velocity": [0.0, -0.5 * w],
                        "angular_velocity": w},
                       {"center": [1.0, 0.0], "radius": 0.5, "material": "a", "velocity": [0.0, 0.5 * w],
                        "angular_velocity": w}],
             "contact": {"normal": {"stiffness": 1.0e4},
                         "cohesion": {"law": "parallel_bond",
                                      "parameters": {"normal_stiffness": kb, "shear_stiffness": kb,
                                                     "tensile_strength": 1e12, "shear_strength": 1e12}}}}
    model = Model.from_dict(scene)
    gap = []

    def watch(m):
        length = float(np.linalg.norm(m.state.position[1] - m.state.position[0]))
        gap.append(m.contacts.outputs["bond_normal_force"][0] - kb * area * (1.0 - length))

    model.run(callback=watch)
    length = float(np.linalg.norm(model.state.position[1] - model.state.position[0]))
    mass = 2.0 * np.pi * 0.25
    stretch = mass * w * w * 0.5 / (kb * area)
    assert abs(length - 1.0 - stretch) <= 0.1 * stretch
    assert np.max(np.abs(gap)) <= 2.0 * kb * area * 1.0 * (1.0 - np.cos(w * dt))


@pytest.mark.parametrize("where", ["scene", "pair", "neither"])
def test_bond_walls_of_a_material_pair_bonds_its_wall_contacts(where):
    """A disc resting on a floor, pulled up by three times its weight: bonded to the floor
    (bond_walls 1 for the scene, or for the pair rock-steel only) it stays at rest within
    the bond's stretch (3 W / (A kn_b) = 4.6e-10 m); unbonded it lifts off (2 g for 0.05 s:
    2.5 cm). The pair's value was accepted and ignored (the flag was read for the scene)."""
    r, kn, g, rho = 0.5, 1e7, 9.81, 2.0
    weight = rho * np.pi * r * r * g
    params = {"normal_stiffness": 1e10, "shear_stiffness": 1e10, "tensile_strength": 1e12, "shear_strength": 1e12}
    if where == "scene":
        params["bond_walls"] = 1
    rest = r - weight / kn
    scene = {"plugins": [str(PLUGIN_DIR / "ddaframe_parallel_bond.py")],
             "time": {"dt": 1e-3, "steps": 50}, "gravity": [0, -g],
             "materials": {"rock": {"density": rho, "young": 1e9, "poisson": 0.3, "rigid": True},
                           "steel": {"density": 1, "young": 1e9, "poisson": 0.3}},
             "discs": [{"center": [0, rest], "radius": r, "material": "rock"}],
             "walls": [{"name": "floor", "points": [[-5, 0], [5, 0]], "material": "steel"}],
             "point_loads": [{"disc": 0, "force": [0, 3 * weight]}],
             "contact": {"normal": {"stiffness": kn}, "cohesion": {"law": "parallel_bond", "parameters": params},
                         "pairs": ([{"materials": ["rock", "steel"], "cohesion": {"bond_walls": 1}}]
                                   if where == "pair" else [])},
             "solver": "direct", "health": {"max_energy_growth": None}}
    y = Model.from_dict(scene).run().state.position[0, 1]
    if where == "neither":
        assert y - rest == pytest.approx(0.5 * 2 * g * 0.05**2, rel=0.05)
    else:
        assert abs(y - rest) < 1e-8
