"""The machine-ceiling measurement of the benchmark (validation/bench/ceiling.py)."""
from __future__ import annotations

import numba
import pytest

from ddaframe_validation.bench import ceiling, report


def test_the_speed_ups_and_bandwidths_are_those_of_the_timings():
    """Small loops on the pool's threads (one on a one-core machine): each speed-up is the
    median one-thread time over the median N-thread time of its loop, the bandwidth the
    streaming loop's two reads and one write per entry and repeat over its median time."""
    import statistics
    n = numba.config.NUMBA_NUM_THREADS
    out = ceiling.measure(n, repeats=3, entries=1 << 16, elements=1 << 10, iterations=200, reps=2)
    sec = out["seconds"]
    assert all(len(sec[f"{k}_{t}"]) == 3 for k in ("compute", "stream", "local") for t in {1, n})
    for kind in ("compute", "stream", "local"):
        assert out[f"{kind}_speedup"] == pytest.approx(
            statistics.median(sec[f"{kind}_1"]) / statistics.median(sec[f"{kind}_{n}"]), rel=1e-12)
    assert out["stream_gb_s_n"] == pytest.approx(3 * 8 * (1 << 16) * 2 / statistics.median(sec[f"stream_{n}"]) / 1e9,
                                                 rel=1e-12)


def test_more_threads_than_the_pool_is_refused():
    with pytest.raises(ValueError, match="NUMBA_NUM_THREADS"):
        ceiling.measure(numba.config.NUMBA_NUM_THREADS + 1)


@pytest.mark.parametrize("stream, verdict", [(1.9, "serial part"), (1.15, "held parallel passes back")])
def test_the_page_says_what_the_ceiling_means(stream, verdict):
    data = {"ceiling": {"threads": 2, "compute_speedup": 1.99, "stream_speedup": stream,
                        "local_speedup": 1.9, "stream_gb_s_1": 45.0, "stream_gb_s_n": 45.0 * stream}}
    text = report._ceiling_text(data)
    assert verdict in text and f"{stream:.2f} times" in text
    assert report._ceiling_text({}) == ""


@pytest.mark.parametrize("speedup, fraction", [(1.6, "0.25"), (2.06, "< 0")])
def test_a_speed_up_above_the_thread_count_gives_no_serial_fraction(speedup, fraction):
    """Amdahl's f = (p / S - 1) / (p - 1) on p = 2 threads: 0.25 for S = 1.6; for S > p the
    page names the noise (the one-thread runs against the size table's) and predicts nothing."""
    row = {"discs": 159601, "threads": 2, "s_per_step_1": [0.0448] * 2, "s_per_step_n": [0.0448 / speedup] * 2,
           "speedup": speedup, "identical": True,
           "phases_1": dict.fromkeys(report.PHASES, 1.0), "phases_n": dict.fromkeys(report.PHASES, 0.5)}
    data = {"kernels": "numba", "repeats": 5, "thread_runs": [row],
            "runs": [{"kernels": "numba", "discs": 159601, "s_per_step": 0.0403}]}
    text = "\n".join(report._threads_section(data))
    line = next(x for x in text.splitlines() if x.startswith("| 159,601"))
    assert f"| {fraction} |" in line
    if speedup > 2:
        assert line.endswith("| - |") and "took 44.8 ms/step where the same size took 40.3" in text
    else:
        assert "which no serial fraction gives" not in text and f"| {report.amdahl(0.25, 8):.2f} /" in line
