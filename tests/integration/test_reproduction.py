"""The paper reproduction study on a short configuration: files, table arithmetic,
progress, failure isolation, and clear errors for bad input through the study and the CLI."""

import csv
import math

import numpy as np
import pytest
from shockheat import Scenario
from shockheat.cli import main
from shockheat.paper import PAPER_CASES
from shockheat.reproduction import (
    PAPER_RATIOS,
    Progress,
    StudyConfig,
    run_isolated,
    run_study,
    summarise,
    tyre_second_zero,
)
from shockheat.road import polyharmonic_good_asphalt
from shockheat.road.names import parse_road_name

FIGURES = [
    "fig3_excitation_wheel_body.png", "fig4_work.png", "fig5_heat_flux.png", "fig6_cross_correlation.png",
    "fig7_coherence.png", "fig8_H_magnitude.png", "fig9_H_phase.png", "fig_mileage.png", "fig_temperature_rise.png",
    "fig_sweep_ratios.png", "fig_damper_law.png",
]  # fmt: skip
TABLES = [
    "psr_table.csv",
    "psr_table.md",
    "main_cases.csv",
    "sweep.csv",
    "sweep.md",
    "mileage.csv",
    "temperature_rise.csv",
]


@pytest.fixture(scope="module")
def quick_study(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    lines: list[str] = []
    results = run_study(StudyConfig.quick(dpi=40), out, progress=Progress(stream=None, sink=lines))
    return out, results, lines


def test_quick_study_writes_every_figure_table_and_the_report(quick_study):
    out, _, _ = quick_study
    for name in FIGURES:
        path = out / "figures" / name
        assert path.exists() and path.stat().st_size > 1000, name
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
    for name in TABLES:
        assert (out / "tables" / name).stat().st_size > 0, name
    report = (out / "REPORT.md").read_text(encoding="utf-8")
    for name in FIGURES:  # every figure is embedded, by a relative path that exists
        assert f"](figures/{name})" in report, name
    assert "Figures 3–9" in report and "Bendat & Piersol" in report
    # The paper's Psr (Data analysis section: 680.878, 227.549, 2024.819, 547.802 W) stand beside ours.
    for value in ("680.878", "227.549", "2024.819", "547.802"):
        assert value in report


def test_psr_table_ratios_are_ratios_of_its_own_psr_column(quick_study):
    out, _, _ = quick_study
    with (out / "tables" / "psr_table.csv").open() as fh:
        rows = {r["quantity"]: r for r in csv.DictReader(fh)}
    for column in ("paper", "literal", "consistent"):
        psr = {k: float(rows[f"Psr {k} [W]"][column]) for k in "BCDE"}
        for name, a, b in (("D/B", "D", "B"), ("B/C", "B", "C"), ("D/E", "D", "E")):
            ratio = float(rows[f"{name} [-]"][column])
            if math.isfinite(ratio):  # a failed case leaves the ratio NaN, never a stale number
                assert ratio == pytest.approx(psr[a] / psr[b], rel=1e-12), (column, name)
    # The paper's column: Psr B, C, D, E = 680.878, 227.549, 2024.819, 547.802 W (Data analysis section);
    # ratios D/B 2.974, B/C 2.992, D/E 3.696 to the three decimals of the issue.
    assert float(rows["Psr D [W]"]["paper"]) == 2024.819
    for name, value in (("D/B", 2.974), ("B/C", 2.992), ("D/E", 3.696)):
        assert float(rows[f"{name} [-]"]["paper"]) == pytest.approx(value, abs=5e-4)
        assert PAPER_RATIOS[name] == pytest.approx(value, abs=5e-4)


def test_consistent_set_runs_every_case_and_psr_is_work_over_time(quick_study):
    _, results, _ = quick_study
    con = results.main["zastava1100-consistent"]
    assert con.complete, con.failures
    for c in con.cases.values():
        assert c.psr > 0 and c.p_rms > 0
        # Psr over the whole record is the mean of its two halves' Psr (equal halves; eq. 9 is linear in A).
        assert c.psr == pytest.approx(0.5 * sum(c.psr_halves), rel=1e-9)
        # The dissipative consistent damper never injects energy: its k1 = k4 = 0 (parameter TOML).
        assert c.terms["offset"] == 0.0 and c.terms["quadratic"] == 0.0


def test_time_defined_road_removes_speed_from_the_model(quick_study):
    # Eqs. 5-6 contain no speed: the same zr(t) at 35 and 10 m/s gives the same run, so B = D and C = E.
    _, results, _ = quick_study
    s = next(x for x in results.sweep if x.reading.key == "consistent/time")
    assert s.psr("B") == pytest.approx(s.psr("D"), rel=1e-12)
    assert s.psr("C") == pytest.approx(s.psr("E"), rel=1e-12)


def test_progress_is_reported_per_stage_with_elapsed_time(quick_study):
    _, _, lines = quick_study
    text = "\n".join(lines)
    for stage in ("plan:", "sweep 1/3", "sweep 3/3", "main cases zastava1100-paper", "main cases zastava1100-consistent",
                  "mileage zastava1100-paper", "wrote"):  # fmt: skip
        assert stage in text, stage
    assert all(line.startswith("[") and " s] " in line for line in lines)


def test_cli_reproduce_paper_shows_progress(tmp_path, capsys, monkeypatch):
    # The figures are covered by the module's study above; here the CLI path and its progress.
    from shockheat.reproduction import figures

    monkeypatch.setattr(figures, "write_figures", lambda results, out: [])
    assert main(["reproduce-paper", "--quick", "--readings", "consistent", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "sweep 1/1 consistent" in printed and "wrote" in printed
    assert (tmp_path / "REPORT.md").exists()


# ------------------------------------------------------------------------------- robustness
def test_a_diverging_case_is_a_finding_not_a_crash():
    # A damper with negative coefficients in both branches pumps energy in (growth rate ~ c/m1 =
    # 3000/27.5 1/s, as in tests/integration/test_errors.py): the core raises SolverError;
    # run_isolated returns it in place, confirms it with CVODES, and still runs the other case.
    unstable = Scenario(vehicle="zastava1100-consistent", duration=5.0, road=polyharmonic_good_asphalt(seed=0), method="rk4",
                        parameters={"k_rebound": -3000.0, "k_compression": -3000.0, "sigma_dz": 0.01})  # fmt: skip
    good = Scenario(
        vehicle="zastava1100-consistent", duration=5.0, road=polyharmonic_good_asphalt(seed=0), method="rk4"
    )
    out = run_isolated([unstable, good], threads=2)
    assert isinstance(out[0], BaseException) and not isinstance(out[1], BaseException)
    assert out[0].confirmation.startswith("CVODES also fails")
    outcome = summarise("B", out[0], PAPER_CASES[0], StudyConfig.quick(settle=0.0), 5.0, keep=False)
    assert not outcome.ok and "SolverError" in outcome.failure and math.isnan(outcome.psr)
    assert outcome.note.startswith("failed (SolverError; CVODES also fails")


def test_tyre_cubic_second_zero():
    # c3 + c4 D + c5 D^2 = 0 with Table 1's 5000, 500000, 500000: D = (-1 + sqrt(1 - 4*0.01))/2 = -0.0101021 m.
    assert tyre_second_zero(5000.0, 5e5, 5e5) == pytest.approx((-1 + math.sqrt(0.96)) / 2, rel=1e-12)
    assert tyre_second_zero(5000.0, 0.0, 5e5) is None  # no real root: the cubic is monotone


# ------------------------------------------------------------------------------- bad input
def _profile(tmp_path, rows):
    path = tmp_path / "profile.csv"
    path.write_text("x [m], z [mm]\n" + "\n".join(rows) + "\n")
    return str(path)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"road": "iso-Z"}, "unknown ISO 8608 class 'Z'"),
        ({"road": "cobbles"}, "unknown road 'cobbles'"),
        ({"speeds": (-35.0, 10.0)}, r"speed \[m/s\] must be a finite number > 0"),
        ({"speeds": (35.0, float("nan"))}, r"speed \[m/s\] must be a finite number > 0"),
        ({"duration": 5.12}, "record too short for the requested averaging"),
        ({"sweep_duration": 5.0}, "record too short"),
        ({"mileages": (-1.0,)}, "mileage must be a finite number of km >= 0"),
        ({"readings": ("literal/no-such",)}, "unknown readings"),
    ],
)
def test_bad_study_input_is_refused_before_simulating(tmp_path, changes, message):
    with pytest.raises(ValueError, match=message):
        run_study(StudyConfig.quick(**changes), tmp_path, progress=Progress(stream=None))
    assert not (tmp_path / "REPORT.md").exists()


def test_bad_profile_files_are_refused_with_file_and_line(tmp_path):
    decreasing = _profile(tmp_path, ["0, 0", "1, 1", "0.5, 2", "2, 0", "3, 1"])
    with pytest.raises(ValueError, match=r"profile.csv, line 4: distance decreases"):
        StudyConfig.quick(road=decreasing).validate()
    nan = _profile(tmp_path, ["0, 0", "1, nan", "2, 2", "3, 0"])
    with pytest.raises(
        ValueError, match=r"profile.csv, line 3, column 2: 'nan' is not finite \(NaN or inf\) in column 'z \[mm\]'"
    ):
        StudyConfig.quick(road=nan).validate()
    short = _profile(tmp_path, [f"{x}, 0" for x in range(10)])
    with pytest.raises(ValueError, match="the profile covers 9 m"):
        StudyConfig.quick(road=short).validate()


def test_bad_input_through_the_cli_is_a_message_and_exit_code_2(tmp_path, capsys):
    for argv, message in (
        (["--road", "iso-Z"], "unknown ISO 8608 class"),
        (["--speeds", "-35", "10"], "speed [m/s] must be"),
        (["--duration", "5"], "record too short for the requested averaging: duration = 5 s"),
        (["--road", _profile(tmp_path, ["0, 0", "1, 1", "1, 2", "2, 0"])], "duplicate distance"),
    ):
        assert main(["reproduce-paper", "--quick", "--out", str(tmp_path / "o"), *argv]) == 2
        assert message in capsys.readouterr().err, argv


def test_road_names_of_the_study():
    assert parse_road_name("iso-b").road_class == "B"
    assert parse_road_name("iso-A-w0").waviness == 0.0
    spec = parse_road_name("time@35-iso-C")
    assert spec.kind == "time" and spec.reference_speed == 35.0 and spec.road_class == "C"
    # The time-defined road gives the same table at any speed (its reference speed's).
    road = parse_road_name("time-iso-A").build(35.0, 2.0, 1e-3, seed=0)
    a, b = road.time_table(35.0, 2.0), road.time_table(10.0, 2.0)
    np.testing.assert_array_equal(a.zr, b.zr)
