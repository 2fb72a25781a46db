"""Property checks that every registered term must pass; plugin authors run them on theirs.

    from ddaframe.testing import check_term
    check_term(MyLaw, seed=0)            # raises AssertionError with the failed property

``check_term`` builds a random scene from the term's declared metadata (its support,
parameters with their sampling ranges, and contact state fields), then checks:

* shapes of entities, K and F;
* K symmetric where the term declares ``symmetric``;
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

import numpy as np

from .contact.contacts import Contacts
from .contact.geometry import contact_geometry
from .contact.state import ContactState
from .contact.topology import PairTopology
from .context import StepContext
from .state import DiscState, rigid_increment
from .terms.base import Support, Term
from .terms.contact_terms import LawInputs, NormalLaw, NormalResponse

RTOL = 1e-9


def random_discs(rng: np.random.Generator, n: int = 6) -> DiscState:
    """A chain of overlapping or nearly touching discs with random state and materials."""
    radius = rng.uniform(0.2, 1.0, n)
    strain = rng.uniform(-0.01, 0.01, n)
    cur = radius * (1 + strain)
    gaps = rng.uniform(-0.05, 0.02, n - 1) * (cur[:-1] + cur[1:])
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


def random_context(rng: np.random.Generator, fields: dict | None = None, n: int = 6) -> StepContext:
    discs = random_discs(rng, n)
    beta, gamma = [(0.5, 1.0), (0.25, 0.5)][int(rng.integers(0, 2))]
    ctx = StepContext(discs, dt=float(rng.uniform(1e-4, 1e-2)), beta=beta, gamma=gamma,
                      policy="open_close")
    ctx.contacts = random_contacts(rng, discs, fields or {})
    return ctx


def random_term(cls: type[Term], rng: np.random.Generator, ctx: StepContext) -> Term:
    """An instance of ``cls`` with parameters drawn from its declared ranges."""
    n_points = 4
    params = {}
    for key, spec in cls.parameters.items():
        lo, hi = spec.sample_range()
        shape = ((n_points,) if spec.per_entity and cls.support is Support.POINT else ()) + spec.shape
        params[key] = rng.uniform(lo, hi, size=shape) if shape else float(rng.uniform(lo, hi))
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
    """Run every property check on ``cls`` for one random scene; AssertionError on failure."""
    rng = np.random.default_rng(seed)
    ctx = random_context(rng, cls.state_fields)
    term = random_term(cls, rng, ctx)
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

    if cls.symmetric:
        err = np.max(np.abs(kk - kk.transpose(0, 2, 1)), initial=0.0)
        assert err <= RTOL * _scale(kk), f"{cls.name}: K not symmetric (max asymmetry {err:.3e})"

    zero = np.zeros((n_e, m))
    e0 = energy(zero)
    assert e0.shape == (n_e,), f"{cls.name}: energy has shape {e0.shape}, expected {(n_e,)}"
    for _ in range(3):
        d = rng.normal(0, 1, (n_e, m)) * rng.choice([1e-3, 1e-1, 1.0])
        lin = np.einsum("ni,ni->n", f, d)
        quad = 0.5 * np.einsum("ni,nij,nj->n", d, kk, d)
        e = energy(d)
        err = np.max(np.abs(e - (e0 - lin + quad)))
        assert err <= RTOL * _scale(e, e0, lin, quad), (
            f"{cls.name}: Pi(D) != Pi(0) - F.D + 1/2 D.K.D (max error {err:.3e})")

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
        net = f[:, 0:2] + f[:, 4:6]
        assert np.max(np.abs(net)) <= RTOL * _scale(f), f"{cls.name}: contact forces do not balance"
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


def check_all(seed: int = 0) -> list[str]:
    """Run ``check_term`` on every registered term (plugins included); return their names."""
    from .terms import registered_terms
    names = []
    for name, cls in registered_terms().items():
        check_term(cls, seed)
        names.append(name)
    return names
