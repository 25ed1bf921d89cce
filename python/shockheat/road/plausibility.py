"""Plausibility bounds on what a vehicle drives: its speed and the roughness of its road.

A mistyped speed (``1e6`` for ``10``) or a road scaled by a wrong unit (a profile in mm read as
m: a 5 m "unevenness") does not fail in the integrator: it runs to megawatts of damper power and
looks like a result. These bounds refuse such input before the run; they are far outside
anything a road vehicle meets, so no real drive is refused.

- :data:`MAX_SPEED` [m/s]: 150 m/s (540 km/h), above the top speed of the fastest road cars
  (about 135 m/s).
- :data:`MAX_ROUGHNESS_RMS` [m]: the rms of the road elevation about its running mean over
  :data:`ROUGHNESS_BASE_LENGTH` (100 m, the longest wavelength of the ISO 8608 classification
  band, 0.011 cycles/m, rounded up), 1 m. The roughest road ISO 8608 classifies, class H at its
  upper limit (Gd(n0) = 2 x 262144e-6 m^3), has 0.74 m by this measure (0.52 m at the class
  centre, from a 20 km realisation); slow changes of elevation (hills) do not count.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError, RoadProfileError
from .base import RoadTable

__all__ = ["MAX_ROUGHNESS_RMS", "MAX_SPEED", "ROUGHNESS_BASE_LENGTH", "check_drive_speed", "check_road_roughness",
           "road_roughness"]  # fmt: skip

#: Highest plausible vehicle speed [m/s] (540 km/h).
MAX_SPEED = 150.0
#: Highest plausible rms road elevation about its running mean [m].
MAX_ROUGHNESS_RMS = 1.0
#: Length of the running mean the roughness is measured about [m].
ROUGHNESS_BASE_LENGTH = 100.0


def check_drive_speed(speed: float, key: str = "speed") -> float:
    """``speed`` [m/s] as a float if finite, > 0 and at most :data:`MAX_SPEED`; else an
    :class:`~shockheat.errors.InputError` naming ``key``."""
    if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not math.isfinite(speed) or speed <= 0:
        raise InputError(f"speed [m/s] must be a finite number > 0, got {speed!r}", key=key)
    if speed > MAX_SPEED:
        raise InputError(
            f"speed {speed:g} m/s ({3.6 * speed:g} km/h) is above the plausibility bound of {MAX_SPEED:g} m/s "
            f"({3.6 * MAX_SPEED:g} km/h, above the top speed of the fastest road cars); speeds are in m/s",
            key=key,
        )
    return float(speed)


def road_roughness(table: RoadTable, speed: float) -> float:
    """The rms [m] of the road elevation ``table.zr`` about its running mean over
    :data:`ROUGHNESS_BASE_LENGTH` driven at ``speed`` [m/s] (about its mean on a shorter record),
    from about 1000 samples per running-mean window."""
    driven = speed * table.dt * max(table.zr.size - 1, 0)  # [m]
    if not driven > ROUGHNESS_BASE_LENGTH:  # a record shorter than one window (also a speed near 0)
        return float(np.std(table.zr))
    window = int(round(ROUGHNESS_BASE_LENGTH / (speed * table.dt)))
    step = max(1, window // 1000)  # about 1000 samples a window: a plausibility bound, not a measurement
    z, window = table.zr[::step], max(1, window // step)
    if window < 2 or window >= z.size:
        return float(np.std(z))
    cumulative = np.concatenate(([0.0], np.cumsum(z)))
    running_mean = (cumulative[window:] - cumulative[:-window]) / window
    centred = z[window // 2 : window // 2 + running_mean.size]
    return float(np.sqrt(np.mean((centred - running_mean) ** 2)))


def check_road_roughness(table: RoadTable, speed: float, what: str = "the road") -> RoadTable:
    """``table`` if its :func:`road_roughness` at ``speed`` [m/s] is at most
    :data:`MAX_ROUGHNESS_RMS`; else a :class:`~shockheat.errors.RoadProfileError` (key ``road``).
    The roughness of a table with read-only elevations (a cached table: it cannot change) is
    computed once per speed and remembered on the table."""
    if table.zr.flags.writeable:
        rms = road_roughness(table, speed)
    else:
        memo: dict[float, float] = table.__dict__.setdefault("_roughness", {})
        rms = memo.get(float(speed), math.nan)
        if math.isnan(rms):
            rms = memo[float(speed)] = road_roughness(table, speed)
    if rms > MAX_ROUGHNESS_RMS:
        raise RoadProfileError(
            f"{what} has an rms unevenness of {rms:.3g} m about its {ROUGHNESS_BASE_LENGTH:g} m running mean, above "
            f"the plausibility bound of {MAX_ROUGHNESS_RMS:g} m (the roughest ISO 8608 class, H, has at most "
            "0.74 m); is the profile in mm rather than m?",
            key="road",
        )
    return table
