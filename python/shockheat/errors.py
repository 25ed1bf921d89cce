"""The package's own error types: every mistake in what a user passes in ends in one of them.

A user's input is a file (parameter set, measurement, road profile), a value (a scenario field, a
parameter) or a command-line option. An :class:`InputError` names where the mistake is:
``source`` (a file path or an option name), and where known the ``line`` and ``column`` (1-based)
or the ``key`` (a TOML key such as ``damper.velocity_unit``). Each subclass also derives from
:class:`ValueError`, so code that catches ``ValueError`` keeps working.

Failures of the numerics (the integrator) are :class:`shockheat.engine.SolverError`, raised by the
compiled core.
"""

from __future__ import annotations


class ShockheatError(Exception):
    """Base class of the errors shockheat raises on purpose."""


class InputError(ShockheatError, ValueError):
    """A user's input is wrong: the message says what and where.

    ``source``: the file or option the input came from (``None`` for a value passed in Python);
    ``line``, ``column``: 1-based position in a text file; ``key``: the offending key or name.
    """

    def __init__(
        self,
        message: str,
        *,
        source: str | None = None,
        line: int | None = None,
        column: int | None = None,
        key: str | None = None,
    ) -> None:
        self.source, self.line, self.column, self.key = source, line, column, key
        where = []
        if source is not None:
            where.append(str(source))
        if line is not None:
            where.append(f"line {line}")
        if column is not None:
            where.append(f"column {column}")
        super().__init__(f"{', '.join(where)}: {message}" if where else message)
        self.reason = message


class ParameterError(InputError):
    """A parameter file or value is wrong (unknown key, missing value, value out of its bounds)."""


class MeasurementFileError(InputError):
    """A measurement file (CSV and JSON sidecar) cannot be read as it is."""


class RoadProfileError(InputError):
    """A road profile or a sampled road signal cannot be used as it is."""


class InputFileNotFoundError(InputError, FileNotFoundError):
    """An input file does not exist (``source`` is its path). Also a :class:`FileNotFoundError`."""


class MeasurementFileNotFoundError(MeasurementFileError, InputFileNotFoundError):
    """A measurement file does not exist."""


class RoadProfileNotFoundError(RoadProfileError, InputFileNotFoundError):
    """A road profile file does not exist."""


class OutputPathError(ShockheatError, OSError):
    """An output path cannot be written (checked before the work that would fill it starts).

    ``path``: the path asked for; ``option``: the command-line option it came from (or ``None``).
    The message starts with ``cannot write`` and says why.
    """

    def __init__(self, message: str, *, path: object = None, option: str | None = None) -> None:
        super().__init__(message)
        self.path, self.option = path, option


__all__ = [
    "InputError",
    "InputFileNotFoundError",
    "MeasurementFileError",
    "MeasurementFileNotFoundError",
    "OutputPathError",
    "ParameterError",
    "RoadProfileError",
    "RoadProfileNotFoundError",
    "ShockheatError",
]
