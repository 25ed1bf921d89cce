"""The damper-design study: its report is written from the numbers it computed.

A tiny configuration (0.32 s record, one drive, no comfort limit and one limit, no semi-active bound) keeps the test
short; the quantities checked are structural: every heat in the table appears in REPORT.md, each
figure is written, and the designs respect the limit the study set from the vehicle's own comfort.
"""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
from shockheat.optimize.study import StudyConfig, run_design_study
from shockheat.optimize.study_report import write_report


def test_the_report_holds_the_computed_numbers(tmp_path: Path) -> None:
    config = StudyConfig(duration=0.32, speeds=(10.0,), mileages=(0.0,), comfort_factors=(1.2,),
                         semi_active_mileages=())  # fmt: skip
    study = run_design_study(config, progress=lambda line: None)
    report = write_report(study, tmp_path).read_text(encoding="utf-8")
    for name in ("pareto.png", "force_velocity.png", "semi_active.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 0
    with (tmp_path / "tables" / "designs.csv").open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert [r["design"] for r in rows] == ["vehicle", "linear", "linear", "piecewise"]
    own, free = float(rows[0]["wk_rms_m_s2"]), float(rows[1]["wk_rms_m_s2"])
    assert rows[1]["comfort_limit_m_s2"] == ""  # the front's end: no comfort limit
    assert float(rows[2]["comfort_limit_m_s2"]) == pytest.approx(1.2 * free, rel=1e-5)
    assert float(rows[3]["comfort_limit_m_s2"]) == pytest.approx(own, rel=1e-5)
    for row in rows[2:]:
        # the core's re-simulation against the optimiser's limit: within the model error measured in
        # tests/integration/test_optimize.py (a few 1e-3 on short records)
        assert float(row["wk_rms_m_s2"]) <= float(row["comfort_limit_m_s2"]) * (1 + 5e-3)
    for row in rows:
        assert f"{float(row['heat_W']):.4g}" in report
