"""What the reproduction study runs: its progress lines, readings and configuration.

Roads are named in the grammar of :mod:`shockheat.road.names` (the same as the command line).
"""

from __future__ import annotations

import math
import sys
import time
from dataclasses import dataclass, replace
from typing import Any, TextIO

from .. import analysis
from ..errors import InputError
from ..paper import PAPER_CASES, PaperCase
from ..parameters import ParameterSet, load_parameter_set
from ..road import MeasuredExcitation, MeasuredProfile
from ..road.names import parse_road_name

LITERAL = "zastava1100-paper"
CONSISTENT = "zastava1100-consistent"


# ============================================================================================
# Progress
# ============================================================================================
class Progress:
    """Prints one line per stage with the elapsed wall time: ``[  12.3 s] message``.

    ``stream`` defaults to standard output; ``sink`` (a list) also collects the lines (tests).
    """

    def __init__(self, stream: TextIO | None | str = "stdout", sink: list[str] | None = None) -> None:
        self.stream, self.sink, self.start = stream, sink, time.perf_counter()

    @property
    def elapsed(self) -> float:
        return time.perf_counter() - self.start

    def __call__(self, message: str) -> None:
        line = f"[{self.elapsed:7.1f} s] {message}"
        if self.sink is not None:
            self.sink.append(line)
        if self.stream is not None:
            print(line, file=sys.stdout if isinstance(self.stream, str) else self.stream, flush=True)


# ============================================================================================
# Readings of the paper's ambiguities
# ============================================================================================
@dataclass(frozen=True)
class Reading:
    """One reading: a parameter set with some choices changed, on a road.

    ``changes`` are :meth:`ParameterSet.replace` keywords (``velocity_unit``,
    ``rebound_coefficient``, ``sigma_dz``, ``tyre_reference``, ``damper_degradation``,
    ``damper_shape``); ``group`` names the ambiguity the reading varies.
    """

    key: str
    group: str
    label: str
    vehicle: str = LITERAL
    changes: tuple[tuple[str, object], ...] = ()
    road: str = "iso-A"

    def parameter_set(self) -> ParameterSet:
        base = load_parameter_set(self.vehicle)
        return base.replace(name=f"{base.name}[{self.key}]", **dict(self.changes)) if self.changes else base


def default_readings() -> tuple[Reading, ...]:
    """The sweep: one choice at a time from the literal set, roads for both sets."""
    R = Reading
    return (
        R("literal", "base", "Table 1 literally: dv in m/s, k2 rebound, σdz iterated, tyre from equilibrium, ξ2 on the force"),
        R("literal/cm-s", "velocity unit", "literal, dv in cm/s", changes=(("velocity_unit", "cm/s"),)),
        R("literal/mm-s", "velocity unit", "literal, dv in mm/s", changes=(("velocity_unit", "mm/s"),)),
        R("literal/k3-rebound", "rebound branch", "literal, k3 acts in rebound (dv > 0)", changes=(("rebound_coefficient", "k3"),)),
        R("literal/sigma-1mm", "σdz", "literal, σdz = 1 mm fixed", changes=(("sigma_dz", 0.001),)),
        R("literal/sigma-10mm", "σdz", "literal, σdz = 10 mm fixed", changes=(("sigma_dz", 0.01),)),
        R("literal/free-radius", "tyre reference", "literal, tyre cubic from the free radius", changes=(("tyre_reference", "free_radius"),)),
        R("literal/xi-all", "how ξ applies", "literal, ξ2 on every coefficient (force × ξ2²)", changes=(("damper_degradation", "all_coefficients"),)),
        R("literal/maclaurin", "tanh shape", "literal, tanh replaced by its cubic Maclaurin polynomial", changes=(("damper_shape", "maclaurin3"),)),
        R("literal/cm-s+free-radius", "velocity unit", "literal, dv in cm/s and tyre from the free radius",
          changes=(("velocity_unit", "cm/s"), ("tyre_reference", "free_radius"))),
        R("literal/iso-B", "road", "literal, ISO 8608 class B", road="iso-B"),
        R("literal/iso-C", "road", "literal, ISO 8608 class C", road="iso-C"),
        R("literal/time", "road", "literal, ISO A defined in time (10 m/s record at both speeds)", road="time-iso-A"),
        R("literal/w0", "road", "literal, ISO A level with waviness w = 0 (white in space)", road="iso-A-w0"),
        R("consistent", "base", "consistent set (dissipative damper, tyre from free radius), ISO A", vehicle=CONSISTENT),
        R("consistent/iso-B", "road", "consistent, ISO 8608 class B", vehicle=CONSISTENT, road="iso-B"),
        R("consistent/iso-C", "road", "consistent, ISO 8608 class C", vehicle=CONSISTENT, road="iso-C"),
        R("consistent/time", "road", "consistent, ISO A defined in time (10 m/s record at both speeds)", vehicle=CONSISTENT, road="time-iso-A"),
        R("consistent/w1", "road", "consistent, ISO A level with waviness w = 1", vehicle=CONSISTENT, road="iso-A-w1"),
        R("consistent/w0", "road", "consistent, ISO A level with waviness w = 0 (white in space)", vehicle=CONSISTENT, road="iso-A-w0"),
        R("consistent/xi-all", "how ξ applies", "consistent, ξ2 on every coefficient (force × ξ2²)", vehicle=CONSISTENT,
          changes=(("damper_degradation", "all_coefficients"),)),
        R("consistent/equilibrium-tyre", "tyre reference", "consistent, tyre cubic from equilibrium (eq. 4 literally)",
          vehicle=CONSISTENT, changes=(("tyre_reference", "equilibrium"),)),
    )  # fmt: skip


# ============================================================================================
# Configuration
# ============================================================================================
@dataclass(frozen=True)
class StudyConfig:
    """What the study runs. Times [s], speeds [m/s], mileages [km], α [W/(m^2 K)], S [m^2].

    ``duration`` is the analysed record of each main case (default 2621.44 s = 256 x 1024 x
    0.01 s, the paper's averaging); ``settle`` is simulated before it and discarded (the car
    starts at rest); ``sweep_duration`` is the analysed record of each sweep and mileage case.
    ``averages`` is the number of segments the main analysis must have (ValueError otherwise);
    ``overlap`` the segment overlap fraction. ``speeds`` = (speed of B/C, speed of D/E).
    ``readings``: keys of :func:`default_readings` to sweep (None: all). ``method`` and
    ``fixed_step`` [s]: the integrator (RK4 at 1 ms by default, checked against CVODES by the
    study on records of ``check_duration`` [s] of B and D; 0 skips the check). ``road``: road of the
    main cases. ``air_speed_fraction``: air speed across the damper as a fraction of vehicle speed
    for the Churchill-Bernstein α; ``damper_diameter`` [m] of that correlation.
    """

    duration: float = 2621.44
    settle: float = 40.96
    sweep_duration: float = 163.84
    nperseg: int = 1024
    dt: float = 0.01
    averages: int = 256
    overlap: float = 0.0
    road: str = "iso-A"
    speeds: tuple[float, float] = (35.0, 10.0)
    mileages: tuple[float, ...] = (0.0, 50_000.0, 100_000.0, 150_000.0, 200_000.0, 250_000.0, 300_000.0)
    readings: tuple[str, ...] | None = None
    seed: int = 1
    threads: int = 2
    method: str = "rk4"
    fixed_step: float = 1e-3
    max_lag: float = 2.0
    check_duration: float = 20.48
    alphas: tuple[float, ...] = (20.0, 35.0, 50.0, 75.0, 100.0)
    areas: tuple[float, ...] = (0.03, 0.05, 0.08)
    air_speed_fraction: float = 0.3
    damper_diameter: float = 0.05
    dpi: int = 100

    @classmethod
    def quick(cls, **changes: Any) -> StudyConfig:
        """A short configuration for tests and smoke runs (seconds, not minutes)."""
        base: dict[str, Any] = dict(duration=40.96, settle=5.12, sweep_duration=20.48, averages=4, mileages=(0.0, 300_000.0), check_duration=5.12,
                    readings=("literal", "consistent", "consistent/time"), alphas=(20.0, 100.0), areas=(0.03, 0.08))  # fmt: skip
        base.update(changes)
        return cls(**base)

    def validate(self) -> None:
        """Raise ValueError with a clear message for anything the study cannot run."""
        for name in ("duration", "settle", "sweep_duration", "dt", "max_lag", "air_speed_fraction", "damper_diameter"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise InputError(f"{name} must be a finite number >= 0, got {value!r}", key=name)
        for name in ("duration", "sweep_duration", "dt", "damper_diameter", "air_speed_fraction"):
            if getattr(self, name) <= 0:
                raise InputError(f"{name} must be > 0, got {getattr(self, name)!r}", key=name)
        if len(self.speeds) != 2:
            raise InputError(
                f"speeds must be two values (speed of B/C, speed of D/E) in m/s, got {self.speeds!r}", key="speeds"
            )
        for v in self.speeds:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise InputError(f"speed [m/s] must be a finite number > 0, got {v!r}", key="speeds")
        for km in self.mileages:
            load_parameter_set(LITERAL).degradation.at(km)  # ValueError for negative or too large
        if not self.mileages:
            raise InputError("mileages must list at least one mileage [km]", key="mileages")
        if int(self.threads) != self.threads or self.threads < 1:
            raise InputError(f"threads must be an integer >= 1, got {self.threads!r}", key="threads")
        for name, values in (("alphas", self.alphas), ("areas", self.areas)):
            if not values or any(not (math.isfinite(x) and x > 0) for x in values):
                raise InputError(f"{name} must be finite numbers > 0, got {values!r}", key=name)
        known = {r.key for r in default_readings()}
        unknown = sorted(set(self.readings or ()) - known)
        if unknown:
            raise InputError(f"unknown readings {unknown}; known: {sorted(known)}", key="readings")
        # Spectral analysis: the records must give the requested averaging (B&P segments).
        if int(self.nperseg) != self.nperseg or self.nperseg < 2:
            raise InputError(f"nperseg must be an integer >= 2, got {self.nperseg!r}", key="nperseg")
        if int(self.averages) != self.averages or self.averages < 1:
            raise InputError(f"averages must be an integer >= 1, got {self.averages!r}", key="averages")
        if not (isinstance(self.overlap, (int, float)) and 0.0 <= self.overlap < 1.0):
            raise InputError(f"overlap must be a fraction in [0, 1), got {self.overlap!r}", key="overlap")
        if isinstance(self.dpi, bool) or not isinstance(self.dpi, int) or self.dpi < 1:
            raise InputError(f"dpi must be an integer >= 1 (dots per inch), got {self.dpi!r}", key="dpi")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise InputError(f"seed must be an integer >= 0, got {self.seed!r}", key="seed")
        for what, length, wanted in (
            ("duration", self.duration, self.averages),
            ("sweep_duration", self.sweep_duration, 1),
        ):
            n_points = int(round(length / self.dt))
            have = analysis.number_of_segments(n_points, self.nperseg, self.overlap)
            if have < wanted:
                step = self.nperseg - round(self.overlap * self.nperseg)
                need = self.nperseg + (wanted - 1) * step
                raise InputError(
                    f"record too short for the requested averaging: {what} = {length:g} s at dt = {self.dt:g} s is {n_points} "
                    f"points, {have} segment(s) of {self.nperseg} (overlap {self.overlap:g}); {wanted} average(s) need at least "
                    f"{need} points = {need * self.dt:g} s",
                    key=what,
                )
        road_name = parse_road_name(self.road)
        for r in self.selected_readings():
            parse_road_name(r.road)
        if road_name.kind == "file":
            total = self.settle + self.duration
            road = road_name.build(max(self.speeds), total)
            if isinstance(road, MeasuredProfile) and max(self.speeds) * total > road.length:
                raise InputError(
                    f"the main cases drive {max(self.speeds) * total:.6g} m at {max(self.speeds):g} m/s for "
                    f"{total:g} s, the profile covers {road.length:.6g} m",
                    source=road_name.path,
                )
            if isinstance(road, MeasuredExcitation) and total > road.duration:
                raise InputError(
                    f"the main cases need {total:g} s of excitation, the record lasts {road.duration:.6g} s",
                    source=road_name.path,
                )

    def selected_readings(self) -> tuple[Reading, ...]:
        readings = default_readings()
        if self.readings is None:
            return readings
        return tuple(r for r in readings if r.key in set(self.readings))

    def cases(self) -> tuple[PaperCase, ...]:
        """B, C, D, E at this configuration's speeds."""
        high, low = self.speeds
        return tuple(replace(c, speed=high if c.speed == 35.0 else low) for c in PAPER_CASES)
