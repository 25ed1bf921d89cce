"""Reproduction of the paper: cases B-E, Figures 3-9, the Psr table, the readings sweep.

M. Demić, Đ. Diligenski, M. Milovanović, "A contribution to research of the influence of
degradation of vehicle vibration parameters on thermal load of shock absorbers", Journal of
Applied Engineering Science, Vol. 11, No. 1, article 246, reports the damper's mean heat flux for
four cases, B (35 m/s, new), C (35 m/s, 200 000 km), D (10 m/s, new), E (10 m/s, 200 000 km),
and concludes that lower speed and new elements give a higher thermal load. It leaves open
several readings (the damper's velocity unit, its rebound branch, σdz, the tyre's reference, how
the degradation factor ξ applies, the road). This package:

1. simulates B-E on a long record for the literal Table 1 set and the physically consistent set
   and analyses excitation -> heat flux after Bendat & Piersol (1024-point segments at 0.01 s,
   the paper's 256 averages when the record allows);
2. sweeps those readings on shorter records;
3. computes Psr against mileage 0-300 000 km and the steady temperature rise of eq. 10;
4. writes figures (PNG), tables (CSV, Markdown) and ``REPORT.md`` from the computed numbers.

Entry points: :func:`run_study` (also ``shockheat reproduce-paper`` and
``studies/paper_reproduction/run.py``), :class:`StudyConfig`.

Modules, each importing only those before it: ``config`` (progress, readings,
:class:`StudyConfig`; roads by the names of :mod:`shockheat.road.names`), ``cases`` (running and
summarising one case), ``results`` (:class:`StudyResults`), ``tables``, ``figures``,
``report_sections`` and ``report`` (the outputs), ``study`` (the stages and :func:`run_study`).
"""

from ..simulation.physical import tyre_second_zero
from .cases import PAPER_RATIOS, run_isolated, summarise
from .config import Progress, StudyConfig
from .results import StudyResults
from .study import run_study
from .tables import psr_table_markdown

__all__ = [
    "PAPER_RATIOS",
    "Progress",
    "StudyConfig",
    "StudyResults",
    "psr_table_markdown",
    "run_isolated",
    "run_study",
    "summarise",
    "tyre_second_zero",
]
