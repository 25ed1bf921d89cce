"""A scenario: the drive to simulate, resolved into a model, a parameter vector and a road."""

from __future__ import annotations

import functools
import math
import threading
from collections import OrderedDict
from collections.abc import Hashable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

import numpy as np

from ..engine import METHODS, MULTISTEPS, CommandSignal, command_signal, shared_model
from ..engine.commands import SignalSource
from ..errors import InputError
from ..model import Effect, QuarterCar, effect_by_name
from ..parameters import ParameterSet, load_parameter_set, model_parameter_values
from ..road import (
    Road,
    RoadTable,
    cached_time_table,
    check_drive_speed,
    check_road_roughness,
    polyharmonic_good_asphalt,
)  # fmt: skip
from ..road.names import ROAD_NAMES_HELP, road_from_name

_T = TypeVar("_T")

#: Most fixed steps, road-table points and output samples one scenario may ask for (a guard
#: against a mistyped step that would run for hours or exhaust memory).
MAX_SAMPLES = 50_000_000


@dataclass(frozen=True)
class Scenario:
    """A drive to simulate.

    ``vehicle``: parameter-set name, TOML path or :class:`ParameterSet`; ``mileage_km`` [km];
    ``speed`` [m/s] (at most :data:`~shockheat.road.MAX_SPEED`); ``road``: a
    :class:`~shockheat.road.Road` or a road name
    (:func:`shockheat.road.road_from_name`, seed 0) (default: the polyharmonic good-asphalt road
    with seed 0); ``duration`` [s] (default 10.24 s, the paper's 1024 points at 0.01 s), a whole
    number of ``output_step`` [s]; ``effects``: effect instances or registered names (or one), added to
    the effects of the parameter set's ``[effects.NAME]`` tables; ``parameters``: overrides of
    model parameter values by name (SI); ``method``: ``"cvodes"`` or ``"rk4"``; ``multistep``
    (cvodes): ``"bdf"`` (BDF, Newton iteration with the model's Jacobian: stiff models),
    ``"adams"`` (Adams-Moulton, fixed-point iteration: non-stiff models, no Jacobian) or
    ``"auto"`` (the default: Adams when the fastest mode at the rest point is slower than
    :data:`~shockheat.simulation.pass_state.ADAMS_RATE_LIMIT`, else BDF); ``rtol``,
    ``atol`` (cvodes); ``fixed_step`` [s] (rk4); ``road_step`` [s], the step of the road table
    the core interpolates. CVODES step budget: ``max_steps``, the most steps of the whole run,
    when given; by default (None) ``max_steps_per_second`` [1/s] steps per simulated second
    (each segment gets at least 500 000).
    ``segment_duration`` [s]: the run is integrated in segments of this much simulated time,
    each starting from the state the one before ended in, so that memory stays flat in the
    duration (results, in memory or streamed to a file, are the same to the last digit for a
    given segment duration; another segment duration restarts CVODES elsewhere and moves them
    within the integration tolerance). ``label`` names the scenario in tables and messages.
    ``signals``: the command signals the effects' inputs read, by input name (e.g.
    ``{"I_valve": (t [s], values [A])}``, or the path of a CSV with a channel of that name, units
    converted); an input without a signal keeps its declared default
    (:mod:`shockheat.engine.commands`).

    The default vehicle is ``zastava1100-consistent`` (dissipative damper, tyre from the free
    radius); ``zastava1100-paper`` is Table 1 of the paper read literally.
    """

    vehicle: str | Path | ParameterSet = "zastava1100-consistent"
    mileage_km: float = 0.0
    speed: float = 10.0
    road: Road | str | None = None
    duration: float = 10.24
    output_step: float = 0.01
    effects: tuple[Effect | str, ...] = ()
    parameters: Mapping[str, float] = field(default_factory=dict)
    method: str = "cvodes"
    multistep: str = "auto"
    rtol: float = 1e-6
    atol: float = 1e-9
    fixed_step: float = 1e-3
    road_step: float = 1e-3
    max_steps: int | None = None
    max_steps_per_second: float = 20_000.0
    segment_duration: float = 100.0
    label: str = ""
    signals: Mapping[str, SignalSource] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_drive_speed(self.speed)
        _positive("duration [s]", self.duration)
        _positive("output_step [s]", self.output_step)
        _positive("fixed_step [s]", self.fixed_step)
        _positive("road_step [s]", self.road_step)
        _positive("rtol", self.rtol)
        _positive("atol", self.atol)
        if self.output_step > self.duration:
            raise ValueError(f"output_step {self.output_step} s is longer than the duration {self.duration} s")
        steps = self.duration / self.output_step
        if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
            shorter, longer = math.floor(steps) * self.output_step, math.ceil(steps) * self.output_step
            raise InputError(
                f"duration {self.duration:g} s is not a whole number of output steps of {self.output_step:g} s "
                f"({steps:.6g}); the last sample would fall at {shorter:.6g} s. Choose duration {shorter:.6g} s "
                f"or {longer:.6g} s, or an output_step that divides it",
                key="output_step",
            )
        if not math.isfinite(self.mileage_km) or self.mileage_km < 0:
            raise ValueError(f"mileage_km must be a finite number >= 0, got {self.mileage_km!r}")
        for what, step in (
            ("output_step", self.output_step),
            ("road_step", self.road_step),
            ("fixed_step", self.fixed_step if self.method == "rk4" else self.duration),
        ):
            if self.duration / step > MAX_SAMPLES:
                raise ValueError(f"{what} {step} s over {self.duration} s asks for more than {MAX_SAMPLES:.0e} points")
        if self.max_steps is not None and (
            isinstance(self.max_steps, bool) or not isinstance(self.max_steps, int) or self.max_steps < 1
        ):
            raise ValueError(
                f"max_steps must be an integer >= 1 or None (per simulated second), got {self.max_steps!r}"
            )
        _positive("max_steps_per_second [1/s]", self.max_steps_per_second)
        _positive("segment_duration [s]", self.segment_duration)
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}; choose one of {METHODS}")
        if self.multistep not in ("auto", *MULTISTEPS):
            raise InputError(
                f"unknown multistep {self.multistep!r}; choose one of {('auto', *MULTISTEPS)}", key="multistep"
            )
        # A single effect name is that one effect (a str is not split into letters).
        effects = (self.effects,) if isinstance(self.effects, (str, Effect)) else self.effects
        object.__setattr__(self, "effects", tuple(effects))
        if not isinstance(self.signals, Mapping):
            raise InputError(
                f"signals must map input names to signals, got {type(self.signals).__name__}", key="signals"
            )
        checked = {str(n): command_signal(str(n), s) for n, s in self.signals.items()}
        object.__setattr__(self, "signals", checked)
        if isinstance(self.road, str):  # a road name of the package's one grammar
            road = road_from_name(self.road, self.speed, self.duration, self.road_step, seed=0)
            object.__setattr__(self, "road", road)
        elif self.road is not None and not isinstance(self.road, Road):
            raise InputError(f"road must be a Road or a road name ({ROAD_NAMES_HELP}), got {self.road!r}", key="road")

    # ------------------------------------------------------------------ resolution
    def parameter_set(self) -> ParameterSet:
        """The vehicle's parameter set at this scenario's mileage."""
        return load_parameter_set(self.vehicle).at_mileage(self.mileage_km)

    def model(self) -> QuarterCar:
        """The quarter car for this vehicle's structural choices and effects, and the scenario's."""
        return _model_of(self.parameter_set(), self.effects)

    def parameter_vector(self, model: QuarterCar | None = None) -> np.ndarray:
        """Model parameter values [SI]: the effects' defaults, the set's values (base and
        ``[effects.NAME]``), then the scenario's overrides; each checked against its declared
        bounds (:func:`~shockheat.parameters.model_parameter_values`)."""
        pset = self.parameter_set()
        return self._parameter_vector(pset, model or _model_of(pset, self.effects))

    def resolved(self) -> tuple[ParameterSet, QuarterCar, np.ndarray]:
        """The parameter set, the model and a fresh parameter vector [SI] (as
        :meth:`parameter_set`, :meth:`model`, :meth:`parameter_vector`), the set read once.

        The model and the vector are remembered for the same parameter-set object, effects,
        overrides and speed (a set is immutable; a changed file is a new set), so a scenario
        simulated again, or another one of the same drive, resolves without rebuilding either."""
        pset = self.parameter_set()
        model = _model_of(pset, self.effects)
        return pset, model, self._parameter_vector(pset, model)

    def _parameter_vector(self, pset: ParameterSet, model: QuarterCar) -> np.ndarray:
        try:
            # each override with its type: True == 1, but True is refused where 1 is not
            overrides = tuple(sorted((name, type(value).__name__, value) for name, value in self.parameters.items()))
            key: Hashable = (id(pset), id(model), float(self.speed), overrides)
            hash(key)
        except TypeError:  # an unhashable override value: refused by model_parameter_values below
            key = None
        if key is not None:
            with _cache_lock:
                hit = _vectors.get(key)
                if hit is not None and hit[0] is pset and hit[1] is model:
                    _vectors.move_to_end(key)
                    return hit[2].copy()
        # an effect that reads the speed (the damper's cooling) gets the scenario's
        own = {"vehicle_speed": float(self.speed)}
        values = model_parameter_values(model.parameters, pset, self.parameters, own)
        p = np.array(list(values.values()), dtype=float)
        if key is not None:
            _remember(_vectors, key, (pset, model, p.copy()))
        return p

    def road_table(self, t0: float = 0.0, t_end: float | None = None, cache_segment: bool = False) -> RoadTable:
        """The road under the tyre as the core's table over [t0, t_end] [s] (default: the run),
        checked for a plausible roughness (:func:`~shockheat.road.check_road_roughness`).

        The whole run's table is built once per road and grid and shared (read-only arrays);
        a segment's table is built for its segment only, so a long streamed run's memory stays
        flat in its duration, unless ``cache_segment`` (a run kept in memory, which holds its
        outputs anyway) puts it in the bounded table cache too
        (:func:`~shockheat.road.cached_time_table`), so that the same run again builds none."""
        road = self.road if isinstance(self.road, Road) else _default_road()
        whole_run = t0 == 0.0 and (t_end is None or t_end >= self.duration - 0.5 * self.output_step)
        if whole_run:
            table = cached_time_table(road, self.speed, self.duration, dt=self.road_step)
        elif cache_segment:
            table = cached_time_table(road, self.speed, self.duration if t_end is None else t_end, self.road_step, t0)
        else:
            table = road.time_table(self.speed, self.duration if t_end is None else t_end, dt=self.road_step, t0=t0)
        return check_road_roughness(table, self.speed)

    def command_signals(self) -> dict[str, CommandSignal]:
        """The checked command signals by input name."""
        return dict(self.signals)  # type: ignore[arg-type]  # checked into CommandSignal in __post_init__

    def output_times(self) -> np.ndarray:
        """Output times [s], ``k * output_step`` for k = 0 .. floor(duration / output_step)."""
        return np.arange(self.output_count()) * self.output_step

    def output_count(self) -> int:
        """Number of output samples (the first at t = 0)."""
        return int(math.floor(self.duration / self.output_step + 1e-9)) + 1

    def segments(self) -> list[tuple[int, int]]:
        """Output-index ranges ``(first, last)`` (inclusive) of the integration segments: each
        ``segment_duration`` long (rounded to whole output steps, at least one), consecutive
        segments sharing their boundary sample."""
        last = self.output_count() - 1
        per = max(1, int(round(self.segment_duration / self.output_step)))
        bounds = list(range(0, last, per)) + [last]
        return [(a, b) for a, b in zip(bounds[:-1], bounds[1:])] or [(0, 0)]


#: How many resolved models and parameter vectors a process remembers (least recently used
#: dropped first).
RESOLUTION_CACHE = 64
_models: OrderedDict[Hashable, tuple[ParameterSet, QuarterCar]] = OrderedDict()
_vectors: OrderedDict[Hashable, tuple[ParameterSet, QuarterCar, np.ndarray]] = OrderedDict()
_cache_lock = threading.Lock()


def _remember(cache: OrderedDict[Hashable, _T], key: Hashable, value: _T) -> None:
    with _cache_lock:
        cache[key] = value
        cache.move_to_end(key)
        while len(cache) > RESOLUTION_CACHE:
            cache.popitem(last=False)


def _model_of(pset: ParameterSet, scenario_effects: tuple[Effect | str, ...]) -> QuarterCar:
    """The quarter car of ``pset``'s structural choices and effects and the scenario's; remembered
    per parameter-set object and effect names (effects given as instances are resolved anew)."""
    key = (id(pset), scenario_effects) if all(isinstance(e, str) for e in scenario_effects) else None
    hit = _models.get(key) if key is not None else None
    if hit is not None and hit[0] is pset:
        return hit[1]
    effects = [effect_by_name(name) for name in pset.effects]
    for e in scenario_effects:
        effect = effect_by_name(e) if isinstance(e, str) else e
        if effect.name not in pset.effects:  # a set's effect named again is the same effect
            effects.append(effect)
    model = shared_model(QuarterCar(pset.tyre_reference, pset.damper_shape, effects, damper=pset.damper_element()))
    if key is not None:
        _remember(_models, key, (pset, model))
    return model


@functools.cache
def _default_road() -> Road:
    """The road of a scenario that names none: one object, so its table is cached."""
    return polyharmonic_good_asphalt(seed=0)


def _positive(what: str, value: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{what} must be a finite number > 0, got {value!r}")
