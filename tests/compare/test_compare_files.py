"""Files and inputs of ``compare``: each bad file its clear error, nothing passed in modified,
both test kinds, the CLI's JSON and figures, the integrator's error against the sensor noise."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest
from shockheat.cli import main
from shockheat.compare import compare, load_experiment
from shockheat.compare.prediction import predict
from shockheat.errors import InputError, MeasurementFileError
from shockheat.io import Measurement
from synthetic import SIGMA, dyno_measurement, vehicle_measurement, with_channels, write

GOOD = "t [s],zr [m],a2 [m/s^2]\n0,0,0\n0.01,0,0\n0.02,0,0\n0.03,0,0\n0.04,0,0\n0.05,0,0\n0.06,0,0\n0.07,0,0\n"


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize(
    ("text", "kind", "says"),
    [
        (GOOD.replace("t [s],", "tau [s],"), None, "no time column"),
        (GOOD.replace("zr [m]", "z1 [m]"), None, "driven by the measured 'zr'"),
        (GOOD.replace("a2 [m/s^2]", "a2 [furlong]"), None, "unknown unit"),
        (GOOD.replace("0.02,0,0", "0.005,0,0"), None, "decreasing time"),
        (GOOD.replace("0.02,0,0", "0.01,0,0"), None, "duplicate time"),
        (GOOD.replace("0.03,0,0", "0.03,nan,0"), None, "line 5"),
        (GOOD.replace("0.03,0,0", "0.03,abc,0"), None, "line 5"),
        (GOOD.replace("a2 [m/s^2]", "I_valve [-]"), None, "no channel the vehicle model can be compared on"),
        (GOOD.replace("zr [m]", "dv [m/s]"), "damper_dyno", "driven by the measured 'dz'"),
        (GOOD.replace("0.04,0,0", "0.045,0,0"), None, "not uniform"),
    ],
    ids=[
        "no-t",
        "no-zr",
        "unknown-unit",
        "decreasing",
        "duplicate",
        "nan",
        "text",
        "no-channel",
        "dyno-no-dz",
        "nonuniform",
    ],
)
def test_bad_file_gives_its_error_and_is_left_as_it_was(tmp_path, text, kind, says):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    before = _digest(path)
    with pytest.raises(MeasurementFileError) as err:
        compare(path, kind=kind)
    assert says in str(err.value)
    assert str(path) in str(err.value)
    assert _digest(path) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.csv"]


def test_nonuniform_sampling_is_resampled_when_asked(tmp_path):
    t = np.sort(np.concatenate([np.arange(0, 1, 0.01), [0.505]]))
    m = Measurement(None, t, {"zr": np.sin(t), "a2": np.cos(t)}, {"zr": "m", "a2": "m/s^2"})
    with pytest.raises(MeasurementFileError, match="not uniform"):
        load_experiment(m)
    e = load_experiment(m, nonuniform="resample")
    assert e.resampled and np.allclose(np.diff(e.t), np.median(np.diff(t)))
    assert np.allclose(e.channels["zr"], np.sin(e.t), atol=1e-6)  # the spline reproduces a smooth signal


def test_auxiliary_channels_are_kept_in_si():
    t = np.arange(100) * 0.01
    m = Measurement(None, t, {"zr": 0 * t, "a2": 0 * t, "I_valve": 0.5 + 0 * t, "T_sh": 300 + 0 * t},
                    {"zr": "m", "a2": "m/s^2", "I_valve": "A", "T_sh": "K"})  # fmt: skip
    e = load_experiment(m)
    assert e.auxiliary == ("I_valve",) and "T_sh" in e.candidates  # T_sh compared only with the thermal effect


def test_the_measurement_passed_in_is_not_modified():
    m, _ = vehicle_measurement(duration=12.0, seed=4)
    copies = {n: v.copy() for n, v in m.channels.items()}
    t = m.t.copy()
    compare(m, settle=1.0)
    assert np.array_equal(m.t, t)
    assert all(np.array_equal(m.channels[n], copies[n]) for n in copies)


def test_rk4_run_matches_cvodes_far_below_the_sensor_noise():
    """The default fixed-step run against CVODES at rtol 1e-6: an independent integrator."""
    m, _ = vehicle_measurement(duration=10.0, seed=5)
    e = load_experiment(m)
    fixed, adaptive = predict(e, settle=0.0), predict(e, settle=0.0, method="cvodes")
    for name in ("a1", "a2", "dz", "F_sh"):
        error = np.max(np.abs(fixed.channels[name] - adaptive.channels[name]))
        assert error < 0.1 * SIGMA[name], name


def test_dyno_on_its_own_data_and_with_a_friction_fault():
    m, clean = dyno_measurement(duration=20.0, seed=1)
    c = compare(m)
    assert c.compared == ("F_sh",) and c.prediction.settle == 0.0
    assert c.metrics["F_sh"].rms == pytest.approx(SIGMA["F_sh"], rel=0.05)
    assert not any(w["flagged"] for w in c.windows["F_sh"])
    friction = 5 * SIGMA["F_sh"] * np.tanh(m["dv"] / 0.01)  # missing seal friction: a step in dv at 0
    faulted = compare(with_channels(m, F_sh=m["F_sh"] + friction))
    dv_map = faulted.state_bins["F_sh"]["dv"]
    mean, significant = np.asarray(dv_map["mean"]), np.asarray(dv_map["significant"])
    edges = np.asarray(dv_map["edges"][0])
    centres = (edges[1:] + edges[:-1]) / 2
    assert significant.sum() >= len(centres) // 2
    assert np.all(np.sign(mean[significant]) == np.sign(centres[significant]))  # friction's sign is dv's


def test_dyno_without_dv_uses_the_smoothing_derivative():
    m, _ = dyno_measurement(duration=10.0, seed=2)
    without = Measurement(
        None, m.t, {"dz": m["dz"], "F_sh": m["F_sh"]}, {"dz": "m", "F_sh": "N"}, {"kind": "damper_dyno"}
    )
    c = compare(without)
    assert "Savitzky-Golay" in c.prediction.model_description
    assert c.metrics["F_sh"].rms < 1.2 * SIGMA["F_sh"]  # the derivative of a smooth stroke is nearly exact


def test_dyno_refuses_an_effect_of_the_tyre_by_name():
    m, _ = dyno_measurement(duration=4.0, seed=0)
    with pytest.raises(InputError, match="tyre_damping"):
        compare(m, effects=("tyre_damping",))


def test_cli_writes_json_of_every_view_and_figures(tmp_path):
    m, _ = vehicle_measurement(duration=15.0, seed=6)
    rng = np.random.default_rng(0)
    path = write(with_channels(m, I_valve=rng.standard_normal(m.t.size)), tmp_path / "drive.csv")
    out, report = tmp_path / "figures", tmp_path / "report.json"
    assert main(["compare", str(path), "--out", str(out), "--json", str(report)]) == 0
    data = json.loads(report.read_text())
    assert set(data) >= {"channels", "windows", "bands", "auxiliary", "state_bins"}
    assert set(data["channels"]["a2"]) >= {"nrmse", "fit_percent", "rms", "peak", "bias"}
    assert data["channels"]["a2"]["fit_percent"] == pytest.approx(100 * (1 - data["channels"]["a2"]["nrmse"]))
    assert set(data["auxiliary"]["I_valve"]) >= {"correlation", "dependence", "p_value", "significant"}
    assert {p.name for p in out.glob("*.png")} >= {"windows.png", "bands.png", "whiteness.png", "loops.png",
                                                 "auxiliary.png", "state_bins_F_sh.png", "overlay.png"}  # fmt: skip
    assert not list(tmp_path.rglob("*.tmp"))


def test_cli_reports_a_bad_file_without_a_traceback(tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_text(GOOD.replace("zr [m]", "dv [m/s]"), encoding="utf-8")
    assert main(["compare", str(path), "--kind", "damper_dyno"]) == 2
    assert "dz" in capsys.readouterr().err


def test_an_auxiliary_channel_in_amperes_or_volts_is_read(tmp_path):
    path = tmp_path / "rig.csv"
    path.write_text(GOOD.replace("a2 [m/s^2]", "a2 [m/s^2],I_valve [mA],Y [V]").replace(",0,0\n", ",0,0,250,1.5\n"))
    e = load_experiment(path)
    assert e.auxiliary == ("I_valve", "Y")
    assert e.units["I_valve"] == "A" and np.allclose(e.channels["I_valve"], 0.25)  # 250 mA
