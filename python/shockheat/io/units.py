"""Units of the text files shockheat reads: header cells and their SI conversion.

The package writes every column headed ``name [unit]``; a road profile must be. A measurement
from a rig may also write ``name (unit)``, ``name/unit``, ``name in unit`` or ``name_unit``
(:func:`split_header_cell`; the last three only with a unit of :data:`UNITS`), or no unit at all.
A value v in an accepted unit is converted to SI as ``factor * v + offset`` (the offset only for
degC -> K).
"""

from __future__ import annotations

import re
from typing import NamedTuple

__all__ = ["HEADER_PATTERN", "SIUnit", "UNITS", "parse_header_cell", "split_header_cell", "units_of"]


class SIUnit(NamedTuple):
    """An accepted unit: SI = ``factor`` * value + ``offset``, in the SI unit ``si``."""

    si: str
    factor: float
    offset: float = 0.0


#: Accepted units and their conversion to SI.
UNITS: dict[str, SIUnit] = {
    "s": SIUnit("s", 1.0), "sec": SIUnit("s", 1.0), "ms": SIUnit("s", 1e-3),
    "us": SIUnit("s", 1e-6), "µs": SIUnit("s", 1e-6), "μs": SIUnit("s", 1e-6),
    "m": SIUnit("m", 1.0), "km": SIUnit("m", 1e3), "cm": SIUnit("m", 1e-2), "mm": SIUnit("m", 1e-3),
    "in": SIUnit("m", 0.0254), "um": SIUnit("m", 1e-6), "µm": SIUnit("m", 1e-6), "μm": SIUnit("m", 1e-6),
    "m/s": SIUnit("m/s", 1.0), "cm/s": SIUnit("m/s", 1e-2), "mm/s": SIUnit("m/s", 1e-3), "in/s": SIUnit("m/s", 0.0254),
    "m/s^2": SIUnit("m/s^2", 1.0), "m/s2": SIUnit("m/s^2", 1.0), "m/s²": SIUnit("m/s^2", 1.0),
    "mm/s^2": SIUnit("m/s^2", 1e-3), "g": SIUnit("m/s^2", 9.80665),
    "N": SIUnit("N", 1.0), "kN": SIUnit("N", 1e3), "lbf": SIUnit("N", 4.4482216152605),
    "K": SIUnit("K", 1.0), "degC": SIUnit("K", 1.0, 273.15),
    "°C": SIUnit("K", 1.0, 273.15), "deg C": SIUnit("K", 1.0, 273.15), "℃": SIUnit("K", 1.0, 273.15),
    "degF": SIUnit("K", 5 / 9, 273.15 - 32 * 5 / 9), "°F": SIUnit("K", 5 / 9, 273.15 - 32 * 5 / 9),
    "km/h": SIUnit("m/s", 1 / 3.6), "kW": SIUnit("W", 1e3),
    "W": SIUnit("W", 1.0), "J": SIUnit("J", 1.0), "-": SIUnit("-", 1.0),
    "A": SIUnit("A", 1.0), "mA": SIUnit("A", 1e-3), "V": SIUnit("V", 1.0), "mV": SIUnit("V", 1e-3),
    "Pa": SIUnit("Pa", 1.0), "kPa": SIUnit("Pa", 1e3), "MPa": SIUnit("Pa", 1e6), "bar": SIUnit("Pa", 1e5), "Hz": SIUnit("Hz", 1.0),
}  # fmt: skip

#: A header cell: an identifier, then its unit in square brackets.
HEADER_PATTERN = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\[\s*([^\]]*?)\s*\]\s*$")


def parse_header_cell(cell: str) -> tuple[str, str] | None:
    """``(name, unit)`` of a header cell ``name [unit]`` (surrounding double quotes allowed), or
    None when the cell does not have that form. The unit is not checked here."""
    text = cell.strip()
    if len(text) >= 2 and text[0] == text[-1] == '"':
        text = text[1:-1]
    match = HEADER_PATTERN.match(text)
    if match is None:
        return None
    return match.group(1), match.group(2)


_BRACKETED = re.compile(r"^(.*?)\s*(?:\[\s*([^\]]*?)\s*\]|\(\s*([^)]*?)\s*\))$")


def split_header_cell(cell: str) -> tuple[str, str | None]:
    """``(name, unit)`` of a measurement file's header cell, the unit None where the cell states
    none; surrounding double quotes dropped. ``name [unit]`` and ``name (unit)`` give whatever
    the brackets hold (checked by the caller); ``name/unit``, ``name in unit`` and ``name_unit``
    only a unit of :data:`UNITS` (``Force/kN``, ``Kraft in N``, ``stroke_mm``; ``dz/dt`` is a
    name). The name is as written, stripped."""
    text = cell.strip()
    if len(text) >= 2 and text[0] == text[-1] == '"':
        text = text[1:-1].strip()
    match = _BRACKETED.match(text)
    if match is not None and match.group(1):
        unit = match.group(2) if match.group(2) is not None else match.group(3)
        return match.group(1).strip(), unit
    for marker in ("/", " in ", "_"):
        head, sep, tail = text.partition(marker)
        while sep:
            if head.strip() and tail.strip() in UNITS:
                return head.strip(), tail.strip()
            more, sep, tail = tail.partition(marker)
            head = head + marker + more
    return text, None


def units_of(si: str) -> list[str]:
    """The accepted units whose SI unit is ``si`` (``"m"``: m, km, cm, mm, ...)."""
    return [name for name, unit in UNITS.items() if unit.si == si]
