"""Command line: ``simulate``, ``reproduce-paper``, ``demo``, ``optimize``, ``compare``, ``fit``, ``synth``,
``diagnose``, lists.

Every command that writes checks its output paths before any work starts
(:mod:`shockheat.io.output`); a user's mistake ends in one line ``shockheat: error: ...`` and
exit status 2, Ctrl-C in ``shockheat: interrupted`` and status 130, with no partial file left
(:func:`shockheat.cli_options.report_user_errors`).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from .cli_options import (
    SET_HELP,
    SIGNAL_HELP,
    DefaultsHelpFormatter,
    add_channel_option,
    add_integrator_options,
    nonnegative_int,
    parameter_setting,
    positive_float,
    read_mapped,
    report_user_errors,
    signal_setting,
)
from .io.output import check_output_directory, check_output_file
from .road.names import ROAD_NAMES_HELP, road_from_name

if TYPE_CHECKING:
    from .reproduction import StudyConfig

#: Vehicle of the commands when none is named: the physically consistent set.
DEFAULT_VEHICLE = "zastava1100-consistent"


def _positive_int(option: str) -> Callable[[str], int]:
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option} needs an integer >= 1, got {text!r}") from None
        if value < 1:
            raise argparse.ArgumentTypeError(f"{option} needs an integer >= 1, got {text!r}")
        return value

    return parse


def _cmd_simulate(args: argparse.Namespace) -> int:
    from .io.measurement import sidecar_path
    from .simulation import ProgressBar, Scenario, simulate, simulate_to_file

    if args.out:
        check_output_file(args.out, "--out", suffixes=(".csv", ".csv.gz", ".parquet"), what="measurement file")
        check_output_file(sidecar_path(args.out), "--out (its sidecar)")
    if args.plot:
        check_output_file(args.plot, "--plot", suffixes=(".png", ".pdf", ".svg"), what="figure")
    road_step = Scenario.road_step  # the core's road-table step [s] (the Scenario default)
    road = road_from_name(args.road, speed=args.speed, duration=args.duration, road_step=road_step, seed=args.seed)
    scenario = Scenario(
        vehicle=args.vehicle, mileage_km=args.mileage, speed=args.speed, road=road,
        duration=args.duration, output_step=args.dt, effects=tuple(args.effect), method=args.method,
        multistep=args.multistep, parameters=dict(args.set), label=f"road {args.road} (seed {args.seed})",
        max_steps_per_second=args.max_steps_per_second, segment_duration=args.segment_duration,
        signals=dict(args.signal),
    )  # fmt: skip
    provenance: dict[str, object] = {"road_name": args.road, "road_seed": args.seed}  # what only the command line knows
    if args.signal:
        provenance["signals"] = [f"{name}={path}" for name, path in args.signal]
    bar = ProgressBar(enabled=args.progress)
    start = time.perf_counter()
    try:
        if args.plot:  # the figure needs the whole record in memory
            result = simulate(scenario)
            psr, sigma_dz, warnings = result.mean_heat_flux, result.sigma_dz, result.warnings
            if args.out:
                result.to_csv(args.out, every=args.every, metadata=provenance)
                print(f"wrote {args.out} ({len(result.t[:: args.every])} samples, {len(result.channels)} channels)")
        else:  # streamed: memory flat in the duration
            run = simulate_to_file(scenario, args.out, every=args.every, progress=bar, metadata=provenance)
            psr, sigma_dz, warnings = run.mean_heat_flux, run.sigma_dz, run.warnings
    finally:
        bar.close()
    elapsed = time.perf_counter() - start
    if args.plot:
        from .plots import plot_channels

        mm = (1e3, "mm")
        plot_channels([result], ["zr", "z1", "z2", "F_sh", "P"], args.plot,
                      title=f"{args.vehicle}, {args.speed:g} m/s, {args.mileage:,.0f} km, road {args.road}",
                      scale={"zr": mm, "z1": mm, "z2": mm})  # fmt: skip
        print(f"wrote {args.plot}")
    elif args.out:
        print(f"wrote {args.out} ({run.samples} samples, {len(scenario.model().output_names)} channels)")
    for warning in warnings:
        print(f"shockheat: warning: {warning}", file=sys.stderr)
    sigma = f"sigma_dz = {sigma_dz * 1e3:.3f} mm, " if sigma_dz is not None else ""
    print(f"mean heat flux Psr = {psr:.3f} W  ({sigma}{elapsed * 1e3:.0f} ms)")
    return 0


def _cmd_export_c(args: argparse.Namespace) -> int:
    from .codegen import identifier
    from .embed import export_c
    from .simulation import Scenario

    check_output_directory(args.out, "--out")
    scenario = Scenario(vehicle=args.vehicle, mileage_km=args.mileage, effects=tuple(args.effect),
                        parameters=dict(args.set))  # fmt: skip
    model = scenario.model()
    p = [float(v) for v in scenario.parameter_vector(model)]
    notes = []
    if scenario.parameter_set().sigma_dz == "iterate" and "sigma_dz" in model.parameter_names:
        sigma = p[model.parameter_names.index("sigma_dz")]
        notes.append(
            f"sigma_dz = {sigma:g} m is embedded as a fixed value: the parameter set {scenario.parameter_set().name} "
            "says 'iterate' (the standard deviation of the deflection dz, found by iterating simulations), "
            "which the example program does not do; edit P[] for the drive you run."
        )
    files = export_c(model, Path(args.out), p, notes=notes)
    print(f"exported {identifier(model)} to {args.out}: " + ", ".join(path.name for path in files.values()))
    for note in notes:
        print(f"note: {note}")
    return 0


def _cmd_demo(args: argparse.Namespace) -> int:
    from .demo import run_demo

    check_output_directory(args.out, "--out", subfolders=("figures", "tables"))
    run_demo(Path(args.out))
    return 0


def study_config_from_args(args: argparse.Namespace) -> StudyConfig:
    """The :class:`~shockheat.reproduction.StudyConfig` of ``reproduce-paper``'s options."""
    from .errors import InputError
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
    try:
        config.validate()
    except InputError as err:
        option = f"--{err.key.replace('_', '-')}" if err.key else None
        raise InputError(err.reason, source=option, key=err.key) from None
    return config


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from .reproduction import run_study

    config = study_config_from_args(args)  # every option checked before anything runs
    check_output_directory(args.out, "--out", subfolders=("figures", "tables"))
    run_study(config, Path(args.out))
    return 0


def _cmd_optimize(args: argparse.Namespace) -> int:
    from .optimize.command import run

    check_output_directory(args.out, "--out")
    return run(args)


def _cmd_compare(args: argparse.Namespace) -> int:
    from .compare import compare, summary_table, write_html_report, write_json
    from .io import check_output_directory, check_output_file, write_text_atomic

    if args.out:
        check_output_directory(args.out, "--out")
    if args.json:
        check_output_file(args.json, "--json", suffixes=(".json",), what="JSON report")
    if args.report:
        check_output_file(args.report, "--report", suffixes=(".html", ".htm"), what="HTML report")
    comparison = compare(read_mapped([args.data], args.channel)[0], vehicle=args.vehicle, effects=tuple(args.effect), kind=args.kind,
                         settle=args.settle, nonuniform="resample" if args.resample else "error",
                         default_inputs=args.default_inputs)  # fmt: skip
    table = summary_table(comparison)
    print(table, end="")
    images = None
    if args.out or args.report:
        from .compare.figures import render_figures, write_figures

        images = render_figures(comparison)  # drawn once for the folder and the report
    if args.out:
        written = write_figures(comparison, args.out, images)
        write_text_atomic(Path(args.out) / "summary.txt", table)
        print(f"wrote {len(written)} figures and summary.txt to {args.out}")
    if args.json:
        write_json(comparison, args.json)
        print(f"wrote {args.json}")
    if args.report:
        write_html_report(comparison, args.report, images, option="--report", command=_command_line(args))
        print(f"wrote {args.report}")
    return 0


def _command_line(args: argparse.Namespace) -> str:
    """The command line that ran, as a shell would take it (for a report's provenance)."""
    import shlex

    return shlex.join(["shockheat", *getattr(args, "argv", [])])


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
    print("command inputs (--signal NAME=FILE.csv, or the file's channel in compare; default, range):")
    for owner, cls in registered_effects().items():
        for q in cls.inputs:
            print(f"  {q.name} [{q.unit}] = {q.default:g} in [{q.lower:g}, {q.upper:g}] ({owner}): {q.description}")
    return 0


def _effect_names() -> str:
    from .model import registered_effects

    return ", ".join(registered_effects())


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="shockheat", description="Thermal load of shock absorbers.", formatter_class=DefaultsHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)
    effect_help = f"add an effect by name (repeatable): {_effect_names()}"

    def add_command(name: str, help: str) -> argparse.ArgumentParser:
        command: argparse.ArgumentParser = sub.add_parser(
            name, help=help, description=help, formatter_class=DefaultsHelpFormatter
        )
        return command

    sim = add_command("simulate", "simulate one drive, write a measurement-format CSV")
    sim.add_argument("--vehicle", default=DEFAULT_VEHICLE, help="parameter-set name or TOML path")
    sim.add_argument("--speed", type=positive_float, default=10.0, help="vehicle speed [m/s]")
    sim.add_argument("--mileage", type=float, default=0.0, help="mileage [km] (degradation, eq. 11)")
    sim.add_argument("--road", default="good-asphalt", help=f"road name: {ROAD_NAMES_HELP}")
    sim.add_argument("--seed", type=nonnegative_int, default=0, help="seed of the road's random phases")
    sim.add_argument("--duration", type=float, default=10.24, help="simulated time [s]")
    sim.add_argument("--dt", type=positive_float, default=0.01, help="output step [s]")
    sim.add_argument("--effect", action="append", default=[], help=effect_help)
    sim.add_argument("--set", action="append", default=[], type=parameter_setting, metavar="NAME=VALUE", help=SET_HELP)
    sim.add_argument("--signal", action="append", default=[], type=signal_setting, metavar="NAME=FILE.csv",
                     help=SIGNAL_HELP)  # fmt: skip
    add_integrator_options(sim)
    sim.add_argument(
        "--out", help="file to write, streamed as the run goes: .csv, .csv.gz or .parquet (with a JSON sidecar)"
    )
    sim.add_argument(
        "--every",
        type=_positive_int("--every"),
        default=1,
        metavar="N",
        help="write every N-th output sample (1: all)",
    )
    sim.add_argument(
        "--segment-duration",
        type=float,
        default=100.0,
        metavar="SECONDS",
        help="simulated time integrated per segment [s] (memory per segment)",
    )
    sim.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress line on stderr (default: on a terminal, for runs over 2 s of wall time)",
    )
    sim.add_argument("--plot", help="PNG file to write: road, wheel, body, damper force, heat flux against time")
    sim.set_defaults(func=_cmd_simulate)

    demo = add_command("demo", "the main job: the paper reproduction study (as reproduce-paper)")
    demo.add_argument("--out", default="out/paper_reproduction", help="output folder")
    demo.set_defaults(func=_cmd_demo)

    exp = add_command("export-c", "write the model as standalone C with an example program")
    exp.add_argument("--out", required=True, help="output folder")
    exp.add_argument("--vehicle", default=DEFAULT_VEHICLE, help="parameter-set name or TOML path")
    exp.add_argument("--mileage", type=float, default=0.0, help="mileage [km] of the embedded parameters")
    exp.add_argument("--effect", action="append", default=[], help=effect_help)
    exp.add_argument("--set", action="append", default=[], type=parameter_setting, metavar="NAME=VALUE", help=SET_HELP)
    exp.set_defaults(func=_cmd_export_c)

    # The study's options are judged by StudyConfig.validate (one place for the CLI and Python),
    # before anything runs; its messages name the option.
    rep = add_command("reproduce-paper", "the paper's cases B-E, Figures 3-9, Psr table, readings sweep, REPORT.md")
    rep.add_argument("--out", default="out/paper_reproduction", help="output folder (figures/, tables/, REPORT.md)")
    rep.add_argument("--quick", action="store_true", help="short records and three readings (a smoke run, seconds)")
    rep.add_argument(
        "--duration", type=float,
        help="analysed record of each main case [s] (default 2621.44 = 256 x 1024 x 0.01)",
    )  # fmt: skip
    rep.add_argument("--settle", type=float, help="simulated and discarded before each record [s] (default 40.96)")
    rep.add_argument(
        "--sweep-duration",
        type=float,
        help="analysed record of each sweep and mileage case [s] (default 163.84)",
    )
    rep.add_argument("--averages", type=int, help="segments the main spectral analysis must have (default 256)")
    rep.add_argument("--overlap", type=float, help="segment overlap fraction (default 0)")
    rep.add_argument("--road", help=f"road of the main cases: {ROAD_NAMES_HELP} (default iso-A)")
    rep.add_argument(
        "--speeds", type=float, nargs=2, metavar=("HIGH", "LOW"),
        help="speeds of B/C and D/E [m/s] (default 35 10)",
    )  # fmt: skip
    rep.add_argument("--readings", help="comma-separated reading keys to sweep (default: all)")
    rep.add_argument("--seed", type=int, help="seed of the road's random phases (default 1)")
    rep.add_argument("--threads", type=int, help="simulation threads (default 2)")
    rep.add_argument("--dpi", type=int, help="figure resolution [dots per inch] (default 100)")
    rep.set_defaults(func=_cmd_reproduce)

    from .optimize.command import add_parser as add_optimize_parser

    optimize = add_optimize_parser(sub, _defaults(sim))
    optimize.formatter_class = DefaultsHelpFormatter
    optimize.set_defaults(func=_cmd_optimize)

    cmp = add_command("compare", "compare the model with a measured file and locate where it fails")
    cmp.add_argument("data", help="measurement file (a table of columns with their units, optional JSON "
                     "sidecar; see --channel)")  # fmt: skip
    cmp.add_argument("--vehicle", help="parameter-set name or TOML path (default: the sidecar's, else "
                     "zastava1100-consistent)")  # fmt: skip
    cmp.add_argument("--effect", action="append", default=[], help="add an effect by name (repeatable)")
    cmp.add_argument("--kind", choices=("vehicle", "damper_dyno"), help="test kind (default: the sidecar's)")
    cmp.add_argument("--settle", type=float, help="settling window excluded from the start [s] (default: "
                     "10 body time constants for a vehicle, 0 for a dyno)")  # fmt: skip
    cmp.add_argument("--resample", action="store_true", help="put non-uniform sampling on the median step "
                     "(cubic spline) instead of refusing it")  # fmt: skip
    cmp.add_argument("--default-inputs", action="store_true", help="run an effect's command input (e.g. "
                     "I_valve) at its declared default when the file has no channel of its name")  # fmt: skip
    add_channel_option(cmp)
    cmp.add_argument("--out", help="folder for the figures (one PNG per view) and summary.txt")
    cmp.add_argument("--json", help="JSON file of every number")
    cmp.add_argument("--report", help="self-contained HTML report (.html): the verdict in plain words, the "
                     "tables and every figure, one file")  # fmt: skip
    cmp.set_defaults(func=_cmd_compare)

    from .fit.command import add_parser as add_fit_parser

    fit = add_fit_parser(sub, SET_HELP, parameter_setting)
    fit.formatter_class = DefaultsHelpFormatter

    from .diagnosis.command import add_parsers as add_diagnosis_parsers

    add_diagnosis_parsers(sub, fit, parameter_setting, SET_HELP)

    lst = add_command("list", "list the available parameter sets and the registered effects")
    lst.set_defaults(func=_cmd_list)
    return parser


def _defaults(parser: argparse.ArgumentParser) -> dict[str, object]:
    """The default of every option of ``parser``, by destination name."""
    return {action.dest: action.default for action in parser._actions if action.dest != "help"}


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (0, 2 for a user's error, 130 after Ctrl-C)."""
    args = build_parser().parse_args(argv)
    args.argv = list(sys.argv[1:] if argv is None else argv)
    return report_user_errors(lambda: args.func(args))


if __name__ == "__main__":
    raise SystemExit(main())
