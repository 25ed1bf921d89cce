"""A random-phase harmonic road that repeats after a stated length, sampled by FFT."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from .base import FloatArray
from .harmonic import HarmonicRoad
from .iso8608 import ISO8608_N_MAX, ISO8608_N_MIN, iso8608_gd0, iso8608_psd

__all__ = ["PeriodicHarmonicRoad"]


class PeriodicHarmonicRoad(HarmonicRoad):
    """Random-phase harmonic sum with harmonics on the grid n_k = k/L, periodic with length L.

    z(x) = sum_k a_k sin(2 pi k x / L + phi_k),  a_k = sqrt(2 Gd(n_k) / L),  phi_k ~ U[0, 2 pi)

    for every k with n_min <= k/L <= n_max (the synthesis of :meth:`HarmonicRoad.from_psd` with
    Δn = 1/L). The line spacing 1/L is as fine as the road is long, so a record of duration T
    driven at speed V over L = V T sees lines 1/T apart in time: a long record has a (nearly)
    continuous spectrum, which a few hundred harmonics cannot give (400 harmonics over the ISO
    band are 0.25 Hz apart at 35 m/s, coarser than a 1024-point, 0.01 s analysis bin of 0.098 Hz).

    :meth:`sample` on a grid that divides L (dx = L/M, x0 a multiple of dx) is an inverse FFT of
    M points, exact to round-off and O(M log M) instead of O(M K); other grids fall back to the
    direct sum. ``length`` L [m] > 0; other parameters as :meth:`HarmonicRoad.from_psd`.
    """

    def __init__(
        self,
        psd_function: Callable[[FloatArray], ArrayLike],
        length: float,
        n_min: float,
        n_max: float,
        seed: int | None,
    ) -> None:
        if not (math.isfinite(length) and length > 0.0):
            raise InputError(f"PeriodicHarmonicRoad: length must be finite and > 0 m, got {length!r}")
        if not (math.isfinite(n_min) and math.isfinite(n_max) and 0.0 < n_min < n_max):
            raise InputError(f"PeriodicHarmonicRoad: need 0 < n_min < n_max, got {n_min!r}, {n_max!r}")
        k = np.arange(max(1, math.ceil(n_min * length - 1e-9)), math.floor(n_max * length + 1e-9) + 1)
        if k.size < 1:
            raise InputError(f"PeriodicHarmonicRoad: no harmonic k/L in [{n_min}, {n_max}] cycles/m for L = {length} m")
        n = k / length
        gd = np.asarray(psd_function(n), dtype=float)
        if gd.shape != n.shape or not np.all(np.isfinite(gd)) or np.any(gd < 0.0):
            raise InputError("PeriodicHarmonicRoad: psd_function must return finite values >= 0, one per n")
        rng = np.random.default_rng(seed)
        phases = rng.uniform(0.0, 2.0 * np.pi, size=k.size)

        def target(nn: FloatArray) -> FloatArray:
            return np.asarray(psd_function(nn), dtype=float)

        super().__init__(n, np.sqrt(2.0 * gd / length), phases, bandwidths=np.full(k.size, 1.0 / length),
                         target_psd=target, band=(float(n_min), float(n_max)))  # fmt: skip
        self.length = float(length)
        self._k = k

    @classmethod
    def iso8608(  # type: ignore[override]
        cls,
        road_class: str,
        length: float,
        n_min: float = ISO8608_N_MIN,
        n_max: float = ISO8608_N_MAX,
        seed: int | None = 0,
        waviness: float = 2.0,
        scale: float = 1.0,
    ) -> PeriodicHarmonicRoad:
        """An ISO 8608 class realised over one period ``length`` [m]; ``scale`` multiplies Gd."""
        iso8608_gd0(road_class)
        if not (math.isfinite(scale) and scale > 0.0):
            raise InputError(f"PeriodicHarmonicRoad: scale must be finite and > 0, got {scale!r}")

        def gd(n: FloatArray) -> FloatArray:
            return scale * iso8608_psd(n, road_class, waviness)

        return cls(gd, length, n_min, n_max, seed)

    def sample(self, x0: float, dx: float, n_points: int) -> tuple[FloatArray, FloatArray]:
        if not (math.isfinite(dx) and dx > 0.0) or int(n_points) != n_points or n_points < 1:
            raise InputError(f"sample: need dx > 0 m and n_points >= 1, got {dx!r}, {n_points!r}")
        m_float = self.length / dx
        m = int(round(m_float))
        j0 = x0 / dx
        aligned = abs(m_float - m) < 1e-9 * m and abs(j0 - round(j0)) < 1e-6 and m > 2 * int(self._k[-1])
        if not aligned:
            return super().sample(x0, dx, n_points)
        spectrum = np.zeros(m, dtype=complex)
        spectrum[self._k] = self.amplitudes * np.exp(1j * self.phases)
        z_period = (np.fft.ifft(spectrum) * m).imag
        omega = 2.0 * np.pi * self.spatial_frequencies
        spectrum[self._k] *= omega
        slope_period = (np.fft.ifft(spectrum) * m).real
        index = (int(round(j0)) + np.arange(int(n_points))) % m
        return z_period[index], slope_period[index]

    def repeat_length(self) -> float:
        """The period L [m]: the profile repeats exactly."""
        return self.length

    def describe(self) -> str:
        """Harmonics, band [cycles/m], rms [m] and the repeat length L [m]."""
        return (
            f"{self._k.size} harmonics 1/L apart, n = {self.spatial_frequencies[0]:.4g}.."
            f"{self.spatial_frequencies[-1]:.4g} cycles/m, rms elevation {1e3 * math.sqrt(self.variance()):.3g} mm; "
            f"repeats every {self.length:.6g} m"
        )

    def __repr__(self) -> str:
        return (f"PeriodicHarmonicRoad({self._k.size} harmonics 1/L apart, L = {self.length:.6g} m, "
                f"n = {self.spatial_frequencies[0]:.4g}..{self.spatial_frequencies[-1]:.4g} cycles/m, "
                f"rms = {math.sqrt(self.variance()):.4g} m)")  # fmt: skip
