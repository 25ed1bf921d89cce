"""Limits on ride comfort, road holding and suspension travel that a damper design must respect."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ..errors import InputError

#: Units of the constrained metrics, by the name used in limits, results and messages.
CONSTRAINT_UNITS = {
    "weighted_acceleration_rms": "m/s^2",
    "tyre_load_ratio": "-",
    "travel_rms": "m",
    "travel_peak": "m",
}


@dataclass(frozen=True)
class DesignLimits:
    """Upper limits of the drive's ride metrics (``None``: not constrained).

    ``weighted_acceleration_rms`` [m/s^2]: ISO 2631-1 Wk-weighted RMS body acceleration (ISO
    2631-1, Annex C, calls 0.315 to 0.63 m/s^2 "a little uncomfortable");
    ``tyre_load_ratio`` [-]: RMS dynamic tyre load over the static load (below 1/3 the load
    stays positive within three standard deviations of a Gaussian load); ``travel_rms``,
    ``travel_peak`` [m]: suspension deflection from the static position.
    """

    weighted_acceleration_rms: float | None = 0.63
    tyre_load_ratio: float | None = 1.0 / 3.0
    travel_rms: float | None = None
    travel_peak: float | None = None

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
                raise InputError(
                    f"limit {f.name} must be a number > 0 {CONSTRAINT_UNITS[f.name]}, got {value!r}", key=f.name
                )

    def active(self) -> dict[str, float]:
        """The limits that are set, by name."""
        return {f.name: float(getattr(self, f.name)) for f in fields(self) if getattr(self, f.name) is not None}

    def describe(self) -> str:
        """``name <= value unit`` for each set limit."""
        parts = [f"{k} <= {v:.4g} {CONSTRAINT_UNITS[k]}" for k, v in self.active().items()]
        return ", ".join(parts) if parts else "no ride limits"
