"""Quantities of the models: defaults inside their bounds, unbounded ends left out of the manifest."""

import math

import pytest
from shockheat.model import Quantity, QuarterCar, registered_effects


def test_an_unbounded_quantity_has_infinite_bounds_and_no_bounds_in_its_dict():
    q = Quantity("x", "m", "a length")
    assert q.lower == -math.inf and q.upper == math.inf and q.off is None
    assert q.as_dict() == {"name": "x", "unit": "m", "description": "a length", "default": 0.0}
    assert q.label == "x [m]"


def test_bounded_quantity_states_its_bounds_and_off_value():
    q = Quantity("F_c", "N", "friction", 30.0, 0.0, 500.0, off=0.0)
    assert q.as_dict() == {"name": "F_c", "unit": "N", "description": "friction", "default": 30.0, "lower": 0.0,
                           "upper": 500.0, "off": 0.0}  # fmt: skip


@pytest.mark.parametrize("effects", [(), tuple(registered_effects())])
def test_every_default_lies_within_its_bounds(effects):
    model = QuarterCar(effects=[registered_effects()[name]() for name in effects])
    for q in model.parameters:
        assert q.lower <= q.default <= q.upper, q.name
        if q.off is not None:
            assert q.lower <= q.off <= q.upper, q.name


def test_a_quantity_is_immutable():
    import dataclasses

    q = Quantity("x", "m")
    with pytest.raises(dataclasses.FrozenInstanceError):
        q.default = 1.0  # type: ignore[misc]
    assert hash(q) == hash(Quantity("x", "m"))
