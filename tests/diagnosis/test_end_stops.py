"""diagnose names an end stop on a vehicle record whose drive reaches it (diagnosis.synth).

What the numbers rest on: the truth of each record is in its sidecar (never read by diagnose).
The drive is a poor road (ISO 8608 class D) at 15 m/s; the records used are the first seeds whose
own measured stroke passes the stop's free travel by :data:`PENETRATION` (a physical property of
the record, read before any diagnosis: a record that hardly touches the stop does not show it).
The rebound stop's truth engages at 30 mm, where the stroke of this drive reaches (40 mm), not at
its declared default of 80 mm, which it never reaches: the screen at the default level is
degenerate (a vanishing column), and only its profile over the level finds the stop. The acceptance tests run at α = 0.01, so a clean record on the
same drive gives a false acceptance with probability about 0.01 (three clean seeds: P(≥ 1) ≈ 3 %).
A model with the truth's law has the noise floor as its held-out error: each channel's noise
deviation (the truth's) over its held-out spread.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import pytest
from shockheat.diagnosis import diagnose
from shockheat.diagnosis.diagnose import Diagnosis
from shockheat.diagnosis.synth import synthesize
from shockheat.io import Measurement

#: The rough drive and a record short enough for CI: 20 s at 100 Hz (a shorter one holds too
#: few stop contacts in its held-out blocks for the held-out fall to be significant).
ROAD, SPEED, DURATION, RATE = "iso-D", 15.0, 20.0, 100.0
#: Least penetration [m] of a stop by the record's measured stroke.
PENETRATION = 0.005
#: Per stop: its switch and threshold, the truth's settings (the rebound stop as a rebound spring
#: engaged 30 mm above the design position) and the sign of the stroke dz [m] that reaches it.
STOPS = {
    "bump_stop": ("k_bump", "gap_bump", {}, -1.0),
    "rebound_stop": ("k_rebound_stop", "gap_rebound_stop", {"gap_rebound_stop": 0.03}, 1.0),
}
#: Records per stop here (each diagnosis some 20 s); the hidden-effect study carries more seeds.
RECORDS = 1


def _record(effects: tuple[str, ...], seed: int) -> Measurement:
    settings = {k: v for e in effects for k, v in STOPS[e][2].items()}
    return synthesize(effects, "vehicle", seed, duration=DURATION, rate=RATE, road=ROAD, speed=SPEED, settings=settings)


@functools.cache
def _seeds(effect: str) -> tuple[int, ...]:
    """The first :data:`RECORDS` seeds whose record penetrates ``effect``'s stop by PENETRATION."""
    _, gap, _, side = STOPS[effect]
    out = []
    for seed in range(4 * RECORDS):
        m = _record((effect,), seed)
        if np.max(side * m["dz"]) > m.metadata["truth"]["effects"][effect][gap] + PENETRATION:
            out.append(seed)
        if len(out) == RECORDS:
            break
    return tuple(out)


@functools.cache
def _diagnosed(effects: tuple[str, ...], seed: int) -> tuple[Measurement, Diagnosis]:
    m = _record(effects, seed)
    return m, diagnose([m])


def _true_floor(truth: dict[str, Any], d: Diagnosis) -> float:
    values = []
    for s in d.baseline.series:
        y = s.measured[s.held]
        values.append(truth["noise"][s.channel] * np.sqrt(y.size) / np.linalg.norm(y - y.mean()))
    return float(np.sqrt(np.mean(np.square(values))))


@pytest.mark.parametrize("effect", sorted(STOPS))
@pytest.mark.parametrize("record", range(RECORDS))
def test_a_stop_the_drive_reaches_is_named_and_its_intervals_hold_the_truth(effect: str, record: int) -> None:
    switch, gap, _, _ = STOPS[effect]
    seeds = _seeds(effect)
    assert len(seeds) == RECORDS  # the drive reaches the stop in most records (a few seeds looked at)
    m, d = _diagnosed((effect,), seeds[record])
    truth = m.metadata["truth"]
    hidden = truth["effects"][effect]
    verdict = d.verdict
    assert verdict["effects"] == [effect]
    for name in (switch, gap):
        lo, hi = verdict["parameters"][name]["ci95"]
        assert lo <= hidden[name] <= hi, (name, lo, hidden[name], hi)
    assert verdict["error_after"] <= 1.1 * _true_floor(truth, d)


def test_clean_records_on_the_rough_drive_accept_nothing() -> None:
    for seed in (20, 21, 22):
        m, d = _diagnosed((), seed)
        assert np.min(m["dz"]) < -0.05  # the drive reaches the bump stop's default free travel
        assert d.verdict["effects"] == [], seed
