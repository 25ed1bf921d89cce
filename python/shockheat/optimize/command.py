"""The ``optimize`` command: design a damper for least heat on one drive, write its parameter set.

``add_parser(subparsers)`` adds the command to the ``shockheat`` command line; ``main(argv)`` runs
it alone (``python -m shockheat.optimize.command --out design.toml``). The written TOML runs as
``shockheat simulate --vehicle design.toml``.
"""

from __future__ import annotations

import argparse
from typing import Any

from ..cli_options import nonnegative_int, report_user_errors
from ..errors import InputError
from ..io.output import check_output_file
from ..road.names import ROAD_NAMES_HELP
from .limits import DesignLimits

DESCRIPTION = (
    "Design the damper for least mean heat flux under limits on comfort (ISO 2631-1 Wk), road holding "
    "and suspension travel; write the vehicle's parameter set with the designed damper as TOML."
)
#: The command-line option of each limit.
LIMIT_OPTIONS = {
    "weighted_acceleration_rms": "--comfort",
    "tyre_load_ratio": "--tyre-load",
    "travel_rms": "--travel-rms",
    "travel_peak": "--travel-peak",
}


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add ``optimize`` to the sub-commands ``subparsers`` (from ``ArgumentParser.add_subparsers``)."""
    opt: argparse.ArgumentParser = subparsers.add_parser("optimize", help=DESCRIPTION, description=DESCRIPTION)
    configure(opt)
    return opt


def configure(parser: argparse.ArgumentParser) -> None:
    """The command's options on ``parser``."""
    parser.add_argument("--out", required=True, help="parameter-set TOML to write")
    parser.add_argument("--vehicle", default="zastava1100-consistent", help="parameter-set name or TOML path")
    parser.add_argument("--speed", type=float, default=10.0, help="vehicle speed [m/s]")
    parser.add_argument("--mileage", type=float, default=0.0, help="mileage [km] (degradation, eq. 11)")
    parser.add_argument("--road", default="iso-B", help=f"road name: {ROAD_NAMES_HELP}")
    parser.add_argument("--seed", type=nonnegative_int, default=1, help="seed of the road's random phases")
    parser.add_argument("--duration", type=float, default=10.24, help="record of the drive [s]")
    parser.add_argument(
        "--variables", default="k_rebound,k_compression", help="comma-separated: k_rebound, k_compression, k4"
    )
    parser.add_argument(
        "--comfort", type=float, default=0.63, help="limit of the Wk-weighted RMS body acceleration [m/s^2]"
    )
    parser.add_argument("--tyre-load", type=float, default=1 / 3, help="limit of RMS dynamic / static tyre load [-]")
    parser.add_argument("--travel-rms", type=float, help="limit of the RMS suspension travel [m]")
    parser.add_argument("--travel-peak", type=float, help="limit of the peak suspension travel [m]")
    parser.add_argument("--step", type=float, default=0.002, help="RK4 step of the optimiser's model [s]")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Solve the design the options ask for, write the TOML, print the summary."""
    from .. import Scenario
    from .problem import DamperDesign

    try:
        limits = DesignLimits(
            weighted_acceleration_rms=args.comfort,
            tyre_load_ratio=args.tyre_load,
            travel_rms=args.travel_rms,
            travel_peak=args.travel_peak,
        )
    except InputError as err:
        raise InputError(err.reason, source=LIMIT_OPTIONS.get(err.key or "", "limits"), key=err.key) from None
    scenario = Scenario(
        vehicle=args.vehicle,
        mileage_km=args.mileage,
        speed=args.speed,
        road=_road(args.road, args.speed, args.duration, args.seed),
        duration=args.duration,
    )
    variables = tuple(v.strip() for v in args.variables.split(",") if v.strip())
    result = DamperDesign(scenario, variables=variables, limits=limits, step=args.step).solve()
    path = result.write_toml(args.out)
    print(result.summary())
    print(f"wrote {path}")
    return 0


def _road(spec: str, speed: float, duration: float, seed: int) -> Any:
    """The road of a command-line name, by the package's one road-name grammar."""
    from ..road import road_from_name

    return road_from_name(spec, speed, duration, seed=seed)


def main(argv: list[str] | None = None) -> int:
    """Run the command alone; user errors print one line and return 2 (130 after Ctrl-C)."""
    parser = argparse.ArgumentParser(prog="shockheat optimize", description=DESCRIPTION)
    configure(parser)
    args = parser.parse_args(argv)

    def checked_run() -> int:
        check_output_file(args.out, "--out", suffixes=(".toml",), what="parameter set")
        return run(args)

    return report_user_errors(checked_run, prog="shockheat optimize")


if __name__ == "__main__":
    raise SystemExit(main())
