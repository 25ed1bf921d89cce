"""A road defined in time: the same excitation zr(t) at every vehicle speed."""

from __future__ import annotations

from numpy.typing import ArrayLike

from .base import FloatArray, Road, RoadTable, check_speed
from .harmonic import HarmonicRoad

__all__ = ["TimeDefinedRoad"]


class TimeDefinedRoad(Road):
    """A road defined in *time*: the excitation zr(t) is the same at every vehicle speed.

    ``zr(t) = z(V_ref t)`` of the underlying spatial ``road`` driven at ``reference_speed``
    V_ref [m/s], whatever speed the scenario states. This is what a study gets if it takes a
    time record of excitation (e.g. a figure "in time domain") and reuses it for another speed:
    the quarter car's equations contain no speed, so such a road makes the response independent
    of speed. Elevation and slope are those of the underlying road (as a profile at V_ref).
    """

    def __init__(self, road: Road, reference_speed: float) -> None:
        self.road = road
        self.reference_speed = check_speed(reference_speed)

    def elevation(self, x: ArrayLike) -> FloatArray:
        return self.road.elevation(x)

    def slope(self, x: ArrayLike) -> FloatArray:
        return self.road.slope(x)

    def psd(self, n: ArrayLike) -> FloatArray:
        return self.road.psd(n)

    def time_table(self, speed: float, t_end: float, dt: float = 1e-3, t0: float = 0.0) -> RoadTable:
        """The table of the underlying road at ``reference_speed``; ``speed`` is checked, then ignored."""
        check_speed(speed)
        return self.road.time_table(self.reference_speed, t_end, dt=dt, t0=t0)

    def describe(self) -> str:
        """The underlying road, its reference speed [m/s] and, if it repeats, its period [s]."""
        repeat = ""
        length = self.road.repeat_length() if isinstance(self.road, HarmonicRoad) else None
        if length is not None:
            repeat = f"; repeats every {length / self.reference_speed:.6g} s"
        return (
            f"defined in time: {self.road.describe()}, driven at {self.reference_speed:g} m/s, the same zr(t) at "
            f"every speed{repeat}"
        )

    def __repr__(self) -> str:
        return f"TimeDefinedRoad({self.road!r}, reference_speed={self.reference_speed:g} m/s)"
