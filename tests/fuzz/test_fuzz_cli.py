"""Property-based fuzzing of the command line: every option string either runs or ends in an
error message on stderr (exit status 2), never in a traceback or another exception.

The runs are kept short: a fuzzed duration or output step that would ask for a long run (which is
the user's right, not an error) is replaced by a short one, so the deadline only catches hangs.
"""

import contextlib
import io
import math
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import pytest
from hypothesis import example, given
from hypothesis import strategies as st
from shockheat.cli import main

TEXT_VALUES = st.one_of(
    st.sampled_from(["", " ", "-1", "0", "nan", "inf", "-inf", "1e999", "1e-300", "abc", "--", "-", "3,5", "0x1f"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-(10**25), max_value=10**25).map(str),
    st.text(max_size=12),
)
ROADS = st.one_of(
    st.sampled_from(["flat", "good-asphalt", "iso-A", "iso-h", "iso-Z", "iso-", "x.csv", "."]), TEXT_VALUES
)
#: Vehicle names and paths; one naming a directory (``""``, ``"."``) is tested on its own below.
VEHICLES = st.one_of(st.sampled_from(["zastava1100-paper", "zastava1100-consistent", "no-such", "x.toml"]),
                     TEXT_VALUES).filter(lambda v: not Path(v).is_dir())  # fmt: skip
EFFECTS = st.one_of(st.sampled_from(["coulomb_friction", "tyre_damping", "damper_temperature", "magic"]), TEXT_VALUES)


def short(value: str, longest: float, shortest: float) -> str:
    """``value`` unless it is a number that would make a long run; then a short valid one."""
    try:
        number = float(value)
    except ValueError:
        return value
    if math.isfinite(number) and (number > longest or 0 < number < shortest):
        return repr(longest)
    return value


#: Output paths; unwritable ones (a directory, a path under a file) are tested on their own below.
OUTPUTS = st.sampled_from(["{tmp}/run.csv", "{tmp}/missing/dir/run.csv", "{tmp}/run"])


@st.composite
def simulate_argv(draw: st.DrawFn) -> list[str]:
    options = {"--duration": "0.05", "--dt": "0.01", "--road": "flat"}
    fuzzed = {
        "--vehicle": VEHICLES, "--speed": TEXT_VALUES, "--mileage": TEXT_VALUES, "--road": ROADS,
        "--seed": TEXT_VALUES, "--duration": TEXT_VALUES, "--dt": TEXT_VALUES, "--effect": EFFECTS,
        "--method": st.sampled_from(["cvodes", "rk4", "euler", ""]), "--out": OUTPUTS, "--plot": OUTPUTS,
    }  # fmt: skip
    for name in draw(st.lists(st.sampled_from(sorted(fuzzed)), min_size=1, max_size=3, unique=True)):
        options[name] = draw(fuzzed[name])
    options["--duration"] = short(options["--duration"], 0.1, 1e-3)
    options["--dt"] = short(options["--dt"], 0.05, 1e-3)
    argv = ["simulate"]
    for name, value in options.items():
        argv += [name, value]
    return argv


def run_cli(argv: list[str]) -> tuple[int, str]:
    """Exit status and stderr of ``shockheat argv``; any exception but SystemExit propagates."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            status = main(argv)
        except SystemExit as exc:  # argparse: usage errors exit 2, --help exits 0
            status = exc.code if isinstance(exc.code, int) else 2
    return status, err.getvalue()


def check(argv: list[str]) -> None:
    status, stderr = run_cli(argv)
    assert status in (0, 2), (argv, status)
    if status:
        assert "error:" in stderr and "Traceback" not in stderr, (argv, stderr)


@pytest.fixture(scope="module")
def compiled_models() -> None:
    """Compile, before the clock runs, every model the fuzzed options can ask for (each vehicle's
    structure with each named effect): a first compilation takes seconds, which is no hang."""
    from shockheat import Scenario
    from shockheat.codegen import compile_model

    for vehicle in ("zastava1100-paper", "zastava1100-consistent"):
        for effect in ("coulomb_friction", "tyre_damping", "damper_temperature"):
            compile_model(Scenario(vehicle=vehicle, effects=(effect,)).model())


@given(argv=simulate_argv())
@example(argv=["simulate", "--duration", "0.05", "--dt", "0.01", "--road", "flat", "--speed", "2.225073858507e-311"])
def test_simulate_options_run_or_end_in_an_error_message(argv, compiled_models):
    with tempfile.TemporaryDirectory() as tmp:
        try:
            check([a.replace("{tmp}", tmp) for a in argv])
        finally:
            plt.close("all")  # every example starts without open figures (a failed --plot is tested below)


@given(tokens=st.lists(st.one_of(st.sampled_from(["simulate", "list", "export-c", "reproduce-paper", "demo", "--help",
                                                  "--out", "--quick", "--speed", "-x", "--vehicle"]),
                                 TEXT_VALUES), max_size=4))  # fmt: skip
@example(tokens=[])
@example(tokens=["list"])
def test_arbitrary_tokens_never_raise(tokens):
    # Commands that would start real work are left to the option-level test above.
    if any(t in ("reproduce-paper", "demo", "export-c") for t in tokens[:1]) and "--help" not in tokens:
        tokens = ["--bogus", *tokens]
    if tokens[:1] == ["simulate"]:
        tokens = [*tokens, "--duration", "0.05", "--road", "flat", "--bogus-option"]
    check(tokens)


@pytest.mark.parametrize("target", ["{tmp}", "{tmp}/a-file/run.csv"], ids=["a-directory", "under-a-file"])
def test_unwritable_output_path_is_an_error_message(tmp_path, target):
    (tmp_path / "a-file").write_text("not a folder", encoding="utf-8")
    argv = ["simulate", "--duration", "0.05", "--road", "flat", "--out", target.format(tmp=tmp_path)]
    status, stderr = run_cli(argv)
    assert status == 2 and "error:" in stderr


@pytest.mark.parametrize("vehicle", ["", ".", "{tmp}"], ids=["empty", "dot", "a-directory"])
def test_vehicle_naming_a_directory_is_an_error_message(tmp_path, vehicle):
    argv = ["simulate", "--duration", "0.05", "--road", "flat", "--vehicle", vehicle.format(tmp=tmp_path)]
    status, stderr = run_cli(argv)
    assert status == 2 and "error:" in stderr


def test_failed_plot_closes_its_figure(tmp_path):
    plt.close("all")
    argv = ["simulate", "--duration", "0.05", "--road", "flat", "--plot", str(tmp_path / "run.unknown-format")]
    status, stderr = run_cli(argv)
    assert status == 2 and "error:" in stderr
    assert plt.get_fignums() == []
