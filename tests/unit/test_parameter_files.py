"""Parameter files are never misread: every unknown table or key is refused with the nearest
valid name, the file, the key and the line; and every parameter value, from a file, an
``[effects.NAME]`` table or an override, is checked against its declared physical bounds."""

import math
import tomllib
from pathlib import Path

import pytest
from shockheat import Scenario
from shockheat.errors import InputFileNotFoundError, ParameterError
from shockheat.model import BASE_PARAMETERS, registered_effects
from shockheat.parameters import TABLE_KEYS, load_parameter_set

SHIPPED = Path(__file__).resolve().parents[2] / "python" / "shockheat" / "parameters" / "sets"
CONSISTENT = (SHIPPED / "zastava1100-consistent.toml").read_text(encoding="utf-8")


def _write(tmp_path: Path, text: str, name: str = "car.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _line_of(text: str, fragment: str) -> int:
    """1-based line of the first line containing ``fragment`` (the test's own oracle)."""
    return next(i for i, line in enumerate(text.splitlines(), start=1) if fragment in line)


# (what the shipped text has, the misspelling, the dotted key refused, the nearest valid name)
MISSPELLINGS = [
    ("[model]", "[modle]", "modle", "model"),
    ("[damper]", "[dampre]", "dampre", "damper"),
    ("[degradation]", "[degradaton]", "degradaton", "degradation"),
    ('name = "zastava1100-consistent"', 'nmae = "x"', "nmae", "name"),
    ("tyre_reference =", "tyre_referense =", "model.tyre_referense", "tyre_reference"),
    ("damper_shape =", "damper_shap =", "model.damper_shap", "damper_shape"),
    ('velocity_unit = "m/s"', 'velocty_unit = "cm/s"', "damper.velocty_unit", "velocity_unit"),
    ("sigma_dz =", "sigma_d =", "damper.sigma_d", "sigma_dz"),
    ("c1 = 50000.0", "c11 = 50000.0", "values.c11", "c1"),
    ("reference_km =", "reference_kms =", "degradation.reference_kms", "reference_km"),
    ("spring = 0.95", "sprin = 0.95", "degradation.sprin", "spring"),
]


@pytest.mark.parametrize(("right", "wrong", "key", "nearest"), MISSPELLINGS)
def test_a_misspelt_table_or_key_is_refused_with_the_nearest_name_file_key_and_line(
    tmp_path, right, wrong, key, nearest
):
    assert right in CONSISTENT  # the shipped file has the key the test misspells
    text = CONSISTENT.replace(right, wrong, 1)
    path = _write(tmp_path, text)
    with pytest.raises(ParameterError) as err:
        load_parameter_set(path)
    assert err.value.source == str(path) and err.value.key == key
    assert err.value.line == _line_of(text, wrong)
    assert f"did you mean {nearest!r}" in str(err.value) and str(path) in str(err.value)


@pytest.mark.parametrize("effect", sorted(registered_effects()))
def test_an_unknown_key_in_every_effect_table_is_refused(tmp_path, effect):
    known = [q.name for q in registered_effects()[effect].parameters]
    wrong = known[0] + "x"
    path = _write(tmp_path, CONSISTENT + f"\n[effects.{effect}]\n{wrong} = 1.0\n")
    with pytest.raises(ParameterError, match=f"did you mean {known[0]!r}") as err:
        load_parameter_set(path)
    assert err.value.source == str(path) and err.value.key == f"effects.{effect}.{wrong}"
    assert err.value.line == _line_of(path.read_text(encoding="utf-8"), f"{wrong} = 1.0")


def test_an_unknown_effect_table_is_refused_with_the_nearest_effect(tmp_path):
    path = _write(tmp_path, CONSISTENT + "\n[effects.damper_temprature]\nC_th = 1500.0\n")
    with pytest.raises(ParameterError, match="did you mean 'damper_temperature'") as err:
        load_parameter_set(path)
    assert err.value.key == "effects.damper_temprature" and err.value.source == str(path)
    assert err.value.line == _line_of(path.read_text(encoding="utf-8"), "[effects.damper_temprature]")


def test_the_layout_names_every_key_the_shipped_sets_use():
    # Every table and key of the shipped sets is known to the layout (else they would not load).
    for path in SHIPPED.glob("*.toml"):
        data = tomllib.loads(path.read_text(encoding="utf-8"))
        for table, keys in TABLE_KEYS.items():
            assert set(data.get(table, {})) <= set(keys), (path.name, table)
        load_parameter_set(path)


@pytest.mark.parametrize(
    ("text", "key", "message"),
    [
        ("name = 'x'\n", "values", r"no \[values\] table"),
        (CONSISTENT.replace("[model]", "model = 3\n[modelx]"), "model", "must be a table"),
        (CONSISTENT.replace('damper_shape = "tanh"', 'damper_shape = "sine"'), "model.damper_shape", "one of"),
        (CONSISTENT.replace("spring = 0.95", "spring = 'a lot'"), "degradation.spring", "finite number > 0"),
        (CONSISTENT.replace("c1 = 50000.0", "c1 = 'stiff'"), "values.c1", "must be a finite number"),
        (CONSISTENT.replace("m1 = 27.5\n", ""), "values.m1", "missing values"),
        (CONSISTENT.replace('sigma_dz = "iterate"', "sigma_dz = true"), "damper.sigma_dz", "must be > 0 m"),
    ],
)
def test_wrong_values_and_missing_tables_name_the_file_and_key(tmp_path, text, key, message):
    path = _write(tmp_path, text)
    with pytest.raises(ParameterError, match=message) as err:
        load_parameter_set(path)
    assert err.value.source == str(path) and err.value.key == key


def test_a_misspelt_name_in_python_is_refused_too():
    with pytest.raises(ParameterError, match="did you mean 'velocity_unit'") as err:
        load_parameter_set("zastava1100-paper").replace(velocty_unit="cm/s")
    assert err.value.key == "velocty_unit"


def test_unreadable_files_name_the_file(tmp_path):
    with pytest.raises(InputFileNotFoundError) as missing:
        load_parameter_set(tmp_path / "none.toml")
    assert missing.value.source == str(tmp_path / "none.toml")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00name")
    with pytest.raises(ParameterError, match="is not UTF-8 text") as err:
        load_parameter_set(binary)
    assert err.value.source == str(binary)


# ---------------------------------------------------------------------------------------------
# Bounds
# ---------------------------------------------------------------------------------------------


def test_every_base_and_effect_parameter_declares_finite_bounds_around_its_default():
    quantities = list(BASE_PARAMETERS) + [q for cls in registered_effects().values() for q in cls.parameters]
    for q in quantities:
        assert math.isfinite(q.lower) and math.isfinite(q.upper) and q.lower < q.upper, q.name
        assert q.lower <= q.default <= q.upper, q.name
        assert q.off is None or q.lower <= q.off <= q.upper, q.name


@pytest.mark.parametrize("vehicle", ["zastava1100-paper", "zastava1100-consistent"])
@pytest.mark.parametrize("mileage_km", [0.0, 200_000.0])
def test_the_shipped_sets_lie_inside_the_bounds(vehicle, mileage_km):
    effects = tuple(registered_effects())
    Scenario(vehicle=vehicle, mileage_km=mileage_km, effects=effects).parameter_vector()


# The cases users met: each refused before the run, naming the parameter, value, bounds and unit.
# Sources of the bounds: the comments beside each Quantity (F_c >= 0: friction opposes motion,
# <= 500 N; C_th >= 100 J/K; beta <= 1 %/K; c1 >= 1 kN/m).
@pytest.mark.parametrize(
    ("effect", "name", "value", "unit", "bounds"),
    [
        ("coulomb_friction", "F_c", 1e4, "N", "[0, 500]"),
        ("coulomb_friction", "F_c", -30.0, "N", "[0, 500]"),
        ("damper_temperature", "C_th", -10.0, "J/K", "[100, 20000]"),
        ("damper_temperature", "beta", 1.0, "1/K", "[0, 0.01]"),
        (None, "c1", -50_000.0, "N/m", "[1000, 1e+07]"),
    ],
)
def test_values_outside_their_bounds_are_refused_from_python_and_from_a_file(
    tmp_path, effect, name, value, unit, bounds
):
    effects = (effect,) if effect else ()
    with pytest.raises(ParameterError) as err:
        Scenario(vehicle="zastava1100-consistent", effects=effects, parameters={name: value}).parameter_vector()
    message = str(err.value)
    assert f"parameter {name} = {value:.6g} {unit}" in message and f"{bounds} {unit}" in message
    assert "a parameter override" in message and err.value.key == name
    table = f"\n[effects.{effect}]\n{name} = {value}\n" if effect else ""
    text = CONSISTENT.replace(f"{name} = 50000.0", f"{name} = {value}") if not effect else CONSISTENT + table
    path = _write(tmp_path, text)
    with pytest.raises(ParameterError) as err:
        Scenario(vehicle=path).parameter_vector()
    assert err.value.source == str(path)
    assert err.value.key == (f"effects.{effect}.{name}" if effect else f"values.{name}")
    assert f"{bounds} {unit}" in str(err.value)


def test_a_bound_is_checked_after_the_mapping_of_the_file_keys(tmp_path):
    # k3 of the file acts in compression with rebound_coefficient = "k2": the error names the
    # model parameter and the file key that set it.
    path = _write(tmp_path, CONSISTENT.replace("k3 = 662.8", "k3 = -2e5"))
    with pytest.raises(ParameterError, match=r"parameter k_compression = -200000 N/\(velocity unit\)") as err:
        Scenario(vehicle=path).parameter_vector()
    assert err.value.key == "values.k3"
