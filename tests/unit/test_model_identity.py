"""Model identifiers as QuarterCar.identifier documents them: ``qc_{tyre}_{shape}`` for a base
model (the names of the built-in models), ``qc_{first 16 hex digits of the content hash}`` else."""

import pytest
from shockheat.model import DamperTemperature, QuarterCar


@pytest.mark.parametrize("tyre", ["equilibrium", "free_radius"])
@pytest.mark.parametrize("shape", ["tanh", "maclaurin3"])
def test_base_model_identifier_names_its_structural_choices(tyre, shape):
    assert QuarterCar(tyre, shape).identifier == f"qc_{tyre}_{shape}"


def test_model_with_effects_is_named_by_its_content_hash():
    model = QuarterCar("free_radius", effects=[DamperTemperature()])
    assert model.identifier == f"qc_{model.content_hash[:16]}"
    assert model.content_hash != QuarterCar("free_radius").content_hash
