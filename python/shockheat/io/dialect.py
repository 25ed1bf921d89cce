"""How a text table separates its cells, found from its header line and first data row.

Accepted separators: ``,`` (the package's own format), ``;``, a tab, or runs of blanks (spaces
or tabs) when the header holds none of the three. The decimal mark is ``.``; a decimal comma
(``0,25``, as European exports write) is read when the separator is ``;``, a tab or blanks and
the data rows hold commas. A separator inside a double-quoted header cell does not count.

Detection never guesses between readings that would give different numbers: a header with two
separators that both fit the first data row, or data rows with both ``.`` and ``,`` in a
decimal-comma table (a thousands separator?), raise the caller's error type, naming the line and
saying what to change.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass

from ..errors import InputError

__all__ = ["COMMA", "Dialect", "detect_dialect", "is_number_row", "is_units_line", "split_header", "with_decimal"]

_SEPARATORS = ("\t", ";", ",")
_NAMES = {"\t": "tab", ";": "';'", ",": "','", None: "blanks"}
#: A header cell of a blank-separated table: a quoted cell, or a word with its unit in brackets.
_BLANK_HEADER_CELL = re.compile(r'"[^"]*"|\S+?(?:\s*[\[(][^\])]*[\])])?(?=\s|$)')


@dataclass(frozen=True)
class Dialect:
    """``separator``: ``","``, ``";"``, ``"\\t"``, or None for runs of blanks; ``decimal``: ``"."``
    or ``","``; ``trailing``: every line ends in one more separator (its empty cell dropped)."""

    separator: str | None = ","
    decimal: str = "."
    trailing: bool = False

    def describe(self) -> str:
        """The dialect in words, for messages (``"';' separated, decimal comma"``)."""
        mark = "decimal comma" if self.decimal == "," else "decimal point"
        return f"{_NAMES[self.separator]} separated, {mark}"

    def split(self, line: str) -> list[str]:
        """The cells of a data line, stripped (the trailing separator's empty cell dropped)."""
        if self.separator is None:
            return line.split()
        text = line.rstrip()
        if self.trailing and text.endswith(self.separator):
            text = text[: -len(self.separator)]
        return [cell.strip() for cell in text.split(self.separator)]


#: The package's own dialect.
COMMA = Dialect()


def _unquoted(line: str) -> str:
    """``line`` with its double-quoted parts removed (their separators do not count)."""
    return re.sub(r'"[^"]*"', "", line)


def split_header(line: str, dialect: Dialect) -> tuple[str, ...]:
    """The header cells of ``line`` in ``dialect``: stripped, double quotes removed."""
    if dialect.separator is None:
        cells = [cell.strip('"') for cell in _BLANK_HEADER_CELL.findall(line)]
    else:
        cells = next(csv.reader([line], delimiter=dialect.separator, skipinitialspace=True), [])
        if dialect.trailing and cells and not cells[-1].strip():
            cells = cells[:-1]
    return tuple(cell.strip() for cell in cells) or ("",)


def _data_cells(line: str, separator: str) -> int:
    text = line.rstrip()
    return len((text[:-1] if text.endswith(separator) else text).split(separator))


def detect_dialect(header: str, first_row: str | None, error: type[InputError], source: str, line: int) -> Dialect:
    """The dialect of a table whose header line (number ``line``) is ``header`` and whose first
    data row is ``first_row`` (None: no data row). Raises ``error`` where two separators both fit."""
    plain = _unquoted(header)
    present = [s for s in _SEPARATORS if s in plain]
    if not present:
        blank = len(_BLANK_HEADER_CELL.findall(header))
        fits = first_row is not None and blank > 1 and len(first_row.split()) == blank
        return Dialect(None) if fits else COMMA
    if len(present) > 1 and first_row is not None:
        fitting = [s for s in present if _data_cells(first_row, s) == len(split_header(header, Dialect(s)))]
        if len(fitting) > 1:
            names = " and ".join(_NAMES[s] for s in fitting)
            raise error(
                f"the header holds both {names} and the first data row splits into as many cells by either: "
                "the separator is ambiguous; quote the header cells that contain the other character",
                source=source,
                line=line,
            )
        present = fitting or present
    separator = present[0]
    cells = next(csv.reader([header], delimiter=separator), [])
    return Dialect(separator, trailing=len(cells) > 1 and not cells[-1].strip())


def with_decimal(
    dialect: Dialect, rows: list[str], numbers: list[int], error: type[InputError], source: str
) -> Dialect:
    """``dialect`` with its decimal mark read from the data ``rows`` (line ``numbers``): a comma
    when the separator is not ``,`` and the rows hold commas; refused when they also hold points."""
    if dialect.separator == ",":
        return dialect
    comma = next((n for n, row in zip(numbers, rows) if "," in row), None)
    if comma is None:
        return dialect
    point = next((n for n, row in zip(numbers, rows) if "." in row), None)
    if point is not None:
        raise error(
            f"the rows hold both decimal commas (line {comma}) and points (line {point}) in a "
            f"{_NAMES[dialect.separator]} separated table: which is the decimal mark is ambiguous "
            "(a thousands separator?); export the numbers with one decimal mark and no thousands separator",
            source=source,
            line=point,
        )
    return Dialect(dialect.separator, ",", dialect.trailing)


def _cells_by_each_separator(line: str) -> list[list[str]]:
    """The cells of ``line`` split by each separator in turn (quotes and blanks stripped)."""
    out = [line.split()]
    for separator in _SEPARATORS:
        text = line.strip()
        text = text[:-1] if text.endswith(separator) else text
        out.append([cell.strip().strip('"').strip() for cell in text.split(separator)])
    return out


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def is_number_row(line: str) -> bool:
    """Whether ``line`` reads as a row of numbers by one of the separators (a decimal comma too)."""
    for cells in _cells_by_each_separator(line):
        if cells and all(_is_number(c) or _is_number(c.replace(",", ".")) for c in cells):
            return True
    return False


def is_units_line(line: str) -> bool:
    """Whether ``line`` is a row of units: by one of the separators, every cell a unit of the
    format (brackets allowed) or empty, and one at least not empty."""
    from .units import UNITS

    for cells in _cells_by_each_separator(line):
        units = [c.strip("[]() ") for c in cells]
        if any(units) and all(not u or u in UNITS for u in units):
            return True
    return False
