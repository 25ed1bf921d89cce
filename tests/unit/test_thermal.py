"""Thermal helpers: eq. 9 and eq. 10, and the convection correlation against an independent one."""

import numpy as np
import pytest
from shockheat.analysis import thermal


def test_mean_heat_flux_of_a_sine_squared_is_half_its_peak():
    # (1/T) ∫ P0 sin^2(2 pi t / T) dt = P0 / 2 over whole periods (analytic).
    t = np.linspace(0.0, 2.0, 20001)
    assert thermal.mean_heat_flux(t, 100.0 * np.sin(np.pi * t) ** 2) == pytest.approx(50.0, rel=1e-8)
    with pytest.raises(ValueError, match="same length"):
        thermal.mean_heat_flux(t, t[:-1])


def test_steady_temperature_rise_is_eq10_solved_for_dt():
    assert thermal.steady_temperature_rise(50.0, alpha=50.0, area=0.05) == pytest.approx(20.0)
    with pytest.raises(ValueError, match="alpha and area must be > 0"):
        thermal.steady_temperature_rise(50.0, alpha=0.0, area=0.05)


@pytest.mark.parametrize(
    ("reynolds", "C", "m"),
    # Hilpert's correlation Nu = C Re^m Pr^(1/3) (Incropera & DeWitt, Table 7.2), an independent fit,
    # over the damper's range (d = 50 mm, air 1-12 m/s: Re ~ 3e3-4e4). The two fits are known to
    # differ by up to ~20 % elsewhere (16 % at Re = 1e5), so this checks the transcription, not physics.
    [(1e3, 0.683, 0.466), (1e4, 0.193, 0.618), (4e4, 0.193, 0.618)],
)
def test_churchill_bernstein_agrees_with_hilpert_within_ten_percent(reynolds, C, m):
    hilpert = C * reynolds**m * thermal.AIR_PRANDTL ** (1 / 3)
    assert thermal.churchill_bernstein_nusselt(reynolds) == pytest.approx(hilpert, rel=0.10)


def test_convection_coefficient_grows_with_air_speed_and_refuses_nonsense():
    slow, fast = thermal.convection_coefficient(1.0, 0.05), thermal.convection_coefficient(10.0, 0.05)
    # Forced convection of gases: 25-250 W/(m^2 K) (Incropera & DeWitt, Table 1.1); 1 m/s across 5 cm is at its low end.
    assert 5.0 < slow < fast < 250.0
    with pytest.raises(ValueError, match="air_speed and diameter"):
        thermal.convection_coefficient(-1.0, 0.05)
