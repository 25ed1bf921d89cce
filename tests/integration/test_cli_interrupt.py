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


def test_ctrl_c_while_simulate_writes_leaves_no_file(tmp_path):
    out = tmp_path / "long.csv"
    # 120 s at a 1 ms output step: 120 001 rows of 19 channels, seconds of writing to interrupt.
    argv = ["simulate", "--method", "rk4", "--duration", "120", "--dt", "0.001", "--out", str(out)]
    process = subprocess.Popen([sys.executable, "-m", "shockheat.cli", *argv],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    deadline = time.monotonic() + 300
    try:
        # The writer's temporary beside the target shows that writing has started.
        while not list(tmp_path.glob(".long.csv.*")):
            assert process.poll() is None, f"finished before it was interrupted: {process.communicate()}"
            assert time.monotonic() < deadline, "never started writing"
            time.sleep(0.002)
        process.send_signal(signal.SIGINT)
        _, err = process.communicate(timeout=120)
    finally:
        if process.poll() is None:
            process.kill()
    assert process.returncode == 130, err
    assert err.strip() == "shockheat: interrupted (no partial output was left)", err
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_ctrl_c_during_the_run_exits_130_with_one_line(tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(shockheat.simulation, "simulate", interrupted)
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
