"""Long drives streamed to a file: memory flat in the duration.

:func:`simulate_to_file` integrates a scenario segment by segment (see
:attr:`Scenario.segment_duration`) and writes each segment's samples as they come, through
:class:`~shockheat.io.stream.MeasurementWriter` (``.csv``, ``.csv.gz``, ``.parquet``). Neither
the road table nor the record of the whole drive is ever held at once. The file is the same,
to the last digit, as :meth:`SimulationResult.to_csv` of the in-memory run of the same scenario.

Where the parameter set iterates sigma_dz (the standard deviation of dz over the whole record),
each pass of the iteration streams only dz into a running standard deviation; once sigma_dz
has converged, one more pass with it writes the file (the same run as the converged pass: the
core is deterministic).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import InputError
from ..io.stream import MeasurementWriter
from .pass_state import RunState
from .result import sidecar_metadata
from .runner import run_states
from .scenario import Scenario

__all__ = ["StreamedRun", "simulate_to_file"]


@dataclass
class StreamedRun:
    """What a streamed run leaves besides its file.

    ``path``: the file written (None: none asked for); ``samples``: rows written; ``every``: the decimation;
    ``mean_heat_flux`` [W] (eq. 9, A(T)/T over the whole run, from the quadrature of eq. 7);
    ``sigma_dz`` [m] the value used (``None`` for a damper without the position factor of eq. 3); ``warnings``: the physical-range findings
    (:mod:`~shockheat.simulation.physical`); ``stats``: the core's counters summed over segments.
    """

    scenario: Scenario
    path: Path | None
    samples: int
    every: int
    mean_heat_flux: float
    sigma_dz: float | None
    warnings: list[str] = field(default_factory=list)
    stats: dict[str, Any] = field(default_factory=dict)


def simulate_to_file(
    scenario: Scenario,
    path: str | os.PathLike[str] | None,
    every: int = 1,
    channels: Sequence[str] | None = None,
    progress: Callable[[float, float], None] | None = None,
    metadata: Mapping[str, Any] | None = None,
) -> StreamedRun:
    """Simulate ``scenario`` and stream its samples to ``path`` (with the JSON sidecar).

    ``every``: write every ``every``-th output sample (the quadratures A and W_road are states,
    so A(T)/T read from the decimated file is still the run's eq. 9); ``channels``: the
    channels to write (default all); ``progress(simulated, total)`` [s] after every segment;
    ``metadata`` adds or replaces sidecar keys (as in :meth:`SimulationResult.to_csv`).
    ``path`` None runs the drive without keeping its samples (the summary only). The file
    appears only when complete; a failure raises the run's error (the message naming the
    scenario) and leaves no file.
    """
    state = RunState.prepare(0, scenario, (), sink=None)
    names = list(channels) if channels is not None else list(state.model.output_names)
    units = {q.name: q.unit for q in state.model.outputs}
    unknown = [n for n in names if n not in units]
    if unknown:
        raise InputError(f"no channels {unknown}; channels: {', '.join(units)}", key=unknown[0])
    if path is None:
        state.sink = _Discard()
        psr = _run(state, progress)
        return _summary(state, None, 0, every, psr)
    extra = dict(metadata or {})
    with MeasurementWriter(path, names, units, {**sidecar_metadata(scenario, None), **extra}, every=every) as writer:
        state.sink = writer
        psr = _run(state, progress)
        writer.set_metadata({**sidecar_metadata(scenario, psr), **extra})  # the sidecar states the run's Psr
        written = writer.commit()
    return _summary(state, written, writer.rows, every, psr)


class _Discard:
    def write(self, first: int, t: np.ndarray, channels: Mapping[str, np.ndarray]) -> None:
        pass


def _run(state: RunState, progress: Callable[[float, float], None] | None) -> float:
    """Run ``state`` to its end (raising its failure); its mean heat flux [W]."""
    run_states([state], threads=1, progress=progress)
    if state.failure is not None:
        state.failure.reraise()
    duration = state.segments[-1][1] * state.scenario.output_step
    return (state.last_A - state.first_A) / duration if duration > 0 else math.nan


def _summary(state: RunState, path: Path | None, rows: int, every: int, psr: float) -> StreamedRun:
    assert state.findings is not None
    names = state.model.parameter_names
    sigma = float(state.p[names.index("sigma_dz")]) if "sigma_dz" in names else None
    return StreamedRun(state.scenario, path, rows, every, psr, sigma, state.findings.warnings(), state.stats)
