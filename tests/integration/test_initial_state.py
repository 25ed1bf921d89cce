"""Where every run starts: the rest point, with effect states at their initial expression."""

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.model import DamperTemperature, QuarterCar


@pytest.mark.parametrize("T_amb", [263.15, 310.0])
def test_the_damper_starts_at_the_ambient_temperature(T_amb):
    # DamperTemperature's law: T_sh(0) = T_amb, whatever T_amb is (not the state's default 293.15 K).
    r = simulate(Scenario(vehicle="zastava1100-consistent", duration=0.5, effects=("damper_temperature",),
                          parameters={"sigma_dz": 0.004, "T_amb": T_amb}))  # fmt: skip
    assert r["T_sh"][0] == T_amb
    model = QuarterCar("free_radius", effects=(DamperTemperature(),))
    p = model.default_parameters()
    p[model.parameter_names.index("T_amb")] = T_amb
    assert model.rest_point(p)[model.state_names.index("T_sh")] == T_amb


def test_the_rest_point_carries_the_damper_force_at_rest_on_the_spring():
    # Literal Table 1: the damper pushes with k1*k5 = -42.3 N at rest; the spring carries it,
    # c1*dz + c2*dz^3 = k1*|k5| (tanh(dz / 3 sigma) term: 0.0015 of it, below the tolerance).
    r = simulate(Scenario(vehicle="zastava1100-paper", duration=0.2, parameters={"sigma_dz": 0.004}))
    dz = r["dz"][0]
    assert 50000.0 * dz + 10000.0 * dz**3 == pytest.approx(20.25 * 2.091, rel=2e-3)
    np.testing.assert_allclose([r["v1"][0], r["v2"][0], r["A"][0]], 0.0, atol=0)
