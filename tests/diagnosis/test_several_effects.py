"""A failure of several missing effects: each true effect may remove less of the located failure
than of the rest of the record, and so fail the agreement test alone; the diagnosis then accepts
the one that passed every other test and removes a significant part of the located failure,
and finds the rest in the next round.

What the numbers rest on: the truth of each record is in its sidecar (never read by diagnose);
the noise floor is the sensors' noise seen through the fit (``Diagnosis.noise_floor``). The
record is the vehicle drive of the hidden-effect study (20 s at 200 Hz, ISO 8608 class C at
15 m/s) with a blow-off valve and a damped tyre, seed 1003: the seed on which the agreement test
had refused both effects (the valve halves the error everywhere, the damped tyre lowers it mostly
at the wheel hop the comparison flagged).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from shockheat.diagnosis import diagnose, steps, synthesize
from shockheat.diagnosis.score import ScoreTest
from shockheat.diagnosis.steps import Candidate, part_of_the_failure


def _candidate(effect: str, failed: list[str], delta_bic: float, located_fall_p: float) -> Candidate:
    score = ScoreTest(statistic=100.0, p_value=1e-20, step=np.zeros(1), step_se=np.ones(1), degrees=1)
    c = Candidate(effect, 1, score, "off", fit=object())  # type: ignore[arg-type]  # refitted: a fit stands
    c.failed = list(failed)
    c.tests = {"delta_bic": delta_bic, "located_fall_p_value": located_fall_p}
    return c


@pytest.fixture
def failing(monkeypatch: pytest.MonkeyPatch) -> Any:
    monkeypatch.setattr(steps, "fails_materially", lambda current: True)


def test_the_least_bic_candidate_that_failed_only_the_agreement_is_accepted(failing: Any) -> None:
    valve = _candidate("digressive_valve", ["agreement"], -2285.0, 1e-9)
    tyre = _candidate("tyre_damping", ["agreement"], -154.0, 1e-4)
    friction = _candidate("coulomb_friction", ["agreement", "delta_bic"], -400.0, 1e-9)
    elsewhere = _candidate("gas_preload", ["agreement"], -3000.0, 0.4)  # removes nothing where located
    part = part_of_the_failure([tyre, friction, elsewhere, valve], current=None)  # type: ignore[arg-type]
    assert part is valve and valve.accepted and not valve.failed
    assert not (tyre.accepted or friction.accepted or elsewhere.accepted)


def test_nothing_is_accepted_so_when_the_model_fails_no_more(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(steps, "fails_materially", lambda current: False)
    valve = _candidate("digressive_valve", ["agreement"], -2285.0, 1e-9)
    assert part_of_the_failure([valve], current=None) is None  # type: ignore[arg-type]
    assert not valve.accepted and valve.failed == ["agreement"]


def test_a_blow_off_valve_and_a_damped_tyre_are_both_named() -> None:
    m = synthesize(("digressive_valve", "tyre_damping"), "vehicle", 1003, duration=20.0, rate=200.0)
    d = diagnose([m])
    v = d.verdict
    assert set(v["effects"]) == {"digressive_valve", "tyre_damping"}, v["finding"]
    assert v["error_after"] <= 1.1 * d.noise_floor, (v["error_after"], d.noise_floor)
    truth = m.metadata["truth"]["effects"]
    for name in ("ratio_rebound", "c_t"):
        low, high = v["parameters"][name]["ci95"]
        true = truth["digressive_valve"].get(name, truth["tyre_damping"].get(name))
        assert low <= true <= high, (name, low, true, high)
