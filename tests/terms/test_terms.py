"""Registry-wide property tests: every registered term, plugins included, through the
public harness ddaframe.testing (see its docstring for the tolerances).

Needs hypothesis (the ``test`` extra). The property tests run on every term registered
when the module is collected: with plugins/cundall_strack installed (the README's test
command) that includes cundall_strack; test_registry_holds_builtins_and_plugin checks the
plugin either way, loading it from its file when its entry point is not installed."""
from importlib.metadata import entry_points

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from conftest import BUILTIN_TERMS, PLUGIN_FILE
from ddaframe.contact.geometry import contact_geometry
from ddaframe.state import displacement_matrix
from ddaframe.terms import Param, Support, Term, get_term, registered_terms
from ddaframe.terms.base import StateField
from ddaframe.terms.disc_terms import Elastic
from ddaframe.testing import check_all, check_term, random_discs

TERMS = sorted(registered_terms())


def test_check_all_runs_the_harness_on_every_registered_term():
    assert set(TERMS) <= set(check_all(1))   # later tests may register more (plugin copies)


def test_registry_holds_builtins_and_plugin():
    """The built-in terms and the shipped plugin's cundall_strack: found through its entry
    point when plugins/cundall_strack is installed (pip install -e ./plugins/cundall_strack),
    otherwise loaded from its file, as a scene's ``plugins:`` entry would load it."""
    from ddaframe.terms import registry
    installed = any(ep.name == "cundall_strack"
                    for ep in entry_points(group=registry.ENTRY_POINT_GROUP))
    with registry.isolated():                     # a plugin loaded here leaves with the test
        if installed:
            how = "through the entry point (plugins/cundall_strack is installed)"
        else:
            how = f"from its file {PLUGIN_FILE} (plugins/cundall_strack is not installed)"
            assert registry.load_plugin(str(PLUGIN_FILE)) == ["cundall_strack"], how
        print(f"cundall_strack found {how}")
        names = set(registered_terms())
        origin = get_term("cundall_strack").origin
    assert set(BUILTIN_TERMS) | {"cundall_strack"} <= names, how
    expected_origin = "entry point cundall_strack" if installed else f"scene plugin {PLUGIN_FILE}"
    assert origin.startswith(expected_origin), (origin, how)


@pytest.mark.parametrize("name", TERMS)
@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_term_properties(name, seed):
    check_term(get_term(name), seed)


@pytest.mark.parametrize("name", TERMS)
def test_term_metadata_and_docstring(name):
    cls = get_term(name)
    assert isinstance(cls.support, Support)
    assert cls.__doc__ and "K" in cls.__doc__ and "F" in cls.__doc__ and "Pi" in cls.__doc__, (
        f"{name}: the docstring must state the energy Pi, K and F")
    for key, spec in cls.parameters.items():
        assert isinstance(spec, Param) and spec.description
        assert spec.unit, f"{name}.{key}: a parameter declares its unit ('-' for a number without one)"


class _WrongSignElastic(Elastic):
    """Elastic with the paper's printed + sign of F4 (eq. 9 as printed). Pi K F."""
    name = "wrong_sign_elastic_for_test"

    def blocks(self, ctx):
        k, f = super().blocks(ctx)
        return k, -f


class _WrongK44Elastic(Elastic):
    """Elastic with the printed K44 = pi r^2/l 2E/(1-nu). Pi K F."""
    name = "wrong_k44_elastic_for_test"

    def blocks(self, ctx):
        k, f = super().blocks(ctx)
        k = k.copy()
        k[:, 3, 3] *= ctx.length
        return k, f


@pytest.mark.parametrize("cls", [_WrongSignElastic, _WrongK44Elastic])
def test_harness_rejects_the_printed_elastic_blocks(cls):
    # the harness must be able to fail: the paper's printed eq. 9 does not pass it
    with pytest.raises(AssertionError):
        for seed in range(5):
            check_term(cls, seed)


def test_harness_rejects_a_report_output_without_a_unit():
    """contacts.csv names each column's unit: a law whose report() gives an output it
    declares no unit for fails the harness (the same law with the unit passes)."""
    from ddaframe.terms.contact_terms import NormalContact

    class Reporting(NormalContact):
        """normal_contact that also reports its closed state as a count. Pi K F."""
        name = "reporting_without_unit_for_test"

        def report(self, ctx):
            return {**super().report(ctx), "closed_count": ctx.contacts.state["closed"].astype(float)}

    with pytest.raises(AssertionError, match="closed_count.*without a unit"):
        check_term(Reporting, 0)

    class Declared(Reporting):
        """The same with the unit. Pi K F."""
        name = "reporting_with_unit_for_test"
        report_units = {"closed_count": "-"}

    check_term(Declared, 0)


def test_a_term_cannot_declare_a_non_symmetric_k():
    """The skew coupling below passes the energy checks (they see only K's symmetric part)
    and the solvers would take it; a term that declares symmetric = False is refused by
    the registry and by the harness, and the same skew K without the declaration fails
    the symmetry check."""
    from ddaframe.errors import PluginError
    from ddaframe.terms import register, registry
    from ddaframe.terms.contact_terms import NormalContact

    class Skew(NormalContact):
        """normal_contact with a skew normal-shear coupling in C. Pi K F as normal_contact."""
        name = "skew_for_test"

        def add_frame_blocks(self, ctx, inputs, c, f):
            out = super().add_frame_blocks(ctx, inputs, c, f)
            k = 0.7 * self.param(ctx, "stiffness") * ctx.contacts.state["closed"]
            c[:, 0, 1] += k
            c[:, 1, 0] -= k
            return out

    with pytest.raises(AssertionError, match="K not symmetric"):
        check_term(Skew, 0)

    class Declared(Skew):
        """The same, declared non-symmetric. Pi K F as normal_contact."""
        name = "skew_declared_for_test"
        symmetric = False

    with pytest.raises(AssertionError, match="declares symmetric = False"):
        check_term(Declared, 0)
    with registry.isolated(), pytest.raises(PluginError, match="declares symmetric = False; allowed: True"):
        register(Declared)


def _quadratic_law(name: str, k0: np.ndarray, f0: np.ndarray, loads=None, **flags):
    """A contact law of energy Pi = -f0.D + 1/2 D.k0.D on every contact (8 local unknowns):
    its K and F are those of its energy, so the harness's energy checks pass, and the one
    property ``k0``, ``f0`` or ``loads`` breaks is the only check that can fail."""
    from ddaframe.terms.contact_terms import NormalContact

    class Quadratic(NormalContact):
        """Pi = -f0.D + 1/2 D.k0.D. Pi K F."""

        def blocks(self, ctx, inputs):
            m = ctx.contacts.count
            return np.broadcast_to(k0, (m, 8, 8)).copy(), np.broadcast_to(f0, (m, 8)).copy()

        def energy(self, ctx, d, inputs):
            return -d @ f0 + 0.5 * np.einsum("ni,ij,nj->n", d, k0, d)

        def loads(self, ctx, inputs):
            return np.broadcast_to(f0 if loads is None else loads, (ctx.contacts.count, 8)).copy()

        def commit(self, ctx, d, inputs):
            super().commit(ctx, d, inputs)
            self.committed = d

        def stored_energy(self, ctx):             # its energy at the committed increments
            return self.energy(ctx, self.committed, None)

    Quadratic.name = name
    Quadratic.objective = False         # (normal_contact's is True)
    Quadratic.reads_local_increments = True     # (its energy reads d itself)
    for key, value in flags.items():
        setattr(Quadratic, key, value)
    return Quadratic


def _unit(*entries):
    v = np.zeros(8)
    for index, value in entries:
        v[index] = value
    return v


@pytest.mark.parametrize("case, k0, f0, loads, flags, message", [
    # a force on disc i alone (no reaction on j)
    ("unbalanced", np.zeros((8, 8)), _unit((0, 2.0)), None, {}, "contact forces do not balance"),
    # a spring from disc i's x translation to the ground
    ("tethered", np.outer(_unit((0, 1.0)), _unit((0, 1.0))) * 3.0, np.zeros(8), None, {},
     r"K does not annihilate a uniform translation"),
    # a spring on disc i's rotation, declared objective
    ("turning", np.outer(_unit((2, 1.0)), _unit((2, 1.0))) * 3.0, np.zeros(8), None, {"objective": True},
     "rigid motion changes the energy"),
    # a negative spring between the discs' x translations, declared positive semidefinite
    ("negative", -3.0 * np.outer(_unit((0, 1.0), (4, -1.0)), _unit((0, 1.0), (4, -1.0))), np.zeros(8), None,
     {}, "K is not positive semidefinite"),
    # balanced forces, but loads() (the stage's start forces) gives none of them
    ("forgetful", np.zeros((8, 8)), _unit((0, 2.0), (4, -2.0)), np.zeros(8), {},
     r"loads\(\) differs from the F of blocks\(\)"),
])
def test_the_harness_catches_each_broken_property(case, k0, f0, loads, flags, message):
    """Each law has its K and F from its energy and breaks one property; the harness names
    that one (an earlier test's one-sided law tripped the energy check instead, so a
    harness without the balance, translation, objectivity, definiteness or loads checks
    passed the suite). The same law without the fault passes every check."""
    law = _quadratic_law(f"{case}_for_test", k0, f0, loads, **flags)
    with pytest.raises(AssertionError, match=message):
        check_term(law, 1)
    fine = _quadratic_law(f"{case}_fixed_for_test", np.zeros((8, 8)), np.zeros(8), **flags)
    check_term(fine, 1)


def test_the_harness_catches_unbalanced_start_forces():
    """``start_loads`` (a law's force in the start state, from which a0 is formed; by
    default its F) must be an (m, 8) pair of opposite forces: a law whose start force
    pushes one disc only is named."""
    def one_sided(self, ctx, inputs):
        return np.broadcast_to(_unit((0, 1.0)), (ctx.contacts.count, 8)).copy()

    law = _quadratic_law("one_sided_start_for_test", np.zeros((8, 8)), np.zeros(8), start_loads=one_sided)
    with pytest.raises(AssertionError, match=r"start forces \(start_loads\(\)\) do not balance"):
        check_term(law, 1)


class _Tie(Term):
    """Each disc's centre tied to the origin by a spring k.
    Pi = k/2 (|x + D_xy|^2 - |x|^2), K = k on (u, v), F = -k x; stored: k/2 |x|^2."""
    name = "tie_for_harness_test"
    support = Support.DISC
    diagonal = True
    stored_energy_key = "spring"
    parameters = {"stiffness": Param("spring k", low=0.0, sample=(1.0, 100.0), unit="kN/m")}

    def entities(self, ctx):
        return ctx.discs.all_discs

    def diagonal_blocks(self, ctx):
        n, k = ctx.discs.count, self.params["stiffness"]
        kd, f = np.zeros((n, 4)), np.zeros((n, 4))
        kd[:, :2] = k
        f[:, :2] = -k * ctx.discs.position
        return kd, f

    def energy(self, ctx, d):
        x = ctx.discs.position
        return 0.5 * self.params["stiffness"] * np.sum((x + d[:, :2]) ** 2 - x ** 2, axis=1)

    def stored_energy(self, ctx):
        return 0.5 * self.params["stiffness"] * np.sum(ctx.discs.position ** 2, axis=1)


class _TieWithoutHalf(_Tie):
    """_Tie whose stored energy lacks its 1/2 (as a hand-written stored_energy may): the
    ledger's total then drifts while the motion is right. Pi K F as _Tie."""
    name = "tie_without_half_for_test"

    def stored_energy(self, ctx):
        return 2.0 * super().stored_energy(ctx)


class _Ramp(Term):
    """A body force growing in time, m a t along x, that does not declare varies_in_time:
    the start acceleration and the work of the load then take its end value.
    Pi = -m a t D1, K = 0, F = (m a t, 0, 0, 0)."""
    name = "ramp_undeclared_for_test"
    support = Support.DISC

    def entities(self, ctx):
        return ctx.discs.all_discs

    def blocks(self, ctx):
        f = np.zeros((ctx.discs.count, 4))
        f[:, 0] = ctx.discs.mass_diagonal()[:, 0] * 2.0 * ctx.time
        return None, f

    def energy(self, ctx, d):
        return -np.sum(self.blocks(ctx)[1] * d, axis=1)


def test_the_harness_checks_a_disc_terms_stored_energy_and_time_declaration():
    """A disc term's stored energy must be the potential of its load (its change along a
    move of the state, -F . D), and a load that changes with ctx.time must say so; both
    passed the harness before (its checks were of one evaluation only). The correct tie
    passes every seed; fixed_spring, whose strain column of T used the current offset
    where the strain's additive update moves a point by its natural one, failed the first
    (0.5 % off in that column at strains of 1 %) and was fixed with it."""
    for seed in range(8):
        check_term(_Tie, seed)
    with pytest.raises(AssertionError, match="stored_energy is not the potential of its load"):
        check_term(_TieWithoutHalf, 1)
    with pytest.raises(AssertionError, match="F changes with ctx.time .* does not declare varies_in_time"):
        check_term(_Ramp, 1)


def test_the_harness_names_a_pair_term_it_cannot_check():
    """A term on pairs of discs that is not a contact law (a spring between two named
    discs) was run through the contact laws' calls and stopped with a TypeError of its
    blocks() signature; it is named instead."""
    class PairSpring(Term):
        """A spring between discs 0 and 1. Pi = 0, K = 0, F = 0."""
        name = "pair_spring_for_test"
        support = Support.PAIR

    with pytest.raises(TypeError, match="pair_spring_for_test: check_term takes a term on pairs of discs for a contact law"):
        check_term(PairSpring, 0)


def test_the_harness_refuses_a_judgement_that_never_settles():
    """A law whose judge reports a change at every round, lock or not, is refused (the
    harness returned without checking its commit, so such a law passed)."""
    from ddaframe.terms.contact_terms import NormalContact

    class Restless(NormalContact):
        """normal_contact whose judgement never settles. Pi K F as normal_contact."""
        name = "restless_for_test"

        def judge(self, ctx, d, inputs):
            super().judge(ctx, d, inputs)
            return np.ones(ctx.contacts.count, dtype=bool)

    with pytest.raises(AssertionError, match="still changes states after 10 rounds"):
        check_term(Restless, 1)


def test_mass_matrix_is_the_integral_of_TtT():
    """S = integral of T^T T over the disc (eq. 17), by polar Gauss quadrature."""
    rng = np.random.default_rng(3)
    s = random_discs(rng, 3)
    xg, wg = np.polynomial.legendre.leggauss(12)
    rr = 0.5 * (xg + 1)            # on [0, 1]
    wr = 0.5 * wg
    th = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    for k in range(s.count):
        r = s.radius[k]
        R, TH = np.meshgrid(rr * r, th, indexing="ij")
        off = np.stack([(R * np.cos(TH)).ravel(), (R * np.sin(TH)).ravel()], axis=1)
        t = displacement_matrix(off, s.length)
        w = (wr[:, None] * r * R * (2 * np.pi / th.size)).ravel()
        integral = np.einsum("q,qai,qaj->ij", w, t, t)
        expected = s.mass_diagonal()[k] / s.density[k]
        # quadrature is exact for these polynomials (degree <= 3 in r, trig in theta)
        np.testing.assert_allclose(integral, np.diag(expected), rtol=1e-12, atol=1e-14 * expected.max())


def test_contact_vectors_linearise_the_geometry():
    """E and G are the derivatives of the penetration and of the shear displacement of the
    contact point: checked against the exact geometry of slightly moved discs."""
    rng = np.random.default_rng(5)
    s = random_discs(rng, 5)
    i, j = np.arange(4), np.arange(1, 5)
    g = contact_geometry(s.position, s.radius, s.strain, s.length, i, j)
    d = rng.normal(0, 1, (s.count, 4))
    for h in (1e-4, 1e-5):
        dd = h * d
        pos = s.position + dd[:, :2]
        strain = s.strain + dd[:, 3] / s.length
        g1 = contact_geometry(pos, s.radius, strain, s.length, i, j)
        local = np.concatenate([dd[i], dd[j]], axis=1)
        lin = np.einsum("mi,mi->m", g.E, local)
        # second-order remainder: |dn(h) - dn0 - E.D h| = O(h^2 |D|^2 / L)
        np.testing.assert_allclose(g1.dn0 - g.dn0, lin, rtol=0, atol=50 * h * h)
    # shear: relative tangential displacement of the two contact points, first order
    h = 1e-6
    dd = h * d
    t = np.stack([-g.normal[:, 1], g.normal[:, 0]], axis=1)
    dphi = dd[:, 2] / s.length
    # lever arms from each centre to the contact point at the middle of the overlap
    lever = np.stack([s.current_radius[i] - 0.5 * g.dn0, s.current_radius[j] - 0.5 * g.dn0], axis=1)
    ui = dd[i, :2] + dphi[i, None] * lever[:, 0, None] * t
    uj = dd[j, :2] - dphi[j, None] * lever[:, 1, None] * t
    exact = np.sum((ui - uj) * t, axis=1)
    local = np.concatenate([dd[i], dd[j]], axis=1)
    np.testing.assert_allclose(np.einsum("mi,mi->m", g.G, local), exact, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(lever.sum(axis=1), g.distance, rtol=1e-14)


def _normal_contact_variant(name: str, **methods):
    """normal_contact with some methods replaced (a law registered for one test)."""
    from ddaframe.terms.contact_terms import NormalContact
    return type(name, (NormalContact,), {"__doc__": "normal_contact variant. Pi K F as normal_contact.",
                                         "name": name, **methods})


def test_the_harness_catches_a_commit_that_writes_the_committed_state_in_place():
    """A law that updates ``state.committed`` in place corrupts the state dicts that share it
    (a step cut or an in-memory restart then returns to a changed state); it passed."""
    from ddaframe.terms.contact_terms import NormalContact

    def commit(self, ctx, d, inputs):
        NormalContact.commit(self, ctx, d, inputs)
        ctx.contacts.state.committed["normal_force"][:] = 0.0

    with pytest.raises(AssertionError, match="writes the committed state in place"):
        check_term(_normal_contact_variant("in_place_for_test", commit=commit), 1)


def test_the_harness_catches_a_report_that_is_not_finite():
    from ddaframe.terms.contact_terms import NormalContact

    def report(self, ctx):
        out = dict(NormalContact.report(self, ctx))
        out["normal_force"] = np.full(ctx.contacts.count, np.nan)
        return out

    with pytest.raises(AssertionError, match=r"report\(\)\['normal_force'\] is not finite"):
        check_term(_normal_contact_variant("nan_report_for_test", report=report), 1)


def test_a_dissipative_law_is_not_held_to_stored_energy_equal_to_its_energy():
    """A dashpot's energy includes a dissipated part, so its stored energy is less: a law
    that declares ``dissipative`` passes the commit check (every dissipative normal law
    failed it); without the declaration the harness says what to declare. (Only the commit
    check is run: this law's extra energy term has no blocks.)"""
    from ddaframe.terms.contact_terms import NormalContact
    from ddaframe.testing import _check_judge_and_commit, random_context, random_inputs, random_term

    def energy(self, ctx, d, inputs):
        return NormalContact.energy(self, ctx, d, inputs) + 0.5 * ctx.contacts.normal_increment(d) ** 2

    def commit_check(law):
        rng = np.random.default_rng(1)
        ctx = random_context(rng, law.state_fields)
        _check_judge_and_commit(law, random_term(law, rng, ctx), ctx, random_inputs(rng, ctx.contacts), rng)

    with pytest.raises(AssertionError, match="declares dissipative = True"):
        commit_check(_normal_contact_variant("undeclared_dashpot_for_test", energy=energy))
    commit_check(_normal_contact_variant("declared_dashpot_for_test", energy=energy, dissipative=True))


_BAD_DECLARATIONS = {
    # (attributes of a normal_contact subclass, the message): each was registered, then
    # tripped the harness or a scene with a traceback or a value of the wrong type
    "no docstring": ({"__doc__": None}, "has no docstring"),
    "unknown slot": ({"slot": "friction"}, "declares slot 'friction'; allowed: normal, damping"),
    "parameters a list": ({"parameters": ["k"]}, "parameters is a list"),
    "a parameter not a Param": ({"parameters": {"k": 1.0}}, "parameter 'k' is 1.0; allowed: Param"),
    "a parameter name with a space": ({"parameters": {"k k": Param("k", default=1.0, low=0.0)}},
                                      "parameter 'k k' is not an identifier"),
    "bounds reversed": ({"parameters": {"k": Param("k", default=1.0, low=5.0, high=1.0)}},
                        "low 5.0 is above high 1.0"),
    "a sample outside the bounds": ({"parameters": {"k": Param("k", default=1.0, low=0.0, high=2.0,
                                                              sample=(1.0, 3.0))}},
                                    r"sample range \(1.0, 3.0\) is not within"),
    "a default outside the bounds": ({"parameters": {"k": Param("k", default=5.0, low=0.0, high=2.0)}},
                                     "default 5.0"),
    "a shape not a tuple": ({"parameters": {"k": Param("k", default=1.0, shape=2)}}, "shape 2"),
    "a slot key without its parameter": ({"parameters": {}}, r"takes 'stiffness' from its slot \(slot_keys\)"),
    "an integer state field": ({"state_fields": {"force_for_test": StateField("int64")}},
                               "has dtype 'int64'; allowed: bool, float64"),
    "a state field not a StateField": ({"state_fields": {"f_for_test": "banana"}}, "is 'banana'"),
}


@pytest.mark.parametrize("case", list(_BAD_DECLARATIONS))
def test_register_refuses_bad_declarations_in_one_line(case):
    from ddaframe.errors import PluginError
    from ddaframe.terms import register
    from ddaframe.terms.contact_terms import NormalContact
    attributes, message = _BAD_DECLARATIONS[case]
    body = {"__doc__": "normal_contact variant. Pi K F as normal_contact.", "name": "bad_declaration_for_test",
            **attributes}
    with pytest.raises(PluginError, match=message) as info:
        register(type("Bad", (NormalContact,), body))
    assert "\n" not in str(info.value) and "bad_declaration_for_test" in str(info.value)


def test_a_broken_installed_plugin_stops_only_the_scenes_that_use_it(monkeypatch):
    """An installed plugin whose import fails: the other terms load, a scene without its
    laws runs, one that names an unknown law is told of the broken plugin (one broken
    entry point stopped every scene, the bundled ones too)."""
    from importlib.metadata import EntryPoint

    import ddaframe.terms.registry as reg
    from conftest import small_scene
    from ddaframe import Model
    from ddaframe.errors import SceneError
    broken = EntryPoint(name="broken_for_test", value="no_such_module_for_test:Law", group=reg.ENTRY_POINT_GROUP)
    import importlib.metadata
    real = importlib.metadata.entry_points
    monkeypatch.setattr("importlib.metadata.entry_points",
                        lambda **kw: [broken] if kw.get("group") == reg.ENTRY_POINT_GROUP else real(**kw))
    monkeypatch.setattr(reg, "_entry_points_loaded", False)
    monkeypatch.setattr(reg, "_broken_entry_points", {})
    with reg.isolated():
        assert "normal_contact" in registered_terms()
        (line,) = reg.broken_entry_points()
        assert "entry point 'broken_for_test'" in line and "ModuleNotFoundError" in line
        Model.from_dict(small_scene()).run()
        scene = small_scene()
        scene["contact"]["normal"]["law"] = "law_of_the_broken_plugin"
        with pytest.raises(SceneError, match="an installed plugin did not load: entry point 'broken_for_test'"):
            Model.from_dict(scene)


def test_the_harness_tries_the_closed_bounds_of_the_parameters():
    """Every fourth seed (3, 7, ...) puts each parameter at a closed bound, an allowed value
    the sample range left out: a law that is NaN there fails (a restitution allowed to be 0
    gave NaN blocks, and the harness passed it). The other seeds draw as before."""
    from ddaframe.terms.contact_terms import NormalContact

    def energy(self, ctx, d, inputs):
        p = self.param(ctx, "softness")
        return NormalContact.energy(self, ctx, d, inputs) * (np.sqrt(p) / np.sqrt(p))     # NaN at p = 0

    law = _normal_contact_variant("nan_at_its_bound_for_test", energy=energy, parameters={
        **NormalContact.parameters,
        "softness": Param("a factor, 0 allowed", default=0.5, low=0.0, sample=(0.1, 1.0))})
    check_term(law, 0)
    with pytest.raises(AssertionError):
        with np.errstate(invalid="ignore"):
            check_term(law, 3)


def test_the_harness_catches_a_law_that_reads_the_increments_it_said_it_does_not():
    """``reads_local_increments = False`` tells the stage not to gather the (m, 8)
    increments; a law that reads them anyway passed the harness, which gave it a real
    array, and then stopped a run with a traceback naming only the flag."""
    from ddaframe.terms.contact_terms import NormalContact

    def judge(self, ctx, d, inputs):
        _ = d[:, 2]                                    # a rotation, outside the contact frame
        return NormalContact.judge(self, ctx, d, inputs)

    law = _normal_contact_variant("reads_d_for_test", judge=judge)
    assert law.reads_local_increments is False
    with pytest.raises(AssertionError, match="reads_d_for_test: declares reads_local_increments = False"):
        check_term(law, 1)
