"""The probes' sample reductions (ddaframe/probes.py)."""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe.probes import peak_time


@pytest.mark.parametrize("times", [[0.0, 1.0, 3.0], [0.0, 0.2, 0.25], [1.0, 1.5, 2.0], [0.0, 0.9, 1.0]])
def test_the_peak_time_is_the_vertex_of_a_parabola_sampled_unevenly(times):
    """Three samples of a parabola give its vertex, also at uneven steps (error-controlled
    runs): the even-step formula put the peak of -(t - 1.2)^2 sampled at 0, 1, 3 at 0.7065.
    Bound: round-off of a few operations on numbers of order 1, 1e-12."""
    t = np.array(times)
    vertex = t[1] + 0.3 * (t[2] - t[1]) - 0.1 * (t[1] - t[0])   # inside, not at the middle sample
    y = 4.0 - 7.0 * (t - vertex) ** 2
    assert np.argmax(y) == 1
    assert peak_time(t, y) == pytest.approx(vertex, abs=1e-12)


def test_the_peak_time_of_even_samples_and_at_the_ends():
    """Even samples: the classic three-point formula t_k + h (a - c) / (2 (a - 2b + c));
    a peak at the first or last sample is that sample's time."""
    t = np.linspace(0.0, 1.0, 11)
    y = np.sin(3.0 * t)
    k = int(np.argmax(y))
    a, b, c = y[k - 1], y[k], y[k + 1]
    classic = t[k] + 0.1 * 0.5 * (a - c) / (a - 2 * b + c)
    assert peak_time(t, y) == pytest.approx(classic, abs=1e-15)
    assert peak_time(t, t) == 1.0 and peak_time(t, -t) == 0.0
    assert peak_time(np.array([0.0, 1.0, 2.0]), np.array([0.0, 1.0, 1.0])) == 1.5   # a flat top


def test_a_mean_from_a_time_between_two_samples_starts_at_that_time():
    """mean_from averaged from the first sample at or after its time, up to a step late under
    error-controlled steps (+1.6e-3 against the exact start's 4.7e-6 in an audit). Of
    y = t sampled unevenly, the mean from 0.35 is exactly (0.35 + 1) / 2 (the trapezoidal
    rule is exact on a line); from a sample's time, or before the first, it starts there."""
    from ddaframe.probes import _reduce
    t = np.array([0.0, 0.1, 0.4, 0.45, 0.7, 1.0])
    assert _reduce(t, t, "mean_from", 0.35) == pytest.approx(0.675, abs=1e-15)
    assert _reduce(t, t, "mean_from", 0.4) == pytest.approx(0.7, abs=1e-15)
    assert _reduce(t + 0.2, t + 0.2, "mean_from", 0.1) == pytest.approx(0.7, abs=1e-15)
