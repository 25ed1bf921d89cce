"""diagnose on synthetic damper-dyno records with hidden effects (diagnosis.synth).

What the numbers rest on: the truth of each record is in its sidecar (never read by diagnose);
the acceptance tests run at α = 0.01, so clean data should give at most one false acceptance in
20 runs (binomial(20, 0.01): P(≥ 2) = 1.7 %); a perfect model's held-out NRMSE is the noise
floor (each channel's noise level over its spread).
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import pytest
from shockheat.diagnosis import diagnose
from shockheat.diagnosis.diagnose import Diagnosis
from shockheat.diagnosis.synth import synthesize

#: Short dyno records at 250 Hz (eight sines of 0.5-16 Hz): 3 s (one and a half periods of the
#: slowest), 4 s for two hidden effects.
DURATION, PAIR_DURATION, RATE = 3.0, 4.0, 250.0


@functools.cache
def _diagnosed(effects: tuple[str, ...], seed: int) -> tuple[dict[str, Any], Diagnosis]:
    duration = PAIR_DURATION if len(effects) > 1 else DURATION
    m = synthesize(effects, "damper_dyno", seed, duration=duration, rate=RATE)
    return m.metadata["truth"], diagnose([m])


def test_one_hidden_effect_is_named_and_its_interval_holds_the_truth() -> None:
    named = covered = 0
    for seed in range(10):
        truth, d = _diagnosed(("coulomb_friction",), seed)
        verdict = d.verdict
        if verdict["effects"] == ["coulomb_friction"]:
            named += 1
            lo, hi = verdict["parameters"]["F_c"]["ci95"]
            covered += lo <= truth["effects"]["coulomb_friction"]["F_c"] <= hi
        print(seed, verdict["effects"], verdict["parameters"].get("F_c"))
    assert named >= 9
    assert covered >= 9


def test_clean_data_accepts_nothing() -> None:
    false_alarms = sum(bool(_diagnosed((), seed)[1].verdict["effects"]) for seed in range(100, 120))
    assert false_alarms <= 1


def test_two_hidden_effects_are_both_found() -> None:
    both = sum(
        set(_diagnosed(("coulomb_friction", "digressive_valve"), seed)[1].verdict["effects"])
        == {"coulomb_friction", "digressive_valve"}
        for seed in range(200, 203)
    )
    assert both >= 2


def _true_floor(truth: dict[str, Any], d: Diagnosis) -> float:
    """The held-out NRMSE of a perfect model, from the noise the record was made with (its
    truth): each series' noise deviation over its held-out spread, combined as diagnose combines."""
    values = []
    for s in d.baseline.series:
        y = s.measured[s.held]
        values.append(truth["noise"][s.channel] * np.sqrt(y.size) / np.linalg.norm(y - y.mean()))
    return float(np.sqrt(np.mean(np.square(values))))


def test_heldout_error_after_the_accepted_effect_is_within_ten_percent_of_the_noise_floor() -> None:
    for seed in range(3):
        truth, d = _diagnosed(("coulomb_friction",), seed)
        v = d.verdict
        floor = _true_floor(truth, d)
        assert v["effects"], seed
        assert v["error_after"] <= 1.1 * floor, (seed, v["error_after"], floor)
        assert v["error_before"] > 1.5 * v["error_after"]  # the baseline misses the friction


def test_the_json_layout() -> None:
    _, d = _diagnosed(("coulomb_friction",), 0)
    out = d.as_dict()
    assert set(out["baseline"]) >= {"nrmse"}
    assert set(out["verdict"]) >= {"effects", "error_before", "error_after"}
    for c in out["candidates"]:
        assert set(c) >= {"effect", "accepted", "params", "ci95", "heldout_nrmse", "delta_bic"}
    accepted = [c for c in out["candidates"] if c["accepted"]]
    assert [c["effect"] for c in accepted] == ["coulomb_friction"]
    assert accepted[0]["delta_bic"] < 0


@pytest.mark.parametrize("bad", ["missing.csv"])
def test_an_unreadable_file_stops_before_any_work(bad: str) -> None:
    from shockheat.errors import InputError

    with pytest.raises(InputError, match="missing.csv"):
        diagnose([bad])


def test_a_failure_no_registered_effect_explains_is_characterised() -> None:
    """A force the registry has no effect for: a signal Y [V] (zero mean, slow) of a sensor the
    model does not know adds F_sh += 40 N/V * Y. No effect may be accepted; the residual is said
    to follow Y, with a term linear in Y suggested."""
    from shockheat.io import Measurement

    m = synthesize((), "damper_dyno", 300, duration=DURATION, rate=RATE)
    rng = np.random.default_rng(300)
    t = m.t
    signal = np.mean([np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi)) for f in (0.3, 0.7, 1.1)], axis=0)
    channels = dict(m.channels) | {"Y": signal}
    channels["F_sh"] = m.channels["F_sh"] + 40.0 * signal
    units = dict(m.units) | {"Y": "V"}
    d = diagnose([Measurement(None, t, channels, units, dict(m.metadata))])
    assert d.verdict["effects"] == []
    assert d.verdict["finding"] == "a located failure no registered effect explains"
    residual = d.verdict["residual"][0]
    assert "Y" in residual["auxiliary_followed"]
    assert "a term linear in Y" in residual["suggested_terms"]
