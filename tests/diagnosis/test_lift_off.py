"""diagnose names the tyre's lift-off on a vehicle record in which the wheel leaves the road.

What the numbers rest on: the truth of each record is in its sidecar (never read by diagnose).
The drive is a poor road (ISO 8608 class D) at 35 m/s, on which the wheel hops off the road; the
record used is the first seed whose truth leaves the road by more than 1.5 c3/c4 (15 mm, where
the base free-radius cubic has turned to pushing the wheel away) at :data:`AIRBORNE_SAMPLES`
samples or more: a physical property of the record, computed from the truth model before any
diagnosis (a record whose wheel stays within 10 mm of the road does not show the effect: there
the base tyre pulls by at most c3^2/(4 c4) = 12.5 N). The static compression is numpy's root
of the cubic under the static load, not the model's own Newton solve.
"""

from __future__ import annotations

import functools

import numpy as np
from shockheat.diagnosis import diagnose, synthesize
from shockheat.diagnosis.synth import THERMAL, modelled_channels
from shockheat.io import Measurement
from shockheat.parameters import load_parameter_set

#: A record short enough for CI: 20 s at 100 Hz on the rough road at the paper's higher speed.
ROAD, SPEED, DURATION, RATE = "iso-D", 35.0, 20.0, 100.0
#: Least number of samples with the wheel more than 1.5 c3/c4 off the road.
AIRBORNE_SAMPLES = 10


def _record(effects: tuple[str, ...], seed: int) -> Measurement:
    return synthesize(effects, "vehicle", seed, duration=DURATION, rate=RATE, road=ROAD, speed=SPEED)


def _far_off_the_road(m: Measurement) -> int:
    """Samples of the record's truth with the wheel more than 1.5 c3/c4 off the road."""
    truth = m.metadata["truth"]
    values = dict(truth["parameters"]) | truth["effects"]["tyre_lift_off"] | {"beta": 0.0}
    p = dict(load_parameter_set(m.metadata["vehicle"]).model_values()) | values
    roots = np.roots([p["c5"], p["c4"], p["c3"], -(p["m1"] + p["m2"]) * p["g"]])
    delta0 = float(roots[(np.abs(roots.imag) < 1e-12) & (roots.real > 0)].real[0])
    clean = modelled_channels("vehicle", m.t, {"zr": m["zr"]}, ("D",), m.metadata, vehicle=m.metadata["vehicle"],
                              effects=("tyre_lift_off", THERMAL), parameters=values, method="cvodes")  # fmt: skip
    return int(np.count_nonzero(clean["D"] > delta0 + 1.5 * p["c3"] / p["c4"]))


@functools.cache
def _seed() -> int:
    for seed in range(6):
        if _far_off_the_road(_record(("tyre_lift_off",), seed)) >= AIRBORNE_SAMPLES:
            return seed
    raise AssertionError("no record of six leaves the road far enough")


def test_a_record_whose_wheel_leaves_the_road_names_the_lift_off_and_its_interval_holds_the_truth() -> None:
    m = _record(("tyre_lift_off",), _seed())
    v = diagnose([m]).verdict
    assert v["effects"] == ["tyre_lift_off"]
    low, high = v["parameters"]["lift_off"]["ci95"]
    assert low <= m.metadata["truth"]["effects"]["tyre_lift_off"]["lift_off"] <= high
    assert v["error_after"] <= 1.1 * v["noise_floor"]
