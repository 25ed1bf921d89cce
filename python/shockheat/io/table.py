"""The one reader of numeric text tables: measurement files and road profiles both use it.

A table is UTF-8 text (a byte-order mark is allowed; gzip-compressed when the file name ends in
``.gz``; ``\n``, ``\r\n`` or ``\r`` line ends), one header row, then one row of numbers a line,
the cells separated by ``,``, ``;``, a tab or blanks, with a decimal point or (not with ``,``) a
decimal comma (:mod:`shockheat.io.dialect` finds which from the header and the rows). A row
right below the header whose cells are all text is a row of units (``s;mm;kN``), as rig software
writes one; lines of text above the header (a logger's preamble) are skipped: the header is the
line above the first row of numbers (above its row of units). Lines that are blank (also a
trailing one) or whose first non-blank character is ``#`` are skipped wherever they are; line
numbers in messages count every line of the file, from 1.

Reading is vectorised. The fast path (comma separated files): the rows below the header are read
in one pass by the compiled core (``shockheat._core.parse_number_rows``: in place, the GIL
released, each cell by ``std::from_chars``, which rounds as Python's and NumPy's readers do, so
the numbers are the same to the bit) wherever they are plain rows of finite numbers with the
header's cell count. Anything else goes the general way: comment and blank lines are found by
substring search (only when there are some are the rows filtered line by line), and all rows are
parsed by one call of :func:`numpy.loadtxt` (its C reader). Only when that fails does a second
pass go cell by cell to name the first offending line and column (the slow path). NaN/inf cells
are found by one vectorised test and named the same way.
"""

from __future__ import annotations

import gzip
import os
import warnings
import zlib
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
from .dialect import COMMA, Dialect, detect_dialect, is_number_row, is_units_line, split_header, with_decimal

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
    1-based line number of each data row; ``dialect``: its separator and decimal mark; ``units``:
    the cells of a row of units right below the header (``s;mm;kN``), or None.
    """

    source: str
    header: tuple[str, ...]
    header_line: int
    data: FloatArray = field(repr=False)
    lines: NDArray[np.int64] = field(repr=False)
    dialect: Dialect = COMMA
    units: tuple[str, ...] | None = None

    def line_of(self, row: int) -> int:
        """Line number [1-based] of data row ``row`` [0-based]."""
        return int(self.lines[row])


def format_number(value: float) -> str:
    """A number as a message prints it: plain, up to 9 significant digits (``0.286``, not
    ``np.float64(0.28600000000000003)``)."""
    return f"{float(value):.9g}"


def _decode(path: str, error: type[InputError]) -> str:
    """The text of ``path``: UTF-8 (a BOM dropped), gzip-decompressed when the name ends in
    ``.gz``; missing, binary, truncated or undecodable files refused."""
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        missing = _NOT_FOUND.get(error, InputFileNotFoundError)
        raise missing("the file does not exist", source=path) from None
    except IsADirectoryError:
        raise error("is a directory, not a file", source=path) from None
    except OSError as exc:
        raise error(f"cannot be read ({exc.strerror})", source=path) from None
    if path.lower().endswith(".gz"):
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError, zlib.error) as exc:
            raise error(f"is not a complete gzip file ({exc})", source=path) from None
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


def _is_skipped(line: str) -> bool:
    stripped = line.strip()
    return not stripped or stripped.startswith("#")


def read_numeric_table(path: str | os.PathLike[str], error: type[InputError] = InputError) -> NumericTable:
    """Read a numeric table; every problem raises ``error`` (a subclass of
    :class:`~shockheat.errors.InputError`) naming the file and, where it applies, line and column.

    The separator and decimal mark are found from the header line and the rows
    (:mod:`shockheat.io.dialect`); double quotes around a cell are dropped. A missing file raises
    the matching ``...NotFoundError`` (also a :class:`FileNotFoundError`); a binary or non-UTF-8
    file, an empty file (no header), an ambiguous separator or decimal mark, a row with another
    number of cells than the header, a cell that is not a finite number each raise ``error``. A
    header with no data rows gives a table of zero rows (the caller decides how many it needs).
    """
    source = os.fspath(path)
    text = _decode(source, error)
    carriage_returns = "\r" in text
    # numpy's reader may read a plain file itself, past the header (faster than from our lines)
    direct = not source.lower().endswith(".gz") and not carriage_returns
    if carriage_returns:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    header_line, start = 0, 0
    while True:
        if start >= len(text):
            raise error("the file is empty (no header row)", source=source)
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        header_line += 1
        if not _is_skipped(text[start:end]):
            break
        start = end + 1
    start, end, header_line = _past_preamble(text, start, header_line)
    first = _first_row(text, end + 1)
    dialect = detect_dialect(
        text[start:end], None if first is None else text[first[0] : first[1]], error, source, header_line
    )
    header = split_header(text[start:end], dialect)
    units = None
    if first is not None and _is_units_row(text[first[0] : first[1]], len(header), dialect):
        units = split_header(text[first[0] : first[1]], dialect)
        text = text[: first[0]] + text[first[1] :]  # a blank line now: the line numbers stay
    empty = NumericTable(
        source, header, header_line, np.empty((0, len(header))), np.empty(0, dtype=np.int64), dialect, units
    )
    plain = None
    if dialect == COMMA:
        columns = _parse_plain(text, end + 1, len(header))
        if columns is not None:  # (columns, rows): the table is its transpose, each column contiguous
            rows = np.arange(header_line + 1, header_line + 1 + columns.shape[1], dtype=np.int64)
            return NumericTable(source, header, header_line, columns.T, rows, dialect, units)
    body = text[end + 1 :].rstrip(" \t\n")
    if not body:
        return empty
    if dialect == COMMA:  # no comment or blank line among the rows: the common case
        plain = _parse_fast(body, len(header), ",", source, header_line) if direct else None
        plain = _parse_fast(body, len(header), ",") if plain is None else plain
    if plain is not None:
        data = plain
        numbers = header_line + 1 + np.arange(data.shape[0], dtype=np.int64)
        lines = body.split("\n")
    else:
        kept = [(n, line) for n, line in enumerate(body.split("\n"), start=header_line + 1) if not _is_skipped(line)]
        if not kept:  # only comments and blank (or whitespace-only) lines below the header
            return empty
        numbers = np.fromiter((n for n, _ in kept), dtype=np.int64, count=len(kept))
        lines = [line for _, line in kept]
        dialect = with_decimal(dialect, lines, [n for n, _ in kept], error, source)
        lines = [_prepared(line, dialect) for line in lines]
        parsed = _parse_fast("\n".join(lines), len(header), dialect.separator)
        data = parsed if parsed is not None else _parse_slow(lines, numbers, header, dialect, source, error)
    finite = np.isfinite(data)
    if not finite.all():
        row, column = (int(i) for i in np.argwhere(~finite)[0])
        cell = dialect.split(lines[row])[column]
        raise error(
            f"{cell!r} is not finite (NaN or inf) in column {header[column]!r}",
            source=source,
            line=int(numbers[row]),
            column=column + 1,
        )
    return NumericTable(source, header, header_line, data, numbers, dialect, units)


def _first_row(text: str, start: int) -> tuple[int, int] | None:
    """Start and end of the first line of ``text[start:]`` that is not blank or a comment, or None."""
    while start < len(text):
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        if not _is_skipped(text[start:end]):
            return start, end
        start = end + 1
    return None


def _past_preamble(text: str, start: int, line: int) -> tuple[int, int, int]:
    """Start, end and number of the header line, from the first line that is not blank or a
    comment (at ``start``, number ``line``): that one, or, when lines of text precede the header
    (a logger's ``Date: ...``, ``Sample rate: ...``), the line right above the first row of
    numbers (two above when the line between is a row of units). Looked for in the first 64 lines."""
    found: list[tuple[int, int, int]] = []
    while start < len(text) and len(found) < 64:
        end = text.find("\n", start)
        end = len(text) if end < 0 else end
        if not _is_skipped(text[start:end]):
            found.append((start, end, line))
            if is_number_row(text[start:end]):
                break
        start, line = end + 1, line + 1
    numbers = len(found) - 1
    if numbers < 2 or not is_number_row(text[found[numbers][0] : found[numbers][1]]):
        return found[0]
    above = found[numbers - 1]
    units_between = is_units_line(text[above[0] : above[1]])
    return found[numbers - 2] if units_between else above


def _is_units_row(line: str, n_columns: int, dialect: Dialect) -> bool:
    """Whether ``line``, the first below the header, is a row of units (``s;mm;kN``): the header's
    cell count, and no cell a number."""
    cells = split_header(line, dialect)
    if len(cells) != n_columns or not any(cells):
        return False
    for cell in cells:
        try:
            float(cell.replace(",", "."))
        except ValueError:
            continue
        return False
    return True


def _prepared(line: str, dialect: Dialect) -> str:
    """A data line as numpy's reader takes it: quotes and a trailing separator dropped, a decimal
    comma made a point (the line's cells unchanged otherwise)."""
    if dialect.trailing:
        line = line.rstrip()
        line = line[:-1] if dialect.separator is not None and line.endswith(dialect.separator) else line
    if '"' in line:
        line = line.replace('"', "")
    return line.replace(",", ".") if dialect.decimal == "," else line


def _parse_plain(text: str, start: int, n_columns: int) -> FloatArray | None:
    """``text[start:]`` as a (columns, rows) array when it is plain rows of ``n_columns`` finite
    numbers (trailing blanks and line ends aside), by the compiled core; None otherwise, or
    without the core."""
    try:
        from .. import _core
    except ImportError:  # pragma: no cover - only without a built extension
        return None
    columns: FloatArray | None = _core.parse_number_rows(text, start, n_columns, threads=1)
    return columns


def _parse_fast(
    body: str, n_columns: int, separator: str | None, file: str | None = None, skip: int = 0
) -> FloatArray | None:
    """All rows at once, or None when a row is a comment or blank, or is not ``n_columns``
    numbers (then the caller filters the rows, or the slow path finds the bad cell). Comment
    and empty lines are found by substring search (whitespace-only lines make the parse fail
    and are filtered then); the rows are parsed by
    :func:`numpy.loadtxt` (its C reader), which refuses any row with another cell count: from
    ``body``'s lines, or (``file``: the file ``body`` was read from, uncompressed, with ``\n``
    line ends) from the file itself after its first ``skip`` lines, where it must find exactly
    ``body``'s rows. ``separator``: the cells' separator, None for runs of blanks."""
    if not body or body[0] == "\n" or "#" in body or "\n\n" in body:
        return None
    n_rows = body.count("\n") + 1
    rows = file if file is not None else body.split("\n")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # e.g. numpy's warning on an empty row
        try:
            data = np.loadtxt(
                rows, delimiter=separator, dtype=float, comments=None, ndmin=2, skiprows=skip, encoding="utf-8"
            )
        except (ValueError, UserWarning, OSError):
            return None
    if data.shape != (n_rows, n_columns):
        return None
    return np.asarray(data, dtype=np.float64)


def _parse_slow(
    lines: list[str],
    numbers: NDArray[np.int64],
    header: tuple[str, ...],
    dialect: Dialect,
    source: str,
    error: type[InputError],
) -> FloatArray:
    """Cell by cell: raise ``error`` at the first row with a wrong cell count or a bad cell; the
    rows when every cell reads (cells the fast path refuses but Python's float accepts)."""
    data = np.empty((numbers.size, len(header)))
    hint = f"; the table was read as {dialect.describe()} (from its header line)"
    for row, line in enumerate(lines):
        cells = dialect.split(line)
        if len(cells) != len(header):
            raise error(
                f"{len(cells)} cells, the header has {len(header)} ({', '.join(header)}){hint}",
                source=source,
                line=int(numbers[row]),
            )
        for column, cell in enumerate(cells):
            try:
                data[row, column] = float(cell)
            except ValueError:
                other = any(s in cell.strip() for s in ("\t", ";", ",", " ") if s != dialect.separator)
                raise error(
                    f"{cell!r} is not a number (column {header[column]!r}){hint if other else ''}",
                    source=source,
                    line=int(numbers[row]),
                    column=column + 1,
                ) from None
    return data
