"""Health monitors of a step: what is measured, and the failure a crossed threshold makes.

Each check returns ``None`` or a ``Failure``; the Model then cuts the step (when the scene
allows it, ``health.step_cuts``) or restores the last good state and raises
``HealthStop``. Measured every step (and reported in ``StepStats``): the largest pair
overlap over the smaller radius, the largest translation increment over the radius, the
linear-solve residual and backward error, the open-close iteration count and, when its threshold is set, the
energy growth.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .errors import HealthStop, SceneError


@dataclass
class Failure:
    check: str                 # the monitor's name (HealthStop.check)
    what: str                  # "penetration 1.3 x the smaller radius"
    value: float
    limit: float | None
    setting: str               # the scene key of the threshold
    discs: tuple = field(default_factory=tuple)

    def stop(self, step: int, time: float, cuts: int, retried: str = "step cut") -> HealthStop:
        """The HealthStop of this failure at ``step`` (ending at ``time``), after ``cuts``
        retries of the step (``retried``: what they were, 'step cut' or, under error
        control, 'rejected attempt')."""
        where = ""
        if self.discs:
            ids = [str(d) for d in self.discs[:6]]
            where = (" at disc " if len(self.discs) == 1 else " at discs ") + ", ".join(ids)
            where += " ..." if len(self.discs) > 6 else ""
        limit = f" exceeds {self.setting} = {self.limit:g}" if self.limit is not None else ""
        tried = f" after {cuts} {retried}{'s' if cuts != 1 else ''}" if cuts else ""
        msg = (f"step {step} (t = {time:.6g} s): {self.what}{where}{limit}{tried}; "
               f"the model is at the last good state (step {step - 1})")
        return HealthStop(msg, step=step, check=self.check, value=self.value, limit=self.limit,
                          discs=self.discs)


def penetration_ratio(state, contacts, d: np.ndarray):
    """Largest overlap (r_i + r_j)(1 + eps) - |x_j - x_i| of a candidate pair at the end of
    the step (linearised, dn0 + E.D) over the smaller natural radius; and that pair."""
    if contacts is None or contacts.count == 0:
        return 0.0, ()
    g, t = contacts.geometry, contacts.topology
    r = state.radius if contacts.bodies is None else contacts.bodies.radius   # walls: inf
    k, ratio = kernels.active().largest_overlap(g.dn0, contacts.frame_increments(contacts.local(d)),
                                                t.i, t.j, r)
    return max(float(ratio), 0.0), (int(t.i[k]), int(t.j[k]))


def displacement_ratio(state, d: np.ndarray):
    """Largest |(D1, D2)| / r of the step, and that disc."""
    k, ratio = kernels.active().largest_move(d, state.radius)
    return float(ratio), (int(k),)


def check_increments(d: np.ndarray, health, state, contacts, stats):
    """Checks on the solved increments of a step, before anything is committed."""
    if not kernels.active().all_finite(d):       # (the discs are named only when one is not)
        bad = ~np.all(np.isfinite(d), axis=1)
        return Failure("non_finite", "non-finite increments", float("nan"), None, "",
                       tuple(np.flatnonzero(bad)))
    strain = state.strain + d[:, 3] / state.length
    k = int(np.argmin(strain)) if strain.size else 0
    if strain.size and not strain[k] > -1.0:     # a radius r (1 + eps) of zero or below
        return Failure("strain", f"strain {strain[k]:.6g}, a radius r (1 + eps) <= 0", float(strain[k]), None,
                       "", (k,))
    if health.max_backward_error is not None and stats.backward_error > health.max_backward_error:
        return Failure("backward_error", f"linear-solve backward error {stats.backward_error:.3g}",
                       stats.backward_error, health.max_backward_error, "health.max_backward_error")
    if health.stop_at_iteration_cap and not stats.converged:
        flipping = np.flatnonzero(contacts.flips >= contacts.LOCK_AFTER) if contacts is not None else []
        discs = tuple(np.unique(contacts.pairs[flipping])) if len(flipping) else ()
        return Failure("iteration_cap", f"open-close iteration did not settle in {stats.contact_iterations} "
                       "iterations", stats.contact_iterations, None,
                       "contact.detection.max_iterations", discs)
    ratio, pair = penetration_ratio(state, contacts, d)
    stats.penetration_ratio = max(stats.penetration_ratio, ratio)
    if health.max_penetration_ratio is not None and ratio > health.max_penetration_ratio:
        return Failure("penetration_ratio", f"penetration {ratio:.3g} x the smaller radius", ratio,
                       health.max_penetration_ratio, "health.max_penetration_ratio", pair)
    ratio, disc = displacement_ratio(state, d)
    stats.displacement_ratio = max(stats.displacement_ratio, ratio)
    if health.max_displacement_ratio is not None and ratio > health.max_displacement_ratio:
        return Failure("displacement_ratio", f"step displacement {ratio:.3g} x the radius", ratio,
                       health.max_displacement_ratio, "health.max_displacement_ratio", disc)
    return None


def energy_scale(e: dict) -> float:
    """Size of the energy in play: kinetic + |stored| + |gravity| + |work| (a term's stored
    energy may be a potential below zero, as gravity's is)."""
    return (e["kinetic"] + abs(e["strain"]) + abs(e["contact"]) + abs(e["spring"]) + abs(e["gravity"])
            + abs(e["work"]))


def check_energy(growth: float, health, state, d: np.ndarray):
    """Energy growth beyond the work put in; names the discs that moved most this step."""
    if np.isfinite(growth) and (health.max_energy_growth is None or growth <= health.max_energy_growth):
        return None
    moved = np.argsort(-np.hypot(d[:, 0], d[:, 1]))[:3]
    return Failure("energy_growth", f"energy grew by {growth:.3g} of the largest energy seen",
                   growth, health.max_energy_growth, "health.max_energy_growth",
                   tuple(int(k) for k in moved))


_NO_NORMAL = ("their contact has no normal direction; allowed: centres apart (any overlap when "
              "health.max_initial_overlap is null)")


def refuse_coincident_centres(position: np.ndarray) -> None:
    """A SceneError naming two discs with the same centre, found by sorting (before the
    candidate pairs are made: discs at one point make a pair of every two of them)."""
    if position.shape[0] < 2:
        return
    order = np.lexsort((position[:, 1], position[:, 0]))
    same = np.flatnonzero(np.all(position[order[1:]] == position[order[:-1]], axis=1))
    if same.size:
        a, b = sorted((int(order[same[0]]), int(order[same[0] + 1])))
        more = f", and {same.size - 1} more" if same.size > 1 else ""
        raise SceneError(f"discs: discs {a} and {b} have the same centre{more}: {_NO_NORMAL}")


def _refuse_no_normal(distance: np.ndarray, i: np.ndarray, j: np.ndarray, discs: int) -> None:
    """A SceneError naming the first disc centred on a wall segment (disc pairs with one
    centre: ``refuse_coincident_centres``, before the pairs are made)."""
    zero = np.flatnonzero((distance == 0.0) & (j >= discs))
    if zero.size:
        k = int(zero[0])
        more = f", and {zero.size - 1} more" if zero.size > 1 else ""
        raise SceneError(f"discs: disc {int(i[k])} has its centre on wall segment {int(j[k]) - discs}{more}: "
                         f"{_NO_NORMAL}")


def check_initial_overlap(contacts, radius: np.ndarray, limit: float | None) -> None:
    """Refuse discs that overlap beyond ``health.max_initial_overlap`` at the start, and,
    whatever that limit (null too), a disc whose centre lies on another's or on a wall
    segment: such a contact has no normal direction (n = (c_j - c_i) / L with L = 0)."""
    if contacts.count == 0:
        return
    g, t = contacts.geometry, contacts.topology
    _refuse_no_normal(g.distance, t.i, t.j, radius.shape[0])
    if limit is None:
        return
    r = radius if contacts.bodies is None else contacts.bodies.radius    # walls: inf
    ratio = g.dn0 / np.minimum(r[t.i], r[t.j])
    k = int(np.argmax(ratio))
    if ratio[k] > limit:
        i, j = int(t.i[k]), int(t.j[k])
        if j >= radius.shape[0]:
            raise SceneError(f"discs: disc {i} overlaps wall segment {j - radius.shape[0]} by "
                             f"{g.dn0[k]:.4g} m ({ratio[k]:.3g} of its radius) at the start; allowed: "
                             f"at most health.max_initial_overlap = {limit:g} (null: not checked)")
        many = int(np.count_nonzero(ratio > limit))
        raise SceneError(
            f"discs: discs {i} and {j} overlap by {g.dn0[k]:.4g} m ({ratio[k]:.3g} of the "
            f"smaller radius) at the start" + (f", and {many - 1} more pairs" if many > 1 else "")
            + f"; allowed: at most health.max_initial_overlap = {limit:g} (null: not checked)")
