"""The kernels that replace per-step array passes of small scenes (scatter of local blocks,
the Verlet list's two scans, the fixed springs' blocks): the numba versions give exactly
the numbers of the numpy reference (the step's results must not change with them)."""
from __future__ import annotations

import numpy as np
import pytest

from ddaframe.kernels import numpy_kernels as ref

from ddaframe.kernels import numba_kernels as nb  # (numba is in the test extra: fails, not skips)


@pytest.mark.parametrize("seed", range(5))
def test_scatter_local_is_np_add_at(seed):
    rng = np.random.default_rng(seed)
    n, ne, p = 30, 70, 4 * int(rng.integers(1, 3))
    dofs = rng.integers(0, 4 * n, size=(ne, p))          # repeated unknowns on purpose
    local = rng.standard_normal((ne, p)) * 10.0 ** rng.uniform(-8, 8, size=(ne, p))
    y0 = rng.standard_normal(4 * n)
    a, b = y0.copy(), y0.copy()
    ref.scatter_local(dofs, local, a)
    nb.scatter_local(dofs, local, b)
    assert np.array_equal(a, b)


@pytest.mark.parametrize("seed", range(5))
def test_verlet_scans_are_the_numpy_ones(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 500))
    rate = rng.standard_normal((n, 4)) * 10.0 ** rng.uniform(-6, 2, size=(n, 4))
    radius = 10.0 ** rng.uniform(-3, 0, size=n)
    assert nb.max_speed(rate, radius, 0.7) == ref.max_speed(rate, radius, 0.7)
    position = rng.standard_normal((n, 2))
    position0 = position + 1e-3 * rng.standard_normal((n, 2))
    radius1 = radius * (1.0 + 1e-4 * rng.standard_normal(n))
    assert (nb.largest_two_moves(position, position0, radius1, radius)
            == ref.largest_two_moves(position, position0, radius1, radius))


def test_verlet_scans_propagate_nan():
    rate = np.zeros((5, 4))
    rate[2, 0] = np.nan
    radius = np.ones(5)
    assert np.isnan(nb.max_speed(rate, radius, 1.0)) and np.isnan(ref.max_speed(rate, radius, 1.0))
    position = np.zeros((5, 2))
    position[3, 1] = np.nan
    assert np.isnan(nb.largest_two_moves(position, np.zeros((5, 2)), radius, radius))
    assert np.isnan(ref.largest_two_moves(position, np.zeros((5, 2)), radius, radius))


@pytest.mark.parametrize("seed", range(5))
def test_spring_blocks_are_the_einsum_ones(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(0, 80))
    offset = rng.standard_normal((k, 2)) * 10.0 ** rng.uniform(-6, 1, size=(k, 2))
    kf = 10.0 ** rng.uniform(0, 7, size=k)
    w0 = rng.standard_normal((k, 2)) * 10.0 ** rng.uniform(-9, 0, size=(k, 2))
    w0[rng.random((k, 2)) < 0.2] = 0.0
    stretch = 1.0 + rng.uniform(-0.05, 0.05, k)
    ka, fa = ref.spring_blocks(offset, 0.3, kf, w0, stretch)
    kb, fb = nb.spring_blocks(offset, 0.3, kf, w0, stretch)
    assert np.array_equal(ka, kb) and np.array_equal(fa, fb)


@pytest.mark.parametrize("scale", [1.0, 1e-160, 1e160])
def test_the_largest_speed_is_numpys_near_ties_and_at_extreme_scales(scale):
    """The compiled scan decides among the discs near the largest speed with hypot, as
    numpy does: discs an ulp apart, and speeds whose squares underflow or overflow."""
    rng = np.random.default_rng(11)
    rate = rng.standard_normal((300, 4))
    rate[[10, 200], :2] = 40.0
    rate[200, 0] = np.nextafter(40.0, 50.0)
    rate[:, 3] = 0.0
    rate *= scale
    radius = np.full(300, 0.05)
    assert nb.max_speed(rate, radius, 0.7) == ref.max_speed(rate, radius, 0.7)
