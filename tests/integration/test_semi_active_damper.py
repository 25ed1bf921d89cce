"""The semi-active damper's physics through the core: the actuator lag and passivity.

Reference of the lag: the exact solution of ``tau di/dt = I(t) - i`` for a current that is
linear between its samples (the core's interpolation of a command column), sample to sample:
``i_{k+1} = I_{k+1} - tau a + (i_k - I_k + tau a) exp(-h / tau)``, ``a = (I_{k+1} - I_k) / h``.
"""

import numpy as np
from shockheat import Scenario, simulate
from shockheat.engine import CoreRequest, command_columns, command_signal, load_core_model, run
from shockheat.model import effect_by_name
from shockheat.model.damper_dyno import DamperDyno

H = 1e-4  # [s] input-table step of the dyno runs


def _exact_lag(current, i0, tau, h):
    i = np.empty_like(current)
    i[0] = i0
    for k in range(current.size - 1):
        a = (current[k + 1] - current[k]) / h
        i[k + 1] = current[k + 1] - tau * a + (i[k] - current[k] + tau * a) * np.exp(-h / tau)
    return i


def _dyno_run(dz, dv, current, **parameters):
    dyno = DamperDyno(effects=[effect_by_name("semi_active_damper")])
    values = dict(zip(dyno.parameter_names, dyno.default_parameters())) | parameters
    p = np.array([values[n] for n in dyno.parameter_names])
    t = H * np.arange(dz.size)
    columns = command_columns(dyno, {"I_valve": command_signal("I_valve", (t, current))}, 0.0, H, t.size, (0, t[-1]))
    request = CoreRequest(p=p, x0=dyno.initial_state(p), t_out=t, road_t0=0.0, road_dt=H, road_zr=dz, road_zr_dot=dv,
                          road_inputs=columns, rtol=1e-11, atol=1e-13, max_step=H)  # fmt: skip
    y = np.asarray(run(load_core_model(dyno), [request])[0]["y"])
    return t, values, {n: y[:, j] for j, n in enumerate(dyno.output_names)}


def test_a_step_in_current_reaches_the_force_with_the_valves_lag():
    v0 = 0.3  # [m/s] a constant stroke velocity: the force follows the current alone
    n = 4001
    t = H * np.arange(n)
    t_step = 0.1
    current = np.where(t >= t_step, 1.5, 0.2)
    t, values, out = _dyno_run(v0 * t, np.full(n, v0), current)
    tau = values["tau_valve"]
    i_exact = _exact_lag(current, effect_by_name("semi_active_damper").inputs[0].default, tau, H)
    per_ampere = values["c_valve"] * v0 + values["F_valve"] * np.tanh(v0 / values["v_valve"])
    np.testing.assert_allclose(out["i_eff"], i_exact, rtol=0, atol=1e-8)
    np.testing.assert_allclose(out["F_valve_force"], per_ampere * i_exact, rtol=0, atol=1e-8 * per_ampere)
    # one time constant after the step, 63 % (1 - 1/e) of the change is there
    k = int(round((t_step + tau) / H))
    reached = (out["F_valve_force"][k] - per_ampere * 0.2) / (per_ampere * (1.5 - 0.2))
    assert abs(reached - (1 - np.exp(-1))) < 0.01


def test_the_valve_only_dissipates():
    rng = np.random.default_rng(3)
    n = 20001
    t = H * np.arange(n)
    freqs, amps = np.array([1.3, 4.1, 11.0]), np.array([0.02, 0.005, 0.001])
    phases = rng.uniform(0, 2 * np.pi, 3)
    arg = 2 * np.pi * freqs[:, None] * t + phases[:, None]
    dz = (amps[:, None] * np.sin(arg)).sum(axis=0)
    dv = (amps[:, None] * 2 * np.pi * freqs[:, None] * np.cos(arg)).sum(axis=0)
    current = np.repeat(rng.uniform(0.0, 2.0, n // 500 + 1), 500)[:n]
    _, _, out = _dyno_run(dz, dv, current)
    power = out["F_valve_force"] * out["dv"]
    assert np.max(np.abs(out["F_valve_force"])) > 10.0  # the valve acts
    assert np.min(power) >= -1e-9 * np.max(power)


def test_off_gains_leave_the_passive_damper_whatever_the_current():
    t = np.linspace(0.0, 1.0, 11)
    drive = dict(speed=10.0, duration=1.0, method="rk4")
    base = simulate(Scenario(**drive, parameters={"sigma_dz": 0.004}))
    off = simulate(Scenario(**drive, effects=("semi_active_damper",), signals={"I_valve": (t, 2.0 * t)},
                            parameters={"sigma_dz": 0.004, "c_valve": 0.0, "F_valve": 0.0}))  # fmt: skip
    assert np.ptp(off["i_eff"]) > 1.0  # the valve follows the command but acts on nothing
    for name, values in base.channels.items():
        np.testing.assert_array_equal(off[name], values, err_msg=name)
