"""The ``optimize`` command: design a damper for least heat on one drive, write it and its account.

``shockheat optimize --comfort-limit 0.63 --out DIR`` writes ``DIR/design.toml`` (the vehicle's
parameter set with the designed damper; ``shockheat simulate --vehicle DIR/design.toml`` runs it)
and ``DIR/result.json`` (objective and ride metrics of the optimiser's model and of the core's
re-simulation, the limits, IPOPT's status, iterations and time). The drive's options (vehicle,
speed, road, seed, duration, mileage) take the defaults of ``shockheat simulate``, which
``cli.py`` passes in.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..cli_options import nonnegative_int
from ..errors import InputError, OutputPathError
from ..io.output import check_output_directory, write_text_atomic
from ..road.names import ROAD_NAMES_HELP
from .limits import DesignLimits
from .piecewise import DEFAULT_KNOTS

DESCRIPTION = (
    "Design the damper for least mean heat flux under limits on comfort (ISO 2631-1 Wk), road holding "
    "and suspension travel; write DIR/design.toml (the vehicle with the designed damper) and DIR/result.json."
)
#: The command-line option of each limit.
LIMIT_OPTIONS = {
    "weighted_acceleration_rms": "--comfort-limit",
    "tyre_load_ratio": "--tyre-load",
    "travel_rms": "--travel-rms",
    "travel_peak": "--travel-peak",
}
#: The drive's options shared with ``shockheat simulate``, whose defaults the command takes.
DRIVE_OPTIONS = ("vehicle", "speed", "mileage", "road", "seed", "duration")
#: ``--damper`` choices: the general characteristic's slopes, or the coefficients of eq. 3.
#: The default designs the two slopes of eq. 3 (a solve of seconds to a minute); the piecewise
#: characteristic has one decision per segment and branch, and its exact Hessian costs more.
DAMPERS = ("demic-belingardi", "piecewise")


def add_parser(subparsers: Any, drive_defaults: Mapping[str, Any]) -> argparse.ArgumentParser:
    """Add ``optimize`` to ``subparsers`` (from ``ArgumentParser.add_subparsers``); the drive's
    options default to ``drive_defaults`` (the ``simulate`` command's, by option name)."""
    opt: argparse.ArgumentParser = subparsers.add_parser("optimize", help=DESCRIPTION, description=DESCRIPTION)
    configure(opt, drive_defaults)
    return opt


def configure(parser: argparse.ArgumentParser, drive_defaults: Mapping[str, Any]) -> None:
    """The command's options on ``parser``."""
    missing = [k for k in DRIVE_OPTIONS if k not in drive_defaults]
    if missing:
        raise ValueError(f"drive defaults missing {missing}")
    d = drive_defaults
    parser.add_argument("--out", required=True, help="output folder: design.toml and result.json")
    parser.add_argument("--vehicle", default=d["vehicle"], help="parameter-set name or TOML path")
    parser.add_argument("--speed", type=float, default=d["speed"], help="vehicle speed [m/s]")
    parser.add_argument("--mileage", type=float, default=d["mileage"], help="mileage [km] (degradation, eq. 11)")
    parser.add_argument("--road", default=d["road"], help=f"road name: {ROAD_NAMES_HELP}")
    parser.add_argument("--seed", type=nonnegative_int, default=d["seed"], help="seed of the road's random phases")
    parser.add_argument("--duration", type=float, default=d["duration"], help="record of the drive [s]")
    parser.add_argument(
        "--damper", choices=DAMPERS, default=DAMPERS[0],
        help="design the slopes of a piecewise-linear characteristic (warm start: the fit of the vehicle's "
        "damper) or the coefficients of eq. 3 (--variables)",
    )  # fmt: skip
    parser.add_argument(
        "--knots", default=",".join(f"{k:g}" for k in DEFAULT_KNOTS),
        help="comma-separated interior knots of |dv| [m/s] of the piecewise characteristic",
    )  # fmt: skip
    parser.add_argument(
        "--variables", default="k_rebound,k_compression",
        help="with --damper demic-belingardi, comma-separated: k_rebound, k_compression, k4",
    )  # fmt: skip
    parser.add_argument(
        "--comfort-limit", "--comfort", dest="comfort", type=float, default=0.63,
        help="limit of the Wk-weighted RMS body acceleration [m/s^2]",
    )  # fmt: skip
    parser.add_argument("--tyre-load", type=float, default=1 / 3, help="limit of RMS dynamic / static tyre load [-]")
    parser.add_argument("--travel-rms", type=float, help="limit of the RMS suspension travel [m]")
    parser.add_argument("--travel-peak", type=float, help="limit of the peak suspension travel [m]")
    parser.add_argument("--step", type=float, default=0.002, help="RK4 step of the optimiser's model [s]")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Solve the design the options ask for, write design.toml and result.json, print the summary."""
    from .. import Scenario
    from ..road import road_from_name
    from .problem import DamperDesign
    from .verify import verify_design

    try:
        limits = DesignLimits(
            weighted_acceleration_rms=args.comfort,
            tyre_load_ratio=args.tyre_load,
            travel_rms=args.travel_rms,
            travel_peak=args.travel_peak,
        )
    except InputError as err:
        raise InputError(err.reason, source=LIMIT_OPTIONS.get(err.key or "", "limits"), key=err.key) from None
    out = Path(args.out)
    if out.suffix == ".toml":
        raise InputError("--out is a folder (design.toml and result.json are written into it)", source="--out")
    check_output_directory(out, "--out")  # before the solve, which takes seconds to minutes
    scenario = Scenario(
        vehicle=args.vehicle,
        mileage_km=args.mileage,
        speed=args.speed,
        road=road_from_name(args.road, args.speed, args.duration, seed=args.seed),
        duration=args.duration,
    )
    if args.damper == "piecewise":
        design = DamperDesign.piecewise(scenario, _knots(args.knots), limits=limits, step=args.step)
    else:
        variables = tuple(v.strip() for v in args.variables.split(",") if v.strip())
        design = DamperDesign(scenario, variables=variables, limits=limits, step=args.step)
    result = design.solve()
    check = verify_design(result, scenario, length_factor=1.0)
    toml_path = result.write_toml(out / "design.toml")
    account = {
        "objective_W": result.objective,
        "wk_rms_m_s2": result.constraints["weighted_acceleration_rms"],
        "tyre_load_rms_rel": result.constraints["tyre_load_ratio"],
        "travel_rms_m": result.constraints["travel_rms"],
        "travel_peak_m": result.constraints["travel_peak"],
        "limits": {key: getattr(limits, key) for key in LIMIT_OPTIONS},
        "solver": {"name": "ipopt", "status": result.status, "converged": result.converged,
                   "iterations": result.iterations, "time_s": result.solve_time},
        "core_resimulation": {"objective_W": check.design_drive.heat, **check.design_drive.metrics},
        "initial": {"objective_W": result.initial_objective, **result.initial_constraints},
        "design": {"damper": args.damper, "values_SI": dict(result.values)},
        "drive": {"vehicle": str(args.vehicle), "speed_m_s": args.speed, "mileage_km": args.mileage,
                  "road": args.road, "seed": args.seed, "duration_s": args.duration, "rk4_step_s": args.step},
    }  # fmt: skip
    json_path = out / "result.json"
    try:
        write_text_atomic(json_path, json.dumps(account, indent=2) + "\n")
    except OSError as err:
        raise OutputPathError(f"cannot write {json_path}: {err.strerror}") from None
    print(result.summary())
    print(f"core re-simulation: heat {check.design_drive.heat:.5g} W, "
          f"Wk RMS {check.design_drive.metrics['weighted_acceleration_rms']:.5g} m/s^2")  # fmt: skip
    print(f"wrote {toml_path} and {json_path}")
    return 0


def _knots(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(k) for k in text.split(",") if k.strip())
    except ValueError:
        raise InputError(f"knots must be comma-separated numbers [m/s], got {text!r}", source="--knots") from None
