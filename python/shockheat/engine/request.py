"""Requests to the core and their runs (the GIL is released while the core integrates)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .models import core_module

METHODS = ("cvodes", "rk4")


@dataclass
class CoreRequest:
    """One integration for the core; SI throughout.

    ``p`` parameter vector, ``x0`` initial state, ``t_out`` output times [s]; the road table
    ``road_t0`` [s], ``road_dt`` [s], ``road_zr`` [m], ``road_zr_dot`` [m/s]; ``method``
    ``"cvodes"`` (BDF, tolerances ``rtol``, ``atol``, ``max_step`` [s]) or ``"rk4"`` (step
    ``fixed_step`` [s]); ``sens_params`` parameter indices for forward sensitivities and ``sx0``
    (nx × ns) their initial values, column k = ``dx0/dp[sens_params[k]]`` (None: zeros).
    """

    p: np.ndarray
    x0: np.ndarray
    t_out: np.ndarray
    road_t0: float
    road_dt: float
    road_zr: np.ndarray
    road_zr_dot: np.ndarray
    method: str = "cvodes"
    rtol: float = 1e-6
    atol: float = 1e-9
    max_step: float = 0.0
    max_steps: int = 500_000
    fixed_step: float = 1e-3
    sens_params: Sequence[int] = field(default_factory=tuple)
    sx0: np.ndarray | None = None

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
            "rtol": float(self.rtol),
            "atol": float(self.atol),
            "max_step": float(self.max_step),
            "max_steps": int(self.max_steps),
            "fixed_step": float(self.fixed_step),
            "sens_params": [int(i) for i in self.sens_params],
        }
        if self.sx0 is not None:
            kwargs["sx0"] = np.ascontiguousarray(self.sx0, dtype=float)
        return kwargs


def run(handle: Any, requests: Sequence[CoreRequest], threads: int = 1) -> list[dict[str, Any]]:
    """Integrate the requests with the core (GIL released); one result dict each."""
    core = core_module()
    if len(requests) == 1:
        return [core.simulate(handle, **requests[0].as_kwargs())]
    return list(core.simulate_batch(handle, [r.as_kwargs() for r in requests], int(threads)))
