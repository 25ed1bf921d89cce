"""Scenarios and their simulation: the user's question, answered through the C++ core.

(The package is called ``simulation`` so that ``shockheat.simulate`` stays the function.)
"""

from .batch import BatchError, BatchResult, SigmaDzConvergenceError, SimulationFailure
from .physical import TRAVEL_LIMIT, RangeFindings, RangeMonitor
from .progress import ProgressBar
from .result import SimulationResult
from .runner import SIGMA_DZ_TOLERANCE, core_request, simulate, simulate_many, with_label
from .scenario import MAX_SAMPLES, Scenario
from .stream import StreamedRun, simulate_to_file

__all__ = [
    "MAX_SAMPLES", "SIGMA_DZ_TOLERANCE", "TRAVEL_LIMIT", "BatchError", "BatchResult", "RangeFindings",
    "ProgressBar", "RangeMonitor", "Scenario", "SigmaDzConvergenceError", "SimulationFailure", "SimulationResult", "core_request",
    "StreamedRun", "simulate", "simulate_many", "simulate_to_file", "with_label",
]  # fmt: skip
