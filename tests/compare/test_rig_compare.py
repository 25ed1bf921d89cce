"""``compare``, ``fit`` and ``diagnose`` on a rig's own export: the channels mapped with
``--channel``, the results those of the same data in the package's format.

The rig file is written from the arrays of the package-format file: other names, other units
(ms, mm, mm/s, kN), ';' separated with decimal commas. Reading it converts each value back to SI
(a product by a power of ten, exact to an ulp), so every metric must agree with the package
format's to a relative 1e-9 — the numbers are the written arrays', not an output of our code.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from shockheat.cli import main
from shockheat.compare import load_experiment
from shockheat.diagnosis.synth import write_synthetic
from shockheat.io import read_measurement
from synthetic import dyno_measurement, vehicle_measurement, write

MAPPING = ["--channel", "t=Zeit", "--channel", "dz=Weg", "--channel", "dv=2", "--channel", "F_sh=Kraft"]


def _rig_export(own: Path, path: Path) -> Path:
    """The measurement at ``own`` as a dyno's software writes it (no sidecar)."""
    m = read_measurement(own)
    columns = (m.t * 1e3, m["dv"] * 1e3, m["dz"] * 1e3, m["F_sh"] * 1e-3, np.full(m.t.size, 21.0))
    lines = ["# Pruefstand 3, Export", "Zeit [ms];Geschwindigkeit (mm/s);Weg/mm;Kraft in kN;Temperatur Raum"]
    lines += [";".join(repr(float(x)).replace(".", ",") for x in row) for row in zip(*columns)]
    path.write_text("\r\n".join(lines) + "\r\n", encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("rig")
    m, _ = dyno_measurement(duration=6.0, rate=500.0, seed=3)
    own = write(m, folder / "own.csv")
    return own, _rig_export(own, folder / "pruefstand.csv")


def _assert_same_numbers(a: object, b: object, where: str = "") -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        assert set(a) == set(b), where
        for key in a:
            _assert_same_numbers(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list) and isinstance(b, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same_numbers(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-12), where
    else:
        assert a == b, where


def test_compare_of_a_mapped_rig_export_gives_the_metrics_of_the_own_format(files, tmp_path, capsys):
    own, rig = files
    assert main(["compare", str(own), "--json", str(tmp_path / "own.json")]) == 0
    status = main(["compare", str(rig), "--kind", "damper_dyno", *MAPPING, "--json", str(tmp_path / "rig.json")])
    printed = capsys.readouterr()
    assert status == 0, printed.err
    assert "columns read as: 1 'Zeit' [ms] -> t; 2 'Geschwindigkeit' [mm/s] -> dv; 3 'Weg' [mm] -> dz" in printed.out
    mine, theirs = (json.loads((tmp_path / f"{n}.json").read_text()) for n in ("own", "rig"))
    assert "Temperatur_Raum" in theirs["auxiliary"]  # the unmapped column is tested as an explanation
    for key in ("channels", "windows", "bands", "whiteness", "state_bins"):
        _assert_same_numbers(mine[key], theirs[key], key)


def test_compare_without_the_mapping_says_which_option_to_write(files, capsys):
    _, rig = files
    assert main(["compare", str(rig), "--kind", "damper_dyno", "--channel", "t=Zeit"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(rig) in err  # one line, naming the file
    assert "2 'Geschwindigkeit' [mm/s]" in err and "3 'Weg' [mm]" in err and "4 'Kraft' [kN]" in err
    assert "--channel dz=Weg --channel F_sh=Kraft" in err  # the one column in a length unit, in a force unit


def test_a_channel_mapped_twice_is_refused_by_the_option(files, capsys):
    _, rig = files
    assert main(["compare", str(rig), "--channel", "dz=Weg", "--channel", "dz=2"]) == 2
    assert "--channel: channel dz is mapped twice" in capsys.readouterr().err


def test_fit_of_a_mapped_rig_export_gives_the_fit_of_the_own_format(files, tmp_path, capsys):
    own, rig = files
    common = ["--free", "k_rebound", "--kind", "damper_dyno", "--max-evaluations", "8"]
    assert main(["fit", str(own), *common, "--json", str(tmp_path / "own.json")]) == 0
    assert main(["fit", str(rig), *common, *MAPPING, "--json", str(tmp_path / "rig.json")]) == 0
    mine, theirs = (json.loads((tmp_path / f"{n}.json").read_text()) for n in ("own", "rig"))
    for key in ("parameters", "nrmse_before", "nrmse_after"):
        _assert_same_numbers(mine[key], theirs[key], key)


def test_diagnose_of_a_mapped_rig_export_finds_the_hidden_effect(tmp_path, capsys):
    # the record hides Coulomb friction (the synthesis's truth); the rig export of it must lead the
    # diagnosis to the same effect through the mapping
    own = write_synthetic(tmp_path, ["coulomb_friction"], "damper_dyno", seed=7, duration=4.0, rate=250.0)
    rig = _rig_export(own, tmp_path / "export.csv")
    status = main(["diagnose", str(rig), "--kind", "damper_dyno", *MAPPING, "--json", str(tmp_path / "d.json")])
    assert status == 0, capsys.readouterr().err
    assert json.loads((tmp_path / "d.json").read_text())["verdict"]["effects"] == ["coulomb_friction"]


def test_a_mapped_four_post_rig_export_is_the_vehicle_experiment_of_its_arrays(tmp_path):
    # names and units of a four-post rig's logger; the arrays are the package format's, so the
    # experiment must hold them (converted back to SI) with the same roles
    m, _ = vehicle_measurement(duration=4.0, rate=100.0, channels=("a1", "a2"))
    own = load_experiment(write(m, tmp_path / "own.csv"))
    rig = tmp_path / "post.txt"
    rows = zip(m.t, m["zr"] * 1e3, m["a2"] / 9.80665, m["a1"] / 9.80665, np.arange(m.t.size))
    rig.write_text(
        "TIME [s]\tActuator (mm)\tBody acc. (g)\tWheel acc. (g)\tSample\n"
        + "\n".join("\t".join(repr(float(x)) for x in row) for row in rows)
        + "\n"
    )
    mapped = load_experiment(
        read_measurement(rig, channels={"zr": "Actuator", "a2": "body acc.", "a1": "Wheel acc. (g)"}), kind="vehicle"
    )
    assert (mapped.inputs, mapped.candidates, mapped.auxiliary) == (own.inputs, own.candidates, ("Sample",))
    np.testing.assert_array_equal(mapped.t, own.t)
    for name in ("zr", "a1", "a2"):
        np.testing.assert_allclose(mapped.channels[name], own.channels[name], rtol=1e-14, atol=1e-300)
