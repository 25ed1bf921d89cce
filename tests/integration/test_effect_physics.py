"""Each shipped effect does its own physics, seen in its channels (beyond "off equals base").

coulomb_friction: ``F_friction -> ±F_c`` where ``|dv| >> v_eps``; tyre_damping: the energy it
dissipates, ``A_other``, is ``∫ c_t D_dot**2 dt``; damper_temperature: the heat balance of a
lumped capacity, ``C_th (T(t) - T(0)) + ∫ P_cool dt = A(t)``, and the steady temperature of the
paper's eq. 10, ``P̄ = h S ΔT``. Every expected number is computed here from the channels.
"""

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid
from shockheat import Scenario, simulate
from shockheat.road import polyharmonic_good_asphalt

ROAD = polyharmonic_good_asphalt(seed=4)


def run(effects, parameters, duration, output_step=1e-3, **kw):
    params = {"sigma_dz": 0.004, **parameters}
    return simulate(Scenario(vehicle="zastava1100-consistent", speed=20.0, duration=duration, road=ROAD,
                             effects=effects, parameters=params, output_step=output_step, rtol=1e-9, atol=1e-12,
                             **kw))  # fmt: skip


def test_coulomb_friction_saturates_at_plus_minus_F_c():
    F_c, v_eps = 45.0, 0.002
    r = run(("coulomb_friction",), {"F_c": F_c, "v_eps": v_eps}, duration=2.0)
    dv, friction = r["dv"], r["F_friction"]
    fast = np.abs(dv) > 10 * v_eps  # tanh(10) = 1 - 4e-9
    assert fast.sum() > 100  # the road drives the damper well past the regularisation
    np.testing.assert_allclose(friction[fast], F_c * np.sign(dv[fast]), rtol=0, atol=1e-6 * F_c)
    assert np.all(np.abs(friction) <= F_c * (1 + 1e-12))
    assert np.all(friction * dv >= 0)  # friction opposes the relative motion: it only dissipates
    # Its power is damper heat: the friction's work ∫ F_friction dv dt is a positive part of the
    # damper's work A (eq. 7), the rest being the (dissipative) viscous law's.
    friction_work = cumulative_trapezoid(friction * dv, r.t)[-1]
    assert 0.0 < friction_work < r["A"][-1] - r["A"][0]


def test_tyre_damping_dissipates_c_t_times_D_dot_squared():
    c_t = 300.0
    r = run(("tyre_damping",), {"c_t": c_t}, duration=2.0)
    D_dot = r["v1"] - r["zr_dot"]  # D = z1 - zr
    expected = cumulative_trapezoid(c_t * D_dot**2, r.t, initial=0.0)
    # Trapezoid on 1 ms samples of a signal with content up to ~20 Hz: relative error ~1e-4.
    assert r["A_other"][-1] > 0.1
    assert np.max(np.abs(r["A_other"] - expected)) < 1e-3 * r["A_other"][-1]
    # The balance closes with it: road work = damper work + tyre dissipation + stored energy.
    balance = r["W_road"] - (r["A"] + r["A_other"] + r["E"] - r["E"][0])
    assert np.max(np.abs(balance)) < 1e-5 * (r["A"][-1] + np.max(np.abs(r["E"])))


@pytest.mark.parametrize("T_amb", [283.15, 293.15], ids=["ambient-below-start", "ambient-at-start"])
def test_damper_heat_balance_closes(T_amb):
    # A small capacity and strong cooling (time constant C/(hS) = 0.2 s) make every term of the
    # balance large within 3 s; the thermal state's start T(0) is read from the run.
    C_th, h, S = 100.0, 500.0, 1.0
    r = run(("damper_temperature",), {"C_th": C_th, "h_conv": h, "S_cool": S, "T_amb": T_amb}, duration=3.0)
    T, P_cool, A = r["T_sh"], r["P_cool"], r["A"] - r["A"][0]
    np.testing.assert_allclose(P_cool, h * S * (T - T_amb), rtol=1e-12, atol=1e-9)
    cooled = cumulative_trapezoid(P_cool, r.t, initial=0.0)
    balance = C_th * (T - T[0]) + cooled - A
    # Trapezoid error of ∫P_cool on 1 ms samples (T is an integral of P, so P_cool is smooth):
    # < 1e-3 J over the run, against a damper work of ~10 J and cooling terms up to ~1e3 J.
    assert A[-1] > 1.0
    assert np.max(np.abs(balance)) < 1e-3 * (A[-1] + np.max(np.abs(cooled)))
    # Cooling removes heat: with the damper hotter than the air, P_cool > 0 and T stays bounded.
    assert np.all(np.isfinite(T)) and np.max(T) < max(T[0], T_amb) + 10.0


def test_steady_damper_temperature_is_eq10():
    # Time constant C/(hS) = 2 s; after 10 s (5 time constants) the start is forgotten (e^-5).
    C_th, h, S = 100.0, 50.0, 1.0
    r = run(("damper_temperature",), {"C_th": C_th, "h_conv": h, "S_cool": S}, duration=30.0, output_step=1e-2)
    T_amb = r.parameters["T_amb"]
    late = r.t >= 10.0
    t, T = r.t[late], r["T_sh"][late]
    psr = (r["A"][late][-1] - r["A"][late][0]) / (t[-1] - t[0])
    mean_cooling = np.trapezoid(r["P_cool"][late], t) / (t[-1] - t[0])
    # Eq. 10: P̄ = h S ΔT in steady state; the stored heat C ΔT changes by < 1 % of the window's heat.
    assert psr > 0.5
    assert mean_cooling == pytest.approx(psr, rel=0.02)
    rise = np.trapezoid(T - T_amb, t) / (t[-1] - t[0])
    assert rise == pytest.approx(psr / (h * S), rel=0.02)
