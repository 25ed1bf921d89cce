"""Measured roads: a longitudinal profile z(x) in space, and a sampled excitation zr(t) in time.

- :class:`MeasuredProfile`: elevation z [m] over distance x [m] (a profilometer record), read
  from a CSV ``x [unit], z [unit]`` or given as arrays; driven at any speed by eq. (1) of
  :mod:`shockheat.road.base`.
- :class:`MeasuredExcitation`: the road input zr [m] sampled in time t [s] (e.g. a wheel-pad or
  hub record); the same at every vehicle speed.
"""

from __future__ import annotations

import math
import os

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicHermiteSpline, CubicSpline
from scipy.signal import savgol_filter

from ..errors import InputError, RoadProfileError
from ..io.table import format_number, read_numeric_table
from ..io.units import UNITS, parse_header_cell
from .base import FloatArray, Road, RoadTable, check_speed

__all__ = ["MeasuredExcitation", "MeasuredProfile", "savgol_window"]

#: Fewest points of a profile or sampled excitation.
MIN_POINTS = 4


class MeasuredProfile(Road):
    """A measured longitudinal profile, resampled on a uniform grid and splined.

    The raw points (x_i, z_i) are interpolated by a cubic spline (not-a-knot), sampled on the
    uniform grid x_0 + j*dx, and a second cubic spline through the uniform samples gives the
    elevation; the slope is that spline's derivative (exact for the spline). With uniformly
    spaced raw data and the default dx the two splines coincide.

    Distances outside [x_start, x_end] raise RoadProfileError (no extrapolation).

    Attributes
    ----------
    x : uniform grid [m]; z : elevation on it [m]; dx : grid step [m]; source : file name or None.
    """

    def __init__(
        self,
        x: ArrayLike,
        z: ArrayLike,
        dx: float | None = None,
        *,
        rezero: bool = True,
        source: str | None = None,
    ) -> None:
        x_raw = np.asarray(x, dtype=float)
        z_raw = np.asarray(z, dtype=float)
        where = source or "profile"
        _validate_profile(x_raw, z_raw, where, lines=None)
        if rezero:
            x_raw = x_raw - x_raw[0]
        spacing = np.diff(x_raw)
        if dx is None:
            dx = float(np.median(spacing))
        if not (math.isfinite(dx) and dx > 0.0):
            raise RoadProfileError(f"resampling step dx must be finite and > 0 m, got {dx!r}", source=where)
        length = x_raw[-1] - x_raw[0]
        n_cells = max(1, int(math.floor(length / dx + 1e-9)))
        grid = x_raw[0] + dx * np.arange(n_cells + 1)
        raw_spline = CubicSpline(x_raw, z_raw)
        z_grid = raw_spline(grid)
        if grid.size < MIN_POINTS:
            raise RoadProfileError(
                f"resampling with dx = {dx} m leaves {grid.size} points; need at least {MIN_POINTS}", source=where
            )
        self.x: FloatArray = grid
        self.z: FloatArray = np.asarray(z_grid, dtype=float)
        self.dx: float = float(dx)
        self.source = source
        self._spline = CubicSpline(grid, self.z)
        self._dspline = self._spline.derivative()
        self._ispline = self._spline.antiderivative()

    # -- constructors ------------------------------------------------------------------------
    @classmethod
    def from_arrays(
        cls, x: ArrayLike, z: ArrayLike, dx: float | None = None, *, rezero: bool = True
    ) -> MeasuredProfile:
        """Profile from distances x [m] (strictly increasing) and elevations z [m]."""
        return cls(x, z, dx, rezero=rezero)

    @classmethod
    def from_file(
        cls, path: str | os.PathLike[str], dx: float | None = None, *, rezero: bool = True
    ) -> MeasuredProfile:
        """Read a CSV profile: a header row ``x [unit], z [unit]`` then one point a line.

        Distance units: m, cm, mm, km; elevation units: m, cm, mm, um (µm). The file follows
        the table rules of :mod:`shockheat.io.table` (UTF-8 with or without BOM; blank and
        ``#`` lines skipped). Errors are :class:`~shockheat.errors.RoadProfileError` naming the
        file and line: wrong header, unknown unit, text or NaN/inf in a number, duplicate or
        decreasing distance, fewer than 4 points; a missing file raises
        :class:`~shockheat.errors.RoadProfileNotFoundError`. ``rezero`` (default True) shifts
        distances so the first point is x = 0 m; the resampling step dx [m] defaults to the
        median raw spacing.
        """
        table = read_numeric_table(path, RoadProfileError)
        scales = _profile_header(table.header, table.source, table.header_line)
        x_arr = table.data[:, 0] * scales[0] if table.data.size else np.empty(0)
        z_arr = table.data[:, 1] * scales[1] if table.data.size else np.empty(0)
        _validate_profile(x_arr, z_arr, table.source, lines=table.lines)
        return cls(x_arr, z_arr, dx, rezero=rezero, source=table.source)

    # -- evaluation --------------------------------------------------------------------------
    def _check_range(self, x: FloatArray) -> None:
        lo, hi = self.x[0], self.x[-1]
        tol = 1e-9 * max(1.0, abs(hi))
        if x.size and (np.nanmin(x) < lo - tol or np.nanmax(x) > hi + tol):
            raise RoadProfileError(
                f"distance {np.nanmin(x):.6g}..{np.nanmax(x):.6g} m requested, the profile covers {lo:.6g}..{hi:.6g} m",
                source=self.source or "measured profile",
            )

    def elevation(self, x: ArrayLike) -> FloatArray:
        """Cubic-spline elevation [m]."""
        x_arr = np.asarray(x, dtype=float)
        self._check_range(x_arr)
        return np.asarray(self._spline(x_arr), dtype=float)

    def slope(self, x: ArrayLike) -> FloatArray:
        """Derivative of the cubic spline [-] (exact for the spline)."""
        x_arr = np.asarray(x, dtype=float)
        self._check_range(x_arr)
        return np.asarray(self._dspline(x_arr), dtype=float)

    def antiderivative(self, x: ArrayLike) -> FloatArray:
        """Integral of the spline from x_start [m^2]."""
        x_arr = np.asarray(x, dtype=float)
        self._check_range(x_arr)
        return np.asarray(self._ispline(x_arr), dtype=float)

    @property
    def length(self) -> float:
        """Profile length [m]."""
        return float(self.x[-1] - self.x[0])

    def psd(self, n: ArrayLike, nperseg: int | None = None) -> FloatArray:
        """Welch *estimate* of Gd(n) [m^3] from the resampled profile (not a model).

        One-sided, Hann window, 50 % overlap, mean removed; ``nperseg`` defaults to the largest
        power of two <= N/8 (at least 8 averages, B&P 2010 §11.5). Values are linearly
        interpolated to n [cycles/m]; outside (0, 1/(2 dx)] they are zero.
        """
        from ..analysis import auto_spectrum

        if nperseg is None:
            nperseg = max(MIN_POINTS, 1 << int(math.floor(math.log2(max(1, self.z.size // 8)))))
        spec = auto_spectrum(self.z, 1.0 / self.dx, nperseg=nperseg)
        n_arr = np.asarray(n, dtype=float)
        return np.interp(n_arr, spec.f, spec.density, left=0.0, right=0.0)

    def describe(self) -> str:
        """One line: source, length [m] and step [m]; a measured profile does not repeat."""
        return (
            f"measured profile {self.source or '(arrays)'}: {self.length:.6g} m at dx = {self.dx:.4g} m "
            "(not periodic; driving past its end is an error)"
        )

    def __repr__(self) -> str:
        return (
            f"MeasuredProfile({self.source or 'arrays'}, {self.x.size} points, "
            f"dx = {self.dx:.4g} m, length = {self.length:.4g} m)"
        )


# --------------------------------------------------------------------------------------------
# Sampled excitation zr(t)
# --------------------------------------------------------------------------------------------
#: Polynomial order of the Savitzky-Golay fit of :class:`MeasuredExcitation`.
SAVGOL_ORDER = 3
#: Relative deviation of a sampling step from the median step tolerated as "uniform".
UNIFORM_TOLERANCE = 1e-6


def savgol_window(cutoff_frequency: float, sample_rate: float, polyorder: int = SAVGOL_ORDER) -> int:
    """Window length [samples, odd] of a Savitzky-Golay smoother of order ``polyorder`` whose
    -3 dB frequency is about ``cutoff_frequency`` [Hz] at ``sample_rate`` [Hz].

    R. W. Schafer, "What is a Savitzky-Golay filter?", IEEE Signal Processing Magazine 28(4)
    (2011) 111-117, fits the 3 dB cut-off of an order-N smoother of half-width M as
    f_c = (N + 1) / (3.2 M - 4.6) * fs / 2; solved for M and rounded up (a cut-off at or
    below the one asked for). The window is at least N + 2 samples.
    """
    if not (math.isfinite(sample_rate) and sample_rate > 0.0):
        raise InputError(f"sample rate must be finite and > 0 Hz, got {sample_rate!r}")
    nyquist = 0.5 * sample_rate
    if not (math.isfinite(cutoff_frequency) and 0.0 < cutoff_frequency < nyquist):
        raise InputError(
            f"cut-off frequency must be > 0 Hz and below the Nyquist frequency {nyquist:g} Hz of the "
            f"{sample_rate:g} Hz record, got {cutoff_frequency!r}"
        )
    half = math.ceil(((polyorder + 1) * nyquist / cutoff_frequency + 4.6) / 3.2)
    return max(2 * half + 1, polyorder + 2 + (polyorder + 1) % 2)


class MeasuredExcitation(Road):
    """A road given by its input zr [m] sampled at times t [s]: the same excitation at every speed.

    The core needs zr and zr_dot on its own table step. This road

    1. checks the sampling is uniform (every step within 1e-6 of the median step). Otherwise it
       raises :class:`~shockheat.errors.RoadProfileError` naming the first offending sample, or,
       with ``nonuniform="resample"``, puts the record on the uniform grid of the median step by
       a not-a-knot cubic spline through the raw samples;
    2. smooths zr and takes zr_dot from the same local fit: a Savitzky-Golay filter of order 3
       (``scipy.signal.savgol_filter``, ``deriv=0`` and ``deriv=1``, ``mode="interp"``) with the
       window of :func:`savgol_window` for ``cutoff_frequency`` f_c [Hz] and the sampling rate.
       A difference quotient would multiply white sensor noise of deviation σ by about
       sqrt(2) fs in zr_dot (2e-5 m at 200 Hz: 6 mm/s); the fit passes what lies below f_c and
       attenuates the noise above it. Choose f_c above what the quarter car responds to (its
       wheel hop lies near 10-15 Hz) and below where the sensor noise dominates the record;
    3. resamples to the core's table step by the cubic Hermite interpolant through the smoothed
       samples with their Savitzky-Golay slopes (C1, exact at the samples); the table's zr_dot
       is the derivative of that interpolant.

    ``time_table`` ignores the speed (checked, then unused). Times outside the record are an
    error: the record is not periodic. ``rezero`` (default True) shifts times so the record
    starts at t = 0 s, where the simulation starts.
    """

    def __init__(
        self,
        t: ArrayLike,
        zr: ArrayLike,
        *,
        cutoff_frequency: float,
        nonuniform: str = "error",
        rezero: bool = True,
        source: str | None = None,
    ) -> None:
        where = source or "sampled excitation"
        t_raw = np.asarray(t, dtype=float)
        z_raw = np.asarray(zr, dtype=float)
        if t_raw.ndim != 1 or t_raw.shape != z_raw.shape:
            raise RoadProfileError(
                f"t and zr must be 1-D of equal length, got {t_raw.shape}, {z_raw.shape}", source=where
            )
        if t_raw.size < MIN_POINTS:
            raise RoadProfileError(
                f"{t_raw.size} samples; a sampled excitation needs at least {MIN_POINTS}", source=where
            )
        for arr, name in ((t_raw, "t"), (z_raw, "zr")):
            bad = np.flatnonzero(~np.isfinite(arr))
            if bad.size:
                raise RoadProfileError(f"sample {int(bad[0])}: {name} is not finite (NaN or inf)", source=where)
        if nonuniform not in ("error", "resample"):
            raise InputError(f"nonuniform must be 'error' or 'resample', got {nonuniform!r}", key="nonuniform")
        steps = np.diff(t_raw)
        if np.any(steps <= 0.0):
            i = int(np.flatnonzero(steps <= 0.0)[0]) + 1
            raise RoadProfileError(
                f"sample {i}: time {format_number(t_raw[i])} s after {format_number(t_raw[i - 1])} s; times must increase",
                source=where,
            )
        step = float(np.median(steps))
        off = np.flatnonzero(np.abs(steps - step) > UNIFORM_TOLERANCE * step)
        if off.size and nonuniform == "error":
            i = int(off[0]) + 1
            raise RoadProfileError(
                f"sample {i} (t = {format_number(t_raw[i])} s) is {format_number(steps[i - 1])} s after the one "
                f"before, the median step is {format_number(step)} s: the sampling is not uniform; pass "
                "nonuniform='resample' to interpolate it onto the median step (cubic spline)",
                source=where,
            )
        if rezero:
            t_raw = t_raw - t_raw[0]
        n_steps = int(math.floor((t_raw[-1] - t_raw[0]) / step + 1e-9))
        self.t: FloatArray = t_raw[0] + step * np.arange(n_steps + 1)
        samples = np.asarray(CubicSpline(t_raw, z_raw)(self.t), dtype=float) if off.size else z_raw.copy()
        self.sample_step = step
        self.cutoff_frequency = float(cutoff_frequency)
        self.window = savgol_window(self.cutoff_frequency, 1.0 / step)
        if self.window > self.t.size:
            raise RoadProfileError(
                f"{self.t.size} samples are fewer than the Savitzky-Golay window of {self.window} samples for a "
                f"cut-off of {self.cutoff_frequency:g} Hz at {1.0 / step:g} Hz; raise the cut-off or give a longer record",
                source=where,
            )
        self.source = source
        self.resampled = bool(off.size)
        self.zr: FloatArray = savgol_filter(samples, self.window, SAVGOL_ORDER, deriv=0, mode="interp")
        self.zr_dot: FloatArray = savgol_filter(samples, self.window, SAVGOL_ORDER, deriv=1, delta=step, mode="interp")
        self._hermite = CubicHermiteSpline(self.t, self.zr, self.zr_dot)
        self._hermite_dot = self._hermite.derivative()

    @classmethod
    def from_file(
        cls, path: str | os.PathLike[str], *, cutoff_frequency: float, channel: str = "zr", nonuniform: str = "error"
    ) -> MeasuredExcitation:
        """The ``channel`` [m] (default ``zr``) of a measurement CSV (:mod:`shockheat.io.measurement`)."""
        from ..io.measurement import read_measurement

        measurement = read_measurement(path)
        values = measurement[channel]
        if measurement.units[channel] != "m":
            raise RoadProfileError(
                f"channel {channel} is in {measurement.units[channel]}, an excitation is a displacement in m",
                source=os.fspath(path),
                key=channel,
            )
        return cls(
            measurement.t, values, cutoff_frequency=cutoff_frequency, nonuniform=nonuniform, source=os.fspath(path)
        )

    @property
    def duration(self) -> float:
        """Length of the record [s]."""
        return float(self.t[-1] - self.t[0])

    def elevation(self, x: ArrayLike) -> FloatArray:
        """Not defined: a sampled excitation has no profile in space (use :meth:`time_table`)."""
        raise InputError(f"{self.describe()} is defined in time, not over distance; it has no elevation z(x)")

    def slope(self, x: ArrayLike) -> FloatArray:
        """Not defined: a sampled excitation has no profile in space (use :meth:`time_table`)."""
        raise InputError(f"{self.describe()} is defined in time, not over distance; it has no slope dz/dx")

    def time_table(self, speed: float, t_end: float, dt: float = 1e-3, t0: float = 0.0) -> RoadTable:
        """zr [m] and zr_dot [m/s] at t0 + i*dt [s] covering [t0, t_end]; ``speed`` [m/s] is ignored."""
        check_speed(speed)
        if not (math.isfinite(dt) and dt > 0.0):
            raise InputError(f"time_table: dt must be finite and > 0 s, got {dt!r}")
        n_steps = math.ceil((t_end - t0) / dt - 1e-9)
        times = t0 + dt * np.arange(n_steps + 1)
        tol = 1e-9 * max(1.0, abs(self.t[-1]))
        if times[0] < self.t[0] - tol or times[-1] > self.t[-1] + tol:
            raise RoadProfileError(
                f"the simulation needs {times[0]:g}..{times[-1]:g} s, the record covers {self.t[0]:g}..{self.t[-1]:g} s",
                source=self.source or "sampled excitation",
            )
        inside = np.clip(times, self.t[0], self.t[-1])
        zr = np.ascontiguousarray(self._hermite(inside), dtype=float)
        zr_dot = np.ascontiguousarray(self._hermite_dot(inside), dtype=float)
        return RoadTable(t0=float(t0), dt=float(dt), zr=zr, zr_dot=zr_dot)

    def describe(self) -> str:
        """One line: source, samples, rate [Hz], cut-off [Hz]; the record does not repeat."""
        return (
            f"sampled excitation {self.source or '(arrays)'}: {self.t.size} samples at {1.0 / self.sample_step:g} Hz "
            f"over {self.duration:.6g} s{' (resampled to uniform steps)' if self.resampled else ''}, Savitzky-Golay "
            f"order {SAVGOL_ORDER}, {self.window} samples (cut-off about {self.cutoff_frequency:g} Hz); the same at "
            "every speed, not periodic"
        )

    def __repr__(self) -> str:
        return f"MeasuredExcitation({self.source or 'arrays'}, {self.t.size} samples, dt = {self.sample_step:.4g} s)"


_LENGTH_UNITS = tuple(u for u, unit in UNITS.items() if unit.si == "m")


def _profile_header(header: tuple[str, ...], source: str, line: int) -> tuple[float, float]:
    """Scale factors to metres of the two columns of a profile header ``x [unit], z [unit]``."""
    if len(header) != 2:
        raise RoadProfileError(
            f"header must have 2 columns 'x [m], z [m]', found {len(header)}: {', '.join(header)}",
            source=source,
            line=line,
        )
    scales = []
    for column, (cell, want) in enumerate(zip(header, ("x", "z")), start=1):
        parsed = parse_header_cell(cell)
        if parsed is None or parsed[0].lower() != want:
            raise RoadProfileError(
                f"header column {cell!r} is not '{want} [unit]' (expected header 'x [m], z [m]')",
                source=source,
                line=line,
                column=column,
            )
        unit = parsed[1]
        if unit not in _LENGTH_UNITS or (want == "x" and unit in ("um", "µm", "μm")):
            raise RoadProfileError(
                f"unknown unit [{unit}] for column '{want}'; known: {', '.join(_LENGTH_UNITS)}",
                source=source,
                line=line,
                column=column,
            )
        scales.append(UNITS[unit].factor)
    return scales[0], scales[1]


def _validate_profile(x: FloatArray, z: FloatArray, where: str, lines: ArrayLike | None) -> None:
    """RoadProfileError at the first point that makes (x, z) no profile (by line when read)."""
    line_numbers = None if lines is None else np.asarray(lines)

    def fail(message: str, point: int | None = None) -> RoadProfileError:
        if point is None:
            return RoadProfileError(message, source=where)
        if line_numbers is None:
            return RoadProfileError(f"point {point}: {message}", source=where)
        return RoadProfileError(message, source=where, line=int(line_numbers[point]))

    if x.ndim != 1 or z.ndim != 1 or x.size != z.size:
        raise fail(f"x and z must be 1-D of equal length, got {x.shape}, {z.shape}")
    if x.size < MIN_POINTS:
        raise fail(f"{x.size} points; a profile needs at least {MIN_POINTS}")
    for arr, name in ((x, "x"), (z, "z")):
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            raise fail(f"{name} is not finite (NaN or inf)", int(bad[0]))
    step = np.diff(x)
    bad = np.flatnonzero(step <= 0.0)
    if bad.size:
        i = int(bad[0]) + 1
        what = "duplicate distance" if step[i - 1] == 0.0 else "distance decreases"
        raise fail(
            f"{what} (x = {format_number(x[i])} m after {format_number(x[i - 1])} m); distances must increase", i
        )
