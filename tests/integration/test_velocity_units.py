"""The damper's velocity unit is a reading, not physics: the same damper written in m/s, cm/s
and mm/s (coefficients rescaled here) must give the same run.

Eq. 3 reads ``F = (k1 + k23 w + k4 w|w|)(k5 + k6 h)`` with ``w`` the relative velocity in the
unit the coefficients are given in: ``w = s dv`` with ``s`` units per m/s (100 for cm/s). The
force is unchanged when ``k23 -> k23 / s`` and ``k4 -> k4 / s**2``; k1, k5, k6 carry no velocity.
"""

import numpy as np
import pytest
from shockheat import Scenario, simulate_many
from shockheat.parameters import load_parameter_set
from shockheat.road import polyharmonic_good_asphalt

UNITS_PER_M_S = {"m/s": 1.0, "cm/s": 100.0, "mm/s": 1000.0}
# A dissipative damper with every velocity term present (the consistent set's slopes, plus a
# constant and a quadratic term, so each rescaling rule is exercised).
DAMPER_SI = {"k1": 5.0, "k2": 1988.5, "k3": 662.8, "k4": 300.0, "k5": 1.0, "k6": 0.000717}


def written_in(unit: str) -> dict:
    s = UNITS_PER_M_S[unit]
    d = DAMPER_SI
    return {"k1": d["k1"], "k2": d["k2"] / s, "k3": d["k3"] / s, "k4": d["k4"] / s**2, "k5": d["k5"], "k6": d["k6"]}


@pytest.fixture(scope="module", params=[0.0, 200_000.0], ids=["new", "200000km"])
def runs(request):
    base = load_parameter_set("zastava1100-consistent").replace(sigma_dz=0.004)
    scenarios = [
        Scenario(vehicle=base.replace(velocity_unit=unit, **written_in(unit)), mileage_km=request.param, speed=20.0,
                 duration=2.0, road=polyharmonic_good_asphalt(seed=2), rtol=1e-10, atol=1e-13)
        for unit in UNITS_PER_M_S
    ]  # fmt: skip
    return dict(zip(UNITS_PER_M_S, simulate_many(scenarios)))


@pytest.mark.parametrize("unit", ["cm/s", "mm/s"])
def test_same_damper_in_another_velocity_unit_gives_the_same_run(runs, unit):
    si, other = runs["m/s"], runs[unit]
    # Same equations up to round-off in the coefficients: agreement to the integration tolerance
    # (rtol 1e-10 over ~1e4 steps), bounded by 1e-6 of each channel's range.
    for name in ("z1", "z2", "dv", "F_sh", "P", "A"):
        scale = np.max(np.abs(si[name]))
        assert np.max(np.abs(other[name] - si[name])) < 1e-6 * scale, name
    assert other.mean_heat_flux == pytest.approx(si.mean_heat_flux, rel=1e-6)


def test_the_run_feels_the_velocity_unit(runs):
    # Guard on the test itself: the damper does work, and the unit is a parameter the model reads
    # (the same coefficients read in cm/s instead of m/s give a damper 100 times stiffer).
    assert runs["m/s"].mean_heat_flux > 0.1
    assert {r.parameters["v_scale"] for r in runs.values()} == set(UNITS_PER_M_S.values())
