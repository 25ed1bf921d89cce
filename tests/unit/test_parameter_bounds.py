"""The edges of what a parameter set accepts, as ParameterSet and DegradationFactors document them:
masses > 0 kg, g >= 0 m/s^2, sigma_dz > 0 m or "iterate", a free-radius tyre with c3 > 0 and
c4, c5 >= 0, degradation factors and the reference mileage finite and > 0, mileage >= 0 km."""

import math

import pytest
from shockheat.parameters import DegradationFactors, load_parameter_set

CONSISTENT = load_parameter_set("zastava1100-consistent")  # free-radius tyre


@pytest.mark.parametrize("mass", ["m1", "m2"])
def test_masses_must_be_positive(mass):
    CONSISTENT.replace(**{mass: 1e-9})
    for bad in (0.0, -1.0):
        with pytest.raises(ValueError, match=f"mass {mass} must be > 0"):
            CONSISTENT.replace(**{mass: bad})


def test_gravity_may_be_zero_but_not_negative():
    assert CONSISTENT.replace(g=0.0).values["g"] == 0.0
    with pytest.raises(ValueError, match="g must be >= 0"):
        CONSISTENT.replace(g=-1e-12)


def test_sigma_dz_is_a_positive_length_or_iterate():
    assert CONSISTENT.replace(sigma_dz=1e-9).model_values()["sigma_dz"] == 1e-9
    assert CONSISTENT.replace(sigma_dz="iterate").sigma_dz == "iterate"
    for bad in (0.0, -0.01, math.inf, math.nan, "auto"):
        with pytest.raises(ValueError, match="sigma_dz"):
            CONSISTENT.replace(sigma_dz=bad)


def test_free_radius_tyre_needs_positive_c3_and_non_negative_c4_c5():
    CONSISTENT.replace(c4=0.0, c5=0.0)
    for bad in ({"c3": 0.0}, {"c4": -1.0}, {"c5": -1.0}):
        with pytest.raises(ValueError, match="free-radius tyre"):
            CONSISTENT.replace(**bad)
    load_parameter_set("zastava1100-paper").replace(c3=0.0, c4=-1.0)  # the equilibrium reading has no such limit


@pytest.mark.parametrize("value", [True, "1", None, math.nan, math.inf])
def test_values_must_be_finite_numbers(value):
    with pytest.raises(ValueError, match="must be a finite number"):
        CONSISTENT.replace(k2=value)


@pytest.mark.parametrize("field", ["spring", "damper", "tyre", "reference_km"])
def test_degradation_factors_must_be_finite_and_positive(field):
    DegradationFactors(**{field: 1e-9})
    for bad in (0.0, -0.5, math.inf, math.nan):
        with pytest.raises(ValueError, match=field):
            DegradationFactors(**{field: bad})


def test_mileage_zero_is_new_and_negative_or_infinite_mileage_is_refused():
    assert DegradationFactors().at(0.0) == {"spring": 1.0, "damper": 1.0, "tyre": 1.0}
    for bad in (-1e-9, math.inf, math.nan):
        with pytest.raises(ValueError, match="mileage"):
            DegradationFactors().at(bad)


def test_integer_values_in_a_file_are_read_as_floats(tmp_path):
    # TOML distinguishes 27 from 27.0; the parameter set holds SI floats either way.
    from importlib import resources

    text = (resources.files("shockheat.parameters") / "sets" / "zastava1100-consistent.toml").read_text(
        encoding="utf-8"
    )
    path = tmp_path / "integers.toml"
    path.write_text(text.replace("m1 = 27.5", "m1 = 27").replace("m2 = 250.0", "m2 = 250"), encoding="utf-8")
    pset = load_parameter_set(path)
    assert type(pset.values["m1"]) is float and type(pset.values["m2"]) is float
    assert pset.model_values()["m1"] == 27.0 and type(pset.model_values()["m2"]) is float


@pytest.mark.parametrize("name", ["no-such-car", "no-such.yaml", "no-such.json"])
def test_an_unknown_name_that_is_no_toml_file_is_an_unknown_set(name):
    with pytest.raises(ValueError, match="unknown parameter set"):
        load_parameter_set(name)
