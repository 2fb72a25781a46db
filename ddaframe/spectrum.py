"""Spectral estimates of a model's step system: its matrix, condition and highest frequency.

* ``step_matrix(model)``: the implicit step matrix K of the current state (every step
  term, the inertia term included, plus the contact laws with every candidate pair judged
  closed), the matrix the Newmark integrators solve, on the unknowns they solve for
  (``free_unknowns``: a rigid disc's strain and a prescribed disc's motion are not modes);
* ``condition_estimate(matrix)``: its 2-norm condition number;
* ``max_frequency(model)``: omega_max = sqrt(largest eigenvalue of (M S)^-1 K_stiff), with
  K_stiff the step matrix without the inertia (and viscosity) term; the explicit
  central-difference limit is ``dt_crit = 2 / omega_max`` (``critical_time_step``);
* ``mass_condition(model)``: the condition of the diagonal mass M S, all that the explicit
  scheme "solves".

The model's state is left unchanged: the contact stage is restored from its snapshot
after the estimate. Only numpy and scipy are used (no plotting libraries).
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .system import fixed_system

#: up to this many unknowns the estimates are dense (exact eigenvalues)
DENSE_LIMIT = 3000

#: terms left out of the stiffness of ``max_frequency``: the mass itself, and the
#: viscosity term, whose K = (eta / dt) S is a damping written as a stiffness
NON_STIFFNESS = ("inertia", "viscosity")


def step_matrix(model, dt: float | None = None, exclude=()) -> sp.csr_matrix:
    """The implicit step matrix (CSR) of the model's current state, on the unknowns the
    solver finds (all 4n, less those a scene prescribes: a rigid disc's strain, a disc
    with a prescribed motion; ``free_unknowns``).

    Every step term of the model (inertia at ``dt``, default the model's dt, with the
    integrator's beta) and every contact law, with all candidate pairs closed: pairs that
    overlap or whose gap is below the contact stage's search distance at ``dt``. Terms
    named in ``exclude`` are left out.
    """
    return _step_system(model, dt, exclude)[0]


def free_unknowns(model) -> np.ndarray:
    """Flat indices (into the 4n unknowns) of the rows and columns of ``step_matrix``: the
    discs' unknowns less those the scene prescribes (walls' unknowns are not among the 4n)."""
    constraint = model.kinematics.step(model.time, model.time + model.dt, None)
    return np.arange(4 * model.state.count) if constraint is None else constraint.free


def _step_system(model, dt, exclude):
    """(step_matrix, its unknowns' flat indices into the 4n: ``free_unknowns``)."""
    s = model.state
    dt = model.dt if dt is None else float(dt)
    stage = model.contact_stage
    saved = model.state_dict()
    try:
        ctx = model.context(None, dt)
        with_contacts = stage is not None and stage.normal.name not in exclude
        if with_contacts:
            contacts = stage.begin_step(ctx)
            # the laws' linear springs (not the conserving integrator's step averages)
            contacts.conserving = False
            # every candidate that overlaps or is within the search distance, judged closed
            stage.close(ctx, -contacts.geometry.dn0 < stage.margin(s, dt))
        system, _ = fixed_system(s.count, [t for t in model.step_terms if t.name not in exclude], ctx)
        if with_contacts and ctx.contacts.count:
            system = stage.system(system, ctx, exclude=exclude)
        walls = stage.wall_increments if stage is not None else None
        constraint = model.kinematics.step(model.time, model.time + dt, walls)
        if constraint is not None:          # prescribed unknowns (walls, rigid strains) are not modes
            system = constraint.reduce(system)
        return system.assembled().tocsr(), free_unknowns(model)
    finally:
        model.load_state_dict(saved)


def _is_symmetric(a: np.ndarray) -> bool:
    return bool(np.allclose(a, a.T, rtol=1e-12, atol=1e-14 * np.abs(a).max(initial=0.0)))


def condition_estimate(matrix) -> float:
    """2-norm condition number sigma_max / sigma_min (inf when singular).

    Dense (exact) up to ``DENSE_LIMIT`` unknowns: |eigenvalues| of a symmetric matrix
    (the step matrix is symmetric; with slipping contacts possibly indefinite), else its
    singular values. Larger: the extreme eigenvalues by Lanczos (``eigsh``), the smallest
    by shift-invert about 0.
    """
    n = matrix.shape[0]
    if n == 0:
        return 1.0
    if n <= DENSE_LIMIT:
        a = matrix.toarray() if sp.issparse(matrix) else np.asarray(matrix, dtype=float)
        if not np.all(np.isfinite(a)):
            return float("nan")
        s = np.abs(la.eigvalsh(a)) if _is_symmetric(a) else la.svdvals(a)
        lo, hi = float(s.min()), float(s.max())
        return float("inf") if lo == 0.0 else hi / lo
    a = sp.csc_matrix(matrix)
    hi = abs(float(spla.eigsh(a, k=1, which="LM", return_eigenvectors=False)[0]))
    try:
        lo = abs(float(spla.eigsh(a, k=1, sigma=0.0, which="LM", return_eigenvectors=False)[0]))
    except RuntimeError:           # exactly singular factor
        return float("inf")
    return float("inf") if lo == 0.0 else hi / lo


def max_frequency(model, exclude=()) -> float:
    """Highest natural frequency omega_max (rad/s) of the linearised model at its current
    state: sqrt of the largest eigenvalue of (M S)^-1 K_stiff, where K_stiff is the step
    matrix without the inertia and viscosity terms (touching contacts closed, see
    ``step_matrix``) and M S the inertia term's diagonal mass. ``exclude``: more terms or
    contact laws (registry names) left out of K_stiff."""
    k, free = _step_system(model, None, NON_STIFFNESS + tuple(exclude))
    m = model.state.mass_diagonal().reshape(-1)[free]
    w = 1.0 / np.sqrt(m)
    scaled = sp.diags(w) @ k @ sp.diags(w)          # M^-1/2 K M^-1/2: symmetric, same spectrum
    n = scaled.shape[0]
    if n <= DENSE_LIMIT:
        a = scaled.toarray()
        lam = float(la.eigvalsh(0.5 * (a + a.T))[-1])
    else:
        lam = float(spla.eigsh(0.5 * (scaled + scaled.T), k=1, which="LA", return_eigenvectors=False)[0])
    return float(np.sqrt(max(lam, 0.0)))


def critical_time_step(model, exclude=()) -> float:
    """The central-difference stability limit dt_crit = 2 / omega_max (inf when nothing is
    stiff); ``exclude`` as ``max_frequency``'s."""
    w = max_frequency(model, exclude)
    return float("inf") if w == 0.0 else 2.0 / w


def mass_condition(model) -> float:
    """Condition number of the diagonal M S (of the unknowns the solver finds): the only
    "system" central differences solve."""
    m = model.state.mass_diagonal().reshape(-1)[free_unknowns(model)]
    return float(m.max() / m.min())
