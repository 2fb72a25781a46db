"""Disc-wall contacts: candidates and their contact frame.

A disc i touches wall segment s (body n + s, see ``contact.bodies``) at the point p of the
segment nearest its centre c: p = a + t (b - a), t = clamp((c - a).(b - a) / |b - a|^2, 0, 1).
The contact frame is that of a disc-disc contact whose second disc is flat and rigid:

* n = (p - c) / L, L = |p - c|, from the disc towards the wall;
* dn0 = r_i (1 + eps_i) - L (> 0: overlap);
* E = [E_i, E_w], E_i = (cos a, sin a, 0, r_i / l), E_w = (-cos a, -sin a, 0, 0);
* G = [G_i, G_w], G_i = (-sin a, cos a, l_i / l, 0), G_w = (sin a, -cos a, 0, 0), with the
  disc's arm l_i = r_i (1 + eps_i) - dn0 / 2 to the middle of the overlap, as for two discs.

So arms = [r_i, 0, l_i, 0] / l and every contact law applies unchanged; the segment's
increments (its prescribed translation) enter through E_w and G_w.

Ends and corners: t clamped to a vertex makes a contact with the vertex (the normal points
from the centre to it: a disc hitting a wall end or a convex corner). A vertex v must count
once, and only where it is the nearest point of the ground: the contact of a segment whose t
is clamped to v is *inactive* when another candidate segment of the disc passes through v
(a neighbour in the polyline, another wall's end at v, a wall v lies on) and that segment's
nearest point is elsewhere (its line contact, or a farther vertex of a short segment, is
the contact) or is v as a line contact, and when both are clamped to v the earlier
candidate keeps it (``_vertex_held``).

``WallList`` is the Verlet list of disc-segment candidates, rebuilt when discs and walls
have moved far enough that a pair outside the list could have come within the margin.
"""
from __future__ import annotations

import numpy as np

_EMPTY = np.zeros(0, dtype=np.int64)


def _nearest(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(t (k,), nearest point p (k, 2)) of segments a->b to points c (all (k, 2))."""
    ab = b - a
    t = np.einsum("ki,ki->k", c - a, ab) / np.einsum("ki,ki->k", ab, ab)
    t = np.clip(t, 0.0, 1.0)
    return t, a + t[:, None] * ab


def nearest_point(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(k, 2) nearest points of segments a->b to points c."""
    return _nearest(c, a, b)[1]


def wall_candidates(position, radius, start, end, cutoff: float) -> tuple[np.ndarray, np.ndarray]:
    """(disc, segment) pairs with gap = |c - p| - r < cutoff, sorted by (disc, segment).
    ``radius`` is the current radius. One ball query per segment (around its midpoint, wide
    enough for the whole segment), then the exact distance."""
    n, s = radius.shape[0], start.shape[0]
    if n == 0 or s == 0:
        return _EMPTY, _EMPTY
    from scipy.spatial import cKDTree      # (here: a scene without walls does not load it)
    tree = cKDTree(position, balanced_tree=False, compact_nodes=False)
    mid, half = 0.5 * (start + end), 0.5 * np.hypot(*(end - start).T)
    lists = tree.query_ball_point(mid, half + float(radius.max()) + cutoff)
    counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=s)
    if not counts.sum():
        return _EMPTY, _EMPTY
    disc = np.concatenate([np.asarray(x, dtype=np.int64) for x in lists])
    seg = np.repeat(np.arange(s, dtype=np.int64), counts)
    _, p = _nearest(position[disc], start[seg], end[seg])
    gap = np.hypot(*(p - position[disc]).T) - radius[disc]
    keep = gap < cutoff
    disc, seg = disc[keep], seg[keep]
    order = np.lexsort((seg, disc))
    return disc[order], seg[order]


def wall_frame(position, radius, strain, length: float, disc, seg, start, end):
    """Contact frame of disc-segment candidates: (distance, dn0, normal, arms, active), in
    the layout of ``contact.geometry.ContactGeometry``; ``active`` (k,) is False for a vertex
    contact that another candidate of the disc holds (``_vertex_held``)."""
    c = position[disc]
    t, p = _nearest(c, start[seg], end[seg])
    vec = p - c
    dist = np.hypot(vec[:, 0], vec[:, 1])
    ri = radius[disc] * (1.0 + strain[disc])
    dn0 = ri - dist
    zero = np.zeros_like(dn0)
    arms = np.stack([radius[disc], zero, ri - 0.5 * dn0, zero], axis=1) / length
    with np.errstate(invalid="ignore", divide="ignore"):    # centre on the segment: no normal
        normal = vec / dist[:, None]                       # (NaN; refused as an overlap)
    active = ~_vertex_held(disc, seg, t, p, start, end, radius)
    return dist, dn0, normal, arms, active


#: two points closer than this fraction of the disc's radius are the same point
SAME_POINT = 1e-9


def _vertex_held(disc, seg, t, p, start, end, radius) -> np.ndarray:
    """(k,) bool: the candidates whose nearest point p is a vertex v (t clamped to 0 or 1)
    that another candidate of the same disc holds, on a segment S through v (of any wall: a
    neighbour in the polyline, another wall's end at v, a wall v lies on): S's nearest point
    is elsewhere (the disc faces S's interior or a farther part of S: v is not the nearest
    point of the ground there), or S's nearest point is v as well and S's contact is a line
    contact or an earlier candidate's vertex contact (a vertex counts once)."""
    k = disc.shape[0]
    held = np.zeros(k, dtype=bool)
    vertex = np.flatnonzero((t <= 0.0) | (t >= 1.0))
    if vertex.size == 0 or k < 2:
        return held
    # every other candidate Y of the disc of each vertex candidate X (the candidates are
    # sorted by disc: each disc's run is [first, first + count))
    first = np.searchsorted(disc, disc[vertex], side="left")
    count = np.searchsorted(disc, disc[vertex], side="right") - first
    x = np.repeat(vertex, count)
    y = np.repeat(first - np.cumsum(count) + count, count) + np.arange(int(count.sum()))
    keep = x != y
    x, y = x[keep], y[keep]
    if not x.size:
        return held
    tol = SAME_POINT * radius[disc[x]]
    _, on = _nearest(p[x], start[seg[y]], end[seg[y]])             # v's nearest point on S
    through = np.hypot(*(on - p[x]).T) <= tol
    elsewhere = np.hypot(*(p[y] - p[x]).T) > tol
    line = (t[y] > 0.0) & (t[y] < 1.0)
    drop = through & (elsewhere | line | (y < x))
    held[x[drop]] = True
    return held


class WallList:
    """Disc-segment candidates within ``margin + skin``, rebuilt only when needed."""

    def __init__(self, skin: float):
        self.skin = float(skin)
        self.builds = 0
        self._cutoff = -np.inf
        self._position = self._radius = self._start = None
        self._disc, self._seg = _EMPTY, _EMPTY

    def approach(self, position, radius, start) -> float:
        """Bound on how much any disc-segment gap has shrunk since the build: the largest
        disc movement |x - x_build| + |r - r_build| plus the largest segment movement."""
        if self._position is None or self._position.shape != position.shape:
            return np.inf
        dx = position - self._position
        moved = np.sqrt(dx[:, 0] ** 2 + dx[:, 1] ** 2) + np.abs(radius - self._radius)
        dw = start - self._start
        return float(moved.max(initial=0.0)) + float(np.hypot(dw[:, 0], dw[:, 1]).max(initial=0.0))

    @property
    def listed(self) -> tuple[np.ndarray, np.ndarray]:
        return self._disc, self._seg

    def pairs(self, position, radius, start, end, margin: float):
        """(disc, segment, rebuilt) of the listed candidates."""
        rebuilt = self.approach(position, radius, start) + margin >= self._cutoff
        if rebuilt:
            self._cutoff = margin + self.skin
            self._disc, self._seg = wall_candidates(position, radius, start, end, self._cutoff)
            self._position, self._radius, self._start = position.copy(), radius.copy(), start.copy()
            self.builds += 1
        return self._disc, self._seg, rebuilt

    def state_dict(self) -> dict:
        sd = {"disc": self._disc, "segment": self._seg, "cutoff": self._cutoff, "builds": self.builds}
        if self._position is not None:
            sd.update(position=self._position, radius=self._radius, start=self._start)
        return sd

    def load_state_dict(self, sd: dict) -> None:
        self._disc, self._seg = np.asarray(sd["disc"]), np.asarray(sd["segment"])
        self._position, self._radius = sd.get("position"), sd.get("radius")
        self._start = sd.get("start")
        self._cutoff, self.builds = float(sd["cutoff"]), int(sd["builds"])
