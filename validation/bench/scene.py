"""The scaled rockfall scene of the benchmark, in the paper's units (t, m, s, kN).

A square-lattice bed of sand discs (r = 0.05, density 1.8, E = 1e4, nu = 0.35) on a
fixed lining row, between two fixed side columns, with the paper's rock (radius 0.3 m) at
10 m/s touching the top of the bed; gravity, friction 0.5, contact springs 1e4,
dt = 1e-4. ``columns`` x ``rows`` sand discs; the size is chosen by the total count.
"""
from __future__ import annotations

import math

import numpy as np

RADIUS = 0.05
ROCK_RADIUS = 0.3            # the paper's rock (diameter 0.6 m)
SIZES = {"400": 400, "4k": 4_000, "40k": 40_000, "160k": 160_000}


def bed_shape(discs: int) -> tuple[int, int]:
    """(columns, rows) of a square bed whose total disc count (bed, lining, side columns,
    rock) is about ``discs``: columns = rows = c with c^2 + 3c + 3 ~ discs."""
    c = max(3, int(round((-3.0 + math.sqrt(9.0 - 4.0 * (3.0 - discs))) / 2.0)))
    return c, c


#: the contact laws of the benchmark: the default (the paper's linear laws) and the shipped
#: nonlinear set (Hertz solved by Newton, Mindlin with history, rolling resistance)
LAWS = {
    "default": ({"normal": {"law": "normal_contact", "stiffness": 1.0e4},
                 "shear": {"law": "shear_contact", "friction": 0.5}}, ()),
    # Hertz with k = 1e5 kN/m^1.5: its tangent 1.5 k delta^0.5 is the linear law's 1e4 kN/m
    # at delta = 4.4 mm (the sand's own E* would let the rock sink through the bed)
    "hertz_mindlin": ({"normal": {"law": "hertz", "parameters": {"coefficient": 1.0e5}},
                       "shear": {"law": "mindlin", "friction": 0.5},
                       "rolling": {"law": "rolling_resistance",
                                   "parameters": {"stiffness": 1.0e4, "friction": 0.1}}},
                      ("hertz_mindlin", "rolling_resistance")),
}


def _plugin_files(names) -> list[str]:
    """The plugins' files in this checkout (none from an install: their entry points then)."""
    from pathlib import Path
    root = Path(__file__).resolve().parents[2] / "plugins"
    files = [root / n / f"ddaframe_{n}.py" for n in names]
    return [str(f) for f in files] if all(f.is_file() for f in files) else []


def rockfall_scene(discs: int, steps: int = 10, solver: str = "auto",
                   integrator: str = "shi", laws: str = "default", rigid: bool = False) -> dict:
    """The benchmark scene with about ``discs`` discs, as a scene mapping; ``laws`` a key of
    ``LAWS``; ``rigid``: every material rigid (no strain unknowns)."""
    columns, rows = bed_shape(discs)
    s = 2.0 * RADIUS
    width = columns * s
    top = rows * s                      # centre of the top bed row is at y = rows * s
    rock_y = top + RADIUS + ROCK_RADIUS
    centre_x = (columns // 2) * s       # a bed disc sits right under the rock
    return {
        "time": {"dt": 1.0e-4, "steps": steps},
        "gravity": [0.0, -9.8],
        "materials": {
            "rock": {"density": 2.0, "young": 1.0e6, "poisson": 0.25, "rigid": rigid},
            "sand": {"density": 1.8, "young": 1.0e4, "poisson": 0.35, "rigid": rigid},
            "lining": {"density": 2.5, "young": 3.0e6, "poisson": 0.20, "rigid": rigid},
        },
        "discs": [
            {"row": {"start": [-s, 0.0], "count": columns + 2, "radius": RADIUS,
                     "material": "lining", "group": "lining"}},
            {"row": {"start": [-s, s], "count": rows, "direction": [0.0, 1.0], "radius": RADIUS,
                     "material": "sand", "group": "walls"}},
            {"row": {"start": [width, s], "count": rows, "direction": [0.0, 1.0], "radius": RADIUS,
                     "material": "sand", "group": "walls"}},
            {"square_lattice": {"origin": [0.0, s], "rows": rows, "columns": columns,
                                "radius": RADIUS, "material": "sand", "group": "sand"}},
            {"center": [centre_x, rock_y], "radius": ROCK_RADIUS, "material": "rock",
             "velocity": [0.0, -10.0], "group": "rock"},
        ],
        "contact": dict(LAWS[laws][0]),
        "plugins": _plugin_files(LAWS[laws][1]),
        "fixed_springs": [
            {"group": "lining", "stiffness": 1.0e6},
            {"group": "walls", "stiffness": 1.0e6},
        ],
        "integrator": integrator,
        "solver": solver,
        "output": {"every": 1000000, "history": False, "final_state": False},
    }


#: quasi-static steps (integrator.dynamics 0, dt 1e-2) that settle the loaded bed from its
#: column pre-load (below): measured at 4k and 40k discs, the closed contacts do not change
#: after the first (every contact that carries weight closed; the side contacts of the square
#: lattice carry none and stay open). The pre-load dates from when the weight of a touching
#: lattice reached one row further down per open-close round (a 200-row bed needed 200
#: rounds); the first trial now closes touching contacts (formulation.md §6.2), and the
#: pre-load is kept so that the loaded bed stays the same scene.
SETTLE_STEPS = 3
SETTLE_DT = 1.0e-2
GRAVITY = 9.8


def _preloaded_bed(base: dict, folder, discs: int):
    """The sand lattice and the rock of ``base`` with each column's contacts pre-compressed by
    the weight of the sand above them (linear normal springs: overlap = weight / stiffness)
    and the rock on the top of the column under it with the overlap of its own weight, as a
    disc file; the first guess the settling starts from.

    The rock's weight is not booked down the column under it: that column would sink below
    its neighbours by rows x rock weight / stiffness (0.55 mm a row), which no rock resting
    on it alone allows (6 disc diameters wide, it meets the neighbours' top discs once the
    column is 14.6 mm lower: from 27 rows on); and from 181 rows (about 33,000 discs) the
    column's discs would sink a whole diameter, level again with the neighbours one row
    down. (With the weight booked and the rock on the other columns, 13.5 mm above them, the
    column sprang back in the settling and slid its discs past those level neighbours; the
    linearised gaps closed them, they slipped, and with rigid discs at 40,000 the slip
    blocks of shear_contact, indefinite at dt 1e-2, docs/formulation.md §4.9, made the
    settling diverge.)"""
    from pathlib import Path
    lattice, rock = base["discs"][3]["square_lattice"], base["discs"][4]
    rows, columns, r = lattice["rows"], lattice["columns"], lattice["radius"]
    k = base["contact"]["normal"]["stiffness"]
    mats = base["materials"]
    weight = mats["sand"]["density"] * math.pi * r * r * GRAVITY
    rock_weight = mats["rock"]["density"] * math.pi * ROCK_RADIUS ** 2 * GRAVITY
    x0, y0 = lattice["origin"]
    i = np.arange(rows)                               # row 0 at the bottom
    column = np.arange(columns)
    carried = np.broadcast_to((rows - i)[None, :] * weight, (columns, rows))
    y = y0 + 2 * r * i[None, :] - np.cumsum(carried / k, axis=1)       # (columns, rows)
    x = np.broadcast_to((x0 + 2 * r * column)[:, None], y.shape)
    under = int(np.argmin(np.abs(x0 + 2 * r * column - rock["center"][0])))    # the column under the rock
    rock_y = y[under, -1] + r + ROCK_RADIUS - rock_weight / k
    path = Path(folder) / f"preloaded_bed_{discs}.csv"
    lines = ["x,y,radius,material,group"]
    lines += [f"{a!r},{b!r},{r!r},sand,sand" for a, b in zip(x.ravel().tolist(), y.ravel().tolist())]
    lines.append(f"{float(rock['center'][0])!r},{float(rock_y)!r},{ROCK_RADIUS!r},rock,rock")
    path.write_text("\n".join(lines) + "\n")
    return path


def loaded_scene(discs: int, folder, steps: int = 10, solver: str = "auto", integrator: str = "shi",
                 laws: str = "default", rigid: bool = False) -> dict:
    """The benchmark scene with its bed settled under gravity and the rock at rest on it,
    then given its 10 m/s: every contact that carries weight closed and pre-loaded, as a
    long run sees the bed. The lattice is pre-compressed by each column's weight
    (``_preloaded_bed``, the paper's linear normal law) and settled by ``SETTLE_STEPS``
    quasi-static steps with the rock at rest; the sand and the rock start from the settled
    positions and strains (a disc file written into ``folder``), the lining and the side
    columns from their own (where their fixed springs are anchored). Needs the default laws."""
    from pathlib import Path

    from ddaframe.model import Model
    from ddaframe.packing import write_disc_file
    if laws != "default":
        raise ValueError(f"loaded_scene: laws must be 'default' (its pre-load is the linear law's); got {laws!r}")
    base = rockfall_scene(discs, steps, solver, integrator, laws, rigid)
    health = {"max_initial_overlap": 0.5}     # the pre-load overlaps, a few % of r
    # a settling step whose open-close iteration ends at its cap stops (it would be kept)
    settle = dict(base, time={"dt": SETTLE_DT, "steps": SETTLE_STEPS}, health=dict(health, stop_at_iteration_cap=True),
                  integrator={"name": "shi", "dynamics": 0.0},
                  discs=base["discs"][:3] + [{"file": str(_preloaded_bed(base, folder, discs))}])
    model = Model.from_dict(settle).run()
    model.state.rate = np.zeros_like(model.state.rate)     # the bed at rest, the rock at 10 m/s
    model.state.rate[-1, :2] = base["discs"][-1]["velocity"]
    moving = [k for k, g in enumerate(model.state.group) if g in ("sand", "rock")]
    path = write_disc_file(Path(folder) / f"loaded_bed_{discs}.csv", model, select=moving,
                           comment=f"rockfall_scene({discs}) settled by {SETTLE_STEPS} quasi-static steps")
    return dict(base, discs=base["discs"][:3] + [{"file": str(path)}], health=health)
