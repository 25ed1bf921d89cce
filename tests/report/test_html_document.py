"""The document model and its HTML: self-contained, escaped, accessible, written atomically.

The rendered page is read back with the standard library's HTML parser (``report_helpers.Page``),
an independent reader: what it finds is what a browser's parser finds in well-formed HTML.
"""

from __future__ import annotations

import base64
import datetime as dt
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from report_helpers import Page, png_bytes
from shockheat.errors import InputError, InputFileNotFoundError
from shockheat.report import (
    Bullets,
    Column,
    Facts,
    Figure,
    Report,
    Section,
    Table,
    made_with,
    render_html,
    software_versions,
    write_report,
)
from shockheat.report.render import CONTENT_SECURITY_POLICY

HOSTILE = "F<sh> & \"co\" 'x' </table><script>alert(1)</script>"
WHEN = dt.datetime(2026, 1, 2, 3, 4, 5, tzinfo=dt.UTC)


def _report(name: str = "a2", image: bytes | None = None) -> Report:
    table = Table.build(
        f"Fit of {name}",
        [Column("channel"), Column("fit", "%", ".1f"), Column("RMS error", "m/s^2", ".3g"), Column("white")],
        [(name, 93.25, 0.012345, True), ("dz", 71.0, float("nan"), False), ("F_sh", None, math.inf, None)],
        highlight=[1],
        highlight_label="departs",
    )
    figure = Figure(image or png_bytes(), alt=f"Overlay of {name}", caption=f"Measured and modelled {name}.")
    return Report(
        title=f"Report on {name}",
        summary=(f"Plain words about {name}.", Bullets((f"{name} fits.", "dz does not."))),
        sections=(Section("Fit", (Facts({"file": f"{name}.csv"}), table)), Section("Figures", (figure,))),
        provenance=made_with(model="toy model", files={"measurement": f"{name}.csv"}, created=WHEN),
    )


def test_every_text_is_escaped_so_a_hostile_name_shows_as_written():
    page = Page(render_html(_report(HOSTILE)))
    assert not page.attributes("script")  # the name's <script> stays text
    assert len(page.tables) == 1  # its </table> does not close the table early
    assert page.tables[0][1][0] == HOSTILE  # first data row, row header: the name as written
    assert HOSTILE in page.all_text()
    assert page.attributes("img")[0]["alt"] == f"Overlay of {HOSTILE}"
    assert page.captions[0].startswith(f"Fit of {HOSTILE}")
    assert page.headings[0] == f"Report on {HOSTILE}"


def test_the_page_is_self_contained():
    """Nothing is fetched: no script, no link, no URL but data: URIs, and the page's policy says so."""
    html = render_html(_report())
    page = Page(html)
    assert not page.attributes("script") and not page.attributes("link") and not page.attributes("iframe")
    sources = [a["src"] for a in page.attributes("img")]
    assert sources and all(s is not None and s.startswith("data:image/png;base64,") for s in sources)
    assert "http://" not in html and "https://" not in html and "url(" not in html and "@import" not in html
    policy = [a for a in page.attributes("meta") if a.get("http-equiv") == "Content-Security-Policy"]
    assert policy and policy[0]["content"] == CONTENT_SECURITY_POLICY


def test_the_image_is_embedded_byte_for_byte_with_its_pixel_size():
    image = png_bytes(3.0, 2.0, dpi=50)  # 150 x 100 pixels
    img = Page(render_html(_report(image=image))).attributes("img")[0]
    assert img["src"] is not None
    assert base64.b64decode(img["src"].removeprefix("data:image/png;base64,")) == image
    assert (img["width"], img["height"]) == ("150", "100")


def test_summary_comes_first_then_contents_then_sections_then_provenance():
    page = Page(render_html(_report()))
    assert page.headings == ["Report on a2", "Summary", "Contents", "Fit", "Figures", "How this was made"]
    assert page.text.index("Plain words about a2.") < page.text.index("Contents")


def test_table_has_caption_headers_with_units_and_consistent_numbers():
    page = Page(render_html(_report()))
    header, first, second, third = page.tables[0]
    assert header == ["channel", "fit [%]", "RMS error [m/s^2]", "white"]
    assert first == ["a2", "93.2", "0.0123", "yes"]  # .1f (round half to even) and .3g
    assert second[1:] == ["71.0", "not a number", "no"]  # NaN is said, never left blank or silent
    assert third[1:] == ["–", "∞", "–"]
    ths = page.attributes("th")
    assert [a.get("scope") for a in ths[:4]] == ["col"] * 4 and ths[4].get("scope") == "row"


def test_whole_numbers_are_shown_in_full_and_numpy_numbers_as_numbers():
    column = Column("samples")
    assert [column.format_cell(v) for v in (123456, np.int64(7), np.float64(0.000123456), 2.5e9)] == [
        "123456",
        "7",
        "0.0001235",
        "2.5e+09",
    ]
    assert column.is_numeric(np.int64(7)) and not column.is_numeric(True) and not column.is_numeric("7")


def test_highlighted_rows_are_marked_in_words_not_only_colour():
    page = Page(render_html(_report()))
    assert [a.get("class") for a in page.attributes("tr")] == [None, None, "highlight", None]
    assert page.tables[0][2][0] == "dz ★ departs"
    assert "Highlighted rows (★): departs." in page.captions[0]


def test_provenance_names_model_file_software_and_date():
    items = made_with(model="toy model", files={"measurement": "drive.csv"}, command="shockheat x", created=WHEN)
    assert items.items["model"] == "toy model" and items.items["file (measurement)"] == "drive.csv"
    assert items.items["created"] == "2026-01-02T03:04:05+00:00" and items.items["command"] == "shockheat x"
    versions = software_versions()
    assert versions["numpy"] != "not installed" and items.items["software"].startswith(f"Python {versions['Python']}")
    assert software_versions(("no-such-distribution-xyz",))["no-such-distribution-xyz"] == "not installed"


def test_written_atomically_and_replaced_whole(tmp_path):
    path = tmp_path / "r.html"
    write_report(_report("first"), path)
    assert "Report on first" in path.read_text(encoding="utf-8")
    write_report(_report("second"), path)
    assert "Report on second" in path.read_text(encoding="utf-8")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.html"]  # no temporary left beside it


def test_a_write_interrupted_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "r.html"
    write_report(_report("first"), path)

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(Path, "write_text", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_report(_report("second"), path)
    assert "Report on first" in path.read_text(encoding="utf-8")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.html"]


@pytest.mark.parametrize(
    ("make", "says"),
    [
        (lambda: Table.build("T", [Column("a"), Column("b")], [("x",)]), "row 1 has 1 cells, the table has 2"),
        (lambda: Table.build("T", [Column("a")], [("x",)], highlight=[3]), "highlighted rows [3] do not exist"),
        (lambda: Column("fit", "%", "not-a-format"), "is not a number format"),
        (lambda: Figure(b"GIF89a" + bytes(40), alt="x", caption="c", name="f.gif"), "f.gif: is not a PNG image"),
        (lambda: Figure(png_bytes(), alt=" ", caption="c", name="overlay"), "overlay: has no alt text"),
    ],
    ids=["short-row", "missing-highlight", "bad-format", "not-png", "no-alt"],
)
def test_mistakes_are_input_errors_naming_the_table_or_figure(make, says):
    with pytest.raises(InputError) as err:
        make()
    assert says in str(err.value)


def test_a_figure_file_is_read_and_a_missing_one_named(tmp_path):
    path = tmp_path / "overlay.png"
    path.write_bytes(png_bytes())
    assert Figure.load(path, alt="a", caption="c").image == path.read_bytes()
    with pytest.raises(InputFileNotFoundError, match="missing.png"):
        Figure.load(tmp_path / "missing.png", alt="a", caption="c", name="overlay")


def test_the_report_package_stays_generic():
    """Importing it pulls in no model, simulation, comparison or diagnosis code (a fresh interpreter)."""
    code = "import sys, shockheat.report; print(' '.join(sorted(m for m in sys.modules if m.startswith('shockheat'))))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    loaded = set(done.stdout.split())
    assert "shockheat.report" in loaded
    forbidden = (
        "shockheat.model",
        "shockheat.simulation",
        "shockheat.engine",
        "shockheat.compare",
        "shockheat.diagnose",
    )
    assert not {m for m in loaded if m.startswith(forbidden)}
