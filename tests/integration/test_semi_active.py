"""The semi-active bound: time-varying damping within the damper's range beats every passive damper
of its family on the same record and limits, and the core confirms the passive warm start.

Expected relation: constant coefficients are one of the semi-active controls (the family nests),
so the bound is at most the best passive design's heat, on the same model, step and smoothing.
"""

from __future__ import annotations

import numpy as np
import pytest
from shockheat import Scenario
from shockheat.errors import InputError
from shockheat.optimize import DesignLimits
from shockheat.optimize.semi_active import SemiActiveBound, SemiActiveResult
from shockheat.road import road_from_name

SCENARIO = Scenario(
    vehicle="zastava1100-consistent", speed=10.0, road=road_from_name("iso-B", 10.0, 0.64, seed=1), duration=0.64
)
#: A problem setting, not an expected value: above the least Wk RMS a passive damper of the range reaches
#: on this 0.64 s record (0.439 m/s^2, as the design's infeasibility message reports for a tighter limit).
LIMITS = DesignLimits(weighted_acceleration_rms=0.45, tyre_load_ratio=0.1)
#: The damper's physical range [N*s/m]: an open and a nearly closed valve.
RANGE = (300.0, 15_000.0)


@pytest.fixture(scope="module")
def bound() -> SemiActiveResult:
    return SemiActiveBound(SCENARIO, limits=LIMITS, damping_range=RANGE, control_interval=0.02).solve()


def test_the_semi_active_bound_is_never_worse_than_the_best_passive_damper(bound: SemiActiveResult) -> None:
    assert bound.converged, bound.status
    assert bound.passive.converged, bound.passive.status
    assert bound.objective <= bound.passive.objective * (1 + 1e-6)
    for key, limit in LIMITS.active().items():
        assert bound.constraints[key] <= limit * (1 + 1e-6), key


def test_the_control_stays_within_the_damper_range(bound: SemiActiveResult) -> None:
    assert bound.times.size == round(0.64 / 0.02) == bound.rebound.size == bound.compression.size
    for c in (bound.rebound, bound.compression):
        assert np.all(c >= RANGE[0] * (1 - 1e-6)) and np.all(c <= RANGE[1] * (1 + 1e-6))
    lo, hi = bound.passive.variables[0].lower, bound.passive.variables[0].upper
    assert (lo, hi) == RANGE  # the passive comparison has the same physical range


@pytest.mark.parametrize(
    "change, key",
    [({"control_interval": 0.003}, "control_interval"), ({"damping_range": (2000.0, 1000.0)}, "damping_range")],
)
def test_bad_options_are_input_errors(change: dict[str, object], key: str) -> None:
    with pytest.raises(InputError) as err:
        SemiActiveBound(SCENARIO, **change)  # type: ignore[arg-type]
    assert err.value.key == key
