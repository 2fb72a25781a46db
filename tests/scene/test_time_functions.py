"""Functions of time (ddaframe.timefunctions) and how scenes write them.

Tolerances: a closed form is compared within round-off, ROUND = 64 eps relative to the
scale |f| |t1 - t0| of the integral (a few dozen floating-point operations, none of them
cancelling more than the scale). A fine midpoint quadrature is compared within its own error
bound, derived where it is used (``midpoint``), plus ROUND.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from conftest import run_cli_many

from ddaframe.errors import SceneError
from ddaframe.scene.build import build_scene, build_scene_from_file
from ddaframe.timefunctions import (
    Constant,
    Ramp,
    Sine,
    Table,
    TimeFunctionError,
    VectorFunction,
    read_table,
    time_function,
    vector_function,
)

EPS = np.finfo(float).eps
ROUND = 64 * EPS


def midpoint(f, t0: float, t1: float, n: int = 200_000) -> float:
    """Midpoint rule with n equal cells. Its error: on a cell of width h where f is smooth,
    |error| <= h^3 max|f''| / 24; on a cell where f is linear, 0; on a cell holding a kink of
    a function with slopes at most L, |int f - h f(c)| <= int |f - f(c)| <= L h^2 / 4."""
    h = (t1 - t0) / n
    c = t0 + h * (np.arange(n) + 0.5)
    return float(h * np.sum(f(c)))


def kink_bound(slope: float, kinks: int, t0: float, t1: float, n: int = 200_000) -> float:
    """Midpoint error bound of a piecewise-linear f: ``kinks`` cells with a kink, L h^2 / 4 each."""
    h = (t1 - t0) / n
    return kinks * slope * h * h / 4


def scale(fmax: float, t0: float, t1: float) -> float:
    return ROUND * fmax * abs(t1 - t0)


# =========================================================================== each kind


def test_constant():
    f = Constant(2.5)
    assert f.is_constant
    np.testing.assert_array_equal(f.value(np.array([-1.0, 0.0, 7.0])), 2.5)
    assert f.value(3.0) == 2.5 and np.ndim(f.value(3.0)) == 0
    assert f.integral(1.0, 3.0) == 5.0 and f.integral(3.0, 1.0) == -5.0
    assert f.increment(0.0, 9.0) == 0.0


RAMP = {"start_time": 0.5, "end_time": 2.0, "start_value": -1.0, "end_value": 3.0}


def ramp_antiderivative(t: float) -> float:
    """By hand: int_0^t of the ramp RAMP (start_value before 0.5, linear with slope
    (3 - -1) / 1.5 to 3 at 2.0, 3 after)."""
    s, e, a, b = RAMP["start_time"], RAMP["end_time"], RAMP["start_value"], RAMP["end_value"]
    slope = (b - a) / (e - s)
    if t <= s:
        return a * t
    if t <= e:
        return a * s + a * (t - s) + 0.5 * slope * (t - s) ** 2
    return a * s + 0.5 * (a + b) * (e - s) + b * (t - e)


def test_ramp_values():
    f = Ramp(**RAMP)
    assert not f.is_constant
    np.testing.assert_allclose(f.value([-3.0, 0.5, 1.25, 2.0, 10.0]), [-1.0, -1.0, 1.0, 3.0, 3.0],
                               rtol=ROUND)
    assert f.increment(0.0, 10.0) == 4.0
    with pytest.raises(TimeFunctionError, match="end_time must be > start_time"):
        Ramp(end_time=1.0, end_value=1.0, start_time=1.0)


@pytest.mark.parametrize("t0, t1", [(-1.0, 3.0), (0.6, 0.7), (1.0, 2.5), (0.0, 0.4), (2.2, 5.0),
                                    (3.0, -1.0), (1.9, 1.9)])
def test_ramp_integral_is_exact(t0, t1):
    f = Ramp(**RAMP)
    exact = ramp_antiderivative(t1) - ramp_antiderivative(t0)
    tol = scale(3.0, t0, t1) + ROUND * 3.0 * 2.0         # the hand form sums terms up to 3 * 2 s
    assert abs(f.integral(t0, t1) - exact) <= tol
    if t1 > t0:    # the ramp has 2 kinks, slope at most 4 / 1.5
        assert abs(f.integral(t0, t1) - midpoint(f.value, t0, t1)) <= kink_bound(4 / 1.5, 2, t0, t1) + tol


SINE = {"amplitude": 1.5, "frequency": 2.0, "phase": 0.4, "offset": 0.3, "start_time": 0.25}


def sine_by_hand(t: float) -> float:
    """int_0^t of SINE: 0.3 t, plus A (cos(phase) - cos(w (t - s) + phase)) / w after s."""
    a, f, p, o, s = (SINE[k] for k in ("amplitude", "frequency", "phase", "offset", "start_time"))
    w = 2 * math.pi * f
    return o * t + (a * (math.cos(p) - math.cos(w * (t - s) + p)) / w if t > s else 0.0)


def test_sine_values():
    f = Sine(**SINE)
    w = 2 * math.pi * 2.0
    assert f.value(0.0) == 0.3 and f.value(0.2499) == 0.3          # offset before start_time
    np.testing.assert_allclose(f.value([0.25, 1.0]), 0.3 + 1.5 * np.sin(w * np.array([0.0, 0.75]) + 0.4),
                               rtol=ROUND)
    # with the defaults, offset + A sin(2 pi f t + phase) of the definition
    g = Sine(amplitude=2.0, frequency=0.5, phase=1.0)
    t = np.linspace(0, 3, 7)
    np.testing.assert_allclose(g.value(t), 2.0 * np.sin(np.pi * t + 1.0), rtol=ROUND, atol=2.0 * ROUND)
    with pytest.raises(TimeFunctionError, match="frequency"):
        Sine(amplitude=1.0, frequency=0.0)


@pytest.mark.parametrize("t0, t1", [(0.3, 2.0), (0.0, 1.0), (-1.0, 0.2), (1.0, 1.0 + 1e-6), (2.0, 0.5)])
def test_sine_integral_is_exact(t0, t1):
    f = Sine(**SINE)
    exact = sine_by_hand(t1) - sine_by_hand(t0)
    assert abs(f.integral(t0, t1) - exact) <= scale(1.8, t0, t1) + ROUND * 1.5 / (4 * math.pi) * 4
    a, b, sign = min(t0, t1), max(t0, t1), (1.0 if t1 >= t0 else -1.0)
    # midpoint, split at start_time (where f jumps by A sin(phase)); on the smooth part
    # |error| <= (b - a) h^2 A w^2 / 24 with h = (b - a) / n
    pieces = [(a, min(b, 0.25)), (max(a, 0.25), b)]
    quad = sum(midpoint(f.value, p, q) for p, q in pieces if q > p)
    w2 = (2 * math.pi * 2.0) ** 2
    bound = sum((q - p) ** 3 / 200_000 ** 2 * 1.5 * w2 / 24 for p, q in pieces if q > p)
    assert abs(f.integral(t0, t1) - sign * quad) <= bound + scale(1.8, t0, t1) + 1e-15


def test_sine_integral_of_a_short_step_keeps_its_relative_accuracy():
    """A step of 1e-9 s at t = 123 s: the difference of cosines is written as a product of
    sines of (theta0 + theta1) / 2 and of w (t1 - t0) / 2 (t1 - t0 is exact in floating
    point), so the integral keeps its relative accuracy: the angle w t ~ 2300 rad is known to
    ~eps w t = 5e-13 rad, which is 1e-12 of sin(angle) = 0.74 (tolerance 1e-11). Written as
    (cos(w t0) - cos(w t1)) / w it would lose 6e-6 (the two angles' rounding over w dt)."""
    f = Sine(amplitude=1.0, frequency=3.0)
    t0 = 123.456
    t1 = t0 + 1e-9
    dt, w = t1 - t0, 6 * math.pi                     # dt: the step as stored, exactly
    exact = dt * math.sin(w * (t0 + dt / 2)) * (math.sin(w * dt / 2) / (w * dt / 2))
    assert abs(f.integral(t0, t1) - exact) <= 1e-11 * abs(exact)


TABLE_T = [0.0, 0.5, 1.0, 2.0, 2.1]
TABLE_V = [1.0, -1.0, 2.0, 2.0, 0.0]


def table_by_hand(t0: float, t1: float) -> float:
    """int of the TABLE over [t0, t1] (t0 < t1) cut into the pieces between the points,
    each a trapezoid; 1.0 held before 0, 0.0 after 2.1."""
    cuts = sorted({t0, t1, *[x for x in TABLE_T if t0 < x < t1]})
    f = lambda x: float(np.interp(x, TABLE_T, TABLE_V))
    return sum(0.5 * (q - p) * (f(p) + f(q)) for p, q in itertools.pairwise(cuts))


def test_table_values_hold_outside():
    f = Table(TABLE_T, TABLE_V)
    np.testing.assert_allclose(f.value([-5.0, 0.0, 0.25, 1.5, 2.05, 2.1, 9.0]),
                               [1.0, 1.0, 0.0, 2.0, 1.0, 0.0, 0.0], rtol=ROUND, atol=ROUND)
    # whole table by hand: trapezoids 0 + 0.25 + 2 + 0.1 = 2.35 over [0, 2.1], plus the held
    # ends: 1.0 over [-1, 0] and 0.0 over [2.1, 3]
    assert abs(f.integral(-1.0, 3.0) - (1.0 + 2.35 + 0.0)) <= scale(2.0, -1.0, 3.0)


@pytest.mark.parametrize("t0, t1", [(-1.0, 3.0), (0.1, 0.2), (0.1, 0.7), (0.25, 2.05), (0.5, 1.0),
                                    (2.05, 2.1), (3.0, 4.0), (-2.0, -1.0), (0.75, 0.75)])
def test_table_integral_is_exact(t0, t1):
    f = Table(TABLE_T, TABLE_V)
    exact = table_by_hand(t0, t1) if t1 > t0 else 0.0
    assert abs(f.integral(t0, t1) - exact) <= scale(2.0, t0, t1) + ROUND * 4
    assert f.integral(t1, t0) == -f.integral(t0, t1)
    if t1 > t0:   # 5 kinks at most, slopes at most 20 (2 -> 0 in 0.1 s)
        assert abs(f.integral(t0, t1) - midpoint(f.value, t0, t1)) <= \
            kink_bound(20.0, 5, t0, t1) + scale(2.0, t0, t1) + ROUND * 4


def test_integrals_broadcast_and_add_up():
    f = Table(TABLE_T, TABLE_V)
    edges = np.linspace(-0.5, 2.6, 32)
    pieces = f.integral(edges[:-1], edges[1:])
    assert pieces.shape == (31,)
    assert abs(pieces.sum() - f.integral(-0.5, 2.6)) <= 32 * ROUND * 2.0 * 3.1
    g = Sine(**SINE)
    assert abs(g.integral(edges[:-1], edges[1:]).sum() - g.integral(-0.5, 2.6)) <= 32 * ROUND * 3.1 * 2


@pytest.mark.parametrize("times, values, problem", [
    ([0.0], [1.0], "at least 2 points"),
    ([0.0, 1.0], [1.0], "same length"),
    ([0.0, 1.0, 1.0], [1.0, 2.0, 3.0], "strictly increasing"),
    ([0.0, np.nan], [1.0, 2.0], "finite"),
])
def test_table_points_are_checked(times, values, problem):
    with pytest.raises(TimeFunctionError, match=problem):
        Table(times, values)


def test_vector_function():
    v = VectorFunction([1.0, Ramp(end_time=2.0, end_value=4.0)])
    assert not v.is_constant and VectorFunction([1, Constant(2)]).is_constant
    np.testing.assert_array_equal(v.value(1.0), [1.0, 2.0])
    assert v.value(np.array([0.0, 1.0, 3.0])).shape == (3, 2)
    np.testing.assert_allclose(v.integral(0.0, 3.0), [3.0, 4.0 + 4.0], rtol=ROUND)
    np.testing.assert_array_equal(v.increment(0.0, 1.0), [0.0, 2.0])


def test_functions_from_mappings():
    f = time_function({"ramp": {"end_time": 2.0, "end_value": 4.0}})
    assert isinstance(f, Ramp) and f.value(1.0) == 2.0
    assert time_function(3).value(0.0) == 3.0
    g = time_function({"table": {"times": [0, 1], "values": [0, 2], "scale": 0.5}})
    assert g.value(1.0) == 1.0
    v = vector_function([0, {"sine": {"amplitude": 1.0, "frequency": 1.0}}])
    assert v.value(0.25)[1] == pytest.approx(1.0, rel=ROUND)


# ============================================================================ in scenes


def scene(force) -> dict:
    return {"time": {"dt": 1e-3, "steps": 5},
            "materials": {"m": {"density": 1.0, "young": 1e4, "poisson": 0.2}},
            "discs": [{"center": [0.0, 0.0], "radius": 0.5, "material": "m"},
                      {"center": [2.0, 0.0], "radius": 0.5, "material": "m"}],
            "point_loads": [{"disc": 1, "force": [0.5, -1.0]}, {"disc": 0, "force": force}]}


def test_numbers_stay_plain_arrays_and_functions_are_kept():
    built = build_scene(scene([{"constant": 1}, 2]))
    assert built.point_loads.varying.size == 0 and built.point_loads.functions == ()
    np.testing.assert_array_equal(built.point_loads.force, [[0.5, -1.0], [1.0, 2.0]])
    built = build_scene(scene([{"ramp": {"start_time": 1.0, "end_time": 2.0, "start_value": 3.0,
                                         "end_value": 5.0}}, 2]))
    loads = built.point_loads
    assert loads.varying.tolist() == [1] and len(loads.functions) == 1
    np.testing.assert_array_equal(loads.force, [[0.5, -1.0], [3.0, 2.0]])     # the value at t = 0
    np.testing.assert_array_equal(loads.functions[0].value(1.5), [4.0, 2.0])


ACC_CSV = "time, acc, other\n0.0, 0.0, x\n0.5, 0.1, y\n\n1.0, -0.2, z\n"


def test_table_from_csv_relative_to_the_scene_file(tmp_path, monkeypatch):
    folder = tmp_path / "case"
    (folder / "data").mkdir(parents=True)
    (folder / "data" / "acc.csv").write_text(ACC_CSV)
    path = folder / "scene.yaml"
    path.write_text(
        "time: {dt: 1.0e-3, steps: 5}\n"
        "materials: {m: {density: 1.0, young: 1.0e+4, poisson: 0.2}}\n"
        "discs: [{center: [0.0, 0.0], radius: 0.5, material: m}]\n"
        "point_loads:\n"
        "  - disc: 0\n"
        "    force: [0, {table: {file: data/acc.csv, value_column: acc, scale: 9.81}}]\n")
    monkeypatch.chdir(tmp_path)                 # not the scene's folder
    built = build_scene_from_file(path)
    f = built.point_loads.functions[0]
    np.testing.assert_array_equal(f.components[1].times, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(f.value(0.75), [0.0, 9.81 * (-0.05)], rtol=ROUND)
    np.testing.assert_allclose(f.value(5.0), [0.0, -0.2 * 9.81], rtol=ROUND)       # last value held
    _, values = read_table(folder / "data" / "acc.csv", value_column="acc")
    np.testing.assert_array_equal(values, [0.0, 0.1, -0.2])


def scene_error(force) -> str:
    with pytest.raises(SceneError) as info:
        build_scene(scene(force))
    message = str(info.value)
    assert "\n" not in message
    return message


BROKEN = [
    # (id, force, start of the message, fragments)
    ("nan", [1.0, float("nan")], "point_loads[1].force[1]: must be a finite number", ["got nan"]),
    ("bool", [True, 1.0], "point_loads[1].force[0]: must be a number or a function of time",
     ["got True", "allowed: a number or a mapping with one key"]),
    ("string", ["1.0", 1.0], "point_loads[1].force[0]: must be a number", ["got '1.0'"]),
    ("one component", [1.0], "point_loads[1].force: wrong number of items (1)",
     ["got [1.0]", "list of 2 items"]),
    ("unknown kind", [0, {"rampe": {"end_time": 1}}], "point_loads[1].force[1]: must be a number or a",
     ["got {'rampe'", "{ramp: {...}}"]),
    ("two kinds", [0, {"constant": 1, "sine": {}}], "point_loads[1].force[1]: must be", ["got {'constant'"]),
    ("ramp end before start", [0, {"ramp": {"start_time": 2.0, "end_time": 1.0, "end_value": 1.0}}],
     "point_loads[1].force[1].ramp.end_time: must be > start_time = 2", ["got 1.0"]),
    ("ramp missing end value", [0, {"ramp": {"end_time": 1.0}}],
     "point_loads[1].force[1].ramp.end_value: required key is missing", ["got keys [end_time]"]),
    ("ramp unknown key", [0, {"ramp": {"end_time": 1.0, "end_value": 1, "slope": 2}}],
     "point_loads[1].force[1].ramp.slope: unknown key", ["got 2", "start_time, end_time"]),
    ("sine zero frequency", [0, {"sine": {"amplitude": 1, "frequency": 0}}],
     "point_loads[1].force[1].sine.frequency: must be > 0", ["got 0", "allowed: number > 0"]),
    ("sine inf amplitude", [0, {"sine": {"amplitude": float("inf"), "frequency": 1}}],
     "point_loads[1].force[1].sine.amplitude: must be a finite number", ["got inf"]),
    ("constant string", [{"constant": "big"}, 0], "point_loads[1].force[0].constant: wrong type (str)",
     ["got 'big'"]),
    ("table not increasing", [0, {"table": {"times": [0, 2, 1], "values": [0, 1, 2]}}],
     "point_loads[1].force[1].table.times: must be strictly increasing (times[2] = 1 is not after",
     ["got [0, 2, 1]"]),
    ("table lengths", [0, {"table": {"times": [0, 1], "values": [0, 1, 2]}}],
     "point_loads[1].force[1].table: times and values differ in length (2 and 3)", ["allowed: times: [...]"]),
    ("table one point", [0, {"table": {"times": [0], "values": [1]}}],
     "point_loads[1].force[1].table.times: wrong number of items (1)", ["at least 2 items"]),
    ("table nan", [0, {"table": {"times": [0, 1], "values": [0, float("nan")]}}],
     "point_loads[1].force[1].table.values[1]: must be a finite number", ["got nan"]),
    ("table inline and file", [0, {"table": {"times": [0, 1], "values": [0, 1], "file": "a.csv"}}],
     "point_loads[1].force[1].table: give times and values, or file, not both", ["'file': 'a.csv'"]),
    ("table nothing", [0, {"table": {}}], "point_loads[1].force[1].table: give both times and values",
     ["got {}"]),
    ("table columns without a file", [0, {"table": {"times": [0, 1], "values": [0, 1], "time_column": "t"}}],
     "point_loads[1].force[1].table: time_column: only with a file", ["'time_column': 't'"]),
    ("table file missing", [0, {"table": {"file": "no_such_table.csv"}}],
     "point_loads[1].force[1].table.file: table file not found", ["got 'no_such_table.csv'"]),
    ("table file a folder", [0, {"table": {"file": "."}}],
     "point_loads[1].force[1].table.file: table file is a folder, not a file", ["got '.'"]),
]


@pytest.mark.parametrize("force, start, fragments", [b[1:] for b in BROKEN], ids=[b[0] for b in BROKEN])
def test_bad_functions_are_one_line_errors(force, start, fragments):
    message = scene_error(force)
    assert message.startswith(start), message
    assert "allowed: " in message, message
    for fragment in fragments:
        assert fragment in message, (fragment, message)


CSV_SCENE = ("time: {{dt: 1.0e-3, steps: 5}}\n"
             "materials: {{m: {{density: 1.0, young: 1.0e+4, poisson: 0.2}}}}\n"
             "discs: [{{center: [0.0, 0.0], radius: 0.5, material: m}}]\n"
             "point_loads:\n"
             "  - disc: 0\n"
             "    force: [0, {{table: {table}}}]\n")

#: id -> (CSV text or None, the table mapping, fragments of the error line)
CSV_BROKEN = {
    "file-missing": (None, "{file: acc.csv}", [("scene.yaml: point_loads[0].force[1].table.file (line 6): "
                                                "table file not found"), "got 'acc.csv'"]),
    "column-missing": ("time,acc\n0,0\n1,1\n", "{file: acc.csv}",
                       [("point_loads[0].force[1].table.value_column (line 6): no column 'value' in the "
                         "header (line 1) of acc.csv"), "got 'value'", "allowed: one of the columns 'time', 'acc'"]),
    "time-column-missing": ("t,value\n0,0\n1,1\n", "{file: acc.csv}",
                            ["point_loads[0].force[1].table.time_column (line 6): no column 'time'", "got 'time'"]),
    "not-a-number": ("time,value\n0,0\n0.5,abc\n1,1\n", "{file: acc.csv}",
                     [("point_loads[0].force[1].table.file (line 6): not a number in column 'value' on line 3 "
                       "of acc.csv"), "got 'abc'"]),
    "empty-cell": ("time,value\n0,0\n0.5\n", "{file: acc.csv}",
                   ["table.file (line 6): not a number in column 'value' on line 3 of acc.csv", "got ''"]),
    "not-increasing": ("time,value\n0,0\n1,1\n1,2\n", "{file: acc.csv}",
                       [("table.file (line 6): the times must be strictly increasing in columns 'time', "
                         "'value' of acc.csv (line 4: time 1)"), "got 'acc.csv'"]),
    "one-row": ("time,value\n0,0\n", "{file: acc.csv}",
                ["table.file (line 6): a table needs at least 2 points (got 1)", "of acc.csv"]),
    "empty-file": ("", "{file: acc.csv}", ["table.file (line 6): the table file acc.csv is empty"]),
}


@pytest.mark.parametrize("case", list(CSV_BROKEN))
def test_bad_table_files_are_one_line_errors(tmp_path, case):
    text, table, fragments = CSV_BROKEN[case]
    if text is not None:
        (tmp_path / "acc.csv").write_text(text)
    path = tmp_path / "scene.yaml"
    path.write_text(CSV_SCENE.format(table=table))
    with pytest.raises(SceneError) as info:
        build_scene_from_file(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith("scene.yaml: "), message
    for fragment in fragments:
        assert fragment in message, (fragment, message)


CLI_BROKEN = {
    "ramp-end-before-start": ("{ramp: {start_time: 2.0, end_time: 1.0, end_value: 1.0}}",
                              [("scene.yaml: point_loads[0].force[1].ramp.end_time (line 6): must be > "
                                "start_time = 2"), "got 1.0"]),
    "unknown-kind": ("{step: {time: 1.0}}", [("point_loads[0].force[1] (line 6): must be a number or a "
                                             "function of time"), "got {'step': {'time': 1.0}}"]),
    "csv-missing": ("{table: {file: nothing.csv}}", [("point_loads[0].force[1].table.file (line 6): table "
                                                      "file not found"), "got 'nothing.csv'"]),
    "csv-column": ("{table: {file: acc.csv, time_column: t}}",
                   ["point_loads[0].force[1].table.time_column (line 6): no column 't'", "got 't'"]),
}


def test_bad_functions_through_the_cli_exit_2_with_one_line(tmp_path):
    jobs, folders = {}, {}
    for case, (function, _) in CLI_BROKEN.items():
        for command in ("check", "run"):
            folder = tmp_path / f"{case}-{command}"
            folder.mkdir()
            (folder / "acc.csv").write_text("time,value\n0,0\n1,1\n")
            scene_file = folder / "scene.yaml"
            scene_file.write_text(CSV_SCENE.format(table="{}").replace("{table: {}}", function))
            jobs[case, command] = (["check", scene_file] if command == "check"
                                   else ["run", scene_file, "--out", folder / "out", "--quiet"])
            folders[case, command] = folder
    good = tmp_path / "good"
    good.mkdir()
    (good / "acc.csv").write_text("time,value\n0,0\n1,1\n")
    (good / "scene.yaml").write_text(CSV_SCENE.format(table="{file: acc.csv, scale: 2.0}"))
    jobs["good"] = ["check", good / "scene.yaml"]
    results = run_cli_many(jobs)
    assert results["good"].returncode == 0, results["good"].stderr
    for (case, command), folder in folders.items():
        proc = results[case, command]
        assert proc.returncode == 2, (case, command, proc.stderr)
        assert "Traceback" not in proc.stderr and proc.stdout == ""
        lines = proc.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith("ddaframe: error: "), proc.stderr
        for fragment in CLI_BROKEN[case][1]:
            assert fragment in lines[0], (fragment, lines[0])
        assert not (folder / "out").exists()          # nothing written
