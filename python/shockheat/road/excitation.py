"""A measured road input: zr [m] sampled in time t [s] (e.g. a wheel-pad or hub record).

The same excitation at every vehicle speed; the derivative the core needs comes from a
Savitzky-Golay fit with a stated cut-off (see :class:`MeasuredExcitation`).
"""

from __future__ import annotations

import math
import os

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicHermiteSpline, CubicSpline
from scipy.signal import freqz, savgol_coeffs, savgol_filter

from ..errors import InputError, RoadProfileError
from ..io.table import format_number
from .base import FloatArray, Road, RoadTable, check_speed
from .measured import MIN_POINTS

__all__ = ["SAVGOL_ORDER", "MeasuredExcitation", "savgol_cutoff", "savgol_window"]


#: Polynomial order of the Savitzky-Golay fit of :class:`MeasuredExcitation` (order 4: a passband
#: flatter than order 2 or 3 below the cut-off, so the wheel-hop band keeps its amplitude).
SAVGOL_ORDER = 4
#: Relative deviation of a sampling step from the median step tolerated as "uniform".
UNIFORM_TOLERANCE = 1e-6


def savgol_cutoff(window: int, sample_rate: float, polyorder: int = SAVGOL_ORDER) -> float:
    """-3 dB frequency [Hz] of a Savitzky-Golay smoother (``window`` samples, order ``polyorder``)
    at ``sample_rate`` [Hz], from the magnitude of its frequency response on 4096 points."""
    coefficients = savgol_coeffs(window, polyorder)
    frequency, response = freqz(coefficients, worN=4096, fs=sample_rate)
    below = np.flatnonzero(np.abs(response) < 2.0**-0.5)
    return float(frequency[below[0]]) if below.size else 0.5 * sample_rate


def savgol_window(cutoff_frequency: float, sample_rate: float, polyorder: int = SAVGOL_ORDER) -> int:
    """Window length [samples, odd] of a Savitzky-Golay smoother of order ``polyorder`` whose
    -3 dB frequency is the nearest at or above ``cutoff_frequency`` [Hz] at ``sample_rate`` [Hz].

    The -3 dB frequency falls as the window grows; it is computed from the filter's coefficients
    (:func:`savgol_cutoff`), not from an approximate formula (R. W. Schafer's fit
    f_c = (N + 1) / (3.2 M - 4.6) fs / 2, IEEE Signal Processing Magazine 28(4), 2011, overstates
    it by a third for the short windows used here). The shortest window is ``polyorder`` + 1
    (odd): a cut-off above its -3 dB frequency gets that window.
    """
    if not (math.isfinite(sample_rate) and sample_rate > 0.0):
        raise InputError(f"sample rate must be finite and > 0 Hz, got {sample_rate!r}")
    nyquist = 0.5 * sample_rate
    if not (math.isfinite(cutoff_frequency) and 0.0 < cutoff_frequency < nyquist):
        raise InputError(
            f"cut-off frequency must be > 0 Hz and below the Nyquist frequency {nyquist:g} Hz of the "
            f"{sample_rate:g} Hz record, got {cutoff_frequency!r}"
        )
    window = polyorder + 1 + polyorder % 2
    while savgol_cutoff(window + 2, sample_rate, polyorder) >= cutoff_frequency:
        window += 2
    return window


class MeasuredExcitation(Road):
    """A road given by its input zr [m] sampled at times t [s]: the same excitation at every speed.

    The core needs zr and zr_dot on its own table step. This road

    1. checks the sampling is uniform (every step within 1e-6 of the median step). Otherwise it
       raises :class:`~shockheat.errors.RoadProfileError` naming the first offending sample, or,
       with ``nonuniform="resample"``, puts the record on the uniform grid of the median step by
       a not-a-knot cubic spline through the raw samples;
    2. keeps zr as sampled and takes zr_dot from a smoothing derivative: a Savitzky-Golay fit of
       order 4 (``scipy.signal.savgol_filter(..., deriv=1, mode="interp")``) whose window
       (:func:`savgol_window`) puts the smoother's -3 dB frequency at the stated
       ``cutoff_frequency`` f_c [Hz] for the record's sampling rate. A difference quotient would
       multiply white sensor noise of deviation σ by about sqrt(2) fs in zr_dot (2e-5 m at
       200 Hz: 6 mm/s); the fit passes the slope of what lies below f_c and attenuates the noise
       above it (at 200 Hz and f_c = 30 Hz: 11 samples, zr_dot noise about 1 mm/s for
       σ = 2e-5 m). zr itself is not smoothed: the tyre force follows zr directly, and
       smoothing it would remove real road content above f_c. Choose f_c above what the
       quarter car responds to (its wheel hop lies near 10-15 Hz) and below where the sensor
       noise dominates the record's slope;
    3. resamples to the core's table step by the cubic Hermite interpolant through the samples
       with their Savitzky-Golay slopes (C1, exact at the samples); the table's zr_dot is the
       derivative of that interpolant.

    ``time_table`` ignores the speed (checked, then unused). Times outside the record are an
    error: the record is not periodic.

    Parameters
    ----------
    t : sample times [s], strictly increasing.
    zr : road input under the tyre [m], one per time.
    cutoff_frequency : f_c [Hz] of the Savitzky-Golay slope, 0 < f_c < half the sampling rate.
    nonuniform : ``"error"`` (default) or ``"resample"`` for a record whose steps differ.
    rezero : shift times so the record starts at t = 0 s, where a simulation starts (default).
    source : where the record came from (a file name), for messages.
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
        self.t: FloatArray = t_raw[0] + step * np.arange(n_steps + 1) if off.size else t_raw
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
        self.zr: FloatArray = samples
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
        """One line: source, samples, rate [Hz], derivative's cut-off [Hz]; the record does not repeat."""
        return (
            f"sampled excitation {self.source or '(arrays)'}: {self.t.size} samples at {1.0 / self.sample_step:g} Hz "
            f"over {self.duration:.6g} s{' (resampled to uniform steps)' if self.resampled else ''}; zr_dot by Savitzky-Golay "
            f"order {SAVGOL_ORDER}, {self.window} samples (cut-off about {self.cutoff_frequency:g} Hz); the same at "
            "every speed, not periodic"
        )

    def __repr__(self) -> str:
        return f"MeasuredExcitation({self.source or 'arrays'}, {self.t.size} samples, dt = {self.sample_step:.4g} s)"
