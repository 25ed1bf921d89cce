"""A measured road profile: elevation z [m] over distance x [m] (a profilometer record).

Read from a CSV ``x [unit], z [unit]`` or given as arrays; driven at any speed by eq. (1) of
:mod:`shockheat.road.base`. A road input sampled in *time* is
:class:`~shockheat.road.excitation.MeasuredExcitation`.
"""

from __future__ import annotations

import math
import os

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

from ..errors import RoadProfileError
from ..io.table import format_number, read_numeric_table
from ..io.units import UNITS, parse_header_cell
from .base import FloatArray, Road

__all__ = ["MIN_POINTS", "MeasuredProfile"]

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
        return np.asarray(np.interp(n_arr, spec.f, spec.real_density, left=0.0, right=0.0), dtype=np.float64)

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
