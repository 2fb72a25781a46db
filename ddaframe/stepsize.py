"""Error-controlled time steps (``time: {tolerance, dt_min, dt_max}``).

**Estimate.** For the Newmark family with Bossak's alpha_m (``integrators``), the leading
local error of one step taken from exact start values is, with a0 and a1 the algorithmic
accelerations at the two ends of the step (docs/accuracy.md, "Error-controlled steps",
derives it):

    e_D = (beta + alpha_m / 2 - 1/6) dt^2 (a1 - a0)       displacement
    e_V = (gamma + alpha_m - 1/2) dt (a1 - a0)            velocity

For alpha_m = 0, e_D is Zienkiewicz & Xie's (1991) estimate; e_V vanishes for the
second-order schemes (trapezoidal, generalized_alpha, central differences) and is
dt / 2 (a1 - a0) for ``shi``, whose first-order error is its velocity's. Both come from
the step's own a0 and a1: no extra solve (step doubling would cost two more steps per
step). At a contact closing or opening, a1 - a0 holds the contact force's jump, so an
impact shortens the steps around it.

**Norm.** The tolerance is the displacement error allowed at the end time T, as a fraction
of the smallest disc radius R (the length contacts are resolved on): E = tolerance R. It
is shared among the steps in proportion to their length (error per unit step, so that
the global error follows the tolerance rather than the number of steps): a step of dt may
make the displacement error E dt / T and the velocity error E dt / T^2 (a velocity
error, acting for the rest of the run, at most T, moves the discs by that times T). The
step's error ratio is

    r = max(||e_D|| / (E dt / T), ||e_V|| / (E dt / T^2))

with ||.|| the root mean square over the discs of the length of each disc's four
unknowns taken as displacements of its rim: u, v, r phi and r eps (the unknowns l phi and
l eps scaled by r / l, so that a small disc's breathing in a scene of large l is not
weighted by l / r), the norm of ODE codes. The unknowns the scene prescribes (the motion
of a ``prescribed_motion`` group, a rigid disc's strain) are left out: their motion is
given, not integrated, and their accelerations are set, not solved for (a prescribed
disc starts with gravity's and then has none, a jump that no step length would make
small: under ``shi``, whose ratio is of first order, it held the first step at dt_min).

**Controller.** The elementary controller of ODE codes (Hairer, Norsett & Wanner, II.4):
a step with r <= 1 is accepted, one with r > 1 is redone from its start state; either way
the next step is dt min(GROW, max(SHRINK, SAFETY r^(-1/q))), with q the order of r in dt
(2 when e_V vanishes, 1 for ``shi``), within [dt_min, dt_max]. A step at dt_min is
accepted whatever r (and counted; a step within ``MINIMUM_SLACK`` above dt_min is at it:
a step that lands on an output time is the distance to it from the time reached, a sum of
steps that rounds). A step whose health checks fail is redone at dt / 4. A step tried
``MAX_ATTEMPTS`` times stops the run (none does: from dt_max to dt_min is a few dozen).

**Contact events.** A contact that closes or opens within a step puts its force's jump
into a1 - a0, so a step whose closing or opening makes a larger error than its share is
redone shorter, like any other. A step in which a disc travels more than ``MAX_TRAVEL`` of
its radius is redone shorter too: two approaching discs then close their gap by at most
half the smaller radius per step, so a closing is always seen at the end of a step,
never jumped over.

**Slip stops.** A sliding contact that stops changes its friction force at once; the
scheme puts the stop at a step's end, which makes an error of first order in the distance
to the true stop time, and a1 - a0 does not see all of it (a contact that slides through
its stop leaves a1 close to a0). The shear laws report each stop with the error it makes
there (``ContactLaw.events``, ``contact.events``); an event whose error alone, on its
discs in the root-mean-square norm over the discs, exceeds the step's share (displacement
E dt / T, velocity E dt / T^2) is located: the step is redone ending at the event's
estimated time, and the step after it starts again from the step that was tried. Events
whose errors are each within the share are left where the scheme puts them.

**Output grid.** Steps land on the output times (k ``output.every``) dt of the history
(when it is written) and (k ``output.series_every``) dt of the series, and on ``end``: a
step that would pass one ends on it, and a step that would leave less than a step before it
is split in two equal ones, or, where the halves would be below dt_min, taken whole (up to
twice the step asked for, within dt_max; only two landing times closer than dt_min give a
step below it). The records are then at the same times, to the bit, as in a run with steps
of dt (step x dt).

**Stops.** Steps land in the same way on the kinks and jumps of the scene's time functions
(the points of a table or a ramp, the start of a sine; of a point load, a prescribed motion
or a wall's motion), so that no step spans one: a jump inside a step leaves a first-order
error the estimate does not see (a load switched on mid-step: up to 4 times the tolerance).

The controller's state (the next step, the counts) is in ``state_dict``, and so in
checkpoints: a resumed run takes the same steps.
"""
from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

#: controller constants (Hairer, Norsett & Wanner II.4: facmax 1.5-5, fac 0.8-0.9)
SAFETY, GROW, SHRINK = 0.9, 2.0, 0.2
#: largest translation per step in radii before a step is redone shorter (the event rule)
MAX_TRAVEL = 0.25
#: the names of ``StepController.counts``
COUNT_KEYS = ("accepted", "rejected", "at_dt_min", "largest_error_ratio", "located_events")
#: step factor after a failed health check
FAILED = 0.25
#: an event this close to a step's end (fraction of the step) counts as located there
EVENT_SLACK = 1e-3
#: a step this close above dt_min (relative) is at dt_min: the steps that land on an
#: output time are its distance from the time reached, a sum of steps that rounds
MINIMUM_SLACK = 1e-9
#: attempts of one step after which the run stops (a controller that cannot settle)
MAX_ATTEMPTS = 200


def error_coefficients(integrator) -> tuple[float, float]:
    """(c_D, c_V): e_D = c_D dt^2 (a1 - a0), e_V = c_V dt (a1 - a0) (module docstring)."""
    am = integrator.alpha_m
    return (integrator.beta + 0.5 * am - 1.0 / 6.0, integrator.gamma + am - 0.5)


@dataclass
class StepController:
    """Chooses each step from the last step's error ratio; one per error-controlled Model."""

    tolerance: float        # error allowed at `end` / smallest radius
    end: float              # s
    dt_min: float
    dt_max: float
    length: float           # smallest disc radius R
    grid: tuple[int, ...]       # output spacings in steps of grid_dt (landing times (k spacing) grid_dt)
    rim: np.ndarray             # (n, 4) factors of the unknowns to rim displacements: 1, 1, r/l, r/l;
    #                             0 on the prescribed ones
    coef_d: float
    coef_v: float
    dt: float               # the next step to try
    #: times the steps end on besides the output grid: the kinks and jumps of the scene's
    #: time functions (``ResolvedScene.breakpoints``), sorted
    stops: tuple[float, ...] = ()
    accepted: int = 0
    rejected: int = 0
    at_minimum: int = 0     # steps accepted at dt_min with r > 1
    largest_ratio: float = 0.0      # of the accepted steps
    located: int = 0        # steps redone to end at a contact event
    resume: float = 0.0     # the step tried before an event shortened it (0: none)
    grid_dt: float = 1.0    # the scene's dt, of which the output spacings are whole numbers

    @classmethod
    def for_model(cls, stepping, integrator, dt: float, radius: np.ndarray, length: float,
                  grid, prescribed: np.ndarray = np.zeros(0, dtype=np.int64),
                  stops=()) -> "StepController":
        """``grid`` the output spacings in steps of dt (the output times are (k spacing) dt,
        as a run of steps of dt has them), ``radius`` (n,) the discs' radii, ``length`` the characteristic length l,
        ``prescribed`` the flat indices (4 disc + k) of the prescribed unknowns
        (``constraints.Kinematics.prescribed``), which the norm leaves out, ``stops`` the
        times of the scene's kinks and jumps (``ResolvedScene.breakpoints``)."""
        coef_d, coef_v = error_coefficients(integrator)
        rim = np.ones((radius.shape[0], 4))
        rim[:, 2:] = (radius / length)[:, None]
        rim.reshape(-1)[prescribed] = 0.0
        return cls(stepping.tolerance, stepping.end, stepping.dt_min, stepping.dt_max,
                   float(radius.min()), tuple(int(g) for g in grid), rim, coef_d, coef_v,
                   min(max(dt, stepping.dt_min), stepping.dt_max),
                   tuple(float(t) for t in sorted(stops) if 0.0 < t < stepping.end), grid_dt=dt)

    @property
    def order(self) -> int:
        """q: the error ratio r scales as dt^q."""
        return 1 if abs(self.coef_v) > 1e-12 else 2

    # --- the estimate --------------------------------------------------------------------
    def ratio(self, dt: float, a0: np.ndarray, a1: np.ndarray) -> float:
        """r of a step of dt with algorithmic accelerations a0 -> a1 (n, 4) (module
        docstring), in the root-mean-square norm over the discs."""
        diff = (a1 - a0) * self.rim
        jump = math.sqrt(float(np.einsum("ij,ij->", diff, diff)) / max(diff.shape[0], 1))
        allowed = self.tolerance * self.length * dt / self.end
        r = abs(self.coef_d) * dt * dt * jump / allowed
        if self.coef_v:
            r = max(r, abs(self.coef_v) * dt * jump / (allowed / self.end))
        return r if math.isfinite(r) else math.inf

    def factor(self, r: float) -> float:
        if r <= 0.0:
            return GROW
        return min(GROW, max(SHRINK, SAFETY * r ** (-1.0 / self.order)))

    def locate(self, events, pairs: np.ndarray, discs: int, dt: float) -> float | None:
        """The step to redo a step of dt with, so that it ends at its earliest contact event
        whose error alone exceeds the step's share (module docstring, "Slip stops"), or
        None. ``events``: ``contact.events.ContactEvents``; ``pairs``: the step's (m, 2)
        pairs (bodies >= ``discs`` are walls)."""
        if not events.count or self.at_dt_min(dt):
            return None
        allowed = self.tolerance * self.length * dt / self.end
        sides = np.count_nonzero(pairs[events.index] < discs, axis=1)
        rms = np.sqrt(sides / max(discs, 1))       # one event's share of the norm
        r = np.maximum(events.displacement * rms / allowed, events.velocity * rms * self.end / allowed)
        due = (r > 1.0) & (events.time < (1.0 - EVENT_SLACK) * dt)
        if not due.any():
            return None
        return max(float(events.time[due].min()), self.dt_min)

    # --- the next span -------------------------------------------------------------------
    def next_target(self, time: float) -> tuple[float, bool]:
        """The first output time (or the end) or stop after ``time``, and whether it is an
        output time."""
        target, near = self.end, 1e-12 * self.end     # (times this close are the same)
        for every in self.grid:
            k = math.floor(time / (every * self.grid_dt)) + 1
            if (k * every) * self.grid_dt - time <= near:    # time is on output time k
                k += 1
            target = min(target, (k * every) * self.grid_dt)
        k = bisect.bisect_right(self.stops, time + near)
        if k < len(self.stops) and self.stops[k] < target * (1.0 - 1e-12):
            return self.stops[k], False
        return target, True

    def span(self, time: float, dt: float) -> tuple[float, float | None, bool]:
        """(step, landing time or None, whether the landing time is an output time) for a
        step of about ``dt`` from ``time``, within [dt_min, dt_max]: the distance to the next
        output time or stop when it is at most 1.05 dt, else two halves of it when it is below
        2 dt, or one step of it where the halves would be below dt_min. Only a distance
        itself below dt_min (two stops closer than that) gives a shorter step."""
        target, output = self.next_target(time)
        left = target - time
        if left <= min(1.05 * dt, self.dt_max):
            return left, target, output
        if left < 2.0 * dt:     # two halves, or one step where halves would be below dt_min
            if 0.5 * left >= self.dt_min:
                return 0.5 * left, None, False
            if left <= self.dt_max:
                return left, target, output
        return dt, None, False

    # --- verdicts --------------------------------------------------------------------------
    def judge(self, dt: float, r: float, travel: float,
              proposal: float | None = None, event: float | None = None) -> tuple[bool, float]:
        """(accept, next step) after a step of dt with error ratio r and a largest travel
        of ``travel`` radii. ``proposal``: the
        step the controller asked for, when the step was shortened to land on an output
        time (the next step then starts again from the proposal, not the short step).
        ``event``: the step to redo it with so that it ends at a contact event (``locate``).
        A step that lands on a time from a proposal at dt_min is at dt_min too (``span``
        takes up to twice the proposal there rather than two steps below dt_min)."""
        minimum = self.at_dt_min(dt) or (proposal is not None and self.at_dt_min(proposal))
        if travel > MAX_TRAVEL and not minimum:
            return False, self._clip(dt * max(SHRINK, 0.9 * MAX_TRAVEL / travel))
        if event is not None and not minimum:
            self.located += 1
            self.resume = max(self.resume, proposal or 0.0, dt)   # the step tried
            return False, self._clip(event)
        f = self.factor(r)
        if r > 1.0 and not minimum:
            return False, self._clip(dt * f)
        if r > 1.0:
            self.at_minimum += 1
        self.largest_ratio = max(self.largest_ratio, r)
        after = dt * f
        if proposal is not None and proposal > dt:
            after = max(after, proposal * min(f, 1.0))
        if self.resume > dt:                 # this step ended at a located event
            after = max(after, self.resume * min(f, 1.0))
        self.resume = 0.0
        return True, self._clip(after)

    def failed(self, dt: float) -> float | None:
        """The step to retry after a failed health check, or None at dt_min."""
        return None if self.at_dt_min(dt) else self._clip(dt * FAILED)

    def at_dt_min(self, dt: float) -> bool:
        """Whether a step of dt is at dt_min (within ``MINIMUM_SLACK``): accepted whatever
        its error, never shortened."""
        return dt <= self.dt_min * (1.0 + MINIMUM_SLACK)

    def _clip(self, dt: float) -> float:
        return min(max(dt, self.dt_min), self.dt_max)

    # --- state ---------------------------------------------------------------------------
    _STATE = ("dt", "accepted", "rejected", "at_minimum", "largest_ratio", "located", "resume")

    def state_dict(self) -> dict:
        return {k: getattr(self, k) for k in self._STATE}

    def load_state_dict(self, sd: dict) -> None:
        for k in self._STATE:       # (checkpoints written before event location lack the last two)
            setattr(self, k, type(getattr(self, k))(sd.get(k, type(self).__dataclass_fields__[k].default)))

    def counts(self) -> dict:
        """What the steps did (summary.json's ``stepping``), under ``COUNT_KEYS``."""
        return dict(zip(COUNT_KEYS, (self.accepted, self.rejected, self.at_minimum, self.largest_ratio,
                                     self.located)))
