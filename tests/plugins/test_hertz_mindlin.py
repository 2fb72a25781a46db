"""The hertz_mindlin plugin (plugins/hertz_mindlin): a nonlinear normal law solved by Newton,
and the harness checks that nonlinear laws brought (Taylor remainder, stored energy after
commit, the friction cap, energy conservation with the trapezoidal rule), each shown
failing on a deliberately wrong law. The plugin is loaded from its file."""
from pathlib import Path

import numpy as np
import pytest

from ddaframe import Model
from ddaframe.terms import HistoryShearLaw, get_term, load_plugin, register, registry
from ddaframe.testing import check_conservation, check_term

REPO = Path(__file__).resolve().parents[2]
PLUGIN = REPO / "plugins" / "hertz_mindlin" / "ddaframe_hertz_mindlin.py"


@pytest.fixture
def hertz_mindlin():
    with registry.isolated():
        load_plugin(str(PLUGIN))
        yield get_term("hertz"), get_term("mindlin")


def _closed_forms():
    import importlib.util
    spec = importlib.util.spec_from_file_location("hertz_closed_forms", PLUGIN.with_name("closed_forms.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", ["hertz", "mindlin"])
def test_the_harness_passes(hertz_mindlin, name):
    for seed in range(60):
        check_term(get_term(name), seed)


def test_the_taylor_test_rejects_a_wrong_tangent_and_a_wrong_gradient(hertz_mindlin):
    hertz, _ = hertz_mindlin

    class WrongTangent(hertz):
        """Hertz with kt 10 % too large. Pi K F as hertz."""
        name = "wrong_tangent_for_test"

        def frame_blocks(self, ctx, inputs=None):
            c, f = super().frame_blocks(ctx, inputs)
            return 1.1 * c, f

    class WrongGradient(hertz):
        """Hertz with F 1 % off. Pi K F as hertz."""
        name = "wrong_gradient_for_test"

        def frame_blocks(self, ctx, inputs=None):
            c, f = super().frame_blocks(ctx, inputs)
            return c, 1.01 * f

    with pytest.raises(AssertionError, match=r"slope 0\.\d+ < 2\.9|slope 1\.\d+ < 2\.9|slope 2\.0\d < 2\.9"):
        check_term(WrongTangent, 0)
    with pytest.raises(AssertionError, match=r"slope 1\.\d+ < 2\.9"):
        check_term(WrongGradient, 0)


def test_the_stored_energy_check_rejects_the_linear_springs_bookkeeping(hertz_mindlin):
    """The old failure: a Hertz law that kept the inherited stored energy fn^2 / (2 kp) of the
    linear spring reported an energy 46 % off during contact."""
    hertz, _ = hertz_mindlin

    class LinearBookkeeping(hertz):
        """Hertz with the linear spring's stored energy fn delta / 2. Pi K F as hertz."""
        name = "linear_bookkeeping_for_test"

        def stored_energy(self, ctx):
            return 1.25 * super().stored_energy(ctx)      # fn delta / 2 instead of 2/5 fn delta

    with pytest.raises(AssertionError, match="stored energy after commit"):
        for seed in range(5):
            check_term(LinearBookkeeping, seed)


def test_the_friction_cap_check_rejects_an_uncapped_history_spring():
    with registry.isolated():
        @register
        class Uncapped(HistoryShearLaw):
            """A history spring that forgets the cap on commit. Pi K F as cundall_strack."""
            name = "uncapped_for_test"

            def commit(self, ctx, d, inputs):
                c = ctx.contacts
                s = self._s0(c) + c.shear_increment(d)
                c.state["tangential_displacement"] = s
                c.state["shear_force"] = -self.stiffness(ctx) * s

        with pytest.raises(AssertionError, match="exceeds the friction limit"):
            for seed in range(20):
                check_term(Uncapped, seed)


def test_impact_duration_converges_at_second_order_to_the_power_law_closed_form(hertz_mindlin):
    cf = _closed_forms()
    tc, delta_max, _ = cf.closed_form()
    # the study of closed_forms.py: errors 5.24e-5, 1.32e-5, 3.32e-6 at dt 4e-4, 2e-4, 1e-4
    # (order 1.99); the error at 1e-4 is C dt^2 with C = 332 s^-2, +-20 % allowed
    errors = [(cf.run(dt, "trapezoidal")["tc"] - tc) / tc for dt in (2e-4, 1e-4)]
    order = np.log(errors[0] / errors[1]) / np.log(2.0)
    assert order >= 1.9
    assert abs(errors[1]) <= 1.2 * 332 * 1e-4**2
    # shi, the paper's scheme, is first order on the same impact (order 1.03 measured)
    shi = [(cf.run(dt, "shi")["tc"] - tc) / tc for dt in (2e-4, 1e-4)]
    assert 0.9 <= np.log(shi[0] / shi[1]) / np.log(2.0) <= 1.1


def test_energy_is_conserved_to_the_trapezoidal_bound(hertz_mindlin):
    measured = check_conservation(get_term("hertz"), {"parameters": {"coefficient": 2.0e4}}, 1e-4,
                                  plugins=[str(PLUGIN)])
    # measured |e - 1| = 6e-9, far inside the bound (6.1e-5 at dt 1e-4)
    assert abs(measured["restitution"] - 1.0) <= measured["bound"]
    check_conservation(get_term("normal_contact"), {"stiffness": 1.0e4}, 1e-4)


def test_the_conservation_check_rejects_a_law_that_gains_energy():
    """A spring 20 % stiffer while the discs separate than while they approach, declared
    non-dissipative: it gives back more than it took (restitution about 1.1)."""
    from ddaframe.terms import NormalContact

    with registry.isolated():
        @register
        class Gaining(NormalContact):
            """kp while approaching, 1.2 kp while separating. Pi K F as normal_contact."""
            name = "gaining_for_test"

            def _factor(self, ctx):
                g, rate = ctx.contacts.geometry, ctx.discs.rate
                approach = np.einsum("mk,mk->m", rate[g.i, :2] - rate[g.j, :2], g.normal)
                return np.where(approach < 0.0, 1.2, 1.0)

            def frame_blocks(self, ctx, inputs=None):
                c, f = super().frame_blocks(ctx, inputs)
                k = self._factor(ctx)
                return c * k[:, None, None], f * k[:, None]

        with pytest.raises(AssertionError, match="beyond the trapezoidal bound"):
            check_conservation(Gaining, {"stiffness": 1.0e4}, 1e-4)


def test_newton_beats_freezing_the_law_at_the_start_of_the_step(hertz_mindlin):
    """What the old plugin guide prescribed (linearise at the start of the step and never
    again) gains energy with the trapezoidal rule; Newton does not. Measured at dt 1e-4:
    |e - 1| = 1.9e-6 frozen, 5.8e-9 with Newton; both inside the worst-case bound 6.1e-5."""
    hertz, _ = hertz_mindlin

    @register
    class Frozen(hertz):
        """Hertz linearised at the start of the step only. Pi K F as hertz."""
        name = "frozen_hertz_for_test"
        nonlinear = False

    parameters = {"parameters": {"coefficient": 2.0e4}}
    frozen = check_conservation(Frozen, parameters, 1e-4, plugins=[str(PLUGIN)])
    newton = check_conservation(hertz, parameters, 1e-4, plugins=[str(PLUGIN)])
    assert frozen["restitution"] > 1.0                       # it gains energy
    assert abs(frozen["restitution"] - 1) > 30 * abs(newton["restitution"] - 1)   # ratio 300 measured


def _pressed_pair(dt=2e-3):
    """Two Hertz discs overlapping at rest at the start, at a large dt: the kinematic
    predictor is poor, so the step needs Newton iterations."""
    return {"plugins": [str(PLUGIN)], "time": {"dt": dt, "steps": 20},
            "materials": {"m": {"density": 2.0, "young": 1.0e10, "poisson": 0.3}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"},
                      {"center": [0.99, 0.0], "radius": 0.5, "material": "m"}],
            "contact": {"normal": {"law": "hertz", "parameters": {"coefficient": 2.0e4}}},
            "integrator": "trapezoidal", "health": {"max_initial_overlap": None}}


def test_newton_iterates_converges_and_is_counted_apart_from_open_close_rounds(hertz_mindlin):
    m = Model.from_dict(_pressed_pair())
    newton = rounds = 0
    for _ in range(20):
        m.step()
        newton += m.last_stats.newton_iterations
        rounds += m.last_stats.contact_iterations
    assert newton > 0                     # 16 measured
    assert rounds == 20                   # one open-close round a step: no flips from Newton
    # converged: the gradient of the total energy at the accepted increments is tiny
    # (the last step's Newton check passed, else the step would have stopped)
    # capped at one iteration with a tolerance near round-off (and exact solves), a step
    # needs a second iteration (measured: step 16): the cap stops the run cleanly
    scene = _pressed_pair()
    scene["contact"]["newton"] = {"max_iterations": 1, "tolerance": 1e-14}
    scene["solver"] = {"name": "direct", "tolerance": 1e-15}
    from ddaframe.errors import HealthStop
    with pytest.raises(HealthStop, match="Newton did not converge"):
        Model.from_dict(scene).run()


def test_linear_scenes_never_iterate_newton():
    from conftest import pile_scene
    m = Model.from_dict(pile_scene(steps=30))
    assert not m.contact_stage.nonlinear
    for _ in range(30):
        m.step()
        assert m.last_stats.newton_iterations == 0
