"""The fit's Jacobian from the core's forward sensitivities against central finite differences of
the residual itself (an independent path: only residual evaluations), both kinds, with an effect
parameter among the free ones; and the core's RK4 sensitivities against CVODES's."""

from __future__ import annotations

import numpy as np
from records import dyno_record, vehicle_record
from shockheat.fit import FitProblem
from shockheat.simulation import Scenario, simulate

#: Relative step of the central differences: truncation ~h² (the friction's tanh(dv/v_eps) is
#: steep near dv = 0) and rounding ~eps/h both below 1e-6 of the residual's scale.
STEP = 1e-6


def _finite_differences(problem: FitProblem, values: dict[str, float]) -> np.ndarray:
    columns = []
    for name in problem.free:
        h = STEP * max(abs(values[name]), 1.0)
        plus = problem.evaluate({**values, name: values[name] + h}, wrt=()).residual
        minus = problem.evaluate({**values, name: values[name] - h}, wrt=()).residual
        columns.append((plus - minus) / (2 * h))
    return np.column_stack(columns)


def _check(problem: FitProblem, values: dict[str, float]) -> None:
    jacobian = problem.evaluate(values).jacobian
    assert jacobian is not None
    fd = _finite_differences(problem, values)
    for j, name in enumerate(problem.free):
        scale = np.max(np.abs(fd[:, j]))
        assert scale > 0, f"{name}: the residual does not move"
        assert np.max(np.abs(jacobian[:, j] - fd[:, j])) < 1e-5 * scale, name


def test_vehicle_jacobian_is_the_derivative_of_the_residual():
    """Quarter car on a measured road (RK4): base parameters and the Coulomb friction force F_c
    (with the friction effect), away from the start, so the rest point's dx0/dp matters."""
    record = vehicle_record({"sigma_dz": 0.009, "F_c": 40.0}, seed=3, duration=8.0, effects=("coulomb_friction",))
    problem = FitProblem([record], free=["m2", "c1", "k_compression", "F_c", "c3"], effects=["coulomb_friction"],
                         fixed={"sigma_dz": 0.009}, settle=1.0)  # fmt: skip
    values = {"m2": 240.0, "c1": 52_000.0, "k_compression": 700.0, "F_c": 35.0, "c3": 5500.0}
    _check(problem, values)


def test_dyno_jacobian_is_the_derivative_of_the_residual():
    """Damper dyno (CVODES): the damper's slopes and the friction effect's F_c and v_eps."""
    record = dyno_record({"F_c": 40.0}, seed=1, duration=4.0, effects=("coulomb_friction",))
    problem = FitProblem([record], free=["k_rebound", "k6", "F_c", "v_eps"], effects=["coulomb_friction"])
    values = {"k_rebound": 1900.0, "k6": 0.0008, "F_c": 30.0, "v_eps": 0.012}
    jacobian = problem.evaluate(values).jacobian
    assert jacobian is not None
    fd = _finite_differences(problem, values)
    for j, name in enumerate(problem.free):
        scale = np.max(np.abs(fd[:, j]))
        # CVODES's sensitivities are those of the ODE, to the integrator's tolerance (rtol 1e-6)
        assert np.max(np.abs(jacobian[:, j] - fd[:, j])) < 1e-3 * scale, name


def test_a_parameter_the_dyno_lacks_has_a_zero_column():
    """A mass is no parameter of a damper on a dyno: its column is zero, not an error."""
    record = dyno_record({}, seed=2, duration=2.0)
    problem = FitProblem([record], free=["k_rebound", "m2"])
    jacobian = problem.evaluate().jacobian
    assert jacobian is not None and np.all(jacobian[:, 1] == 0.0) and np.any(jacobian[:, 0] != 0.0)


def test_rk4_sensitivities_agree_with_cvodes_and_leave_the_run_unchanged():
    """The core's RK4 sensitivities (the discrete scheme's derivative) against CVODES at tight
    tolerance (the ODE's), on the default road; the states of the run bit-identical to a run
    without sensitivities. The two differ by RK4's own error: a few 1e-3 of the scale in the
    positions, up to 1e-2 in the accelerations and the force, where a step straddles the damper's
    switch of slope at dv = 0 (twice a period; within that step RK4 is first order)."""
    base = Scenario(duration=5.0, parameters={"sigma_dz": 0.005}, method="rk4", fixed_step=5e-4)
    names = ["m2", "c1", "k_rebound", "c3"]
    rk4 = simulate(base, sensitivities=names)
    plain = simulate(base)
    assert np.array_equal(rk4["z2"], plain["z2"]) and np.array_equal(rk4["F_sh"], plain["F_sh"])
    cvodes = simulate(Scenario(duration=5.0, parameters={"sigma_dz": 0.005}, rtol=1e-10, atol=1e-13),
                      sensitivities=names)  # fmt: skip
    for channel, tolerance in (("z2", 3e-3), ("dz", 3e-3), ("a2", 1e-2), ("F_sh", 1e-2)):
        a, b = rk4.sensitivities[channel], cvodes.sensitivities[channel]
        scale = np.max(np.abs(b), axis=0)
        assert np.all(np.max(np.abs(a - b), axis=0) < tolerance * scale), channel


def test_the_jacobian_at_an_effects_off_value_is_the_one_sided_derivative():
    """What a score test of a missing effect needs: the effect present at its off value (F_c = 0,
    on its lower bound: the base model exactly) and the Jacobian column of its parameter, which is
    not free. It equals the forward difference into the allowed side, and the residual at off is
    the base model's."""
    record = dyno_record({}, seed=6, duration=2.0)
    base = FitProblem([record], free=["k_rebound"])
    with_effect = FitProblem([record], free=["k_rebound"], effects=["coulomb_friction"])
    at_off = with_effect.evaluate({"F_c": 0.0}, wrt=["k_rebound", "F_c"])
    # the two problems weight by their own noise estimates (made at their start values): compare in N
    newtons = at_off.residual * with_effect.files[0].noise["F_sh"].sigma
    assert np.allclose(newtons, base.evaluate(wrt=()).residual * base.files[0].noise["F_sh"].sigma, atol=1e-9)
    h = 1e-3  # N; the residual is linear in F_c (the friction force is F_c times a shape)
    forward = (with_effect.evaluate({"F_c": h}, wrt=()).residual - at_off.residual) / h
    assert at_off.jacobian is not None
    column = at_off.jacobian[:, 1]
    assert np.max(np.abs(column - forward)) < 1e-3 * np.max(np.abs(forward))
