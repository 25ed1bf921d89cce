"""The ``synth`` and ``diagnose`` commands.

``shockheat synth --effect coulomb_friction --kind damper_dyno --seed 3 --out DIR`` writes a
synthetic record with hidden effects (:mod:`shockheat.diagnosis.synth`) as
``DIR/<kind>-<effects>-seed<N>.csv`` and its sidecar.

``shockheat diagnose DATA.csv [MORE.csv ...] --json OUT.json [--out DIR]`` finds which registered
effect the model lacks (:mod:`shockheat.diagnosis.diagnose`): every file is read and every output
path checked before the work; the verdict and the candidate table are printed, the JSON and the
figures written atomically (an interrupted diagnosis leaves no partial file).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..cli_options import DefaultsHelpFormatter, add_channel_option, nonnegative_int, positive_float, read_mapped
from ..io.output import check_output_directory

SYNTH_HELP = "write a synthetic record with hidden effects (the truth in the sidecar's 'truth'), to test diagnose on"


def add_parsers(
    subparsers: Any, fit: argparse.ArgumentParser, setting: Callable[[str], tuple[str, float]], set_help: str
) -> None:
    """Add ``synth`` and ``diagnose`` to ``subparsers`` and ``--add`` to the ``fit`` command."""
    add_synth_parser(subparsers, setting, set_help)
    add_diagnose_parser(subparsers)
    add_sequence_option(fit)


def add_synth_parser(subparsers: Any, setting: Callable[[str], tuple[str, float]], set_help: str) -> None:
    """Add ``synth`` to ``subparsers``; ``setting`` parses ``--set NAME=VALUE``."""
    from ..compare.prediction import DEFAULT_VEHICLE
    from .synth import DYNO_PROTOCOLS

    syn: argparse.ArgumentParser = subparsers.add_parser(
        "synth", help=SYNTH_HELP, description=SYNTH_HELP, formatter_class=DefaultsHelpFormatter
    )
    syn.add_argument("--effect", action="append", default=[], help="hide this effect (repeatable; none: clean data)")
    syn.add_argument("--kind", choices=("vehicle", "damper_dyno"), default="vehicle", help="test kind")
    syn.add_argument("--seed", type=nonnegative_int, default=0, help="seed of the road/stroke, offsets and noise")
    syn.add_argument("--out", required=True, help="output folder")
    syn.add_argument("--duration", type=positive_float, help="record length [s] (default 60 vehicle, 20 dyno)")
    syn.add_argument("--rate", type=positive_float, help="sampling rate [Hz] (default 200 vehicle, 500 dyno)")
    syn.add_argument("--bias", action="store_true", help="add a constant sensor bias (within 3 noise deviations)")
    syn.add_argument("--set", action="append", default=[], type=setting, metavar="NAME=VALUE", help=set_help)
    syn.add_argument("--vehicle", default=DEFAULT_VEHICLE, help="nominal parameter set")
    syn.add_argument("--speed", type=positive_float, default=15.0, help="vehicle speed [m/s]")
    syn.add_argument("--road", default="iso-C", help="road name of the vehicle drive")
    syn.add_argument("--protocol", choices=tuple(DYNO_PROTOCOLS), default="multi_sine",
                     help="the dyno's stroke (warm_up: 2-16 Hz at 0.25 m/s per sine, heats the oil by tens of K a minute)")  # fmt: skip
    syn.set_defaults(func=run_synth)


DIAGNOSE_HELP = (
    "find which physical effect the model lacks: baseline fit, failure location, a score screen of every "
    "registered effect, refits and acceptance on held-out data, a verdict"
)


def add_diagnose_parser(subparsers: Any) -> None:
    """Add ``diagnose`` to ``subparsers``."""
    dia: argparse.ArgumentParser = subparsers.add_parser(
        "diagnose", help=DIAGNOSE_HELP, description=DIAGNOSE_HELP, formatter_class=DefaultsHelpFormatter
    )
    dia.add_argument("data", nargs="+", help="measurement CSV files (with sidecars), of one kind")
    dia.add_argument("--vehicle", help="parameter-set name or TOML path (default: the sidecar's)")
    dia.add_argument("--free", help="comma-separated base parameters of the baseline fit (default per kind: "
                     "m2,c1,k_rebound,k_compression,c3 for a vehicle; k_rebound,k_compression,k1 for a dyno)")  # fmt: skip
    dia.add_argument("--effect", action="append", default=None,
                     help="a candidate effect (repeatable; default: every registered effect of the kind)")  # fmt: skip
    dia.add_argument("--kind", choices=("vehicle", "damper_dyno"), help="test kind (default: the sidecar's)")
    add_channel_option(dia)
    dia.add_argument("--json", required=True, help="JSON file of the verdict, the candidates and every statistic")
    dia.add_argument("--report", help="self-contained HTML report: the verdict, the ranked candidates, the figures")
    dia.add_argument("--out", help="folder for the figures and summary.txt")
    dia.set_defaults(func=run_diagnose)


def run_diagnose(args: argparse.Namespace) -> int:
    """The ``diagnose`` command."""
    import sys

    from ..io.output import check_output_file
    from .diagnose import diagnose
    from .fitting import load_records
    from .outputs import summary, write_figures, write_json, write_report

    check_output_file(args.json, "--json", suffixes=(".json",), what="JSON report")
    if args.out:
        check_output_directory(args.out, "--out")
    if args.report:
        check_output_file(args.report, "--report", suffixes=(".html", ".htm"), what="HTML report")
    data = read_mapped(args.data, args.channel)
    load_records(data, args.kind)  # every file read and checked before the work
    free = [n.strip() for n in args.free.split(",") if n.strip()] if args.free else None
    result = diagnose(data, args.vehicle, free, kind=args.kind, candidates=args.effect,
                      progress=lambda message: print(f"diagnose: {message}", file=sys.stderr, flush=True))  # fmt: skip
    text = summary(result)
    print(text, end="")
    write_json(result, args.json)
    print(f"wrote {args.json}")
    if args.report:
        mapped = [f"--channel {channel}={column}" for channel, column in args.channel]
        command = " ".join(["shockheat diagnose", *args.data, *mapped, "--json", args.json, "--report", args.report])
        write_report(result, args.report, command=command)
        print(f"wrote {args.report}")
    if args.out:
        from pathlib import Path

        from ..io.output import write_text_atomic

        written = write_figures(result, args.out)
        write_text_atomic(Path(args.out) / "summary.txt", text)
        print(f"wrote {len(written)} figures and summary.txt to {args.out}")
    return 0


def run_synth(args: argparse.Namespace) -> int:
    """The ``synth`` command: check the folder, write the record, name it."""
    from .synth import write_synthetic

    check_output_directory(args.out, "--out")
    path = write_synthetic(
        args.out, tuple(args.effect), args.kind, args.seed, duration=args.duration, rate=args.rate, bias=args.bias,
        settings=dict(args.set), vehicle=args.vehicle, speed=args.speed, road=args.road,
        protocol=args.protocol,
    )  # fmt: skip
    print(f"wrote {path} (hidden: {', '.join(args.effect) or 'no effect'})")
    return 0


def add_sequence_option(fit: argparse.ArgumentParser) -> None:
    """Give the ``fit`` command ``--add EFFECT``: with it, ``fit`` refits base -> + effect -> ...
    (:func:`run_sequence`) instead of one model."""
    fit.add_argument("--add", action="append", default=[], metavar="EFFECT",
                     help="watch the error fall: refit base -> + EFFECT -> + the next (repeatable; its switch "
                     "parameters fitted too), training and held-out error across the sequence")  # fmt: skip
    fit_only = fit.get_default("func")

    def run(args: argparse.Namespace) -> int:
        if args.add:
            return run_sequence(args, [n for group in args.free for n in group])
        return int(fit_only(args))

    fit.set_defaults(func=run)


def run_sequence(args: argparse.Namespace, free: list[str]) -> int:
    """``shockheat fit --add EFFECT [--add EFFECT]``: base -> + effect -> ..., the error table, and
    with ``--out`` the figure ``error_sequence.png`` and ``sequence.json``; ``--json`` the JSON."""
    import json
    import sys
    from pathlib import Path

    from ..errors import InputError
    from ..io.output import write_text_atomic
    from .outputs import plain
    from .sequence import model_sequence, sequence_figure

    if args.effect:
        raise InputError("--add refits from the base model; give the effects as --add, not --effect", key="--effect")
    sequence = model_sequence(read_mapped(args.data, args.channel), args.add, free, vehicle=args.vehicle, kind=args.kind,
                              progress=lambda message: print(f"fit: {message}", file=sys.stderr, flush=True))  # fmt: skip
    print(f"{'model':<40} {'train NRMSE':>12} {'held-out NRMSE':>15}")
    for label, fit in zip(sequence.labels(), sequence.fits):
        print(f"{label:<40} {fit.combined_nrmse('train'):>12.4g} {fit.combined_nrmse('held'):>15.4g}")
    print(f"{'noise floor':<40} {'':>12} {sequence.noise_floor:>15.4g}")
    text = json.dumps(plain(sequence.as_dict()), indent=1, allow_nan=False) + "\n"
    if args.out:
        sequence_figure(sequence, Path(args.out) / "error_sequence.png")
        write_text_atomic(Path(args.out) / "sequence.json", text)
        print(f"wrote error_sequence.png and sequence.json to {args.out}")
    if args.json:
        write_text_atomic(args.json, text)
        print(f"wrote {args.json}")
    return 0
