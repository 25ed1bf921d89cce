"""The ``synth`` and ``diagnose`` commands.

``shockheat synth --effect coulomb_friction --kind damper_dyno --seed 3 --out DIR`` writes a
synthetic record with hidden effects (:mod:`shockheat.diagnosis.synth`) as
``DIR/<kind>-<effects>-seed<N>.csv`` and its sidecar.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from ..cli_options import DefaultsHelpFormatter, nonnegative_int, positive_float
from ..io.output import check_output_directory

SYNTH_HELP = "write a synthetic record with hidden effects (the truth in the sidecar's 'truth'), to test diagnose on"


def add_synth_parser(subparsers: Any, setting: Callable[[str], tuple[str, float]], set_help: str) -> None:
    """Add ``synth`` to ``subparsers``; ``setting`` parses ``--set NAME=VALUE``."""
    from ..compare.prediction import DEFAULT_VEHICLE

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
    syn.set_defaults(func=run_synth)


def run_synth(args: argparse.Namespace) -> int:
    """The ``synth`` command: check the folder, write the record, name it."""
    from .synth import write_synthetic

    check_output_directory(args.out, "--out")
    path = write_synthetic(
        args.out, tuple(args.effect), args.kind, args.seed, duration=args.duration, rate=args.rate, bias=args.bias,
        settings=dict(args.set), vehicle=args.vehicle, speed=args.speed, road=args.road,
    )  # fmt: skip
    print(f"wrote {path} (hidden: {', '.join(args.effect) or 'no effect'})")
    return 0
