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
from the centre to it: a disc hitting a wall end or a convex corner). A vertex shared by two
segments of a polyline must count once: the contact of a segment whose t is clamped to a
shared vertex is *inactive* when the neighbouring segment's t is inside (0, 1) (the
neighbour's line contact is the contact), and when both are clamped to it the earlier
segment (whose end it is) keeps it; when the neighbour's nearest point is its other end, the
vertex is this segment's alone.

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


def wall_frame(position, radius, strain, length: float, disc, seg, start, end, previous, following):
    """Contact frame of disc-segment candidates: (distance, dn0, normal, arms, active), in
    the layout of ``contact.geometry.ContactGeometry``; ``active`` (k,) is False where a
    shared vertex belongs to the neighbouring segment (see the module docstring)."""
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
    active = np.ones(disc.shape[0], dtype=bool)
    for at_end, neighbours in ((t <= 0.0, previous), (t >= 1.0, following)):
        other = neighbours[seg]
        shared = at_end & (other >= 0)
        if not np.any(shared):
            continue
        k = np.flatnonzero(shared)
        t_other, _ = _nearest(c[k], start[other[k]], end[other[k]])
        inside = (t_other > 0.0) & (t_other < 1.0)
        # both clamped to the vertex: the segment whose end it is (the previous one) keeps it
        drop = inside | ((t_other >= 1.0) if neighbours is previous else False)
        active[k[drop]] = False
    return dist, dn0, normal, arms, active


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
