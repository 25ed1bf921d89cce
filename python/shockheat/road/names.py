"""Road names: the one grammar every command and the study use to name a road.

==========================  =============================================================
name                        road
==========================  =============================================================
``flat``                    :class:`~shockheat.road.FlatRoad` (z = 0)
``good-asphalt``            :func:`~shockheat.road.polyharmonic_good_asphalt`: 400 random-phase
                            harmonics of ISO 8608 class A over 0.011-2.83 cycles/m, irregularly
                            spaced (log-spaced cells, jittered): does not recur
``iso-A`` .. ``iso-H``      :class:`~shockheat.road.PeriodicHarmonicRoad` of that ISO 8608 class
                            (waviness w = 2), harmonics 1/L apart; repeat length L = V dt N with
                            N = next_fast_len(ceil(T / dt) + 2) road-table steps dt, i.e. just
                            longer than the distance V T a run of T seconds drives: it never
                            repeats within the run
``iso-A-w0``                the same with waviness w = 0 (any number: ``-w1.5``)
``time-iso-A``              :class:`~shockheat.road.TimeDefinedRoad`: the ``iso-A`` road driven at
                            10 m/s, the same zr(t) at every speed (repeats after the same time
                            as ``iso-A`` at 10 m/s); ``time@35-iso-A`` at 35 m/s
a path ``*.csv``            header ``x [unit], z [unit]``: :class:`~shockheat.road.MeasuredProfile`;
                            header ``t [s], ..., zr [m]``: :class:`~shockheat.road.MeasuredExcitation`
                            with a Savitzky-Golay cut-off of :data:`EXCITATION_CUTOFF_HZ`; not periodic
==========================  =============================================================

Keywords and the class letter are case-insensitive. The random phases come from the ``seed``
given to :meth:`RoadName.build`; the same name, seed, speed, duration and table step give the
same road bit for bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import scipy.fft

from ..errors import InputError, RoadProfileError
from ..io.table import read_numeric_table
from .base import FlatRoad, Road
from .excitation import MeasuredExcitation
from .harmonic import polyharmonic_good_asphalt
from .iso8608 import ISO8608_CLASSES
from .measured import MeasuredProfile
from .periodic import PeriodicHarmonicRoad
from .plausibility import check_drive_speed
from .time_defined import TimeDefinedRoad

__all__ = ["EXCITATION_CUTOFF_HZ", "ROAD_NAMES_HELP", "RoadName", "parse_road_name", "road_from_name"]

#: Savitzky-Golay cut-off [Hz] of a sampled excitation named by its path: above the quarter
#: car's wheel hop (about 10-15 Hz), so what the model responds to passes.
EXCITATION_CUTOFF_HZ = 30.0
#: Reference speed [m/s] of ``time-iso-X`` when none is given.
DEFAULT_REFERENCE_SPEED = 10.0
#: One line for command-line help.
ROAD_NAMES_HELP = "flat, good-asphalt, iso-A..iso-H (optionally -w<waviness>), time-iso-A, time@35-iso-A, or a CSV path"

_KINDS = ("flat", "good-asphalt", "iso", "time", "file")


@dataclass(frozen=True)
class RoadName:
    """A parsed road name (see the module docstring for the grammar).

    ``kind``: ``flat``, ``good-asphalt``, ``iso`` (periodic ISO 8608 road), ``time`` (the ISO
    road defined in time at ``reference_speed`` [m/s]) or ``file`` (a CSV at ``path``);
    ``road_class`` "A".."H" and ``waviness`` w [-] for ``iso`` and ``time``.
    """

    text: str
    kind: str
    road_class: str = "A"
    waviness: float = 2.0
    reference_speed: float = DEFAULT_REFERENCE_SPEED
    path: str = ""

    @property
    def label(self) -> str:
        """What the name stands for, for tables and reports."""
        if self.kind == "flat":
            return "flat road"
        if self.kind == "good-asphalt":
            return "good asphalt: 400 harmonics of ISO 8608 class A"
        if self.kind == "file":
            return f"measured road {Path(self.path).name}"
        base = f"ISO 8608 class {self.road_class}" + (
            "" if self.waviness == 2.0 else f", waviness w = {self.waviness:g}"
        )
        if self.kind == "time":
            return f"{base}, defined in time (the {self.reference_speed:g} m/s record at every speed)"
        return base

    def build(self, speed: float, duration: float, road_step: float = 1e-3, seed: int = 0) -> Road:
        """The road for a run at ``speed`` [m/s] lasting ``duration`` [s] with the core's road-table
        step ``road_step`` [s]; ``seed`` of the random phases. Speed and duration set the repeat
        length of the periodic roads only."""
        if self.kind == "flat":
            return FlatRoad()
        if self.kind == "good-asphalt":
            return polyharmonic_good_asphalt(seed=seed)
        if self.kind == "file":
            return _road_from_file(self.path)
        check_drive_speed(speed)  # before a periodic road as long as the drive is built
        for name, value in (("duration [s]", duration), ("road_step [s]", road_step)):
            if not (math.isfinite(value) and value > 0.0):
                raise InputError(f"{name} must be finite and > 0, got {value!r}", key=name.split()[0])
        v = self.reference_speed if self.kind == "time" else speed
        points = scipy.fft.next_fast_len(int(math.ceil(duration / road_step)) + 2)
        road = PeriodicHarmonicRoad.iso8608(
            self.road_class, length=points * v * road_step, seed=seed, waviness=self.waviness
        )
        return TimeDefinedRoad(road, self.reference_speed) if self.kind == "time" else road


def _road_from_file(path: str) -> Road:
    """A profile (header ``x [...]``) or a sampled excitation (header ``t [...]``) from a CSV."""
    table = read_numeric_table(path, RoadProfileError)
    first = table.header[0].split("[")[0].strip().lower() if table.header else ""
    if first == "t":
        return MeasuredExcitation.from_file(path, cutoff_frequency=EXCITATION_CUTOFF_HZ)
    return MeasuredProfile.from_file(path)


def parse_road_name(text: str) -> RoadName:
    """Parse a road name; :class:`~shockheat.errors.InputError` (key ``road``) listing the
    grammar for anything else."""
    if not isinstance(text, str) or not text.strip():
        raise InputError(f"a road is a name or a CSV path, got {text!r}", key="road")
    name = text.strip()
    low = name.lower()
    if low in ("flat", "good-asphalt"):
        return RoadName(name, low)
    if low.startswith("time"):
        head, _, rest = name.partition("-")
        reference = DEFAULT_REFERENCE_SPEED
        if "@" in head:
            try:
                reference = float(head.split("@", 1)[1])
            except ValueError:
                raise InputError(f"road {name!r}: cannot read the reference speed in {head!r}", key="road") from None
        elif head.lower() != "time":
            raise _unknown(name)
        if not (math.isfinite(reference) and reference > 0.0):
            raise InputError(f"road {name!r}: the reference speed must be > 0 m/s, got {reference!r}", key="road")
        inner = parse_road_name(rest)
        if inner.kind != "iso":
            raise InputError(f"road {name!r}: a time-defined road wraps an ISO road, e.g. time-iso-A", key="road")
        return replace(inner, text=name, kind="time", reference_speed=reference)
    if low.startswith("iso-"):
        parts = name[4:].split("-")
        if parts[0].upper() not in ISO8608_CLASSES:
            raise InputError(
                f"road {name!r}: unknown ISO 8608 class {parts[0]!r}; classes {', '.join(ISO8608_CLASSES)}", key="road"
            )
        waviness = 2.0
        for part in parts[1:]:
            if not part.lower().startswith("w"):
                raise InputError(f"road {name!r}: unknown suffix {part!r} (a waviness, e.g. iso-A-w0)", key="road")
            try:
                waviness = float(part[1:])
            except ValueError:
                raise InputError(f"road {name!r}: cannot read the waviness in {part!r}", key="road") from None
            if not math.isfinite(waviness):
                raise InputError(f"road {name!r}: the waviness must be finite", key="road")
        return RoadName(name, "iso", parts[0].upper(), waviness)
    if Path(name).suffix.lower() == ".csv":
        return RoadName(name, "file", path=name)
    if Path(name).exists():
        raise InputError(f"road file {name!r}: a road file is a CSV named *.csv", key="road")
    raise _unknown(name)


def _unknown(name: str) -> InputError:
    return InputError(f"unknown road {name!r}; use {ROAD_NAMES_HELP}", key="road")


def road_from_name(text: str, speed: float, duration: float, road_step: float = 1e-3, seed: int = 0) -> Road:
    """``parse_road_name(text).build(speed, duration, road_step, seed)``."""
    return parse_road_name(text).build(speed, duration, road_step, seed)
