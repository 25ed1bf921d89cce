"""The library effects' equations, evaluated at chosen states, against their documented laws.

Each expected value comes from the law in the effect's docstring evaluated here by hand, from the
base model's own channels (the effect must change them by exactly its term), from an analytic
result (the Maxwell transfer function of a dashpot in series with a spring) or from the
independent numeric Churchill–Bernstein implementation of ``shockheat.analysis.thermal``.
"""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from shockheat.analysis.thermal import AIR_CONDUCTIVITY, convection_coefficient
from shockheat.model import QuarterCar, effect_by_name
from shockheat.model.effects import DamperCompliance, ModelContext
from shockheat.model.effects.end_stops import REFERENCE_PENETRATION
from shockheat.parameters import load_parameter_set

CONSISTENT = load_parameter_set("zastava1100-consistent").model_values()


def evaluate(effects, overrides, state, u=(0.0, 0.0)):
    """Outputs of the model with ``effects`` (names) by channel name, and its parameter values."""
    model = QuarterCar("free_radius", effects=[effect_by_name(n) for n in effects])
    values = dict(zip(model.parameter_names, model.default_parameters()))
    values.update(CONSISTENT, **overrides)
    p = np.array([values[n] for n in model.parameter_names])
    x = np.array([state.get(n, 0.0) for n in model.state_names])
    s = model.symbolic()
    y = np.asarray(ca.Function("y", [s.t, s.x, s.u, s.p], [s.y])(0.0, x, np.asarray(u), p)).ravel()
    return dict(zip(model.output_names, y)), values


def damper_force(effects, overrides, dv, dz=0.0):
    """F_sh [N] at the relative velocity dv [m/s] and deflection dz [m] (v1 = z1 = 0)."""
    return evaluate(effects, overrides, {"z2": dz, "v2": dv})[0]["F_sh"]


def test_consistent_set_damper_is_linear_in_each_branch():
    # The digressive and asymmetry tests read slopes off this law: k1 = k4 = 0, k5 = 1, and at
    # dz = 0 the tanh position factor is exactly k5, so F_sh = k2 dv (rebound), k3 dv (compression).
    for dv, k in ((0.3, CONSISTENT["k_rebound"]), (-0.3, CONSISTENT["k_compression"])):
        assert damper_force((), {}, dv) == pytest.approx(k * dv, rel=1e-14)


@pytest.mark.parametrize("branch, sign", [("rebound", 1.0), ("compression", -1.0)])
def test_digressive_valve_slope_drops_to_the_ratio_above_the_knee(branch, sign):
    ratio, v_knee = 0.3, 0.12
    params = {f"ratio_{branch}": ratio, f"v_knee_{branch}": v_knee, "knee_width": 1e-3}
    h = 1e-4

    def slope(v):
        return (damper_force(("digressive_valve",), params, sign * (v + h))
                - damper_force(("digressive_valve",), params, sign * (v - h))) / (2 * h * sign)  # fmt: skip

    c = CONSISTENT[f"k_{branch}"]
    below, above = slope(v_knee / 3), slope(3 * v_knee)
    # Rounding of the knee: smooth_max's excess is width^2/(4|dv - v_knee|) ~ 1e-5 m/s here.
    assert below == pytest.approx(c, rel=1e-4)
    assert above / below == pytest.approx(ratio, rel=1e-3)
    # Above the knee the force is the two-slope curve c (v_knee + ratio (|dv| - v_knee)).
    v = 0.5
    expected = sign * c * (v_knee + ratio * (v - v_knee))
    assert damper_force(("digressive_valve",), params, sign * v) == pytest.approx(expected, rel=1e-4)


def test_digressive_valve_branches_are_independent():
    # A knee in compression only leaves the rebound branch at the base law.
    params = {"ratio_compression": 0.2, "ratio_rebound": 1.0}
    assert damper_force(("digressive_valve",), params, 0.8) == pytest.approx(damper_force((), {}, 0.8), rel=1e-14)
    v_knee = effect_by_name("digressive_valve").parameters[3].default
    expected = -CONSISTENT["k_compression"] * (v_knee + 0.2 * (0.8 - v_knee))
    assert damper_force(("digressive_valve",), params, -0.8) == pytest.approx(expected, rel=1e-4)


@pytest.mark.parametrize("a", [0.25, 0.5, 1.6])
def test_asymmetry_scales_the_compression_branch_by_its_ratio(a):
    params = {"compression_ratio": a, "v_asym": 1e-3}
    v = 0.4  # tanh(400): the transition is complete
    rebound = damper_force(("damper_asymmetry",), params, v)
    compression = damper_force(("damper_asymmetry",), params, -v)
    assert rebound == pytest.approx(damper_force((), {}, v), rel=1e-14)
    assert compression == pytest.approx(a * damper_force((), {}, -v), rel=1e-14)
    # The branch ratio: compression/rebound = -a k3 / k2 on the linear consistent law.
    assert compression / rebound == pytest.approx(-a * CONSISTENT["k_compression"] / CONSISTENT["k_rebound"])


@pytest.mark.parametrize("dz", [-0.02, 0.0, 0.015])
def test_gas_preload_adds_offset_and_stiffness_to_the_spring_force(dz):
    F0, k = 180.0, 4000.0
    y, _ = evaluate(("gas_preload",), {"F_gas0": F0, "k_gas": k}, {"z2": dz})
    base, _ = evaluate((), {}, {"z2": dz})
    assert y["F_gas"] == pytest.approx(F0 - k * dz, rel=1e-14)
    assert y["F_s"] - base["F_s"] == pytest.approx(-(F0 - k * dz), rel=1e-12)
    # Stored energy: ∫ -(F0 - k s) ds from 0 to dz, added to the base's.
    assert y["E"] - base["E"] == pytest.approx(-F0 * dz + k * dz**2 / 2, rel=1e-12, abs=1e-12)


def test_gas_preload_moves_the_rest_point_where_the_springs_balance():
    F0, k = 250.0, 3000.0
    model = QuarterCar("free_radius", effects=[effect_by_name("gas_preload")])
    values = dict(zip(model.parameter_names, model.default_parameters()))
    values.update(CONSISTENT, F_gas0=F0, k_gas=k)
    p = np.array([values[n] for n in model.parameter_names])
    x0 = model.rest_point(p)
    dz = x0[1] - x0[0]
    # Body at rest: (c1 + k_gas) dz + c2 dz^3 = F_gas0 (the damper has no force at rest here);
    # the real root of that cubic, by numpy (an independent path to the Newton solve).
    roots = np.roots([values["c2"], 0.0, values["c1"] + k, -F0])
    expected = float(roots[np.abs(roots.imag) < 1e-12].real[0])
    assert dz == pytest.approx(expected, rel=1e-9) and dz > 0  # the gas lifts the body
    # The wheel: the tyre carries the change, F_t(z1) = F_s + F_sh = 0 at rest -> z1 = 0.
    assert x0[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("name, force_channel, sign", [("bump_stop", "F_bump", -1.0),
                                                       ("rebound_stop", "F_rebound_stop", 1.0)])  # fmt: skip
def test_end_stops_push_only_beyond_the_gap(name, force_channel, sign):
    short = name.removesuffix("_stop") if name == "bump_stop" else "rebound_stop"
    gap, k, n = 0.02, 60000.0, 2.5
    params = {f"gap_{short}": gap, f"k_{short}": k, f"n_{short}": n}
    for travel in np.linspace(0.0, 0.045, 19):  # travel towards the stop [m]
        dz = sign * travel
        y, _ = evaluate((name,), params, {"z2": dz})
        base, _ = evaluate((), {}, {"z2": dz})
        s = travel - gap
        expected = k * REFERENCE_PENETRATION * (s / REFERENCE_PENETRATION) ** n if s > 0 else 0.0
        assert y[force_channel] == pytest.approx(expected, rel=1e-12, abs=0.0)
        # The stop pushes back: into compression it pushes the body up (F_s more negative).
        assert y["F_s"] - base["F_s"] == pytest.approx(sign * expected, rel=1e-12, abs=0.0)
        stored = k * REFERENCE_PENETRATION**2 * (s / REFERENCE_PENETRATION) ** (n + 1) / (n + 1) if s > 0 else 0.0
        assert y["E"] - base["E"] == pytest.approx(stored, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("D", [-0.2, -0.1, -0.05, 0.0, 0.02, 0.05, 0.067, 0.07, 0.08, 0.12])
def test_tyre_lift_off_never_pulls_the_wheel_down_nor_pushes_it_once_off_the_road(D):
    # D = z1 - zr > 0 unloads the tyre; the free-radius cubic F(delta) of the consistent set
    # carries the static load at delta0 = 67 mm of compression, so at D = delta0 the wheel leaves
    # the road. The base law is tensile just beyond it and, more than c3/c4 = 10 mm off the road,
    # pushes the wheel away (contact force > 0 at D = 0.08, 0.12); the lift-off law's contact
    # force is the cubic at the compression clipped at the free radius, F(max(delta0 - D, 0)).
    y, values = evaluate(("tyre_lift_off",), {"F_lift_width": 1.0}, {"z1": D})
    base, _ = evaluate((), {}, {"z1": D})
    c3, c4, c5 = values["c3"], values["c4"], values["c5"]
    load = (values["m1"] + values["m2"]) * values["g"]
    roots = np.roots([c5, c4, c3, -load])  # the static compression, by numpy (not the model's Newton)
    delta0 = float(roots[(np.abs(roots.imag) < 1e-12) & (roots.real > 0)].real[0])
    compression = max(delta0 - D, 0.0)
    expected = c3 * compression + c4 * compression**2 + c5 * compression**3
    if D > delta0 + c3 / c4:
        assert load - base["F_t"] > 0  # the base cubic's branch that pushes a lifted wheel away
    assert y["F_contact"] > 0
    # The two hyperbolas' excess (width^2 / (4|a|) away from 0, width/2 at most): in compression
    # of width 1 N / c3 times the cubic's tangent, and in force of width 1 N.
    width = 1.0 / c3
    gap = abs(delta0 - D)
    excess_delta = width**2 / (4 * gap) if gap > 10 * width else width / 2
    tangent = c3 + 2 * c4 * (compression + excess_delta) + 3 * c5 * (compression + excess_delta) ** 2
    excess_force = 1.0 / (4 * expected) if expected > 10 else 0.5
    assert y["F_contact"] == pytest.approx(expected, abs=1.01 * (tangent * excess_delta + excess_force))


def test_convection_follows_churchill_bernstein_at_the_air_speed():
    ratio, D_damper, h_still = 0.4, 0.05, 12.0
    for speed in (2.0, 10.0, 30.0):
        params = {"air_speed_ratio": ratio, "D_damper": D_damper, "h_conv": h_still, "vehicle_speed": speed}
        y, _ = evaluate(("damper_temperature",), params, {"T_sh": 330.0})
        # The independent numeric correlation, minus its still-air limit Nu = 0.3.
        forced = convection_coefficient(ratio * speed, D_damper) - 0.3 * AIR_CONDUCTIVITY / D_damper
        assert y["h_cool"] == pytest.approx(
            h_still + forced, rel=1e-4
        )  # regularised: sqrt(1e-6)/sqrt(Re) = 2e-5 at Re = 2500
    still, _ = evaluate(("damper_temperature",), {"h_conv": h_still, "vehicle_speed": 25.0}, {"T_sh": 330.0})
    assert still["h_cool"] == h_still  # air_speed_ratio = 0: the paper's constant coefficient exactly


@pytest.mark.parametrize("frequency", [1.0, 5.0, 15.0, 40.0])
def test_compliance_lags_as_a_dashpot_in_series_with_a_spring(frequency):
    # Linear dashpot c in series with a spring 1/C: F/dv = c / (1 + j w tau), tau = C c
    # (Maxwell element). The effect's own equations, driven by dv = V sin(w t).
    c, C, V = 2000.0, 5e-6, 0.2
    z1, z2, v1, v2, F = (ca.SX.sym(n) for n in ("z1", "z2", "v1", "v2", "F_mount"))
    p = {"C_mount": ca.SX(C), "c_mount_min": ca.SX(1.0)}
    ctx = ModelContext(t=ca.SX.sym("t"), x={"z1": z1, "z2": z2, "v1": v1, "v2": v2, "F_mount": F}, p=p,
                       kinematics={"dz": z2 - z1, "dv": v2 - v1}, forces={"F_sh": c * (v2 - v1)})  # fmt: skip
    effect = DamperCompliance()
    effect.modify_forces(ctx)
    rate = ca.Function("rate", [F, z2, v2, z1, v1], [effect.state_equations(ctx)["F_mount"]])
    w = 2 * math.pi * frequency
    tau = C * c  # smooth_max(c, 1, 1) - c = 1/(4*1999): 1e-4 relative, below the tolerances
    periods = 6 + int(5 * tau * frequency)
    t_end = periods / frequency
    sol = solve_ivp(lambda t, y: [float(rate(y[0], -V / w * math.cos(w * t), V * math.sin(w * t), 0, 0))], (0, t_end),
                    [0.0], method="LSODA", rtol=1e-10, atol=1e-8, dense_output=True)  # fmt: skip
    t = np.linspace(t_end - 2 / frequency, t_end, 2001)
    basis = np.column_stack([np.sin(w * t), np.cos(w * t)])
    a, b = np.linalg.lstsq(basis, sol.sol(t)[0], rcond=None)[0]
    assert math.hypot(a, b) == pytest.approx(c * V / math.sqrt(1 + (w * tau) ** 2), rel=1e-3)
    assert math.atan2(-b, a) == pytest.approx(math.atan(w * tau), abs=1e-3)  # lag of F behind dv


def test_compliance_reads_a_measured_stroke_like_the_quarter_car_one():
    # A model driven by a measured stroke has dz, dv as symbols; the rate must be the one the
    # quarter car's (z1, z2, v1, v2) give at the same stroke.
    def rate(kinematics, x, point):
        ctx = ModelContext(t=ca.SX.sym("t"), x=x, p={"C_mount": ca.SX(4e-6), "c_mount_min": ca.SX(50.0)},
                           kinematics=kinematics, forces={"F_sh": 1500 * kinematics["dv"] * (1 + 20 * kinematics["dz"])})  # fmt: skip
        effect = DamperCompliance()
        effect.modify_forces(ctx)
        f = ca.Function("f", list(point), [effect.state_equations(ctx)["F_mount"]])
        return float(f(*point.values()))

    z1, z2, v1, v2, F, dz, dv = (ca.SX.sym(n) for n in ("z1", "z2", "v1", "v2", "F", "dz", "dv"))
    quarter_car = rate({"dz": z2 - z1, "dv": v2 - v1}, {"z1": z1, "z2": z2, "v1": v1, "v2": v2, "F_mount": F},
                       {z1: 0.01, z2: 0.03, v1: -0.1, v2: 0.2, F: 150.0})  # fmt: skip
    dyno = rate({"dz": dz, "dv": dv}, {"F_mount": F}, {dz: 0.02, dv: 0.3, F: 150.0})
    assert dyno == pytest.approx(quarter_car, rel=1e-12)


@pytest.mark.parametrize("listed", [("coulomb_friction", "digressive_valve"), ("digressive_valve", "coulomb_friction")])
def test_seal_friction_acts_in_parallel_with_the_valve_whatever_the_listed_order(listed):
    # Forces in parallel add: the blow-off valve reshapes the hydraulic force only, the seal's
    # friction adds to it unscaled, so with both effects F_sh is the valve-only force plus the
    # friction-only force less the base force, in either listed order (beyond the knee, where the
    # valve's factor differs from 1).
    for dv in (-1.2, -0.4, 0.4, 1.2):
        both = damper_force(listed, {}, dv)
        valve = damper_force(("digressive_valve",), {}, dv)
        friction = damper_force(("coulomb_friction",), {}, dv)
        base = damper_force((), {}, dv)
        assert both == pytest.approx(valve + friction - base, rel=1e-12, abs=1e-9)
    a = QuarterCar("free_radius", effects=[effect_by_name(n) for n in listed])
    assert [e.name for e in a.effects] == ["digressive_valve", "coulomb_friction"]  # valve_law before parallel


def test_an_unknown_stage_and_a_requirement_a_later_stage_would_break_are_refused():
    from shockheat.model.effects import Effect
    from shockheat.model.effects.base import canonical_order

    class Bogus(Effect):
        name, stage = "bogus", "somewhere"

    class NeedsContact(Effect):
        name, stage, requires = "needs_contact", "parallel", ("tyre_lift_off",)

    with pytest.raises(ValueError, match="unknown stage 'somewhere'"):
        canonical_order([Bogus()])
    with pytest.raises(ValueError, match="requires 'tyre_lift_off', which acts at a later stage"):
        canonical_order([effect_by_name("tyre_lift_off"), NeedsContact()])
