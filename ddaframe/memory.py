"""The C allocator's settings for long runs of large scenes.

A step allocates and frees many arrays of a few MB (the contacts' local values, the
solver's vectors). glibc's malloc serves blocks above its mmap threshold (128 kB at
first, raised on the fly up to 32 MB) with fresh pages and returns the top of its heap to
the system after each free above its trim threshold, so the next step touches those pages
anew: 200 to 600 page faults per step at 40,000 discs, about 3,000 at 160,000 (numpy asks
for huge pages from 4 MB on, so most faults are of the smaller arrays).
``keep_freed_memory()`` raises both thresholds, so that freed blocks stay in the process
and are reused: about 40 and 130 faults per step, and steps about 3 % faster at 40,000
discs and 10 to 15 % at 160,000 (alternating runs with and without). The resident memory
then stays near its peak until the process ends; the peak of one run does not grow (3,437
against 3,478 B/disc at 160,000), that of five fresh models one after the other in one
process by 4 % (3,574 against 3,710).

The ``ddaframe`` command calls it; a Python program may call it itself. It does nothing
where the C library is not glibc.
"""
from __future__ import annotations

import ctypes
import ctypes.util

#: mallopt parameters of glibc's malloc.h
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3
#: blocks up to 32 MB (glibc's largest mmap threshold) from the heap; keep up to 1 GB free
MMAP_THRESHOLD = 32 * 2**20
TRIM_THRESHOLD = 2**30

_applied = False


def keep_freed_memory() -> bool:
    """Keep freed memory in the process for reuse (glibc only). Returns whether the
    allocator took the settings."""
    global _applied
    if _applied:
        return True
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _applied = bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))
    return _applied
