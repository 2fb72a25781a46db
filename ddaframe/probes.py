"""Probes: scene-defined quantities measured from a run (``probes:`` in the scene).

``ProbeRecorder`` is a step callback that keeps only the arrays its probes need (one
row per step, all probes at once, no per-disc Python loop); ``values()`` reduces them
to one number per probe. Kinds (see ``scene.schema.Probe``):

* ``contact_force``: the x or y component or the magnitude of the resultant contact force
  on a group of discs (or one disc) from the contacts of each step with the other bodies
  (or only those of ``from_group`` / ``from_wall``), reduced as ``disc``'s fields;
* ``disc``: a field of one disc (x, y, ux, uy, vx, vy, speed, rotation, angular_velocity,
  strain, strain_rate) reduced by final | max | min | at (linear in time) |
  mean_from (mean over time from ``time`` on, trapezoidal rule) | time_of_max | time_of_min
  (parabola through the extreme sample and its neighbours);
* ``contact_duration``: time the pair overlaps, overlap = r_i (1 + eps_i) + r_j (1 + eps_j)
  - |x_j - x_i|, its zero crossings interpolated linearly;
* ``restitution``: -(relative normal velocity at the end) / (at the start);
  both NaN (null in summary.json) unless the pair touched and was apart again at the end
  of the run (a run stopped or shortened before the contact ended has neither);
* ``arrival_speed``: initial distance of the two discs over the time between the peaks
  of |field| at each (times as for time_of_max);
* ``energy_balance``: (total energy at the end - at the start) / largest energy seen, the
  total being kinetic + stored + gravity - work of loads (0 for a conservative system).
"""
from __future__ import annotations

import numpy as np

from .health import energy_scale

FIELDS = ("x", "y", "ux", "uy", "vx", "vy", "speed", "rotation", "angular_velocity", "strain",
          "strain_rate")


#: units of FIELDS (t, m, s, kN)
FIELD_UNITS = {"x": "m", "y": "m", "ux": "m", "uy": "m", "vx": "m/s", "vy": "m/s", "speed": "m/s",
               "rotation": "rad", "angular_velocity": "rad/s", "strain": "-", "strain_rate": "1/s"}


def disc_fields(model, discs: np.ndarray) -> np.ndarray:
    """(k, len(FIELDS)) values of the fields of the given discs."""
    s = model.state
    x, u = s.position[discs], s.position[discs] - model._initial_position[discs]
    v = s.velocity[discs]
    return np.column_stack([x[:, 0], x[:, 1], u[:, 0], u[:, 1], v[:, 0], v[:, 1],
                            np.hypot(v[:, 0], v[:, 1]), s.rotation[discs],
                            s.angular_velocity[discs], s.strain[discs], s.strain_rate[discs]])


def peak_time(t: np.ndarray, y: np.ndarray) -> float:
    """Time of the largest sample of y, refined by the vertex of the parabola through it
    and its neighbours, at the samples' own times (steps of any length: error-controlled
    runs sample unevenly). A parabola's slope is linear in t and equals each secant's slope
    at the middle of its interval: s1 = (y_k - y_(k-1)) / h1 at t_k - h1 / 2 and
    s2 = (y_(k+1) - y_k) / h2 at t_k + h2 / 2 (h1, h2 the two intervals), so the vertex
    is at t_k - h1 / 2 + s1 (h1 + h2) / (2 (s1 - s2))."""
    k = int(np.argmax(y))
    if 0 < k < len(y) - 1:
        h1, h2 = float(t[k] - t[k - 1]), float(t[k + 1] - t[k])
        s1, s2 = (y[k] - y[k - 1]) / h1, (y[k + 1] - y[k]) / h2
        if s1 == s2:                            # collinear: no vertex
            return float(t[k])
        mid1 = t[k] - 0.5 * h1                  # where the parabola's slope is s1
        return float(mid1 + s1 * 0.5 * (h1 + h2) / (s1 - s2))
    return float(t[k])


def positive_time(t: np.ndarray, y: np.ndarray) -> float:
    """Total time with y > 0, the crossings interpolated linearly."""
    pos = y > 0
    dt = np.diff(t)
    both = pos[:-1] & pos[1:]
    total = float(np.sum(dt[both]))
    cross = pos[:-1] != pos[1:]
    a, b = y[:-1][cross], y[1:][cross]
    frac = np.where(pos[:-1][cross], a / (a - b), b / (b - a))    # share of the step that is > 0
    return total + float(np.sum(frac * dt[cross]))


def parted(overlap: np.ndarray) -> bool:
    """Whether a pair whose overlap was sampled as ``overlap`` touched (overlap > 0) and
    was apart again at the last sample: when its contact duration and restitution are
    known."""
    touching = overlap > 0
    return bool(touching.any() and not touching[-1])


class ProbeRecorder:
    """Records what the scene's probes need; ``recorder(model)`` after each step."""

    def __init__(self, model, probes=None):
        self.probes = tuple(model.scene.probes if probes is None else probes)
        discs = set()
        for p in self.probes:
            discs.update([p.disc] if p.disc is not None else [])
            discs.update(p.discs or ())
        self.discs = np.array(sorted(discs), dtype=np.int64)
        self._col = {int(d): k for k, d in enumerate(self.discs)}
        self.needs_energy = any(p.kind == "energy_balance" for p in self.probes)
        self._force = {p.name: k for k, p in enumerate(q for q in self.probes if q.kind == "contact_force")}
        self._sides = [_force_sides(model, p) for p in self.probes if p.kind == "contact_force"]
        self.time: list[float] = []
        self.fields: list[np.ndarray] = []
        self.radius: list[np.ndarray] = []
        self.energy: list[tuple[float, float]] = []
        self.forces: list[np.ndarray] = []       # (contact_force probes, 2) per sample
        self(model)

    def __call__(self, model) -> None:
        self.time.append(model.time)
        if self.discs.size:
            self.fields.append(disc_fields(model, self.discs))
            self.radius.append(model.state.current_radius[self.discs])
        if self.needs_energy:
            e = model.energy()
            self.energy.append((e["total"], energy_scale(e)))
        if self._sides:
            self.forces.append(contact_forces(model.contacts, self._sides))

    def state_dict(self) -> dict:
        """The records so far (for checkpoints)."""
        sd = {"time": np.array(self.time)}
        if self.fields:
            sd["fields"], sd["radius"] = np.array(self.fields), np.array(self.radius)
        if self.energy:
            sd["energy"] = np.array(self.energy)
        if self.forces:
            sd["forces"] = np.array(self.forces)
        return sd

    def load_state_dict(self, sd: dict) -> None:
        self.time = [float(t) for t in sd["time"]]
        self.fields = list(sd["fields"]) if "fields" in sd else []
        self.radius = list(sd["radius"]) if "radius" in sd else []
        self.energy = [tuple(e) for e in sd["energy"]] if "energy" in sd else []
        self.forces = list(sd["forces"]) if "forces" in sd else []

    def force_series(self, p) -> tuple[np.ndarray, np.ndarray]:
        """(times, the ``component`` of a contact_force probe's resultant) of the samples."""
        f = np.array(self.forces)[:, self._force[p.name]]
        return np.array(self.time), _component(f.T, p.component)

    def series(self, disc: int, field: str) -> tuple[np.ndarray, np.ndarray]:
        f = np.array(self.fields)[:, self._col[int(disc)], FIELDS.index(field)]
        return np.array(self.time), f

    # the signals behind the probes, one history column each ---------------------------
    def signal_columns(self) -> list[tuple[str, str]]:
        """(name, unit) of the history columns: per probe the signal it is computed from:
        ``disc``: the field; ``contact_duration``: the pair's overlap; ``restitution``: the
        pair's relative normal velocity (negative when approaching); ``arrival_speed``: the
        |field| at each of the two discs; ``energy_balance``: its running value."""
        cols = []
        for p in self.probes:
            if p.kind == "disc":
                cols.append((f"probe.{p.name}.{p.field}", FIELD_UNITS[p.field]))
            elif p.kind == "contact_force":
                cols.append((f"probe.{p.name}.force_{p.component}", "kN"))
            elif p.kind == "contact_duration":
                cols.append((f"probe.{p.name}.overlap", "m"))
            elif p.kind == "restitution":
                cols.append((f"probe.{p.name}.normal_velocity", "m/s"))
            elif p.kind == "arrival_speed":
                cols += [(f"probe.{p.name}.abs_{p.field}_{d}", FIELD_UNITS[p.field]) for d in p.discs]
            elif p.kind == "energy_balance":
                cols.append((f"probe.{p.name}.energy_balance", "-"))
        return cols

    def signals(self) -> list[float]:
        """The values of ``signal_columns`` at the last recorded step."""
        out = []
        f = self.fields[-1] if self.fields else None
        for p in self.probes:
            if p.kind == "disc":
                out.append(float(f[self._col[p.disc], FIELDS.index(p.field)]))
                continue
            if p.kind == "contact_force":
                out.append(float(_component(self.forces[-1][self._force[p.name]], p.component)))
                continue
            if p.kind == "energy_balance":
                e = np.array(self.energy)
                out.append(float((e[-1, 0] - e[0, 0]) / max(e[:, 1].max(), np.finfo(float).tiny)))
                continue
            i, j = self._col[p.discs[0]], self._col[p.discs[1]]
            if p.kind == "arrival_speed":
                k = FIELDS.index(p.field)
                out += [abs(float(f[i, k])), abs(float(f[j, k]))]
                continue
            gap = f[j, 0:2] - f[i, 0:2]
            dist = float(np.linalg.norm(gap))
            if p.kind == "contact_duration":
                r = self.radius[-1]
                out.append(float(r[i] + r[j] - dist))
            else:                                          # restitution
                out.append(float((f[j, 4:6] - f[i, 4:6]) @ gap / dist))
        return out

    def values(self) -> dict[str, float]:
        return {p.name: self.value(p) for p in self.probes}

    def value(self, p) -> float:
        t = np.array(self.time)
        if p.kind == "energy_balance":
            e = np.array(self.energy)
            return float((e[-1, 0] - e[0, 0]) / max(e[:, 1].max(), np.finfo(float).tiny))
        if p.kind == "disc":
            _, y = self.series(p.disc, p.field)
            return _reduce(t, y, p.reduce, p.time)
        if p.kind == "contact_force":
            return _reduce(t, self.force_series(p)[1], p.reduce, p.time)
        f, r = np.array(self.fields), np.array(self.radius)
        i, j = self._col[p.discs[0]], self._col[p.discs[1]]
        xi, xj = f[:, i, 0:2], f[:, j, 0:2]
        if p.kind == "arrival_speed":
            k = FIELDS.index(p.field)
            ta, tb = peak_time(t, np.abs(f[:, i, k])), peak_time(t, np.abs(f[:, j, k]))
            distance = float(np.linalg.norm(xj[0] - xi[0]))
            return distance / (tb - ta) if tb != ta else float("inf")
        gap = xj - xi
        dist = np.linalg.norm(gap, axis=1)
        overlap = r[:, i] + r[:, j] - dist
        if not parted(overlap):       # a contact the run did not see end has no duration
            return float("nan")       # or restitution yet (a shortened or stopped run)
        if p.kind == "contact_duration":
            return positive_time(t, overlap)
        if p.kind == "restitution":
            n = gap / dist[:, None]
            vrel = f[:, j, 4:6] - f[:, i, 4:6]
            before, after = float(vrel[0] @ n[0]), float(vrel[-1] @ n[-1])
            return -after / before if before != 0 else float("nan")
        raise ValueError(f"unknown probe kind {p.kind!r}")


def _component(force: np.ndarray, component: str):
    """x, y or the magnitude of force (2,) or (2, k)."""
    return np.hypot(force[0], force[1]) if component == "magnitude" else force["xy".index(component)]


def _force_sides(model, p) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """A contact_force probe's bodies: (the measured discs (n,) bool, the discs whose contacts
    count (n,) bool, the wall segments whose contacts count (segments,) bool)."""
    s = model.state
    measured = np.zeros(s.count, dtype=bool)
    if p.group is not None:
        measured |= s.group == p.group
    else:
        measured[p.disc] = True
    walls = model.scene.walls
    segments = len(walls.wall)
    if p.from_group is not None:
        return measured, s.group == p.from_group, np.zeros(segments, dtype=bool)
    if p.from_wall is not None:
        index = walls.names.index(p.from_wall)
        return measured, np.zeros(s.count, dtype=bool), np.asarray(walls.wall) == index
    return measured, ~measured, np.ones(segments, dtype=bool)


def contact_forces(report, sides) -> np.ndarray:
    """(probes, 2) each contact_force probe's resultant contact force (x, y) on its measured
    discs from the contacts of the last step with its other bodies (``_force_sides``)."""
    out = np.zeros((len(sides), 2))
    force = report.forces_on_first()         # on disc i; on j (or the wall) minus it
    i, j = report.pairs[:, 0], report.pairs[:, 1]
    on_wall = j < 0                          # (j = -1; the segment is report.wall)
    disc_j, i_of_pair = j[~on_wall], i[~on_wall]
    for k, (measured, others, segments) in enumerate(sides):      # (one pass per probe)
        counts = np.zeros(len(report), dtype=bool)       # the pair's second body counts
        counts[~on_wall] = others[disc_j]
        if on_wall.any():
            counts[on_wall] = segments[report.wall[on_wall]]
        first = measured[i] & counts                      # the measured disc is i
        second = np.zeros(len(report), dtype=bool)        # ... or j, and i counts
        second[~on_wall] = measured[disc_j] & others[i_of_pair]
        out[k] = force[first].sum(axis=0) - force[second].sum(axis=0)
    return out


def _reduce(t: np.ndarray, y: np.ndarray, how: str, at: float | None) -> float:
    if how == "final":
        return float(y[-1])
    if how == "max":
        return float(y.max())
    if how == "min":
        return float(y.min())
    if how == "time_of_max":
        return peak_time(t, y)
    if how == "time_of_min":
        return peak_time(t, -y)
    if how == "mean_from":
        keep = t >= at * (1 - 1e-12)
        if not keep.any():
            return float("nan")
        # the mean over time from ``at`` on (the trapezoidal rule: error-controlled steps of
        # varying length weigh as the time they cover), from the value interpolated at ``at``
        # where it falls between two samples (the first sample after it is up to a step
        # late: +1.6e-3 under error control where the exact start gives 4.7e-6)
        first = int(np.argmax(keep))
        if first > 0 and t[first] > at:
            start = float(np.interp(at, t[first - 1:first + 1], y[first - 1:first + 1]))
            t, y = np.concatenate([[at], t[keep]]), np.concatenate([[start], y[keep]])
        else:
            t, y = t[keep], y[keep]
        if len(t) == 1:
            return float(y[0])
        return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)) / (t[-1] - t[0]))
    if how == "at":
        if at > t[-1] * (1 + 1e-12):
            return float("nan")          # the run ended before the requested time
        return float(np.interp(at, t, y))
    raise ValueError(f"unknown reduction {how!r}")
