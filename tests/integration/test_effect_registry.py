"""The effects extension point: a custom effect end to end, entry points, ``[effects.NAME]``
tables in parameter files, and the errors for names that do not exist."""

from importlib import metadata, resources
from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq
from shockheat import Scenario, simulate
from shockheat.errors import InputError, ParameterError
from shockheat.model import Effect, ModelContext, Quantity, effect_by_name, register_effect
from shockheat.model.effects import registry, unregister_effect
from shockheat.parameters import ParameterSet, catalog, load_parameter_set
from shockheat.road import FlatRoad, HarmonicRoad

SHIPPED = Path(str(resources.files("shockheat.parameters") / "sets"))


class GasPreload(Effect):
    """A gas-charged damper's extension force ``F_gas`` [N], acting on both masses like the
    spring (stored energy ``F_gas * dz``), off at F_gas = 0."""

    name = "test_gas_preload"
    parameters = (Quantity("F_gas", "N", "gas force pushing the damper out", 150.0, 0.0, 1000.0, off=0.0),)

    def modify_forces(self, ctx: ModelContext) -> None:
        ctx.forces["F_s"] = ctx.forces["F_s"] + ctx.p["F_gas"]
        ctx.stored_energy.append(ctx.p["F_gas"] * ctx.kinematics["dz"])
        ctx.outputs["F_gas"] = (ctx.p["F_gas"] * ca.SX(1), "N")


@pytest.fixture
def gas_preload():
    register_effect(GasPreload)
    yield GasPreload
    unregister_effect(GasPreload.name)


def test_a_registered_custom_effect_runs_end_to_end(gas_preload):
    # On a flat road the car rests where the spring carries the gas force:
    # c1*dz + c2*dz^3 + F_gas = 0 (the consistent set's damper has no force at rest), solved
    # here independently of the model.
    scenario = Scenario(vehicle="zastava1100-consistent", road=FlatRoad(), duration=1.0,
                        effects=("test_gas_preload",), parameters={"sigma_dz": 0.004, "F_gas": 150.0})  # fmt: skip
    r = simulate(scenario)
    c1, c2 = 50000.0, 10000.0
    dz_rest = brentq(lambda dz: c1 * dz + c2 * dz**3 + 150.0, -0.1, 0.1, xtol=1e-15)
    np.testing.assert_allclose(r["dz"], dz_rest, rtol=1e-9)
    assert r["F_gas"][0] == 150.0 and r.unit("F_gas") == "N"
    np.testing.assert_allclose(r["v2"], 0.0, atol=1e-12)  # at rest it stays at rest
    # Driven, the energy the preload stores (F_gas * dz) closes the balance W_road = A + A_other + E - E(0).
    driven = simulate(Scenario(vehicle="zastava1100-consistent", road=HarmonicRoad([0.2], [0.01], [0.0]),
                               duration=2.0, rtol=1e-10, atol=1e-12, effects=("test_gas_preload",),
                               parameters={"sigma_dz": 0.004, "F_gas": 150.0}))  # fmt: skip
    balance = driven["A"] + driven["A_other"] + driven["E"] - driven["E"][0]
    np.testing.assert_allclose(driven["W_road"], balance, rtol=0, atol=1e-7 * np.max(np.abs(driven["E"])))


def test_an_unknown_effect_name_names_the_known_ones_and_the_nearest():
    with pytest.raises(
        InputError, match=r"unknown effect 'coulomb_frictoin' \(did you mean 'coulomb_friction'\?\)"
    ) as err:
        effect_by_name("coulomb_frictoin")
    assert "damper_temperature" in str(err.value) and "tyre_damping" in str(err.value)


def test_a_class_under_a_taken_name_is_refused():
    class Impostor(Effect):
        name = "tyre_damping"

    with pytest.raises(ValueError, match="registered already"):
        register_effect(Impostor)


class InstalledEffect(Effect):
    """An effect as an installed package would ship it: a constant extra unsprung load [N]."""

    name = "test_installed_load"
    parameters = (Quantity("F_extra", "N", "extra load on the wheel", 10.0, off=0.0),)

    def modify_forces(self, ctx: ModelContext) -> None:
        ctx.forces["F_t"] = ctx.forces["F_t"] + ctx.p["F_extra"]


def _fake_entry_points(group_name, entries):
    real = metadata.entry_points

    def entry_points(*, group=None, **kw):
        if group == group_name:
            return metadata.EntryPoints(metadata.EntryPoint(name, value, group) for name, value in entries.items())
        return real(group=group, **kw)

    return entry_points


def test_an_effect_entry_point_is_discovered(monkeypatch):
    monkeypatch.setattr(registry.metadata, "entry_points", _fake_entry_points(
        registry.ENTRY_POINT_GROUP, {"test_installed_load": f"{__name__}:InstalledEffect"}))  # fmt: skip
    monkeypatch.setattr(registry, "_loaded_entry_points", set())
    try:
        assert type(effect_by_name("test_installed_load")) is InstalledEffect
        model = Scenario(vehicle="zastava1100-consistent", effects=("test_installed_load",)).model()
        assert "F_extra" in model.parameter_names
    finally:
        unregister_effect("test_installed_load")


def my_vehicle() -> ParameterSet:
    """A parameter set as an installed package would offer it (a callable returning one)."""
    return load_parameter_set("zastava1100-consistent").replace(name="test-vehicle", m2=300.0)


MY_VEHICLE_PATH = str(SHIPPED / "zastava1100-paper.toml")


def test_parameter_set_entry_points_load_a_callable_or_a_path(monkeypatch):
    monkeypatch.setattr(catalog.metadata, "entry_points", _fake_entry_points(catalog.ENTRY_POINT_GROUP, {
        "test-vehicle": f"{__name__}:my_vehicle", "test-path": f"{__name__}:MY_VEHICLE_PATH"}))  # fmt: skip
    assert {"test-vehicle", "test-path", "zastava1100-paper"} <= set(catalog.available_parameter_sets())
    assert load_parameter_set("test-vehicle").values["m2"] == 300.0
    assert load_parameter_set("test-path").name == "zastava1100-paper"


def _set_with_effects(tmp_path, tables):
    text = (SHIPPED / "zastava1100-consistent.toml").read_text(encoding="utf-8") + "\n" + tables
    path = tmp_path / "car.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_effect_tables_in_a_parameter_file_add_the_effect_and_set_its_values(tmp_path):
    path = _set_with_effects(tmp_path, "[effects.coulomb_friction]\nF_c = 55.0\n\n[effects.damper_temperature]\n")
    scenario = Scenario(vehicle=path, effects=("tyre_damping", "coulomb_friction"))
    model = scenario.model()
    # the file's effects and the scenario's, each once, applied stage by stage (the oil's fade of
    # the hydraulic force, then the seal friction in parallel, then the tyre's damping)
    assert [e.name for e in model.effects] == ["damper_temperature", "coulomb_friction", "tyre_damping"]
    values = dict(zip(model.parameter_names, scenario.parameter_vector(model)))
    assert values["F_c"] == 55.0  # from the file
    assert values["v_eps"] == effect_by_name("coulomb_friction").parameters[1].default  # not in the file
    assert values["c_t"] == effect_by_name("tyre_damping").parameters[0].default  # added by the scenario


@pytest.mark.parametrize(
    ("tables", "key", "hint"),
    [
        ("[effects.coulomb_frictio]\nF_c = 1.0\n", "effects.coulomb_frictio", "coulomb_friction"),
        ("[effects.coulomb_friction]\nF_cc = 1.0\n", "effects.coulomb_friction.F_cc", "'F_c'"),
        ("[effects.tyre_damping]\nc_t = 'soft'\n", "effects.tyre_damping.c_t", "finite number"),
    ],
)
def test_wrong_effect_tables_are_refused_naming_file_key_and_nearest(tmp_path, tables, key, hint):
    path = _set_with_effects(tmp_path, tables)
    with pytest.raises(ParameterError, match=hint) as err:
        load_parameter_set(path)
    assert err.value.key == key and err.value.source == str(path)
