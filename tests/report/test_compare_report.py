"""``shockheat compare ... --report OUT.html``: the comparison's verdict in plain words, its tables
and every figure of ``--out``, in one file; the path checked before any work.

Data: the compare tests' synthetic drive (``tests/compare/synthetic.py``: the model's own run
with the observables' sensor noise), so that without a planted fault every residual is that
noise and the locator flags nothing (each view's false-alarm probability is 1 %; the seeds
used here raise no alarm), and a fault planted in a known time interval of F_sh is the only
thing the report may point at.
"""

from __future__ import annotations

import base64

import numpy as np
import pytest
from report_helpers import Page
from shockheat.cli import main
from shockheat.compare import compare, comparison_report, write_html_report
from shockheat.compare.verdict import flagged_intervals
from synthetic import SIGMA, dyno_measurement, vehicle_measurement, with_channels, write

CHANNELS = ["a1", "a2", "dz", "F_sh"]


@pytest.fixture(scope="module")
def clean_drive(tmp_path_factory):
    m, _ = vehicle_measurement(duration=15.0, seed=6)
    valve = np.random.default_rng(0).standard_normal(m.t.size)  # unrelated to every residual
    return write(with_channels(m, I_valve=valve), tmp_path_factory.mktemp("drive") / "drive&<1>.csv")


def test_report_embeds_every_figure_of_out_and_says_all_channels_agree(tmp_path, clean_drive):
    out, report = tmp_path / "figures", tmp_path / "report.html"
    assert main(["compare", str(clean_drive), "--out", str(out), "--report", str(report)]) == 0
    page = Page(report.read_text(encoding="utf-8"))
    files = sorted(out.glob("*.png"))
    embedded = [base64.b64decode(str(a["src"]).removeprefix("data:image/png;base64,")) for a in page.attributes("img")]
    assert len(files) == 10 and sorted(embedded) == sorted(p.read_bytes() for p in files)  # the same drawings
    assert all(a["alt"] for a in page.attributes("img"))
    assert page.headings[0] == "Model against measurement: drive&<1>.csv"
    lead = next(t for t in page.text if t.startswith("The model was compared with"))
    assert f"with {clean_drive} (vehicle test" in lead
    assert "on 4 channels. All of them agree with the measurement within its noise" in lead
    for name in CHANNELS:
        assert any(t.startswith(f"{name} [") and t.endswith("agrees with the measurement within its noise.")
                   for t in page.text), name  # fmt: skip
    assert "The residuals depend on none of the auxiliary channels (I_valve)." in page.text
    fit, flags = page.tables[:2]
    assert fit[0][:4] == ["channel", "unit", "fit [%]", "NRMSE [-]"] and [r[0] for r in fit[1:]] == CHANNELS
    assert all(row[1:] == ["0 of 4", "none", "0", "yes", "yes"] for row in flags[1:])
    assert [a.get("class") for a in page.attributes("tr")].count("highlight") == 0
    assert not list(tmp_path.rglob("*.tmp"))


def test_a_fault_in_a_time_interval_is_located_there_in_plain_words(clean_drive):
    from shockheat.io import read_measurement

    m = read_measurement(clean_drive)
    inside = (m.t >= 8.0) & (m.t < 11.0)
    fault = np.where(inside, 3 * SIGMA["F_sh"] * np.sin(2 * np.pi * 3.0 * m.t), 0.0)
    c = compare(with_channels(m, F_sh=m["F_sh"] + fault))
    report = comparison_report(c, images={})
    lead, channels = report.summary[0], report.summary[1].items  # type: ignore[union-attr]
    assert "1 of 4 departs from the measurement (F_sh); a1, a2, dz agree with it within its noise." in lead
    sentence = channels[CHANNELS.index("F_sh")]
    assert "departs from the measurement in" in sentence and "time windows (t = " in sentence
    for start, end in flagged_intervals(c.windows["F_sh"]):  # every flagged interval meets the planted one
        assert start < 11.0 and end > 8.0 and f"{start:.3g}–{end:.3g} s" in sentence
    flags = report.sections[0].blocks[2]
    assert flags.highlight == frozenset({CHANNELS.index("F_sh")})  # type: ignore[union-attr]


def test_a_residual_that_follows_an_auxiliary_channel_is_named_with_its_form(clean_drive):
    """A force proportional to I_valve·sign(dv) (a valve current scaling a dissipative force)
    missing from the model: the summary names I_valve and that form, its table row is marked."""
    from shockheat.io import read_measurement

    m = read_measurement(clean_drive)
    dv = compare(m).modelled("dv")  # the sign of the modelled relative velocity over the compared samples
    valve = m["I_valve"]
    keep = m.t.size - dv.size  # the settling window's samples, before the compared ones
    sign_dv = np.concatenate([np.ones(keep), np.sign(dv)])
    c = compare(with_channels(m, F_sh=m["F_sh"] + 3 * SIGMA["F_sh"] * valve * sign_dv))
    report = comparison_report(c, images={})
    sentence = report.summary[-1]
    assert sentence == (
        "The residuals depend on the auxiliary channel I_valve (the F_sh residual follows it as a dissipative "
        f"force scaled by it (residual times sign(dv)); p = {c.auxiliary['I_valve']['p_value']:.2g}): what they "
        "measure is missing from the model or its inputs."
    )
    auxiliary = report.sections[1].blocks[-1]
    assert auxiliary.highlight == frozenset({0}) and auxiliary.rows[0][0] == "I_valve"  # type: ignore[union-attr]


def test_damper_dyno_report_through_the_api(tmp_path):
    """A dyno has no start transient (settling window 0 s) and its force loops are drawn."""
    m, _ = dyno_measurement(duration=6.0, seed=1)
    path = write_html_report(compare(m), tmp_path / "dyno.htm")
    page = Page(path.read_text(encoding="utf-8"))
    assert page.headings[0] == "Model against measurement"  # passed in, no file
    lead = next(t for t in page.text if t.startswith("The model was compared with"))
    assert lead.startswith("The model was compared with the measurement passed in (damper dyno test, 6 s at 1000 Hz "
                           "after a settling window of 0 s) on 1 channel. It agrees")  # fmt: skip
    captions = [t for t in page.text if t.startswith("Figure ")]
    assert [t.split(".")[0] for t in captions] == [f"Figure {k}" for k in range(1, 7)]  # numbered in order
    assert any("Damper force against relative velocity" in t for t in captions)


def test_flagged_windows_next_to_each_other_are_one_interval():
    windows = [{"start": 2.0 * k, "end": 2.0 * (k + 1), "flagged": k in (1, 2, 4)} for k in range(6)]
    assert flagged_intervals(windows) == ((2.0, 6.0), (8.0, 10.0))
    assert flagged_intervals([dict(w, flagged=False) for w in windows]) == ()


@pytest.mark.parametrize(("name", "says"), [("report.txt", "ends in .html or .htm"), ("taken", "existing folder")])
def test_report_path_is_checked_before_the_work(tmp_path, capsys, name, says):
    (tmp_path / "taken").mkdir()
    missing = tmp_path / "no-such-drive.csv"  # the comparison would fail on it, later
    assert main(["compare", str(missing), "--report", str(tmp_path / name)]) == 2
    err = capsys.readouterr().err
    assert "--report" in err and says in err and "no-such-drive" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]
