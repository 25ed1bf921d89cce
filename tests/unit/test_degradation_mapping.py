"""Every model parameter's degraded value against its Table 2 group factor (paper eq. 11, Table 2).

The expected values are computed here, by this file's own code, from the parameter file's
``[values]`` and the factors of Table 2 (ξ1 = 0.95 springs, ξ2 = 0.83 dampers, ξ3 = 0.70 tyres
at 200 000 km, a straight line from 1 at 0 km, extrapolated past 200 000 km as the README states).
Nothing here reads the product's mapping except the value under test.
"""

import dataclasses

import pytest
from shockheat.errors import ParameterError
from shockheat.model import BASE_PARAMETERS
from shockheat.parameters import DegradationFactors, load_parameter_set

#: Table 2 of the paper: the factor of each element group at 200 000 km.
TABLE2 = {"spring": 0.95, "damper": 0.83, "tyre": 0.70}
TABLE2_KM = 200_000.0
MILEAGES_KM = (0.0, 50_000.0, 123_456.0, 200_000.0, 350_000.0, 600_000.0)
VELOCITY_UNITS = {"m/s": 1.0, "cm/s": 100.0, "mm/s": 1000.0}  # units of dv in 1 m/s


def table2_factor(group: str, mileage_km: float) -> float:
    """ξ(τ) = 1 - (1 - ξ_200000) τ / 200 000 km (eq. 11 with Table 2)."""
    return 1.0 - (1.0 - TABLE2[group]) * mileage_km / TABLE2_KM


def expected_model_values(values: dict, *, rebound: str, unit: str, mode: str, sigma: float, km: float) -> dict:
    """The model parameter vector a set must give, written from the paper and the README's table.

    Springs c1, c2 scale by ξ1; the damper's velocity factor k1, k_rebound, k_compression, k4 by
    ξ2 in both modes, its position factor k5, k6 by ξ2 only in ``all_coefficients`` (force ·ξ²);
    tyre c3, c4, c5 by ξ3; masses, g, σdz and the velocity unit do not age.
    """
    xi1, xi2, xi3 = (table2_factor(g, km) for g in ("spring", "damper", "tyre"))
    compression = "k3" if rebound == "k2" else "k2"
    position = xi2 if mode == "all_coefficients" else 1.0
    return {
        "m1": values["m1"], "m2": values["m2"], "g": values["g"],
        "c1": values["c1"] * xi1, "c2": values["c2"] * xi1,
        "k1": values["k1"] * xi2, "k_rebound": values[rebound] * xi2,
        "k_compression": values[compression] * xi2, "k4": values["k4"] * xi2,
        "k5": values["k5"] * position, "k6": values["k6"] * position,
        "sigma_dz": sigma, "v_scale": VELOCITY_UNITS[unit],
        "c3": values["c3"] * xi3, "c4": values["c4"] * xi3, "c5": values["c5"] * xi3,
    }  # fmt: skip


# Every value distinct and of its own order, so a swapped or dropped factor shows.
DISTINCT = {"m1": 31.0, "m2": 263.0, "c1": 47000.0, "c2": 12000.0, "k1": 17.0, "k2": 1500.0, "k3": 430.0,
            "k4": 55.0, "k5": 1.3, "k6": 0.0021, "c3": 5300.0, "c4": 410000.0, "c5": 730000.0, "g": 9.81}  # fmt: skip


def test_expectations_cover_every_model_parameter():
    # A parameter added to the base model without an ageing rule here must fail this test.
    expected = expected_model_values(DISTINCT, rebound="k2", unit="m/s", mode="force", sigma=0.01, km=0.0)
    assert set(expected) == {q.name for q in BASE_PARAMETERS}


@pytest.mark.parametrize("km", MILEAGES_KM)
@pytest.mark.parametrize("mode", ["force", "all_coefficients"])
@pytest.mark.parametrize("rebound", ["k2", "k3"])
@pytest.mark.parametrize("unit", list(VELOCITY_UNITS))
def test_every_parameter_ages_with_its_table2_group(km, mode, rebound, unit):
    pset = load_parameter_set("zastava1100-consistent").replace(
        damper_degradation=mode, rebound_coefficient=rebound, velocity_unit=unit, sigma_dz=0.0042, **DISTINCT
    )
    got = pset.at_mileage(km).model_values()
    want = expected_model_values(DISTINCT, rebound=rebound, unit=unit, mode=mode, sigma=0.0042, km=km)
    assert set(got) == set(want)
    for name, value in want.items():
        assert got[name] == pytest.approx(value, rel=1e-12, abs=0.0), name


@pytest.mark.parametrize("name", ["zastava1100-paper", "zastava1100-consistent"])
@pytest.mark.parametrize("km", [0.0, 200_000.0, 400_000.0])
def test_shipped_sets_age_with_table2(name, km):
    pset = load_parameter_set(name)
    got = pset.at_mileage(km).model_values()
    want = expected_model_values(
        dict(pset.values), rebound=pset.rebound_coefficient, unit=pset.velocity_unit,
        mode=pset.damper_degradation, sigma=0.01, km=km,
    )  # fmt: skip  # an iterated sigma_dz starts at 0.01 m (ParameterSet.model_values docstring)
    for key, value in want.items():
        assert got[key] == pytest.approx(value, rel=1e-12, abs=0.0), key


def test_shipped_sets_carry_table2():
    for name in ("zastava1100-paper", "zastava1100-consistent"):
        d = load_parameter_set(name).degradation
        assert (d.spring, d.damper, d.tyre, d.reference_km) == (0.95, 0.83, 0.70, 200_000.0)


@pytest.mark.parametrize("km", MILEAGES_KM)
def test_degradation_factors_are_the_straight_line_of_eq11(km):
    got = DegradationFactors().at(km)
    for group in TABLE2:
        assert got[group] == pytest.approx(table2_factor(group, km), rel=1e-14)


def test_other_reference_mileage_scales_the_line():
    # ξ at half the reference mileage lies halfway between 1 and the reference factor.
    got = DegradationFactors(spring=0.9, damper=0.6, tyre=0.5, reference_km=100_000.0).at(50_000.0)
    assert got == pytest.approx({"spring": 0.95, "damper": 0.8, "tyre": 0.75}, rel=1e-14)


def test_line_is_refused_where_a_factor_reaches_zero():
    # ξ3 = 1 - 0.3 τ / 200 000 km reaches 0 at τ = 666 667 km; the springs' line stays positive.
    zero_km = TABLE2_KM / (1.0 - TABLE2["tyre"])
    assert DegradationFactors().at(zero_km * 0.999)["tyre"] > 0
    with pytest.raises(ValueError, match="tyre"):
        DegradationFactors().at(zero_km * 1.001)
    with pytest.raises(ValueError, match="mileage"):
        DegradationFactors().at(-1.0)


def test_a_degradation_factor_that_overflows_a_parameter_is_refused() -> None:
    # tyre factor 7e303 at 200 000 km: xi = 3.5e303 at 100 000 km, times c4 = 5e5 N/m^2 overflows
    # the largest double (1.8e308); found by the parameter-file fuzz test
    pset = load_parameter_set("zastava1100-consistent")
    worn = dataclasses.replace(pset, degradation=DegradationFactors(tyre=7e303)).at_mileage(100_000.0)
    with pytest.raises(ParameterError, match="make c4, c5 overflow") as err:
        worn.model_values()
    assert err.value.key == "degradation"
