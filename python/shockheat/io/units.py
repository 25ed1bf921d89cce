"""Units of the text files shockheat reads: header cells ``name [unit]`` and their SI conversion.

Every column of a measurement or road-profile file is headed ``name [unit]``. A value v in an
accepted unit is converted to SI as ``factor * v + offset`` (the offset only for degC -> K).
"""

from __future__ import annotations

import re
from typing import NamedTuple

__all__ = ["HEADER_PATTERN", "SIUnit", "UNITS", "parse_header_cell"]


class SIUnit(NamedTuple):
    """An accepted unit: SI = ``factor`` * value + ``offset``, in the SI unit ``si``."""

    si: str
    factor: float
    offset: float = 0.0


#: Accepted units and their conversion to SI.
UNITS: dict[str, SIUnit] = {
    "s": SIUnit("s", 1.0), "ms": SIUnit("s", 1e-3),
    "m": SIUnit("m", 1.0), "km": SIUnit("m", 1e3), "cm": SIUnit("m", 1e-2), "mm": SIUnit("m", 1e-3),
    "um": SIUnit("m", 1e-6), "µm": SIUnit("m", 1e-6), "μm": SIUnit("m", 1e-6),
    "m/s": SIUnit("m/s", 1.0), "cm/s": SIUnit("m/s", 1e-2), "mm/s": SIUnit("m/s", 1e-3),
    "m/s^2": SIUnit("m/s^2", 1.0), "m/s2": SIUnit("m/s^2", 1.0), "g": SIUnit("m/s^2", 9.80665),
    "N": SIUnit("N", 1.0), "kN": SIUnit("N", 1e3),
    "K": SIUnit("K", 1.0), "degC": SIUnit("K", 1.0, 273.15),
    "W": SIUnit("W", 1.0), "J": SIUnit("J", 1.0), "-": SIUnit("-", 1.0),
    "A": SIUnit("A", 1.0), "mA": SIUnit("A", 1e-3), "V": SIUnit("V", 1.0), "mV": SIUnit("V", 1e-3),
    "Pa": SIUnit("Pa", 1.0), "kPa": SIUnit("Pa", 1e3), "bar": SIUnit("Pa", 1e5), "Hz": SIUnit("Hz", 1.0),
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
