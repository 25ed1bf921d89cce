"""The diagnosis report, from a result dict of the diagnosis' JSON layout built here.

The numbers of the dict are made up for the test; what is asserted is how the report shows
them (verdict first, ranking kept, accepted rows marked, units from the effects' declarations)
and that a result or figure that does not fit the layout is refused with the key named.
"""

from __future__ import annotations

import copy
import datetime as dt
import math
from typing import Any

import pytest
from report_helpers import Page, png_bytes
from shockheat.errors import InputError, InputFileNotFoundError, OutputPathError
from shockheat.model import registered_effects
from shockheat.report import Figure, diagnosis_document, diagnosis_report

WHEN = dt.datetime(2026, 1, 2, 3, 4, 5, tzinfo=dt.UTC)


def _result() -> dict[str, Any]:
    return {
        "baseline": {"nrmse": 0.40},
        "candidates": [
            {"effect": "coulomb_friction", "accepted": True, "params": {"F_c": 48.2, "v_eps": 0.01},
             "ci95": {"F_c": [41.0, 55.4], "v_eps": 0.002}, "heldout_nrmse": 0.10, "delta_bic": -812.4},
            {"effect": "tyre_damping", "accepted": False, "params": {"c_t": 120.0}, "ci95": {"c_t": None},
             "heldout_nrmse": 0.39, "delta_bic": 6.5},
            {"effect": "gas_preload", "accepted": False, "params": {}, "ci95": {}, "heldout_nrmse": None,
             "delta_bic": None},
        ],
        "verdict": {"effects": ["coulomb_friction"], "error_before": 0.40, "error_after": 0.10},
    }  # fmt: skip


def _figures(tmp_path):
    path = tmp_path / "overlay.png"
    path.write_bytes(png_bytes())
    return {
        "F_sh overlay before and after": path,
        "residual map over dv, before and after": png_bytes(),
        "spectrum": Figure(png_bytes(), alt="Residual spectra of F_sh before and after", caption="Spectra."),
    }


def test_report_says_the_verdict_first_then_ranks_the_candidates(tmp_path):
    path = diagnosis_report(_result(), _figures(tmp_path), tmp_path / "diagnosis.html", created=WHEN)
    page = Page(path.read_text(encoding="utf-8"))
    assert page.headings[:3] == ["Diagnosis: what the model lacks", "Summary", "Contents"]
    lead = next(t for t in page.text if t.startswith("The measurement shows"))
    # 0.40 -> 0.10 is 75 % lower: (0.40 - 0.10) / 0.40
    assert lead == (
        "The measurement shows 1 effect the base model lacks: coulomb_friction. "
        "With it the error changes from NRMSE 0.4 to 0.1 (75 % lower)."
    )
    assert "Tried and not accepted: tyre_damping, gas_preload." in page.text
    header, *rows = page.tables[0]
    assert header == ["effect", "rank", "accepted", "held-out NRMSE [-]", "ΔBIC [-]", "fitted parameters (SI units)"]
    assert [r[0] for r in rows] == ["coulomb_friction ★ accepted", "tyre_damping", "gas_preload"]  # list order
    assert [r[1] for r in rows] == ["1", "2", "3"]
    assert rows[0][2:5] == ["yes", "0.1", "-812.4"] and rows[2][3:5] == ["–", "–"]
    assert [a.get("class") for a in page.attributes("tr")] == [None, "highlight", None, None]
    alts = [a["alt"] for a in page.attributes("img")]
    assert alts == ["F_sh overlay before and after", "residual map over dv, before and after",
                    "Residual spectra of F_sh before and after"]  # fmt: skip


def test_parameters_carry_the_units_their_effects_declare(tmp_path):
    units = {q.name: q.unit for q in registered_effects()["coulomb_friction"].parameters}
    report = diagnosis_document(_result(), {}, created=WHEN)
    table = report.sections[0].blocks[1]
    cell = table.rows[0][5]  # type: ignore[union-attr]
    assert cell == (
        f"F_c = 48.2 {units['F_c']} (95 % interval 41 to 55.4); v_eps = 0.01 {units['v_eps']} (95 % interval ± 0.002)"
    )
    assert "interval not available" in table.rows[1][5]  # type: ignore[union-attr]
    assert table.rows[2][5] == "no parameters"  # type: ignore[union-attr]


def test_an_interval_with_an_unbounded_side_is_said_to_be_unbounded(tmp_path):
    """A parameter the records do not determine has an unbounded interval, which the diagnosis's
    JSON writes as nulls (JSON has no infinity): the report says so instead of failing."""
    result = _result()
    result["candidates"][0]["ci95"] = {"F_c": [None, None], "v_eps": [-math.inf, 0.02]}
    cell = diagnosis_document(result, {}, created=WHEN).sections[0].blocks[1].rows[0][5]  # type: ignore[union-attr]
    assert cell.count("95 % interval unbounded (not determined by these records)") == 2


def test_no_accepted_effect_is_said_so(tmp_path):
    result = _result()
    result["candidates"][0]["accepted"] = False
    result["verdict"] = {"effects": [], "error_before": 0.4, "error_after": 0.4}
    report = diagnosis_document(result, {}, created=WHEN)
    assert report.summary[0] == (
        "No candidate effect is accepted: none explains the measurement enough better than the base model, "
        "whose error stays at NRMSE 0.4."
    )
    assert not report.sections[0].blocks[1].highlight  # type: ignore[union-attr]


@pytest.mark.parametrize(
    ("change", "key"),
    [
        (lambda r: r.pop("verdict"), "verdict"),
        (lambda r: r["baseline"].pop("nrmse"), "baseline.nrmse"),
        (lambda r: r["candidates"][1].pop("delta_bic"), "candidates[1].delta_bic"),
        (lambda r: r["candidates"][0].update(heldout_nrmse="small"), "candidates[0].heldout_nrmse"),
        (lambda r: r["candidates"][0]["params"].update(F_c=True), "candidates[0].params.F_c"),
        (lambda r: r["verdict"].update(error_after=float("nan")), "verdict.error_after"),
        (lambda r: r["candidates"][0]["ci95"].update(F_c=[1.0, "x"]), "candidates[0].ci95.F_c"),
        (lambda r: r["candidates"][2].update(accepted="yes"), "candidates[2]"),
        (lambda r: r.update(candidates={"a": 1}), "candidates"),
        (lambda r: r["verdict"].update(effects=["end_stops"]), "verdict.effects"),
    ],
    ids=["no-verdict", "no-baseline", "no-delta-bic", "text-number", "bool-number", "nan", "bad-interval",
         "accepted-text", "candidates-mapping", "verdict-unknown-effect"],
)  # fmt: skip
def test_a_result_off_the_layout_names_its_key(tmp_path, change, key):
    result = copy.deepcopy(_result())
    change(result)
    with pytest.raises(InputError) as err:
        diagnosis_report(result, {}, tmp_path / "d.html")
    assert err.value.key == key and "diagnosis result" in str(err.value)
    assert not list(tmp_path.iterdir())  # nothing written


def test_output_path_is_checked_before_the_result_and_the_figures(tmp_path):
    (tmp_path / "taken").mkdir()
    missing = {"overlay": tmp_path / "missing.png"}
    with pytest.raises(OutputPathError, match="--report"):
        diagnosis_report({}, missing, tmp_path / "taken", option="--report")
    with pytest.raises(OutputPathError, match="ends in .html or .htm"):
        diagnosis_report({}, missing, tmp_path / "d.txt")
    with pytest.raises(InputFileNotFoundError, match="missing.png"):
        diagnosis_report(_result(), missing, tmp_path / "d.html")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]
