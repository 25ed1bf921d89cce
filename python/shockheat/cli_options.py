"""Pieces the command-line parsers share: a help formatter that shows defaults, value types whose
messages name the option, and the one handler that turns a user's mistake into one line.

A value type raises :class:`argparse.ArgumentTypeError`; argparse then prints
``shockheat simulate: error: argument --seed: must be an integer >= 0, got '-1'`` and exits with
status 2. :func:`report_user_errors` runs a command and gives the same status, 2, with one line
``shockheat: error: ...`` for the package's own errors (and an OSError from writing); status 130
after Ctrl-C. Anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from .errors import InputError, ShockheatError

if TYPE_CHECKING:
    from .io.measurement import Measurement

__all__ = [
    "EXIT_INTERRUPTED",
    "EXIT_USER_ERROR",
    "DefaultsHelpFormatter",
    "nonnegative_int",
    "parameter_setting",
    "SET_HELP",
    "SIGNAL_HELP",
    "positive_float",
    "report_user_errors",
    "signal_setting",
    "CHANNEL_HELP",
    "add_channel_option",
    "channel_setting",
    "read_mapped",
]

#: Exit status of a user's mistake (argparse's own convention for a bad option).
EXIT_USER_ERROR = 2
#: Exit status after Ctrl-C (128 + SIGINT, as a shell reports it).
EXIT_INTERRUPTED = 130


class DefaultsHelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """``--help`` states each option's default, except where there is none to state (``None``,
    an off switch) or the help text states it already."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if action.default is None or action.default is False or action.default == [] or "default" in text:
            return text
        return super()._get_help_string(action)


def _integer(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None


def nonnegative_int(text: str) -> int:
    """An integer >= 0 (a seed, a count that may be zero)."""
    value = _integer(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """A finite number > 0 (a duration, a step, a speed)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not (value > 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text!r}")
    return value


SIGNAL_HELP = (
    "feed an effect's command input NAME from the CSV FILE (repeatable): a 't [s]' column and a column "
    "NAME [unit], e.g. --signal I_valve=valve.csv with --effect semi_active_damper; without it the input "
    "keeps its declared default"
)


def signal_setting(text: str) -> tuple[str, str]:
    """``NAME=FILE.csv`` of ``--signal`` as (input name, path); argparse reports a malformed one."""
    name, sep, path = text.partition("=")
    if not sep or not name.strip() or not path.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=FILE.csv, got {text!r}")
    return name.strip(), path.strip()


def _is_user_error(err: BaseException) -> bool:
    """The package's own errors, the core's SolverError and ModelError (RuntimeError), values
    refused by a ValueError (the package's validation convention), and OSError (a file that cannot
    be written or read). Not a bug's RecursionError or NotImplementedError."""
    if isinstance(err, (RecursionError, NotImplementedError)):
        return False
    return isinstance(err, (ShockheatError, ValueError, OSError, RuntimeError))


def _one_line(err: BaseException) -> str:
    if isinstance(err, OSError) and not isinstance(err, ShockheatError) and err.filename is not None:
        return f"{err.filename}: {err.strerror or err}"
    return str(err)


def report_user_errors(command: Callable[[], int], prog: str = "shockheat") -> int:
    """Run ``command``; a user's error prints ``{prog}: error: ...`` on stderr and returns 2,
    Ctrl-C prints ``{prog}: interrupted`` and returns 130; other exceptions propagate."""
    try:
        return int(command())
    except KeyboardInterrupt:
        print(f"{prog}: interrupted (no partial output was left)", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as err:
        if not _is_user_error(err):
            raise
        print(f"{prog}: error: {_one_line(err)}", file=sys.stderr)
        return EXIT_USER_ERROR


#: Help of ``--set NAME=VALUE`` (simulate, export-c, fit, synth).
SET_HELP = (
    "set the model parameter NAME to VALUE in its SI unit (repeatable): e.g. --set c1=45000 (N/m), "
    "--set F_c=50 (N, with --effect coulomb_friction); 'shockheat list' shows every parameter with its unit "
    "and bounds"
)


def parameter_setting(text: str) -> tuple[str, float]:
    """``NAME=VALUE`` of ``--set`` as (name, value [SI]); argparse reports a malformed one."""
    name, sep, value = text.partition("=")
    try:
        if not sep or not name.strip():
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE with a number VALUE, got {text!r}") from None


def add_integrator_options(parser: argparse.ArgumentParser) -> None:
    """``--method`` (cvodes or rk4), ``--multistep`` (CVODES's family) and ``--max-steps-per-second``
    (CVODES's step budget) of a command that simulates."""
    parser.add_argument("--method", default="cvodes", choices=("cvodes", "rk4"), help="integrator")
    parser.add_argument(
        "--multistep",
        default="auto",
        choices=("auto", "bdf", "adams"),
        help="CVODES family: BDF (stiff), Adams (non-stiff) or auto (Adams unless the model is stiff at rest)",
    )
    parser.add_argument(
        "--max-steps-per-second",
        type=float,
        default=20_000.0,
        metavar="STEPS",
        help="CVODES step budget per simulated second [1/s]",
    )


CHANNEL_HELP = (
    "which column of the measurement file is the channel CHANNEL (repeatable): COLUMN is the column's name "
    "as written, its whole header cell or its 1-based number; ':UNIT' states the unit of a column whose header "
    "has none (or overrides it), e.g. --channel t=Time --channel dz=Displacement --channel F_sh=force_N:kN; "
    "over the sidecar's \"channels\"; unmapped, the header's names decide (t or time is the time)"
)


def channel_setting(text: str) -> tuple[str, str]:
    """``CHANNEL=COLUMN[:UNIT]`` of ``--channel`` as (channel, column text); argparse reports a
    malformed one."""
    channel, sep, column = text.partition("=")
    channel, column = channel.strip(), column.strip()
    if not sep or not column:
        raise argparse.ArgumentTypeError(
            f"expected CHANNEL=COLUMN (the file's column name or 1-based number, optionally :UNIT), got {text!r}"
        )
    if not channel.isidentifier():
        raise argparse.ArgumentTypeError(f"channel {channel!r} is not a name (letters, digits, _), in {text!r}")
    return channel, column


def add_channel_option(parser: argparse.ArgumentParser) -> None:
    """``--channel CHANNEL=COLUMN[:UNIT]`` of a command that reads measurement files."""
    parser.add_argument(
        "--channel", action="append", default=[], type=channel_setting, metavar="CHANNEL=COLUMN", help=CHANNEL_HELP
    )


def read_mapped(paths: Sequence[str], settings: Sequence[tuple[str, str]]) -> list[str | Measurement]:
    """The measurement files ``paths`` as a command passes them on: the paths themselves without
    ``--channel`` settings, else each file read with the channels mapped. A channel given twice
    raises :class:`~shockheat.errors.InputError` naming ``--channel``."""
    if not settings:
        return list(paths)
    from .io.measurement import read_measurement

    mapping: dict[str, str] = {}
    for channel, column in settings:
        if channel in mapping:
            raise InputError(
                f"channel {channel} is mapped twice ({channel}={mapping[channel]} and {channel}={column})",
                source="--channel", key=channel,
            )  # fmt: skip
        mapping[channel] = column
    return [read_measurement(path, channels=mapping) for path in paths]
