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
