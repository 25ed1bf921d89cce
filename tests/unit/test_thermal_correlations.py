"""Convection helpers against an independent transcription of their published correlations."""

import math

import pytest
from shockheat.analysis import thermal


def churchill_bernstein(re: float, pr: float) -> float:
    """Churchill & Bernstein (1977), transcribed from Incropera & DeWitt, Fundamentals of Heat and
    Mass Transfer, eq. 7.54: Nu = 0.3 + 0.62 Re^½ Pr^⅓ [1 + (0.4/Pr)^⅔]^-¼ [1 + (Re/282 000)^⅝]^⅘."""
    return 0.3 + 0.62 * re**0.5 * pr ** (1 / 3) * (1 + (0.4 / pr) ** (2 / 3)) ** -0.25 * (
        1 + (re / 282_000) ** (5 / 8)
    ) ** (4 / 5)


@pytest.mark.parametrize("re", [0.5, 3.0, 40.0, 1e3, 1e4, 4e4, 1e5, 1e6])
@pytest.mark.parametrize("pr", [0.707, 7.0])
def test_churchill_bernstein_is_the_published_correlation(re, pr):
    assert thermal.churchill_bernstein_nusselt(re, pr) == pytest.approx(churchill_bernstein(re, pr), rel=1e-13)


def test_convection_coefficient_is_nusselt_times_conductivity_over_diameter():
    # Air at 300 K (Incropera & DeWitt, Table A.4): nu = 15.89e-6 m^2/s, k = 0.0263 W/(m K), Pr = 0.707.
    speed, d = 8.0, 0.05
    re = speed * d / 15.89e-6
    assert thermal.convection_coefficient(speed, d) == pytest.approx(churchill_bernstein(re, 0.707) * 0.0263 / d)


@pytest.mark.parametrize(("alpha", "area"), [(0.0, 0.05), (-1.0, 0.05), (50.0, 0.0), (50.0, -0.05)])
def test_steady_temperature_rise_refuses_non_positive_alpha_or_area(alpha, area):
    with pytest.raises(ValueError, match="alpha and area must be > 0"):
        thermal.steady_temperature_rise(10.0, alpha=alpha, area=area)


def test_churchill_bernstein_refuses_its_invalid_range():
    with pytest.raises(ValueError, match="Re\\*Pr > 0.2"):
        thermal.churchill_bernstein_nusselt(0.2 / 0.707 * 0.999)
    assert math.isfinite(thermal.churchill_bernstein_nusselt(0.2 / 0.707 * 1.001))
