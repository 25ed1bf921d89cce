"""The bridge to the compiled core ``shockheat._core``: model loading, requests, runs.

``SolverError`` (the integration failed) and ``ModelError`` (a model library does not fulfil the
contract) are the core's exception types, re-exported here; they are looked up on first use, so
the package imports without the compiled core.
"""

from typing import Any

from .commands import CommandSignal, command_columns, command_signal
from .models import core_module, load_core_model, shared_model
from .request import METHODS, MULTISTEPS, CoreRequest, run, run_each

__all__ = [
    "METHODS",
    "MULTISTEPS",
    "CommandSignal",
    "CoreRequest",
    "ModelError",
    "SolverError",
    "command_columns",
    "command_signal",
    "core_module",
    "load_core_model",
    "run",
    "run_each",
    "shared_model",
]


def __getattr__(name: str) -> Any:
    if name in ("SolverError", "ModelError"):
        return getattr(core_module(), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
