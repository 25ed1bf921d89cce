"""The progress line: silent unless asked or on a terminal, simulated time / total and the rate."""

from __future__ import annotations

import io

import pytest
from shockheat.simulation import ProgressBar, Scenario, simulate_many


def test_line_states_simulated_time_total_and_rate() -> None:
    bar = ProgressBar(stream=io.StringIO(), enabled=True, delay=0.0)
    line = bar.line(900.0, 3600.0, elapsed=3.0)  # 900 s simulated in 3 s of wall time: 300 s/s
    assert "simulated 900.0 / 3600.0 s" in line and " 25 %" in line
    assert "300 s/s" in line and "eta 9 s" in line  # 2700 s left at 300 s/s


def test_silent_when_not_a_terminal_unless_asked() -> None:
    quiet = io.StringIO()  # StringIO.isatty() is False
    bar = ProgressBar(stream=quiet, delay=0.0)
    bar(1.0, 2.0)
    bar.close()
    assert quiet.getvalue() == ""
    loud = io.StringIO()
    bar = ProgressBar(stream=loud, enabled=True, delay=0.0, interval=0.0)
    bar(1.0, 2.0)
    bar(2.0, 2.0)
    bar.close()
    assert loud.getvalue().count("\r") == 2 and loud.getvalue().endswith("\n")


def test_silent_for_runs_shorter_than_the_delay() -> None:
    stream = io.StringIO()
    bar = ProgressBar(stream=stream, enabled=True, delay=3600.0)
    bar(1.0, 2.0)
    assert stream.getvalue() == ""


def test_simulate_many_reports_simulated_time_per_segment() -> None:
    calls: list[tuple[float, float]] = []
    # fixed sigma_dz: one pass; 3 s in segments of 1 s, two scenarios of one batch
    scenarios = [Scenario(duration=3.0, segment_duration=1.0, parameters={"sigma_dz": 0.004}, speed=v)
                 for v in (10.0, 20.0)]  # fmt: skip
    simulate_many(scenarios, progress=lambda done, total: calls.append((done, total)))
    assert [done for done, _ in calls] == pytest.approx([2.0, 4.0, 6.0])
    assert all(total == pytest.approx(6.0) for _, total in calls)
