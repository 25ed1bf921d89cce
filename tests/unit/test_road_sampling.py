"""Sampling a harmonic road on a grid (the core's phase rotation behind HarmonicRoad.sample)
against two independent NumPy paths: the direct sum of sines (elevation, slope), and the block
product of the NumPy synthesis of earlier versions with the same anchors, which must agree to
1e-12 of sum_k |a_k| even an hour's drive down the road."""

import math

import numpy as np
import pytest
from shockheat import _core
from shockheat.road import HarmonicRoad, polyharmonic_good_asphalt


def numpy_block_product(road: HarmonicRoad, x0: float, dx: float, n_points: int) -> tuple[np.ndarray, np.ndarray]:
    """The NumPy synthesis of earlier versions (its large-table path): blocks of
    B = min(n, 1024, max(64, isqrt(n))) points from the anchors x0 + (dx B) a, each block one
    product z = [a sin(theta), a cos(theta)] @ [cos(beta); sin(beta)] with beta = (dx b) omega."""
    omega = 2.0 * np.pi * road.spatial_frequencies
    block = min(n_points, 1024, max(64, math.isqrt(n_points)))
    beta = np.multiply.outer(dx * np.arange(block), omega).T
    basis = np.concatenate([np.cos(beta), np.sin(beta)])
    starts = x0 + dx * block * np.arange(-(-n_points // block))
    theta = np.multiply.outer(starts, omega) + road.phases
    a_sin, a_cos = road.amplitudes * np.sin(theta), road.amplitudes * np.cos(theta)
    z = (np.concatenate([a_sin, a_cos], axis=1) @ basis).ravel()[:n_points]
    dz = (np.concatenate([omega * a_cos, -omega * a_sin], axis=1) @ basis).ravel()[:n_points]
    return z, dz


@pytest.mark.parametrize("n_points", [1, 33, 10_241, 46_943])  # below one tile, a paper table, a tail
def test_sampled_table_equals_the_sum_of_sines(n_points):
    road = polyharmonic_good_asphalt(seed=2)  # 400 harmonics
    x0, dx = 123.4, 0.01  # m: a start off the origin, the 1 ms grid at 10 m/s
    z, slope = road.sample(x0, dx, n_points)
    every = np.unique(np.r_[0, 1, 31, 32, 63, 64, 65, 1023, 1024, np.arange(0, n_points, 211), n_points - 1])
    every = every[every < n_points]
    x = x0 + dx * every
    omega = 2 * np.pi * road.spatial_frequencies
    # Round-off only. Both paths evaluate sines of phases up to omega_max * x_max, known to
    # eps * omega_max * x_max each; summed over the terms, the error is bounded by
    # eps * (1 + omega_max * x_max) * sum |term| (a few units of it at most).
    phase_error = np.finfo(float).eps * (1.0 + omega.max() * x.max())
    assert np.max(np.abs(z[every] - road.elevation(x))) < 4 * phase_error * np.sum(road.amplitudes)
    assert np.max(np.abs(slope[every] - road.slope(x))) < 4 * phase_error * np.sum(omega * road.amplitudes)
    assert z.shape == slope.shape == (n_points,)


@pytest.mark.parametrize(("x0", "n_points"), [(0.0, 100_001), (35_000.0, 100_001), (0.0, 1_100_001)])
def test_sampled_table_is_the_numpy_synthesis_to_1e12(x0, n_points):
    """A 100 s segment at the start and at the end of an hour at 10 m/s, and 1.1e6 points (blocks
    of 1024): within 1e-12 of sum |a_k| (and of sum |omega_k a_k| for the slope) of the NumPy
    block product with the same anchors. The phases there are ~6e5 rad, known to ~1e-10 rad in
    either path, so only the same anchors make the two comparable this closely."""
    road = polyharmonic_good_asphalt(seed=11)
    omega = 2 * np.pi * road.spatial_frequencies
    z, slope = road.sample(x0, 0.01, n_points)
    z_ref, slope_ref = numpy_block_product(road, x0, 0.01, n_points)
    assert np.max(np.abs(z - z_ref)) < 1e-12 * np.sum(road.amplitudes)
    assert np.max(np.abs(slope - slope_ref)) < 1e-12 * np.sum(omega * road.amplitudes)


@pytest.mark.parametrize("x0", [-123.4, 2.0e7])  # negative phases; beyond the vector sine's exact reduction
def test_sampled_table_equals_the_sum_of_sines_anywhere(x0):
    """The anchors' sines and cosines, by the core's own eight-lane kernel where its reduction by
    pi/2 is exact and by the C library's beyond, within the round-off bound of the direct sum."""
    road = HarmonicRoad([0.011, 0.4, 2.83, 7.5, 0.05, 1.3, 0.9, 2.2, 0.3], np.full(9, 1e-3), -np.arange(9.0))
    z, slope = road.sample(x0, 0.01, 3000)
    x = x0 + 0.01 * np.arange(3000)
    omega = 2 * np.pi * road.spatial_frequencies
    phase_error = np.finfo(float).eps * (1.0 + omega.max() * np.abs(x).max())  # as in the test above
    assert np.max(np.abs(z - road.elevation(x))) < 4 * phase_error * np.sum(road.amplitudes)
    assert np.max(np.abs(slope - road.slope(x))) < 4 * phase_error * np.sum(omega * road.amplitudes)


@pytest.mark.parametrize("scale", [1.0, 1e6, 2e8, 1e9])  # the last beyond the eight-lane reduction's bound
def test_anchor_sines_are_numpys_to_an_ulp(scale):
    """With one point a block every point is an anchor: z = a sin(theta) and dz/dx = a omega
    cos(theta) from the core's own sine and cosine, against NumPy's of the same phases."""
    anchors = np.random.default_rng(0).uniform(-scale, scale, 4096)
    for omega, phase in ((1.0, 0.0), (0.0731, 2.5), (17.8, -1.0)):
        z, dz = _core.sample_harmonics([omega], [1.0], [phase], anchors, 1, 0.01, anchors.size, threads=1)
        theta = anchors * omega + phase
        assert np.max(np.abs(z - np.sin(theta))) <= 2 * np.finfo(float).eps
        assert np.max(np.abs(dz / omega - np.cos(theta))) <= 2 * np.finfo(float).eps


def test_threads_give_the_same_bits():
    """Each block starts from its own anchor, so splitting the blocks between threads cannot
    change a bit."""
    road = polyharmonic_good_asphalt(seed=3, n_harmonics=37)  # odd: not a multiple of the 2 harmonics done together
    omega = 2 * np.pi * road.spatial_frequencies
    anchors = 5.0 + 0.01 * 300 * np.arange(34)
    args = (omega, road.amplitudes, road.phases, anchors, 300, 0.01, 10_000)
    one, two, three = (_core.sample_harmonics(*args, threads=t) for t in (1, 2, 3))
    for a, b in ((one, two), (one, three)):
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_sample_harmonics_refuses_inconsistent_requests():
    omega, a, phi = np.array([1.0, 2.0]), np.array([1e-3, 1e-3]), np.zeros(2)
    with pytest.raises(ValueError, match="anchors has 2 values; 100 points in blocks of 10 need 10"):
        _core.sample_harmonics(omega, a, phi, np.zeros(2), 10, 0.01, 100)
    with pytest.raises(ValueError, match="one value per harmonic"):
        _core.sample_harmonics(omega, a[:1], phi, np.zeros(10), 10, 0.01, 100)
    with pytest.raises(ValueError, match=r"phase\[1\] is not finite"):
        _core.sample_harmonics(omega, a, np.array([0.0, np.nan]), np.zeros(10), 10, 0.01, 100)
