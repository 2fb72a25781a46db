"""Hot loops of the step, in two interchangeable implementations.

``numpy_kernels`` is the reference: plain array expressions, easy to read. ``numba_kernels``
compiles the same arithmetic (one fused pass over the contacts instead of several array
passes) when numba is installed (``pip install ddaframe[fast]``). Both give the same
numbers up to the order of floating-point summation; tests/step/test_kernels.py checks it.

The backend is chosen once: the environment variable ``DDAFRAME_KERNELS`` (``numpy`` or
``numba``) if set, else numba when it imports, else numpy. ``use(name)`` switches it.
"""
from __future__ import annotations

import os

from . import numpy_kernels

BACKENDS = ("numpy", "numba")
_active = None


def _load(name: str):
    if name == "numpy":
        return numpy_kernels
    if name == "numba":
        from . import numba_kernels      # ImportError when numba is missing
        return numba_kernels
    raise ValueError(f"DDAFRAME_KERNELS: unknown kernel backend {name!r}; allowed: {', '.join(BACKENDS)}")


def available() -> list[str]:
    out = ["numpy"]
    try:
        _load("numba")
        out.append("numba")
    except ImportError:
        pass
    return out


def use(name: str) -> None:
    """Select the kernel backend ("numpy" or "numba")."""
    global _active
    _active = _load(name)


def active():
    """The kernel module in use."""
    global _active
    if _active is None:
        wanted = os.environ.get("DDAFRAME_KERNELS", "").strip().lower()
        if wanted:
            _active = _load(wanted)
        else:
            try:
                _active = _load("numba")
            except ImportError:
                _active = numpy_kernels
    return _active


def name() -> str:
    return active().NAME
