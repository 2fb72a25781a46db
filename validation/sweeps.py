"""Parameter sweeps of the 1D wave (paper sections 3.2-3.4, Figs. 5-7).

Every sweep changes one setting of the basic case (validation/scenes/wave_1d.yaml):

* spring: the contact spring kp;
* velocity: the impact velocity;
* diameter: the diameter of every disc (impact disc and row, geometrically similar).

Each run ends at 1.4 x (row length) / c_chain after the impact, enough for the peak to
pass the 10th disc at the measured ~0.95 c_chain; the end never depends on a result.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import scenes, wave

SWEEPS = {
    "spring": {"values": [2.5e3, 5e3, 1e4, 2e4, 4e4], "label": "contact spring kp", "unit": "kN/m"},
    "velocity": {"values": [1.0, 3.0, 5.0, 10.0], "label": "impact velocity", "unit": "m/s"},
    "diameter": {"values": [0.25, 0.5, 1.0, 2.0], "label": "disc diameter", "unit": "m"},
}


def sweep_scene(base: dict, sweep: str, value: float) -> dict:
    """The basic wave scene with one setting changed."""
    if sweep == "spring":
        scene = scenes.changed(base, {"contact.normal.stiffness": value})
    elif sweep == "velocity":
        scene = scenes.changed(base, {"discs.0.velocity": [value, 0.0]})
    elif sweep == "diameter":
        r = value / 2.0
        row = dict(base["discs"][1]["row"], radius=r, start=[value, 0.0])
        impact = dict(base["discs"][0], radius=r)
        scene = scenes.changed(base, {"discs.0": impact, "discs.1": {"row": row}})
    else:
        raise ValueError(f"sweep: unknown {sweep!r}; allowed: {', '.join(SWEEPS)}")
    p = wave.medium_properties(scene)
    c = wave.c_chain(p["kp"], p["young"], p["poisson"], p["density"], p["radius"])
    end = 1.4 * p["count"] * 2 * p["radius"] / c
    dt = scene["time"]["dt"]
    scene["time"] = {"dt": dt, "steps": int(np.ceil(end / dt))}
    return scene


@dataclass
class SweepResult:
    sweep: str
    values: list
    runs: list          # WaveResult per value
    label: str
    unit: str

    def series(self, name: str) -> np.ndarray:
        return np.array([getattr(r, name) for r in self.runs])


def run(sweep: str, base: dict | None = None, values=None) -> SweepResult:
    base = wave.basic_scene() if base is None else base
    spec = SWEEPS[sweep]
    values = list(spec["values"] if values is None else values)
    runs = [wave.run(sweep_scene(base, sweep, v)) for v in values]
    return SweepResult(sweep, values, runs, spec["label"], spec["unit"])
