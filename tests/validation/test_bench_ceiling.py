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
