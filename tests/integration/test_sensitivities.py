"""Forward sensitivities of the core against central differences of the core's own runs.

Every run starts at the rest point x0(p), which moves with the parameters (on the literal set
the damper's force at rest, k1*k5 = -42.3 N, compresses the spring by 0.85 mm, and that
compression depends on c1, k1, k5, ...). The sensitivities are right only when they start from
dx0/dp; with dx/dp(t0) = 0 the comparison below fails for every such parameter.

Comparison quantity: the states over the record (positions, velocities, the work quadratures,
an effect's temperature) and the outputs that are smooth functions of them (dz, dv, D, F_s,
F_t, E), each normalised by the channel's scale (how far it moves over the record) and the
parameter's magnitude, ``S_jk(t) |p_k| / max|y_j(t) - y_j(0)|``; the largest difference between
CVODES and the central difference is required below 1e-4 of the largest normalised
sensitivity of that parameter. The damper force, its power and the accelerations are left out: the damper law has a kink at
dv = 0 (rebound and compression slopes differ), so their p-derivatives jump where dv changes
sign and a central difference straddles the jump at the samples next to it.
"""

import numpy as np
import pytest
from shockheat import Scenario, simulate, simulate_many
from shockheat.engine import core_module, load_core_model
from shockheat.road import HarmonicRoad
from shockheat.simulation import core_request

RTOL = 1e-4
#: Relative perturbation of the differences for a parameter of full influence. The central
#: difference D(h) is extrapolated, (4 D(h/2) - D(h)) / 3 (Richardson), which cancels its h^2
#: truncation term (measured 1e-3 .. 1e-2 at h = 1e-2 on these drives). The runs' own error
#: (~1e-9 of the signals at rtol 1e-12 over the record) divided by h would swamp the derivative
#: of a parameter of small influence (k6, the cubic c2, ...), so its step grows as
#: STEP / sqrt(influence), up to MAX_STEP: such a parameter acts nearly linearly, and the
#: remaining truncation scales with the influence too.
STEP = 1e-3
MAX_STEP = 0.1
#: Magnitudes of parameters that are 0 in a set (perturbation STEP * magnitude): a velocity-
#: independent damper force of 10 N, a quadratic damping of 1000 N/(m/s)^2 (30 % of the
#: linear one at 1 m/s).
ZERO_MAGNITUDES = {"k1": 10.0, "k4": 1000.0}
#: The compared channels (see the module docstring).
SMOOTH_CHANNELS = ("z1", "z2", "v1", "v2", "A", "W_road", "A_other", "T_sh", "dz", "dv", "D", "F_s", "F_t", "E")
#: A drive that exercises every parameter on the consistent set: 2 cm at the body's resonance
#: (0.14 1/m at 10 m/s = 1.4 Hz), 2 mm near the wheel's (1 1/m = 10 Hz).
ROUGH_ROAD = HarmonicRoad([0.14, 1.0], [0.02, 0.002], [0.0, 0.5])


def _scenario(vehicle, effects=(), road=None, **parameters):
    # 1.5 s at 10 m/s (default road: good asphalt): before the literal tyre lets the wheel run away.
    return Scenario(vehicle=vehicle, speed=10.0, duration=1.5, output_step=0.01, rtol=1e-12, atol=1e-14,
                    effects=effects, road=road, parameters={"sigma_dz": 0.004, **parameters})  # fmt: skip


def _check(vehicle, names, base_parameters=None, effects=(), road=None):
    base_parameters = base_parameters or {}
    base = _scenario(vehicle, effects, road, **base_parameters)
    result = simulate(base, sensitivities=names)
    model = base.model()
    p = dict(zip(model.parameter_names, base.parameter_vector(model)))
    # The scale of a channel: how far it moves over the record (T_sh moves by 0.1 K about 300 K).
    scale = {c: np.max(np.abs(result[c] - result[c][0])) for c in SMOOTH_CHANNELS if c in result.channels}
    channels = [c for c, v in scale.items() if v > 0]
    failures = {}
    for k, name in enumerate(names):
        magnitude = abs(p[name]) if p[name] != 0 else ZERO_MAGNITUDES.get(name, 1.0)
        influence = max(np.max(np.abs(result.sensitivities[c][:, k])) * magnitude / scale[c] for c in channels)
        h = min(STEP / np.sqrt(min(influence, 1.0)), MAX_STEP) * magnitude
        runs = simulate_many([_scenario(vehicle, effects, road, **{**base_parameters, name: p[name] + d})
                              for d in (h, -h, h / 2, -h / 2)])  # fmt: skip

        def derivative(c, runs=runs, h=h):
            coarse = (runs[0][c] - runs[1][c]) / (2 * h)
            fine = (runs[2][c] - runs[3][c]) / h
            return (4 * fine - coarse) / 3

        worst, largest = 0.0, 0.0
        for c in channels:
            fd = derivative(c) * magnitude / scale[c]
            cv = result.sensitivities[c][:, k] * magnitude / scale[c]
            worst, largest = max(worst, np.max(np.abs(cv - fd))), max(largest, np.max(np.abs(fd)))
        assert largest > 0, name
        if worst > RTOL * largest:
            failures[name] = worst / largest
    assert not failures, f"relative sensitivity errors above {RTOL}: {failures}"
    return result


def test_sensitivities_on_the_literal_set_start_from_the_moving_rest_point():
    _check("zastava1100-paper", ["m2", "c1", "c3", "k1", "k5"])


def test_sensitivities_of_every_parameter_on_the_consistent_set():
    # sigma_dz = 1 cm puts the tanh argument dz / (3 sigma_dz) of eq. 3 near 1 on this drive.
    model = _scenario("zastava1100-consistent").model()
    _check("zastava1100-consistent", model.parameter_names, {"sigma_dz": 0.01}, road=ROUGH_ROAD)


def test_sensitivities_through_the_damper_temperature_and_its_initial_value():
    # T_sh(0) = T_amb, so dT_sh/dT_amb starts at 1 (the chain through the initial expression);
    # with beta > 0 and T_amb 10 K above T_ref the temperature fades the damper force by 2 %,
    # so it feeds back into every channel.
    names = ["T_amb", "T_ref", "beta", "C_th", "h_conv", "k_rebound"]
    result = _check("zastava1100-consistent", names, {"beta": 0.002, "T_ref": 283.15},
                    effects=("damper_temperature",), road=ROUGH_ROAD)  # fmt: skip
    assert result.sensitivities["T_sh"][0, names.index("T_amb")] == pytest.approx(1.0, abs=1e-12)


def test_the_core_checks_the_initial_sensitivities():
    # sx0 must be (nx, ns) and finite, and needs the CVODES sensitivities it initialises.
    model, request = core_request(_scenario("zastava1100-paper"))
    handle = load_core_model(model)
    kwargs = {**request.as_kwargs(), "sens_params": [0, 2]}
    nx = len(model.states)
    with pytest.raises(ValueError, match=r"sx0 must have shape \(nx, ns\) = \(7, 2\)"):
        handle_run(handle, {**kwargs, "sx0": np.zeros((nx, 3))})
    with pytest.raises(ValueError, match="sx0"):
        handle_run(handle, {**kwargs, "sx0": np.full((nx, 2), np.nan)})
    column = np.arange(nx, dtype=float)
    out = handle_run(handle, {**kwargs, "sx0": np.c_[column, 2 * column]})
    # At t0 the output sensitivities are out_jac_x sx0 + out_jac_p, here for the states z1 ... A.
    z1, z2 = model.output_names.index("z1"), model.output_names.index("z2")
    np.testing.assert_array_equal(out["sens"][0, [z1, z2], :], [[0.0, 0.0], [1.0, 2.0]])


def handle_run(handle, kwargs):
    return core_module().simulate(handle, **kwargs)
