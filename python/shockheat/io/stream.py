"""Measurement files written block by block: a long run streams its samples to disk.

:class:`MeasurementWriter` writes the measurement format (see :mod:`~shockheat.io.measurement`)
one block of consecutive samples at a time, so the whole record is never held in memory. The
format follows the path: ``.csv`` plain text, ``.csv.gz`` the same text gzip-compressed, and
``.parquet`` an Apache Parquet table (columns ``name [unit]``, needs the optional ``pyarrow``).
The file and its sidecar are written to temporary names beside the target and renamed only by
:meth:`MeasurementWriter.commit`, so an interrupted run leaves no partial file.

The bytes written do not depend on how the samples are cut into blocks: every row is formatted
alone (17 significant digits, read back bit for bit), gzip compresses the one text stream
(no flushes, no time stamp), and Parquet row groups hold a fixed number of rows.
"""

from __future__ import annotations

import contextlib
import gzip
import importlib
import io
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, BinaryIO

import numpy as np

from ..errors import MeasurementFileError, OutputPathError
from .measurement import sidecar_path, validate_sidecar
from .output import replace_all, temporary_beside
from .units import UNITS

__all__ = ["FORMATS", "PARQUET_ROW_GROUP", "MeasurementWriter", "file_format"]

#: File formats by the end of the path's name.
FORMATS = {".csv": "csv", ".csv.gz": "csv.gz", ".parquet": "parquet"}
#: Rows of one Parquet row group (fixed, so the file does not depend on the blocks written).
PARQUET_ROW_GROUP = 65_536


def file_format(path: str | os.PathLike[str]) -> str:
    """``"csv"``, ``"csv.gz"`` or ``"parquet"`` from the name of ``path``; anything else refused."""
    name = Path(path).name.lower()
    for ending in (".csv.gz", ".csv", ".parquet"):
        if name.endswith(ending):
            return FORMATS[ending]
    raise MeasurementFileError(
        f"unknown data file type; a measurement is written as {', '.join(FORMATS)}", source=os.fspath(path)
    )


class MeasurementWriter:
    """Write a measurement block by block; ``commit()`` puts file and sidecar in place.

    ``channels``: the channel names in column order (after ``t``); ``units``: the SI unit of each;
    ``metadata``: the sidecar's content (None: no sidecar; an old sidecar at the target is then
    removed on commit); ``every``: keep every ``every``-th sample (of the sample numbers passed to
    :meth:`write`, counted from 0). Use as a context manager: leaving it without ``commit()``
    (an error, Ctrl-C) removes the temporary files.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        channels: Sequence[str],
        units: Mapping[str, str],
        metadata: Mapping[str, Any] | None = None,
        every: int = 1,
    ) -> None:
        self.path = Path(path)
        self.format = file_format(self.path)
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise MeasurementFileError(f"every must be an integer >= 1, got {every!r}", source=str(self.path))
        self.every = every
        self.channels = list(channels)
        self.header = ["t [s]"] + [_header_cell(name, units, str(self.path)) for name in self.channels]
        self._sidecar = sidecar_path(self.path)
        self._meta = validate_sidecar(dict(metadata), str(self._sidecar)) if metadata else None
        self.rows = 0  # rows written so far
        self._next = 0  # the sample number the next block must start at
        self._temporaries: list[Path] = []
        self._parquet_buffer: list[np.ndarray] = []
        self._parquet: Any = None
        self._pa: Any = None
        if self.format == "parquet":
            try:
                pa = importlib.import_module("pyarrow")
                pq = importlib.import_module("pyarrow.parquet")
            except ImportError:
                raise OutputPathError(
                    f"{self.path}: writing Parquet needs the optional package pyarrow "
                    "(pip install 'shockheat[parquet]'); or write .csv or .csv.gz"
                ) from None
            self._pa = pa
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._raw: BinaryIO | None = None
        self._text: io.TextIOWrapper | None = None
        # Not yet inside the caller's ``with``: an error or Ctrl-C from here on removes the
        # temporary file itself.
        try:
            self._tmp = temporary_beside(self.path, self._temporaries)
            if self.format == "parquet":
                schema = pa.schema([(cell, pa.float64()) for cell in self.header])
                self._parquet = pq.ParquetWriter(str(self._tmp), schema)
            else:
                self._raw = self._tmp.open("wb")
                stream: BinaryIO = self._raw
                if self.format == "csv.gz":
                    stream = gzip.GzipFile(filename="", mode="wb", fileobj=self._raw, compresslevel=6, mtime=0)  # type: ignore[assignment]
                self._text = io.TextIOWrapper(stream, encoding="utf-8", newline="\n")
                self._text.write(",".join(self.header) + "\n")
        except BaseException:
            self.discard()
            raise

    def set_metadata(self, metadata: Mapping[str, Any] | None) -> None:
        """Replace the sidecar's content (before :meth:`commit`), e.g. by numbers of the run."""
        self._meta = validate_sidecar(dict(metadata), str(self._sidecar)) if metadata else None

    def write(self, first: int, t: np.ndarray, channels: Mapping[str, np.ndarray]) -> None:
        """Samples ``first .. first + len(t) - 1``: times ``t`` [s] and every channel (SI)."""
        if first != self._next:
            raise ValueError(f"blocks must follow each other: expected sample {self._next}, got {first}")
        self._next += t.size
        keep = slice((-first) % self.every, None, self.every)
        block = np.column_stack([t[keep]] + [np.asarray(channels[n], dtype=float)[keep] for n in self.channels])
        if block.shape[0] == 0:
            return
        self.rows += block.shape[0]
        if self._text is not None:
            row = ",".join(["%.17g"] * block.shape[1]) + "\n"
            self._text.write((row * block.shape[0]) % tuple(block.ravel()))
        else:
            self._parquet_buffer.append(block)
            self._flush_parquet(final=False)

    def _flush_parquet(self, final: bool) -> None:
        buffered = sum(b.shape[0] for b in self._parquet_buffer)
        if not buffered or (buffered < PARQUET_ROW_GROUP and not final):
            return
        data = np.concatenate(self._parquet_buffer)
        cut = data.shape[0] if final else data.shape[0] - data.shape[0] % PARQUET_ROW_GROUP
        for start in range(0, cut, PARQUET_ROW_GROUP):
            group = data[start : min(start + PARQUET_ROW_GROUP, cut)]
            arrays = [self._pa.array(group[:, j]) for j in range(group.shape[1])]
            self._parquet.write_table(self._pa.Table.from_arrays(arrays, names=self.header))
        self._parquet_buffer = [data[cut:]] if cut < data.shape[0] else []

    def commit(self) -> Path:
        """Finish the file and rename it (and its sidecar) into place; returns the path."""
        if self.rows == 0:
            raise MeasurementFileError("no samples were written", source=str(self.path))
        if self._text is not None:
            self._close_text()
        else:
            self._flush_parquet(final=True)
            self._parquet.close()
        json_tmp = None
        if self._meta is not None:
            json_tmp = temporary_beside(self._sidecar, self._temporaries)
            json_tmp.write_text(json.dumps(self._meta, indent=2) + "\n", encoding="utf-8")
        if json_tmp is not None:
            replace_all([(self._tmp, self.path), (json_tmp, self._sidecar)])
        else:
            replace_all([(self._tmp, self.path)])
            if self._sidecar.exists():
                self._sidecar.unlink()
        self._temporaries.clear()
        return self.path

    def discard(self) -> None:
        """Close and remove the temporary files (nothing is put in place)."""
        with contextlib.suppress(Exception):
            if self._text is not None:
                self._close_text()
            elif self._raw is not None:  # interrupted before the text layer existed
                self._raw.close()
            elif self._parquet is not None:
                self._parquet.close()
        for tmp in self._temporaries:
            with contextlib.suppress(FileNotFoundError):
                tmp.unlink()
        self._temporaries.clear()

    def _close_text(self) -> None:
        """Close the text layer, the gzip layer (which leaves the file it was given open) and the file."""
        assert self._text is not None and self._raw is not None
        try:
            self._text.close()
        finally:
            self._raw.close()

    def __enter__(self) -> MeasurementWriter:
        return self

    def __exit__(
        self, kind: type[BaseException] | None, error: BaseException | None, trace: TracebackType | None
    ) -> None:
        self.discard()


def _header_cell(name: str, units: Mapping[str, str], source: str) -> str:
    if name not in units:
        raise MeasurementFileError(f"channel {name!r} has no unit", source=source, key=name)
    unit = units[name]
    if unit not in UNITS or UNITS[unit].si != unit:
        raise MeasurementFileError(
            f"channel {name!r}: {unit!r} is not an SI unit of the format", source=source, key=name
        )
    return f"{name} [{unit}]"
