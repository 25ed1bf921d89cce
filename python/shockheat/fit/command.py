"""The ``fit`` command: fit model parameters to measured files, write the fitted vehicle and its account.

``shockheat fit DATA.csv [MORE.csv ...] --free m2,c1,k_rebound [--vehicle SET|FILE] [--effect NAME]
[--set NAME=VALUE] [--settle S] [--out DIR] [--json OUT.json]`` prints the table of values ± 95 %
intervals and NRMSE before/after; ``--out DIR`` writes ``fitted.toml`` (``shockheat simulate
--vehicle DIR/fitted.toml`` and ``shockheat compare --vehicle DIR/fitted.toml`` run it),
``fit.json``, ``parameters.md`` and the overlays; ``--json`` the JSON alone. Every output path is
checked before the work starts; every file appears whole or not at all.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path
from typing import Any, TextIO

from ..cli_options import add_channel_option, read_mapped
from ..errors import InputError

DESCRIPTION = (
    "Fit model parameters to measured files (weighted least squares with the core's sensitivities): values "
    "with 95 % intervals, correlations, unidentifiable parameters; write the fitted vehicle as TOML."
)


class FitProgressLine:
    """``fit: 12 evaluations, cost 6.1e+03`` rewritten in place on ``stream`` (stderr) after
    ``delay`` [s] of wall time; ``enabled`` None: only on a terminal."""

    def __init__(self, stream: TextIO | None = None, enabled: bool | None = None, delay: float = 1.0) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = enabled if enabled is not None else bool(isatty and isatty())
        self.delay, self._start, self.drawn = delay, time.perf_counter(), False

    def __call__(self, evaluations: int, cost: float) -> None:
        if self.enabled and time.perf_counter() - self._start >= self.delay:
            self.stream.write(f"\rfit: {evaluations} evaluations, cost {cost:.6g}   ")
            self.stream.flush()
            self.drawn = True

    def close(self) -> None:
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()


def _names(text: str) -> list[str]:
    return [n.strip() for n in text.split(",") if n.strip()]


def add_parser(subparsers: Any, set_help: str, parameter_setting: Any) -> argparse.ArgumentParser:
    """Add ``fit`` to ``subparsers``; ``--set`` takes ``parameter_setting`` values (``cli.py``'s)."""
    # argparse expands "%" in a help text (the "95 %" would be a format): escaped
    fit: argparse.ArgumentParser = subparsers.add_parser(
        "fit", help=DESCRIPTION.replace("%", "%%"), description=DESCRIPTION
    )
    fit.add_argument("data", nargs="+", help="measurement files sharing the parameters (tables of columns with "
                     "their units, optional JSON sidecars; see --channel)")  # fmt: skip
    fit.add_argument("--free", action="append", required=True, type=_names, metavar="NAMES",
                     help="comma-separated model parameters to fit (repeatable), e.g. m2,c1,k_rebound")  # fmt: skip
    fit.add_argument("--vehicle", help="parameter-set name or TOML path (default: each file's sidecar's, else "
                     "zastava1100-consistent); the start values")  # fmt: skip
    fit.add_argument("--effect", action="append", default=[], help="add an effect by name (repeatable)")
    fit.add_argument("--set", action="append", default=[], type=parameter_setting, metavar="NAME=VALUE",
                     help=set_help + "; a free parameter starts there")  # fmt: skip
    fit.add_argument("--kind", choices=("vehicle", "damper_dyno"), help="test kind (default: the sidecar's)")
    fit.add_argument("--settle", type=float, help="settling window excluded from each file's start [s] (default: "
                     "10 body time constants for a vehicle, 0 for a dyno)")  # fmt: skip
    fit.add_argument("--resample", action="store_true", help="put non-uniform sampling on the median step")
    fit.add_argument("--max-evaluations", type=int, default=100, help="most residual evaluations of the solver")
    add_channel_option(fit)
    fit.add_argument("--out", help="folder: fitted.toml, fit.json, parameters.md, overlay PNGs per file and channel")
    fit.add_argument("--json", help="JSON file of the result")
    fit.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                     help="progress line on stderr (default: on a terminal)")  # fmt: skip
    fit.set_defaults(func=run)
    return fit


def run(args: argparse.Namespace) -> int:
    """Check the outputs, fit, print the table, write what was asked for."""
    from ..io.output import check_output_directory, check_output_file
    from .estimate import UnidentifiableWarning, estimate
    from .problem import FitProblem
    from .report import parameter_table, write_json, write_outputs

    if args.out:
        if Path(args.out).suffix.lower() in (".toml", ".json"):
            raise InputError("--out is a folder (fitted.toml, fit.json, ... are written into it)", source="--out")
        check_output_directory(args.out, "--out")
    if args.json:
        check_output_file(args.json, "--json", suffixes=(".json",), what="JSON report")
    if args.max_evaluations < 1:
        raise InputError(f"must be an integer >= 1, got {args.max_evaluations}", source="--max-evaluations")
    free = [n for group in args.free for n in group]
    problem = FitProblem(read_mapped(args.data, args.channel), free, vehicle=args.vehicle, effects=tuple(args.effect), fixed=dict(args.set),
                         settle=args.settle, kind=args.kind, nonuniform="resample" if args.resample else "error")  # fmt: skip
    bar = FitProgressLine(enabled=args.progress)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UnidentifiableWarning)
        try:
            result = estimate(problem, max_evaluations=args.max_evaluations, progress=bar)
        finally:
            bar.close()
    print(parameter_table(result), end="")
    for f in problem.files:
        noise = ", ".join(f"{c} {n.sigma:.3g} ({n.source})" for c, n in f.noise.items())
        print(f"{f.source}: settle {f.settle:.3g} s, noise {noise}")
    print(f"{result.status} ({result.evaluations[0]} residual, {result.evaluations[1]} Jacobian evaluations, "
          f"{result.elapsed:.2f} s)")  # fmt: skip
    for warning in caught:
        if issubclass(warning.category, UnidentifiableWarning):
            print(f"shockheat: warning: {warning.message}", file=sys.stderr)
        else:
            warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
    if args.out:
        written = write_outputs(result, args.out)
        print(f"wrote {len(written)} files to {args.out} (fitted.toml, fit.json, parameters.md, overlays)")
    if args.json:
        write_json(result, args.json)
        print(f"wrote {args.json}")
    return 0
