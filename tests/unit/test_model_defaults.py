"""The base model's default parameters are the paper's Table 1 (masses from its text, g the
standard gravity 9.80665 m/s^2), with the rebound coefficient k2 acting for dv > 0 and the damper
velocity in m/s, as the literal parameter set reads them."""

import pytest
from shockheat.model import QuarterCar

#: Paper, Table 1 and text: quarter of a Zastava 1100 with two passengers, SI.
TABLE1 = {"m1": 27.5, "m2": 250.0, "c1": 50000.0, "c2": 10000.0, "k1": 20.25, "k_rebound": -9.51,
          "k_compression": 0.008, "k4": 0.02, "k5": -2.091, "k6": 0.0015, "c3": 5000.0, "c4": 500000.0,
          "c5": 500000.0, "g": 9.80665, "v_scale": 1.0}  # fmt: skip


def test_default_parameters_are_table1():
    model = QuarterCar()
    defaults = dict(zip(model.parameter_names, model.default_parameters()))
    for name, value in TABLE1.items():
        assert defaults[name] == pytest.approx(value, rel=1e-15), name
    assert set(defaults) == set(TABLE1) | {"sigma_dz"}
    assert defaults["sigma_dz"] > 0
