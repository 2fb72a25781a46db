"""Functions of time: the one vocabulary of the scene's quantities that vary in time.

A scene writes a function of time as a number (a constant) or as a mapping with one key,
its kind (``ddaframe.scene.schema.TimeFunctionInput``)::

    2.0                                              # = {constant: 2.0}
    {constant: 2.0}
    {ramp: {end_time: 1.0, end_value: 5.0}}          # start_time, start_value: default 0
    {sine: {amplitude: 1.0, frequency: 2.0}}         # phase, offset, start_time: default 0
    {table: {times: [0, 1, 2], values: [0, 1, 0]}}   # or {file: acc.csv, time_column: t,
                                                     #     value_column: a, scale: 9.81}

and a vector (a force [fx, fy], a velocity [vx, vy]) as a list of such entries, one per
component (``VectorFunction``). The kinds, with t in s:

* ``Constant(c)``: f(t) = c.
* ``Ramp(end_time, end_value, start_time=0, start_value=0)``: linear from ``start_value``
  at ``start_time`` to ``end_value`` at ``end_time`` (> start_time); ``start_value`` before,
  ``end_value`` after.
* ``Sine(amplitude, frequency, phase=0, offset=0, start_time=0)``:
  f(t) = offset + amplitude sin(2 pi frequency (t - start_time) + phase) from ``start_time``
  on, and f(t) = offset before it (so with the defaults f(t) = A sin(2 pi f t) for t >= 0; a
  phase other than 0 makes f jump by A sin(phase) at ``start_time``).
* ``Table(times, values)``: piecewise linear through the points (times strictly
  increasing, at least 2); the first value is held before the first time and the last
  value after the last time. ``read_table`` reads the points from a CSV file.

Each function has ``value(t)`` (t a float or an array), ``integral(t0, t1)``, the exact
integral of f over [t0, t1] (closed forms; for the piecewise-linear kinds the trapezoid
sum over the breakpoints within [t0, t1], exact for a piecewise-linear f; negative when
t1 < t0), and ``increment(t0, t1) = value(t1) - value(t0)``: a prescribed velocity gives the
displacement of a step as ``integral(t, t + dt)``, a prescribed displacement as
``increment(t, t + dt)``.

``time_function`` / ``vector_function`` build the functions of scene entries (numbers,
validated schema objects or their mappings); a table file that cannot be used raises a
``TimeFunctionError`` naming the key of the entry, which the scene builder reports as a
one-line scene error (``ddaframe.scene.build``).

Only numpy is imported.
"""
from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "KINDS",
    "Constant",
    "PiecewiseLinear",
    "Ramp",
    "Sine",
    "Table",
    "TimeFunction",
    "TimeFunctionError",
    "VectorFunction",
    "read_table",
    "time_function",
    "vector_function",
]

#: the kinds of a time function, as the keys of its one-key mapping
KINDS = ("constant", "ramp", "sine", "table")


class TimeFunctionError(ValueError):
    """A time function that cannot be built. ``key``: where in the entry, e.g.
    ``("table", "file")`` (a ``vector_function`` puts the component index in front);
    ``problem``, ``value``, ``allowed``: the parts of the scene builder's one-line message."""

    def __init__(self, problem: str, value: Any, allowed: str, key: tuple = ()):
        self.problem, self.value, self.allowed, self.key = problem, value, allowed, tuple(key)
        where = ".".join(str(k) for k in self.key)
        super().__init__(f"{where + ': ' if where else ''}{problem}; got {value!r}; allowed: {allowed}")

    def under(self, *prefix) -> TimeFunctionError:
        """The same error, its key under ``prefix``."""
        return TimeFunctionError(self.problem, self.value, self.allowed, tuple(prefix) + self.key)


def _times(t) -> np.ndarray:
    return np.asarray(t, dtype=np.float64)


def _out(x: np.ndarray):
    """A 0-d result as a numpy float, any other as the array."""
    x = np.asarray(x, dtype=np.float64)
    return x[()] if x.ndim == 0 else x


# ============================================================================ scalars


class TimeFunction:
    """A scalar function of time f(t); see the module docstring for the kinds."""

    #: f does not change in time (the callers then keep its value as a plain number)
    is_constant: bool = False

    def value(self, t):
        """f(t); t a float or an array (the result has its shape)."""
        raise NotImplementedError

    def integral(self, t0, t1):
        """The exact integral of f over [t0, t1] (t0, t1 floats or arrays that broadcast)."""
        raise NotImplementedError

    def increment(self, t0, t1):
        """f(t1) - f(t0)."""
        return _out(_times(self.value(t1)) - _times(self.value(t0)))

    @property
    def breakpoints(self) -> np.ndarray:
        """The times where f or a derivative jumps (the error-controlled steps end there);
        none for a smooth function."""
        return np.zeros(0)


class Constant(TimeFunction):
    """f(t) = c."""

    is_constant = True

    def __init__(self, c: float):
        self.c = float(c)

    def value(self, t):
        return _out(np.full(np.shape(t), self.c))

    def integral(self, t0, t1):
        return _out(self.c * (_times(t1) - _times(t0)))

    def increment(self, t0, t1):
        return _out(np.zeros(np.broadcast_shapes(np.shape(t0), np.shape(t1))))

    def __repr__(self) -> str:
        return f"Constant({self.c!r})"


def _points_problem(times: np.ndarray, values: np.ndarray) -> tuple[str, int | None] | None:
    """(what is wrong, index of the first bad point or None) of a table's points; None when
    they are fine."""
    if times.ndim != 1 or values.ndim != 1 or times.size != values.size:
        return f"times and values must be two lists of the same length (got {times.size} and {values.size})", None
    if times.size < 2:
        return f"a table needs at least 2 points (got {times.size})", None
    bad = np.flatnonzero(~(np.isfinite(times) & np.isfinite(values)))
    if bad.size:
        return "the times and values must be finite numbers", int(bad[0])
    bad = np.flatnonzero(np.diff(times) <= 0)
    if bad.size:
        return "the times must be strictly increasing", int(bad[0]) + 1
    return None


class PiecewiseLinear(TimeFunction):
    """f linear between the points (times[k], values[k]) (times strictly increasing, at least
    2), values[0] before times[0] and values[-1] after times[-1]."""

    def __init__(self, times: Sequence[float], values: Sequence[float]):
        self.times = np.array(times, dtype=np.float64)
        self.values = np.array(values, dtype=np.float64)
        wrong = _points_problem(self.times, self.values)
        if wrong is not None:
            problem, k = wrong
            raise TimeFunctionError(problem + (f" (point {k})" if k is not None else ""), list(times),
                                    "at least 2 points, finite, times strictly increasing")
        # cumulative[k]: integral of f from times[0] to times[k] (trapezoids, exact)
        areas = 0.5 * np.diff(self.times) * (self.values[1:] + self.values[:-1])
        self._cumulative = np.concatenate([[0.0], np.cumsum(areas)])

    def value(self, t):
        return _out(np.interp(_times(t), self.times, self.values))

    @property
    def breakpoints(self) -> np.ndarray:
        """Its points' times (the slope jumps there)."""
        return self.times

    def integral(self, t0, t1):
        """Trapezoids over [a, b] = [min(t0, t1), max(t0, t1)] split at the breakpoints
        strictly inside it: exact, as f is linear between them (and constant outside)."""
        t0, t1 = np.broadcast_arrays(_times(t0), _times(t1))
        a, b = np.minimum(t0, t1), np.maximum(t0, t1)
        x, y, c = self.times, self.values, self._cumulative
        fa, fb = np.interp(a, x, y), np.interp(b, x, y)
        first = np.searchsorted(x, a, side="right")        # first breakpoint > a
        last = np.searchsorted(x, b, side="left") - 1      # last breakpoint < b
        inside = first <= last                             # some breakpoint in (a, b)
        i, j = np.minimum(first, x.size - 1), np.maximum(last, 0)
        split = 0.5 * (x[i] - a) * (fa + y[i]) + (c[j] - c[i]) + 0.5 * (b - x[j]) * (y[j] + fb)
        whole = 0.5 * (b - a) * (fa + fb)
        out = np.where(inside, split, whole)
        return _out(np.where(t1 < t0, -out, out))


class Ramp(PiecewiseLinear):
    """Linear from ``start_value`` at ``start_time`` to ``end_value`` at ``end_time``
    (> start_time); ``start_value`` before and ``end_value`` after."""

    def __init__(self, end_time: float, end_value: float, start_time: float = 0.0, start_value: float = 0.0):
        if not end_time > start_time:
            raise TimeFunctionError("end_time must be > start_time", end_time,
                                    f"a time > start_time = {start_time:g} s", ("ramp", "end_time"))
        self.start_time, self.end_time = float(start_time), float(end_time)
        self.start_value, self.end_value = float(start_value), float(end_value)
        super().__init__([start_time, end_time], [start_value, end_value])

    def __repr__(self) -> str:
        return (f"Ramp(end_time={self.end_time!r}, end_value={self.end_value!r}, "
                f"start_time={self.start_time!r}, start_value={self.start_value!r})")


class Table(PiecewiseLinear):
    """Piecewise linear through the points (``times``, ``values``); the first value is held
    before the first time, the last value after the last time."""

    def __repr__(self) -> str:
        return f"Table({self.times.size} points from t = {self.times[0]:g} to {self.times[-1]:g} s)"


class Sine(TimeFunction):
    """f(t) = offset + amplitude sin(2 pi frequency (t - start_time) + phase) for
    t >= start_time, offset before."""

    def __init__(self, amplitude: float, frequency: float, phase: float = 0.0, offset: float = 0.0,
                 start_time: float = 0.0):
        if not frequency > 0:
            raise TimeFunctionError("frequency must be > 0", frequency, "a frequency > 0 in Hz",
                                    ("sine", "frequency"))
        self.amplitude, self.frequency, self.phase = float(amplitude), float(frequency), float(phase)
        self.offset, self.start_time = float(offset), float(start_time)
        self.omega = 2.0 * math.pi * self.frequency

    def value(self, t):
        t = _times(t)
        wave = self.amplitude * np.sin(self.omega * (t - self.start_time) + self.phase)
        return _out(self.offset + np.where(t >= self.start_time, wave, 0.0))

    def integral(self, t0, t1):
        """offset (t1 - t0) + A (cos theta0 - cos theta1) / omega, theta = omega (max(t, s) - s)
        + phase, the difference of cosines written as 2 sin((theta0 + theta1) / 2) sin((theta1 -
        theta0) / 2) so that a short interval keeps its relative accuracy."""
        t0, t1 = _times(t0), _times(t1)
        s, w = self.start_time, self.omega
        u0, u1 = np.maximum(t0, s) - s, np.maximum(t1, s) - s       # time since the start
        mid = w * 0.5 * (u0 + u1) + self.phase
        half = w * 0.5 * (u1 - u0)
        return _out(self.offset * (t1 - t0) + (2.0 * self.amplitude / w) * np.sin(mid) * np.sin(half))

    @property
    def breakpoints(self) -> np.ndarray:
        """Its start when after t = 0: f jumps there by A sin(phase), and its slope by
        A omega cos(phase)."""
        return np.array([self.start_time]) if self.start_time > 0.0 else np.zeros(0)

    def __repr__(self) -> str:
        return (f"Sine(amplitude={self.amplitude!r}, frequency={self.frequency!r}, phase={self.phase!r}, "
                f"offset={self.offset!r}, start_time={self.start_time!r})")


# ============================================================================ vectors


class VectorFunction:
    """A vector of functions of time, one per component (e.g. a force [fx, fy]); each given
    as a ``TimeFunction`` or a number (a constant).

    ``value(t)``, ``integral(t0, t1)``, ``increment(t0, t1)``: arrays (n,) for a float t, or
    (..., n) for an array t (the components along the last axis)."""

    def __init__(self, components: Sequence[TimeFunction | float]):
        self.components = tuple(c if isinstance(c, TimeFunction) else Constant(c) for c in components)

    @property
    def is_constant(self) -> bool:
        """Every component is constant."""
        return all(c.is_constant for c in self.components)

    def __len__(self) -> int:
        return len(self.components)

    def _stack(self, method: str, *args) -> np.ndarray:
        return np.stack([_times(getattr(c, method)(*args)) for c in self.components], axis=-1)

    def value(self, t) -> np.ndarray:
        return self._stack("value", t)

    def integral(self, t0, t1) -> np.ndarray:
        return self._stack("integral", t0, t1)

    def increment(self, t0, t1) -> np.ndarray:
        return self._stack("increment", t0, t1)

    @property
    def breakpoints(self) -> np.ndarray:
        """The components' breakpoints, sorted, each once."""
        return np.unique(np.concatenate([c.breakpoints for c in self.components] + [np.zeros(0)]))

    def __repr__(self) -> str:
        return f"VectorFunction({list(self.components)!r})"


# ====================================================================== from scene entries


def time_function(spec: Any, base_dir: str | Path | None = None) -> TimeFunction:
    """The function of one scene entry: a number, a validated schema object
    (``ddaframe.scene.schema.TimeFunctionInput``) or its mapping (validated here, e.g.
    ``{"ramp": {"end_time": 1.0, "end_value": 5.0}}``). A table's ``file`` is read relative
    to ``base_dir`` (the scene file's folder; default the working directory)."""
    if isinstance(spec, (int, float, np.integer, np.floating)) and not isinstance(spec, (bool, np.bool_)):
        return Constant(spec)
    if isinstance(spec, dict):
        from pydantic import TypeAdapter  # only for mappings given from Python

        from ddaframe.scene.schema import TimeFunctionInput
        return time_function(TypeAdapter(TimeFunctionInput).validate_python(spec), base_dir)
    for kind in KINDS:
        params = getattr(spec, kind, None)
        if params is not None:
            return _MAKERS[kind](params, base_dir)
    raise TypeError(f"not a time function: {spec!r} (a number or one of {{{' | '.join(KINDS)}: ...}})")


def vector_function(specs: Sequence[Any], base_dir: str | Path | None = None) -> VectorFunction:
    """The ``VectorFunction`` of a list of scene entries (``schema.TimeVector``); an error's
    key starts with the component index."""
    components = []
    for k, spec in enumerate(specs):
        try:
            components.append(time_function(spec, base_dir))
        except TimeFunctionError as exc:
            raise exc.under(k) from None
    return VectorFunction(components)


def _ramp(p, base_dir) -> Ramp:
    return Ramp(p.end_time, p.end_value, p.start_time, p.start_value)


def _sine(p, base_dir) -> Sine:
    return Sine(p.amplitude, p.frequency, p.phase, p.offset, p.start_time)


def _table(p, base_dir) -> Table:
    if p.file is None:
        times, values = p.times, p.values
        try:
            return Table(times, np.asarray(values, dtype=np.float64) * p.scale)
        except TimeFunctionError as exc:
            raise exc.under("table", "times") from None
    times, values = read_table(p.file, p.time_column, p.value_column, base_dir)
    return Table(times, values * p.scale)


_MAKERS = {"constant": lambda value, base_dir: Constant(value), "ramp": _ramp, "sine": _sine, "table": _table}


def table_path(file: str | Path, base_dir: str | Path | None = None) -> Path:
    """The path of a table's ``file``: relative to ``base_dir`` (default the working directory)."""
    path = Path(file).expanduser()
    return path if path.is_absolute() else Path(base_dir if base_dir is not None else Path.cwd()) / path


def read_table(file: str | Path, time_column: str = "time", value_column: str = "value",
               base_dir: str | Path | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(times, values) of the columns ``time_column`` and ``value_column`` of a CSV file
    (comma separated; the first non-empty row names the columns; empty rows are skipped),
    ``file`` relative to ``base_dir`` (default the working directory). The points are
    checked as a table's (at least 2, finite, times strictly increasing). A problem raises a
    ``TimeFunctionError`` keyed ``("table", <key>)`` naming the file (and its line)."""
    path = table_path(file, base_dir)
    name = str(file)
    where = ("table", "file")
    csv_file = "a CSV file with a header row naming its columns (relative to the scene file's folder)"
    if not path.is_file():
        what = "is a folder, not a file" if path.is_dir() else "not found"
        raise TimeFunctionError(f"table file {what} ({path.resolve()})", name, csv_file, where)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise TimeFunctionError(f"cannot read the table file: {exc}", name, csv_file, where) from None
    reader = csv.reader(text.splitlines())
    rows = [(reader.line_num, row) for row in reader if any(cell.strip() for cell in row)]
    if not rows:
        raise TimeFunctionError(f"the table file {name} is empty", name, csv_file, where)
    (header_line, header), data = rows[0], rows[1:]
    header = [cell.strip() for cell in header]
    columns = []
    for key, column in (("time_column", time_column), ("value_column", value_column)):
        if column not in header:
            raise TimeFunctionError(f"no column {column!r} in the header (line {header_line}) of {name}", column,
                                    "one of the columns " + ", ".join(map(repr, header)), ("table", key))
        columns.append(header.index(column))
    lines = np.array([line for line, _ in data], dtype=np.int64)
    out = []
    for column, index in zip((time_column, value_column), columns):
        cells = [row[index].strip() if index < len(row) else "" for _, row in data]
        try:
            out.append(np.array(cells, dtype=np.float64))
        except ValueError:
            k = next(k for k, cell in enumerate(cells) if not _is_number(cell))
            raise TimeFunctionError(f"not a number in column {column!r} on line {lines[k]} of {name}",
                                    cells[k], "a number in every row of the time and value columns",
                                    where) from None
    times, values = out
    wrong = _points_problem(times, values)
    if wrong is not None:
        problem, k = wrong
        at = f" (line {lines[k]}: time {times[k]:g})" if k is not None else ""
        raise TimeFunctionError(f"{problem} in columns {time_column!r}, {value_column!r} of {name}{at}", name,
                                "at least 2 rows of finite numbers, times strictly increasing", where)
    return times, values


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True
