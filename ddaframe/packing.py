"""Packings: random polydisperse discs in a region, disc files and series frames as `discs`
entries, and the gravity deposit behind ``ddaframe pack`` (docs/packings.md).

Three kinds of `discs` entry are built here (``ddaframe.scene.build`` imports this module
only for a scene that has one of them, so other scenes pay nothing):

* ``{packing: {...}}`` (``schema.Packing``): radii from a distribution (uniform, truncated
  lognormal, or a table of sizes with fractions by number or by area), placed by random
  sequential addition in a box or a simple polygon, largest first, vectorised in batches
  (each round tests a block of candidate centres of many discs at once with k-d trees). No
  disc overlaps another (``min_gap`` apart) or crosses the region's boundary, so the
  initial-overlap check ``health.max_initial_overlap`` holds whatever its value. Random
  placement jams near a solid fraction of 0.5 (measured in docs/packings.md); a target it
  cannot reach within ``ATTEMPTS_PER_DISC`` candidate centres per disc is a one-line error.
* ``{file: deposit.csv}``: a disc file (CSV, ``FILE_COLUMNS``), as ``write_disc_file`` and
  ``ddaframe pack`` write it.
* ``{series: {path, frame}}``: a frame of a previous run's ParaView series
  (``ddaframe.series``): centres, radii, velocities, angular velocities, strains, and the
  material and group names from ``series/legend.json``.

Problems are raised as ``EntryProblem`` (the field inside the entry, what is wrong, the value,
what is allowed); the scene builder turns them into its one-line ``SceneError``.
"""
from __future__ import annotations

import csv
import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ddaframe import kernels
from ddaframe.errors import one_line

#: candidate centres tried per disc (on average over the packing) before random placement
#: gives up: the "attempts" of the error message
ATTEMPTS_PER_DISC = 1000
#: candidate centres tested in one round at most (memory of a round: a few times this)
ROUND_CANDIDATES = 1 << 17
#: a round places only discs of radius within this factor of the largest one left, so a
#: larger disc never loses its place to a much smaller one
BAND = 0.9
#: |sum(fractions) - 1| allowed in a radius table (the fractions are then normalised)
FRACTION_TOLERANCE = 1e-6
#: a disc's distance to another (and to the region's boundary) is refused below
#: (r_i + r_j + gap) (1 + this): round-off never makes an accepted pair overlap
SAFETY = 1e-12

#: columns of a disc file: required, then optional with their default
FILE_COLUMNS = ("x", "y", "radius", "material")
OPTIONAL_COLUMNS = {"group": "", "vx": 0.0, "vy": 0.0, "angular_velocity": 0.0, "strain": 0.0,
                    "strain_rate": 0.0}
#: the columns write_disc_file writes, in order
WRITTEN_COLUMNS = ("x", "y", "radius", "material", "group", "vx", "vy", "angular_velocity", "strain",
                   "strain_rate")


class EntryProblem(Exception):
    """A problem of a `discs` entry built here: ``field`` is the path inside the entry
    (``("solid_fraction",)``; ``()`` for the entry itself)."""

    def __init__(self, field: tuple, problem: str, value: Any, allowed: str = ""):
        super().__init__(problem)
        self.field, self.problem, self.value, self.allowed = tuple(field), problem, value, allowed


@dataclass
class EntryDiscs:
    """The discs of one entry, one row each."""

    center: np.ndarray             # (k, 2)
    radius: np.ndarray             # (k,)
    material: np.ndarray           # (k,) index into the scene's material names
    group: np.ndarray              # (k,) str
    velocity: np.ndarray           # (k, 2)
    angular_velocity: np.ndarray   # (k,)
    strain: np.ndarray             # (k,)
    strain_rate: np.ndarray        # (k,)


def entry_discs(kind: str, spec, folder: Path, material_names: tuple[str, ...]) -> EntryDiscs:
    """The discs of a `discs` entry ``{kind: spec}`` (kind packing, file or series);
    ``folder``: where relative paths start (the scene file's folder)."""
    if kind == "packing":
        if spec.material not in material_names:
            raise EntryProblem(("material",), "unknown material", spec.material, _one_of(material_names))
        center, radius = random_packing(spec).center_radius()
        k = radius.shape[0]
        return EntryDiscs(center, radius, np.full(k, material_names.index(spec.material), np.int64),
                          np.repeat(np.array([spec.group], dtype=np.str_), k),
                          np.tile(np.array(spec.velocity, float), (k, 1)), np.zeros(k), np.zeros(k), np.zeros(k))
    if kind == "file":
        return read_disc_file(_resolve(folder, spec), material_names, shown=spec)
    if kind == "series":
        return read_series_frame(_resolve(folder, spec.path), spec.frame, material_names, shown=spec.path)
    raise ValueError(f"not a packing entry: {kind!r}")


def entry_files(kind: str, spec, folder: Path) -> tuple[Path, ...]:
    """The files a `discs` entry ``{kind: spec}`` reads (``entry_discs``): a disc file, or a
    series frame's series.pvd, VTU file and legend.json; none for a packing."""
    if kind == "file":
        return (_resolve(folder, spec),)
    if kind == "series":
        return _series_frame(_resolve(folder, spec.path), spec.frame, spec.path)[2]
    return ()


def _resolve(folder: Path, name: str) -> Path:
    path = Path(name).expanduser()
    return path if path.is_absolute() else Path(folder) / path


def _one_of(names) -> str:
    return "one of " + ", ".join(repr(n) for n in names)


# ===================================================================== radii


def _table_weights(table) -> tuple[np.ndarray, np.ndarray]:
    """(radii, number fraction of each) of a radius table."""
    radii = np.array(table.radii, dtype=np.float64)
    f = np.array(table.fractions, dtype=np.float64)
    f = f / f.sum()
    if table.by == "area":              # area fraction f_k -> number fraction ∝ f_k / r_k^2
        f = f / radii**2
        f = f / f.sum()
    return radii, f


def _apportion(weights: np.ndarray, total: int) -> np.ndarray:
    """Whole counts summing to ``total`` closest to total * weights (largest remainder)."""
    ideal = total * weights
    counts = np.floor(ideal).astype(np.int64)
    short = total - int(counts.sum())
    if short > 0:
        order = np.argsort(-(ideal - counts), kind="stable")
        counts[order[:short]] += 1
    return counts


def _table_counts_for_area(radii: np.ndarray, number: np.ndarray, target: float) -> np.ndarray:
    """Counts per size whose total area is within half the largest disc's area of
    ``target`` and whose area split is the table's (each count within one of exact)."""
    area = np.pi * radii**2
    ideal = target * number / float(np.sum(number * area))    # n_k, not whole
    counts = np.floor(ideal).astype(np.int64)
    deficit = target - float(np.sum(counts * area))
    for k in np.argsort(-(ideal - counts), kind="stable"):
        if deficit > 0.5 * area[k]:        # adding one of size k brings the area closer
            counts[k] += 1
            deficit -= area[k]
    return counts


class _Radii:
    """Draws radii of a ``schema.RadiusDistribution``."""

    def __init__(self, dist):
        self.dist = dist
        if dist.lognormal is not None:
            from scipy.special import ndtr
            ln = dist.lognormal
            self.mu, self.sigma = math.log(ln.median), ln.sigma
            lo = 0.0 if ln.min is None else float(ndtr((math.log(ln.min) - self.mu) / self.sigma))
            hi = 1.0 if ln.max is None else float(ndtr((math.log(ln.max) - self.mu) / self.sigma))
            if not hi - lo > 1e-12:
                raise EntryProblem(("radius", "lognormal"), f"[min, max] holds a probability of "
                                   f"{max(hi - lo, 0.0):.3g} of this lognormal (median {ln.median:g}, "
                                   f"sigma {ln.sigma:g})", {"min": ln.min, "max": ln.max},
                                   "a range [min, max] around the median")
            self.lo, self.hi = lo, hi

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        d = self.dist
        if d.uniform is not None:
            return rng.uniform(d.uniform.min, d.uniform.max, n) if d.uniform.max > d.uniform.min \
                else np.full(n, float(d.uniform.min))
        from scipy.special import ndtri  # inverse CDF of the truncated normal of ln r
        u = self.lo + (self.hi - self.lo) * rng.random(n)
        r = np.exp(self.mu + self.sigma * ndtri(u))
        ln = d.lognormal                    # the cuts hold exactly, whatever the round-off
        return np.clip(r, ln.min if ln.min is not None else 0.0, ln.max if ln.max is not None else np.inf)

    def largest(self) -> float | None:
        d = self.dist
        if d.uniform is not None:
            return float(d.uniform.max)
        if d.table is not None:
            return float(max(r for r, f in zip(d.table.radii, d.table.fractions) if f > 0))
        return d.lognormal.max


def packing_radii(spec, area: float, rng: np.random.Generator) -> np.ndarray:
    """The radii of a packing, before placement: ``spec.count`` of them, or as many as make
    ``spec.solid_fraction`` of ``area`` (within half a disc's area: the disc that crosses the
    target is kept when that is closer)."""
    from ddaframe.scene.build import MAX_DISCS
    dist = spec.radius
    if dist.table is not None:
        radii, number = _table_weights(dist.table)
        if spec.count is not None:
            counts = _apportion(number, spec.count)
        else:
            counts = _table_counts_for_area(radii, number, spec.solid_fraction * area)
            if counts.sum() > MAX_DISCS:
                raise EntryProblem(("solid_fraction",), f"would make {int(counts.sum()):,} discs",
                                   spec.solid_fraction, f"at most {MAX_DISCS:,} discs in a scene")
        return np.repeat(radii, counts)
    sampler = _Radii(dist)
    if spec.count is not None:
        return sampler.draw(rng, spec.count)
    target = spec.solid_fraction * area
    parts, total, chunk = [], 0.0, 1024
    while True:
        r = sampler.draw(rng, chunk)
        cum = total + np.cumsum(np.pi * r * r)
        k = int(np.searchsorted(cum, target))          # first index with cum >= target
        if k < chunk:
            before = total if k == 0 else cum[k - 1]
            keep = k + 1 if cum[k] - target < target - before else k
            parts.append(r[:keep])
            break
        parts.append(r)
        total = float(cum[-1])
        if sum(p.shape[0] for p in parts) > MAX_DISCS:
            raise EntryProblem(("solid_fraction",), f"would make more than {MAX_DISCS:,} discs",
                               spec.solid_fraction, f"at most {MAX_DISCS:,} discs in a scene")
        chunk *= 2
    return np.concatenate(parts)


# ===================================================================== regions


class Region:
    """A box or a simple polygon (``schema.Region``): area, bounds, and where a disc of
    radius r may have its centre (inside, at least r from the boundary)."""

    def __init__(self, region):
        if region.box is not None:
            x0, y0, x1, y1 = map(float, region.box)
            self.vertices = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
            self.is_box = True
        else:
            self.vertices = np.array(region.polygon, dtype=np.float64)
            self.is_box = False
            _check_polygon(self.vertices)
        v = self.vertices
        self.lower, self.upper = v.min(axis=0), v.max(axis=0)
        w = np.roll(v, -1, axis=0)
        self.area = 0.5 * abs(float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1])))
        self.a, self.edge = v, w - v            # edge k: a[k] + t edge[k], t in [0, 1]

    def describe(self) -> str:
        if self.is_box:
            (x0, y0), (x1, y1) = self.lower, self.upper
            return f"box {x1 - x0:g} x {y1 - y0:g} m"
        return f"polygon of {len(self.vertices)} vertices, area {self.area:g} m^2"

    def fits(self, r: float) -> bool:
        """Whether a disc of radius r can fit inside the bounds (necessary, not sufficient
        for a polygon)."""
        return bool(np.all(self.upper - self.lower >= 2.0 * r))

    def sample(self, rng: np.random.Generator, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One candidate centre per radius: uniform where a disc of that radius fits inside
        the bounds; and whether the disc lies inside the region."""
        lo = self.lower + r[:, None]
        span = np.maximum((self.upper - self.lower) - 2.0 * r[:, None], 0.0)
        pts = lo + span * rng.random((r.shape[0], 2))
        if self.is_box:
            pts = np.minimum(np.maximum(pts, lo), self.upper - r[:, None])
            return pts, np.ones(r.shape[0], dtype=bool)
        return pts, self.contains(pts, r)

    def contains(self, pts: np.ndarray, r: np.ndarray | float = 0.0) -> np.ndarray:
        """Whether each disc (centre pts, radius r) lies inside the region."""
        r = np.broadcast_to(np.asarray(r, dtype=np.float64), pts.shape[:1])
        out = np.empty(pts.shape[0], dtype=bool)
        step = max(1, 4_000_000 // len(self.a))
        for s in range(0, pts.shape[0], step):
            p, rr = pts[s:s + step], r[s:s + step]
            out[s:s + step] = _inside_polygon(p, self.a, self.edge) & \
                (_edge_distance(p, self.a, self.edge) >= rr * (1.0 + SAFETY))
        return out


def _inside_polygon(p: np.ndarray, a: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """Crossing-number test of points p (k, 2) against the polygon of edges a + t edge."""
    ax, ay, bx, by = a[:, 0], a[:, 1], a[:, 0] + edge[:, 0], a[:, 1] + edge[:, 1]
    px, py = p[:, 0:1], p[:, 1:2]
    crosses = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_at = ax + (py - ay) * (bx - ax) / (by - ay)
    return (np.count_nonzero(crosses & (px < x_at), axis=1) % 2) == 1


def _edge_distance(p: np.ndarray, a: np.ndarray, edge: np.ndarray) -> np.ndarray:
    """Distance of points p (k, 2) to the nearest edge."""
    rel = p[:, None, :] - a[None, :, :]
    t = np.clip(np.sum(rel * edge, axis=2) / np.sum(edge * edge, axis=1), 0.0, 1.0)
    d = rel - t[:, :, None] * edge
    return np.sqrt(np.min(np.sum(d * d, axis=2), axis=1))


def _check_polygon(v: np.ndarray) -> None:
    """A simple polygon: no repeated consecutive vertex, a non-zero area, no two edges
    crossing or touching (except neighbours at their shared vertex)."""
    field = ("region", "polygon")
    w = np.roll(v, -1, axis=0)
    e = w - v
    zero = np.flatnonzero(np.all(e == 0, axis=1))
    if zero.size:
        k = int(zero[0])
        raise EntryProblem(field + (k,), f"vertex {k} repeats the next one", v[k].tolist(),
                           "a simple polygon: distinct consecutive vertices")
    n = len(v)

    def orient(p, q, r):
        return np.sign((q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
                       - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0]))

    i, j = np.triu_indices(n, k=1)
    adjacent = (j == i + 1) | ((i == 0) & (j == n - 1))
    i, j = i[~adjacent], j[~adjacent]
    p1, q1, p2, q2 = v[i], w[i], v[j], w[j]
    o1, o2, o3, o4 = orient(p1, q1, p2), orient(p1, q1, q2), orient(p2, q2, p1), orient(p2, q2, q1)
    cross = (o1 * o2 <= 0) & (o3 * o4 <= 0)
    collinear = (o1 == 0) & (o2 == 0)       # on one line: they meet only if their spans overlap
    if np.any(collinear):
        lo1, hi1 = np.minimum(p1, q1), np.maximum(p1, q1)
        lo2, hi2 = np.minimum(p2, q2), np.maximum(p2, q2)
        overlap = np.all((lo1 <= hi2) & (lo2 <= hi1), axis=1)
        cross = np.where(collinear, overlap, cross)
    if np.any(cross):
        k = int(np.argmax(cross))
        raise EntryProblem(field, f"edges {int(i[k])} and {int(j[k])} cross: the polygon is not simple",
                           v.tolist(), "a simple polygon (vertices in order, no edge crossing another)")
    # neighbouring edges folding back onto each other (a spike of zero width)
    prev = np.roll(e, 1, axis=0)
    fold = (prev[:, 0] * e[:, 1] - prev[:, 1] * e[:, 0] == 0) & (np.sum(prev * e, axis=1) < 0)
    if np.any(fold):
        k = int(np.argmax(fold))
        raise EntryProblem(field + (k,), f"the edges at vertex {k} fold back onto each other",
                           v[k].tolist(), "a simple polygon (no edge folding back)")
    if float(np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1])) == 0:
        raise EntryProblem(field, "the polygon has no area", v.tolist(), "a simple polygon of non-zero area")


# ===================================================================== placement


@dataclass
class Packing:
    """A random packing: discs sorted by radius, largest first."""

    center: np.ndarray
    radius: np.ndarray
    region: Region
    attempts: int              # candidate centres tried (each disc's until its first fit)
    rounds: int

    def center_radius(self) -> tuple[np.ndarray, np.ndarray]:
        return self.center, self.radius

    @property
    def solid_fraction(self) -> float:
        return float(np.sum(np.pi * self.radius**2)) / self.region.area


def random_packing(spec) -> Packing:
    """Random sequential addition of the radii of ``spec`` (a ``schema.Packing``) into its
    region: every disc inside the region, no two closer than r_i + r_j + min_gap.

    The discs go largest first. A round takes the next discs still without a place (as
    many as are placed already, at least 64), draws K candidate centres for each, tests
    them all against the placed discs (one k-d tree query of candidate-placed pairs),
    gives each disc its first free candidate, and of two new discs that overlap keeps the
    larger (the earlier); a round holds only discs of radius within ``BAND`` of its first;
    K doubles while fewer than a quarter of the discs of a round find a place (and halves
    while more than three quarters do). A disc's attempts are its candidates up to its
    first free one, as sequential addition would count them; they are capped at
    ``ATTEMPTS_PER_DISC`` per disc in all, and placement stops early when the rate of the
    last rounds says the cap would be far exceeded (``_hopeless``)."""
    from scipy.spatial import cKDTree
    rng = np.random.default_rng(spec.seed)
    region = Region(spec.region)
    radii = packing_radii(spec, region.area, rng)
    radii = np.sort(radii, kind="stable")[::-1].copy()
    n = radii.shape[0]
    gap = float(spec.min_gap)
    if n and not region.fits(float(radii[0])):
        raise EntryProblem(("radius",), f"a radius of {radii[0]:g} m does not fit in the region "
                           f"({region.describe()})", _shown(spec.radius),
                           "radii below half the region's width and height")
    covered = float(np.sum(np.pi * radii**2)) / region.area
    if spec.count is not None and covered >= 1.0:      # (refused at once: placement ran for minutes)
        raise EntryProblem(("count",), f"{n:,} discs cover {covered:.3g} times the region's area "
                           f"({region.describe()}): no placement fits them", spec.count,
                           f"fewer or smaller discs or a larger region ({JAMMING})")
    center = np.full((n, 2), np.nan)
    placed = np.zeros(n, dtype=bool)
    pending = np.arange(n)
    budget = ATTEMPTS_PER_DISC * max(n, 1)
    attempts = rounds = 0
    tries = 1
    tree = None
    recent: list[tuple[int, int]] = []         # (discs placed, attempts) of the last rounds
    while pending.size:
        rounds += 1
        before = attempts
        count = int(np.count_nonzero(placed))
        size = min(pending.size, max(64, count), max(1, ROUND_CANDIDATES // tries))
        batch = pending[:size]
        batch = batch[radii[batch] >= BAND * radii[batch[0]]]      # the largest first
        size = batch.size
        disc = np.repeat(batch, tries)
        r = radii[disc]
        pts, free = region.sample(rng, r)
        if tree is not None:
            free &= ~_hits(tree, center[placed], radii[placed], pts, r, gap)
        free = free.reshape(size, tries)
        found = free.any(axis=1)
        first = np.argmax(free, axis=1)
        attempts += int(np.sum(np.where(found, first + 1, tries)))
        chosen = batch[found]
        cpts = pts.reshape(size, tries, 2)[found, first[found]]
        if chosen.size > 1:                   # new discs overlapping each other: the earlier stays
            keep = ~_hits_within(cpts, radii[chosen], gap)
            chosen, cpts = chosen[keep], cpts[keep]
        center[chosen] = cpts
        placed[chosen] = True
        if chosen.size:
            tree = cKDTree(center[placed])
        pending = pending[~placed[pending]]
        if chosen.size < 0.25 * size and tries < 4096:
            tries *= 2
        elif chosen.size > 0.75 * size and tries > 1:
            tries //= 2
        recent = (recent + [(int(chosen.size), attempts - before)])[-8:]
        if pending.size and (attempts >= budget or _hopeless(recent, pending, radii, budget - attempts,
                                                             attempts >= 0.1 * budget)):
            raise _unreachable(spec, Packing(center[placed], radii[placed], region, attempts, rounds), n)
    return Packing(center, radii, region, attempts, rounds)


def _hopeless(recent, pending: np.ndarray, radii: np.ndarray, left: int, late: bool) -> bool:
    """Whether, at the rate of the last rounds (discs placed per attempt), the discs left of
    the current radius band need more than 4 times the attempts left (the rate only falls
    within a band: each disc placed takes away free area). Judged only once a tenth of the
    budget is spent."""
    if not late:
        return False
    placed, tried = sum(p for p, _ in recent), sum(a for _, a in recent)
    band = int(np.count_nonzero(radii[pending] >= BAND * radii[pending[0]]))
    rate = max(placed, 1) / max(tried, 1)        # none placed: below 1 per `tried`
    return band / rate > 4 * left


def _hits(tree, centers: np.ndarray, radii: np.ndarray, pts: np.ndarray, r: np.ndarray,
          gap: float) -> np.ndarray:
    """Whether each candidate disc (pts, r) comes closer than the gap to a placed disc."""
    from scipy.spatial import cKDTree
    reach = float(r.max()) + float(radii.max()) + gap
    pairs = cKDTree(pts).sparse_distance_matrix(tree, reach, output_type="ndarray")
    hit = np.zeros(pts.shape[0], dtype=bool)
    if pairs.size:
        i, j, d = pairs["i"], pairs["j"], pairs["v"]
        close = d < (r[i] + radii[j] + gap) * (1.0 + SAFETY)
        hit[i[close]] = True
    return hit


def _hits_within(pts: np.ndarray, r: np.ndarray, gap: float) -> np.ndarray:
    """Whether each disc comes too close to an earlier one of the same list."""
    from scipy.spatial import cKDTree
    pairs = cKDTree(pts).query_pairs(2.0 * float(r.max()) + gap, output_type="ndarray")
    hit = np.zeros(pts.shape[0], dtype=bool)
    if pairs.size:
        i, j = pairs[:, 0], pairs[:, 1]
        d = np.hypot(*(pts[i] - pts[j]).T)
        close = d < (r[i] + r[j] + gap) * (1.0 + SAFETY)
        hit[np.maximum(i, j)[close]] = True
    return hit


def _shown(model) -> Any:
    """A schema model as the plain mapping it was written as (for messages)."""
    return model.model_dump(exclude_none=True) if hasattr(model, "model_dump") else model


#: what random placement reaches (measured: docs/packings.md)
JAMMING = ("random placement reaches a solid fraction of about 0.52 with discs of one size, up "
           "to 0.6-0.75 with wider size distributions, docs/packings.md")


def _unreachable(spec, partial: Packing, n: int) -> EntryProblem:
    reached = partial.solid_fraction
    tried = f"after {partial.attempts:,} attempts (placement stalls: the budget is {ATTEMPTS_PER_DISC} per disc)"
    denser = "deposit under gravity with `ddaframe pack` for denser packings"
    if spec.count is not None:
        return EntryProblem(("count",), f"placed {partial.radius.shape[0]:,} of {n:,} discs (solid fraction "
                            f"{reached:.3f} of the region) {tried}", spec.count,
                            f"fewer or smaller discs or a larger region ({JAMMING}); {denser}")
    return EntryProblem(("solid_fraction",), f"reached {reached:.3f} {tried}", spec.solid_fraction,
                        f"{JAMMING}; {denser}")


def reachable_solid_fraction(packing: dict, low: float = 0.05, high: float = 0.95,
                             tolerance: float = 0.005) -> float:
    """The largest `solid_fraction` that a packing entry (a mapping as in the scene,
    without `count` and `solid_fraction`) reaches, by bisection to ``tolerance``: the
    numbers of docs/packings.md."""
    from ddaframe.scene import schema
    if not _reaches(schema, packing, low):
        return 0.0
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        low, high = (mid, high) if _reaches(schema, packing, mid) else (low, mid)
    return low


def _reaches(schema, packing: dict, fraction: float) -> bool:
    try:
        random_packing(schema.Packing.model_validate({**packing, "solid_fraction": fraction}))
    except EntryProblem as p:
        if p.field == ("solid_fraction",):
            return False
        raise
    return True


# ===================================================================== disc files


def read_disc_file(path: Path, material_names: tuple[str, ...], shown: str | None = None) -> EntryDiscs:
    """The discs of a disc file (CSV with a header; ``FILE_COLUMNS`` required,
    ``OPTIONAL_COLUMNS`` optional, in any order; lines starting with ``#`` are comments).
    ``shown``: the name used in messages (as the scene gives it)."""
    name = shown if shown is not None else str(path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:      # -sig: a spreadsheet's BOM
            rows = list(_csv_rows(csv.reader(f)))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise EntryProblem((), f"cannot read the disc file: {one_line(exc)}", name,
                           "a CSV file (path relative to the scene file) with the header "
                           + ", ".join(FILE_COLUMNS) + " [, " + ", ".join(OPTIONAL_COLUMNS) + "]") from None
    if not rows:
        raise EntryProblem((), "the disc file is empty", name, "a header line "
                           + ",".join(FILE_COLUMNS) + " then one line per disc")
    header_line, header = rows[0]
    header = [h.strip() for h in header]
    known = FILE_COLUMNS + tuple(OPTIONAL_COLUMNS)
    where = f"{name} line {header_line}"
    for h in header:
        if h not in known:
            raise EntryProblem((), f"{where}: unknown column {h!r}", name, "columns " + ", ".join(known))
        if header.count(h) > 1:
            raise EntryProblem((), f"{where}: column {h!r} twice", name, "each column once")
    for h in FILE_COLUMNS:
        if h not in header:
            raise EntryProblem((), f"{where}: no column {h!r}", name,
                               "the columns " + ", ".join(FILE_COLUMNS) + " (and optionally "
                               + ", ".join(OPTIONAL_COLUMNS) + ")")
    if ("vx" in header) != ("vy" in header):
        raise EntryProblem((), f"{where}: column {'vx' if 'vx' in header else 'vy'!r} without "
                           f"{'vy' if 'vx' in header else 'vx'!r}", name, "both vx and vy, or neither")
    body = rows[1:]
    if not body:
        raise EntryProblem((), f"{name}: no disc after the header (line {header_line})", name,
                           "one line per disc after the header")
    for line, row in body:
        if len(row) != len(header):
            raise EntryProblem((), f"{name} line {line}: {len(row)} values, the header has "
                               f"{len(header)} columns", name, "one value per column")
    cols = {h: [row[k] for _, row in body] for k, h in enumerate(header)}
    lines = [line for line, _ in body]

    def numbers(column: str, check=None, allowed: str = "a finite number") -> np.ndarray:
        if column not in cols:
            return np.full(len(body), float(OPTIONAL_COLUMNS[column]))
        text = cols[column]
        try:
            values = np.array(text, dtype=np.float64)
        except ValueError:
            values = None
        bad = None
        if values is None:
            for k, t in enumerate(text):
                try:
                    float(t)
                except ValueError:
                    bad = k
                    break
        else:
            wrong = ~np.isfinite(values)
            if check is not None:
                wrong |= ~check(values)
            if wrong.any():
                bad = int(np.argmax(wrong))
        if bad is not None:
            raise EntryProblem((), f"{name} line {lines[bad]}: {column} is {text[bad].strip()!r}", name,
                               f"{column}: {allowed}")
        return values

    material = np.empty(len(body), dtype=np.int64)
    index = {m: k for k, m in enumerate(material_names)}
    for k, m in enumerate(cols["material"]):
        m = m.strip()
        if m not in index:
            raise EntryProblem((), f"{name} line {lines[k]}: unknown material {m!r}", name,
                               _one_of(material_names) + " (the scene's materials)")
        material[k] = index[m]
    x, y = numbers("x"), numbers("y")
    group = np.array([g.strip() for g in cols["group"]] if "group" in cols else [""] * len(body), dtype=np.str_)
    return EntryDiscs(
        center=np.column_stack([x, y]),
        radius=numbers("radius", lambda v: v > 0, "a number > 0"),
        material=material,
        group=group,
        velocity=np.column_stack([numbers("vx"), numbers("vy")]),
        angular_velocity=numbers("angular_velocity"),
        strain=numbers("strain", lambda v: v > -1, "a number > -1"),
        strain_rate=numbers("strain_rate"),
    )


def _csv_rows(reader):
    """(line number, row) of the rows that are neither blank nor comments (``#``)."""
    for row in reader:
        if not row or all(not c.strip() for c in row) or row[0].lstrip().startswith("#"):
            continue
        yield reader.line_num, row


def disc_columns(source, material_names=None, select=None) -> tuple[dict, tuple[str, ...]]:
    """The columns of ``WRITTEN_COLUMNS`` as arrays, from a Model (its current state), a
    ResolvedScene (its initial discs), a DiscState or resolved Discs (then with
    ``material_names``); ``select``: indices of the discs to keep."""
    from ddaframe.scene.resolved import Discs, ResolvedScene
    if hasattr(source, "state") and hasattr(source, "scene"):          # a Model
        material_names = source.scene.materials.names if material_names is None else material_names
        source = source.state
    elif isinstance(source, ResolvedScene):
        material_names = source.materials.names if material_names is None else material_names
        source = source.discs
    if material_names is None:
        raise TypeError("material_names is needed for a DiscState or Discs")
    if isinstance(source, Discs):
        cols = {"x": source.center[:, 0], "y": source.center[:, 1], "radius": source.radius,
                "material": source.material, "group": source.group, "vx": source.velocity[:, 0],
                "vy": source.velocity[:, 1], "angular_velocity": source.angular_velocity,
                "strain": source.strain, "strain_rate": source.strain_rate}
    else:                                                              # a DiscState
        n = source.count
        group = np.asarray(source.group, dtype=str)
        cols = {"x": source.position[:, 0], "y": source.position[:, 1], "radius": source.radius,
                "material": source.material, "group": group if group.shape[0] == n else np.full(n, ""),
                "vx": source.velocity[:, 0], "vy": source.velocity[:, 1],
                "angular_velocity": source.angular_velocity, "strain": source.strain,
                "strain_rate": source.strain_rate}
    if select is not None:
        cols = {k: np.asarray(v)[select] for k, v in cols.items()}
    return cols, tuple(material_names)


def write_disc_file(path, source, material_names=None, select=None, comment: str | None = None) -> Path:
    """Write a disc file that ``{file: ...}`` reads back exactly: the columns
    ``WRITTEN_COLUMNS``, floats as ``repr`` (the shortest text that reads back to the same
    float). ``source``: a Model (the current state), a ResolvedScene, a DiscState or
    resolved Discs (see ``disc_columns``); ``comment``: a first line ``# comment``. Written
    to a temporary file, then moved in place."""
    cols, names = disc_columns(source, material_names, select)
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    floats = [c for c in WRITTEN_COLUMNS if c not in ("material", "group")]
    text = {c: [repr(float(v)) for v in np.asarray(cols[c], dtype=np.float64)] for c in floats}
    text["material"] = [names[int(m)] for m in cols["material"]]
    text["group"] = [str(g) for g in cols["group"]]
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        if comment:
            f.write("# " + " ".join(comment.split()) + "\n")
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(WRITTEN_COLUMNS)
        writer.writerows(zip(*(text[c] for c in WRITTEN_COLUMNS)))
    os.replace(tmp, path)
    return path


# ===================================================================== series frames


def _series_frame(path: Path, frame: int | None, name: str) -> tuple[int, dict, tuple[Path, Path, Path]]:
    """(index, entry, (series.pvd, the frame's VTU file, legend.json)) of a frame of a
    series (``read_series_frame``); ``name``: the path as the scene gives it."""
    import xml.etree.ElementTree as ET

    from .series import read_pvd
    allowed = "a run's output directory, its series/ folder or its series.pvd (relative to the scene file)"
    if path.is_dir() and (path / "series.pvd").is_file():
        pvd = path / "series.pvd"
    elif path.is_dir() and path.name == "series" and (path.parent / "series.pvd").is_file():
        pvd = path.parent / "series.pvd"
    elif path.is_file() and path.suffix == ".pvd":
        pvd = path
    else:
        raise EntryProblem(("path",), "no ParaView series there (no series.pvd)", name, allowed)
    try:
        entries = [e for e in read_pvd(pvd) if e["name"] == "discs"]
    except (ET.ParseError, OSError, ValueError, IndexError, TypeError) as exc:   # a foreign file
        raise EntryProblem(("path",), f"cannot read {pvd.name}: {one_line(exc)}", name,
                           "a series.pvd written by ddaframe run") from None
    if not entries:
        raise EntryProblem(("path",), f"{pvd.name} lists no disc frame", name, "a series.pvd written by ddaframe run")
    entries.sort(key=lambda e: e["step"])
    index = len(entries) - 1 if frame is None else frame
    if not -len(entries) <= index < len(entries):
        raise EntryProblem(("frame",), f"the series has {len(entries)} frames (steps "
                           f"{_steps(entries)})", frame,
                           f"an integer in [{-len(entries)}, {len(entries) - 1}] (negative from the end)")
    entry = entries[index]
    vtu = pvd.parent / entry["file"]
    return index, entry, (pvd, vtu, vtu.parent / "legend.json")


def read_series_frame(path: Path, frame: int | None, material_names: tuple[str, ...],
                      shown: str | None = None) -> EntryDiscs:
    """The discs of a frame of a ParaView series written by ``ddaframe run``
    (``output.series_every``): ``path`` is the run's output directory, its ``series/``
    folder or its ``series.pvd``; ``frame`` the index among the frames (negative from the
    end), None the last. The material and group names come from ``series/legend.json``."""
    name = shown if shown is not None else str(path)
    index, entry, (_, vtu, legend_file) = _series_frame(Path(path), frame, name)
    try:
        legend = json.loads(legend_file.read_text(encoding="utf-8"))
        material_legend, group_legend = list(legend["material"]), list(legend["group"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise EntryProblem(("path",), f"cannot read the names of the materials and groups in "
                           f"{legend_file.name}: {one_line(exc)}", name,
                           "a series written by ddaframe run (series/legend.json beside the frames)") from None
    from ddaframe.series import read_vtu
    try:
        mesh = read_vtu(vtu)
    except Exception as exc:  # noqa: BLE001 (meshio raises many kinds)
        raise EntryProblem(("path",), f"cannot read frame {index} ({entry['file']}): {one_line(exc)}",
                           name, "VTU frames written by ddaframe run") from None
    data = mesh.point_data
    for key in ("radius", "velocity", "angular_velocity", "strain", "material", "group"):
        if key not in data:
            raise EntryProblem(("path",), f"frame {index} ({entry['file']}) has no point data {key!r}",
                               name, "VTU frames written by ddaframe run")
    used = np.unique(np.asarray(data["material"], dtype=np.int64))
    lookup = np.zeros(len(material_legend), dtype=np.int64)
    for m in used:
        if not 0 <= m < len(material_legend):
            raise EntryProblem(("path",), f"frame {index} has material index {int(m)}, not in "
                               f"{legend_file.name}", name, "a series written by ddaframe run")
        if material_legend[m] not in material_names:
            raise EntryProblem(("path",), f"frame {index}: unknown material {material_legend[m]!r}",
                               name, _one_of(material_names) + " (the scene's materials)")
        lookup[m] = material_names.index(material_legend[m])
    group_index = np.asarray(data["group"], dtype=np.int64)
    groups = np.array(group_legend if group_legend else [""], dtype=np.str_)
    if group_index.size and not (0 <= group_index.min() and group_index.max() < len(groups)):
        raise EntryProblem(("path",), f"frame {index} has group indices beyond {legend_file.name}",
                           name, "a series written by ddaframe run")
    velocity = np.asarray(data["velocity"], dtype=np.float64)
    return EntryDiscs(
        center=np.asarray(mesh.points[:, :2], dtype=np.float64).copy(),
        radius=np.asarray(data["radius"], dtype=np.float64).reshape(-1).copy(),
        material=lookup[np.asarray(data["material"], dtype=np.int64).reshape(-1)],
        group=groups[group_index.reshape(-1)],
        velocity=velocity.reshape(velocity.shape[0], -1)[:, :2].copy(),
        angular_velocity=np.asarray(data["angular_velocity"], dtype=np.float64).reshape(-1).copy(),
        strain=np.asarray(data["strain"], dtype=np.float64).reshape(-1).copy(),
        # (frames written before strain_rate was a point field have none: at rest)
        strain_rate=(np.asarray(data["strain_rate"], dtype=np.float64).reshape(-1).copy()
                     if "strain_rate" in data else np.zeros(velocity.shape[0])),
    )


def _steps(entries) -> str:
    steps = [str(e["step"]) for e in entries]
    return ", ".join(steps) if len(steps) <= 6 else ", ".join(steps[:3] + ["..."] + steps[-2:])


# ===================================================================== deposit


#: the settling rule of ``deposit``: no decision before this step ...
SETTLE_MIN_STEPS = 10
#: ... and the kinetic energy below the fraction at this many consecutive steps
SETTLE_HOLD_STEPS = 5


@dataclass
class Deposit:
    """What ``deposit`` did."""

    steps: int                     # steps run
    kinetic: float                 # kinetic energy at the end
    peak_kinetic: float            # largest kinetic energy seen (steps 0..steps)
    peak_step: int
    settled: bool
    wall_s: float

    @property
    def kinetic_fraction(self) -> float:
        return self.kinetic / self.peak_kinetic if self.peak_kinetic > 0 else 0.0


def kinetic_terms(model) -> np.ndarray:
    """(n, 4) each disc's kinetic energy by unknown (u, v, rotation, strain rate), the terms
    whose sum ``model.energy()`` gives as the kinetic energy."""
    s = model.state
    return 0.5 * kernels.active().kinetic_terms(s.mass_diagonal(), s.rate)


def kinetic_energy(model, discs: np.ndarray | None = None) -> float:
    """The kinetic energy of the discs ``discs`` (indices; None: all, as ``model.energy()``
    sums it, without the stored energies it also forms)."""
    terms = kinetic_terms(model)
    return float(kernels.active().total(terms if discs is None else terms[discs]))


def deposit(model, kinetic_fraction: float = 1e-3, max_steps: int | None = None,
            min_steps: int = SETTLE_MIN_STEPS, hold: int = SETTLE_HOLD_STEPS, callback=None,
            discs: np.ndarray | None = None) -> Deposit:
    """Run ``model`` step by step until it has settled: at a step k >= ``min_steps`` whose
    kinetic energy, and that of each of the ``hold - 1`` steps before it, is at most
    ``kinetic_fraction`` times the largest kinetic energy of steps 0..k (a model that never
    moves has settled at step ``min_steps``); or until ``max_steps`` (default the scene's
    steps; an error-controlled scene's: as many as reach its end time), unsettled. The
    kinetic energy is of the discs ``discs`` (the ones a deposit writes; None: all of them).
    ``callback(model)`` after every step."""
    max_steps = model.steps_planned if max_steps is None else int(max_steps)
    t0 = time.perf_counter()
    kinetic = kinetic_energy(model, discs)
    peak, peak_step, below = kinetic, model.step_count, 0
    steps = 0
    settled = False
    while (steps < max_steps) if max_steps is not None else not model.finished:
        model.step()
        steps += 1
        kinetic = kinetic_energy(model, discs)
        if kinetic > peak:
            peak, peak_step = kinetic, model.step_count
        below = below + 1 if kinetic <= kinetic_fraction * peak else 0
        if callback is not None:
            callback(model)
        if steps >= min_steps and below >= hold:
            settled = True
            break
    return Deposit(steps, kinetic, peak, peak_step, settled, time.perf_counter() - t0)


def kinetic_holders(model, share: float = 0.9, most: int = 10, discs: np.ndarray | None = None) -> str | None:
    """Where the kinetic energy is when a few discs hold it (for the message of a deposit
    that did not settle): the smallest set of discs holding ``share`` of it, if it has at
    most ``most`` discs, with their mode (translation, rotation, strain) when one holds
    most of theirs; else None. E.g. wall discs held by fixed springs at their centres that
    keep turning (docs/packings.md). ``discs``: among these only (None: all)."""
    energy = kinetic_terms(model)                                   # (n, 4): u, v, rotation, strain
    if discs is not None:
        energy[np.setdiff1d(np.arange(model.state.count), discs)] = 0.0
    total = float(energy.sum())
    if not total > 0.0:
        return None
    per_disc = energy.sum(axis=1)
    order = np.argsort(per_disc, kind="stable")[::-1]
    held = np.cumsum(per_disc[order])
    k = int(np.searchsorted(held, share * total)) + 1
    if k > most:
        return None
    discs = np.sort(order[:k])
    modes = energy[discs].sum(axis=0)
    by_mode = {"translation": modes[0] + modes[1], "rotation": modes[2], "strain": modes[3]}
    mode = max(by_mode, key=by_mode.get)
    text = (f"{100 * held[k - 1] / total:.0f} % of it in disc{'s' if k > 1 else ''} "
            f"{', '.join(map(str, discs.tolist()))}")
    its = "their" if k > 1 else "its"
    return text + (f", mostly {its} {mode}" if by_mode[mode] > 0.5 * modes.sum() else "")


def packing_regions(scene) -> list[tuple[int, Region]]:
    """(entry index, Region) of the scene's packing entries, from its validated form."""
    from ddaframe.scene import schema
    out = []
    for k, entry in enumerate(scene.raw.get("discs", [])):
        if isinstance(entry, dict) and isinstance(entry.get("packing"), dict):
            region = entry["packing"]["region"]
            out.append((k, Region(schema.Region.model_validate(
                {key: v for key, v in region.items() if v is not None}))))
    return out


def deposit_solid_fraction(model, region: Region, inside: np.ndarray, resolution: int = 256) -> float | None:
    """Solid fraction of the deposit in ``region``: the fraction of the region, below the
    top of the discs ``inside`` (the highest point of a disc along -gravity) less one
    largest diameter, that discs cover (any disc, current radius r (1 + eps)), measured on
    a grid of ``resolution`` x ``resolution`` points over the region's bounds. None when
    that part of the region is empty."""
    from scipy.spatial import cKDTree
    s = model.state
    g = model.scene.gravity
    down = np.array([0.0, -1.0]) if g is None else np.asarray(g, float) / float(np.hypot(*g))
    r = s.current_radius
    if not np.any(inside):
        return None
    height = -(s.position @ down)
    top = float(np.max(height[inside] + r[inside])) - 2.0 * float(np.max(r[inside]))
    xs = np.linspace(region.lower[0], region.upper[0], resolution + 1)
    ys = np.linspace(region.lower[1], region.upper[1], resolution + 1)
    xs, ys = 0.5 * (xs[1:] + xs[:-1]), 0.5 * (ys[1:] + ys[:-1])          # cell centres
    pts = np.column_stack([np.repeat(xs, resolution), np.tile(ys, resolution)])
    pts = pts[region.contains(pts) & (-(pts @ down) <= top)]
    if pts.shape[0] == 0:
        return None
    pairs = cKDTree(pts).sparse_distance_matrix(cKDTree(s.position), float(r.max()), output_type="ndarray")
    covered = np.zeros(pts.shape[0], dtype=bool)
    if pairs.size:
        hit = pairs["v"] < r[pairs["j"]]
        covered[pairs["i"][hit]] = True
    return float(np.count_nonzero(covered)) / pts.shape[0]


def largest_overlap(position: np.ndarray, radius: np.ndarray,
                    strain: np.ndarray | None = None) -> tuple[float, tuple[int, int] | None]:
    """Largest overlap r_i (1 + eps_i) + r_j (1 + eps_j) - |x_i - x_j| of two discs over the
    smaller natural radius (0 when none overlaps), and that pair: what
    ``health.max_initial_overlap`` checks of the discs (walls aside)."""
    from scipy.spatial import cKDTree
    if radius.shape[0] < 2:
        return 0.0, None
    current = radius if strain is None else radius * (1.0 + strain)
    pairs = cKDTree(position).query_pairs(2.0 * float(current.max()), output_type="ndarray")
    if pairs.size == 0:
        return 0.0, None
    i, j = pairs[:, 0], pairs[:, 1]
    overlap = (current[i] + current[j] - np.hypot(*(position[i] - position[j]).T)) \
        / np.minimum(radius[i], radius[j])
    k = int(np.argmax(overlap))
    return (float(overlap[k]), (int(i[k]), int(j[k]))) if overlap[k] > 0 else (0.0, None)
