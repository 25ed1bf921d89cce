"""The results of the reproduction study, kept apart from the code that computes or renders them.

:mod:`~shockheat.reproduction.study` fills a :class:`StudyResults`; the output modules
(:mod:`~shockheat.reproduction.tables`, :mod:`~shockheat.reproduction.figures`,
:mod:`~shockheat.reproduction.report`) read it. This module imports none of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .cases import CaseOutcome, ReadingOutcome
from .config import StudyConfig

__all__ = ["StudyResults", "middle_area"]


@dataclass
class StudyResults:
    """Everything the study computed, as the output modules (tables, figures, report) read it.

    ``main``: the long records by vehicle name; ``sweep``: one outcome per reading;
    ``mileage``: vehicle -> speed [m/s] -> mileage [km] -> outcome; ``thermal_rows``: the
    eq. 10 table (Δt [K] for each α [W/(m^2 K)] and S [m^2]); ``timings``: wall time of each
    stage [s]; ``method_check``: RK4 against CVODES rows; ``files``: every file written.
    """

    config: StudyConfig
    main: dict[str, ReadingOutcome]  # by vehicle name: the long records
    sweep: list[ReadingOutcome]
    mileage: dict[str, dict[float, dict[float, CaseOutcome]]]  # vehicle -> speed -> km -> outcome
    thermal_rows: list[dict[str, Any]]
    timings: dict[str, float]
    method_check: list[dict[str, Any]] = field(default_factory=list)
    files: list[Path] = field(default_factory=list)


def middle_area(config: StudyConfig) -> float:
    """The middle one of the stated areas S [m^2] (a member of the list)."""
    areas = sorted(config.areas)
    return areas[(len(areas) - 1) // 2] if len(areas) % 2 else areas[len(areas) // 2]
