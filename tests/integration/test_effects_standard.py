"""The standard checks every registered effect passes (one test set, parametrised by name).

1. At its ``off`` values the effect vanishes: the outputs of the extended model, run through
   the core, equal the base model's (same fixed-step RK4 run, so equal to rounding).
2. The mechanical energy balance closes through the core: the road's work equals the damper's
   work, the work dissipated elsewhere and the change of stored energy,
   ``W_road = A + A_other + E - E(0)`` (exact for the equations; the test bounds the error of
   the integration).
3. The generated Jacobians (``jac_x``, ``jac_p``, ``out_jac_x``, ``out_jac_p``, evaluated by the
   core from the generated C) match central differences of the generated ``rhs`` and ``outputs``
   (an effect's command inputs drawn inside their declared ranges).
"""

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.engine import load_core_model
from shockheat.model import QuarterCar, effect_by_name, registered_effects
from shockheat.road import HarmonicRoad

EFFECTS = sorted(registered_effects())
VEHICLE = "zastava1100-consistent"
SEED = 11  # each effect draws its own points: adding an effect to the registry changes no other test


def _scenario(effects=(), method="cvodes", **parameters):
    return Scenario(vehicle=VEHICLE, speed=10.0, duration=2.0, effects=effects, method=method, fixed_step=5e-4,
                    rtol=1e-10, atol=1e-12, road=HarmonicRoad([0.3, 1.1], [0.004, 0.001], [0.0, 1.0]),
                    parameters={"sigma_dz": 0.004, **parameters})  # fmt: skip


def _off_values(name):
    off = {q.name: q.off for q in effect_by_name(name).parameters if q.off is not None}
    assert off, f"effect {name} declares no parameter with an 'off' value; the base model cannot nest in it"
    return off


def test_the_shipped_effects_are_registered():
    assert {"coulomb_friction", "tyre_damping", "damper_temperature"} <= set(EFFECTS)


@pytest.mark.parametrize("name", EFFECTS)
def test_off_values_recover_the_base_model(name):
    base = simulate(_scenario(method="rk4"))
    extended = simulate(_scenario((name,), method="rk4", **_off_values(name)))
    for channel, values in base.channels.items():
        np.testing.assert_allclose(extended[channel], values, rtol=1e-12, atol=1e-15, err_msg=channel)


@pytest.mark.parametrize("name", EFFECTS)
def test_energy_balance_closes_through_the_core(name):
    r = simulate(_scenario((name,)))
    balance = r["A"] + r["A_other"] + r["E"] - r["E"][0]
    scale = max(np.max(np.abs(r["W_road"])), np.max(np.abs(r["E"] - r["E"][0])))
    assert scale > 0 and r["A"][-1] > 0  # the drive does work, the damper dissipates
    np.testing.assert_allclose(r["W_road"], balance, rtol=0, atol=1e-7 * scale)


@pytest.mark.parametrize("name", EFFECTS)
def test_generated_jacobians_match_finite_differences(name):
    model = QuarterCar("free_radius", "tanh", (effect_by_name(name),))
    handle = load_core_model(model)
    p0 = _scenario((name,)).parameter_vector(model)
    RNG = np.random.default_rng(SEED)
    for _ in range(3):
        x = model.rest_point(p0) + np.r_[RNG.normal(0, 0.005, 2), RNG.normal(0, 0.3, 2), RNG.normal(0, 5, 3),
                                        RNG.normal(0, 5, len(model.states) - 7)]  # fmt: skip
        u = RNG.normal(0, [0.003, 0.1])
        if model.command_inputs:  # a command value inside each input's declared range
            u = np.r_[u, [RNG.uniform(q.lower, min(q.upper, q.lower + 10)) for q in model.command_inputs]]
        p = p0 * RNG.uniform(0.9, 1.1, p0.size)
        for f, jx, jp in (("rhs", "jac_x", "jac_p"), ("outputs", "out_jac_x", "out_jac_p")):
            for jac, point, where in ((jx, x, "x"), (jp, p, "p")):
                J = np.asarray(handle.evaluate(jac, 0.0, x, u, p))
                # Central differences at two relative steps, each entry judged by the better one:
                # 1e-6 keeps the truncation error small where the law curves fast (1/C_mount),
                # 1e-5 the rounding error where a parameter sits at 0 and its step floor is tiny.
                error = np.full_like(J, np.inf)
                for relative_step in (1e-6, 1e-5):
                    fd = np.empty_like(J)
                    for k in range(point.size):
                        h = relative_step * max(abs(point[k]), 1e-3)
                        hi, lo = point.copy(), point.copy()
                        hi[k] += h
                        lo[k] -= h
                        xs = (hi, lo) if where == "x" else (x, x)
                        ps = (hi, lo) if where == "p" else (p, p)
                        fd[:, k] = (np.asarray(handle.evaluate(f, 0.0, xs[0], u, ps[0])).ravel()
                                    - np.asarray(handle.evaluate(f, 0.0, xs[1], u, ps[1])).ravel()) / (2 * h)  # fmt: skip
                    error = np.minimum(error, np.abs(J - fd))
                scale = np.max(np.abs(J), axis=1, keepdims=True) + 1e-12
                np.testing.assert_array_less(error / scale, 1e-5, err_msg=f"{name}: {jac}")


def test_the_damper_heat_balance_closes():
    # DamperTemperature: the damper's work A is heat, stored (C_th (T_sh - T_sh(0))) or given
    # to the air (the integral of P_cool). The integral is the trapezoid rule on the 10 ms
    # output grid (error ~ dt^2/12 of the second derivative of the slowly varying P_cool).
    r = simulate(_scenario(("damper_temperature",), C_th=300.0, h_conv=200.0, T_amb=300.0))
    stored = r.parameters["C_th"] * (r["T_sh"] - r["T_sh"][0])
    cooled = np.concatenate([[0.0], np.cumsum(np.diff(r.t) * (r["P_cool"][1:] + r["P_cool"][:-1]) / 2)])
    assert r["A"][-1] > 0 and np.max(np.abs(cooled)) > 0
    np.testing.assert_allclose(stored + cooled, r["A"], rtol=0, atol=1e-3 * r["A"][-1])
