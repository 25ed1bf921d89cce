"""``shockheat fit`` end to end: the JSON layout, the fitted TOML run again by ``simulate`` and
``compare`` as it is, the sidecar's noise levels, and a user's mistakes as one line and exit
status 2 before any work."""

from __future__ import annotations

import json

import numpy as np
import pytest
from records import dyno_record, vehicle_record
from shockheat.cli import main
from shockheat.compare import compare
from shockheat.fit import FitProblem
from shockheat.io import write_measurement

TRUTH = {"sigma_dz": 0.0094, "k_rebound": 2200.0, "c1": 46_000.0}


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    """A 20 s vehicle record at 100 Hz made with k_rebound and c1 off the set's values."""
    m = vehicle_record(TRUTH, 0)
    path = tmp_path_factory.mktemp("fit") / "drive.csv"
    return write_measurement(path, m.t, m.channels, m.units, m.metadata)


def test_fit_writes_the_json_layout_and_a_toml_that_simulate_and_compare_run(drive, tmp_path, capsys):
    out, report = tmp_path / "out", tmp_path / "fit.json"
    status = main(["fit", str(drive), "--free", "k_rebound,c1", "--free", "k_compression",
                   "--set", "sigma_dz=0.0094", "--out", str(out), "--json", str(report)])  # fmt: skip
    printed = capsys.readouterr().out
    assert status == 0 and "k_rebound" in printed and "NRMSE" in printed
    data = json.loads(report.read_text())
    assert list(data)[:5] == ["parameters", "nrmse_before", "nrmse_after", "correlation", "unidentifiable"]
    assert set(data["parameters"]) == {"k_rebound", "c1", "k_compression"}
    for entry in data["parameters"].values():
        assert set(entry) >= {"value", "ci95", "start"}
        low, high = entry["ci95"]
        assert low < entry["value"] < high
    # the record was made with these values (the set's for k_compression): within three standard
    # deviations (1.53 half-widths of the 95 % interval; a miss by chance has odds of 1 in 370)
    for name, true in (("k_rebound", 2200.0), ("c1", 46_000.0), ("k_compression", 662.8)):
        entry = data["parameters"][name]
        half = (entry["ci95"][1] - entry["ci95"][0]) / 2
        assert abs(entry["value"] - true) < 1.53 * half, name
    assert all(data["nrmse_after"][c] < data["nrmse_before"][c] for c in data["nrmse_before"])
    assert data["correlation"]["c1"]["c1"] == pytest.approx(1.0)
    assert json.loads((out / "fit.json").read_text()) == data
    assert {p.name for p in out.iterdir()} >= {"fitted.toml", "fit.json", "parameters.md", "overlay_drive_a2.png"}
    toml = out / "fitted.toml"
    assert main(["simulate", "--vehicle", str(toml), "--duration", "1"]) == 0
    # compare with the fitted set reproduces the fit's own final NRMSE (same model, same window)
    again = compare(drive, vehicle=str(toml), settle=data["files"][0]["settle_s"])
    for channel, value in data["nrmse_after"].items():
        assert again.metrics[channel].nrmse == pytest.approx(value, rel=1e-3), channel
    assert main(["compare", str(drive), "--vehicle", str(toml)]) == 0


def test_the_sidecars_noise_level_weights_the_channel(tmp_path):
    """A stated noise is used as it is and reported as the sidecar's; the others are estimated."""
    m = dyno_record({}, seed=4, duration=2.0)
    path = write_measurement(tmp_path / "dyno.csv", m.t, m.channels, m.units, {**m.metadata, "noise": {"F_sh": 4.0}})
    problem = FitProblem([path], free=["k_rebound"])
    level = problem.files[0].noise["F_sh"]
    assert (level.sigma, level.source) == (4.0, "sidecar")
    m2 = dyno_record({}, seed=4, duration=2.0)
    problem = FitProblem([m2], free=["k_rebound"])
    estimated = problem.files[0].noise["F_sh"]
    assert estimated.source == "high-frequency floor"
    assert estimated.sigma == pytest.approx(4.0, rel=0.15)  # the record's noise is 4 N white


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--free", "k_rebond"], "did you mean 'k_rebound'"),
        (["--free", "F_c"], "belongs to the effect coulomb_friction"),
        (["--free", "sigma_dz"], "held at a stated value"),
        (["--free", "c1,c1"], "named twice"),
        (["--free", "c1", "--set", "c1=1"], "below its lower bound"),
        (["--free", "c1", "--out", "fitted.toml"], "--out is a folder"),
        (["--free", "c1", "--json", "report.txt"], "a JSON report ends in .json"),
        (["--free", "c1", "--settle", "1000"], "shorter than half the record"),
    ],
)
def test_a_users_mistake_is_one_line_and_status_2(drive, tmp_path, capsys, arguments, message):
    arguments = [a if not a.endswith((".toml", ".txt")) else str(tmp_path / a) for a in arguments]
    assert main(["fit", str(drive), *arguments]) == 2
    err = capsys.readouterr().err
    assert err.startswith("shockheat: error:") and message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.iterdir())


def test_a_file_with_no_compared_channel_is_refused(tmp_path, capsys):
    m = vehicle_record({"sigma_dz": 0.0094}, 1, duration=4.0)
    path = write_measurement(tmp_path / "road.csv", m.t, {"zr": m.channels["zr"], "I_valve": np.zeros(m.t.size)},
                             {"zr": "m", "I_valve": "A"}, m.metadata)  # fmt: skip
    assert main(["fit", str(path), "--free", "c1"]) == 2
    assert "no channel the vehicle model can be compared on" in capsys.readouterr().err


def test_an_effect_parameter_is_fitted_and_written_as_the_effects_table(tmp_path, capsys):
    """A dyno record with 40 N of seal friction, fitted with the friction effect from F_c = 20 N:
    the interval holds 40 N, and fitted.toml carries [effects.coulomb_friction] that builds the
    same model when read back."""
    from shockheat.parameters import load_parameter_set

    m = dyno_record({"F_c": 40.0}, seed=5, duration=4.0, effects=("coulomb_friction",))
    path = write_measurement(tmp_path / "dyno.csv", m.t, m.channels, m.units, m.metadata)
    out = tmp_path / "out"
    assert main(["fit", str(path), "--effect", "coulomb_friction", "--free", "F_c,k_rebound", "--set", "F_c=20",
                 "--out", str(out)]) == 0  # fmt: skip
    data = json.loads((out / "fit.json").read_text())
    low, high = data["parameters"]["F_c"]["ci95"]
    assert low <= 40.0 <= high and data["parameters"]["F_c"]["start"] == 20.0
    fitted = load_parameter_set(out / "fitted.toml")
    assert fitted.effects["coulomb_friction"]["F_c"] == pytest.approx(data["parameters"]["F_c"]["value"])
    assert fitted.values["k2"] == pytest.approx(data["parameters"]["k_rebound"]["value"])  # rebound_coefficient k2


def test_the_progress_line_reports_evaluations_and_cost():
    import io

    from shockheat.fit.command import FitProgressLine

    stream = io.StringIO()
    line = FitProgressLine(stream, enabled=True, delay=0.0)
    line(3, 1234.5)
    line.close()
    assert "3 evaluations, cost 1234.5" in stream.getvalue() and stream.getvalue().endswith("\n")
    quiet = io.StringIO()
    FitProgressLine(quiet, enabled=False)(3, 1.0)
    assert quiet.getvalue() == ""
