"""shockheat diagnose on the command line: outputs, errors before the work, no partial files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from shockheat.cli import main
from shockheat.diagnosis.synth import write_synthetic


@pytest.fixture(scope="module")
def record(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("records")
    return write_synthetic(folder, ["coulomb_friction"], "damper_dyno", seed=7, duration=4.0, rate=250.0)


def test_diagnose_writes_the_json_the_summary_and_the_figures(
    record: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "figures"
    report = tmp_path / "d.html"
    assert main(["diagnose", str(record), "--json", str(tmp_path / "d.json"), "--out", str(out),
                 "--report", str(report)]) == 0  # fmt: skip
    captured = capsys.readouterr()
    assert "verdict: missing effect(s) found: coulomb_friction" in captured.out
    assert "diagnose: round 1: screening" in captured.err  # progress is shown
    result = json.loads((tmp_path / "d.json").read_text())
    assert set(result) >= {"baseline", "candidates", "verdict"}
    assert result["verdict"]["effects"] == ["coulomb_friction"]
    assert result["verdict"]["error_after"] < result["verdict"]["error_before"]
    page = report.read_text(encoding="utf-8")
    assert "coulomb_friction" in page and page.count("data:image/png;base64,") >= 3  # self-contained figures
    names = {p.name for p in out.iterdir()}
    assert {"error_sequence.png", "screen.png", "overlay_F_sh.png", "summary.txt"} <= names


def test_an_unreadable_file_stops_before_any_output(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("t [s],F_sh [N]\n0,1\nnot a number,2\n")
    status = main(["diagnose", str(bad), "--json", str(tmp_path / "d.json"), "--out", str(tmp_path / "o")])
    assert status == 2
    err = capsys.readouterr().err
    assert err.startswith("shockheat: error:") and "bad.csv" in err and "Traceback" not in err
    assert not (tmp_path / "d.json").exists() and not (tmp_path / "o").exists()


def test_an_interrupted_diagnosis_leaves_no_output(
    record: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import importlib

    module = importlib.import_module("shockheat.diagnosis.diagnose")

    def interrupt(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt  # Ctrl-C during the refits, after the baseline and the screen

    monkeypatch.setattr(module, "refit", interrupt)
    status = main(["diagnose", str(record), "--json", str(tmp_path / "d.json"), "--out", str(tmp_path / "o")])
    assert status == 130
    assert not (tmp_path / "d.json").exists()
    assert not (tmp_path / "o").exists() or not any((tmp_path / "o").iterdir())


def test_an_unknown_free_parameter_and_a_report_that_is_not_html_are_clear_errors(
    record: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["diagnose", str(record), "--json", str(tmp_path / "d.json"), "--free", "k_rebnd"]) == 2
    assert "k_rebnd" in capsys.readouterr().err
    assert main(["diagnose", str(record), "--json", str(tmp_path / "d.json"), "--report", str(tmp_path / "r.txt")]) == 2
    assert "--report" in capsys.readouterr().err
    assert not (tmp_path / "d.json").exists()
