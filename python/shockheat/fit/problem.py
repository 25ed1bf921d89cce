"""The fitting problem: the weighted residual of one or several measurements and its Jacobian.

>>> from shockheat.fit import FitProblem
>>> problem = FitProblem(["drive.csv"], free=["c1", "k_rebound"])   # doctest: +SKIP
>>> ev = problem.evaluate(problem.start, wrt=problem.free)           # doctest: +SKIP
>>> ev.residual.shape, ev.jacobian.shape                             # (n,), (n, 2)

Every file is an experiment (:func:`shockheat.compare.load_experiment`) run by the same builder
as ``shockheat compare`` (:func:`shockheat.compare.prediction.predict`): a vehicle file drives the
quarter car by its measured ``zr`` (RK4 at most 1 ms a step), a damper-dyno file drives the
damper alone by its ``dz`` and ``dv`` (CVODES). The residual of channel c of file f at a compared
sample is ``(measured - modelled) / sigma_fc``, ``sigma_fc`` the channel's noise level
(:mod:`shockheat.fit.noise`); the stacked vector runs file by file and, within a file, channel by
channel over the same compared samples (:attr:`FitProblem.blocks` gives the slices).

**The Jacobian comes from the core's forward sensitivities**, not from finite differences through
the simulator: for RK4 they are the exact derivative of the discrete scheme (so the Jacobian is
that of the very residual returned), for the dyno's CVODES those of the ODE.

**Held per file** at the start values: the settling window and the Savitzky–Golay cut-off of the
input's derivative (both depend on the modes; a moving one would make the residual jump).

**The per-file initial state.** The files share the parameters; each vehicle file starts at the
model's rest point ``x0(p)`` on the road where the record starts, and the sensitivities start
from its exact ``dx0/dp`` (:mod:`shockheat.model.rest_point`), so how the start moves with the
parameters is in the Jacobian. The measured car was already moving, so each vehicle file has its
own **settling window**, excluded from the residual, as ``compare`` excludes it (ten body time
constants at the start values, or ``settle``); the window is fixed when the problem is set up, so
the residual keeps its length while the parameters move. A dyno starts at its initial state
(``A = 0``, effect states at their initial expressions) and has no window unless asked.

**sigma_dz** (eq. 3 normalises the tanh argument by the deflection's standard deviation) is held
at a stated value per file, never fitted: the value given (``fixed``) or the set's fixed value;
where the set says ``iterate``, the measured ``dz``'s standard deviation over the compared samples
when the file has ``dz`` (always so on a dyno), else the converged iterate of the simulation at the
start values (the standard deviation of the modelled ``dz`` over the whole record).
"""

from __future__ import annotations

import copy
import difflib
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..compare.experiment import Experiment, FloatArray, load_experiment
from ..compare.prediction import DEFAULT_VEHICLE, Prediction, predict
from ..errors import InputError, MeasurementFileError, ParameterError
from ..io import Measurement
from ..model import QuarterCar, registered_effects
from ..model.quantities import Quantity
from ..parameters import ParameterSet
from ..simulation import Scenario
from .noise import NOISE_SOURCES, NoiseLevel, noise_level

__all__ = ["Block", "Evaluation", "FileSetup", "FitProblem", "HELD_PARAMETERS"]

#: Parameters a fit never moves, with the reason.
HELD_PARAMETERS = {
    "sigma_dz": "sigma_dz (eq. 3's standard deviation of dz) is held at a stated value per file, never fitted",
    "v_scale": "v_scale is the damper's velocity unit (a reading of the paper), not a physical parameter",
    "vehicle_speed": "vehicle_speed is set from the file's speed_m_s",
}


@dataclass(frozen=True)
class Block:
    """One channel of one file in the stacked residual: ``file`` index, ``channel`` name and the
    ``slice`` of the stacked vector (the file's compared samples, in time order)."""

    file: int
    channel: str
    slice: slice


@dataclass(frozen=True)
class FileSetup:
    """What a file contributes and what is held for it.

    ``settle`` [s] the excluded settling window and ``keep`` the mask of the compared samples;
    ``channels`` the compared channels; ``noise`` their levels; ``cutoff`` [Hz] the Savitzky–Golay
    cut-off of the input's derivative, held at its value at the start (so that the model's input
    does not move with the parameters); ``sigma_dz`` [m] the value held
    (``None``: the model has none) and ``sigma_dz_rule`` how it was chosen; ``vehicle`` the
    parameter set the file's model comes from; ``car_parameters`` the quarter car's parameter
    names (what ``values`` may set), ``model_parameters`` those of the model the file runs (the
    quarter car's, or the dyno's: what has sensitivities).
    """

    experiment: Experiment
    vehicle: str | ParameterSet
    car_parameters: tuple[str, ...]
    model_parameters: tuple[str, ...]
    settle: float
    keep: np.ndarray
    channels: tuple[str, ...]
    noise: dict[str, NoiseLevel]
    cutoff: float
    sigma_dz: float | None
    sigma_dz_rule: str

    @property
    def source(self) -> str:
        return self.experiment.source

    @property
    def t(self) -> FloatArray:
        """Times [s] of the compared samples."""
        return np.asarray(self.experiment.t[self.keep], dtype=float)

    def measured(self, channel: str) -> FloatArray:
        """The measured channel [SI] over the compared samples."""
        return np.asarray(self.experiment.channels[channel][self.keep], dtype=float)

    def held(self) -> dict[str, float]:
        """The values this file holds [SI] (``sigma_dz``), as parameter overrides."""
        return {} if self.sigma_dz is None else {"sigma_dz": self.sigma_dz}

    def as_dict(self) -> dict[str, Any]:
        return {
            "source": self.source, "kind": self.experiment.kind, "settle_s": self.settle,
            "compared_samples": int(self.keep.sum()), "channels": list(self.channels),
            "noise": {c: n.as_dict() for c, n in self.noise.items()},
            "derivative_cutoff_hz": self.cutoff, "sigma_dz_m": self.sigma_dz, "sigma_dz_rule": self.sigma_dz_rule,
        }  # fmt: skip


@dataclass(frozen=True)
class Evaluation:
    """The residual at ``values`` [SI] and its Jacobian with respect to ``wrt``.

    ``residual`` (n,) weighted, measured minus modelled over noise level; ``jacobian`` (n,
    len(wrt)) ``d residual / d parameter`` [1 / parameter unit] (``None`` when ``wrt`` is empty);
    ``predictions`` one per file (the model's channels on every sample, for overlays).
    """

    values: dict[str, float]
    wrt: tuple[str, ...]
    residual: FloatArray
    jacobian: FloatArray | None
    predictions: tuple[Prediction, ...] = field(repr=False)

    @property
    def cost(self) -> float:
        """Half the sum of squared weighted residuals [-] (``scipy.optimize.least_squares``'s)."""
        return 0.5 * float(self.residual @ self.residual)


class FitProblem:
    """The weighted residual and its Jacobian for measurements that share parameters.

    Parameters
    ----------
    data:
        measurement files (CSV with sidecar), read :class:`~shockheat.io.Measurement` objects
        or :class:`~shockheat.compare.Experiment` objects, one or more.
    free:
        the model parameters to fit, by name (base model or an enabled effect's).
    vehicle:
        parameter-set name, TOML path or set; default each file's sidecar ``vehicle``, else
        ``zastava1100-consistent``.
    effects:
        registered effect names added to the model.
    fixed:
        parameter values [SI] applied to every file (``--set``); a free one starts there. The
        other start values are the (first file's) vehicle's.
    settle:
        settling window [s] excluded from every file's start (default: ten body time constants
        for a vehicle, none for a dyno).
    kind, nonuniform:
        as :func:`~shockheat.compare.load_experiment`.
    """

    def __init__(
        self,
        data: Sequence[str | os.PathLike[str] | Measurement | Experiment],
        free: Sequence[str],
        *,
        vehicle: str | ParameterSet | None = None,
        effects: Sequence[str] = (),
        fixed: Mapping[str, float] | None = None,
        settle: float | None = None,
        kind: str | None = None,
        nonuniform: str = "error",
    ) -> None:
        if isinstance(data, (str, os.PathLike, Measurement, Experiment)):
            data = [data]
        if not data:
            raise InputError("a fit needs at least one measurement file", key="data")
        experiments = [
            d if isinstance(d, Experiment) else load_experiment(d, kind=kind, nonuniform=nonuniform) for d in data
        ]
        self.effects: tuple[str, ...] = tuple(effects)
        self.fixed: dict[str, float] = dict(fixed or {})
        self.free: tuple[str, ...] = tuple(free)
        vehicles = [vehicle if vehicle is not None else str(e.metadata.get("vehicle", DEFAULT_VEHICLE))
                    for e in experiments]  # fmt: skip
        models = [Scenario(vehicle=v, effects=self.effects).model() for v in vehicles]
        self.parameters: dict[str, Quantity] = {q.name: q for m in models for q in m.parameters}
        self._check_names(self.free, "free")
        self._check_names(list(self.fixed), "set")
        start_values = Scenario(vehicle=vehicles[0], effects=self.effects, parameters=self.fixed).parameter_vector()
        all_start = dict(zip(models[0].parameter_names, start_values.tolist()))
        #: Start values [SI] of the free parameters (the set's, or ``fixed``).
        self.start: dict[str, float] = {n: all_start[n] for n in self.free}
        #: Physical bounds [SI] of the free parameters (their declared ``lower``, ``upper``).
        self.bounds: dict[str, tuple[float, float]] = {
            n: (self.parameters[n].lower, self.parameters[n].upper) for n in self.free
        }
        self.files: tuple[FileSetup, ...] = tuple(
            self._set_up(e, v, m, settle) for e, v, m in zip(experiments, vehicles, models)
        )
        self.blocks: tuple[Block, ...] = self._stack()

    # ------------------------------------------------------------------ set-up
    def _check_names(self, names: Sequence[str], option: str) -> None:
        known = list(self.parameters)
        where = f"--{option}" if option in ("free", "set") else None
        seen: set[str] = set()
        for name in names:
            if name in seen:
                raise InputError(f"parameter {name!r} is named twice", source=where, key=name)
            seen.add(name)
            if option == "free" and name in HELD_PARAMETERS:
                raise InputError(HELD_PARAMETERS[name], source="--free", key=name)
            if name in known:
                continue
            owners = [e for e, cls in registered_effects().items() if name in {q.name for q in cls.parameters}]
            if owners:
                raise InputError(
                    f"parameter {name!r} belongs to the effect {owners[0]}, which this model does not have "
                    f"(add --effect {owners[0]})", source=where, key=name,
                )  # fmt: skip
            nearest = difflib.get_close_matches(name, known, n=1)
            hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
            raise InputError(
                f"the model has no parameter {name!r}{hint}; its parameters: {', '.join(known)}",
                source=where, key=name,
            )  # fmt: skip
        if option == "free" and not names:
            raise InputError("name at least one parameter to fit", source="--free")

    def _set_up(
        self, experiment: Experiment, vehicle: str | ParameterSet, model: QuarterCar, settle: float | None
    ) -> FileSetup:
        """Settling window, sigma_dz, compared channels and noise levels of one file, at the start."""
        fixed = {k: v for k, v in self.fixed.items() if k in model.parameter_names}
        first = predict(experiment, vehicle, self.effects, settle, parameters=fixed)
        keep = first.keep
        sigma, rule = self._sigma_dz(experiment, vehicle, model, first)
        held = {**fixed, **({} if sigma is None else {"sigma_dz": sigma})}
        start = first if sigma is None or "sigma_dz" in fixed else None
        if start is None:
            start = predict(experiment, vehicle, self.effects, first.settle, parameters=held,
                            cutoff=first.derivative_cutoff)  # fmt: skip
        channels = tuple(n for n in experiment.candidates if n in start.channels)
        if not channels:
            raise MeasurementFileError(
                f"the model predicts none of the file's channels {', '.join(experiment.candidates)} "
                "(T_sh needs the damper_temperature effect): no channel to fit",
                source=experiment.source,
            )
        noise = {
            c: noise_level(c, experiment.channels[c][keep] - start.channels[c][keep], experiment.sample_rate,
                           experiment.metadata, experiment.source)
            for c in channels
        }  # fmt: skip
        return FileSetup(experiment, vehicle, tuple(model.parameter_names), tuple(first.parameters), first.settle,
                         keep, channels, noise, first.derivative_cutoff, sigma, rule)  # fmt: skip

    def _sigma_dz(
        self, experiment: Experiment, vehicle: str | ParameterSet, model: QuarterCar, first: Prediction
    ) -> tuple[float | None, str]:
        if "sigma_dz" not in model.parameter_names:
            return None, "none (the damper has no position factor)"
        if "sigma_dz" in self.fixed:
            return float(self.fixed["sigma_dz"]), "given (--set sigma_dz)"
        pset = Scenario(vehicle=vehicle).parameter_set()
        if pset.sigma_dz != "iterate":
            return float(pset.sigma_dz), f"the parameter set's fixed value ({pset.name})"
        if "dz" in experiment.channels:
            value = float(np.std(experiment.channels["dz"][first.keep]))
            rule = "the measured dz's standard deviation over the compared samples"
        else:
            value = float(np.std(first.channels["dz"]))
            rule = "the converged sigma_dz iteration at the start values (std of the modelled dz)"
        if not value > 0:
            raise InputError(f"sigma_dz by {rule} is {value:g} m; give it (--set sigma_dz=VALUE)",
                             source=experiment.source, key="sigma_dz")  # fmt: skip
        return value, rule

    def _stack(self) -> tuple[Block, ...]:
        blocks, at = [], 0
        for i, f in enumerate(self.files):
            n = int(f.keep.sum())
            for c in f.channels:
                blocks.append(Block(i, c, slice(at, at + n)))
                at += n
        return tuple(blocks)

    # ------------------------------------------------------------------ slices
    @property
    def size(self) -> int:
        """Length of the stacked residual."""
        return int(self.blocks[-1].slice.stop)

    def file_slice(self, file: int) -> slice:
        """The slice of file ``file``'s residuals (all its channels) in the stacked vector."""
        mine = [b.slice for b in self.blocks if b.file == file]
        return slice(mine[0].start, mine[-1].stop)

    def channel_slices(self, file: int) -> dict[str, slice]:
        """The slice of each channel of file ``file`` in the stacked vector."""
        return {b.channel: b.slice for b in self.blocks if b.file == file}

    def reweighted(self, evaluation: Evaluation) -> FitProblem:
        """A copy whose estimated noise levels (those not stated by a sidecar) are estimated
        again, the same way, from ``evaluation``'s residual (e.g. at a first optimum, where the
        model no longer leaves signal at high frequency)."""
        files = []
        for i, f in enumerate(self.files):
            noise = dict(f.noise)
            for channel, block in self.channel_slices(i).items():
                if noise[channel].source == NOISE_SOURCES[1]:
                    raw = evaluation.residual[block] * noise[channel].sigma
                    noise[channel] = noise_level(channel, raw, f.experiment.sample_rate, {}, f.source)
            files.append(replace(f, noise=noise))
        other = copy.copy(self)
        other.files = tuple(files)
        return other

    # ------------------------------------------------------------------ evaluation
    def values(self, theta: Sequence[float] | np.ndarray) -> dict[str, float]:
        """The free parameters' values [SI] by name from a vector in the order of :attr:`free`."""
        return dict(zip(self.free, (float(v) for v in theta)))

    def evaluate(self, values: Mapping[str, float] | None = None, wrt: Sequence[str] | None = None) -> Evaluation:
        """The weighted residual at ``values`` and its Jacobian with respect to ``wrt``.

        ``values``: model parameter values [SI] by name, over the start values and ``fixed``
        (default: the start); any model parameter may be named, free or not (e.g. an effect's
        parameter at its ``off`` value). ``wrt``: the parameters of the Jacobian's columns
        (default :attr:`free`; empty: no Jacobian, the cheaper run). A parameter a file's model
        lacks (a mass on a dyno) has zero entries in that file's rows.
        """
        wrt = self.free if wrt is None else tuple(wrt)
        given = dict(values or {})
        self._check_names([n for n in given if n not in self.start], "set")
        self._check_names(list(dict.fromkeys(wrt)), "wrt")
        for name in given:
            if name in HELD_PARAMETERS:
                raise InputError(HELD_PARAMETERS[name], key=name)
        merged = {**self.fixed, **self.start, **given}
        residual = np.empty(self.size)
        jacobian = np.zeros((self.size, len(wrt))) if wrt else None
        predictions = []
        for i, f in enumerate(self.files):
            own = {k: v for k, v in merged.items() if k in f.car_parameters}
            sens = tuple(n for n in wrt if n in f.model_parameters)
            p = predict(f.experiment, f.vehicle, self.effects, f.settle, parameters={**own, **f.held()},
                        sensitivities=sens, cutoff=f.cutoff)  # fmt: skip
            predictions.append(p)
            columns = [wrt.index(n) for n in sens]
            for channel, block in self.channel_slices(i).items():
                sigma = f.noise[channel].sigma
                residual[block] = (f.measured(channel) - p.channels[channel][f.keep]) / sigma
                if jacobian is not None and sens:
                    jacobian[block, columns] = -p.sensitivities[channel][f.keep] / sigma
        if not np.all(np.isfinite(residual)) or (jacobian is not None and not np.all(np.isfinite(jacobian))):
            raise ParameterError(
                "the model's output is not finite at "
                + ", ".join(f"{k} = {v:.6g}" for k, v in merged.items() if k in self.free),
                key=self.free[0],
            )
        return Evaluation(merged, wrt, residual, jacobian, tuple(predictions))
