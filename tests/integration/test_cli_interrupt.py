"""Ctrl-C leaves no partial output: the CLI in a subprocess, interrupted while it writes its CSV,
exits with status 130 and one line, and neither the CSV, its sidecar nor a temporary remains."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest
import shockheat.simulation
from shockheat.cli import main
from shockheat.io import read_measurement


def _interrupt_while_writing(folder, duration: float) -> tuple[int, str]:
    """Run ``simulate --out`` in a subprocess, send SIGINT as soon as its writer's temporary
    appears beside the target; return the exit status and stderr."""
    argv = ["simulate", "--method", "rk4", "--duration", f"{duration:g}", "--dt", "0.001",
            "--out", str(folder / "long.csv")]  # fmt: skip
    # SIGINT at its default in the child, as in a terminal: a test run started in the background
    # of a non-interactive shell inherits SIGINT ignored, and Python keeps it ignored.
    process = subprocess.Popen([sys.executable, "-m", "shockheat.cli", *argv],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))  # fmt: skip
    deadline = time.monotonic() + 300
    try:
        while not list(folder.glob(".long.csv.*")) and process.poll() is None:
            assert time.monotonic() < deadline, "never started writing"
            time.sleep(0.001)
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=300)
    finally:
        if process.poll() is None:
            process.kill()
    return process.returncode, err


def test_ctrl_c_while_simulate_writes_leaves_no_file(tmp_path):
    # A 1 ms output step gives 1000 rows of 19 channels per simulated second: seconds of writing.
    # On a loaded machine the writer may finish before the signal lands; then the same run is
    # tried longer (the files it left must be complete), up to three times.
    for attempt, duration in enumerate((120.0, 360.0, 1080.0)):
        folder = tmp_path / f"attempt{attempt}"
        folder.mkdir()
        status, err = _interrupt_while_writing(folder, duration)
        if status == 0:  # not interrupted: the CSV and its sidecar are both whole
            assert sorted(p.name for p in folder.iterdir()) == ["long.csv", "long.json"], err
            assert read_measurement(folder / "long.csv").t[-1] == pytest.approx(duration)
            continue
        assert status == 130, err
        assert err.strip() == "shockheat: interrupted (no partial output was left)", err
        assert sorted(p.name for p in folder.iterdir()) == []
        return
    pytest.fail("the writer finished before SIGINT in every attempt")


def test_ctrl_c_during_the_run_exits_130_with_one_line(tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(shockheat.simulation, "simulate_to_file", interrupted)  # the streamed run of --out
    assert main(["simulate", "--out", str(tmp_path / "run.csv")]) == 130
    assert capsys.readouterr().err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("failure", [KeyboardInterrupt, OSError])
def test_a_failure_inside_a_write_removes_the_temporary_and_keeps_the_old_file(failure, tmp_path):
    from shockheat.io.output import atomic_files

    csv, sidecar = tmp_path / "run.csv", tmp_path / "run.json"
    csv.write_text("old\n")
    with pytest.raises(failure), atomic_files(csv, sidecar) as (csv_tmp, sidecar_tmp):
        csv_tmp.write_text("new, half written")
        raise failure()
    # Independent check: the directory holds exactly the file that was there before, unchanged.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run.csv"]
    assert csv.read_text() == "old\n"
