"""The reports in a real browser: headless Chromium loads them, every image decodes, the tables
are there with their rows, the compare report prints to a PDF, and a screenshot is taken (its
path printed at the end of the run).

The check runs on a copy of each report with a small script added that writes what the
browser sees (each image's natural size, each table's rows) into the page, read back with
``--dump-dom``; the copy drops the page's Content Security Policy, which forbids scripts. The
screenshot is of the report itself, policy and all: the matplotlib blue of its plotted lines
in the screenshot shows that the browser drew the images under the page's own policy.
"""

from __future__ import annotations

import datetime as dt
import html
import json
import re
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.image import imread
from report_helpers import png_bytes
from shockheat.cli import main
from shockheat.report import diagnosis_report
from shockheat.report.render import CONTENT_SECURITY_POLICY
from synthetic import vehicle_measurement, with_channels, write

WIDTH = 1200
#: matplotlib's first line colour, #1f77b4, as 0-1 RGB (the colour of the measured channel).
TAB_BLUE = np.array([0x1F, 0x77, 0xB4]) / 255.0

CHECK = """<script>
addEventListener("load", () => {
  const images = [...document.images].map(i => ({complete: i.complete, naturalWidth: i.naturalWidth,
    naturalHeight: i.naturalHeight, width: Number(i.getAttribute("width")), alt: i.alt}));
  const tables = [...document.querySelectorAll("table")].map(t => ({caption: t.caption.textContent,
    columns: t.tHead.rows[0].cells.length, rows: t.tBodies[0].rows.length}));
  const out = document.createElement("pre");
  out.id = "browser-check";
  out.textContent = JSON.stringify({title: document.title, images, tables,
    height: document.documentElement.scrollHeight});
  document.body.appendChild(out);
});
</script>"""


def _chromium(browser: str, profile: Path, *args: str) -> subprocess.CompletedProcess[str]:
    command = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               f"--user-data-dir={profile}", *args]  # fmt: skip
    return subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)


def _seen_by_browser(browser: str, report: Path, tmp_path: Path) -> dict[str, Any]:
    """Load a checking copy of ``report`` and return what its script found."""
    text = report.read_text(encoding="utf-8")
    policy = f'<meta http-equiv="Content-Security-Policy" content="{CONTENT_SECURITY_POLICY}">'
    assert policy in text
    checking = tmp_path / f"check-{report.name}"
    checking.write_text(text.replace(policy, "").replace("</body>", CHECK + "</body>"), encoding="utf-8")
    run = _chromium(browser, tmp_path / "profile", "--dump-dom", checking.as_uri())
    found = re.search(r'<pre id="browser-check">(.*?)</pre>', run.stdout, re.S)
    assert found, f"the browser wrote no check (status {run.returncode}): {run.stderr[-2000:]}"
    return dict(json.loads(html.unescape(found.group(1))))


def _screenshot(browser: str, report: Path, height: int, out: Path) -> np.ndarray:
    run = _chromium(browser, out.parent / "profile", f"--window-size={WIDTH},{height}", f"--screenshot={out}",
                    report.as_uri())  # fmt: skip
    assert out.is_file(), f"no screenshot (status {run.returncode}): {run.stderr[-2000:]}"
    return np.asarray(imread(out))


def _assert_loaded(seen: dict[str, Any], images: int, table_rows: list[int]) -> None:
    assert len(seen["images"]) == images
    for image in seen["images"]:
        assert image["complete"] and image["naturalWidth"] > 0 and image["naturalHeight"] > 0, image
        assert image["naturalWidth"] == image["width"] and image["alt"], image  # decoded at its stated size
    assert [t["rows"] for t in seen["tables"]] == table_rows


def _blue_pixels(pixels: np.ndarray) -> int:
    return int(np.sum(np.all(np.abs(pixels[..., :3] - TAB_BLUE) < 0.02, axis=-1)))


def test_compare_report_in_headless_chromium(chromium, tmp_path, capsys, screenshot_path):
    m, _ = vehicle_measurement(duration=15.0, seed=6)
    valve = np.random.default_rng(0).standard_normal(m.t.size)
    data = write(with_channels(m, I_valve=valve), tmp_path / "drive&<1>.csv")
    report = tmp_path / "compare.html"
    assert main(["compare", str(data), "--report", str(report)]) == 0
    capsys.readouterr()
    seen = _seen_by_browser(chromium, report, tmp_path)
    assert seen["title"] == "Model against measurement: drive&<1>.csv"  # escaped name shown as written
    # 10 figures (overlay, windows, bands, whiteness, loops, auxiliary, four state-bin maps);
    # tables: fit and flags (4 channels each), bands (4 x 4), state maps (4 x 3), auxiliary (1);
    # no flagged window, so no table of them
    _assert_loaded(seen, 10, [4, 4, 16, 12, 1])
    assert [t["columns"] for t in seen["tables"]] == [8, 6, 8, 5, 8]
    shot = _screenshot(chromium, report, seen["height"], screenshot_path("compare.png"))
    assert shot.shape[:2] == (seen["height"], WIDTH) and _blue_pixels(shot) > 1000
    pdf = tmp_path / "compare.pdf"  # printable: the print style gives a document of several pages
    _chromium(chromium, tmp_path / "profile", "--no-pdf-header-footer", f"--print-to-pdf={pdf}", report.as_uri())
    assert pdf.read_bytes().startswith(b"%PDF") and len(re.findall(rb"/Type\s*/Page\b", pdf.read_bytes())) >= 3


def test_diagnosis_report_in_headless_chromium(chromium, tmp_path, screenshot_path):
    result = {
        "baseline": {"nrmse": 0.4},
        "candidates": [
            {"effect": "coulomb_friction", "accepted": True, "params": {"F_c": 48.2}, "ci95": {"F_c": [41.0, 55.4]},
             "heldout_nrmse": 0.1, "delta_bic": -812.4},
            {"effect": "tyre_damping", "accepted": False, "params": {"c_t": 120.0}, "ci95": {"c_t": 30.0},
             "heldout_nrmse": 0.39, "delta_bic": 6.5},
        ],
        "verdict": {"effects": ["coulomb_friction"], "error_before": 0.4, "error_after": 0.1},
    }  # fmt: skip
    figures = {"overlay before & after": png_bytes(6, 3, 80), "residual map <dv>": png_bytes(4, 3, 80)}
    report = diagnosis_report(result, figures, tmp_path / "diagnosis.html",
                              created=dt.datetime(2026, 1, 2, tzinfo=dt.UTC))  # fmt: skip
    seen = _seen_by_browser(chromium, report, tmp_path)
    _assert_loaded(seen, 2, [2])
    assert [i["alt"] for i in seen["images"]] == list(figures)
    assert seen["tables"][0]["caption"].endswith("Highlighted rows (★): accepted.")
    shot = _screenshot(chromium, report, seen["height"], screenshot_path("diagnosis.png"))
    assert shot.shape[:2] == (seen["height"], WIDTH) and _blue_pixels(shot) > 100
