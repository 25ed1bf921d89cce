"""shockheat: thermal load of shock absorbers from a nonlinear quarter-car model.

The package imports without the compiled core (``shockheat._core``); the core is loaded on the
first simulation.
"""

from importlib import metadata as _metadata

from .simulate import Scenario, SimulationResult, simulate, simulate_many

try:
    __version__ = _metadata.version("shockheat")  # stated once, in pyproject.toml
except _metadata.PackageNotFoundError:  # pragma: no cover - a source tree that is not installed
    __version__ = "0+unknown"
__all__ = ["Scenario", "SimulationResult", "simulate", "simulate_many"]
