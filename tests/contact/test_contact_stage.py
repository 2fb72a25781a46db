"""The contact stage is the one owner of a step's contact work (ddaframe/contact/stage.py):
the normal law's closing rule is the only one, the laws run in slot order and are given
what they depend on as arguments, their state fields are theirs alone, and the Model is
composed from the registry without naming terms (ddaframe/composition.py)."""
import numpy as np
import pytest

from ddaframe import Model
from ddaframe.errors import SceneError
from ddaframe.terms import NormalContact, ShearLaw, StateField, Support, Phase, Term, register, registry
from ddaframe.terms.contact_terms import CLOSE_TOLERANCE

from conftest import pile_scene as _pile


def pile_scene(law="shear_contact", normal_law="normal_contact"):
    scene = _pile(shear_law=law, steps=20)
    scene["contact"]["normal"]["law"] = normal_law
    return scene


def test_a_plugin_normal_law_with_its_own_closing_rule_is_not_overridden():
    """Before the stage owned the step, it re-applied the built-in closing rule at every
    step start, silently overriding a plugin's. A law that never closes at the start of a
    step must see its own rule: the step starts with no closed contact although some
    pairs overlap (the built-in rule would close them)."""
    with registry.isolated():
        @register
        class LateClosing(NormalContact):
            """Closes only on a trial solution. Pi K F as normal_contact."""
            name = "late_closing_for_test"

            def start_step(self, ctx, inputs):
                ctx.contacts.state["closed"] = False

        m = Model.from_dict(pile_scene(normal_law="late_closing_for_test"))
        m.step(5)
        assert m.last_stats.closed > 0          # the open-close iteration closes them
        saved = m.state_dict()
        ctx = m.context()
        contacts = m.contact_stage.begin_step(ctx)
        g = contacts.geometry
        assert np.count_nonzero(g.dn0 > CLOSE_TOLERANCE * g.distance) > 0
        assert not contacts.state["closed"].any() and not m.contact_stage.closed.any()
        m.load_state_dict(saved)


def test_laws_run_in_slot_order_and_the_tangential_law_is_given_the_normal_response():
    calls = []

    with registry.isolated():
        @register
        class Recording(ShearLaw):
            """Step-only stick spring. Pi = ks/2 ds^2, K = ks G^T G, F = 0."""
            name = "recording_for_test"
            contact_frame = True

            def frame_blocks(self, ctx, inputs):
                calls.append(("blocks", inputs.normal is not None))
                return self.stick_frame(ctx, inputs.normal), np.zeros((ctx.contacts.count, 2))

            def energy(self, ctx, d, inputs):
                return self.stick_energy(ctx, d, inputs.normal)

            def judge(self, ctx, d, inputs):
                # the response the stage hands over is that of the normal law's judgement
                # of this very trial solution
                dn = ctx.contacts.geometry.dn0 + ctx.contacts.normal_increment(d)
                expected = dn > CLOSE_TOLERANCE * ctx.contacts.geometry.distance
                expected |= ctx.contacts.locked & inputs.normal.closed
                calls.append(("judge", bool(np.array_equal(inputs.normal.closed, expected))))
                return super().judge(ctx, d, inputs)

        m = Model.from_dict(pile_scene(law="recording_for_test"))
        assert [law.slot for law in m.contact_laws] == ["normal", "shear"]
        m.step(5)
    assert calls and all(ok for _, ok in calls)
    assert {kind for kind, _ in calls} == {"blocks", "judge"}


def test_two_laws_may_not_declare_the_same_state_field():
    with registry.isolated():
        @register
        class Clashing(ShearLaw):
            """Declares the normal law's field. Pi = 0, K = 0, F = 0."""
            name = "clashing_for_test"
            state_fields = {**ShearLaw.state_fields, "normal_force": StateField("float64", 0.0)}

        with pytest.raises(SceneError, match="normal_force.*declared by two laws"):
            Model.from_dict(pile_scene(law="clashing_for_test"))


def test_a_plugin_step_term_is_composed_from_the_scene_part_it_reads():
    """No edit of the Model: a disc term that reads "discs" is composed for every scene
    whose discs ask for it (here: scenes with a material named 'soft')."""
    with registry.isolated():
        @register
        class Uplift(Term):
            """A unit upward force on every disc. Pi = -D2, K = 0, F = (0, 1, 0, 0)."""
            name = "uplift_for_test"
            support = Support.DISC
            phase = Phase.STEP
            reads = "discs"

            @classmethod
            def from_scene(cls, scene, state):
                return cls() if "soft" in scene.materials.names else None

            def entities(self, ctx):
                return ctx.discs.all_discs

            def blocks(self, ctx):
                f = np.zeros((ctx.discs.count, 4))
                f[:, 1] = 1.0
                return None, f

            def energy(self, ctx, d):
                return -d[:, 1]

        m = Model.from_dict(pile_scene())
        assert "uplift_for_test" in m.active_terms
        assert m.active_terms.index("uplift_for_test") < m.active_terms.index("normal_contact")


def test_state_dict_round_trip_is_exact():
    """load_state_dict(state_dict()) then the same steps gives the same bits: the one
    serialisation holds everything a step reads."""
    m = Model.from_dict(pile_scene(law="cundall_strack"))
    m.step(8)
    saved = m.state_dict()
    m.step(12)
    first = (m.state.position.copy(), m.state.rate.copy(), m.contacts.shear_force.copy(), m.energy())
    m.load_state_dict(saved)
    assert m.step_count == 8
    m.step(12)
    second = (m.state.position, m.state.rate, m.contacts.shear_force, m.energy())
    for a, b in zip(first[:3], second[:3]):
        np.testing.assert_array_equal(a, b)
    assert first[3] == second[3]


def test_the_laws_other_outputs_are_columns_of_contacts_csv(tmp_path):
    """A law's report beyond the normal and shear forces (here a made-up 'overlap_squared')
    reaches model.contacts.outputs and contacts.csv; scenes of the built-in laws keep the
    six columns."""
    from ddaframe import output

    with registry.isolated():
        @register
        class Reporting(NormalContact):
            """normal_contact that also reports dn0^2. Pi K F as normal_contact."""
            name = "reporting_for_test"
            report_units = {"overlap_squared": "m^2"}

            def report(self, ctx):
                return {**super().report(ctx), "overlap_squared": ctx.contacts.geometry.dn0 ** 2}

        m = Model.from_dict(pile_scene(normal_law="reporting_for_test"))
        m.step(3)
        output.write_contacts(m, tmp_path / "contacts.csv")
        header, *rows = (tmp_path / "contacts.csv").read_text().splitlines()
        assert header.split(",")[-1] == "overlap_squared [m^2]"
        np.testing.assert_array_equal(m.contacts.outputs["overlap_squared"],
                                      m.contact_stage.current.geometry.dn0 ** 2)
        assert len(rows) == len(m.contacts)
    plain = Model.from_dict(pile_scene())
    plain.step(3)
    output.write_contacts(plain, tmp_path / "plain.csv")
    assert (tmp_path / "plain.csv").read_text().splitlines()[0].count(",") == 5


def test_per_material_pair_parameters_reach_each_contact_of_the_pair():
    """contact.pairs: the contacts between rock and soft take the pair's friction and
    stiffness, the others the slot's; the shear stiffness follows the pair's normal one
    where the scene gives no shear stiffness. Evaluated on arrays over the contacts."""
    scene = pile_scene()
    scene["contact"]["pairs"] = [{"materials": ["soft", "rock"], "normal": {"stiffness": 2.0e4},
                                  "shear": {"friction": 0.05}}]
    m = Model.from_dict(scene)
    m.step(5)
    ctx = m.context(m.contact_stage.current)
    g, mat = ctx.contacts.geometry, m.state.material
    names = m.scene.materials.names
    mixed = (mat[g.i] != mat[g.j]) & np.isin(mat[g.i], [names.index("rock"), names.index("soft")])
    assert mixed.any() and (~mixed).any()
    normal, shear = m.contact_laws
    np.testing.assert_array_equal(normal.param(ctx, "stiffness"), np.where(mixed, 2.0e4, 1.0e4))
    np.testing.assert_array_equal(shear.param(ctx, "friction"), np.where(mixed, 0.05, 0.5))
    np.testing.assert_array_equal(shear.param(ctx, "stiffness"), np.where(mixed, 2.0e4, 1.0e4))


def test_a_pair_value_for_every_contact_equals_the_same_value_for_the_law():
    """A glancing impact of a rock disc on a soft one: its one contact is of the pair, so
    overriding the pair's friction is the same run, bit for bit, as giving the law that
    friction (the per-contact values enter the same elementwise arithmetic). Needs the
    cundall_strack plugin installed (the README's test command)."""
    scene = {"time": {"dt": 1e-4, "steps": 2000},
             "materials": {"rock": {"density": 2.0, "young": 1e5, "poisson": 0.3},
                           "soft": {"density": 1.8, "young": 5e4, "poisson": 0.25}},
             "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "rock", "velocity": [1.0, 0.0]},
                       {"center": [1.05, 0.3], "radius": 0.5, "material": "soft"}],
             "contact": {"normal": {"stiffness": 1e4}, "shear": {"law": "cundall_strack", "friction": 0.5}}}
    by_pair = {**scene, "contact": {**scene["contact"], "pairs": [
        {"materials": ["rock", "soft"], "shear": {"friction": 0.2}}]}}
    by_law = {**scene, "contact": {**scene["contact"], "shear": {"law": "cundall_strack", "friction": 0.2}}}
    slipped = []
    a = Model.from_dict(by_pair).run(callback=lambda m: slipped.append(m.last_stats.slipping))
    b = Model.from_dict(by_law).run()
    assert max(slipped) > 0                      # the friction value matters here
    np.testing.assert_array_equal(a.state.position, b.state.position)
    np.testing.assert_array_equal(a.state.rate, b.state.rate)


@pytest.mark.parametrize("law", ["shear_contact", "coulomb_friction"])
def test_the_local_increments_are_gathered_only_for_a_law_that_reads_them(law):
    """The built-in laws read a solve's increments only through their contact-frame
    components, so the stage forms only those (``FrameOnly``); a run that gathers the
    (m, 8) increments all the same is the same to the bit."""
    lean = Model.from_dict(pile_scene(law))
    assert not lean.contact_stage.gathers_local
    full = Model.from_dict(pile_scene(law))
    full.contact_stage.gathers_local = True
    lean.step(20)
    full.step(20)
    assert lean.contact_stage.current.count > 0 and lean.last_stats.closed > 0
    for key in ("position", "rotation", "strain", "rate"):
        np.testing.assert_array_equal(getattr(lean.state, key), getattr(full.state, key))


def test_a_law_that_reads_the_increments_without_saying_so_gets_a_clear_error():
    with registry.isolated():
        @register
        class Rotating(NormalContact):
            """Reads the rotations of d (not declared). Pi K F as normal_contact."""
            name = "rotating_for_test"

            def judge(self, ctx, d, inputs):
                _ = d[:, 2]
                return super().judge(ctx, d, inputs)

        m = Model.from_dict(pile_scene(normal_law="rotating_for_test"))
        with pytest.raises(TypeError, match="reads_local_increments = True"):
            m.step(5)
        Rotating.reads_local_increments = True          # declared: gathered, and it runs
        Model.from_dict(pile_scene(normal_law="rotating_for_test")).step(5)
