"""Hot loops of the step, in two interchangeable implementations.

``numpy_kernels`` is the reference: plain array expressions, easy to read. ``numba_kernels``
compiles the same arithmetic (one fused pass over the contacts instead of several array
passes) when numba is installed (``pip install ddaframe[fast]``), and calls the numpy form
itself where numpy is as fast (short arrays of the element-wise kernels). Both give the
same numbers up to the order of floating-point summation (the element-wise kernels and the
searches: the same bits); tests/step/test_kernels.py and test_threads.py check it.

The backend is chosen once: the environment variable ``DDAFRAME_KERNELS`` (``numpy`` or
``numba``) if set, else numba when it imports, else numpy. ``use(name)`` switches it.

Threads: the compiled kernels run their large loops on numba's thread pool, with the same
numbers for every thread count (numba_kernels.py says how). The count is
``set_threads(n)`` (the CLI's ``--threads``), else the environment's: NUMBA_NUM_THREADS,
else OMP_NUM_THREADS, else numba's pool (by default every core); never more than the pool
numba started with. Numba's pool starts at the first loop that runs on it. The numpy
kernels run on one thread.
"""
from __future__ import annotations

import os

from ..errors import DdaError, one_line
from . import numpy_kernels


class ThreadsError(DdaError, ValueError):
    """A thread count that cannot be run."""


class BackendError(DdaError, ValueError):
    """A kernel backend (``DDAFRAME_KERNELS``, ``use``) that is unknown or not installed."""


BACKENDS = ("numpy", "numba")
_active = None


def _load(name: str):
    if name == "numpy":
        return numpy_kernels
    if name == "numba":
        from . import numba_kernels      # ImportError when numba is missing
        return numba_kernels
    raise BackendError(f"kernels: unknown kernel backend {name!r}; allowed: {', '.join(BACKENDS)}")


def _wanted() -> str:
    """The backend ``DDAFRAME_KERNELS`` names ('' when it is not set); a BackendError if it
    names none."""
    wanted = os.environ.get("DDAFRAME_KERNELS", "").strip().lower()
    if wanted and wanted not in BACKENDS:
        raise BackendError(f"DDAFRAME_KERNELS: unknown kernel backend {wanted!r}; allowed: "
                           f"{', '.join(BACKENDS)}")
    return wanted


def available() -> list[str]:
    out = ["numpy"]
    try:
        _load("numba")
        out.append("numba")
    except ImportError:
        pass
    return out


def check_choice() -> None:
    """A BackendError now if ``DDAFRAME_KERNELS`` names no backend (the CLI checks it before
    any work; importing the backend waits for the first kernel)."""
    _wanted()


def use(name: str) -> None:
    """Select the kernel backend ("numpy" or "numba")."""
    global _active
    _active = _load(name)
    _apply_threads()


def active():
    """The kernel module in use."""
    global _active
    if _active is None:
        wanted = _wanted()
        if wanted:
            try:
                _active = _load(wanted)
            except ImportError as exc:
                raise BackendError(f"DDAFRAME_KERNELS: {wanted!r} needs numba, which does not import "
                                   f"({one_line(exc)}); allowed: numpy, or install numba "
                                   f"(pip install 'ddaframe[fast]')") from None
        else:
            try:
                _active = _load("numba")
            except ImportError:
                _active = numpy_kernels
        _apply_threads()
    return _active


def name() -> str:
    return active().NAME


_threads_asked: int | None = None


def _default_threads(pool: int) -> int:
    """NUMBA_NUM_THREADS, else OMP_NUM_THREADS, as they are now (at most the pool numba
    started with), else the pool."""
    for var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS"):
        value = os.environ.get(var, "").strip()
        if value:
            try:
                return max(1, min(pool, int(value)))
            except ValueError:
                pass
    return pool


def set_threads(count: int | None) -> int:
    """Threads of the compiled kernels: ``count`` (1 up to numba's pool size), or None for
    the environment's (module docstring). Returns the count in use; ThreadsError (nothing
    changed) for a count the kernels in use cannot run."""
    global _threads_asked
    if count is not None and (isinstance(count, bool) or not isinstance(count, int) or count < 1):
        raise ThreadsError(f"threads: {count!r} is not allowed; allowed: a whole number >= 1")
    mod = active()
    pool = mod.pool_size()
    if count is not None and count > pool:
        if mod is numpy_kernels:
            raise ThreadsError(f"threads: {count} needs the compiled kernels (pip install "
                               f"'ddaframe[fast]'; the numpy kernels in use run on one thread); allowed: 1")
        raise ThreadsError(f"threads: {count} is more than this process can run; allowed: 1 to "
                           f"{pool} (numba's pool: NUMBA_NUM_THREADS, by default the core count)")
    _threads_asked = count
    _apply_threads()
    return threads()


def _apply_threads() -> None:
    """Give the backend in use the asked thread count (at most its pool), or the default."""
    mod = _active
    pool = mod.pool_size()
    mod.set_threads(_default_threads(pool) if _threads_asked is None else min(_threads_asked, pool))


def threads() -> int:
    """The thread count of the kernels in use."""
    return active().threads()


_compile_clock = None


def compile_seconds() -> float:
    """Seconds numba's compiler lock has been held (compiling kernels or loading them from
    numba's cache) since the first call of this function under the numba kernels; 0 under
    the numpy kernels. Cheap (a number read): ``timing.PhaseTimes`` takes it out of each
    phase."""
    global _compile_clock
    if _compile_clock is None:
        if active().NAME != "numba":
            return 0.0
        from numba.core import event

        class _Clock(event.Listener):           # a TimingListener that is read while installed
            total, depth, started = 0.0, 0, 0.0

            def on_start(self, ev):
                if self.depth == 0:
                    self.started = event.timer()
                self.depth += 1

            def on_end(self, ev):
                self.depth -= 1
                if self.depth == 0:
                    self.total += event.timer() - self.started

        _compile_clock = _Clock()
        event.register("numba:compiler_lock", _compile_clock)
    return _compile_clock.total


class CompileTime:
    """``with CompileTime() as c: ...`` then ``c.seconds``: the time the block spent in
    numba's compiler, compiling the kernels or loading them from numba's cache (the time
    numba's compiler lock was held; 0 under the numpy kernels). The first run after an
    install compiles (12 s of the bundled Case 2's run on the 2-core test machine, with
    more before the run starts), later processes load the cached code (about 0.05 s),
    later runs of the same process neither (0)."""

    def __init__(self):
        self.seconds = 0.0
        self._start = 0.0

    def __enter__(self) -> "CompileTime":
        self._start = compile_seconds()          # (the clock of the phase times)
        return self

    def __exit__(self, *exc) -> bool:
        self.seconds = compile_seconds() - self._start
        return False
