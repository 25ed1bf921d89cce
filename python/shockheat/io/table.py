"""The one reader of numeric text tables: measurement files and road profiles both use it.

A table is UTF-8 text (a byte-order mark is allowed), comma separated, one header row, then
one row of numbers a line. Lines that are blank (also a trailing one) or whose first non-blank
character is ``#`` are skipped wherever they are; line numbers in messages count every line of
the file, from 1.

Reading is vectorised: all data rows are parsed at once by :func:`numpy.loadtxt` (the fast
path). Only when that fails, or a value is NaN/inf, does a second pass go cell by cell to name
the first offending line and column (the slow path), so a good file of 10^6 rows costs about
a second and a bad one a few more.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ..errors import (
    InputError,
    InputFileNotFoundError,
    MeasurementFileError,
    MeasurementFileNotFoundError,
    RoadProfileError,
    RoadProfileNotFoundError,
)

__all__ = ["NumericTable", "format_number", "read_numeric_table"]

FloatArray = NDArray[np.float64]

_NOT_FOUND: dict[type[InputError], type[InputFileNotFoundError]] = {
    MeasurementFileError: MeasurementFileNotFoundError,
    RoadProfileError: RoadProfileNotFoundError,
}


@dataclass(frozen=True)
class NumericTable:
    """A table read from a text file, numbers as written (no unit conversion).

    ``source``: the file path; ``header``: the header cells (stripped); ``header_line``: its
    1-based line number; ``data``: (rows, columns) array of finite floats; ``lines``: the
    1-based line number of each data row.
    """

    source: str
    header: tuple[str, ...]
    header_line: int
    data: FloatArray = field(repr=False)
    lines: NDArray[np.int64] = field(repr=False)

    def line_of(self, row: int) -> int:
        """Line number [1-based] of data row ``row`` [0-based]."""
        return int(self.lines[row])


def format_number(value: float) -> str:
    """A number as a message prints it: the shortest form that reads back to the same float."""
    return repr(float(value))


def _decode(path: str, error: type[InputError]) -> str:
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        missing = _NOT_FOUND.get(error, InputFileNotFoundError)
        raise missing("the file does not exist", source=path) from None
    except IsADirectoryError:
        raise error("is a directory, not a file", source=path) from None
    except OSError as exc:
        raise error(f"cannot be read ({exc.strerror})", source=path) from None
    if b"\x00" in raw[:65536]:
        raise error("is not a text file (it contains NUL bytes; binary data?)", source=path)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise error(
            f"is not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}); save it as UTF-8",
            source=path,
            line=line,
        ) from None


def _split_cells(line: str) -> list[str]:
    return line.split(",")


def read_numeric_table(path: str | os.PathLike[str], error: type[InputError] = InputError) -> NumericTable:
    """Read a numeric table; every problem raises ``error`` (a subclass of
    :class:`~shockheat.errors.InputError`) naming the file and, where it applies, line and column.

    A missing file raises the matching ``...NotFoundError`` (also a :class:`FileNotFoundError`);
    a binary or non-UTF-8 file, an empty file (no header), a row with another number of cells
    than the header, a cell that is not a finite number each raise ``error``. A header with no
    data rows gives a table of zero rows (the caller decides how many it needs).
    """
    source = os.fspath(path)
    text = _decode(source, error)
    all_lines = text.split("\n")
    kept = [
        (number, line.rstrip("\r"))
        for number, line in enumerate(all_lines, start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not kept:
        raise error("the file is empty (no header row)", source=source)
    header_line, header_text = kept[0]
    header = tuple(cell.strip() for cell in _split_cells(header_text))
    numbers = np.fromiter((number for number, _ in kept[1:]), dtype=np.int64, count=len(kept) - 1)
    rows = [line for _, line in kept[1:]]
    n_columns = len(header)
    if not rows:
        return NumericTable(source, header, header_line, np.empty((0, n_columns)), numbers)
    try:
        data = np.loadtxt(rows, delimiter=",", dtype=float, comments=None, ndmin=2)
        if data.shape[1] != n_columns:
            raise ValueError("column count")
    except ValueError:
        _locate_bad_cell(rows, numbers, header, source, error)
        raise error("cannot be read as a numeric table", source=source) from None  # pragma: no cover
    finite = np.isfinite(data)
    if not finite.all():
        row, column = np.argwhere(~finite)[0]
        cell = _split_cells(rows[row])[column]
        raise error(
            f"{cell.strip()!r} is not finite (NaN or inf) in column {header[column]!r}",
            source=source,
            line=int(numbers[row]),
            column=int(column) + 1,
        )
    return NumericTable(source, header, header_line, data, numbers)


def _locate_bad_cell(
    rows: list[str], numbers: NDArray[np.int64], header: tuple[str, ...], source: str, error: type[InputError]
) -> None:
    """The slow path: raise ``error`` at the first row with a wrong cell count or a bad cell."""
    for row, line in enumerate(rows):
        cells = _split_cells(line)
        where_line = int(numbers[row])
        if len(cells) != len(header):
            raise error(
                f"{len(cells)} cells, the header has {len(header)} ({', '.join(header)})",
                source=source,
                line=where_line,
            )
        for column, cell in enumerate(cells):
            try:
                float(cell)
            except ValueError:
                raise error(
                    f"{cell.strip()!r} is not a number (column {header[column]!r})",
                    source=source,
                    line=where_line,
                    column=column + 1,
                ) from None
