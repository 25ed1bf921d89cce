"""Tyre enveloping: the road as felt through a rectangular contact patch (moving average)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from .base import FloatArray, Road
from .harmonic import HarmonicRoad

__all__ = ["EnvelopedRoad", "enveloped"]

_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(16)


class EnvelopedRoad(Road):
    """Road seen through a rectangular moving average over the tyre contact length L.

        z_e(x) = (1/L) ∫_{x-L/2}^{x+L/2} z(s) ds,      dz_e/dx = (z(x+L/2) - z(x-L/2)) / L,
        Gd_e(n) = Gd(n) sinc^2(n L),   sinc(u) = sin(pi u)/(pi u).

    This is the simplest "base length" enveloping filter (a flat contact patch averaging the
    profile; cf. Zegelaar 1998 / Schmeitz 2004, who use the moving average as the reference
    filter). It is NOT Schmeitz's two-cam "tandem" filter with elliptical cams, which also
    shifts the effective height; it only removes short wavelengths (zeros at n = k/L).

    The average is exact for roads with a closed-form antiderivative (harmonic sums, splines,
    flat); otherwise a 16-point Gauss-Legendre rule over the window is used.

    Parameters
    ----------
    road : the underlying road.
    contact_length : L [m], finite, > 0 (a car tyre: ~0.1-0.2 m).
    """

    def __init__(self, road: Road, contact_length: float) -> None:
        if not (math.isfinite(contact_length) and contact_length > 0.0):
            raise InputError(f"contact_length must be finite and > 0 m, got {contact_length!r}")
        self.road = road
        self.contact_length = float(contact_length)

    def elevation(self, x: ArrayLike) -> FloatArray:
        x_arr = np.asarray(x, dtype=float)
        half = 0.5 * self.contact_length
        hi = self.road.antiderivative(x_arr + half)
        if hi is not None:
            lo = self.road.antiderivative(x_arr - half)
            assert lo is not None
            return (hi - lo) / self.contact_length
        total = np.zeros_like(x_arr)
        for node, weight in zip(_GAUSS_NODES, _GAUSS_WEIGHTS):
            total += 0.5 * weight * self.road.elevation(x_arr + half * node)
        return total

    def slope(self, x: ArrayLike) -> FloatArray:
        x_arr = np.asarray(x, dtype=float)
        half = 0.5 * self.contact_length
        return (self.road.elevation(x_arr + half) - self.road.elevation(x_arr - half)) / (self.contact_length)

    def psd(self, n: ArrayLike) -> FloatArray:
        """Gd_e(n) = Gd(n) sinc^2(n L) [m^3] (moving-average transfer function squared)."""
        n_arr = np.asarray(n, dtype=float)
        return self.road.psd(n_arr) * np.sinc(n_arr * self.contact_length) ** 2

    def describe(self) -> str:
        return f"{self.road.describe()}, seen through a {self.contact_length:g} m tyre contact patch"

    def __repr__(self) -> str:
        return f"EnvelopedRoad({self.road!r}, contact_length={self.contact_length:g} m)"


def enveloped(road: Road, contact_length: float) -> Road:
    """Road as felt through a rectangular contact patch of length L [m] (moving average).

    For a :class:`HarmonicRoad` the result is again a :class:`HarmonicRoad` with each amplitude
    multiplied by |sinc(n_k L)| (and pi added to the phase where sinc < 0), exact. For other
    roads an :class:`EnvelopedRoad` wrapper. See :class:`EnvelopedRoad` for the filter.
    """
    if not (math.isfinite(contact_length) and contact_length > 0.0):
        raise InputError(f"contact_length must be finite and > 0 m, got {contact_length!r}")
    if isinstance(road, HarmonicRoad):
        gain = np.sinc(road.spatial_frequencies * contact_length)
        phases = np.where(gain < 0.0, road.phases + np.pi, road.phases)
        target = road._target_psd
        new_target: Callable[[FloatArray], FloatArray] | None = None
        if target is not None:

            def _filtered(n: FloatArray) -> FloatArray:
                return target(n) * np.sinc(n * contact_length) ** 2

            new_target = _filtered

        return HarmonicRoad(
            road.spatial_frequencies,
            road.amplitudes * np.abs(gain),
            phases,
            bandwidths=road.bandwidths,
            target_psd=new_target,
            band=road.band,
        )
    return EnvelopedRoad(road, contact_length)
