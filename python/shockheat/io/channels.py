"""Which column of a measurement file is which channel: the header's names, and a user's mapping.

A column becomes a channel in this order:

1. a mapping ``{channel: column}`` names it (``--channel dz=Displacement``, or the sidecar's
   ``"channels"``); ``column`` is the column's name as written (``Displacement``), its whole
   header cell (``Displacement [mm]``) or its 1-based number (``2``), and may end in ``:UNIT``
   to state the unit of a column whose header has none, or to override it (``force_N:kN``);
2. the time ``t``, when not mapped, is the one column named ``t`` or ``time`` (any case);
3. a column named as a channel of the format (``dz``, ``F_sh``, ...) is that channel;
4. every other column is an auxiliary channel under its name made an identifier
   (``Body acc.`` -> ``Body_acc``).

A channel of the format, and ``t``, need a unit (from the header or the mapping); an auxiliary
column may have none. Every problem raises :class:`~shockheat.errors.MeasurementFileError`
naming the file, the header line and column, or the mapping's key, and saying what to write.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ..errors import MeasurementFileError
from .units import UNITS, split_header_cell, units_of

__all__ = ["CHANNELS", "FileColumn", "assign_channels", "describe_columns", "identifier", "missing_channel_message"]

#: Channels of the format with their SI unit (other channels are allowed, in any unit).
CHANNELS: dict[str, str] = {
    "zr": "m", "z1": "m", "z2": "m", "a1": "m/s^2", "a2": "m/s^2", "dz": "m", "dv": "m/s",
    "F_sh": "N", "F_t": "N", "T_sh": "K",
}  # fmt: skip
#: Names the time column has without a mapping (compared case-insensitively).
TIME_NAMES = ("t", "time")


@dataclass(frozen=True)
class FileColumn:
    """One column of a measurement file: its 1-based ``number``, its header ``cell`` and the
    ``name`` and ``unit`` read from it (``unit`` None where neither the header nor the mapping
    states one), and the ``channel`` it became."""

    number: int
    cell: str
    name: str
    unit: str | None
    channel: str

    def describe(self) -> str:
        """``2 'Displacement' [mm] -> dz`` (the arrow only where the channel is not the name)."""
        unit = f" [{self.unit}]" if self.unit is not None else " (no unit)"
        arrow = f" -> {self.channel}" if self.channel != self.name else ""
        return f"{self.number} {self.name!r}{unit}{arrow}"


def describe_columns(columns: Sequence[FileColumn]) -> str:
    """The columns in one line, for messages."""
    return "; ".join(c.describe() for c in columns)


def identifier(name: str, number: int) -> str:
    """``name`` made a channel name: runs of other characters become ``_`` (``Body acc.`` ->
    ``Body_acc``); ``column_<number>`` when nothing is left."""
    text = re.sub(r"[^A-Za-z0-9_]+", "_", name).strip("_")
    if not text:
        return f"column_{number}"
    return f"c_{text}" if text[0].isdigit() else text


def _find_column(spec: str, columns: Sequence[tuple[str, str]]) -> list[int]:
    """0-based indices of the columns ``spec`` names: by 1-based number, else by whole cell or
    name as written, else case-insensitively (empty: none)."""
    if spec.isdigit():
        number = int(spec)
        return [number - 1] if 1 <= number <= len(columns) else []
    for fold in (False, True):
        key = spec.casefold() if fold else spec
        hits = [
            i
            for i, (cell, name) in enumerate(columns)
            if key in ((cell.casefold(), name.casefold()) if fold else (cell, name))
        ]
        if hits:
            return hits
    return []


def _mapped(
    mapping: Mapping[str, str],
    cells: Sequence[tuple[str, str]],
    listing: str,
    origins: Mapping[str, str],
    source: str,
    line: int,
) -> tuple[dict[int, str], dict[int, str]]:
    """The channel of each mapped column and the unit a ``:UNIT`` suffix states, by 0-based index."""
    channel_of: dict[int, str] = {}
    unit_of: dict[int, str] = {}
    for channel, spec in mapping.items():
        where = origins.get(channel, "the channel mapping")
        hits, unit = _find_column(spec, cells), None
        if not hits and ":" in spec:
            column_text, _, unit = spec.rpartition(":")
            hits, unit = _find_column(column_text.strip(), cells), unit.strip()
        if len(hits) != 1:
            found = (
                f"several columns are named so ({', '.join(str(i + 1) for i in hits)}): give its number"
                if hits
                else "the file has no such column"
            )
            raise MeasurementFileError(
                f"{where} {channel}={spec}: {found}; its columns are {listing}", source=source, line=line, key=channel
            )
        index = hits[0]
        if index in channel_of:
            raise MeasurementFileError(
                f"{where} maps column {index + 1} {cells[index][1]!r} to both {channel_of[index]} and {channel}",
                source=source, line=line, column=index + 1, key=channel,
            )  # fmt: skip
        if unit is not None:
            if unit not in UNITS:
                raise MeasurementFileError(
                    f"{where} {channel}={spec}: unknown unit {unit!r}; known: {', '.join(UNITS)}",
                    source=source, key=channel,
                )  # fmt: skip
            unit_of[index] = unit
        channel_of[index] = channel
    return channel_of, unit_of


def assign_channels(
    header: Sequence[str],
    mapping: Mapping[str, str],
    source: str,
    line: int,
    origins: Mapping[str, str] | None = None,
    row_units: Sequence[str] | None = None,
) -> list[FileColumn]:
    """The :class:`FileColumn` of each header cell (see the module's rules). ``mapping``: channel
    -> column text; ``origins``: where each mapping entry came from (``--channel``, the sidecar),
    for messages; ``row_units``: the cells of a row of units below the header (line ``line + 1``
    or later), which state the units the header cells do not. Raises
    :class:`~shockheat.errors.MeasurementFileError`."""
    origins = origins or {}
    parsed = [(cell, *split_header_cell(cell)) for cell in header]
    if row_units is not None:
        parsed = [_with_row_unit(p, u, i, source, line) for i, (p, u) in enumerate(zip(parsed, row_units), start=1)]
    cells = [(cell, name) for cell, name, _ in parsed]
    listing = "; ".join(f"{i} {name!r}" + (f" [{unit}]" if unit else "") for i, (_, name, unit) in enumerate(parsed, 1))
    channel_of, stated = _mapped(mapping, cells, listing, origins, source, line)
    unit_of: dict[int, str | None] = {i: stated.get(i, unit) for i, (_, _, unit) in enumerate(parsed)}
    if "t" not in mapping:
        times = [i for i, (_, name, _) in enumerate(parsed) if i not in channel_of and name.casefold() in TIME_NAMES]
        if len(times) > 1:
            named = " and ".join(f"{i + 1} {cells[i][1]!r}" for i in times)
            raise MeasurementFileError(
                f"columns {named} could each be the time; name it: --channel t={cells[times[0]][1]}",
                source=source, line=line, column=times[1] + 1, key="t",
            )  # fmt: skip
        if times:
            channel_of[times[0]] = "t"
    used = set(channel_of.values())
    for i, (_, name, _) in enumerate(parsed):
        if i in channel_of:
            continue
        channel = name if name in CHANNELS else identifier(name, i + 1)
        if channel in used:
            first = next(j for j, c in channel_of.items() if c == channel)
            raise MeasurementFileError(
                f"column {i + 1} {name!r} and column {first + 1} {cells[first][1]!r} are both channel {channel}; "
                f"map one of them to another name, e.g. --channel {channel}_2={i + 1}",
                source=source, line=line, column=i + 1, key=channel,
            )  # fmt: skip
        channel_of[i] = channel
        used.add(channel)
    if "t" not in used:
        raise MeasurementFileError(
            f"no time column: no column is named {' or '.join(TIME_NAMES)} (any case), and none is mapped to t; "
            f"the file's columns are {listing}; name the time column, e.g. --channel t={cells[0][1]}"
            + ("" if parsed[0][2] else ":s"),
            source=source, line=line, key="t",
        )  # fmt: skip
    columns = [FileColumn(i + 1, cell, name, unit_of[i], channel_of[i]) for i, (cell, name, _) in enumerate(parsed)]
    _require_units(columns, mapping, source, line)
    return columns


def _require_units(columns: Sequence[FileColumn], mapping: Mapping[str, str], source: str, line: int) -> None:
    """Refuse a time or format channel without a unit, naming every such column and the options
    that state their units."""
    unitless = [c for c in columns if c.unit is None and (c.channel == "t" or c.channel in CHANNELS)]
    if unitless:
        missing = unitless[0]
        si = "s" if missing.channel == "t" else CHANNELS[missing.channel]
        options = " ".join(
            f"--channel {c.channel}={_column_text(c, mapping)}:{'s' if c.channel == 't' else CHANNELS[c.channel]}"
            for c in unitless
        )
        others = f" (and {len(unitless) - 1} more column(s) without one)" if len(unitless) > 1 else ""
        raise MeasurementFileError(
            f"column {missing.number} {missing.name!r} is channel {missing.channel} but its header states no unit{others}; "
            f"state it: --channel {missing.channel}={_column_text(missing, mapping)}:UNIT with UNIT one of "
            f"{', '.join(units_of(si))}; in SI units that is {options}",
            source=source, line=line, column=missing.number, key=missing.channel,
        )  # fmt: skip


def _with_row_unit(
    parsed: tuple[str, str, str | None], row_unit: str, number: int, source: str, line: int
) -> tuple[str, str, str | None]:
    """A header cell's (cell, name, unit) with the unit of the row of units (brackets dropped)."""
    cell, name, unit = parsed
    text = row_unit.strip().strip("[]()").strip()
    if not text:
        return parsed
    if unit is not None and unit != text:
        raise MeasurementFileError(
            f"column {number} {name!r}: the header says [{unit}], the row of units below it {row_unit!r}",
            source=source, line=line, column=number,
        )  # fmt: skip
    return cell, name, text


def _column_text(column: FileColumn, mapping: Mapping[str, str]) -> str:
    """How a ``--channel`` option names ``column``: as the mapping did (its unit suffix dropped)."""
    spec = mapping.get(column.channel)
    if spec is None:
        return column.name if " " not in column.name else f'"{column.name}"'
    return spec.rpartition(":")[0] if ":" in spec and spec.rpartition(":")[2].strip() in UNITS else spec


def missing_channel_message(lead: str, needed: Mapping[str, str], columns: Sequence[FileColumn]) -> str:
    """``lead`` (why the channels are wanted), what each channel of ``needed`` (channel -> what
    it holds) is and its units, the file's columns, and the ``--channel`` options that map them:
    each to a column in a unit of the channel's SI unit, else to any column that is no channel of
    the format, a column suggested once."""
    free = [c for c in columns if c.channel != "t" and c.channel not in CHANNELS]
    said, options, sidecar = [], [], []
    for channel, what in needed.items():
        si = CHANNELS[channel]
        fitting = [c for c in free if c.unit in UNITS and UNITS[c.unit].si == si] or free
        name = fitting[0].name if fitting else "COLUMN"
        free = [c for c in free if c.name != name]
        said.append(f"{channel} is {what}, in a unit of {si} ({', '.join(units_of(si))})")
        options.append(f"--channel {channel}={chr(34) + name + chr(34) if ' ' in name else name}")
        sidecar.append(f'"{channel}": "{name}"')
    return (
        f"{lead}; {'; '.join(said)}; the file's columns are {describe_columns(columns)}; name the column that "
        f'holds {" and ".join(needed)}, e.g. {" ".join(options)} (or in the sidecar: "channels": {{{", ".join(sidecar)}}})'
    )
