"""Requests to the core and their runs (the GIL is released while the core integrates)."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .models import core_module

METHODS = ("cvodes", "rk4")
#: CVODES's linear multistep families: BDF with Newton iteration and the dense linear solver (stiff
#: problems), Adams-Moulton with fixed-point iteration (non-stiff problems: no Jacobian, no linear
#: solves, and fewer, cheaper steps where the step is set by accuracy rather than stability).
MULTISTEPS = ("bdf", "adams")


@dataclass
class CoreRequest:
    """One integration for the core; SI throughout.

    ``p`` parameter vector, ``x0`` initial state, ``t_out`` output times [s]; the road table
    ``road_t0`` [s], ``road_dt`` [s], ``road_zr`` [m], ``road_zr_dot`` [m/s], and ``road_inputs``
    the command columns (m × nodes, each in its input's unit, from
    :func:`~shockheat.engine.commands.command_columns`; None: no column, every command input at
    its declared default, and a model without command inputs runs as it always did); ``method``
    ``"cvodes"`` (``multistep`` one of :data:`MULTISTEPS`, tolerances ``rtol``, ``atol`` (one
    value, or one per state in the state's unit), ``max_step`` [s]) or ``"rk4"`` (step
    ``fixed_step`` [s]); ``sens_params`` parameter indices for forward sensitivities and ``sx0``
    (nx × ns) their initial values, column k = ``dx0/dp[sens_params[k]]`` (None: zeros).
    ``t0`` [s] the initial time (None: ``road_t0``). CVODES step budget: ``max_steps`` caps the
    steps of the whole request when given, else ``max_steps_per_second`` [1/s] times the
    simulated time does.
    """

    p: np.ndarray
    x0: np.ndarray
    t_out: np.ndarray
    road_t0: float
    road_dt: float
    road_zr: np.ndarray
    road_zr_dot: np.ndarray
    method: str = "cvodes"
    multistep: str = "bdf"
    rtol: float = 1e-6
    atol: float | np.ndarray = 1e-9
    max_step: float = 0.0
    max_steps: int | None = None
    max_steps_per_second: float = 20_000.0
    fixed_step: float = 1e-3
    sens_params: Sequence[int] = field(default_factory=tuple)
    sx0: np.ndarray | None = None
    t0: float | None = None
    road_inputs: np.ndarray | None = None

    def as_kwargs(self) -> dict[str, Any]:
        """The request as the keyword arguments of ``shockheat._core.simulate``."""
        kwargs: dict[str, Any] = {
            "p": np.ascontiguousarray(self.p, dtype=float),
            "x0": np.ascontiguousarray(self.x0, dtype=float),
            "t_out": np.ascontiguousarray(self.t_out, dtype=float),
            "road_t0": float(self.road_t0),
            "road_dt": float(self.road_dt),
            "road_zr": np.ascontiguousarray(self.road_zr, dtype=float),
            "road_zr_dot": np.ascontiguousarray(self.road_zr_dot, dtype=float),
            "method": self.method,
            "multistep": self.multistep,
            "rtol": float(self.rtol),
            "atol": np.ascontiguousarray(self.atol, dtype=float),
            "max_step": float(self.max_step),
            "max_steps": None if self.max_steps is None else int(self.max_steps),
            "max_steps_per_second": float(self.max_steps_per_second),
            "fixed_step": float(self.fixed_step),
            "sens_params": [int(i) for i in self.sens_params],
        }
        if self.t0 is not None:
            kwargs["t0"] = float(self.t0)
        if self.road_inputs is not None:
            kwargs["road_inputs"] = np.ascontiguousarray(self.road_inputs, dtype=float)
        if self.sx0 is not None:
            kwargs["sx0"] = np.ascontiguousarray(self.sx0, dtype=float)
        return kwargs


def run(handle: Any, requests: Sequence[CoreRequest], threads: int = 1) -> list[dict[str, Any]]:
    """Integrate the requests with the core (GIL released); one result dict each."""
    core = core_module()
    if len(requests) == 1:
        return [core.simulate(handle, **requests[0].as_kwargs())]
    return list(core.simulate_batch(handle, [r.as_kwargs() for r in requests], int(threads)))


_BATCH_PREFIX = re.compile(r"^request (\d+): ")


def run_each(handle: Any, requests: Sequence[CoreRequest], threads: int = 1) -> list[dict[str, Any] | Exception]:
    """Integrate the requests as one threaded batch, each failure kept in its place.

    A failed integration (``SolverError``) becomes the exception object at its request's index,
    with the batch's ``request <i>: `` prefix taken off its message (``t`` and ``flag`` kept); the
    other requests are integrated all the same (the core is deterministic, so a request re-run
    after another one's failure gives the same result to the last digit).
    """
    core = core_module()
    outcome: list[dict[str, Any] | Exception | None] = [None] * len(requests)
    remaining = list(range(len(requests)))
    while remaining:
        try:
            outs = run(handle, [requests[i] for i in remaining], threads)
        except core.SolverError as err:
            match = _BATCH_PREFIX.match(str(err))
            if len(remaining) == 1:
                outcome[remaining.pop()] = err
                continue
            if match is None:  # pragma: no cover - the core prefixes every batch failure
                raise
            failed = remaining.pop(int(match.group(1)))
            outcome[failed] = core.SolverError(str(err)[match.end() :], err.t, err.flag)
            continue
        for i, out in zip(remaining, outs):
            outcome[i] = out
        remaining = []
    return [o for o in outcome if o is not None]
