"""Command line: ``shockheat simulate``, ``shockheat reproduce-paper``, ``shockheat demo`` and listings."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from .road.names import ROAD_NAMES_HELP, road_from_name

if TYPE_CHECKING:
    from .reproduction import StudyConfig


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


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .simulation import Scenario, simulate

    road_step = Scenario.road_step  # the core's road-table step [s] (the Scenario default)
    road = road_from_name(args.road, speed=args.speed, duration=args.duration, road_step=road_step, seed=args.seed)
    scenario = Scenario(
        vehicle=args.vehicle, mileage_km=args.mileage, speed=args.speed, road=road,
        duration=args.duration, output_step=args.dt, effects=tuple(args.effect), method=args.method,
        parameters=dict(args.set),
    )  # fmt: skip
    start = time.perf_counter()
    result = simulate(scenario)
    elapsed = time.perf_counter() - start
    if args.out:
        result.to_csv(args.out)
        print(f"wrote {args.out} ({len(result.t)} samples, {len(result.channels)} channels)")
    if args.plot:
        from .plots import plot_channels

        mm = (1e3, "mm")
        plot_channels([result], ["zr", "z1", "z2", "F_sh", "P"], args.plot, title=f"{args.vehicle}, {args.speed:g} m/s",
                      scale={"zr": mm, "z1": mm, "z2": mm})  # fmt: skip
        print(f"wrote {args.plot}")
    print(f"mean heat flux Psr = {result.mean_heat_flux:.3f} W  (sigma_dz = {result.sigma_dz * 1e3:.3f} mm, "
          f"{elapsed * 1e3:.0f} ms)")  # fmt: skip
    return 0


def _cmd_export_c(args: argparse.Namespace) -> int:
    from .codegen import identifier
    from .embed import export_c
    from .simulation import Scenario

    scenario = Scenario(vehicle=args.vehicle, mileage_km=args.mileage, effects=tuple(args.effect),
                        parameters=dict(args.set))  # fmt: skip
    model = scenario.model()
    files = export_c(model, Path(args.out), [float(v) for v in scenario.parameter_vector(model)])
    print(f"exported {identifier(model)} to {args.out}: " + ", ".join(p.name for p in files.values()))
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    run_demo(Path(args.out))
    return 0


def study_config_from_args(args: argparse.Namespace) -> StudyConfig:
    """The :class:`~shockheat.reproduction.StudyConfig` of ``reproduce-paper``'s options."""
    from .reproduction import StudyConfig

    changes = {}
    for name in ("duration", "settle", "sweep_duration", "averages", "overlap", "road", "seed", "threads", "dpi"):
        value = getattr(args, name, None)
        if value is not None:
            changes[name] = value
    if args.speeds is not None:
        changes["speeds"] = tuple(args.speeds)
    if args.readings is not None:
        changes["readings"] = tuple(r for r in args.readings.split(",") if r)
    config = StudyConfig.quick(**changes) if args.quick else StudyConfig(**changes)
    config.validate()
    return config


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from .reproduction import run_study

    run_study(study_config_from_args(args), Path(args.out))
    return 0


def _cmd_optimize(args: argparse.Namespace) -> int:
    from .optimize.command import run

    return run(args)


def _cmd_list(args: argparse.Namespace) -> int:
    from .model import BASE_PARAMETERS, registered_effects
    from .parameters import available_parameter_sets, load_parameter_set

    print("parameter sets:")
    for name in available_parameter_sets():
        print(f"  {name}: {load_parameter_set(name).description}")
    print("effects:")
    for name, cls in registered_effects().items():
        print(f"  {name}: {(cls.__doc__ or '').strip().splitlines()[0]}")
    print("parameters (--set NAME=VALUE, SI units, bounds):")
    for owner, quantities in [("base model", BASE_PARAMETERS)] + [
        (n, c.parameters) for n, c in registered_effects().items()
    ]:
        for q in quantities:
            print(f"  {q.name} [{q.unit}] in [{q.lower:g}, {q.upper:g}] ({owner}): {q.description}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="shockheat", description="Thermal load of shock absorbers.")
    sub = parser.add_subparsers(dest="command", required=True)

    sim = sub.add_parser("simulate", help="simulate one drive, write a measurement-format CSV")
    sim.add_argument("--vehicle", default="zastava1100-paper", help="parameter-set name or TOML path")
    sim.add_argument("--speed", type=float, default=10.0, help="vehicle speed [m/s]")
    sim.add_argument("--mileage", type=float, default=0.0, help="mileage [km] (degradation, eq. 11)")
    sim.add_argument("--road", default="good-asphalt", help=f"road name: {ROAD_NAMES_HELP}")
    sim.add_argument("--seed", type=int, default=0, help="seed of the road's random phases")
    sim.add_argument("--duration", type=float, default=10.24, help="simulated time [s]")
    sim.add_argument("--dt", type=float, default=0.01, help="output step [s]")
    sim.add_argument("--effect", action="append", default=[], help="add an effect by name (repeatable)")
    sim.add_argument("--set", action="append", default=[], type=parameter_setting, metavar="NAME=VALUE", help=SET_HELP)
    sim.add_argument("--method", default="cvodes", choices=("cvodes", "rk4"), help="integrator")
    sim.add_argument("--out", help="CSV file to write (with a JSON sidecar)")
    sim.add_argument("--plot", help="PNG file to write: road, wheel, body, damper force, heat flux against time")
    sim.set_defaults(func=_cmd_simulate)

    demo = sub.add_parser("demo", help="the main job: the paper reproduction study (as reproduce-paper)")
    demo.add_argument("--out", default="out/paper_reproduction", help="output folder")
    demo.set_defaults(func=_cmd_demo)

    exp = sub.add_parser("export-c", help="write the model as standalone C with an example program")
    exp.add_argument("--out", required=True, help="output folder")
    exp.add_argument("--vehicle", default="zastava1100-paper", help="parameter-set name or TOML path")
    exp.add_argument("--mileage", type=float, default=0.0, help="mileage [km] of the embedded parameters")
    exp.add_argument("--effect", action="append", default=[], help="add an effect by name (repeatable)")
    exp.add_argument("--set", action="append", default=[], type=parameter_setting, metavar="NAME=VALUE", help=SET_HELP)
    exp.set_defaults(func=_cmd_export_c)

    rep = sub.add_parser(
        "reproduce-paper", help="the paper's cases B-E, Figures 3-9, Psr table, readings sweep, REPORT.md"
    )
    rep.add_argument("--out", default="out/paper_reproduction", help="output folder (figures/, tables/, REPORT.md)")
    rep.add_argument("--quick", action="store_true", help="short records and three readings (a smoke run, seconds)")
    rep.add_argument(
        "--duration", type=float, help="analysed record of each main case [s] (default 2621.44 = 256 x 1024 x 0.01)"
    )
    rep.add_argument("--settle", type=float, help="simulated and discarded before each record [s] (default 40.96)")
    rep.add_argument(
        "--sweep-duration", type=float, help="analysed record of each sweep and mileage case [s] (default 163.84)"
    )
    rep.add_argument("--averages", type=int, help="segments the main spectral analysis must have (default 256)")
    rep.add_argument("--overlap", type=float, help="segment overlap fraction (default 0)")
    rep.add_argument("--road", help=f"road of the main cases: {ROAD_NAMES_HELP} (default iso-A)")
    rep.add_argument(
        "--speeds", type=float, nargs=2, metavar=("HIGH", "LOW"), help="speeds of B/C and D/E [m/s] (default 35 10)"
    )
    rep.add_argument("--readings", help="comma-separated reading keys to sweep (default: all)")
    rep.add_argument("--seed", type=int, help="seed of the road's random phases (default 1)")
    rep.add_argument("--threads", type=int, help="simulation threads (default 2)")
    rep.add_argument("--dpi", type=int, help="figure resolution (default 100)")
    rep.set_defaults(func=_cmd_reproduce)

    from .optimize.command import add_parser as add_optimize_parser

    add_optimize_parser(sub).set_defaults(func=_cmd_optimize)

    lst = sub.add_parser("list", help="list the available parameter sets and the registered effects")
    lst.set_defaults(func=_cmd_list)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, FileNotFoundError, RuntimeError) as err:
        print(f"shockheat: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
