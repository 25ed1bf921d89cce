"""The document model of a report: what it says, independent of how it is rendered.

A :class:`Report` is a title, a plain-words summary (the first thing a reader sees), a list of
:class:`Section` objects whose blocks are paragraphs (``str``), :class:`Bullets`, :class:`Facts`,
:class:`Table` and :class:`Figure` objects, and the :class:`Facts` of how it was made
(:func:`~shockheat.report.provenance.made_with`). Every number shown in a table goes through
:meth:`Column.format_cell`, so a column reads the same on every row.

Mistakes in what is passed in (a row of the wrong length, an image that is not a PNG, a
highlighted row that does not exist) are :class:`~shockheat.errors.InputError` naming the table
or figure, raised when the object is made, never when it is rendered.
"""

from __future__ import annotations

import math
import numbers
import os
import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeAlias

from ..errors import InputError, InputFileNotFoundError

__all__ = ["Block", "Bullets", "Cell", "Column", "Facts", "Figure", "Report", "Section", "Table"]

#: A table cell: text, a number (formatted by its column), a yes/no, or nothing (shown as "–").
Cell: TypeAlias = str | float | int | bool | None

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@dataclass(frozen=True)
class Column:
    """A table column: ``name``, its ``unit`` (shown in the header as ``name [unit]``; ``None``
    for text columns) and the format spec of its numbers (``".4g"``, ``".1f"``, ``"d"``, ...;
    by default whole numbers in full and others to four significant digits)."""

    name: str
    unit: str | None = None
    number_format: str | None = None

    def __post_init__(self) -> None:
        if self.number_format is None:
            return
        for probe in (1.0, 1):
            try:
                format(probe, self.number_format)
                return
            except ValueError:
                pass
        raise InputError(f"{self.number_format!r} is not a number format (e.g. '.4g')", source=f"column '{self.name}'")

    @property
    def header(self) -> str:
        """The header text: ``name [unit]`` (or the name alone for a column without a unit)."""
        return f"{self.name} [{self.unit}]" if self.unit is not None else self.name

    def format_cell(self, value: Cell) -> str:
        """``value`` as shown: numbers by :attr:`number_format`, a non-finite number as "not a
        number" or "∞" in words, ``True``/``False`` as "yes"/"no", ``None`` as "–"."""
        if value is None:
            return "–"
        if isinstance(value, bool):
            return "yes" if value else "no"
        if isinstance(value, numbers.Integral):
            return format(int(value), self.number_format or "d")
        if isinstance(value, numbers.Real):
            number = float(value)
            if math.isnan(number):
                return "not a number"
            if math.isinf(number):
                return "∞" if number > 0 else "−∞"
            return format(number, self.number_format or ".4g")
        return str(value)

    def is_numeric(self, value: Cell) -> bool:
        """Whether ``value`` is shown as a number (right-aligned): any real number but a yes/no."""
        return isinstance(value, numbers.Real) and not isinstance(value, bool)


@dataclass(frozen=True)
class Bullets:
    """A bulleted list of short plain-words statements."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class Facts:
    """Key-value facts (a definition list): ``items`` maps a label to its text, units included."""

    items: Mapping[str, str]
    title: str | None = None


@dataclass(frozen=True)
class Table:
    """A table with a ``caption``, its ``columns`` and ``rows`` (one cell per column).

    ``highlight``: indices of rows to emphasise, for the reason ``highlight_label`` (e.g.
    ``"accepted"``); the renderer marks them in words as well as in colour.
    """

    caption: str
    columns: tuple[Column, ...]
    rows: tuple[tuple[Cell, ...], ...]
    highlight: frozenset[int] = frozenset()
    highlight_label: str = "highlighted"

    def __post_init__(self) -> None:
        for index, row in enumerate(self.rows):
            if len(row) != len(self.columns):
                raise InputError(
                    f"row {index + 1} has {len(row)} cells, the table has {len(self.columns)} columns",
                    source=f"table '{self.caption}'",
                )
        outside = sorted(i for i in self.highlight if not 0 <= i < len(self.rows))
        if outside:
            raise InputError(
                f"highlighted rows {outside} do not exist (the table has {len(self.rows)} rows)",
                source=f"table '{self.caption}'",
            )

    @classmethod
    def build(
        cls,
        caption: str,
        columns: Sequence[Column],
        rows: Sequence[Sequence[Cell]],
        *,
        highlight: Sequence[int] = (),
        highlight_label: str = "highlighted",
    ) -> Table:
        """A table from any sequences (lists are frozen into tuples)."""
        return cls(caption, tuple(columns), tuple(tuple(r) for r in rows), frozenset(highlight), highlight_label)


def png_size(data: bytes, name: str) -> tuple[int, int]:
    """Width and height [pixels] of the PNG image ``data`` (from its IHDR chunk); an
    :class:`~shockheat.errors.InputError` naming ``name`` when ``data`` is not a PNG."""
    if len(data) < 24 or not data.startswith(_PNG_SIGNATURE) or data[12:16] != b"IHDR":
        raise InputError("is not a PNG image (the report embeds PNG images only)", source=name)
    width, height = struct.unpack(">II", data[16:24])
    if width == 0 or height == 0:
        raise InputError(f"is a PNG image of {width} x {height} pixels (empty)", source=name)
    return int(width), int(height)


@dataclass(frozen=True)
class Figure:
    """A PNG image with its ``alt`` text (what it shows, in words, for a reader who cannot see it)
    and its ``caption``; ``name`` identifies it in messages (a file name or a key)."""

    image: bytes
    alt: str
    caption: str
    name: str = "figure"
    size: tuple[int, int] = field(init=False)

    def __post_init__(self) -> None:
        if not self.alt.strip():
            raise InputError("has no alt text (say in words what the figure shows)", source=self.name)
        object.__setattr__(self, "size", png_size(self.image, self.name))

    @classmethod
    def load(cls, image: str | os.PathLike[str] | bytes, *, alt: str, caption: str, name: str | None = None) -> Figure:
        """A figure from a PNG file's path or its bytes; a missing or unreadable file is an
        :class:`~shockheat.errors.InputError` naming it (and ``name``, the figure's key)."""
        if isinstance(image, bytes):
            return cls(image, alt, caption, name or "figure")
        path = Path(image)
        label = f"{path} (figure '{name}')" if name else str(path)
        try:
            data = path.read_bytes()
        except FileNotFoundError:
            raise InputFileNotFoundError("no such figure file", source=label) from None
        except OSError as err:
            raise InputError(
                f"cannot read the figure file ({err.strerror or type(err).__name__})", source=label
            ) from None
        return cls(data, alt, caption, label)


#: A block of a section.
Block: TypeAlias = str | Bullets | Facts | Table | Figure


@dataclass(frozen=True)
class Section:
    """A titled part of a report: its blocks in reading order (a ``str`` is a paragraph)."""

    title: str
    blocks: tuple[Block, ...] = ()


@dataclass(frozen=True)
class Report:
    """A whole report: ``title``; ``summary``, the verdict in plain words (paragraphs, shown first);
    the ``sections``; and ``provenance``, the facts of how it was made (model, files, software
    versions, date)."""

    title: str
    summary: tuple[str | Bullets, ...]
    sections: tuple[Section, ...]
    provenance: Facts
