"""A new user's mistakes get a message naming the file, key or option; --help states defaults and
the names a user may give; a simulated file's sidecar says how it was made."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shockheat
from shockheat import Scenario, simulate
from shockheat.cli import build_parser, main
from shockheat.errors import InputError, MeasurementFileError, ParameterError, RoadProfileError
from shockheat.io import read_measurement
from shockheat.model import registered_effects
from shockheat.parameters import load_parameter_set
from shockheat.road import road_from_name
from shockheat.road.names import ROAD_NAMES_HELP


def _shipped_toml(name: str) -> str:
    from importlib import resources

    return (resources.files("shockheat.parameters") / "sets" / f"{name}.toml").read_text(encoding="utf-8")


def _set_file(tmp_path, text: str, name: str = "car.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# ------------------------------------------------------------------ parameter files
def test_no_spring_stiffness_names_the_parameter_not_a_singular_matrix(tmp_path, capsys):
    # c1 = 0 with c2 > 0: the spring force c2 dz^3 has no slope at the rest point, so the static
    # equilibrium's Jacobian is singular (the free-radius tyre of the consistent set needs it).
    text = _shipped_toml("zastava1100-consistent")
    lines = [("c1 = 0.0" if line.split("=")[0].strip() == "c1" else line) for line in text.splitlines()]
    path = _set_file(tmp_path, "\n".join(lines) + "\n")
    # c1 = 0 is below the spring's declared lower bound (1 kN/m): refused before the rest point.
    with pytest.raises(ParameterError, match=r"c1 = 0 N/m is below its lower bound") as err:
        simulate(Scenario(vehicle=path, duration=0.5))
    assert err.value.key == "values.c1" and "Singular matrix" not in str(err.value)
    assert main(["simulate", "--vehicle", str(path), "--duration", "0.5"]) == 2
    assert "c1" in capsys.readouterr().err


def test_a_parameter_file_without_values_says_so(tmp_path):
    path = _set_file(tmp_path, 'name = "car"\n[model]\ntyre_reference = "equilibrium"\n')
    with pytest.raises(ParameterError, match=r"has no \[values\] table") as err:
        load_parameter_set(path)
    assert err.value.source == str(path) and err.value.key == "values"


def test_an_unknown_degradation_key_is_named_with_the_nearest_one(tmp_path):
    path = _set_file(tmp_path, _shipped_toml("zastava1100-paper") + "sprng = 0.9\n")  # [degradation] is last
    with pytest.raises(ParameterError, match=r"unknown key 'sprng' under \[degradation\].*'spring'") as err:
        load_parameter_set(path)
    assert err.value.source == str(path) and err.value.key == "degradation.sprng"


def test_binary_files_are_named_not_a_bare_unicode_error(tmp_path):
    toml = tmp_path / "car.toml"
    toml.write_bytes(b'name = "\xff\xfe"\n')
    with pytest.raises(ParameterError, match="not UTF-8") as err:
        load_parameter_set(toml)
    assert err.value.source == str(toml)
    csv = tmp_path / "run.csv"
    csv.write_bytes(b"t [s],z1 [m]\n0,\xff\n1,2\n")
    with pytest.raises(MeasurementFileError, match="not UTF-8") as err:
        read_measurement(csv)
    assert err.value.source == str(csv)
    with pytest.raises(RoadProfileError, match="not UTF-8") as err:
        road_from_name(str(csv), 10.0, 1.0)
    assert err.value.source == str(csv)


# ------------------------------------------------------------------ options and values
def test_a_negative_seed_names_its_option(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["simulate", "--seed", "-1"])
    assert exit_.value.code == 2
    assert "argument --seed: must be an integer >= 0, got '-1'" in capsys.readouterr().err


def test_reader_messages_print_numbers_not_numpy_reprs(tmp_path):
    path = tmp_path / "run.csv"
    path.write_text("t [s],z1 [m]\n0,0\n0.1,0\n0.05,0\n")
    with pytest.raises(MeasurementFileError) as err:
        read_measurement(path)
    message = str(err.value)
    assert "np.float64" not in message and "0.05 s after 0.1 s" in message and err.value.line == 4


def test_a_sidecar_that_is_not_an_object_is_named(tmp_path):
    csv = tmp_path / "run.csv"
    csv.write_text("t [s],z1 [m]\n0,0\n0.1,0\n")
    (tmp_path / "run.json").write_text("42\n")
    with pytest.raises(MeasurementFileError, match="one JSON object") as err:
        read_measurement(csv)
    assert err.value.source == str(tmp_path / "run.json")


def test_a_scenario_takes_a_road_name_through_the_one_grammar():
    by_name = Scenario(road="iso-B", duration=2.0)
    built = road_from_name("iso-B", by_name.speed, by_name.duration, by_name.road_step, seed=0)
    np.testing.assert_array_equal(by_name.road_table().zr, Scenario(road=built, duration=2.0).road_table().zr)
    with pytest.raises(InputError, match="unknown ISO 8608 class 'Z'"):
        Scenario(road="iso-Z")
    with pytest.raises(InputError, match="road must be a Road or a road name") as err:
        Scenario(road=3.0)  # type: ignore[arg-type]
    assert err.value.key == "road"


def test_a_single_effect_name_is_one_effect_not_its_letters():
    one = Scenario(effects="damper_temperature")  # type: ignore[arg-type]
    assert one.effects == ("damper_temperature",)
    assert one.model().key() == Scenario(effects=("damper_temperature",)).model().key()


def test_a_duration_that_is_not_a_whole_number_of_output_steps_is_refused():
    # 1.0 / 0.03 = 33.3 steps: today's run would stop at 33 x 0.03 = 0.99 s without a word.
    with pytest.raises(InputError, match=r"not a whole number of output steps.*0\.99 s or 1\.02 s") as err:
        Scenario(output_step=0.03, duration=1.0)
    assert err.value.key == "output_step"
    assert Scenario(output_step=0.03, duration=0.99).output_times()[-1] == pytest.approx(0.99, abs=1e-12)


# ------------------------------------------------------------------ help
def test_help_states_defaults_effect_names_and_road_names():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    text = sub["simulate"].format_help()
    flat = " ".join(text.split())
    assert "(default: 10.0)" in flat and "(default: zastava1100-consistent)" in flat  # --speed, --vehicle
    for name in registered_effects():
        assert name in flat
    assert " ".join(ROAD_NAMES_HELP.split()) in flat
    for command in ("export-c", "reproduce-paper", "demo", "optimize"):
        assert "default" in sub[command].format_help(), command
    assert "(default: None)" not in " ".join(s.format_help() for s in sub.values())


# ------------------------------------------------------------------ provenance
def test_the_sidecar_says_how_the_file_was_made(tmp_path):
    out = tmp_path / "run.csv"
    argv = ["simulate", "--road", "iso-B", "--seed", "3", "--method", "rk4", "--duration", "1",
            "--effect", "tyre_damping", "--speed", "20", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    metadata = read_measurement(out).metadata
    assert json.loads((tmp_path / "run.json").read_text()) == metadata
    road = road_from_name("iso-B", 20.0, 1.0, Scenario.road_step, seed=3)  # the same name, built independently
    assert metadata["road_name"] == "iso-B" and metadata["road_seed"] == 3
    assert metadata["road"] == road.describe()
    assert metadata["effects"] == ["tyre_damping"] and metadata["method"] == "rk4"
    assert metadata["parameters"] == {} and metadata["shockheat_version"] == shockheat.__version__
    assert metadata["speed_m_s"] == 20.0


def test_parameter_overrides_are_in_the_sidecar(tmp_path):
    result = simulate(Scenario(duration=0.5, parameters={"sigma_dz": 0.004}))
    out = result.to_csv(tmp_path / "run.csv")
    assert read_measurement(out).metadata["parameters"] == {"sigma_dz": 0.004}


def test_plots_label_runs_by_road_speed_mileage_and_heat_flux(tmp_path):
    from shockheat.plots import plot_channels, run_label

    a = simulate(Scenario(duration=1.0, speed=35.0, mileage_km=200_000.0, road="iso-B", method="rk4"))
    b = simulate(Scenario(duration=1.0, label="road iso-B (seed 0)", method="rk4"))
    psr = (a["A"][-1] - a["A"][0]) / (a.t[-1] - a.t[0])  # eq. 9 from the written channel A
    label = run_label(a)
    assert "35 m/s" in label and "200,000 km" in label and f"Psr = {psr:.4g} W" in label
    assert label.startswith(a.scenario.road.describe().split(";")[0])
    assert run_label(b).startswith("road iso-B (seed 0), 10 m/s, 0 km")
    assert "case" not in label and "case" not in run_label(b)
    png = plot_channels([a, b], ["z2"], tmp_path / "runs.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs.png"]
