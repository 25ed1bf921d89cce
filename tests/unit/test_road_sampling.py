"""Sampling a harmonic road on a grid: both evaluation strategies of HarmonicRoad.sample against
the direct sum of sines (elevation, slope), an independent path through numpy's sin and cos."""

import numpy as np
import pytest
from shockheat.road import polyharmonic_good_asphalt
from shockheat.road.harmonic import _DIRECT_ELEMENTS


@pytest.mark.parametrize("n_points", [10_241, _DIRECT_ELEMENTS // 400 + 5_000])  # rotation, then product
def test_sampled_table_equals_the_sum_of_sines(n_points):
    road = polyharmonic_good_asphalt(seed=2)  # 400 harmonics
    x0, dx = 123.4, 0.01  # m: a start off the origin, the 1 ms grid at 10 m/s
    z, slope = road.sample(x0, dx, n_points)
    every = np.unique(np.r_[0, 1, 63, 64, 65, 1023, 1024, np.arange(0, n_points, 211), n_points - 1])
    x = x0 + dx * every
    omega = 2 * np.pi * road.spatial_frequencies
    # Round-off only. Both paths evaluate sines of phases up to omega_max * x_max, known to
    # eps * omega_max * x_max each; summed over the terms, the error is bounded by
    # eps * (1 + omega_max * x_max) * sum |term| (a few units of it at most).
    phase_error = np.finfo(float).eps * (1.0 + omega.max() * x.max())
    assert np.max(np.abs(z[every] - road.elevation(x))) < 4 * phase_error * np.sum(road.amplitudes)
    assert np.max(np.abs(slope[every] - road.slope(x))) < 4 * phase_error * np.sum(omega * road.amplitudes)
    assert z.shape == slope.shape == (n_points,)
