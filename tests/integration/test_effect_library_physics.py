"""The library effects through the core: each effect's physics in a simulated run.

Expected numbers come from physics invariants (a unilateral tyre contact is never tensile and
carries nothing off the road, a stop pushes only beyond its gap, the energy balance closes with
the stop's and the gas spring's stored energy, a body at rest stays at rest) and from the base
model's run on the same road.
"""

import dataclasses

import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.parameters import load_parameter_set
from shockheat.road import FlatRoad, HarmonicRoad

VEHICLE = "zastava1100-consistent"
# 1.1 cycles/m at 10 m/s: 11 Hz, near the wheel-hop mode; 60 mm drives the wheel off the road.
HOP_ROAD = HarmonicRoad([0.3, 1.1], [0.01, 0.06], [0.0, 1.0])


def run(effects=(), road=HOP_ROAD, duration=2.0, vehicle=VEHICLE, **parameters):
    return simulate(Scenario(vehicle=vehicle, speed=10.0, duration=duration, road=road, effects=effects,
                             parameters=parameters, output_step=5e-4, rtol=1e-9, atol=1e-11))  # fmt: skip


def balance_error(r):
    """Largest |W_road - (A + A_other + E - E(0))| [J] and the scale it is judged against [J]."""
    error = np.max(np.abs(r["W_road"] - (r["A"] + r["A_other"] + r["E"] - r["E"][0])))
    return error, max(np.max(np.abs(r["W_road"])), np.max(np.abs(r["E"] - r["E"][0])))


def test_tyre_lift_off_keeps_the_contact_force_compressive_where_the_base_pulls():
    # Eq. 4 read from the equilibrium: the cubic in D grows without bound as the wheel rises, so
    # the base tyre pulls the wheel down with thousands of newtons once D exceeds ~67 mm.
    vehicle = dataclasses.replace(load_parameter_set(VEHICLE), tyre_reference="equilibrium")
    base = run(vehicle=vehicle)
    lifted = run(("tyre_lift_off",), vehicle=vehicle, F_lift_width=1.0)
    load = (lifted.parameters["m1"] + lifted.parameters["m2"]) * lifted.parameters["g"]
    assert np.min(load - base["F_t"]) < -100.0  # the base cubic pulls the wheel onto the road
    assert np.all(lifted["F_contact"] > 0)  # the unilateral contact never pulls
    airborne = lifted["F_contact"] < 1.0
    assert airborne.sum() > 20  # the wheel does fly (the effect is exercised)
    # Where the contact is well loaded the law is the base law (excess width^2/(4N) < 1e-3 N).
    loaded = lifted["F_contact"] > 250.0
    np.testing.assert_allclose(load - lifted["F_t"][loaded], lifted["F_contact"][loaded], rtol=1e-12)
    # The residual is the quadratures' integration error across the lift-off's kink (rounded over
    # F_lift_width = 1 N, a few hundred times over the run); at rtol 1e-9 it is of order 1e-6 of
    # the energy exchanged (the smooth base run closes to 1e-8), with either CVODES family.
    error, scale = balance_error(lifted)
    assert error < 3e-6 * scale


def test_tyre_lift_off_carries_nothing_once_the_free_radius_tyre_leaves_the_road():
    # The cubic read from the free radius: the wheel is off the road where D exceeds the static
    # compression delta0 (numpy's root of the cubic under the static load). More than c3/c4
    # (10 mm) off the road the base cubic pushes the wheel away; with lift-off the road carries
    # nothing there.
    base = run()
    lifted = run(("tyre_lift_off",), F_lift_width=1.0)
    p = lifted.parameters
    load = (p["m1"] + p["m2"]) * p["g"]
    roots = np.roots([p["c5"], p["c4"], p["c3"], -load])
    delta0 = float(roots[(np.abs(roots.imag) < 1e-12) & (roots.real > 0)].real[0])
    far = base["D"] > delta0 + 1.5 * p["c3"] / p["c4"]
    assert far.sum() > 20 and np.all(load - base["F_t"][far] > 0)  # the base pushes the lifted wheel away
    airborne = lifted["D"] > delta0 + 1e-3
    assert airborne.sum() > 20  # the wheel does fly (the effect is exercised)
    # 1 mm off the road the compression's hyperbola (width 1 N / c3 = 0.2 mm) leaves
    # c3 * width^2 / (4 mm) = 0.05 N, the force's hyperbola at most 0.5 N.
    assert np.all(lifted["F_contact"][airborne] < 0.6) and np.all(lifted["F_contact"] > 0)
    error, scale = balance_error(lifted)
    assert error < 3e-6 * scale


@pytest.mark.parametrize("name, channel, short, sign", [("bump_stop", "F_bump", "bump", -1.0),
                                                         ("rebound_stop", "F_rebound_stop", "rebound_stop", 1.0)])  # fmt: skip
def test_stops_push_only_beyond_the_gap_and_store_their_energy(name, channel, short, sign):
    gap = 0.008
    r = run((name,), **{f"gap_{short}": gap, f"k_{short}": 80000.0})
    travel = sign * r["dz"]
    force = r[channel]
    assert np.any(travel > gap + 1e-3)  # the road drives the suspension onto the stop
    np.testing.assert_array_equal(force[travel <= gap], 0.0)
    assert np.all(force[travel > gap + 1e-4] > 0)
    # The stop limits the travel against the base run on the same road.
    base = run()
    assert np.max(travel) < np.max(sign * base["dz"])
    error, scale = balance_error(r)
    assert error < 1e-6 * scale


def test_gas_preloaded_car_rests_where_the_rest_point_solver_puts_it():
    # On a flat road a car started at its rest point stays there: no transient, for a preload
    # that lifts the body by several millimetres.
    r = run(("gas_preload",), road=FlatRoad(), duration=1.0, F_gas0=300.0, k_gas=5000.0)
    assert r["dz"][0] > 4e-3  # 300 N / 55 kN/m: the body rides higher
    assert np.max(np.abs(r["dz"] - r["dz"][0])) < 1e-9
    assert np.max(np.abs(r["a2"])) < 1e-6


def test_compliance_makes_the_damper_force_lag_and_opens_a_hysteresis_loop():
    C_mount = 5e-6  # 200 kN/m: tau = C c = 3.3 ms (compression, 663 N s/m) to 10 ms (rebound, 1989 N s/m)
    r = run(("damper_compliance",), C_mount=C_mount)
    # The transmitted force is the state; its mount deflection C F_mount stores E_mount.
    np.testing.assert_allclose(r["F_sh"], r["F_mount"], rtol=0, atol=0)
    np.testing.assert_allclose(r["E_mount"], C_mount * r["F_mount"] ** 2 / 2, rtol=1e-12)
    # Lag: the transmitted force follows the rigid law's force with a delay between the two
    # branches' tau (a Maxwell element delays a sine by atan(w tau)/w <= tau).
    lag = _best_lag(r["F_rigid"], r["F_sh"], r.t[1] - r.t[0])
    assert 1e-3 < lag < 10.5e-3
    assert np.max(np.abs(r["F_sh"] - r["F_rigid"])) > 0.05 * np.max(np.abs(r["F_rigid"]))
    error, scale = balance_error(r)
    assert error < 1e-6 * scale


def _best_lag(reference, lagged, dt):
    """The delay [s] at which ``lagged`` best matches ``reference`` (cross-correlation peak)."""
    a, b = reference - reference.mean(), lagged - lagged.mean()
    lags = np.arange(0, 200)
    scores = [np.dot(a[: a.size - k], b[k:]) for k in lags]
    return lags[int(np.argmax(scores))] * dt


@pytest.mark.parametrize("speed", [5.0, 30.0])
def test_the_scenario_speed_reaches_the_damper_cooling(speed):
    # vehicle_speed is set from Scenario.speed; the cooling coefficient is then the still-air
    # one plus Churchill-Bernstein's increase at the air speed (analysis.thermal, numeric).
    from shockheat.analysis.thermal import AIR_CONDUCTIVITY, convection_coefficient

    params = {"air_speed_ratio": 0.3, "D_damper": 0.05, "h_conv": 10.0}
    r = simulate(Scenario(vehicle=VEHICLE, speed=speed, duration=0.2, effects=("damper_temperature",),
                          parameters=params))  # fmt: skip
    assert r.parameters["vehicle_speed"] == speed
    expected = 10.0 + convection_coefficient(0.3 * speed, 0.05) - 0.3 * AIR_CONDUCTIVITY / 0.05
    np.testing.assert_allclose(r["h_cool"], expected, rtol=1e-4)
    assert r["T_sh"][0] == r.parameters["T_amb"]  # the thermal state starts at the ambient air
