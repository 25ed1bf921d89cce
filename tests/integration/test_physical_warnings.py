"""A run that leaves the physical range says so: on the result and on the command line.

Expected values come from outside the monitor: D* is the root of the tyre cubic's quadratic
factor c3 + c4 D + c5 D^2 by the quadratic formula with Table 1's c3, c4, c5; the injected share
of the damper's work and the tension share are recomputed here from the P and F_t channels.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from shockheat.cli import main
from shockheat.road import HarmonicRoad
from shockheat.simulation import TRAVEL_LIMIT, RangeMonitor, Scenario, simulate


@pytest.fixture(scope="module")
def literal():  # type: ignore[no-untyped-def]
    return simulate(Scenario(vehicle="zastava1100-paper", duration=10.24))


def test_literal_set_falls_into_the_far_rest_point(literal) -> None:  # type: ignore[no-untyped-def]
    p = literal.parameters
    d_star = (-p["c4"] + math.sqrt(p["c4"] ** 2 - 4 * p["c5"] * p["c3"])) / (2 * p["c5"])  # negative root nearest 0
    fall = next(w for w in literal.warnings if "far rest point" in w)
    assert f"D* = {d_star * 1e3:.2f} mm" in fall
    t_fall = float(literal.t[np.argmax(literal["D"] < d_star)])
    assert f"at t = {t_fall:.2f} s" in fall
    assert np.mean(literal["D"][-literal.t.size // 10 :]) < d_star  # it stays there


def test_literal_damper_injects_energy(literal) -> None:  # type: ignore[no-untyped-def]
    P = literal["P"]
    share = -np.sum(np.minimum(P, 0)) / np.sum(np.abs(P))
    injection = next(w for w in literal.warnings if "injects energy" in w)
    assert f"{100 * share:.2f} % of its absolute work" in injection
    assert f"{100 * np.mean(P < 0):.2f} % of the time" in injection
    travel = np.max(np.abs(literal["dz"]))
    assert travel > TRAVEL_LIMIT and f"suspension travel {travel * 1e3:.0f} mm" in " ".join(literal.warnings)


def test_consistent_set_has_no_warning() -> None:
    r = simulate(Scenario(duration=10.24))
    assert r.warnings == []
    assert np.all(r["P"] >= 0)  # the dissipative damper: the check's premise, independently


def test_tyre_in_tension_on_a_rough_road_is_found() -> None:
    # ISO 8608 class H at 30 m/s throws the wheel off the road (contact force below zero).
    r = simulate(Scenario(duration=5.0, speed=30.0, road=HarmonicRoad.iso8608("H", seed=3)))
    p = r.parameters
    share = np.mean((p["m1"] + p["m2"]) * p["g"] - r["F_t"] < 0)
    assert share > 0
    assert f"tyre in tension (would lift off) for {100 * share:.2f} % of the time" in r.warnings


def test_monitor_in_blocks_equals_monitor_at_once(literal) -> None:  # type: ignore[no-untyped-def]
    tyre = literal.scenario.parameter_set().tyre_reference
    whole = RangeMonitor(literal.parameters, tyre, literal.t.size, start=100)
    whole.update(0, literal.t, literal.channels)
    blocks = RangeMonitor(literal.parameters, tyre, literal.t.size, start=100)
    for first in range(0, literal.t.size, 77):
        block = slice(first, first + 77)
        blocks.update(first, literal.t[block], {n: v[block] for n, v in literal.channels.items()})
    a, b = whole.findings(), blocks.findings()
    assert a.fell_at == b.fell_at and a.max_travel == b.max_travel and a.tension_share == b.tension_share
    assert a.tail_mean_D == pytest.approx(b.tail_mean_D, rel=1e-12)
    assert a.injected_share == pytest.approx(b.injected_share, rel=1e-9)
    with pytest.raises(ValueError, match="samples must come in order"):
        blocks.update(5, literal.t[:3], {n: v[:3] for n, v in literal.channels.items()})


def test_cli_prints_the_warnings_on_stderr(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["simulate", "--vehicle", "zastava1100-paper", "--duration", "4", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "shockheat: warning: fell into the tyre cubic's far rest point" in err
    assert "shockheat: warning: the damper injects energy" in err
