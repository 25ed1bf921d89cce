"""Measurement files: a table of channels with their units plus an optional JSON sidecar.

The package writes a CSV whose header row is ``t [s]`` (strictly increasing) and any channels,
each ``name [unit]``; then one sample a line (the table rules of :mod:`shockheat.io.table`:
UTF-8, ``#`` comment and blank lines skipped), values in SI. The reader also takes files as rigs
write them: other separators and a decimal comma (:mod:`shockheat.io.dialect`), units in other
spellings, a row of units or none (:mod:`shockheat.io.units`), other column names mapped to the
channels (:mod:`shockheat.io.channels`), every unit of :data:`shockheat.io.units.UNITS`
converted to SI. The sidecar ``<stem>.json`` beside the file is one JSON object with any of the
keys of :data:`SIDECAR_SCHEMA`.

Every problem raises :class:`~shockheat.errors.MeasurementFileError` naming the file and,
where it applies, line, column or key.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import MeasurementFileError
from .channels import CHANNELS, FileColumn, assign_channels
from .output import atomic_files
from .table import format_number, read_numeric_table
from .units import UNITS

__all__ = ["CHANNELS", "SIDECAR_SCHEMA", "Measurement", "read_measurement", "write_measurement"]

FloatArray = NDArray[np.float64]


#: Sidecar keys with the JSON type of their value: speed_m_s [m/s], mileage_km [km],
#: ambient_degC [degC], vehicle (parameter-set name), kind ("vehicle" or "damper_dyno"),
#: description (free text). A simulated file also states how it was made: road (the road's
#: description), road_name (its name in the road-name grammar) and road_seed (the seed of its
#: random phases), effects (names), parameters (overrides by name, SI), method (integrator),
#: shockheat_version. ``noise`` maps channel names to the standard deviation of their sensor
#: noise in the channel's SI unit (a sensor's data sheet; ``shockheat fit`` weights by it).
#: A synthetic file states the model that made it under ``truth`` (any JSON object; nothing that
#: analyses a file reads it). ``channels`` maps channel names to the file's columns (name as written,
#: or 1-based number, optionally ``:UNIT``; :mod:`shockheat.io.channels`).
SIDECAR_SCHEMA: dict[str, type] = {
    "speed_m_s": float,
    "mileage_km": float,
    "ambient_degC": float,
    "vehicle": str,
    "kind": str,
    "description": str,
    "road": str,
    "road_name": str,
    "road_seed": int,
    "effects": list,
    "signals": list,  # the command signals a simulated run read, "NAME=FILE"
    "parameters": dict,
    "method": str,
    "shockheat_version": str,
    "noise": dict,
    "truth": object,
    "channels": Mapping,
}
_KINDS = ("vehicle", "damper_dyno")


@dataclass
class Measurement:
    """A measurement in SI: time ``t`` [s], channels by name, their SI units (an auxiliary
    channel in a unit the format does not know: as written, unconverted; ``""`` with none), the
    sidecar data, and the file's ``columns`` (what each became; empty when not read from a file)."""

    path: Path | None
    t: FloatArray
    channels: dict[str, FloatArray]
    units: dict[str, str]
    metadata: dict[str, Any] = field(default_factory=dict)
    columns: tuple[FileColumn, ...] = ()

    def __getitem__(self, name: str) -> FloatArray:
        if name == "t":
            return self.t
        if name not in self.channels:
            raise MeasurementFileError(
                f"no channel {name!r}; the file has t, {', '.join(self.channels)}",
                source=None if self.path is None else str(self.path),
                key=name,
            )
        return self.channels[name]


def sidecar_path(path: str | os.PathLike[str]) -> Path:
    """The sidecar of a measurement file: the same name with ``.json`` (``run.csv``,
    ``run.csv.gz`` and ``run.parquet`` all have ``run.json``)."""
    path = Path(path)
    if path.name.lower().endswith(".csv.gz"):
        return path.with_name(path.name[: -len(".csv.gz")] + ".json")
    return path.with_suffix(".json")


def validate_sidecar(metadata: object, source: str) -> dict[str, Any]:
    """The sidecar content as a dict, or :class:`MeasurementFileError` naming the bad key."""
    if not isinstance(metadata, Mapping):
        raise MeasurementFileError(
            f"the sidecar must be one JSON object {{key: value}}, found {type(metadata).__name__} {metadata!r}",
            source=source,
        )
    out: dict[str, Any] = {}
    for key, value in metadata.items():
        want = SIDECAR_SCHEMA.get(key)
        if want is None:
            raise MeasurementFileError(
                f"unknown key {key!r}; known: {', '.join(SIDECAR_SCHEMA)}", source=source, key=str(key)
            )
        value = _sidecar_value(key, value, want, source)
        if key == "kind" and value not in _KINDS:
            raise MeasurementFileError(
                f"kind must be one of {', '.join(_KINDS)}, got {value!r}", source=source, key=key
            )
        if key == "noise":
            for name, sigma in value.items():
                if sigma <= 0:
                    raise MeasurementFileError(
                        f"noise of channel {name} must be a standard deviation > 0 (SI unit of the channel), "
                        f"got {sigma!r}", source=source, key=f"noise.{name}",
                    )  # fmt: skip
        out[key] = value
    return out


def _finite_number(value: object) -> bool:
    return not isinstance(value, bool) and isinstance(value, (int, float)) and bool(np.isfinite(value))


def _sidecar_value(key: str, value: object, want: type, source: str) -> Any:
    """``value`` of sidecar key ``key`` checked against its JSON type ``want``."""
    if want is Mapping:
        if not isinstance(value, Mapping) or not all(
            isinstance(k, str) and k.isidentifier() and isinstance(v, (str, int)) and not isinstance(v, bool)
            for k, v in value.items()
        ):
            raise MeasurementFileError(
                f"{key} must map channel names to the file's column names or 1-based numbers, got {value!r}",
                source=source, key=key,
            )  # fmt: skip
        return {k: str(v) for k, v in value.items()}
    if want is object:
        if not isinstance(value, Mapping):
            raise MeasurementFileError(f"{key} must be a JSON object, got {value!r}", source=source, key=key)
        return dict(value)
    if want is float:
        if not _finite_number(value):
            raise MeasurementFileError(f"{key} must be a finite number, got {value!r}", source=source, key=key)
        return float(value)  # type: ignore[arg-type]
    if want is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise MeasurementFileError(f"{key} must be an integer, got {value!r}", source=source, key=key)
        return value
    if want is list:
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            raise MeasurementFileError(f"{key} must be a list of names, got {value!r}", source=source, key=key)
        return list(value)
    if want is dict:
        if not isinstance(value, Mapping) or not all(
            isinstance(k, str) and _finite_number(v) for k, v in value.items()
        ):
            raise MeasurementFileError(f"{key} must map names to finite numbers, got {value!r}", source=source, key=key)
        return {k: float(v) for k, v in value.items()}
    if not isinstance(value, str):
        raise MeasurementFileError(f"{key} must be text, got {value!r}", source=source, key=key)
    return value


def _read_sidecar(path: Path) -> dict[str, Any]:
    sidecar = sidecar_path(path)
    if not sidecar.exists():
        return {}
    try:
        text = sidecar.read_bytes().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise MeasurementFileError("is not UTF-8 text", source=str(sidecar)) from None
    try:
        content = json.loads(text)
    except json.JSONDecodeError as err:
        raise MeasurementFileError(err.msg, source=str(sidecar), line=err.lineno, column=err.colno) from None
    return validate_sidecar(content, str(sidecar))


def read_measurement(path: str | os.PathLike[str], channels: Mapping[str, str] | None = None) -> Measurement:
    """Read a measurement file (``.csv``, or gzip-compressed ``.csv.gz``; any table dialect of
    :mod:`shockheat.io.table`) and its sidecar, converting every channel to SI.

    ``channels``: channel -> the file's column (name as written, whole header cell, or 1-based
    number, optionally ``:UNIT``), over the sidecar's ``"channels"`` (see
    :mod:`shockheat.io.channels`); without it the header's names decide, and the time is the
    column named ``t`` or ``time``.

    Raises :class:`~shockheat.errors.MeasurementFileError` naming file, line and column for: an
    unknown unit or one that does not fit the channel, a channel of the format or a time column
    without a unit, a duplicate channel, no time column, a mapping naming no column, a cell that
    is not a finite number, a row with another number of cells, fewer than two samples,
    duplicate or decreasing times, and a sidecar that is not a JSON object of known keys. A
    missing file raises :class:`~shockheat.errors.MeasurementFileNotFoundError` (also a
    FileNotFoundError).
    """
    path = Path(path)
    if path.suffix.lower() == ".json":
        raise MeasurementFileError("is a sidecar; pass the measurement CSV beside it", source=str(path))
    table = read_numeric_table(path, MeasurementFileError)
    metadata = _read_sidecar(path)
    sidecar = str(sidecar_path(path))
    mapping = {k: str(v) for k, v in metadata.get("channels", {}).items()}
    origins = {k: f"the sidecar {sidecar}'s channels.{k}" for k in mapping}
    for name, column_text in (channels or {}).items():
        mapping[name] = column_text
        origins[name] = "--channel"
    source, line = table.source, table.header_line
    columns = np.ascontiguousarray(table.data.T)  # one copy: every column a contiguous row of it
    file_columns = assign_channels(table.header, mapping, source, line, origins, table.units)
    units: dict[str, str] = {}
    for column in file_columns:
        name, unit, number = column.channel, column.unit, column.number
        expected = "s" if name == "t" else CHANNELS.get(name)
        if unit is None or (unit not in UNITS and expected is None):  # an auxiliary column as written
            units[name] = unit or ""
            continue
        if unit not in UNITS:
            raise MeasurementFileError(
                f"unknown unit {unit!r} of {name}; known: {', '.join(UNITS)}", source=source, line=line, column=number
            )
        si = UNITS[unit]
        if expected is not None and si.si != expected:
            raise MeasurementFileError(
                f"channel {name} needs a unit of {expected}, got {unit!r}", source=source, line=line, column=number
            )
        units[name] = si.si
        if si.factor != 1.0 or si.offset != 0.0:  # SI columns as they are
            columns[number - 1] = si.factor * columns[number - 1] + si.offset
    if columns.shape[1] < 2:
        raise MeasurementFileError(f"{columns.shape[1]} sample(s); a measurement needs at least two", source=source)
    it = next(c.number - 1 for c in file_columns if c.channel == "t")
    t = columns[it]
    steps = np.diff(t)
    bad = np.flatnonzero(steps <= 0.0)
    if bad.size:
        k = int(bad[0]) + 1
        what = "duplicate" if steps[k - 1] == 0.0 else "decreasing"
        raise MeasurementFileError(
            f"{what} time {format_number(t[k])} s after {format_number(t[k - 1])} s; times must increase",
            source=source,
            line=table.line_of(k),
            column=it + 1,
        )
    by_name = {c.channel: columns[c.number - 1] for c in file_columns if c.channel != "t"}
    del units["t"]
    return Measurement(path, t, by_name, units, metadata, tuple(file_columns))


def write_measurement(
    path: str | os.PathLike[str],
    t: ArrayLike,
    channels: Mapping[str, ArrayLike],
    units: Mapping[str, str],
    metadata: Mapping[str, Any] | None = None,
) -> Path:
    """Write ``t`` [s] and ``channels`` (in the SI ``units`` given per channel) as a measurement
    CSV, with its JSON sidecar when ``metadata`` is given; returns the CSV path.

    Everything is checked first (path not ``.json``, channel lengths, units, sidecar keys); then
    the CSV and the sidecar are written to temporary files beside the target and renamed only
    when both are complete, so a failure leaves no partial or stale file. Without metadata, an
    existing sidecar of an earlier file at ``path`` is removed (it would describe other data).
    Values are written with 17 significant digits (they read back bit for bit).
    """
    path = Path(path)
    if path.suffix.lower() == ".json":
        raise MeasurementFileError("a measurement is a .csv; .json is the name of its sidecar", source=str(path))
    sidecar = sidecar_path(path)
    meta = validate_sidecar(dict(metadata), str(sidecar)) if metadata else None
    columns = [np.asarray(t, dtype=float)]
    header = ["t [s]"]
    for name, values in channels.items():
        if name not in units:
            raise MeasurementFileError(f"channel {name!r} has no unit", source=str(path), key=name)
        unit = units[name]
        if unit not in UNITS or UNITS[unit].si != unit:
            raise MeasurementFileError(
                f"channel {name!r}: {unit!r} is not an SI unit of the format", source=str(path), key=name
            )
        column = np.asarray(values, dtype=float)
        if column.shape != columns[0].shape or column.ndim != 1:
            raise MeasurementFileError(
                f"channel {name!r} has shape {column.shape}, t has {columns[0].shape}", source=str(path), key=name
            )
        columns.append(column)
        header.append(f"{name} [{unit}]")
    targets = (path, sidecar) if meta is not None else (path,)
    with atomic_files(*targets) as temporaries:
        with temporaries[0].open("w", encoding="utf-8", newline="\n") as handle:
            np.savetxt(
                handle, np.column_stack(columns), fmt="%.17g", delimiter=",", header=",".join(header), comments=""
            )
        if meta is not None:
            temporaries[1].write_text(json.dumps(meta, indent=2) + "\n", encoding="utf-8")
    if meta is None and sidecar.exists():
        sidecar.unlink()
    return path
