"""The scaled rockfall scene of the benchmark, in the paper's units (t, m, s, kN).

A square-lattice bed of sand discs (r = 0.05, density 1.8, E = 1e4, nu = 0.35) on a
fixed lining row, between two fixed side columns, with the paper's rock (radius 0.3 m) at
10 m/s touching the top of the bed; gravity, friction 0.5, contact springs 1e4,
dt = 1e-4. ``columns`` x ``rows`` sand discs; the size is chosen by the total count.
"""
from __future__ import annotations

import math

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
