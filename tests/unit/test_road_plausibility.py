"""The plausibility bounds on speed and road roughness refuse mistyped input and no real road."""

import math

import numpy as np
import pytest
from shockheat import Scenario
from shockheat.errors import InputError, RoadProfileError
from shockheat.road import (
    MAX_ROUGHNESS_RMS,
    MAX_SPEED,
    FlatRoad,
    HarmonicRoad,
    PeriodicHarmonicRoad,
    check_drive_speed,
    road_roughness,
)


def test_the_roughest_iso_class_at_its_upper_limit_passes_and_the_bound_is_its_stated_margin():
    # ISO 8608 class H at its upper limit (twice the class centre's Gd(n0)) over the
    # classification band, driven at 10 m/s: the stated 0.74 m, below the 1 m bound.
    road = PeriodicHarmonicRoad.iso8608("H", length=20_000.0, seed=1, scale=2.0)
    table = road.time_table(10.0, 1999.0, dt=0.005)
    rms = road_roughness(table, 10.0)
    assert 0.65 < rms < 0.8 < MAX_ROUGHNESS_RMS
    Scenario(road=road, duration=20.0).road_table()  # accepted


def test_a_slow_hill_is_not_roughness():
    # 20 m up and down over 2 km: a running mean over W = 100 m passes a sine of wavelength L
    # with the gain sinc(W/L) = sin(pi W/L)/(pi W/L), so the residual rms is A (1 - sinc)/sqrt(2).
    hill = HarmonicRoad([1 / 2000.0], [20.0], [0.0])
    ratio = 100.0 / 2000.0
    residual = 20.0 * (1 - math.sin(math.pi * ratio) / (math.pi * ratio)) / math.sqrt(2)
    assert road_roughness(hill.time_table(10.0, 4000.0, dt=0.01), 10.0) == pytest.approx(residual, rel=0.02)
    assert residual < 0.1 * MAX_ROUGHNESS_RMS


def test_a_five_metre_unevenness_is_refused_at_scenario_resolution():
    wall = HarmonicRoad([0.1], [5.0], [0.0])  # 5 m amplitude, 10 m wavelength: rms 3.54 m
    assert road_roughness(wall.time_table(10.0, 100.0, dt=0.01), 10.0) == pytest.approx(5 / math.sqrt(2), rel=0.01)
    with pytest.raises(RoadProfileError, match="rms unevenness of 3.5") as err:
        Scenario(road=wall, duration=60.0).road_table()
    assert err.value.key == "road"
    assert road_roughness(FlatRoad().time_table(10.0, 1.0), 10.0) == 0.0


@pytest.mark.parametrize("speed", [1e6, MAX_SPEED * 1.001, -1.0, float("nan"), True])
def test_implausible_speeds_are_refused(speed):
    with pytest.raises(InputError, match="speed") as err:
        Scenario(speed=speed)
    assert err.value.key == "speed"


def test_plausible_speeds_pass():
    assert check_drive_speed(MAX_SPEED) == MAX_SPEED and check_drive_speed(np.float64(35.0)) == 35.0
