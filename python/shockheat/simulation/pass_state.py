"""One scenario's run through its passes and segments: requests out, outputs in.

A :class:`RunState` knows where its run is (pass, segment, state at the segment's start), turns
the next segment into a :class:`~shockheat.engine.CoreRequest`, and takes the core's outputs:
into a :class:`Sink` (the memory of an in-memory result, or a file), into the running standard
deviation of dz (the sigma_dz iteration) and into the :class:`~.physical.RangeMonitor`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from ..engine import CoreRequest, command_columns
from ..engine.commands import check_signals
from ..errors import ParameterError
from ..model import QuarterCar
from ..road import RoadTable
from .batch import SigmaDzConvergenceError, SimulationFailure
from .physical import RangeFindings, RangeMonitor
from .result import SimulationResult
from .scenario import Scenario

__all__ = [
    "SIGMA_DZ_MAX_ITERATIONS",
    "SIGMA_DZ_START",
    "SIGMA_DZ_TOLERANCE",
    "STEP_BUDGET_FLOOR",
    "ADAMS_RATE_LIMIT",
    "MemorySink",
    "RunState",
    "Sink",
]

#: Relative change of sigma_dz between iterations at which the iteration stops.
SIGMA_DZ_TOLERANCE = 1e-3
#: Passes after the first before an iterated sigma_dz that still moves is a failure.
SIGMA_DZ_MAX_ITERATIONS = 30
#: Fewest CVODES steps a segment may take under the per-second budget (a short run at a tight
#: tolerance needs more than 20 000 a second).
STEP_BUDGET_FLOOR = 500_000
#: Most road-table nodes of a run whose segment tables are kept for the next pass of a sigma_dz
#: iteration (4e6 nodes, 64 MB: an hour at the 1 ms road step); a longer run synthesises each
#: segment's table anew.
ROAD_CACHE_NODES = 4_000_000
#: sigma_dz [m] to start the iteration from, and to keep where dz does not move.
SIGMA_DZ_START = 0.01
#: Fastest rate [1/s] of the linearisation at the rest point up to which ``multistep="auto"``
#: integrates with Adams-Moulton (fixed-point iteration) rather than BDF (Newton). On the package's
#: roads the quarter car takes about 1 CVODES step per millisecond, set by accuracy; a mode much
#: faster than that makes the fixed-point iteration and Adams' small stability region set the
#: step instead. Measured (10.24 s, consistent set, steps Adams / BDF, the cost of a step about
#: equal): the vehicle's own damper (69 1/s at rest) 0.64; with the series compliance of the
#: damper mounts at 2e-6 m/N (704 1/s) 0.71, 1e-6 m/N (1436 1/s) 0.90, 5e-7 m/N (2899 1/s) 1.36,
#: 2e-7 m/N (7289 1/s) 2.4.
ADAMS_RATE_LIMIT = 2000.0


class Sink(Protocol):
    """Where the samples of a run go, in order: ``write(first, t, channels)`` takes samples
    ``first .. first + len(t) - 1`` (``t`` [s], channels by name in SI)."""

    def write(self, first: int, t: np.ndarray, channels: Mapping[str, np.ndarray]) -> None: ...


@dataclass
class MemorySink:
    """Keeps every sample (the in-memory result)."""

    blocks: list[tuple[np.ndarray, dict[str, np.ndarray]]] = field(default_factory=list)

    def write(self, first: int, t: np.ndarray, channels: Mapping[str, np.ndarray]) -> None:
        self.blocks.append((t, dict(channels)))

    def arrays(self) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """Time [s] and channels of every sample written."""
        if len(self.blocks) == 1:  # one segment: its arrays as they are
            t, channels = self.blocks[0]
            return t, dict(channels)
        t = np.concatenate([b[0] for b in self.blocks])
        names = self.blocks[0][1].keys()
        return t, {n: np.concatenate([b[1][n] for b in self.blocks]) for n in names}


@dataclass
class _RunningMoments:
    """Count, mean and sum of squared deviations of the values seen (Chan's pairwise update)."""

    count: int = 0
    mean: float = 0.0
    m2: float = 0.0

    def add(self, values: np.ndarray) -> None:
        n = values.size
        if n == 0:
            return
        mean = float(np.mean(values))
        m2 = float(np.sum((values - mean) ** 2))
        total = self.count + n
        delta = mean - self.mean
        self.m2 += m2 + delta * delta * self.count * n / total
        self.mean += delta * n / total
        self.count = total

    @property
    def std(self) -> float:
        """Population standard deviation (as numpy.std)."""
        return math.sqrt(self.m2 / self.count) if self.count else 0.0


@dataclass
class RunState:
    """One scenario's run. ``sink`` None: the run is kept in memory (every pass is recorded, the
    converged one becomes the result); a sink: passes of a sigma_dz iteration only measure dz,
    and once sigma_dz has converged one more pass with it writes into the sink."""

    index: int
    scenario: Scenario
    model: QuarterCar
    p: np.ndarray
    sens_indices: list[int]
    iterate_sigma: bool
    segments: list[tuple[int, int]]
    sink: Sink | None
    label: str
    multistep: str = "bdf"
    model_key: str = ""
    finished: bool = False
    failure: SimulationFailure | None = None
    result: SimulationResult | None = None
    findings: RangeFindings | None = None
    iterations: int = 0
    stats: dict[str, Any] = field(default_factory=dict)
    first_A: float = math.nan  # [J], A at t = 0 of the recorded pass
    last_A: float = math.nan  # [J], A at the end of the recorded pass
    _converged: bool = False
    _segment: int = 0
    _x: np.ndarray | None = None
    _sens: np.ndarray | None = None
    _memory: MemorySink | None = None
    _dz: _RunningMoments = field(default_factory=_RunningMoments)
    _monitor: RangeMonitor | None = None
    _roads: dict[int, RoadTable] = field(default_factory=dict)

    @classmethod
    def prepare(cls, index: int, scenario: Scenario, sensitivities: Sequence[str], sink: Sink | None) -> RunState:
        """Resolve ``scenario`` (model, parameters, segments); input errors raise here."""
        pset, model, p = scenario.resolved()
        check_signals(model, scenario.command_signals(), (0.0, (scenario.output_count() - 1) * scenario.output_step))
        names = model.parameter_names
        unknown = [s for s in sensitivities if s not in names]
        if unknown:
            raise ParameterError(f"no parameters {unknown} for sensitivities; this model has {names}", key=unknown[0])
        iterate = (
            pset.sigma_dz == "iterate" and "sigma_dz" not in scenario.parameters
            and "sigma_dz" in names  # a damper without the position factor of eq. 3 has none
        )  # fmt: skip
        if iterate:
            p[names.index("sigma_dz")] = SIGMA_DZ_START
        segments = scenario.segments()
        if sensitivities:
            segments = [(0, scenario.output_count() - 1)]  # the core's sensitivities start from sx0 once
        label = scenario.label or f"{pset.name} at {scenario.speed:g} m/s, {scenario.mileage_km:g} km"
        multistep = scenario.multistep
        if multistep == "auto":  # from the parameters the run starts with, for all its passes (rk4: unused)
            stiff = scenario.method != "cvodes" or model.fastest_rate(p) > ADAMS_RATE_LIMIT
            multistep = "bdf" if stiff else "adams"
        return cls(index, scenario, model, p, [names.index(s) for s in sensitivities], iterate, segments, sink, label,
                   multistep)  # fmt: skip

    # ------------------------------------------------------------------ a pass
    @property
    def recording(self) -> bool:
        """This pass's samples go into the sink (else it only measures dz)."""
        return self.sink is None or not self.iterate_sigma or self._converged

    @property
    def pass_complete(self) -> bool:
        return self._segment == len(self.segments)

    def start_pass(self) -> None:
        self._segment, self._x, self._dz = 0, None, _RunningMoments()
        self.stats = {"multistep": self.multistep} if self.scenario.method == "cvodes" else {}
        self._memory = MemorySink() if self.sink is None else None
        parameters = dict(zip(self.model.parameter_names, self.p.tolist()))
        tyre = self.model.tyre_reference
        self._monitor = RangeMonitor(parameters, tyre, self.scenario.output_count()) if self.recording else None

    def next_request(self) -> CoreRequest:
        """The core request of the next segment, from the state the last one ended in."""
        s = self.scenario
        first, last = self.segments[self._segment]
        t_out = np.arange(first, last + 1) * s.output_step
        road = self._roads.get(self._segment)
        if road is None:
            road = s.road_table(float(t_out[0]), float(t_out[-1]), cache_segment=self.sink is None)
            if (self.iterate_sigma or len(self.segments) == 1) and s.duration / s.road_step <= ROAD_CACHE_NODES:
                self._roads[self._segment] = road
        sx0 = None
        if self._x is None:
            x0 = self.model.rest_point(self.p)
            if self.sens_indices:
                sx0 = self.model.rest_point_sensitivity(self.p, x0)[:, self.sens_indices]
            x0[0] += road.zr[0]  # the car stands, at rest, on the road where it starts (independent of p)
            x0[1] += road.zr[0]
        else:
            x0 = self._x
        max_steps: int | None
        if s.max_steps is not None:  # a cap on the whole run: what the segments before left of it
            max_steps = max(1, s.max_steps - int(self.stats.get("steps", 0)))
        else:  # the core's per-second budget, but never below the floor a short, tight run needs
            span = float(t_out[-1] - t_out[0])
            max_steps = STEP_BUDGET_FLOOR if s.max_steps_per_second * span < STEP_BUDGET_FLOOR else None
        commands = command_columns(
            self.model, s.command_signals(), road.t0, road.dt, road.zr.size, (float(t_out[0]), float(t_out[-1]))
        )
        return CoreRequest(
            p=self.p, x0=x0, t_out=t_out, t0=float(t_out[0]), road_t0=road.t0, road_dt=road.dt, road_zr=road.zr,
            road_zr_dot=road.zr_dot, road_inputs=commands, method=s.method, multistep=self.multistep, rtol=s.rtol,
            atol=s.atol, fixed_step=s.fixed_step, max_steps=max_steps, max_steps_per_second=s.max_steps_per_second,
            sens_params=self.sens_indices, sx0=sx0,
        )  # fmt: skip

    def absorb(self, out: Mapping[str, Any]) -> float:
        """Take the core's outputs of the segment just run; returns its simulated time [s]."""
        first, last = self.segments[self._segment]
        skip = 0 if self._segment == 0 else 1  # the boundary sample ended the segment before
        t = np.asarray(out["t"])[skip:].copy()
        # one copy, transposed: every channel a contiguous row of it
        rows = np.ascontiguousarray(np.asarray(out["y"])[skip:].T)
        channels = dict(zip(self.model.output_names, rows))
        self._x = np.asarray(out["x"])[-1].copy()
        for key, value in out.get("stats", {}).items():
            if isinstance(value, (int, float)):
                self.stats[key] = self.stats.get(key, 0) + value
        self.stats["segments"] = self.stats.get("segments", 0) + 1
        if self.iterate_sigma and not self._converged:
            self._dz.add(channels["dz"])
        if self.recording:
            if self._segment == 0:
                self.first_A = float(channels["A"][0])
            self.last_A = float(channels["A"][-1])
            assert self._monitor is not None
            self._monitor.update(first + skip, t, channels, all_finite=bool(np.isfinite(rows).all()))
            (self._memory if self._memory is not None else self.sink).write(first + skip, t, channels)  # type: ignore[union-attr]
            if self.sens_indices:
                self._sens = np.asarray(out["sens"])
        self._segment += 1
        return (last - first) * self.scenario.output_step

    def remaining_time(self) -> float:
        """Simulated time [s] left in this pass (and the recording pass a stream still needs)."""
        s = self.scenario
        left = sum(b - a for a, b in self.segments[self._segment :]) * s.output_step
        return left + (s.duration if not self.recording else 0.0)

    def end_pass(self) -> None:
        """After the last segment: accept the pass, or set up the next one."""
        names = self.model.parameter_names
        if "sigma_dz" not in names:
            self._finish(None)
            return
        i_sigma = names.index("sigma_dz")
        if self.iterate_sigma and not self._converged:
            sigma_used, sigma_new = float(self.p[i_sigma]), self._dz.std
            self.iterations += 1
            if sigma_new > 1e-9 and abs(sigma_new - sigma_used) > SIGMA_DZ_TOLERANCE * sigma_new:
                if self.iterations > SIGMA_DZ_MAX_ITERATIONS:
                    self.fail(SigmaDzConvergenceError(
                        f"sigma_dz did not converge in {SIGMA_DZ_MAX_ITERATIONS} iterations (last "
                        f"{sigma_used * 1e3:.6g} mm, std of dz {sigma_new * 1e3:.6g} mm)", t=self.scenario.duration))  # fmt: skip
                else:
                    self.p[i_sigma] = sigma_new
                return
            self._converged = True
            if self._monitor is None:
                return  # this pass only measured dz: one more with this sigma_dz writes the stream
        self._finish(float(self.p[i_sigma]))

    def _finish(self, sigma_used: float | None) -> None:
        assert self._monitor is not None
        self.findings = self._monitor.findings()
        self.stats["sigma_dz_iterations"] = self.iterations
        self.finished = True
        if self._memory is None:
            return
        t, channels = self._memory.arrays()
        self._memory = None
        names = self.model.output_names
        sens = {n: self._sens[:, j, :].copy() for j, n in enumerate(names)} if self._sens is not None else {}
        self.result = SimulationResult(
            scenario=self.scenario, t=t, channels=channels, units={q.name: q.unit for q in self.model.outputs},
            parameters=dict(zip(self.model.parameter_names, self.p.tolist())), sigma_dz=sigma_used,
            stats=self.stats, sensitivities=sens,
            sensitivity_parameters=tuple(self.model.parameter_names[i] for i in self.sens_indices),
            warnings=self.findings.warnings(),
        )  # fmt: skip

    def fail(self, error: Exception) -> None:
        """End the run with ``error`` as its outcome."""
        self.failure = SimulationFailure.of(self.index, self.label, error)
        self.finished = True
        self._memory = None

    def outcome(self) -> SimulationResult | SimulationFailure:
        """The result, or the failure (after the run finished)."""
        if self.failure is not None:
            return self.failure
        if self.result is None:  # pragma: no cover - a streamed run has no in-memory result
            raise RuntimeError(f"{self.label}: the run was streamed to a file; it has no in-memory result")
        return self.result
