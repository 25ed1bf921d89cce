"""The noise level of each compared channel: the standard deviation its residual is divided by.

In this order, for every file and channel:

1. ``"sidecar"``: the file's sidecar states it (``"noise": {"a2": 0.03}``, in the channel's SI
   unit: a sensor's data sheet);
2. ``"high-frequency floor"``: estimated from the data, as the white-noise level of the
   residual's median power spectral density between 60 % and 95 % of the Nyquist frequency,
   far above the quarter car's wheel-hop band (:func:`shockheat.compare.metrics.high_frequency_floor`),
   of the residual at the start values (the model takes out the signal, so what is left up there
   is the sensor's floor), estimated once more at the first optimum (where a start far off no
   longer leaves model error up there) and the fit solved again from there with those weights
   when a level moved by more than :data:`REWEIGHT_CHANGE` (:func:`shockheat.fit.estimate`);
3. ``"sensor default"``: only where that band holds no power at all (a noise-free record), the
   typical sensor of :mod:`shockheat.model.observables`, with a warning.

The level only weights the channels against each other: the confidence intervals scale the
Fisher information by the residual variance and widen it for autocorrelation
(:mod:`shockheat.fit.covariance`), so a level off by a common factor moves no interval.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..compare.metrics import high_frequency_floor
from ..model.observables import OBSERVABLES

__all__ = ["NOISE_SOURCES", "REWEIGHT_CHANGE", "NoiseLevel", "noise_level"]

#: Where a noise level came from, in the order they are tried.
NOISE_SOURCES = ("sidecar", "high-frequency floor", "sensor default")
_SENSOR_NOISE = {o.name: o.sigma for o in OBSERVABLES}
#: Relative change of an estimated noise level at the first optimum that makes the fit solve again.
REWEIGHT_CHANGE = 0.1


@dataclass(frozen=True)
class NoiseLevel:
    """Standard deviation ``sigma`` [channel unit] of a channel's noise and its ``source``
    (one of :data:`NOISE_SOURCES`)."""

    sigma: float
    source: str

    def as_dict(self) -> dict[str, Any]:
        return {"sigma": self.sigma, "source": self.source}


def noise_level(
    channel: str, residual: np.ndarray, sample_rate: float, metadata: dict[str, Any], source: str
) -> NoiseLevel:
    """The noise level of ``channel`` of the file ``source`` (sidecar ``metadata``), from its
    ``residual`` [channel unit] at the start values sampled at ``sample_rate`` [Hz]."""
    stated = metadata.get("noise", {})
    if channel in stated:
        return NoiseLevel(float(stated[channel]), NOISE_SOURCES[0])
    floor = high_frequency_floor(np.asarray(residual, dtype=float), sample_rate)
    if floor > 0.0 and np.isfinite(floor):
        return NoiseLevel(floor, NOISE_SOURCES[1])
    default = _SENSOR_NOISE.get(channel, 1.0)
    warnings.warn(
        f"{source}: channel {channel} has no power between 60 % and 95 % of the Nyquist frequency to estimate "
        f"its noise from; it is weighted by the typical sensor's {default:g} (give the sidecar's 'noise')",
        stacklevel=2,
    )
    return NoiseLevel(default, NOISE_SOURCES[2])
