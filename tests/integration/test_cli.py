"""The command line writes the measurement format that the reader accepts."""

import numpy as np
from shockheat.cli import main
from shockheat.io import read_measurement


def test_simulate_writes_a_measurement_csv_and_prints_mean_heat_flux(tmp_path, capsys):
    out, png = tmp_path / "run.csv", tmp_path / "run.png"
    argv = [
        "simulate",
        "--speed",
        "35",
        "--mileage",
        "200000",
        "--duration",
        "2",
        "--out",
        str(out),
        "--plot",
        str(png),
    ]
    assert main(argv) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    printed = capsys.readouterr().out
    assert "mean heat flux Psr" in printed
    m = read_measurement(out)
    assert m.metadata["speed_m_s"] == 35.0 and m.metadata["mileage_km"] == 200000.0
    assert {"zr", "z1", "z2", "F_sh", "P", "A"} <= set(m.channels)
    # Psr printed = A(T)/T of the written channel A (eq. 9 through eq. 7)
    psr = float(printed.split("Psr =")[1].split()[0])
    assert psr == np.round((m["A"][-1] - m["A"][0]) / (m.t[-1] - m.t[0]), 3)


def test_bad_input_gives_an_error_message_not_a_traceback(capsys):
    assert main(["simulate", "--vehicle", "no-such-car"]) == 2
    assert "unknown parameter set" in capsys.readouterr().err
    assert main(["simulate", "--road", "iso-Z"]) == 2
    assert "unknown ISO 8608 class 'Z'" in capsys.readouterr().err


def test_every_road_name_of_the_study_is_accepted_by_simulate(tmp_path, capsys):
    # One grammar: the names the study's readings use (iso-A-w0 failed in simulate before) run here too.
    from shockheat.reproduction.config import default_readings

    for name in sorted({r.road for r in default_readings()}):
        assert main(["simulate", "--road", name, "--duration", "0.5", "--out", str(tmp_path / "r.csv")]) == 0, name
    assert "mean heat flux" in capsys.readouterr().out


def test_the_same_road_name_is_the_same_road_in_simulate_and_in_the_study(tmp_path):
    # simulate's road for iso-A at 35 m/s over T seconds is the study's road for the same speed and record.
    from shockheat.reproduction.config import StudyConfig
    from shockheat.reproduction.study import _Roads

    config = StudyConfig.quick(seed=3)
    study_road = _Roads(config).get("iso-A", 35.0, config.duration)
    out = tmp_path / "run.csv"
    total = config.settle + config.duration
    assert main(["simulate", "--road", "iso-A", "--speed", "35", "--seed", "3", "--duration", str(total),
                 "--out", str(out)]) == 0  # fmt: skip
    zr = read_measurement(out)["zr"]
    table = study_road.time_table(35.0, total, dt=1e-3)  # the core's road-table step
    np.testing.assert_allclose(zr, table.zr[::10][: zr.size], rtol=0, atol=1e-12)
