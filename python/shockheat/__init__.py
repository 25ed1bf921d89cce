"""shockheat: thermal load of shock absorbers from a nonlinear quarter-car model.

``from shockheat import Scenario, simulate, simulate_many, SimulationResult``. These names are
imported on first use, so that the symbolic model and the code generator (``shockheat.model``,
``shockheat.codegen``, run at build time with CasADi alone) import without the run-time
dependencies of the simulation; the compiled core (``shockheat._core``) is loaded on the first
simulation.
"""

from importlib import import_module as _import_module
from importlib import metadata as _metadata
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .simulation import Scenario, SimulationResult, simulate, simulate_many

try:
    __version__ = _metadata.version("shockheat")  # stated once, in pyproject.toml
except _metadata.PackageNotFoundError:  # pragma: no cover - a source tree that is not installed
    __version__ = "0+unknown"
__all__ = ["Scenario", "SimulationResult", "simulate", "simulate_many"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        value = getattr(_import_module(".simulation", __name__), name)
        globals()[name] = value  # later look-ups do not come here
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
