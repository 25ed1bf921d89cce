"""Model identifiers as shockheat.codegen.contract.identifier documents them: ``qc_{tyre}_{shape}`` for a base
model (the names of the built-in models), ``qc_{first 16 hex digits of the content hash}`` else."""

import pytest
from shockheat.codegen.contract import content_hash, identifier
from shockheat.model import DamperTemperature, QuarterCar


@pytest.mark.parametrize("tyre", ["equilibrium", "free_radius"])
@pytest.mark.parametrize("shape", ["tanh", "maclaurin3"])
def test_base_model_identifier_names_its_structural_choices(tyre, shape):
    assert identifier(QuarterCar(tyre, shape)) == f"qc_{tyre}_{shape}"


def test_model_with_effects_is_named_by_its_content_hash():
    model = QuarterCar("free_radius", effects=[DamperTemperature()])
    assert identifier(model) == f"qc_{content_hash(model)[:16]}"
    assert content_hash(model) != content_hash(QuarterCar("free_radius"))
