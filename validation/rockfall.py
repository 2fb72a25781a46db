"""Rock fall on a sand cushion (paper section 4, Tables 3-4, Figs. 8-11).

Measurements (disc groups ``lining``, ``sand``, ``rock`` as in validation/scenes):

* settlement: downward displacement of the rock centre at 25 ms (the end of the run
  if it is shorter);
* under-rock column: in every sand row the disc(s) nearest to the rock's initial x
  (two at equal distance in rows without a disc at x = 0: their mean); its peak
  strain is the most compressive strain over the run (paper Fig. 11);
* bottom_strain_peak: that peak in the bottom sand row, just above the lining;
* force_ratio: force on the lining over the force propagating in the sand, both from
  strain as the paper does. Diametral load and uniform strain are related by
  P = -eps pi r E / (1 - nu) (the closed form of a disc under diametral load), the
  same factor for every sand disc, so the ratio is bottom-row peak strain over the peak
  strain of the under-rock disc at mid-depth (row ``rows // 2`` from the bottom). This
  definition is ours: the paper does not say which depth it took;
* transmitted_ratio: peak vertical force on the lining (sum over sand-lining contacts
  of the normal force times |n_y|) over the peak vertical force on the rock (the same
  sum over the rock's contacts); the quantity measured in the CERI falling-weight tests;
* spread_angle_deg: half-angle from the vertical of the incident strain front. The
  window ends when the front reaches the lining: the first step at which the bottom
  under-rock disc reaches half its peak strain (before the reflection spreads the field
  further). In every sand row, the half-width (|x| from the rock) at which the row's
  peak-strain profile over that window falls to half its maximum, linearly interpolated
  between discs; the angle is atan of the least-squares slope of half-width against
  depth below the top row.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from . import scenes
from .history import History

CASES = {1: "square lattice, 9 rows", 2: "hexagonal, 10 rows",
         3: "square lattice, 12 rows", 4: "hexagonal, 14 rows"}
HEXAGONAL = {2, 4}
SNAPSHOT_STEPS = (0, 50, 100, 150, 250)       # 0, 5, 10, 15, 25 ms at dt = 1e-4
SETTLEMENT_TIME = 0.025                        # the paper reports the settlement at 25 ms


def case_scene(case: int) -> dict:
    return scenes.load(f"rockfall_case{case}")


def vertical_forces(model, pairs_of: dict) -> np.ndarray:
    """For each (first, second) pair of boolean disc masks in ``pairs_of``: the sum of
    |n_y| * normal force over the closed contacts with one disc in each. One contact
    report per call, shared by all the sums."""
    out = np.zeros(len(pairs_of))
    c = model.contacts
    if len(c) == 0:
        return out
    i, j = c.pairs[:, 0], c.pairs[:, 1]
    d = model.state.position[j] - model.state.position[i]
    vertical = np.maximum(c.normal_force, 0.0) * np.abs(d[:, 1]) / np.linalg.norm(d, axis=1)
    for k, (first, second) in enumerate(pairs_of.values()):
        sel = (first[i] & second[j]) | (first[j] & second[i])
        out[k] = float(np.sum(vertical[sel]))
    return out


def under_rock(ids: np.ndarray, x: np.ndarray, x_rock: float) -> np.ndarray:
    """The disc(s) of one row nearest the rock's x (two at equal distance: both)."""
    dx = np.abs(x[ids] - x_rock)
    return ids[dx <= dx.min() + 1e-9]


@dataclass
class RockfallResult:
    case: int
    settlement: float                # at SETTLEMENT_TIME (or the end of a shorter run)
    settlement_time: float
    front_arrival: float             # time the incident front reaches the bottom row
    bottom_strain_peak: float
    force_ratio: float
    transmitted_ratio: float
    spread_angle_deg: float
    wall_s: float
    steps: int
    time: np.ndarray                 # (nt,)
    rock_y: np.ndarray               # (nt,) rock centre height
    rock_force: np.ndarray           # (nt,) vertical contact force on the rock
    lining_force: np.ndarray         # (nt,) vertical contact force on the lining
    column_height: np.ndarray        # (rows,) height of each sand row above the lining
    column_peak_strain: np.ndarray   # (rows,) peak strain under the rock, bottom row first
    group: np.ndarray                # (n,) group names
    snapshots: dict = field(default_factory=dict)   # step -> position, radius, strain
    peak_strain: np.ndarray = None   # (n,) most compressive strain of every disc


def sand_rows(y: np.ndarray, sand: np.ndarray) -> list[np.ndarray]:
    """Indices of the sand discs of each row, bottom row first (rows by initial height)."""
    ids = np.flatnonzero(sand)
    levels = np.round(y[ids], 9)
    return [ids[levels == v] for v in np.unique(levels)]


def half_width(x: np.ndarray, peak: np.ndarray) -> float:
    """|x| where a row's peak-strain magnitude profile first falls to half its maximum,
    going outwards from the rock (both sides folded onto |x|)."""
    ax = np.abs(x)
    order = np.argsort(ax, kind="stable")
    ax, mag = ax[order], np.abs(peak[order])
    half = 0.5 * mag.max()
    below = np.flatnonzero(mag < half)
    below = below[below > np.argmax(mag)]
    if len(below) == 0:
        return float(ax[-1])
    k = below[0]
    a, b = mag[k - 1], mag[k]
    return float(ax[k - 1] + (a - half) / (a - b) * (ax[k] - ax[k - 1]))


def run(scene: dict, case: int = 0) -> RockfallResult:
    model = scenes.model(scene)
    s = model.state
    group = s.group.copy()
    sand, rock, lining = group == "sand", group == "rock", group == "lining"
    if np.count_nonzero(rock) != 1 or not np.any(sand) or not np.any(lining):
        raise ValueError("a rockfall scene needs one 'rock' disc and 'sand' and 'lining' groups")
    r_id = int(np.flatnonzero(rock)[0])
    forces = {"rock": (rock, ~rock), "lining": (lining, sand)}
    hist = History(model, SNAPSHOT_STEPS, on_step={"forces": lambda m: vertical_forces(m, forces)})
    t0 = time.perf_counter()
    model.run(callback=hist)
    wall = time.perf_counter() - t0

    t = hist.time
    settle_step = int(round(SETTLEMENT_TIME / model.dt))
    pos0 = hist.position[0]
    eps = hist.strain
    peak = eps.min(axis=0)
    rows = sand_rows(pos0[:, 1], sand)
    x_rock = pos0[r_id, 0]
    heights, column = [], []
    for ids in rows:
        under = under_rock(ids, pos0[:, 0], x_rock)
        heights.append(float(pos0[ids[0], 1] - pos0[lining, 1].max()))
        column.append(float(np.mean(peak[under])))
    heights, column = np.array(heights), np.array(column)
    mid = len(rows) // 2
    depth = heights[-1] - heights
    bottom = under_rock(rows[0], pos0[:, 0], x_rock)
    arrival = int(np.argmax(eps[:, bottom].mean(axis=1) <= 0.5 * column[0]))
    incident = eps[: arrival + 1].min(axis=0)
    widths = np.array([half_width(pos0[ids, 0] - x_rock, incident[ids]) for ids in rows])
    slope = np.polyfit(depth, widths, 1)[0]
    rock_f, lining_f = hist.extra("forces").T
    return RockfallResult(
        case=case, settlement=float(pos0[r_id, 1] - hist.position[min(settle_step, len(t) - 1), r_id, 1]),
        settlement_time=float(t[min(settle_step, len(t) - 1)]), front_arrival=float(t[arrival]),
        bottom_strain_peak=float(column[0]), force_ratio=float(column[0] / column[mid]),
        transmitted_ratio=float(lining_f.max() / rock_f.max()) if rock_f.max() > 0 else float("nan"),
        spread_angle_deg=float(np.degrees(np.arctan(slope))),
        wall_s=wall, steps=model.step_count, time=t, rock_y=hist.position[:, r_id, 1],
        rock_force=rock_f, lining_force=lining_f, column_height=heights, column_peak_strain=column,
        group=group, snapshots=hist.snapshots, peak_strain=peak)
