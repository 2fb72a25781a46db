"""One-dimensional wave in a row of discs (paper section 3, Tables 1-2, Figs. 3-7).

Measurements, over the first ``count - 1`` propagating discs (the paper excludes the
last, free-end disc):

* arrival time of each disc's peak x-velocity and of its peak (most compressive)
  strain, refined to a fraction of a step by a parabola through the three samples
  around the maximum;
* c_v, c_e: least-squares slope of initial centre x against those arrival times;
* peak_velocity_mean, peak_strain_mean: the mean of the per-disc peaks.

Closed forms (all in the paper's t-m-s-kN units):

* c0 = sqrt(E / rho) and c1 = sqrt(E / rho1), rho1 = rho * pi r^2 / (2r)^2 (the paper's
  eq. 34 with the density of the disc and of its circumscribed square);
* c_chain = 2r sqrt(k_eff / m), the long-wave speed of a chain of the derived model:
  contact spring kp in series with the disc's diametral stiffness pi E / (2 (1 - nu)),
  k_eff = 1 / (1/kp + 2 (1 - nu) / (pi E)), m = rho pi r^2.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from . import scenes
from .history import History


class MeasurementError(RuntimeError):
    """A quantity cannot be measured from the run (e.g. the peak was not reached)."""


def c0(young, density) -> float:
    return float(np.sqrt(young / density))


def c1(young, density) -> float:
    return float(np.sqrt(young / (density * np.pi / 4.0)))


def chain_stiffness(kp, young, poisson) -> float:
    return 1.0 / (1.0 / kp + 2.0 * (1.0 - poisson) / (np.pi * young))


def c_chain(kp, young, poisson, density, radius) -> float:
    m = density * np.pi * radius**2
    return float(2.0 * radius * np.sqrt(chain_stiffness(kp, young, poisson) / m))


def peak_times(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Time and value of the maximum of each column of y (nt, n), parabola-refined."""
    k = np.argmax(y, axis=0)
    cols = np.arange(y.shape[1])
    if np.any(k == 0) or np.any(k == len(t) - 1):
        bad = cols[(k == 0) | (k == len(t) - 1)]
        raise MeasurementError(f"no interior peak for discs {bad.tolist()} before t = {t[-1]:g} s")
    ym, y0, yp = y[k - 1, cols], y[k, cols], y[k + 1, cols]
    curv = ym - 2.0 * y0 + yp
    shift = np.where(curv < 0, 0.5 * (ym - yp) / np.where(curv < 0, curv, 1.0), 0.0)
    dt = t[1] - t[0]
    return t[k] + shift * dt, y0 - 0.25 * (ym - yp) * shift


def speed(x: np.ndarray, t_arrival: np.ndarray) -> float:
    """Least-squares slope dx/dt of positions against arrival times."""
    return float(np.polyfit(t_arrival, x, 1)[0])


@dataclass
class WaveResult:
    c_v: float
    c_e: float
    peak_velocity_mean: float
    peak_strain_mean: float
    c0: float
    c1: float
    c_chain: float
    wall_s: float
    steps: int
    time: np.ndarray            # (nt,)
    x0: np.ndarray              # (n,) initial centres of the propagating discs
    velocity: np.ndarray        # (nt, n) x-velocity of the propagating discs
    strain: np.ndarray          # (nt, n)
    measured: int               # how many of them enter the measurements


def medium_properties(scene: dict) -> dict:
    """Radius, material and contact spring of the propagating row of a wave scene."""
    row = next(d["row"] for d in scene["discs"] if "row" in d)
    mat = scene["materials"][row["material"]]
    return {"radius": row["radius"], "count": row["count"], "young": mat["young"],
            "poisson": mat["poisson"], "density": mat["density"],
            "kp": scene["contact"]["normal"]["stiffness"]}


def run(scene: dict) -> WaveResult:
    """Run a wave scene (an impact disc, then a ``row`` of propagating discs) and measure."""
    p = medium_properties(scene)
    model = scenes.model(scene)
    hist = History(model)
    t0 = time.perf_counter()
    model.run(callback=hist)
    wall = time.perf_counter() - t0
    t = hist.time
    idx = np.arange(1, 1 + p["count"])            # disc 0 is the impactor
    vel = hist.velocity[:, idx, 0]
    eps = hist.strain[:, idx]
    x0 = hist.position[0, idx, 0]
    n = p["count"] - 1                            # the free-end disc is excluded
    tv, pv = peak_times(t, vel[:, :n])
    te, pe = peak_times(t, -eps[:, :n])
    return WaveResult(
        c_v=speed(x0[:n], tv), c_e=speed(x0[:n], te),
        peak_velocity_mean=float(np.mean(pv)), peak_strain_mean=float(-np.mean(pe)),
        c0=c0(p["young"], p["density"]), c1=c1(p["young"], p["density"]),
        c_chain=c_chain(p["kp"], p["young"], p["poisson"], p["density"], p["radius"]),
        wall_s=wall, steps=model.step_count, time=t, x0=x0, velocity=vel, strain=eps, measured=n)


def basic_scene() -> dict:
    return scenes.load("wave_1d")
