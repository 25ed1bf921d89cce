"""The main job of ``make demo``: the paper reproduction study through the C++ core."""

from __future__ import annotations

from pathlib import Path

from .reproduction import StudyConfig, psr_table_markdown, run_study


def run_demo(out: Path) -> None:
    """Run :func:`shockheat.reproduction.run_study` with its default configuration into ``out``:
    cases B-E on long records, Figures 3-9, the Psr table, the readings sweep, REPORT.md."""
    results = run_study(StudyConfig(), out)
    print(f"\nreport: {Path(out) / 'REPORT.md'}")
    print(psr_table_markdown(results))
