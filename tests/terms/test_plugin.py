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
from ddaframe.terms import get_term, registered_terms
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
