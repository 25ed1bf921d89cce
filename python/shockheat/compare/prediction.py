"""The model's prediction of an experiment, its modal frequencies and the settling window.

The start of a vehicle run: the simulated car starts at rest at its rest point on the road where
the record starts, while the measured car was already moving. The comparison **excludes a
settling window** from the start instead of fitting the initial state: by default ten time
constants of the body mode, ``10 * 2 m2 / c_eq``, after which a start error of the body mode has
fallen to e^-10 < 1e-4 of its size (a start error of several millimetres in dz against a sensor
noise of 0.1 mm needs more than the usual e^-5, and an asymmetric damper's mean deflection settles
more slowly than the oscillation). The damper's law is nonlinear and nearly undamped at rest, so ``c_eq``
[N s/m] is its statistical (equivalent) linearisation over the run itself,
``c_eq = Σ F_sh dv / Σ dv²``, the linear damper that dissipates the same power. The window is
reported. A damper on a dyno has no mechanical transient: no window unless asked.

Modal frequencies (the band edges of the spectral views) are the undamped natural frequencies
``ω / 2π`` [Hz] of the quarter car linearised at its rest point (ω² the eigenvalues of M⁻¹K, the
stiffness block of the Jacobian): the body mode (the lower) and the wheel hop (the higher); for
a dyno those of the vehicle set the damper belongs to.

Command inputs: an effect that declares an input (e.g. the semi-active damper's valve current
``I_valve [A]``) reads the file's channel of that name, in vehicle and dyno runs alike
(:func:`experiment_signals`); a file without it is refused, naming the channel and the effect,
unless the input's declared default is accepted (``default_inputs=True``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from ..engine import CommandSignal, CoreRequest, command_columns, load_core_model, run
from ..errors import InputError
from ..model import QuarterCar, effect_by_name
from ..model.damper_dyno import DamperDyno, DynoEffectError
from ..model.named import NamedModel
from ..parameters import ParameterSet
from ..road import MeasuredExcitation
from ..simulation import Scenario, simulate
from .experiment import Experiment, FloatArray
from .metrics import inner

__all__ = [
    "Modes", "Prediction", "derivative_cutoff", "equivalent_damping", "experiment_signals", "fixed_step", "predict",
    "quarter_car_modes",
]  # fmt: skip

#: The vehicle compared when neither the call nor the sidecar names one: the set whose damper
#: dissipates at realistic rates (the paper's Table 1 read literally in SI barely damps).
DEFAULT_VEHICLE = "zastava1100-consistent"
#: Largest fixed step [s] of the vehicle's RK4 run (an output step is split into equal substeps).
MAX_FIXED_STEP = 1e-3
#: Largest product [-] of the RK4 step and the model's fastest rate at rest
#: (:attr:`Modes.fastest_rate`): a state faster than the mechanics (a damper's series compliance,
#: 1-2 ms) is followed with steps of at most a tenth of its time constant. Measured on a vehicle
#: record with a 2 um/N compliance (time constant 1.4 ms) against CVODES: the channels' error was
#: 0.04 of the sensors' noise at 1 ms steps (enough for a fit over thousands of samples to name
#: a wrong effect), 0.005 at a tenth of the time constant.
MAX_STEP_RATE = 0.1
#: Shortest RK4 step [s]: a model whose fastest state needs shorter steps (a compliance near its
#: off value, time constants of microseconds) runs CVODES instead (BDF, variable step), which
#: then costs less than the fixed steps.
MIN_FIXED_STEP = 5e-5
#: Time constants of the slowest mode in the default settling window.
SETTLING_TIME_CONSTANTS = 10.0


@dataclass(frozen=True)
class Modes:
    """Undamped natural frequencies [Hz] of the body and wheel-hop modes, the damper's equivalent
    linear coefficient ``equivalent_damping`` [N s/m] over the run, the body mode's time
    constant ``2 m2 / c_eq`` [s], and ``fastest_rate`` [1/s], the largest eigenvalue modulus of
    the state Jacobian at the rest point (the fastest state the integrator must follow)."""

    body_frequency: float
    wheel_hop_frequency: float
    sprung_mass: float
    equivalent_damping: float = float("nan")
    fastest_rate: float = 0.0

    @property
    def body_time_constant(self) -> float:
        """Time constant [s] of the body mode's decay, ``2 m2 / c_eq``."""
        return 2.0 * self.sprung_mass / self.equivalent_damping


@dataclass(frozen=True)
class Prediction:
    """The model's channels [SI] at the experiment's times, and how they were made.

    ``settle`` [s] the excluded settling window; ``keep`` the boolean mask of the compared
    samples; ``derivative_cutoff`` [Hz] the Savitzky–Golay cut-off of the input's derivative;
    ``model_description`` one line; ``command_inputs`` the file's channels the model read as
    command inputs. When asked for, ``sensitivities[channel]`` (time, parameter) are d channel /
    d parameter [channel unit per parameter unit] for the names ``sensitivity_parameters`` (a name
    the model of the kind does not have, e.g. a mass on a dyno, has a zero column);
    ``parameters`` the model's values [SI] of the run.
    """

    channels: dict[str, FloatArray]
    units: dict[str, str]
    settle: float
    keep: np.ndarray
    modes: Modes
    derivative_cutoff: float
    model_description: str
    command_inputs: tuple[str, ...] = ()
    sensitivities: dict[str, FloatArray] = field(default_factory=dict)
    sensitivity_parameters: tuple[str, ...] = ()
    parameters: dict[str, float] = field(default_factory=dict)


def quarter_car_modes(model: QuarterCar, p: np.ndarray) -> Modes:
    """Natural frequencies of ``model`` at parameters ``p`` [SI], linearised at the rest point."""
    s = model.symbolic()
    jac = ca.Function("jac_x", [s.x, s.u, s.p], [ca.jacobian(s.rhs, s.x)])
    x0 = model.rest_point(p)
    J = np.asarray(jac(x0, model.default_inputs(), p), dtype=float)
    positions = [model.state_names.index(n) for n in ("z1", "z2")]
    velocities = [model.state_names.index(n) for n in ("v1", "v2")]
    # d(acceleration)/d(position) = -M^-1 K: its eigenvalues are -omega^2 of the undamped modes,
    # whatever the damping (a seal friction makes the damped linearisation overdamped at rest).
    omega_squared = np.sort(np.linalg.eigvals(-J[np.ix_(velocities, positions)]).real)
    if omega_squared.size != 2 or not np.all(omega_squared > 0):
        raise InputError(f"the quarter car at its rest point has no two stiff modes (omega^2 = {omega_squared} 1/s^2)")
    body, hop = np.sqrt(omega_squared)
    m2 = float(p[model.parameter_names.index("m2")])
    fastest = float(np.max(np.abs(np.linalg.eigvals(J)))) if np.all(np.isfinite(J)) else 0.0
    return Modes(body_frequency=float(body / (2 * np.pi)), wheel_hop_frequency=float(hop / (2 * np.pi)), sprung_mass=m2,
                 fastest_rate=fastest)  # fmt: skip


def equivalent_damping(force: FloatArray, dv: FloatArray) -> float:
    """The linear damper coefficient [N s/m] dissipating the power of ``force`` [N] at ``dv`` [m/s]."""
    denominator = float(inner(dv, dv))
    return float(inner(force, dv)) / denominator if denominator > 0 else float("nan")


def experiment_signals(
    experiment: Experiment, model: NamedModel, default_inputs: bool = False
) -> dict[str, CommandSignal]:
    """The command signals of ``model``'s inputs from the experiment's channels of the same
    names (SI, times from the record's start). A missing channel is an
    :class:`~shockheat.errors.InputError` naming it and the effect that reads it, unless
    ``default_inputs``: then that input keeps its declared default."""
    signals: dict[str, CommandSignal] = {}
    t = experiment.t - experiment.t[0]
    for effect in model.effects:
        for q in effect.inputs:
            if q.name in experiment.channels:
                signals[q.name] = CommandSignal(
                    q.name, t, experiment.channels[q.name], experiment.units.get(q.name), experiment.source
                )
            elif not default_inputs:
                raise InputError(
                    f"effect {effect.name!r} reads the command input {q.label}, but the file has no channel "
                    f"{q.name!r} (it has {', '.join(experiment.channels)}); add the channel, or accept the "
                    f"input's default {q.default:g} {q.unit} (default_inputs=True, --default-inputs)",
                    source=experiment.source, key=q.name,
                )  # fmt: skip
    return signals


def derivative_cutoff(modes: Modes, sample_rate: float) -> float:
    """Cut-off [Hz] of the Savitzky–Golay derivative of a measured input: 2.5 times the wheel-hop
    frequency (the highest the quarter car responds to, with its passband kept flat), at most
    0.4 times the sampling rate."""
    return float(min(2.5 * modes.wheel_hop_frequency, 0.4 * sample_rate))


def predict(
    experiment: Experiment,
    vehicle: str | ParameterSet | None = None,
    effects: tuple[str, ...] = (),
    settle: float | None = None,
    method: str = "rk4",
    *,
    default_inputs: bool = False,
    parameters: Mapping[str, float] | None = None,
    sensitivities: Sequence[str] = (),
    cutoff: float | None = None,
) -> Prediction:
    """Run the experiment's model on its inputs; ``settle`` [s] overrides the default window.

    The effects' command inputs read the file's channels of their names; ``default_inputs``
    accepts an input's declared default where the file has no such channel (else that is an
    :class:`~shockheat.errors.InputError`, see :func:`experiment_signals`).

    ``method``: the vehicle's integrator, ``"rk4"`` (default; fixed step at most
    :data:`MAX_FIXED_STEP` and :func:`fixed_step`'s bound by the fastest state, an integration
    error far below the sensor noise, checked in the tests against CVODES; CVODES where that
    step would be under :data:`MIN_FIXED_STEP`) or ``"cvodes"``. The dyno always runs CVODES (no mechanical stiffness, cheap).

    ``vehicle``: a parameter-set name, TOML path or set; default the sidecar's ``vehicle``, else
    :data:`DEFAULT_VEHICLE`. ``parameters``: overrides of model parameter values by name [SI]
    (as :attr:`Scenario.parameters`; a ``sigma_dz`` given here is used as it is, not iterated).
    ``sensitivities``: model parameter names for forward sensitivities of every channel (the
    core's: RK4's are the exact derivative of its discrete scheme, CVODES's those of the ODE; the
    vehicle's start from the rest point's ``dx0/dp``, the dyno's from the initial state's).
    ``cutoff`` [Hz]: the Savitzky–Golay cut-off of the input's derivative (default
    :func:`derivative_cutoff` of the model's modes; a fit holds it, so that the input does not
    move with the parameters)."""
    if vehicle is None:
        vehicle = str(experiment.metadata.get("vehicle", DEFAULT_VEHICLE))
    scenario = Scenario(
        vehicle=vehicle, effects=effects, speed=float(experiment.metadata.get("speed_m_s", 10.0)),
        parameters=dict(parameters or {}),
    )  # fmt: skip
    car = scenario.model()
    p_car = scenario.parameter_vector(car)
    modes = quarter_car_modes(car, p_car)
    if cutoff is None:
        cutoff = derivative_cutoff(modes, experiment.sample_rate)
    wrt = tuple(sensitivities)
    unknown = [n for n in wrt if n not in car.parameter_names]
    if unknown:
        raise InputError(f"no parameter {unknown[0]!r} for sensitivities; the model has {car.parameter_names}",
                         key=unknown[0])  # fmt: skip
    if experiment.kind == "vehicle":
        signals = experiment_signals(experiment, car, default_inputs)
        channels, units, description, sens, used = _predict_vehicle(
            experiment,
            replace(scenario, signals=signals),
            cutoff,
            method,
            wrt,
            fixed_step(experiment.sample_step, modes),
        )
    else:
        channels, units, description, sens, used, signals = _predict_dyno(
            experiment, scenario, car, p_car, cutoff, default_inputs, wrt
        )
    modes = replace(modes, equivalent_damping=equivalent_damping(channels["F_sh"], channels["dv"]))
    default_settle = SETTLING_TIME_CONSTANTS * modes.body_time_constant if experiment.kind == "vehicle" else 0.0
    window = default_settle if settle is None else float(settle)
    duration = float(experiment.t[-1] - experiment.t[0])
    if settle is None and not (np.isfinite(window) and window < 0.5 * duration):
        raise InputError(
            f"the default settling window (10 body time constants, {window:g} s with c_eq = "
            f"{modes.equivalent_damping:g} N s/m) is not shorter than half the record ({duration:g} s): give "
            "a longer record or the window (settle, --settle)",
            key="settle",
        )
    if not (np.isfinite(window) and 0.0 <= window < 0.5 * duration):
        raise InputError(
            f"settling window {window:g} s must be >= 0 and shorter than half the record ({duration:g} s)",
            key="settle",
        )
    keep = (experiment.t - experiment.t[0]) >= window
    return Prediction(channels, units, window, keep, modes, cutoff, description, tuple(signals), sens, wrt, used)


#: What a model run of an experiment gives: channels, units, description, sensitivities by
#: channel (time, parameter) and the parameter values [SI] used.
_Run = tuple[dict[str, FloatArray], dict[str, str], str, dict[str, FloatArray], dict[str, float]]


def fixed_step(step: float, modes: Modes) -> float:
    """The vehicle's RK4 step [s]: the output ``step`` [s] split into equal substeps of at most
    :data:`MAX_FIXED_STEP` and at most :data:`MAX_STEP_RATE` over the model's fastest rate."""
    longest = min(MAX_FIXED_STEP, MAX_STEP_RATE / modes.fastest_rate if modes.fastest_rate > 0 else MAX_FIXED_STEP)
    return step / int(np.ceil(step / longest - 1e-9))


def _predict_vehicle(
    experiment: Experiment, scenario: Scenario, cutoff: float, method: str, wrt: tuple[str, ...], fixed: float
) -> _Run:
    n = experiment.t.size
    step = experiment.sample_step
    duration = step * (n - 1)
    # Two samples continued linearly past the record's end: the integrator's last step may end a
    # few ulps beyond the last output time, where the road table must still be defined. They are
    # never output.
    zr = experiment.channels["zr"]
    tail = zr[-1] + (zr[-1] - zr[-2]) * np.arange(1, 3)
    road = MeasuredExcitation(
        step * np.arange(n + 2), np.concatenate([zr, tail]), cutoff_frequency=cutoff, source=experiment.source
    )
    if method == "rk4" and fixed < MIN_FIXED_STEP:
        method, fixed = "cvodes", step / int(np.ceil(step / MAX_FIXED_STEP - 1e-9))
    run_scenario = replace(
        scenario, road=road, duration=duration, output_step=step, road_step=min(1e-3, step),
        method=method, fixed_step=fixed, max_steps=max(500_000, int(2 * duration / fixed)),
    )  # fmt: skip
    result = simulate(run_scenario, sensitivities=wrt)
    if result.t.size < n:
        raise InputError(f"the simulation gave {result.t.size} samples for the record's {n}", source=experiment.source)
    channels = {name: np.asarray(v[:n], dtype=float) for name, v in result.channels.items()}
    sens = {name: np.asarray(v[:n], dtype=float) for name, v in result.sensitivities.items()}
    description = f"quarter car {run_scenario.model()!r} driven by {road.describe()}"
    return channels, dict(result.units), description, sens, dict(result.parameters)


def _predict_dyno(
    experiment: Experiment, scenario: Scenario, car: QuarterCar, p_car: np.ndarray, cutoff: float,
    default_inputs: bool, wrt: tuple[str, ...],
) -> tuple[dict[str, FloatArray], dict[str, str], str, dict[str, FloatArray], dict[str, float],
           dict[str, CommandSignal]]:  # fmt: skip
    pset = scenario.parameter_set()
    names = list(pset.effects) + [e for e in scenario.effects if isinstance(e, str) and e not in pset.effects]
    try:
        dyno = DamperDyno(car.damper, [effect_by_name(n) for n in names])
    except DynoEffectError as err:
        raise InputError(str(err), key="effect") from None
    values = dict(zip(car.parameter_names, p_car.tolist()))
    dz = experiment.channels["dz"]
    if "sigma_dz" in values and pset.sigma_dz == "iterate" and "sigma_dz" not in scenario.parameters:
        values["sigma_dz"] = max(float(np.std(dz)), 1e-9)
    p = np.array([values[n] for n in dyno.parameter_names], dtype=float)
    if "dv" in experiment.channels:
        dv, how = experiment.channels["dv"], "measured dv"
    else:
        dv = MeasuredExcitation(experiment.t, dz, cutoff_frequency=cutoff, source=experiment.source).zr_dot
        how = f"dv by Savitzky-Golay derivative of dz (cut-off {cutoff:g} Hz)"
    t = experiment.t - experiment.t[0]
    signals = experiment_signals(experiment, dyno, default_inputs)
    commands = command_columns(dyno, signals, 0.0, experiment.sample_step, t.size, (0.0, float(t[-1])))
    own = [n for n in wrt if n in dyno.parameter_names]  # a mass or a spring is not on a dyno
    indices = [dyno.parameter_names.index(n) for n in own]
    request = CoreRequest(
        p=p, x0=dyno.initial_state(p), t_out=t, road_t0=0.0, road_dt=experiment.sample_step,
        road_zr=np.ascontiguousarray(dz), road_zr_dot=np.ascontiguousarray(dv), road_inputs=commands,
        max_step=experiment.sample_step, max_steps=max(500_000, 4 * t.size), sens_params=indices,
        sx0=dyno.initial_state_sensitivity(p)[:, indices] if indices else None,
    )  # fmt: skip
    out = run(load_core_model(dyno), [request])[0]
    y = np.asarray(out["y"], dtype=float)
    channels = {q.name: y[:, j].copy() for j, q in enumerate(dyno.outputs)}
    units = {q.name: q.unit for q in dyno.outputs}
    sens: dict[str, FloatArray] = {}
    if wrt:
        dy = np.asarray(out["sens"], dtype=float) if indices else np.zeros((t.size, len(dyno.outputs), 0))
        for j, q in enumerate(dyno.outputs):
            column = np.zeros((t.size, len(wrt)))
            column[:, [wrt.index(n) for n in own]] = dy[:, j, :]
            sens[q.name] = column
    used = dict(zip(dyno.parameter_names, p.tolist()))
    return channels, units, f"{dyno!r} driven by the measured dz, {how}", sens, used, signals
