"""Long runs: integrated in segments that continue the state, streamed to files, step budgets.

Expected values come from independent paths: the in-memory run of the same scenario (the file
must be its bytes whatever way the samples reach the writer), the full file for a decimated
one, the plain CSV for the gzip one, and the step count of a run that succeeded for the budget.
"""

from __future__ import annotations

import dataclasses
import gzip
import os
from pathlib import Path

import numpy as np
import pytest
from shockheat.cli import main
from shockheat.errors import MeasurementFileError, OutputPathError
from shockheat.io import read_measurement
from shockheat.io.stream import MeasurementWriter
from shockheat.road import FlatRoad
from shockheat.simulation import Scenario, core_request, simulate, simulate_to_file

# 12 s of RK4 in segments of 2.5 s: five segments, the last one shorter.
SEGMENTED = Scenario(duration=12.0, segment_duration=2.5, method="rk4")


@pytest.fixture(scope="module")
def segmented_run():  # type: ignore[no-untyped-def]
    return simulate(SEGMENTED)


def test_segments_continue_the_state_and_the_quadratures(segmented_run) -> None:  # type: ignore[no-untyped-def]
    r = segmented_run
    assert r.stats["segments"] == 5
    # every sample once, on the one output grid
    np.testing.assert_array_equal(r.t, np.arange(1201) * 0.01)
    # One segment, the same RK4 steps: a restart that lost the state or the quadratures A, W_road
    # would move them by their whole value; continuing moves them by round-off of the time grid.
    whole = simulate(Scenario(duration=12.0, segment_duration=12.0, method="rk4"))
    assert whole.stats["segments"] == 1
    for name in ("A", "W_road", "z1", "z2", "E"):
        scale = np.max(np.abs(whole[name]))
        assert np.max(np.abs(r[name] - whole[name])) < 1e-9 * scale, name
    assert r.mean_heat_flux == pytest.approx(whole.mean_heat_flux, rel=1e-9)


@pytest.mark.parametrize("suffix", [".csv", ".csv.gz"])
def test_streamed_file_is_the_same_whatever_the_chunks(tmp_path: Path, segmented_run, suffix: str) -> None:  # type: ignore[no-untyped-def]
    streamed = simulate_to_file(SEGMENTED, tmp_path / f"streamed{suffix}")
    in_memory = segmented_run.to_csv(tmp_path / f"memory{suffix}")
    reference = in_memory.read_bytes()
    assert streamed.path is not None and streamed.path.read_bytes() == reference
    assert (tmp_path / "streamed.json").read_text() == (tmp_path / "memory.json").read_text()
    # the same samples cut into blocks of 1, 7 and 1000 rows
    r = segmented_run
    names = list(r.channels)
    for size in (1, 7, 1000):
        path = tmp_path / f"chunks{size}{suffix}"
        with MeasurementWriter(path, names, r.units, {"kind": "vehicle"}) as writer:
            for first in range(0, r.t.size, size):
                block = slice(first, first + size)
                writer.write(first, r.t[block], {n: r[n][block] for n in names})
            writer.commit()
        assert path.read_bytes() == reference, size
    assert streamed.mean_heat_flux == r.mean_heat_flux
    assert streamed.samples == r.t.size


def test_gzip_reads_as_the_plain_file(tmp_path: Path, segmented_run) -> None:  # type: ignore[no-untyped-def]
    plain = read_measurement(segmented_run.to_csv(tmp_path / "run.csv"))
    packed_path = segmented_run.to_csv(tmp_path / "run.csv.gz")
    assert gzip.decompress(packed_path.read_bytes()) == (tmp_path / "run.csv").read_bytes()
    packed = read_measurement(packed_path)
    np.testing.assert_array_equal(packed.t, plain.t)
    for name in plain.channels:
        np.testing.assert_array_equal(packed[name], segmented_run[name])  # 17 digits read back bit for bit
    assert packed.metadata["vehicle"] == "zastava1100-consistent"  # the sidecar run.json is found
    truncated = tmp_path / "cut.csv.gz"
    truncated.write_bytes(packed_path.read_bytes()[:-100])
    with pytest.raises(MeasurementFileError, match=r"cut\.csv\.gz.*not a complete gzip file"):
        read_measurement(truncated)


def test_decimated_file_keeps_every_nth_sample(tmp_path: Path, segmented_run) -> None:  # type: ignore[no-untyped-def]
    run = simulate_to_file(SEGMENTED, tmp_path / "every7.csv", every=7)
    m = read_measurement(tmp_path / "every7.csv")
    np.testing.assert_array_equal(m.t, segmented_run.t[::7])
    np.testing.assert_array_equal(m["A"], segmented_run["A"][::7])
    assert run.samples == len(segmented_run.t[::7])


def test_parquet_needs_pyarrow_or_says_so(tmp_path: Path, segmented_run) -> None:  # type: ignore[no-untyped-def]
    try:
        import pyarrow.parquet as pq
    except ImportError:
        with pytest.raises(OutputPathError, match=r"run\.parquet: writing Parquet needs the optional package pyarrow"):
            segmented_run.to_csv(tmp_path / "run.parquet")
        assert not list(tmp_path.iterdir())  # nothing left behind
        return
    table = pq.read_table(segmented_run.to_csv(tmp_path / "run.parquet"))
    np.testing.assert_array_equal(table.column("A [J]").to_numpy(), segmented_run["A"])


def test_unknown_data_file_type_refused_before_the_run(tmp_path: Path) -> None:
    with pytest.raises(MeasurementFileError, match=r"run\.txt: unknown data file type"):
        simulate_to_file(Scenario(duration=1.0), tmp_path / "run.txt")


def test_failed_stream_leaves_no_file(tmp_path: Path) -> None:
    # A budget of 10 CVODES steps for the whole run cannot reach the end of the first segment.
    with pytest.raises(RuntimeError, match=r"CV_TOO_MUCH_WORK"):
        simulate_to_file(Scenario(duration=5.0, max_steps=10), tmp_path / "run.csv")
    assert not list(tmp_path.iterdir())


def test_max_steps_caps_the_whole_run_across_segments() -> None:
    # sigma_dz fixed: one pass (the cap holds per pass, and an iterated sigma_dz's first pass may take more steps)
    base = Scenario(duration=6.0, segment_duration=2.0, parameters={"sigma_dz": 0.005})
    steps = simulate(base).stats["steps"]  # the steps the three segments took together
    assert simulate(dataclasses.replace(base, max_steps=int(steps))).stats["steps"] == steps
    with pytest.raises(RuntimeError, match=r"CV_TOO_MUCH_WORK") as err:
        simulate(dataclasses.replace(base, max_steps=int(steps) - 1))
    assert "zastava1100-consistent at 10 m/s" in str(err.value)  # the scenario named


def test_default_budget_is_per_simulated_second() -> None:
    # None: the core's per-second budget (20 000 steps per simulated second by default), but at
    # least 500 000 steps a segment (short runs at tight tolerances).
    _, short = core_request(Scenario(duration=10.0, road=FlatRoad()))
    assert short.max_steps == 500_000
    _, long = core_request(Scenario(duration=400.0, max_steps_per_second=1e5, road=FlatRoad()))
    assert long.max_steps is None and long.max_steps_per_second == 1e5
    assert long.as_kwargs()["max_steps"] is None


def test_cli_streams_with_the_options(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run.csv.gz"
    argv = ["simulate", "--duration", "3", "--method", "rk4", "--segment-duration", "1", "--every", "5",
            "--max-steps-per-second", "30000", "--out", str(out), "--no-progress"]  # fmt: skip
    assert main(argv) == 0
    m = read_measurement(out)
    reference = simulate(Scenario(duration=3.0, method="rk4", segment_duration=1.0))
    np.testing.assert_array_equal(m["A"], reference["A"][::5])
    captured = capsys.readouterr()
    assert f"wrote {out} (61 samples" in captured.out
    assert "warning" not in captured.err  # the consistent set stays in the physical range


def test_cli_refuses_a_bad_every() -> None:
    with pytest.raises(SystemExit):
        main(["simulate", "--every", "0"])


def test_a_drive_longer_than_the_old_whole_run_budget_reaches_its_end() -> None:
    # The consistent set on the default road takes about 1 270 BDF steps per simulated second:
    # 450 s need more than the 500 000 steps that once capped a whole run (it stopped near 400 s).
    r = simulate(Scenario(duration=450.0, parameters={"sigma_dz": 0.002}, multistep="bdf"))
    assert r.t[-1] == pytest.approx(450.0)
    assert r.stats["steps"] > 500_000
    assert r.warnings == []


@pytest.mark.skipif(
    not os.environ.get("SHOCKHEAT_LONG_TESTS"), reason="an hour's drive (minutes); set SHOCKHEAT_LONG_TESTS=1"
)
def test_cli_hour_long_drive_with_the_defaults(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--vehicle", "zastava1100-consistent", "--duration", "3600", "--no-progress"]) == 0
    out = capsys.readouterr()
    assert "mean heat flux Psr = " in out.out and "warning" not in out.err


def test_interrupted_stream_leaves_the_old_file_and_no_partial_one(tmp_path: Path) -> None:
    target = tmp_path / "run.csv"
    target.write_text("t [s]\n0\n1\n")  # an earlier file at the target, kept until a new one is complete

    def interrupt(simulated: float, total: float) -> None:
        raise KeyboardInterrupt  # Ctrl-C after the first segment, with its rows already written

    with pytest.raises(KeyboardInterrupt):
        simulate_to_file(Scenario(duration=3.0, segment_duration=1.0, method="rk4"), target, progress=interrupt)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]
    assert target.read_text() == "t [s]\n0\n1\n"


@pytest.mark.parametrize("suffix", [".csv", ".csv.gz"])
def test_writer_interrupted_while_opening_leaves_no_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, suffix: str
) -> None:
    """A Ctrl-C inside the constructor (its temporary file made, the caller's ``with`` not yet
    entered, so no ``__exit__`` will run) removes the temporary file itself."""

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr("shockheat.io.stream.io.TextIOWrapper", interrupted)
    with pytest.raises(KeyboardInterrupt):
        MeasurementWriter(tmp_path / f"run{suffix}", ["z2"], {"z2": "m"}, {"kind": "vehicle"})
    assert list(tmp_path.iterdir()) == []
