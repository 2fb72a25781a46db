"""The validation set: which runs make up each case, and the records they give.

``run_suite(quick=True)`` runs every case's baseline; ``quick=False`` adds, for every
case, the variants that show what moves each number (formulation choices, the
friction law, the shear stiffness, the lining model, dt, the integrator).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import CASE_NAMES, rockfall, scenes, sweeps, wave
from .records import Record

PAPER_T2 = "paper Table 2"
CLOSED = "closed form"
CHAIN = "closed form: chain long-wave speed"

# Table 2 and section 4.2 of the paper
PAPER_WAVE = {"c0": 67.41, "c1": 76.09, "c_v": 66.71, "c_e": 66.42}
PAPER_ROCKFALL = {
    1: {"settlement_25ms": 0.143, "bottom_strain_peak": -0.089, "force_ratio": 1.59},
    2: {"settlement_25ms": 0.116, "bottom_strain_peak": -0.038, "force_ratio": 1.33},
    3: {"bottom_strain_peak": -0.095, "force_ratio": 1.66},
    4: {"bottom_strain_peak": -0.036, "force_ratio": 1.31},
}
CERI_RATIO = 2.0      # CERI full-scale falling-weight tests, 90 cm sand: transmitted ~ 2 x impact


# variants: name -> changes to the case's scene (dotted paths, see scenes.changed)
_E, _NU = 1.0e4, 0.3
WAVE_VARIANTS = {
    "dt=5e-5": {"time.dt": 5e-5, "time.end": 0.2},
    "dt=2.5e-5": {"time.dt": 2.5e-5, "time.end": 0.2},
    "integrator=trapezoidal": {"integrator": "trapezoidal"},
    "detection=paper": {"contact.detection": {"policy": "paper"}},
    "rigid discs (E x 1e4)": {"materials.medium.young": 1.0e8},
    "plane-strain disc stiffness": {"materials.medium.young": _E * (1 - _NU) / ((1 + _NU) * (1 - 2 * _NU))},
}
ROCKFALL_VARIANTS = {
    "dt=5e-5": {"time.dt": 5e-5, "time.steps": 800},
    "integrator=trapezoidal": {"integrator": "trapezoidal"},
    "detection=paper": {"contact.detection": {"policy": "paper"}},
    "shear stiffness 0.1 kp": {"contact.shear.stiffness": 1.0e3},
    "shear stiffness 10 kp": {"contact.shear.stiffness": 1.0e5},
    "friction law coulomb_friction": {"contact.shear": {"law": "coulomb_friction", "friction": 0.5}},
    "frictionless": {"contact.shear": None},
    "fixed springs mode=increment": {"fixed_springs.0.mode": "increment", "fixed_springs.1.mode": "increment"},
}


def _lining_20(scene: dict) -> dict:
    """The lining as 20 discs of radius 0.1 (centres at y = -0.05) instead of 40 of 0.05.

    Disc indices shift by -20; the fixed-spring list of sand discs and the probes' discs are
    shifted to match."""
    out = scenes.changed(scene, {"discs.0": {"row": {"start": [-1.9, -0.05], "count": 20, "radius": 0.1,
                                                     "material": "lining", "group": "lining"}}})
    out["fixed_springs"][1]["discs"] = [i - 20 for i in scene["fixed_springs"][1]["discs"]]
    for probe in out.get("probes", []):
        if "disc" in probe:
            probe["disc"] -= 20
    return out


ROCKFALL_VARIANTS["lining 20 discs r=0.1"] = _lining_20    # a scene transform, not dotted changes


def _apply(scene: dict, changes) -> dict:
    """A variant is a dict of dotted changes or a function scene -> scene."""
    return changes(scene) if callable(changes) else scenes.changed(scene, changes)


@dataclass
class CaseRun:
    """Everything one case produced: its records and the results behind the figures."""
    name: str
    records: list = field(default_factory=list)
    results: dict = field(default_factory=dict)     # variant -> result object


def wave_records(case: str, r: wave.WaveResult, variant: str = "baseline") -> list[Record]:
    kw = dict(case=case, wall_s=r.wall_s, steps=r.steps, variant=variant)
    out = []
    if variant == "baseline":
        out += [Record(quantity="c0", value=r.c0, reference=PAPER_WAVE["c0"], source=PAPER_T2, unit="m/s", **kw),
                Record(quantity="c1", value=r.c1, reference=PAPER_WAVE["c1"], source=PAPER_T2, unit="m/s", **kw),
                Record(quantity="c_chain", value=r.c_chain, reference=PAPER_WAVE["c_v"],
                       source=PAPER_T2 + " (c_v)", unit="m/s", **kw)]
    out += [Record(quantity="c_v", value=r.c_v, reference=PAPER_WAVE["c_v"], source=PAPER_T2, unit="m/s", **kw),
            Record(quantity="c_e", value=r.c_e, reference=PAPER_WAVE["c_e"], source=PAPER_T2, unit="m/s", **kw),
            Record(quantity="c_v_vs_chain", value=r.c_v, reference=r.c_chain, source=CHAIN, unit="m/s", **kw),
            Record(quantity="peak_velocity_mean", value=r.peak_velocity_mean, unit="m/s", **kw),
            Record(quantity="peak_strain_mean", value=r.peak_strain_mean, **kw)]
    return out


def _fmt_value(v: float) -> str:
    return f"{v:g}"


def _spread(a) -> float:
    a = np.asarray(a, dtype=float)
    return float((a.max() - a.min()) / abs(a.mean()))


def sweep_records(res: sweeps.SweepResult) -> list[Record]:
    case = f"sweep_{res.sweep}"
    out = []
    for v, r in zip(res.values, res.runs):
        tag = f"@{res.sweep}={_fmt_value(v)}"
        kw = dict(case=case, wall_s=r.wall_s, steps=r.steps)
        out += [Record(quantity="c_v" + tag, value=r.c_v, reference=r.c_chain, source=CHAIN, unit="m/s", **kw),
                Record(quantity="c_e" + tag, value=r.c_e, reference=r.c_chain, source=CHAIN, unit="m/s", **kw),
                Record(quantity="peak_velocity_mean" + tag, value=r.peak_velocity_mean, unit="m/s", **kw),
                Record(quantity="peak_strain_mean" + tag, value=r.peak_strain_mean, **kw)]
    kw = dict(case=case, wall_s=float(sum(r.wall_s for r in res.runs)), steps=int(sum(r.steps for r in res.runs)))
    x = np.log(res.values)
    if res.sweep == "spring":
        # trends: log-log slopes against kp; chain theory gives the slope of c_chain
        out += [Record(quantity="loglog_slope_c_v", value=float(np.polyfit(x, np.log(res.series("c_v")), 1)[0]),
                       reference=float(np.polyfit(x, np.log(res.series("c_chain")), 1)[0]),
                       source=CHAIN + " (slope)", **kw),
                Record(quantity="loglog_slope_peak_strain",
                       value=float(np.polyfit(x, np.log(-res.series("peak_strain_mean")), 1)[0]), **kw)]
    elif res.sweep == "velocity":
        v0 = np.asarray(res.values)
        out += [Record(quantity="spread_peak_velocity_per_v0", value=_spread(res.series("peak_velocity_mean") / v0),
                       reference=0.0, source=CLOSED + " (linear model)", **kw),
                Record(quantity="spread_peak_strain_per_v0", value=_spread(res.series("peak_strain_mean") / v0),
                       reference=0.0, source=CLOSED + " (linear model)", **kw),
                Record(quantity="spread_c_v", value=_spread(res.series("c_v")), reference=0.0,
                       source=CLOSED + " (linear model)", **kw)]
    else:
        out += [Record(quantity="spread_c_v", value=_spread(res.series("c_v")), reference=0.0,
                       source=CLOSED + " (scale-free chain)", **kw),
                Record(quantity="spread_peak_strain", value=_spread(res.series("peak_strain_mean")),
                       reference=0.0, source=CLOSED + " (scale-free chain)", **kw)]
    return out


def rockfall_records(case: int, r: rockfall.RockfallResult, variant: str = "baseline") -> list[Record]:
    name = f"rockfall_case{case}"
    paper = PAPER_ROCKFALL[case]
    kw = dict(case=name, wall_s=r.wall_s, steps=r.steps, variant=variant)

    def ref(q):
        return paper.get(q), ("paper section 4.2" if q in paper else "")

    out = []
    for q, v, unit in (("settlement_25ms", r.settlement, "m"), ("bottom_strain_peak", r.bottom_strain_peak, ""),
                       ("force_ratio", r.force_ratio, "")):
        ref_v, src = ref(q)
        out.append(Record(quantity=q, value=v, reference=ref_v, source=src, unit=unit, **kw))
    hexagonal = case in rockfall.HEXAGONAL
    out.append(Record(quantity="spread_angle_deg", value=r.spread_angle_deg, reference=30.0 if hexagonal else 0.0,
                      source="paper section 4.2 (about 30 deg)" if hexagonal else "paper section 4.2 (one-dimensional)",
                      unit="deg", **kw))
    out.append(Record(quantity="transmitted_ratio", value=r.transmitted_ratio, reference=CERI_RATIO,
                      source="CERI full-scale tests (about 2)", **kw))
    return out


def run_case(name: str, quick: bool = True, progress=None) -> CaseRun:
    """Run one case (and, unless quick, its variants)."""
    if name not in CASE_NAMES:
        raise ValueError(f"case: unknown {name!r}; allowed: {', '.join(CASE_NAMES)}")
    run = CaseRun(name)
    say = progress or (lambda msg: None)
    if name == "wave_1d":
        base = wave.basic_scene()
        say(f"{name}")
        r = wave.run(base)
        run.results["baseline"] = r
        run.records += wave_records(name, r)
        if not quick:
            for variant, changes in WAVE_VARIANTS.items():
                say(f"{name} [{variant}]")
                rv = wave.run(_apply(base, changes))
                run.results[variant] = rv
                run.records += wave_records(name, rv, variant)
    elif name.startswith("sweep_"):
        say(name)
        res = sweeps.run(name[len("sweep_"):])
        run.results["baseline"] = res
        run.records += sweep_records(res)
    else:
        case = int(name[-1])
        base = rockfall.case_scene(case)
        say(name)
        r = rockfall.run(base, case)
        run.results["baseline"] = r
        run.records += rockfall_records(case, r)
        if not quick and case in (1, 2):
            for variant, changes in ROCKFALL_VARIANTS.items():
                say(f"{name} [{variant}]")
                rv = rockfall.run(_apply(base, changes), case)
                run.results[variant] = rv
                run.records += rockfall_records(case, rv, variant)
    return run


def run_suite(cases=CASE_NAMES, quick: bool = True, progress=None) -> list[CaseRun]:
    return [run_case(c, quick, progress) for c in cases]
