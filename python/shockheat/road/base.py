"""The road interface: a profile z(x) in space, and the time table the core interpolates.

A road is a longitudinal profile in *space*: elevation z [m] as a function of distance x [m] along
the wheel path. A vehicle driving at constant speed V [m/s] sees the road input

    zr(t) = z(V t),        zr_dot(t) = V dz/dx(V t),                                      (1)

so a spatial frequency n [cycles/m] appears at the temporal frequency f = V n [Hz], and a one-sided
displacement PSD maps as G_t(f) = Gd(n) / V with n = f / V  (ISO 8608:2016, temporal vs spatial frequency).

The simulation core does not evaluate road models: it interpolates a :class:`RoadTable`
(cubic Hermite with the tabulated slopes), built once by :meth:`Road.time_table`.
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InputError

__all__ = ["FlatRoad", "FloatArray", "Road", "RoadTable", "check_speed"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RoadTable:
    """Road input sampled in time, interpolated by the C++ core (cubic Hermite).

    Attributes
    ----------
    t0 : time of the first sample [s].
    dt : sample interval [s]; sample i is at t0 + i*dt.
    zr : road elevation under the tyre [m], zr(t) = z(V t) (eq. (1) of the module docstring).
    zr_dot : its exact time derivative [m/s], zr_dot(t) = V dz/dx(V t).
    """

    t0: float
    dt: float
    zr: FloatArray = field(repr=False)
    zr_dot: FloatArray = field(repr=False)

    def __post_init__(self) -> None:
        if self.zr.shape != self.zr_dot.shape or self.zr.ndim != 1:
            raise InputError("RoadTable: zr and zr_dot must be 1-D arrays of the same length")

    @property
    def t(self) -> FloatArray:
        """Sample times [s]."""
        return np.asarray(self.t0 + self.dt * np.arange(self.zr.size), dtype=np.float64)

    @property
    def t_end(self) -> float:
        """Time of the last sample [s]."""
        return self.t0 + self.dt * (self.zr.size - 1)


def check_speed(speed: float) -> float:
    try:
        v = float(speed)
    except (TypeError, ValueError):
        raise InputError(f"speed must be a number in m/s, got {speed!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise InputError(f"speed must be finite and > 0 m/s, got {speed!r}")
    return v


class Road(abc.ABC):
    """A longitudinal road profile z(x): elevation [m] over distance x [m]."""

    @abc.abstractmethod
    def elevation(self, x: ArrayLike) -> FloatArray:
        """Elevation z(x) [m] at distances x [m]."""

    @abc.abstractmethod
    def slope(self, x: ArrayLike) -> FloatArray:
        """Slope dz/dx [-] at distances x [m] (analytic where the model allows)."""

    def psd(self, n: ArrayLike) -> FloatArray:
        """One-sided displacement PSD Gd(n) [m^3] that this road model stands for.

        n : spatial frequency [cycles/m]. Raises NotImplementedError where no PSD is defined.
        """
        raise NotImplementedError(f"{type(self).__name__} does not define a PSD")

    def describe(self) -> str:
        """One line saying what the road is and, for a periodic road, its repeat length [m]."""
        return repr(self)

    def antiderivative(self, x: ArrayLike) -> FloatArray | None:
        """An antiderivative F(x) [m^2] of z(x), or None when not available in closed form.

        Used by :class:`EnvelopedRoad` to evaluate moving averages exactly.
        """
        return None

    def time_table(self, speed: float, t_end: float, dt: float = 1e-3, t0: float = 0.0) -> RoadTable:
        """Sample the road as seen at constant speed: zr(t) = z(V t), zr_dot = V z'(V t).

        Samples are at t0 + i*dt, i = 0..N-1, with the smallest N for which the last sample is at
        or after t_end (up to a relative round-off of 1e-9 dt), so [t0, t_end] is covered.

        Parameters
        ----------
        speed : V [m/s], finite and > 0.
        t_end : end time [s], >= t0.
        dt : sample interval [s], > 0.
        t0 : start time [s]; the vehicle is at x = V t0 then.
        """
        v = check_speed(speed)
        if not (math.isfinite(dt) and dt > 0.0):
            raise InputError(f"time_table: dt must be finite and > 0 s, got {dt!r}")
        if not (math.isfinite(t0) and math.isfinite(t_end)) or t_end < t0:
            raise InputError(f"time_table: need finite t0 <= t_end, got t0={t0!r}, t_end={t_end!r}")
        n_steps = math.ceil((t_end - t0) / dt - 1e-9)
        z, dzdx = self.sample(v * t0, v * dt, n_steps + 1)
        zr = np.ascontiguousarray(z, dtype=float)
        zr_dot = np.ascontiguousarray(v * dzdx, dtype=float)
        return RoadTable(t0=float(t0), dt=float(dt), zr=zr, zr_dot=zr_dot)

    def sample(self, x0: float, dx: float, n_points: int) -> tuple[FloatArray, FloatArray]:
        """Elevation [m] and slope [-] on the uniform grid x_j = x0 + j*dx [m], j < n_points.

        Subclasses may override with a faster exact method (:class:`HarmonicRoad` does).
        """
        if not (math.isfinite(dx) and dx > 0.0) or int(n_points) != n_points or n_points < 1:
            raise InputError(f"sample: need dx > 0 m and n_points >= 1, got {dx!r}, {n_points!r}")
        x = x0 + dx * np.arange(int(n_points), dtype=float)
        return self.elevation(x), self.slope(x)


class FlatRoad(Road):
    """A perfectly flat road: z(x) = 0 m, dz/dx = 0, Gd(n) = 0 m^3."""

    def elevation(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(x, dtype=float))

    def slope(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(x, dtype=float))

    def psd(self, n: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(n, dtype=float))

    def antiderivative(self, x: ArrayLike) -> FloatArray:
        return np.zeros_like(np.asarray(x, dtype=float))

    def describe(self) -> str:
        return "flat road (z = 0 m everywhere)"

    def __repr__(self) -> str:
        return "FlatRoad()"
