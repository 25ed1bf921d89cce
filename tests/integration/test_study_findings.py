"""The reproduction study's headline findings, recomputed on short records.

The README's summary of ``studies/paper_reproduction/REPORT.md`` (consistent set, ISO 8608 class A,
records of 2621 s) states: new elements heat more, by 18 % (Psr B/C = 4.34/3.67 W); on a road
defined in space the load rises with speed, exponent +1.0; only a road white in space (waviness 0)
gives the paper's "lower speed, higher load", D/B = 3.04 (paper: 2024.8/680.9 = 2.974).

Here the study's seed (1) and its quick record (5.12 s settling + 20.48 s analysed, RK4 at 1 kHz,
as ``StudyConfig.quick``) are used. Measured on seeds 1-3 with these records: B/C 1.15-1.22,
D/E 1.15-1.19, exponent 0.995-1.034, D/B (waviness 0) 2.96-3.07. The bounds below hold those with
margin and fail where a slip reverses or erases a finding. The exponent +1 is also what linear
theory gives: ISO 8608 with waviness 2 is white in road *velocity* at a level proportional to the
speed, and a linear damper's mean power is proportional to the input's velocity spectrum level.
"""

import math

import pytest
import scipy.fft
from shockheat import Scenario, simulate_many
from shockheat.road import PeriodicHarmonicRoad

SETTLE, RECORD, SEED, DT = 5.12, 20.48, 1, 0.01
# The paper's cases (speed [m/s], mileage [km]).
CASES = {"B": (35.0, 0.0), "C": (35.0, 200_000.0), "D": (10.0, 0.0), "E": (10.0, 200_000.0)}


def iso_a_road(speed: float, waviness: float) -> PeriodicHarmonicRoad:
    """ISO 8608 class A in space over the record's length (one period, 1 ms road table)."""
    points = scipy.fft.next_fast_len(int(math.ceil((SETTLE + RECORD) / 1e-3)) + 2)
    return PeriodicHarmonicRoad.iso8608("A", length=points * speed * 1e-3, seed=SEED, waviness=waviness)


def mean_heat_flux_by_case(waviness: float) -> dict[str, float]:
    scenarios = [
        Scenario(vehicle="zastava1100-consistent", speed=v, mileage_km=km, duration=SETTLE + RECORD,
                 road=iso_a_road(v, waviness), output_step=DT, method="rk4", fixed_step=1e-3)
        for v, km in CASES.values()
    ]  # fmt: skip
    out = {}
    i0 = round(SETTLE / DT)
    for letter, r in zip(CASES, simulate_many(scenarios)):
        out[letter] = float((r["A"][-1] - r["A"][i0]) / (r.t[-1] - r.t[i0]))  # eq. 9 after settling
    return out


@pytest.fixture(scope="module")
def iso_a():
    return mean_heat_flux_by_case(waviness=2.0)


@pytest.fixture(scope="module")
def white_in_space():
    return mean_heat_flux_by_case(waviness=0.0)


def test_new_elements_heat_more_than_worn_ones(iso_a):
    # README: +18 % (B/C = 1.18); short records: 1.15-1.22. A worn tyre not softened (ξ3 lost on
    # c4, c5) raises C to ~4.3 W and the ratio to ~1.0, so the lower bound is 1.08.
    assert 1.08 < iso_a["B"] / iso_a["C"] < 1.30
    assert 1.08 < iso_a["D"] / iso_a["E"] < 1.30


def test_load_rises_with_speed_on_a_road_defined_in_space(iso_a):
    exponent = math.log(iso_a["B"] / iso_a["D"]) / math.log(35.0 / 10.0)
    assert exponent == pytest.approx(1.0, abs=0.1)  # README +1.0; linear theory +1
    exponent_worn = math.log(iso_a["C"] / iso_a["E"]) / math.log(35.0 / 10.0)
    assert exponent_worn == pytest.approx(1.0, abs=0.12)


def test_only_a_road_white_in_space_gives_lower_speed_higher_load(white_in_space):
    ratio = white_in_space["D"] / white_in_space["B"]
    assert ratio > 1  # the paper's finding: lower speed, higher load
    assert ratio == pytest.approx(3.04, abs=0.3)  # README 3.04 (paper 2.974); short records 2.96-3.07
    assert white_in_space["B"] / white_in_space["C"] > 1.08  # and new still heats more
