"""The machine's own ceiling on a thread speed-up: a compute-bound compiled loop and a
memory-streaming one (a = b + 1.5 c over three arrays far larger than the caches, as the
step's passes over a large bed's contact arrays are), each on one thread and on N in
alternation, in this process (numba's pool must have N threads: NUMBA_NUM_THREADS >= N).
The streaming loop runs on arrays whose memory the main thread wrote first, as numpy's
arrays are (``stream``), and on arrays each thread first wrote its share of (``local``):
a machine places a page where it is first written, and on one whose cores sit on
different memory nodes (a virtual machine may not show them) the two differ.

    NUMBA_NUM_THREADS=2 python -m ddaframe_validation.bench.ceiling --threads 2

Prints one JSON line: the three speed-ups (the medians of ``repeats`` alternations) and the
streaming loops' bandwidth (bytes of their two reads and one write per second). They bound
what threads can give a step on this machine: near N, what keeps a step's speed-up lower
is the step's own serial part; a streaming speed-up near 1 would mean the memory
bandwidth does not grow with the threads.
"""
from __future__ import annotations

import argparse
import json
import statistics
import sys
from time import perf_counter

import numba
import numpy as np

#: entries per array of the streaming loop (three arrays of 64 MB)
STREAM_ENTRIES = 1 << 23
#: elements and dependent multiply-adds per element of the compute-bound loop (about 0.35 s
#: on one 3 GHz core: long enough to time, no memory traffic)
COMPUTE_ELEMENTS, COMPUTE_ITERATIONS = 1 << 16, 4000


@numba.njit(parallel=True, cache=True)
def _compute(n, iterations):
    out = np.empty(n)
    for i in numba.prange(n):
        x = 1.0 + i * 1e-9
        for _ in range(iterations):
            x = x * 1.0000001 + 1e-9
        out[i] = x
    return out


@numba.njit(parallel=True, cache=True)
def _touch(a, value):
    for i in numba.prange(a.shape[0]):
        a[i] = value


@numba.njit(parallel=True, cache=True)
def _stream(a, b, c, reps):
    for _ in range(reps):
        for i in numba.prange(a.shape[0]):
            a[i] = b[i] + 1.5 * c[i]


def measure(threads: int, repeats: int = 3, entries: int = STREAM_ENTRIES,
            elements: int = COMPUTE_ELEMENTS, iterations: int = COMPUTE_ITERATIONS, reps: int = 20) -> dict:
    """The compute-bound and the streaming loop's speed-ups on ``threads`` threads over one."""
    if threads > numba.config.NUMBA_NUM_THREADS:
        raise ValueError(f"threads: {threads} is more than numba's pool of "
                         f"{numba.config.NUMBA_NUM_THREADS} (set NUMBA_NUM_THREADS)")
    # the memory's pages are placed where they are first written: by the main thread, as
    # numpy's arrays are (``stream``), or by the pool's threads in the loop's split (``local``)
    arrays = {"stream": [np.full(entries, v) for v in (0.0, 1.0, 1.0)],
              "local": [np.empty(entries) for _ in range(3)]}
    numba.set_num_threads(threads)
    for x, v in zip(arrays["local"], (0.0, 1.0, 1.0)):
        _touch(x, v)
    kinds = ("compute", "stream", "local")
    times = {(kind, t): [] for kind in kinds for t in {1, threads}}
    for _ in range(repeats):
        for t in sorted({1, threads}):
            numba.set_num_threads(t)
            _compute(64, 10)                # compiled (or loaded) and the pool awake
            _stream(*(x[:64] for x in arrays["stream"]), 1)
            t0 = perf_counter()
            _compute(elements, iterations)
            times["compute", t].append(perf_counter() - t0)
            for kind in ("stream", "local"):
                t0 = perf_counter()
                _stream(*arrays[kind], reps)
                times[kind, t].append(perf_counter() - t0)
    med = {k: statistics.median(v) for k, v in times.items()}
    moved = 3 * 8 * entries * reps          # bytes: two reads and one write per entry
    out = {"threads": threads, "repeats": repeats,
           "seconds": {f"{k}_{t}": v for (k, t), v in times.items()}}
    for kind in kinds:
        out[f"{kind}_speedup"] = med[kind, 1] / med[kind, threads]
    for kind in ("stream", "local"):
        out[f"{kind}_gb_s_1"] = moved / med[kind, 1] / 1e9
        out[f"{kind}_gb_s_n"] = moved / med[kind, threads] / 1e9
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m ddaframe_validation.bench.ceiling",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeats", type=int, default=3)
    a = p.parse_args(argv)
    try:
        out = measure(a.threads, a.repeats)
    except ValueError as exc:
        print(f"ceiling: error: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
