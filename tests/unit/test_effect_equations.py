"""The effects' equations evaluated at a state, against the laws written in their docstrings.

DamperTemperature: ``C dT/dt = P - h S (T - T_amb)`` and the fading factor ``1 - beta (T - T_ref)``
on the damper force, with the damping law holding at ``T_ref`` = 293.15 K (20 °C) by default;
CoulombFriction: ``F_c tanh(dv / v_eps)`` added to F_sh; TyreDamping: ``c_t D_dot`` added to F_t.
"""

import casadi as ca
import numpy as np
import pytest
from shockheat.model import CoulombFriction, DamperTemperature, QuarterCar, TyreDamping
from shockheat.parameters import load_parameter_set

ROOM_TEMPERATURE = 293.15  # K, 20 °C: the reference of the damping law and the default ambient air


def evaluate(model, overrides, state, u=(0.001, 0.05)):
    """Outputs and state derivatives of ``model`` by name at ``state`` (base states plus effects')."""
    values = dict(zip(model.parameter_names, model.default_parameters()))
    values.update(load_parameter_set("zastava1100-consistent").model_values(), **overrides)
    p = np.array([values[n] for n in model.parameter_names])
    x = np.array([state.get(n, 0.0) for n in model.state_names])
    s = model.symbolic()
    args = [0.0, x, np.asarray(u), p]
    y = np.asarray(ca.Function("y", [s.t, s.x, s.u, s.p], [s.y])(*args)).ravel()
    xdot = np.asarray(ca.Function("rhs", [s.t, s.x, s.u, s.p], [s.rhs])(*args)).ravel()
    return dict(zip(model.output_names, y)), dict(zip(model.state_names, xdot)), values


STATE = {"z1": 0.002, "z2": -0.003, "v1": 0.4, "v2": -0.2}


@pytest.mark.parametrize("T", [ROOM_TEMPERATURE, 313.15, 333.15])
def test_damper_temperature_fades_the_force_and_cools_to_the_air(T):
    base, _, _ = evaluate(QuarterCar("free_radius"), {}, STATE)
    beta, h, S, C, T_amb = 0.004, 40.0, 0.06, 1200.0, 283.15
    model = QuarterCar("free_radius", effects=[DamperTemperature()])
    params = {"beta": beta, "h_conv": h, "S_cool": S, "C_th": C, "T_amb": T_amb}
    y, xdot, _ = evaluate(model, params, {**STATE, "T_sh": T})
    fading = 1 - beta * (T - ROOM_TEMPERATURE)
    assert y["F_sh"] == pytest.approx(base["F_sh"] * fading, rel=1e-12)
    power = y["F_sh"] * (STATE["v2"] - STATE["v1"])
    assert y["P"] == pytest.approx(power, rel=1e-12)
    assert y["P_cool"] == pytest.approx(h * S * (T - T_amb), rel=1e-12)
    assert xdot["T_sh"] == pytest.approx((power - h * S * (T - T_amb)) / C, rel=1e-12)
    assert xdot["A"] == pytest.approx(power, rel=1e-12)


def test_damper_temperature_defaults_are_room_temperature_and_no_fading():
    defaults = {q.name: q.default for q in DamperTemperature.parameters + DamperTemperature.states}
    assert defaults["T_ref"] == defaults["T_amb"] == ROOM_TEMPERATURE
    assert defaults["beta"] == 0.0  # off: the base model nests inside the extended one


@pytest.mark.parametrize("dv", [-0.5, -0.004, 0.0, 0.01, 0.3])
def test_coulomb_friction_is_a_regularised_sign(dv):
    F_c, v_eps = 35.0, 0.008
    state = {"z1": 0.001, "z2": 0.0015, "v1": 0.1, "v2": 0.1 + dv}
    base, _, _ = evaluate(QuarterCar("free_radius"), {}, state)
    y, _, _ = evaluate(QuarterCar("free_radius", effects=[CoulombFriction()]), {"F_c": F_c, "v_eps": v_eps}, state)
    assert y["F_friction"] == pytest.approx(F_c * np.tanh(dv / v_eps), rel=1e-12, abs=1e-12)
    assert y["F_sh"] == pytest.approx(base["F_sh"] + y["F_friction"], rel=1e-12, abs=1e-12)


def test_tyre_damping_adds_c_t_D_dot_and_dissipates_it():
    c_t, zr_dot = 250.0, 0.05
    base, base_dot, _ = evaluate(QuarterCar("free_radius"), {}, STATE, u=(0.001, zr_dot))
    y, xdot, _ = evaluate(QuarterCar("free_radius", effects=[TyreDamping()]), {"c_t": c_t}, STATE, u=(0.001, zr_dot))
    D_dot = STATE["v1"] - zr_dot
    assert y["F_t"] == pytest.approx(base["F_t"] + c_t * D_dot, rel=1e-12)
    assert xdot["A_other"] == pytest.approx(c_t * D_dot**2, rel=1e-12)
    assert base_dot["A_other"] == 0.0
