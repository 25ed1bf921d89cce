"""Any model parameter, effects' included, is settable from the command line (``--set``), and
values outside their bounds, a mistyped speed and an implausible road stop before the run."""

import re

import numpy as np
import pytest
from shockheat.cli import main
from shockheat.io import read_measurement


def _run(tmp_path, name, *extra):
    out = tmp_path / f"{name}.csv"
    argv = ["simulate", "--vehicle", "zastava1100-consistent", "--duration", "1", "--method", "rk4", "--out", str(out)]
    assert main([*argv, *extra]) == 0
    return read_measurement(out)


def test_set_reaches_the_model_and_an_effect_at_its_off_value_is_the_base_model(tmp_path):
    base = _run(tmp_path, "base")
    off = _run(tmp_path, "off", "--effect", "coulomb_friction", "--set", "F_c=0")
    on = _run(tmp_path, "on", "--effect", "coulomb_friction", "--set", "F_c=50")
    # F_c = 0 is the effect's declared "off" value: the friction term vanishes, the motion is the base model's.
    np.testing.assert_allclose(off["z2"], base["z2"], rtol=0, atol=1e-12)
    # The friction force is F_c tanh(dv / v_eps): never above the F_c set, and close to it once
    # |dv| exceeds a few v_eps (0.01 m/s), as it does on this road.
    friction = np.abs(on["F_friction"])
    assert friction.max() <= 50.0 and friction.max() > 0.95 * 50.0
    stiffer = _run(tmp_path, "stiffer", "--set", "c1=60000", "--set", "c1=45000")  # the last one counts
    assert not np.allclose(stiffer["z2"], base["z2"])


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--effect", "coulomb_friction", "--set", "F_c=1e4"], r"parameter F_c = 10000 N is above its upper bound"),
        (["--effect", "damper_temperature", "--set", "C_th=-10"], r"C_th = -10 J/K is below its lower bound"),
        (["--set", "c1=-50000"], r"c1 = -50000 N/m is below its lower bound: it must lie in \[1000, 1e\+07\] N/m"),
        (["--set", "k9=1"], r"unknown parameters \['k9'\]"),
        (["--speed", "1e6"], r"speed 1e\+06 m/s .* above the plausibility bound of 150 m/s"),
    ],
)
def test_out_of_bounds_values_stop_before_the_run_with_one_line(tmp_path, capsys, extra, message):
    out = tmp_path / "never.csv"
    assert main(["simulate", "--duration", "1", "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith("shockheat: error: ") and len(err.strip().splitlines()) == 1
    assert re.search(message, err), err
    assert not out.exists()


def test_a_road_five_metres_high_is_refused(tmp_path, capsys):
    # A 5 m amplitude over a 10 m wavelength (a profile written in mm and read as m would be
    # like it): rms unevenness 5/sqrt(2) = 3.5 m, far above the bound of 1 m.
    x = np.arange(0.0, 200.0, 0.05)
    road = tmp_path / "wall.csv"
    road.write_text("x [m],z [m]\n" + "".join(f"{xi:.3f},{5.0 * np.sin(2 * np.pi * xi / 10.0):.6f}\n" for xi in x))
    assert main(["simulate", "--road", str(road), "--duration", "1"]) == 2
    assert "rms unevenness of 3.5" in capsys.readouterr().err


def test_set_is_refused_when_it_is_not_name_equals_number(capsys):
    for bad in ("c1", "=5", "c1=stiff"):
        with pytest.raises(SystemExit) as exit_:
            main(["simulate", "--set", bad])
        assert exit_.value.code == 2
        assert "expected NAME=VALUE" in capsys.readouterr().err


def test_list_shows_every_parameter_with_unit_and_bounds(capsys):
    assert main(["list"]) == 0
    printed = capsys.readouterr().out
    assert "c1 [N/m] in [1000, 1e+07]" in printed and "F_c [N] in [0, 500] (coulomb_friction)" in printed
