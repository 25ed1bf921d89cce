"""Self-contained HTML reports: one file, images inline, readable without Python, printable.

- :mod:`~shockheat.report.document`: the document model (:class:`Report`, :class:`Section`,
  :class:`Facts`, :class:`Table` with :class:`Column`, :class:`Figure`, :class:`Bullets`);
- :mod:`~shockheat.report.render`: :func:`render_html` and :func:`write_report` (atomic);
- :mod:`~shockheat.report.provenance`: :func:`made_with`, the "how this was made" facts;
- :mod:`~shockheat.report.diagnosis`: :func:`diagnosis_report`, the report of a diagnosis result.

The comparison's report is :func:`shockheat.compare.write_html_report`.

>>> from shockheat.report import Report, Section, Table, Column, made_with, write_report
>>> table = Table.build("Fit per channel", [Column("channel"), Column("fit", "%", ".1f")], [("a2", 93.2)])
>>> report = Report("Example", ("The model fits a2 well.",), (Section("Fit", (table,)),), made_with(model="toy"))
>>> write_report(report, "example.html")                                # doctest: +SKIP
"""

from .diagnosis import diagnosis_document, diagnosis_report
from .document import Bullets, Cell, Column, Facts, Figure, Report, Section, Table
from .provenance import made_with, software_versions
from .render import render_html, write_report

__all__ = [
    "Bullets",
    "Cell",
    "Column",
    "Facts",
    "Figure",
    "Report",
    "Section",
    "Table",
    "diagnosis_document",
    "diagnosis_report",
    "made_with",
    "render_html",
    "software_versions",
    "write_report",
]
