"""A :class:`~shockheat.report.document.Report` as one self-contained HTML file.

The file needs nothing but a browser: the style sheet is inline, every image is a PNG in a
``data:`` URI, there is no script and no font, stylesheet or image to fetch, and a Content
Security Policy in the page says so to the browser (nothing but inline style and ``data:``
images may load). Every text is HTML-escaped (a channel or file name with ``<`` or ``&`` is shown
as written). The page is readable printed (figures and table rows are not split across pages)
and accessible: the summary comes first, every image has its alt text, tables have a caption,
column headers and row headers, highlighted rows are marked in words as well as in colour.
"""

from __future__ import annotations

import base64
import itertools
import os
from collections.abc import Iterator
from html import escape
from pathlib import Path

from ..io.output import write_text_atomic
from .document import Block, Bullets, Facts, Figure, Report, Table

__all__ = ["CONTENT_SECURITY_POLICY", "render_html", "write_report"]

#: What the page may load: inline style and ``data:`` images, nothing else.
CONTENT_SECURITY_POLICY = "default-src 'none'; img-src data:; style-src 'unsafe-inline'"

_STYLE = """
:root { color-scheme: light; }
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       line-height: 1.45; color: #1a1a1a; background: #fff; max-width: 62rem; margin: 0 auto; padding: 1rem 1.5rem; }
h1 { font-size: 1.6rem; margin-bottom: 0.3rem; }
h2 { font-size: 1.25rem; border-bottom: 1px solid #ccc; padding-bottom: 0.2rem; margin-top: 2rem; }
h3 { font-size: 1.05rem; }
.summary { background: #f3f6fa; border-left: 4px solid #2b5d8a; padding: 0.4rem 1rem; }
nav ol { padding-left: 1.2rem; }
.table { overflow-x: auto; margin: 1rem 0; }
table { border-collapse: collapse; font-size: 0.9rem; }
caption { caption-side: top; text-align: left; font-weight: 600; padding-bottom: 0.3rem; }
th, td { border: 1px solid #bbb; padding: 0.2rem 0.5rem; vertical-align: top; }
thead th { background: #e8e8e8; text-align: left; }
tbody th { text-align: left; font-weight: normal; }
td.number { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.highlight { background: #fff1bf; font-weight: 600; }
.mark { font-size: 0.8em; font-weight: 600; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0.15rem 1rem; }
dt { font-weight: 600; }
dd { margin: 0; overflow-wrap: anywhere; }
figure { margin: 1.2rem 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9rem; color: #333; }
@media print {
  body { max-width: none; padding: 0; font-size: 10pt; }
  .table { overflow: visible; }
  table { font-size: 8pt; }
  nav { display: none; }
  figure, table, tr, dl { break-inside: avoid; }
  h2, h3 { break-after: avoid; }
}
"""


_SUMMARY_CLASS = ' class="summary"'


def _text(value: str) -> str:
    return escape(value, quote=True)


def _facts(facts: Facts) -> str:
    rows = "".join(f"<dt>{_text(k)}</dt><dd>{_text(v)}</dd>" for k, v in facts.items.items())
    title = f"<h3>{_text(facts.title)}</h3>" if facts.title else ""
    return f"{title}<dl>{rows}</dl>"


def _table(table: Table) -> str:
    note = f" Highlighted rows (★): {table.highlight_label}." if table.highlight else ""
    head = "".join(f'<th scope="col">{_text(c.header)}</th>' for c in table.columns)
    body = []
    for index, row in enumerate(table.rows):
        cells = []
        for position, (column, value) in enumerate(zip(table.columns, row)):
            text = _text(column.format_cell(value))
            if position == 0:
                mark = (
                    f' <span class="mark">★ {_text(table.highlight_label)}</span>' if index in table.highlight else ""
                )
                cells.append(f'<th scope="row">{text}{mark}</th>')
            else:
                css = ' class="number"' if column.is_numeric(value) else ""
                cells.append(f"<td{css}>{text}</td>")
        css = ' class="highlight"' if index in table.highlight else ""
        body.append(f"<tr{css}>{''.join(cells)}</tr>")
    return (
        f'<div class="table"><table><caption>{_text(table.caption)}{_text(note)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table></div>"
    )


def _figure(figure: Figure, number: int) -> str:
    data = base64.b64encode(figure.image).decode("ascii")
    width, height = figure.size
    return (
        f'<figure><img src="data:image/png;base64,{data}" width="{width}" height="{height}" '
        f'alt="{_text(figure.alt)}"><figcaption>Figure {number}. {_text(figure.caption)}</figcaption></figure>'
    )


def _block(block: Block, figure_numbers: Iterator[int]) -> str:
    if isinstance(block, str):
        return f"<p>{_text(block)}</p>"
    if isinstance(block, Bullets):
        return "<ul>" + "".join(f"<li>{_text(item)}</li>" for item in block.items) + "</ul>"
    if isinstance(block, Facts):
        return _facts(block)
    if isinstance(block, Table):
        return _table(block)
    return _figure(block, next(figure_numbers))


def render_html(report: Report) -> str:
    """The report as the text of one HTML5 page (UTF-8)."""
    figures = itertools.count(1)  # figures numbered through the report
    sections = [("summary", "Summary", "".join(_block(b, figures) for b in report.summary))]
    for index, section in enumerate(report.sections, start=1):
        sections.append((f"section-{index}", section.title, "".join(_block(b, figures) for b in section.blocks)))
    sections.append(("provenance", report.provenance.title or "How this was made",
                     _facts(Facts(report.provenance.items))))  # fmt: skip
    contents = "".join(f'<li><a href="#{key}">{_text(title)}</a></li>' for key, title, _ in sections[1:])
    parts = [
        f'<section id="{key}" aria-labelledby="{key}-title"{_SUMMARY_CLASS if key == "summary" else ""}>'
        f'<h2 id="{key}-title">{_text(title)}</h2>{html}</section>'
        for key, title, html in sections
    ]
    parts.insert(1, f'<nav aria-label="Contents"><h2>Contents</h2><ol>{contents}</ol></nav>')
    body = "".join(parts)
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en"><head><meta charset="utf-8">'
        f'<meta http-equiv="Content-Security-Policy" content="{CONTENT_SECURITY_POLICY}">'
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        f"<title>{_text(report.title)}</title><style>{_STYLE}</style></head>\n"
        f"<body><header><h1>{_text(report.title)}</h1></header><main>{body}</main></body></html>\n"
    )


def write_report(report: Report, path: str | os.PathLike[str]) -> Path:
    """Write ``report`` as HTML at ``path``, atomically (the file appears whole or not at all)."""
    return write_text_atomic(path, render_html(report))
