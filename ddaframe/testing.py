"""Property checks that every registered term must pass; plugin authors run them on theirs.

    from ddaframe.testing import check_term
    check_term(MyLaw, seed=0)            # raises AssertionError with the failed property

``check_term`` builds a random scene from the term's declared metadata (its support,
parameters with their sampling ranges, and contact state fields), then checks:

* shapes of entities, K and F;
* K symmetric (every term's: K is the Hessian of its energy, and the solvers need it);
* energy consistency: each term is quadratic in D within a step, so for random D
  Pi(D) = Pi(0) - F.D + 1/2 D.K.D exactly (up to round-off), and a central difference
  of Pi at D = 0 equals -F (exact for a quadratic up to round-off);
* rigid translation and rotation leave the energy unchanged where ``objective``;
* action and reaction: pair terms exert no net force (sum of the translational parts of
  F is zero and K annihilates a uniform translation);
* K positive semidefinite where ``positive_semidefinite``.

Tolerances: all quantities are O(1) to O(1e4) sums of O(10) float64 products, so
round-off is below 1e-12 of the largest magnitude involved; the checks use 1e-9
relative to that magnitude, which no wrong block (an error of even one term of O(1e-6)
relative) passes.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from . import kernels
from .contact.contacts import Contacts, FrameOnly
from .contact.geometry import contact_geometry
from .contact.report import ContactReport
from .contact.state import ContactState
from .contact.topology import PairTopology
from .context import StepContext
from .state import DiscState, rigid_increment
from .terms.base import Support, Term
from .terms.contact_terms import LawInputs, NormalLaw, NormalResponse, ShearLaw

RTOL = 1e-9
EPS = float(np.finfo(float).eps)


def random_pairs(rng: np.random.Generator, n: int, draws: int) -> np.ndarray:
    """(m, 2) distinct pairs (a, b), a < b, of n discs from ``draws`` random draws: the
    candidate pairs of a random block pattern (``assembly.BlockPattern``)."""
    pairs = np.unique(np.sort(rng.integers(0, n, (draws, 2)), axis=1), axis=0)
    return pairs[pairs[:, 0] != pairs[:, 1]]


def random_discs(rng: np.random.Generator, n: int = 6, apart: float = 0.0) -> DiscState:
    """A chain of overlapping or nearly touching discs with random state and materials;
    ``apart``: no pair closer than this fraction of its radii to touching (gap or overlap)."""
    radius = rng.uniform(0.2, 1.0, n)
    strain = rng.uniform(-0.01, 0.01, n)
    cur = radius * (1 + strain)
    gaps = rng.uniform(-0.05, 0.02, n - 1)
    if apart:
        gaps = np.where(np.abs(gaps) < apart, np.copysign(apart, gaps) + gaps, gaps)
        if not np.any(gaps < 0):
            gaps[0] = -gaps[0]                 # at least one overlapping pair
    gaps = gaps * (cur[:-1] + cur[1:])
    angles = rng.uniform(-0.6, 0.6, n - 1)
    pos = np.zeros((n, 2))
    for k in range(1, n):   # set-up only, not a time step
        dist = cur[k - 1] + cur[k] + gaps[k - 1]
        pos[k] = pos[k - 1] + dist * np.array([np.cos(angles[k - 1]), np.sin(angles[k - 1])])
    pos += rng.uniform(-5, 5, 2)
    length = float(rng.uniform(0.1, 3.0))
    return DiscState(
        position=pos, radius=radius, rotation=rng.uniform(-np.pi, np.pi, n), strain=strain,
        rate=rng.normal(0, 1, (n, 4)), accel=rng.normal(0, 10, (n, 4)),
        density=rng.uniform(0.5, 3.0, n), young=rng.uniform(1e2, 1e5, n),
        poisson=rng.uniform(-0.9, 0.49, n), viscosity=rng.uniform(0.0, 5.0, n), length=length,
        material=np.zeros(n, dtype=np.int64), group=np.array([""] * n))


def random_contacts(rng: np.random.Generator, discs: DiscState, fields: dict) -> Contacts:
    """Contacts of a chain of discs with the state ``fields`` drawn at random."""
    n = discs.count
    i = np.arange(n - 1)
    j = i + 1
    geom = contact_geometry(discs.position, discs.radius, discs.strain, discs.length, i, j)
    state = ContactState(fields, geom.keys)
    for name, spec in state.fields.items():
        if spec.values is not None:
            state[name] = rng.choice(np.array(spec.values, dtype=spec.dtype), size=geom.count)
        elif np.issubdtype(np.dtype(spec.dtype), np.floating):
            state[name] = rng.uniform(*spec.sample, size=geom.count)
    if "closed" in state.fields:
        state["closed"][rng.integers(0, geom.count)] = True    # at least one active contact
    return Contacts(geom, state, PairTopology(n, i, j))


def random_inputs(rng: np.random.Generator, contacts: Contacts) -> LawInputs:
    """What the contact stage would hand a law after the normal law: a random linearised
    normal force fn0 + kn E.D on random closed contacts (at least one)."""
    closed = rng.integers(0, 2, contacts.count).astype(bool)
    closed[rng.integers(0, contacts.count)] = True
    kn = rng.uniform(1.0, 1e4, contacts.count) * closed
    return LawInputs(normal=NormalResponse(closed, kn * np.maximum(contacts.geometry.dn0, 0.0), kn))


def random_context(rng: np.random.Generator, fields: dict | None = None, n: int = 6,
                   apart: float = 0.0) -> StepContext:
    discs = random_discs(rng, n, apart)
    beta, gamma = [(0.5, 1.0), (0.25, 0.5)][int(rng.integers(0, 2))]
    ctx = StepContext(discs, dt=float(rng.uniform(1e-4, 1e-2)), beta=beta, gamma=gamma,
                      policy="open_close")
    ctx.contacts = random_contacts(rng, discs, fields or {})
    return ctx


#: every this many seeds of ``check_term`` put the parameters at their closed bounds
BOUND_SEEDS = 4


def random_term(cls: type[Term], rng: np.random.Generator, ctx: StepContext, at_bounds: bool = False) -> Term:
    """An instance of ``cls`` with parameters drawn from its declared sample ranges; with
    ``at_bounds``, each parameter with a closed finite bound at one of them (an allowed
    extreme: a law that gives NaN there fails)."""
    n_points = 4
    params = {}
    for key, spec in cls.parameters.items():
        lo, hi = spec.sample_range()
        shape = ((n_points,) if spec.per_entity and cls.support is Support.POINT else ()) + spec.shape
        if spec.choices is not None:         # (a flag: one of its values)
            params[key] = rng.choice(spec.choices, size=shape) if shape else float(rng.choice(spec.choices))
        else:
            params[key] = rng.uniform(lo, hi, size=shape) if shape else float(rng.uniform(lo, hi))
    if at_bounds:                          # every closed finite bound is an allowed value
        for key, spec in cls.parameters.items():
            bounds = [b for b, closed in ((spec.low, not spec.open_low), (spec.high, True))
                      if closed and np.isfinite(b)]
            if bounds and spec.choices is None:
                value = bounds[int(rng.integers(len(bounds)))]
                params[key] = np.full(np.shape(params[key]), value) if np.shape(params[key]) else float(value)
    if cls.support is Support.POINT:
        disc = rng.integers(0, ctx.discs.count, n_points)
        rr = ctx.discs.radius[disc] * rng.uniform(0, 1, n_points)
        th = rng.uniform(0, 2 * np.pi, n_points)
        offset = np.stack([rr * np.cos(th), rr * np.sin(th)], axis=1)
        return cls(disc, offset, **params)
    return cls(**params)


def _scale(*arrays) -> float:
    return max([float(np.max(np.abs(a))) if np.size(a) else 0.0 for a in arrays] + [1e-300])


def check_term(cls: type[Term], seed: int = 0) -> None:
    """Run every property check on ``cls`` for one random scene; AssertionError on failure.
    Every ``BOUND_SEEDS``-th seed (3, 7, ...) has the parameters at their closed bounds."""
    from .terms.contact_terms import ContactLaw
    if cls.support is Support.PAIR and not (isinstance(cls, type) and issubclass(cls, ContactLaw)):
        raise TypeError(f"{cls.name}: check_term takes a term on pairs of discs for a contact law "
                        f"(ContactLaw: judged, committed, given LawInputs); a pair term that is not "
                        f"one is not checked here (docs/plugin-guide.md, step 10)")
    rng = np.random.default_rng(seed)
    nonlinear = bool(getattr(cls, "nonlinear", False))
    # a nonlinear law's energy need not be smooth where discs just touch: keep its random
    # pairs 0.5 % of their radii (>= 2e-3 m) away from touching; its Taylor test moves a
    # contact by at most |E.e| h0 < 1.5 * 5e-4 m
    ctx = random_context(rng, cls.state_fields, apart=0.005 if nonlinear else 0.0)
    term = random_term(cls, rng, ctx, at_bounds=seed % BOUND_SEEDS == BOUND_SEEDS - 1)
    if nonlinear:          # linearised at a random trial state
        ctx.contacts.linearised_at = rng.normal(0.0, 1e-4, (ctx.contacts.count, 8))
        if "closed" in ctx.contacts.state.fields:      # an overlapping contact is closed
            ctx.contacts.state["closed"][int(np.argmax(ctx.contacts.geometry.dn0))] = True
    if cls.support is Support.PAIR:
        # a contact law is given what the laws before it provide (the normal law: nothing)
        inputs = LawInputs() if issubclass(cls, NormalLaw) else random_inputs(rng, ctx.contacts)
        blocks = lambda: term.blocks(ctx, inputs)           # noqa: E731
        energy = lambda d: term.energy(ctx, d, inputs)      # noqa: E731
    else:
        blocks, energy = (lambda: term.blocks(ctx)), (lambda d: term.energy(ctx, d))
    ents = term.entities(ctx)
    k, f = blocks()
    n_e, per = ents.shape
    m = 4 * per
    assert f.shape == (n_e, m), f"{cls.name}: F has shape {f.shape}, expected {(n_e, m)}"
    kk = np.zeros((n_e, m, m)) if k is None else k
    assert kk.shape == (n_e, m, m), f"{cls.name}: K has shape {kk.shape}, expected {(n_e, m, m)}"
    assert np.all(np.isfinite(kk)) and np.all(np.isfinite(f)), f"{cls.name}: non-finite K or F"

    assert cls.symmetric is True, (f"{cls.name}: declares symmetric = {cls.symmetric!r}; the step's solvers "
                                   f"need a symmetric K (the Hessian of the energy)")
    err = np.max(np.abs(kk - kk.transpose(0, 2, 1)), initial=0.0)
    assert err <= RTOL * _scale(kk), f"{cls.name}: K not symmetric (max asymmetry {err:.3e})"

    zero = np.zeros((n_e, m))
    e0 = energy(zero)
    assert e0.shape == (n_e,), f"{cls.name}: energy has shape {e0.shape}, expected {(n_e,)}"
    if nonlinear:
        _check_taylor(cls, energy, ctx.contacts.linearised_at, kk, f, rng)
    for _ in range(0 if nonlinear else 3):     # a quadratic energy: exact in K and F
        d = rng.normal(0, 1, (n_e, m)) * rng.choice([1e-3, 1e-1, 1.0])
        lin = np.einsum("ni,ni->n", f, d)
        quad = 0.5 * np.einsum("ni,nij,nj->n", d, kk, d)
        e = energy(d)
        err = np.max(np.abs(e - (e0 - lin + quad)))
        # the sums F.D and D.K.D round by about (m^2 eps) times the sums of their terms'
        # magnitudes, which exceed the results where the terms cancel (a contact-frame K
        # on a D mostly along the contact: (|d| / |E.d|)^2 times)
        terms = (np.einsum("ni,ni->n", np.abs(f), np.abs(d)),
                 0.5 * np.einsum("ni,nij,nj->n", np.abs(d), np.abs(kk), np.abs(d)))
        assert err <= RTOL * _scale(e, e0, lin, quad, *terms), (
            f"{cls.name}: Pi(D) != Pi(0) - F.D + 1/2 D.K.D (max error {err:.3e})")

    if not nonlinear:
        h = 1e-3
        grad = np.zeros((n_e, m))
        for a in range(m):      # finite differences over the m local unknowns (test code)
            step = np.zeros((n_e, m))
            step[:, a] = h
            grad[:, a] = (energy(step) - energy(-step)) / (2 * h)
        err = np.max(np.abs(grad + f))
        assert err <= 1e-7 * _scale(grad, f, e0 / h), f"{cls.name}: F != -dPi/dD at D = 0 (max error {err:.3e})"

    if cls.objective:
        for _ in range(2):
            rigid = rigid_increment(ctx.discs.position, ctx.length, rng.normal(0, 1, 2),
                                    float(rng.normal(0, 0.1)), pivot=rng.normal(0, 3, 2))
            d = rigid[ents].reshape(n_e, m)
            err = np.max(np.abs(energy(d) - e0))
            size = np.abs(f * d).sum(1) + np.einsum("ni,nij,nj->n", np.abs(d), np.abs(kk), np.abs(d))
            assert err <= RTOL * _scale(e0, size), (
                f"{cls.name}: rigid motion changes the energy (max change {err:.3e})")

    if cls.support is Support.PAIR:
        loads = term.loads(ctx, inputs)       # the stage's start forces: F without K
        err = np.max(np.abs(loads - f), initial=0.0)
        assert err <= RTOL * _scale(f), f"{cls.name}: loads() differs from the F of blocks() (max {err:.3e})"
        net = f[:, 0:2] + f[:, 4:6]
        assert np.max(np.abs(net)) <= RTOL * _scale(f), f"{cls.name}: contact forces do not balance"
        starts = term.start_loads(ctx, inputs)      # the start state's forces (a0)
        assert np.shape(starts) == f.shape and np.all(np.isfinite(starts)), (
            f"{cls.name}: start_loads() has shape {np.shape(starts)} or is not finite; allowed: a finite "
            f"(m, 8) array, the forces on the two discs in the start state")
        assert np.max(np.abs(starts[:, 0:2] + starts[:, 4:6]), initial=0.0) <= RTOL * _scale(starts), (
            f"{cls.name}: the start forces (start_loads()) do not balance")
        t = np.zeros((n_e, m))
        t[:, [0, 4]] = 1.0
        t2 = np.zeros((n_e, m))
        t2[:, [1, 5]] = 1.0
        for tr in (t, t2):
            res = np.einsum("nij,nj->ni", kk, tr)
            assert np.max(np.abs(res)) <= RTOL * _scale(kk), (
                f"{cls.name}: K does not annihilate a uniform translation (action != reaction)")

    if cls.positive_semidefinite:
        w = np.linalg.eigvalsh(0.5 * (kk + kk.transpose(0, 2, 1)))
        assert np.min(w, initial=0.0) >= -RTOL * _scale(kk), (
            f"{cls.name}: K is not positive semidefinite (eigenvalue {np.min(w):.3e})")

    if cls.support is Support.PAIR:
        _check_judge_and_commit(cls, term, ctx, inputs, rng)
    else:
        _check_state_forces(cls, term, ctx, f, ents, rng)


def _moved(ctx: StepContext, d: np.ndarray) -> StepContext:
    """``ctx`` with its discs moved by the increments d (n, 4): centres, rotations and
    strains (the scaled unknowns over the length scale), velocities as they were."""
    s, l = ctx.discs, ctx.discs.length
    discs = replace(s, position=s.position + d[:, :2], rotation=s.rotation + d[:, 2] / l,
                    strain=s.strain + d[:, 3] / l)
    return replace(ctx, discs=discs)


def _check_state_forces(cls, term, ctx, f, ents, rng) -> None:
    """A term on discs or points (not a contact law):
    * its stored energy (``stored_energy_key``, not ``dissipative``) is the potential of its
      load: moving the state by +-h D changes it by -2 h F . D, F at D = 0 (central
      difference, an error of O(h^2) from the geometry's curvature: h = 1e-5 of a unit D
      leaves 1e-9 relative; bound 1e-6 of the terms' sizes, and the round-off of the
      stored energy over h). A stored energy that is twice the energy (no 1/2) or of
      another state fails;
    * a term that does not declare ``varies_in_time``: its F is the same at another
      ``ctx.time`` (else the start acceleration and the work of its load take the wrong
      force)."""
    n_e, per = ents.shape
    if cls.stored_energy_key is not None and not cls.dissipative:
        h = 1e-5
        d = rng.normal(0.0, 1.0, (ctx.discs.count, 4))
        local = d[ents].reshape(n_e, 4 * per)
        up = float(np.sum(term.stored_energy(_moved(ctx, h * d))))
        down = float(np.sum(term.stored_energy(_moved(ctx, -h * d))))
        change, expected = up - down, -2.0 * h * float(np.sum(f * local))
        stored = float(np.sum(np.abs(term.stored_energy(ctx))))
        bound = 1e-6 * max(abs(expected), 2.0 * h * float(np.sum(np.abs(f * local)))) + 1e3 * EPS * stored
        assert abs(change - expected) <= bound, (
            f"{cls.name}: stored_energy is not the potential of its load F (its change along a move D "
            f"of the state is {change:.6e}, -2 h F.D is {expected:.6e})")
    if not cls.varies_in_time:
        later = replace(ctx, time=ctx.time + float(rng.uniform(0.1, 10.0)))
        f2 = term.blocks(later)[1]
        err = np.max(np.abs(f2 - f), initial=0.0)
        assert err <= RTOL * _scale(f), (
            f"{cls.name}: F changes with ctx.time (max {err:.3e}) but the term does not declare "
            f"varies_in_time = True")


def _check_judge_and_commit(cls, term, ctx, inputs, rng) -> None:
    """The state a contact law commits: judge a random trial solution until the states
    settle (as the open-close iteration does: a contact that has changed state
    ``Contacts.LOCK_AFTER`` times is locked, as the contact stage locks it), commit it,
    and check
    * the committed state is never written in place (its arrays are read-only here, as the
      contact stage's are once committed: they are shared with state dicts and the next step);
    * a law that stores energy (``stored_energy_key``), is not ``dissipative`` and is not a
      shear law (whose energy in slip is the friction's work, not stored): its stored
      energy is its energy at the committed increments; every law: a finite stored energy;
    * a tangential (shear) law: no committed shear force exceeds the friction limit of
      the trial normal force (``ShearLaw.limit``), also on a contact the lock ended;
    * report(): finite values, one per contact, each with a unit."""
    c = ctx.contacts
    d = rng.normal(0.0, 1e-3, (c.count, 8))
    if not getattr(cls, "reads_local_increments", True):      # as the stage gives them then
        d = FrameOnly(c.frame_increments(d).copy())
    c.flips[...] = 0
    for array in c.state.committed.values():
        array.flags.writeable = False
    try:
        inputs, energy = _judge_and_commit(cls, term, ctx, d, inputs)
    except ValueError as exc:
        if "read-only" not in str(exc):
            raise
        raise AssertionError(f"{cls.name}: judge() or commit() writes the committed state in place "
                             f"(ctx.contacts.state.committed); write the trial state "
                             f"(ctx.contacts.state[name] = ...), which the stage commits") from None
    except TypeError as exc:
        if not isinstance(d, FrameOnly) or not ("were not gathered" in str(exc) or "FrameOnly" in str(exc)):
            raise
        raise AssertionError(f"{cls.name}: declares reads_local_increments = False but its judge(), "
                             f"energy() or commit() reads the local increments d (m, 8) itself; set it "
                             f"True, or use only ctx.contacts.normal_increment(d) / shear_increment(d)") from None
    if cls.stored_energy_key is not None:
        stored = np.asarray(term.stored_energy(ctx), dtype=float)
        assert np.all(np.isfinite(stored)), f"{cls.name}: stored_energy() is not finite after commit"
        if not cls.dissipative and not isinstance(term, ShearLaw):
            err = np.max(np.abs(stored - energy), initial=0.0)
            assert err <= 1e-9 * _scale(stored, energy), (
                f"{cls.name}: the stored energy after commit is not the energy at the committed "
                f"state (max difference {err:.3e}); a law whose energy includes a dissipated part "
                f"(a dashpot) declares dissipative = True")
    if isinstance(term, ShearLaw):
        force = np.abs(c.state.committed["shear_force"])
        limit = term.limit(ctx, d, inputs.normal)
        excess = np.max(force - limit, initial=0.0)
        assert excess <= 1e-9 * _scale(force, limit), (
            f"{cls.name}: a committed shear force exceeds the friction limit by {excess:.3e}")
    outputs = term.report(ctx)
    unnamed = sorted(set(outputs) - set(ContactReport.STANDARD) - set(cls.report_units))
    assert not unnamed, (f"{cls.name}: report() gives {unnamed} without a unit in report_units "
                         f"(contacts.csv names each column's unit)")
    for name, value in outputs.items():
        assert np.shape(value) == (c.count,), f"{cls.name}: report()[{name!r}] is not one value per contact"
        if np.asarray(value).dtype.kind == "f":
            assert np.all(np.isfinite(value)), f"{cls.name}: report()[{name!r}] is not finite"


def _judge_and_commit(cls, term, ctx, d, inputs) -> tuple[LawInputs, np.ndarray]:
    """Judge the trial d until nothing changes (under the lock), then commit: (the inputs a
    normal law passes on at the end, the energy at d of the settled trial state, before the
    commit: a law that accumulates its state would count d twice after it)."""
    c = ctx.contacts
    for _ in range(10):
        changed = term.judge(ctx, d, inputs)
        if not np.any(changed):
            break
        kernels.active().count_changes(c.flips, changed)     # as the contact stage counts
        if issubclass(cls, NormalLaw):
            inputs = term.pass_on(ctx, inputs)
    else:     # every contact changes a bounded number of times once locked (§6.2)
        raise AssertionError(f"{cls.name}: judge() still changes states after 10 rounds with the "
                             f"chattering lock (Contacts.LOCK_AFTER); the open-close iteration "
                             f"would end at its cap")
    energy = term.energy(ctx, d, inputs)
    term.commit(ctx, d, inputs)
    c.state.commit()
    return inputs, energy


#: the Taylor test's increments h0 / 2^k, k = 0 .. 7 (m, with state of O(0.01) to O(1));
#: only remainders 100 times above the round-off floor (16 eps of the sum's terms) count
TAYLOR_STEPS = 5e-4 * 0.5 ** np.arange(8)
#: slope of log(remainder) against log(h) a correct tangent reaches (3 for a C3 energy;
#: a wrong Hessian gives 2, a wrong gradient 1)
TAYLOR_SLOPE = 2.9


def _check_taylor(cls, energy, d0: np.ndarray, kk: np.ndarray, f: np.ndarray, rng) -> None:
    """Taylor-remainder test of a nonlinear term linearised at d0: with g = K d0 - F the
    gradient and K the Hessian the blocks claim, R(h) = |Pi(d0 + h e) - Pi(d0) - h g.e -
    h^2/2 e.K.e| must fall as h^3 for every entity where it rises above round-off, along
    three random directions e."""
    n_e, m = d0.shape
    g = np.einsum("nij,nj->ni", kk, d0) - f
    p0 = energy(d0)
    x = np.log(TAYLOR_STEPS)
    tested = 0
    for _ in range(3):
        e = rng.normal(0.0, 1.0, (n_e, m))
        e /= np.linalg.norm(e, axis=1, keepdims=True)
        rem, floor = [], []
        for h in TAYLOR_STEPS:
            p = energy(d0 + h * e)
            lin = h * np.einsum("ni,ni->n", g, e)
            quad = 0.5 * h * h * np.einsum("ni,nij,nj->n", e, kk, e)
            rem.append(np.abs(p - p0 - lin - quad))
            floor.append(16 * EPS * (np.abs(p) + np.abs(p0) + np.abs(lin) + np.abs(quad)))
        rem, floor = np.array(rem), np.array(floor)
        for k in range(n_e):                       # per entity (test code)
            ok = rem[:, k] > 100.0 * floor[:, k]
            if np.count_nonzero(ok) < 3:
                continue                            # locally quadratic (e.g. an open contact)
            slope = np.polyfit(x[ok], np.log(rem[ok, k]), 1)[0]
            assert slope >= TAYLOR_SLOPE, (
                f"{cls.name}: Taylor remainder falls with slope {slope:.2f} < {TAYLOR_SLOPE} at entity {k} "
                f"(the blocks are not the gradient and Hessian of the energy)")
            tested += 1
    assert tested, f"{cls.name}: no entity with a resolvable Taylor remainder (is the energy nonlinear?)"


def impact_scene(law: str, parameters: dict, dt: float, speed: float = 1.0, plugins=(),
                 end: float = 0.15) -> dict:
    """Two equal discs (r = 0.5 m, density 2 t/m^3) in a head-on impact at ``speed`` with the
    normal law ``law``, for ``end`` seconds (contacts stiffer than about 1e3 kN/m part by
    then); the discs are made rigid (E = 1e10 kN/m^2: their uniform strain takes about
    1e-6 of the approach), the integrator is ``trapezoidal``."""
    return {
        "plugins": list(plugins),
        "time": {"dt": dt, "end": end},
        "materials": {"rigid": {"density": 2.0, "young": 1.0e10, "poisson": 0.3}},
        "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "rigid", "velocity": [speed, 0.0]},
                  {"center": [1.0, 0.0], "radius": 0.5, "material": "rigid"}],
        "contact": {"normal": {"law": law, **parameters}},
        "integrator": "trapezoidal",
        "solver": "direct",
        "health": {"max_energy_growth": None},
    }


def check_conservation(cls, parameters: dict, dt: float, plugins=()) -> dict:
    """A non-dissipative normal law conserves the energy of a two-disc impact with the
    trapezoidal rule to the scheme's bound (docs/formulation.md §6.5):
        |e - 1| <= (7/6) kt_max dt^2 / m*,
    e the restitution, kt_max the largest tangent stiffness the law reached, m* the reduced
    mass: per step the energy error is the trapezoidal quadrature error of the contact work,
    at most |dx|^3 max|f''| / 12 on smooth steps and kt |dx|^2 / 2 on the steps where the
    contact closes or opens, with |dx| <= v0 dt. Returns the measured values."""
    from . import Model
    from .probes import ProbeRecorder
    scene = impact_scene(cls.name, parameters, dt, plugins=plugins)
    scene["probes"] = [{"name": "e", "kind": "restitution", "discs": [0, 1]}]
    model = Model.from_dict(scene)
    rec, kt = ProbeRecorder(model), [0.0]

    def after(m):
        rec(m)
        stage = m.contact_stage
        if stage.current is not None and stage.current.count:
            kt[0] = max(kt[0], float(np.max(stage.inputs.normal.tangent, initial=0.0)))

    model.run(callback=after)
    e = rec.values()["e"]
    m_star = float(model.state.mass[0]) / 2.0
    bound = 7.0 / 6.0 * kt[0] * dt * dt / m_star
    assert np.isfinite(e) and kt[0] > 0, f"{cls.name}: the discs did not collide and part"
    assert abs(e - 1.0) <= bound, (
        f"{cls.name}: restitution {e:.9f} of a non-dissipative law is off 1 by {abs(e - 1):.3e}, "
        f"beyond the trapezoidal bound {bound:.3e}")
    return {"restitution": e, "bound": bound, "kt_max": kt[0]}


def check_all(seed: int = 0) -> list[str]:
    """Run ``check_term`` on every registered term (plugins included); return their names."""
    from .terms import registered_terms
    names = []
    for name, cls in registered_terms().items():
        check_term(cls, seed)
        names.append(name)
    return names


def markdown_table(rows: list[dict]) -> str:
    """A closed-form table as Markdown: rows with keys quantity, value, reference, error
    (relative), dt and order (None when not measured), as the plugins' closed_forms.py give."""
    out = ["| quantity | value | reference | error | dt (s) | order |", "|---|---|---|---|---|---|"]
    for r in rows:
        order = "-" if r["order"] is None else f"{r['order']:.2f}"
        out.append(f"| {r['quantity']} | {r['value']:.10g} | {r['reference']:.10g} | {r['error']:.3e} | "
                   f"{r['dt']:g} | {order} |")
    return "\n".join(out)
