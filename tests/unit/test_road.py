"""Road excitation: ISO 8608 PSDs, harmonic synthesis, time tables,
measured profiles, tyre enveloping, and clear errors."""

import math

import numpy as np
import pytest
from shockheat import analysis, road
from shockheat.errors import RoadProfileError
from shockheat.road import (
    EnvelopedRoad,
    FlatRoad,
    HarmonicRoad,
    MeasuredProfile,
    RoadTable,
    enveloped,
    iso8608_gd0,
    iso8608_psd,
    polyharmonic_good_asphalt,
)


# ---------------------------------------------------------------------------------------------
# ISO 8608
# ---------------------------------------------------------------------------------------------
def test_iso8608_class_geometric_means():
    # ISO 8608:2016 class geometric means Gd(n0) = 16 * 4^k * 1e-6 m^3: A 16, C 256, H 262144.
    assert iso8608_gd0("A") == pytest.approx(16e-6, rel=1e-15)
    assert iso8608_gd0("C") == pytest.approx(256e-6, rel=1e-15)
    assert iso8608_gd0("h") == pytest.approx(262144e-6, rel=1e-15)  # case-insensitive
    # Each class is 4x (6 dB... i.e. a factor 4 in PSD) above the previous (ISO 8608 class step).
    gd = [iso8608_gd0(c) for c in road.ISO8608_CLASSES]
    np.testing.assert_allclose(np.diff(np.log(gd)) / np.log(4.0), 1.0, rtol=1e-12)


def test_iso8608_psd_power_law():
    # Gd(n) = Gd(n0)(n/n0)^-w, n0 = 0.1 cycles/m (ISO 8608:2016): Gd(n0) = class mean,
    # Gd(2 n0) = Gd(n0)/4 for w = 2, Gd(2 n0) = Gd(n0)/8 for w = 3.
    assert iso8608_psd(0.1, "B") == pytest.approx(64e-6, rel=1e-14)
    assert iso8608_psd(0.2, "B") == pytest.approx(16e-6, rel=1e-14)
    assert iso8608_psd(0.2, "B", waviness=3.0) == pytest.approx(8e-6, rel=1e-14)


@pytest.mark.parametrize("bad", ["I", "", "AB", "class A", 3])
def test_unknown_road_class_lists_classes(bad):
    # The brief: unknown class -> ValueError listing A..H.
    with pytest.raises(ValueError, match="A, B, C, D, E, F, G, H"):
        iso8608_psd(0.1, bad)
    with pytest.raises(ValueError, match="A, B, C, D, E, F, G, H"):
        HarmonicRoad.iso8608(bad)


def test_synthesised_iso_profile_welch_psd_matches_class():
    # A long class-C profile (400 harmonics, 0.011..2.83 cycles/m) sampled at dx = 0.1 m,
    # Welch PSD with nperseg = 512 (B_e = 0.0195 cycles/m, ~2.8 harmonics per bin), 200
    # segments at 50 % overlap. Expected value: Gd(n) of the class (ISO 8608). Bound: the
    # normalised random error of an auto-spectrum 1/sqrt(n_eff) (B&P 2010 §8.5; n_eff the Welch
    # 1967 overlap-corrected number of averages), at 3 sigma (99.7 % two-sided, normal
    # approximation) for every bin in 0.1..2.5 cycles/m, and at 3/sqrt(n_eff * m) for the
    # log-average over each third-octave band of m bins. Below 0.1 cycles/m the resolution bias
    # (B_e^2/24) G''/G = B_e^2/(4 n^2) (B&P 2010 §8.5) exceeds 1 %, above 2.5 the band edge 2.83
    # is within the window's reach; those bins are left out.
    r = HarmonicRoad.iso8608("C", seed=3)
    dx, nperseg, n_seg = 0.1, 512, 200
    z, _ = r.sample(0.0, dx, nperseg // 2 * (n_seg + 1))
    spec = analysis.auto_spectrum(z, 1.0 / dx, nperseg=nperseg)
    assert spec.n_d == n_seg
    eps = 1.0 / math.sqrt(spec.n_eff)
    band = (spec.f >= 0.1) & (spec.f <= 2.5)
    ratio = spec.density[band] / iso8608_psd(spec.f[band], "C")
    assert np.all(np.abs(ratio - 1.0) <= 3.0 * eps)
    edges = 0.1 * 2.0 ** (np.arange(15) / 3.0)
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (spec.f >= lo) & (spec.f < hi)
        if m.sum() == 0:
            continue
        log_mean = np.mean(np.log(spec.density[m] / iso8608_psd(spec.f[m], "C")))
        assert abs(log_mean) <= 3.0 * eps / math.sqrt(m.sum())


def test_realised_psd_of_harmonic_road_equals_target_band_average():
    # realised_psd = sum a_k^2/2 / band width; with a_k = sqrt(2 Gd(n_k) Δn) and bands made of
    # whole synthesis cells this is the midpoint rule of ∫Gd dn / width (error ~ Δn^2 G''/24).
    r = HarmonicRoad.iso8608("D", n_min=0.1, n_max=2.1, n_harmonics=200, seed=1)
    edges = np.linspace(0.1, 2.1, 11)  # 20 cells per band
    realised = r.realised_psd(edges)
    exact = np.array(
        [
            iso8608_gd0("D") * 0.01 * (1.0 / lo - 1.0 / hi) / (hi - lo)  # ∫ Gd0 n0^2 n^-2 dn
            for lo, hi in zip(edges[:-1], edges[1:])
        ]
    )
    # Midpoint rule on a convex n^-2: relative deficit ≈ Δn^2 G''/(24 G) = Δn^2/(4 n^2),
    # at most 0.01^2/(4 * 0.1^2) = 2.5e-3 in the lowest band.
    np.testing.assert_allclose(realised, exact, rtol=2.5e-3)


def test_polyharmonic_good_asphalt_is_documented_class_a():
    # Our model choice (docstring): ISO class A over 0.011..2.83 cycles/m, 400 harmonics, each
    # inside its own cell of equal frequency ratio and carrying Gd integrated over that cell.
    r = polyharmonic_good_asphalt(seed=0)
    n = np.array([0.05, 0.1, 1.0])
    np.testing.assert_allclose(r.psd(n), iso8608_psd(n, "A"), rtol=1e-14)
    assert r.spatial_frequencies.size == 400
    # Variance sum a^2/2 = the cells' integrals = ∫ Gd dn = Gd0 n0^2 (1/n_min - 1/n_max), exact
    # up to the quadrature's round-off.
    expected = 16e-6 * 0.01 * (1 / 0.011 - 1 / 2.83)
    assert r.variance() == pytest.approx(expected, rel=1e-12)
    assert r.psd(np.array([5.0]))[0] == 0.0  # outside the synthesis band


# ---------------------------------------------------------------------------------------------
# Harmonic road and time tables
# ---------------------------------------------------------------------------------------------
def test_time_table_slope_is_derivative_of_elevation():
    # Central difference (zr[i+1]-zr[i-1])/(2 dt) differs from zr_dot by (dt^2/6) zr''' (Taylor);
    # for class A at 10 m/s the highest line is 28.3 Hz: (2 pi 28.3 * 1e-4)^2/6 = 5e-5 relative.
    r = HarmonicRoad.iso8608("A", seed=5)
    tab = r.time_table(10.0, 2.0, dt=1e-4)
    fd = (tab.zr[2:] - tab.zr[:-2]) / (2.0 * tab.dt)
    scale = np.max(np.abs(tab.zr_dot))
    assert np.max(np.abs(fd - tab.zr_dot[1:-1])) <= 2e-4 * scale


def test_time_table_matches_elevation_and_slope():
    # zr(t) = z(V t), zr_dot = V z'(V t) (eq. (1) of road.py); the fast uniform-grid path must
    # equal the direct sum to round-off (both evaluate every factor directly).
    r = HarmonicRoad.iso8608("B", seed=2, n_harmonics=50)
    v = 35.0
    tab = r.time_table(v, 1.0, dt=1e-3, t0=0.5)
    x = v * tab.t
    np.testing.assert_allclose(tab.zr, r.elevation(x), rtol=0, atol=1e-12 * np.abs(tab.zr).max())
    np.testing.assert_allclose(tab.zr_dot, v * r.slope(x), rtol=0, atol=1e-11 * np.abs(tab.zr_dot).max())


def test_time_table_covers_interval_inclusive():
    # Samples at t0 + i dt covering [t0, t_end]: 1.0 s at 1 ms -> 1001 samples, last at 1.0 s;
    # t_end = 1.0005 s needs one more sample (last at 1.001 s >= t_end).
    tab = FlatRoad().time_table(10.0, 1.0, dt=1e-3)
    assert isinstance(tab, RoadTable)
    assert tab.zr.size == 1001 and tab.t_end == pytest.approx(1.0, abs=1e-12)
    assert not np.any(tab.zr) and not np.any(tab.zr_dot)
    tab = FlatRoad().time_table(10.0, 1.0005, dt=1e-3)
    assert tab.zr.size == 1002 and tab.t_end >= 1.0005


def test_seed_reproducibility_same_bits():
    # Reproducibility: same inputs, same bits; a different seed gives different phases.
    a = HarmonicRoad.iso8608("C", seed=42).time_table(20.0, 1.0)
    b = HarmonicRoad.iso8608("C", seed=42).time_table(20.0, 1.0)
    c = HarmonicRoad.iso8608("C", seed=43).time_table(20.0, 1.0)
    assert a.zr.tobytes() == b.zr.tobytes() and a.zr_dot.tobytes() == b.zr_dot.tobytes()
    assert not np.array_equal(a.zr, c.zr)


def test_speed_maps_spatial_to_temporal_frequency():
    # f = V n (ISO 8608 / eq. (1)): n = 0.5 cycles/m at V = 10 m/s is a 5 Hz line.
    r = HarmonicRoad([0.5], [1e-3], [0.0])
    tab = r.time_table(10.0, 20.0, dt=1e-3)
    np.testing.assert_allclose(tab.zr, 1e-3 * np.sin(2 * np.pi * 5.0 * tab.t), atol=1e-15)
    spec = analysis.auto_spectrum(tab.zr, 1.0 / tab.dt, nperseg=1000)  # 1 Hz bins
    assert spec.f[np.argmax(spec.density)] == pytest.approx(5.0, abs=1e-12)


def test_chunked_direct_evaluation_matches_uniform_path():
    # The chunked direct sum (any x) and the phase-rotation path (uniform x) are the same sum.
    r = HarmonicRoad.iso8608("E", seed=9)
    z_fast, s_fast = r.sample(3.0, 0.05, 3000)
    x = 3.0 + 0.05 * np.arange(3000)
    np.testing.assert_allclose(r.elevation(x), z_fast, atol=1e-12 * np.abs(z_fast).max())
    np.testing.assert_allclose(r.slope(x), s_fast, atol=1e-11 * np.abs(s_fast).max())
    assert r.elevation(x.reshape(30, 100)).shape == (30, 100)


def test_log_spacing_and_explicit_harmonics():
    r = HarmonicRoad.from_psd(lambda n: iso8608_psd(n, "A"), 0.01, 10.0, 60, seed=0, spacing="log")
    ratios = r.spatial_frequencies[1:] / r.spatial_frequencies[:-1]
    np.testing.assert_allclose(ratios, (10.0 / 0.01) ** (1 / 60), rtol=1e-12)  # geometric cells
    with pytest.raises(NotImplementedError):
        HarmonicRoad([1.0], [1e-3], [0.0]).psd(np.array([1.0]))
    with pytest.raises(ValueError, match="spacing"):
        HarmonicRoad.from_psd(lambda n: n, 0.1, 1.0, 10, seed=0, spacing="cubic")


@pytest.mark.parametrize("speed", [-10.0, 0.0, float("nan"), float("inf"), "fast"])
def test_bad_speed_is_a_clear_error(speed):
    # The brief: V must be finite and > 0.
    with pytest.raises(ValueError, match="speed"):
        polyharmonic_good_asphalt().time_table(speed, 1.0)


# ---------------------------------------------------------------------------------------------
# Measured profiles
# ---------------------------------------------------------------------------------------------
def _write(tmp_path, text, name="profile.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_measured_profile_from_file_with_mm_units(tmp_path):
    x = np.arange(0.0, 20.0, 0.05)
    z_mm = 3.0 * np.sin(2 * np.pi * 0.25 * x)
    lines = ["x [m], z [mm]"] + [f"{float(a)!r}, {float(b)!r}" for a, b in zip(x, z_mm)]
    prof = MeasuredProfile.from_file(_write(tmp_path, "\n".join(lines) + "\n"))
    # Uniform raw data at the default step: the spline interpolates the samples exactly.
    np.testing.assert_allclose(prof.elevation(x), z_mm * 1e-3, atol=1e-15)
    # Slope of a cubic spline of a sine sampled at 80 points a wavelength: error ~ (k dx)^3/24
    # relative to the peak slope k a (k = 2 pi 0.25 /m) -> well below 1e-4.
    k = 2 * np.pi * 0.25
    xi = np.linspace(1.0, 19.0, 777)
    np.testing.assert_allclose(prof.slope(xi), 3e-3 * k * np.cos(k * xi), atol=1e-4 * 3e-3 * k)
    assert prof.length == pytest.approx(x[-1])
    tab = prof.time_table(10.0, 1.9)
    assert tab.zr.size == 1901
    with pytest.raises(ValueError, match="profile covers"):
        prof.time_table(10.0, 5.0)  # 50 m requested of a 19.95 m profile


def test_measured_profile_resampling_and_arrays():
    # Non-uniform raw points of a cubic: both splines reproduce a cubic exactly (not-a-knot).
    rng = np.random.default_rng(0)
    x = np.sort(rng.uniform(0, 10, 60))
    x[0], x[-1] = 0.0, 10.0
    z = 1e-3 * (x**3 - 5 * x**2 + x)
    prof = MeasuredProfile.from_arrays(x, z, dx=0.1)
    xi = np.linspace(0.0, 10.0, 101)
    np.testing.assert_allclose(prof.elevation(xi), 1e-3 * (xi**3 - 5 * xi**2 + xi), atol=1e-12)
    np.testing.assert_allclose(prof.slope(xi), 1e-3 * (3 * xi**2 - 10 * xi + 1), atol=1e-11)
    assert prof.dx == 0.1 and prof.x.size == 101


@pytest.mark.parametrize(
    ("body", "line", "column", "message"),
    [
        ("x [m], z [m]\n0, 0\n1, 1e-3\n0.5, 0\n2, 0\n3, 0\n", 4, None, "distance decreases"),
        ("x [m], z [m]\n0, 0\n1, 1e-3\n1, 0\n2, 0\n3, 0\n", 4, None, "duplicate distance"),
        ("x [m], z [m]\n0, 0\n1, nan\n2, 0\n3, 0\n", 3, 2, r"'nan' is not finite .*column 'z \[m\]'"),
        ("x [m], z [m]\n0, 0\n1, abc\n2, 0\n3, 0\n", 3, 2, r"'abc' is not a number .*column 'z \[m\]'"),
        ("x [m], z [m]\n0, 0\n1, 0\n2, 0\n", None, None, r"3 points; a profile needs at least 4"),
        ("x [m], z [inch]\n0, 0\n1, 0\n2, 0\n3, 0\n", 1, 2, r"unknown unit \[inch\]"),
        ("dist [m], z [m]\n0, 0\n", 1, 1, r"header column 'dist \[m\]'"),
        ("x [m], z [m]\n0, 0, 1\n", 2, None, r"3 cells, the header has 2"),
        ("", None, None, r"the file is empty"),
        ("# a comment\n\nx [m], z [m]\n0, 0\n# gap\n\n1, 1\n1, 2\n2, 0\n3, 0\n\n", 8, None, "duplicate distance"),
    ],
)
def test_bad_profile_files_name_file_and_line(tmp_path, body, line, column, message):
    # One clear error naming the file and line; line numbers count comment and blank lines too.
    with pytest.raises(RoadProfileError, match=message) as err:
        MeasuredProfile.from_file(_write(tmp_path, body))
    assert err.value.source.endswith("profile.csv")
    assert (err.value.line, err.value.column) == (line, column)
    if line is not None:
        assert f"profile.csv, line {line}" in str(err.value)


def test_profile_array_errors():
    with pytest.raises(ValueError, match="point 2: distance decreases"):
        MeasuredProfile.from_arrays([0, 2, 1, 3], [0, 0, 0, 0])
    with pytest.raises(ValueError, match="point 1: z is not finite"):
        MeasuredProfile.from_arrays([0, 1, 2, 3], [0, np.nan, 0, 0])


# ---------------------------------------------------------------------------------------------
# Enveloping
# ---------------------------------------------------------------------------------------------
def test_moving_average_envelope_of_a_sine():
    # (1/L)∫_{x-L/2}^{x+L/2} a sin(2 pi n s) ds = a sinc(n L) sin(2 pi n x) (sinc = sin(pi u)/(pi u));
    # zero at n L = 1.
    n, a, length = 2.0, 1e-3, 0.15
    base = HarmonicRoad([n], [a], [0.0])
    env = enveloped(base, length)
    assert isinstance(env, HarmonicRoad)
    x = np.linspace(0.0, 3.0, 301)
    expected = a * np.sinc(n * length) * np.sin(2 * np.pi * n * x)
    np.testing.assert_allclose(env.elevation(x), expected, atol=1e-15)
    # The generic wrapper (exact antiderivative of the harmonic sum) gives the same.
    np.testing.assert_allclose(EnvelopedRoad(base, length).elevation(x), expected, atol=1e-15)
    zero = enveloped(HarmonicRoad([1 / length], [a], [0.3]), length)
    assert np.max(np.abs(zero.elevation(x))) < 1e-15
    # Negative sinc lobe (n L = 1.5): amplitude stays >= 0, sign carried by the phase.
    neg = enveloped(HarmonicRoad([1.5 / length], [a], [0.0]), length)
    assert neg.amplitudes[0] >= 0
    np.testing.assert_allclose(neg.elevation(x), a * np.sinc(1.5) * np.sin(2 * np.pi * 1.5 / length * x), atol=1e-15)


def test_envelope_of_measured_profile_and_psd():
    # Spline antiderivative makes the average exact for the spline; for a finely sampled sine it
    # matches the analytic a sinc(nL) sin(2 pi n x) to the spline's interpolation error.
    n, a, length = 1.0, 2e-3, 0.2
    x = np.arange(0.0, 10.0001, 0.01)
    prof = MeasuredProfile.from_arrays(x, a * np.sin(2 * np.pi * n * x))
    env = enveloped(prof, length)
    xi = np.linspace(1.0, 9.0, 200)
    np.testing.assert_allclose(env.elevation(xi), a * np.sinc(n * length) * np.sin(2 * np.pi * n * xi), atol=1e-9)
    # Slope is (z(x+L/2) - z(x-L/2))/L, exactly d/dx of the average.
    np.testing.assert_allclose(
        env.slope(xi),
        a * np.sinc(n * length) * 2 * np.pi * n * np.cos(2 * np.pi * n * xi),
        atol=1e-8,
    )
    # PSD of the enveloped ISO road: Gd sinc^2(nL).
    iso = enveloped(HarmonicRoad.iso8608("B"), length)
    nn = np.array([0.1, 1.0, 2.5])
    np.testing.assert_allclose(iso.psd(nn), iso8608_psd(nn, "B") * np.sinc(nn * length) ** 2)
    with pytest.raises(ValueError, match="contact_length"):
        enveloped(FlatRoad(), 0.0)


def test_envelope_quadrature_fallback_for_roads_without_antiderivative():
    # A Road subclass with no antiderivative uses 16-point Gauss-Legendre over the window; for a
    # sine of n L = 0.3 the rule is exact to ~1e-15 (polynomial degree 31).
    class Sine(road.Road):
        def elevation(self, x):
            return np.sin(2 * np.pi * np.asarray(x))

        def slope(self, x):
            return 2 * np.pi * np.cos(2 * np.pi * np.asarray(x))

    x = np.linspace(0, 2, 50)
    env = EnvelopedRoad(Sine(), 0.3)
    np.testing.assert_allclose(env.elevation(x), np.sinc(0.3) * np.sin(2 * np.pi * x), atol=1e-13)
    with pytest.raises(NotImplementedError):
        env.psd(np.array([1.0]))


def test_flat_road():
    r = FlatRoad()
    assert not np.any(r.elevation(np.linspace(0, 1, 5)))
    assert not np.any(r.psd(np.array([0.1, 1.0])))
    tab = r.time_table(1.0, 0.0)  # t_end == t0: a single sample
    assert tab.zr.size == 1


def test_measured_profile_psd_estimate():
    # A profile sampled from an ISO class-B realisation: its Welch estimate (MeasuredProfile.psd,
    # default nperseg = largest power of 2 <= N/8) follows Gd(n) of class B within
    # 3/sqrt(n_eff) (B&P 2010 §8.5) over 0.2..2.5 cycles/m (resolution bias B_e^2/(4 n^2) < 3 %).
    r = HarmonicRoad.iso8608("B", seed=11)
    z, _ = r.sample(0.0, 0.1, 40000)
    prof = MeasuredProfile.from_arrays(0.1 * np.arange(40000), z)
    n = np.linspace(0.2, 2.5, 40)
    # nperseg = 4096: B_e = 0.0024 cycles/m < harmonic spacing 0.007, so single bins see lines;
    # compare the band average instead: 18 averages at 50 % overlap -> eps ≈ 0.24 per bin.
    spec = analysis.auto_spectrum(prof.z, 10.0, nperseg=4096)
    band = (spec.f >= 0.2) & (spec.f <= 2.5)
    ratio = np.mean(spec.density[band]) / np.mean(iso8608_psd(spec.f[band], "B"))
    assert abs(ratio - 1) <= 3 / math.sqrt(spec.n_eff * band.sum() / 2)
    np.testing.assert_allclose(
        prof.psd(n),
        np.interp(n, spec.f, spec.density),
        rtol=1e-8,  # dx = median spacing ± ulp
    )


# ---------------------------------------------------------------------------------------------
# Periodic harmonic road (FFT sampling) and the time-defined road
# ---------------------------------------------------------------------------------------------
def test_periodic_harmonic_road_fft_sampling_equals_the_direct_sum():
    # The FFT path must give the harmonic sum z = sum a sin(2 pi n x + phi) itself (the direct
    # evaluation of HarmonicRoad.elevation/slope is the reference), including past one period.
    r = road.PeriodicHarmonicRoad.iso8608("C", length=400 * 0.05, seed=3)
    z, dz = r.sample(10 * 0.05, 0.05, 1000)  # aligned grid, wraps around the 400-point period
    x = 10 * 0.05 + 0.05 * np.arange(1000)
    np.testing.assert_allclose(z, r.elevation(x), atol=1e-13 * np.max(np.abs(z)))
    np.testing.assert_allclose(dz, r.slope(x), atol=1e-12 * np.max(np.abs(dz)))
    # A grid that does not divide L falls back to the direct sum.
    z2, _ = r.sample(0.013, 0.031, 50)
    np.testing.assert_allclose(z2, r.elevation(0.013 + 0.031 * np.arange(50)), atol=1e-15)


def test_periodic_harmonic_road_variance_is_the_class_integral():
    # Harmonics 1/L apart with a_k^2/2 = Gd(n_k)/L: the variance is the Riemann sum of
    # ∫Gd dn = Gd(n0) n0^2 (1/n_min - 1/n_max) for w = 2 (ISO 8608), to the sum's O(1/L) error.
    r = road.PeriodicHarmonicRoad.iso8608("A", length=20000.0, seed=0)
    expected = 16e-6 * 0.1**2 * (1 / road.ISO8608_N_MIN - 1 / road.ISO8608_N_MAX)
    assert r.variance() == pytest.approx(expected, rel=5e-3)


def test_time_defined_road_ignores_speed_but_checks_it():
    base = HarmonicRoad([0.2], [0.01], [0.0])
    timed = road.TimeDefinedRoad(base, reference_speed=10.0)
    np.testing.assert_array_equal(timed.time_table(35.0, 1.0).zr, base.time_table(10.0, 1.0).zr)
    with pytest.raises(ValueError, match="speed must be finite and > 0"):
        timed.time_table(-1.0, 1.0)
