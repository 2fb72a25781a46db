"""The shipped plugin (plugins/cundall_strack) through the public plugin paths.

Needs the plugin installed (pip install -e ./plugins/cundall_strack, part of the README's
test command): its scenes name the law cundall_strack, found through the entry point, and
one test imports its module ddaframe_cundall_strack in a new interpreter."""
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from ddaframe import Model, PluginError
from ddaframe.terms import get_term, register, registered_terms
from ddaframe.testing import check_term

PLUGIN_FILE = Path(__file__).resolve().parents[2] / "plugins" / "cundall_strack" / "ddaframe_cundall_strack.py"


def clamped_scene(law, dt=1e-3, steps=1000, load=2.0, ks=1e4):
    """A disc squeezed between two fixed discs and pushed sideways at its centre by `load`.

    The discs start at their static strains for the clamping force N (no transient):
    the middle disc eps = -N(1-nu)/(pi r E) (two rim loads), each wall
    eps = -N(1-nu)/(2 pi r E_w), and N = kp (overlap + r eps + r eps_w)."""
    r, over, kp, nu, e, ew = 0.5, 1e-3, 1e4, 0.3, 1e4, 1e6
    n = kp * over / (1 + kp * (1 - nu) / (np.pi * e) + kp * (1 - nu) / (2 * np.pi * ew))
    eps, eps_w = -n * (1 - nu) / (np.pi * r * e), -n * (1 - nu) / (2 * np.pi * r * ew)
    mat = {"density": 2.0, "young": e, "poisson": nu}
    fixed = {"density": 2.0, "young": ew, "poisson": nu}
    return {
        "time": {"dt": dt, "steps": steps},
        "materials": {"m": mat, "wall": fixed},
        "discs": [{"center": [0.0, 0.0], "radius": r, "material": "m", "strain": eps},
                  {"center": [0.0, -2 * r + over], "radius": r, "material": "wall", "group": "wall",
                   "strain": eps_w},
                  {"center": [0.0, 2 * r - over], "radius": r, "material": "wall", "group": "wall",
                   "strain": eps_w}],
        "contact": {"normal": {"stiffness": 1e4},
                    "shear": {"law": law, "friction": 0.5, "stiffness": ks}},
        "fixed_springs": [{"group": "wall", "stiffness": 1e8},
                          {"disc": 1, "stiffness": 1e8, "point": [0.25, -2 * r + over]},
                          {"disc": 2, "stiffness": 1e8, "point": [0.25, 2 * r - over]}],
        "point_loads": [{"disc": 0, "force": [load, 0.0]}],
    }


def test_history_spring_holds_a_static_load_that_the_step_spring_lets_creep():
    load, ks, dt = 2.0, 1e4, 1e-3
    static = load / (2 * ks)        # two contacts in parallel carry the load
    held = Model.from_dict(clamped_scene("cundall_strack", steps=1000)).run()
    crept = Model.from_dict(clamped_scene("coulomb_friction", steps=100)).run()
    # a suddenly applied load overshoots the static displacement by at most 2x
    assert abs(held.state.position[0, 0]) < 2 * static
    assert set(held.contacts.state) == {"stick"}
    # the step-only spring acts as a dashpot c = 2 ks dt: v(t) = F/c (1 - exp(-c t / m)),
    # 0.072 m/s at t = 0.1 s. The creep tilts the contact normals by x/(2r), whose normal
    # forces then push by 2 N x/(2r) ~ 2 % of the load at x = 4 mm: tolerance 5 %.
    c, mass, t = 2 * ks * dt, 2.0 * np.pi * 0.25, crept.time
    assert crept.state.position[0, 0] > 20 * static
    np.testing.assert_allclose(crept.state.velocity[0, 0], load / c * (1 - np.exp(-c * t / mass)), rtol=0.05)


def test_history_spring_slips_above_the_cap():
    # load above the friction capacity mu (N1 + N2): once slipping (after the spring has
    # reached the cap, a few steps) the disc accelerates at (F - cap)/m. N stays constant to
    # O(x^2/r) = 1e-5 relative over the 2 mm slid: tolerance 1 %.
    load, mu, dt = 10.0, 0.5, 1e-3
    m = Model.from_dict(clamped_scene("cundall_strack", load=load, steps=60))
    m.step(20)
    assert set(m.contacts.state) == {"slip"}
    v20 = m.state.velocity[0, 0]
    m.step(40)
    assert set(m.contacts.state) == {"slip"}
    cap = mu * m.contacts.normal_force.sum()
    assert cap < load
    mass = 2.0 * np.pi * 0.25
    np.testing.assert_allclose((m.state.velocity[0, 0] - v20) / (40 * dt), (load - cap) / mass, rtol=0.01)


def _sliding_contacts(s0_of_cap, ds_of_cap, fn0=10.0, fn=5.0, mu=0.5, ks=1e4):
    """cundall_strack on a chain of random discs, every contact closed and sliding with
    sign -1, its spring s0 = s0_of_cap * (the cap of fn0) / ks, judged at a trial normal
    force fn (fn0 + kn E.D: the cap shrinks to fn / fn0 of its size) and a shear increment
    ds = ds_of_cap * (the cap of fn0) / ks."""
    from ddaframe.terms import LawInputs, NormalResponse
    from ddaframe.testing import random_context
    law = get_term("cundall_strack")
    ctx = random_context(np.random.default_rng(3), law.state_fields)
    c = ctx.contacts
    m = c.count
    c.state["slipping"] = np.ones(m, dtype=bool)
    c.state["slip_sign"] = -np.ones(m)
    cap = mu * fn0 / ks
    c.state["tangential_displacement"] = np.full(m, s0_of_cap * cap)
    # a normal increment that takes the linearised normal force from fn0 to fn
    kn = 1e3
    normal = NormalResponse(np.ones(m, dtype=bool), np.full(m, fn0), np.full(m, kn))
    d = np.zeros((m, 8))
    g = c.geometry
    # d on disc i only: E_i . d_i = (fn - fn0) / kn along n, G_i . d_i = ds along t
    n, t = g.normal, np.column_stack([-g.normal[:, 1], g.normal[:, 0]])
    d[:, 0:2] = ((fn - fn0) / kn) * n + (ds_of_cap * cap) * t
    return law(friction=mu, stiffness=ks), ctx, LawInputs(normal=normal), d, cap * fn / fn0


def test_a_reversed_slide_under_a_shrunk_cap_slides_on():
    """The return mapping of the spring with history. A contact sliding with sign -1 at the
    cap of fn0 = 10 kN (s0 = -cap) reverses (ds > 0) while its normal force halves: where
    the reversal unloads the spring by less than the cap shrinks (|s0 + ds| still above
    the new cap) it slides on with sign -1 and commits its spring at the new cap; where
    it unloads by more, it sticks with s0 + ds. (Shi's rule "a slide stops when ds
    reverses" stuck the first kind above the cap; chattering between that and the cap
    test then locked it there, and the excess force was carried on: up to 8 times the cap
    in an audit run under shi.)"""
    law, ctx, inputs, d, new_cap = _sliding_contacts(-1.0, 0.25)     # |s0 + ds| = 0.75 cap > 0.5 cap
    assert not law.judge(ctx, d, inputs).any()
    np.testing.assert_array_equal(ctx.contacts.state["slipping"], True)
    np.testing.assert_array_equal(ctx.contacts.state["slip_sign"], -1.0)
    law.commit(ctx, d, inputs)
    np.testing.assert_allclose(ctx.contacts.state["tangential_displacement"], -new_cap, rtol=1e-12)

    law, ctx, inputs, d, new_cap = _sliding_contacts(-1.0, 0.75)     # |s0 + ds| = 0.25 cap < 0.5 cap
    assert law.judge(ctx, d, inputs).all()
    np.testing.assert_array_equal(ctx.contacts.state["slipping"], False)
    law.commit(ctx, d, inputs)
    np.testing.assert_allclose(ctx.contacts.state["tangential_displacement"], -0.25 * new_cap / 0.5, rtol=1e-9)


def test_a_stuck_spring_is_committed_within_the_cap():
    """A contact the open-close iteration leaves in stick above its cap (locked by
    chattering, or at the round cap) commits its spring at the cap, so that the excess is
    not carried into the next step."""
    law, ctx, inputs, d, new_cap = _sliding_contacts(-1.0, 0.25)
    ctx.contacts.state["slipping"] = np.zeros(ctx.contacts.count, dtype=bool)   # as a lock leaves it
    law.commit(ctx, d, inputs)
    np.testing.assert_allclose(ctx.contacts.state["tangential_displacement"], -new_cap, rtol=1e-12)


def test_the_harness_rejects_a_history_law_that_commits_above_its_cap():
    """The harness judges like the contact stage, with its lock: a law that ends a slide
    whenever ds reverses and commits its stuck spring as it is (cundall_strack before the
    return mapping) is caught committing a shear force above the friction limit."""
    from ddaframe.terms import registry

    base = get_term("cundall_strack")

    class ShiStop(base):
        """cundall_strack with Shi's slip stop and no clip. Pi K F as cundall_strack."""
        name = "shi_stop_for_test"
        history = False

        def commit(self, ctx, d, inputs):
            c = ctx.contacts
            super().commit(ctx, d, inputs)
            trial = self._s0(c) + c.shear_increment(d)
            stick = self._stick_mask(c, inputs.normal)
            c.state["tangential_displacement"] = np.where(stick, trial, c.state["tangential_displacement"])
            c.state["shear_force"] = -self.stiffness(ctx) * c.state["tangential_displacement"]

    with registry.isolated():
        register(ShiStop)
        caught = 0
        for seed in range(40):
            try:
                check_term(ShiStop, seed)
            except AssertionError as exc:
                assert "exceeds the friction limit" in str(exc)
                caught += 1
        # 81 of 200 seeds caught in the run that found it (the others settle within the cap)
        assert caught >= 5, caught
    for seed in range(40):
        check_term(base, seed)


@pytest.mark.parametrize("integrator", ["shi", "trapezoidal", "generalized_alpha", "central_difference"])
def test_no_stuck_contact_holds_more_than_its_friction_in_a_run(integrator):
    """Four spinning discs in oblique impacts (no gravity): after every step, no contact in
    stick carries a shear force above mu times its normal force (both the end-of-step
    forces of contacts.csv; the friction cap of these integrators is of the end force).
    Before the return mapping, 19 to 45 of these steps broke it, by up to 8 times."""
    import math
    discs = [{"center": [0.0, 0.0], "radius": 0.5, "material": "m", "velocity": [0.1, -0.05],
              "angular_velocity": 2.0}]
    for r, a, w in ((0.4, 0.0, -3.0), (0.3, 2.1, 1.5), (0.45, 4.2, 0.0)):
        dist = 0.5 + r + 0.03
        discs.append({"center": [dist * math.cos(a), dist * math.sin(a)], "radius": r, "material": "m",
                      "velocity": [-math.cos(a) + 0.6 * math.sin(a), -math.sin(a) - 0.6 * math.cos(a)],
                      "angular_velocity": w})
    mu = 0.5
    m = Model.from_dict({"time": {"dt": 2e-4, "steps": 600},
                         "materials": {"m": {"density": 2.0, "young": 1e4, "poisson": 0.3}},
                         "discs": discs, "integrator": integrator, "solver": "direct",
                         "contact": {"normal": {"stiffness": 1e4},
                                     "shear": {"law": "cundall_strack", "friction": mu, "stiffness": 1e4}}})
    stuck_steps, worst = 0, 0.0
    for _ in range(600):
        m.step()
        c = m.contacts
        stick = c.state == "stick"
        stuck_steps += bool(stick.any())
        # round-off: the cap is mu fn to 1e-12 relative (fn of 10 kN, forces of O(1 - 10))
        excess = np.abs(c.shear_force[stick]) - mu * c.normal_force[stick]
        worst = max(worst, float(np.max(excess / np.maximum(mu * c.normal_force[stick], 1e-300), initial=0.0)))
    assert stuck_steps > 100          # the run has contacts in stick to check
    assert worst <= 1e-9, worst


def test_plugin_is_found_through_the_entry_point():
    cls = get_term("cundall_strack")
    assert cls.origin.startswith("entry point")
    check_term(cls, 0)


@pytest.fixture(autouse=True)
def _isolated_registry():
    """The plugins a test loads (copies under other names) leave with it, so that the
    registry-wide tests (e.g. tests/docs/test_docs.py) see only the real terms in any order."""
    from ddaframe.terms import registry
    with registry.isolated():
        yield


def test_scene_plugins_key_loads_a_module_file(tmp_path):
    src = PLUGIN_FILE.read_text().replace('name = "cundall_strack"', 'name = "cundall_strack_copy"')
    path = tmp_path / "my_law.py"
    path.write_text(src)
    scene = clamped_scene("cundall_strack_copy", steps=5)
    scene["plugins"] = [str(path)]
    m = Model.from_dict(scene).run()
    assert "cundall_strack_copy" in m.active_terms
    assert registered_terms()["cundall_strack_copy"].origin == f"scene plugin {path}"


def test_scene_plugins_path_of_an_installed_plugin_is_accepted():
    # the file the entry point imports: plugins/cundall_strack/ itself after an editable
    # install, its copy in site-packages after a regular one (naming the repository's file
    # there would be a second, different file registering the same name)
    import importlib.util
    installed = importlib.util.find_spec(get_term("cundall_strack").__module__).origin
    scene = clamped_scene("cundall_strack", steps=2)
    scene["plugins"] = [installed]
    Model.from_dict(scene).run()


def test_conflicting_plugin_name_is_a_one_line_error(tmp_path):
    path = tmp_path / "clash.py"
    path.write_text(textwrap.dedent('''
        from ddaframe.terms import register
        from ddaframe.terms.contact_terms import NormalContact
        @register
        class Clash(NormalContact):
            """Pi K F"""
            name = "normal_contact"
    '''))
    scene = clamped_scene("cundall_strack", steps=1)
    scene["plugins"] = [str(path)]
    with pytest.raises(PluginError) as err:
        Model.from_dict(scene)
    assert "normal_contact" in str(err.value) and "\n" not in str(err.value)


def test_broken_plugin_module_is_a_one_line_error(tmp_path):
    path = tmp_path / "broken.py"
    path.write_text("raise RuntimeError('boom')\n")
    scene = clamped_scene("cundall_strack", steps=1)
    scene["plugins"] = [str(path)]
    with pytest.raises(PluginError, match="boom"):
        Model.from_dict(scene)


def test_plugin_author_runs_the_harness_from_the_command_line():
    code = ("from ddaframe.testing import check_term; import ddaframe_cundall_strack as p; "
            "[check_term(p.CundallStrack, s) for s in range(20)]; print('ok')")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr
