"""The C++ core (shockheat._core) against the contract of cpp/README.md, on the toy models of
cpp/tests/toy_model_generator.py only (no physics of the paper here). The toy models are compiled
at test time and loaded like a run-time model; the product extension holds none of them."""

from __future__ import annotations

import importlib.util
import json
import math
import pathlib
import pickle
import re

import numpy as np
import pytest
from shockheat import _core

REPO = pathlib.Path(__file__).resolve().parents[2]
TOY_GENERATOR = REPO / "cpp" / "tests" / "toy_model_generator.py"
P_OSC = [250.0, 20000.0, 1500.0]  # m [kg], k [N/m], c [N s/m]
P_STOP = [250.0, 20000.0, 500.0, 2.0e5, 3000.0, 0.004]  # m, k, c, k_s, c_s, gap


def _toy_generator():
    spec = importlib.util.spec_from_file_location("toy_model_generator", TOY_GENERATOR)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


toy = _toy_generator()
TOY_MODEL_NAMES = [model()[1]["name"] for model in toy.MODELS]


@pytest.fixture(scope="session")
def toy_library(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    """The toy models generated and compiled once per session into a temporary directory."""
    try:
        return toy.build_library(tmp_path_factory.mktemp("toy_models"))
    except RuntimeError as err:
        if "no C compiler" in str(err):
            pytest.skip(str(err))
        raise


@pytest.fixture(scope="session")
def osc(toy_library: pathlib.Path) -> _core.Model:
    return _core.load_model(str(toy_library), "toy_oscillator")


@pytest.fixture(scope="session")
def stop(toy_library: pathlib.Path) -> _core.Model:
    return _core.load_model(str(toy_library), "toy_stop")


def multisine_road(t_end: float = 3.0, dt: float = 1e-3, amplitude: float = 0.01, seed: int = 3):
    """Sum of sines tabulated with exact slopes: zr [m], zr_dot [m/s] at 0, dt, ..., t_end."""
    rng = np.random.default_rng(seed)
    f = np.array([0.7, 1.3, 2.1, 3.4, 5.5, 8.9])
    a = amplitude / np.arange(1, f.size + 1)
    phi = rng.uniform(0, 2 * np.pi, f.size)
    t = np.arange(0.0, t_end + 0.5 * dt, dt)
    w = 2 * np.pi * f
    zr = (a * np.sin(np.outer(t, w) + phi)).sum(axis=1)
    zr_dot = (a * w * np.cos(np.outer(t, w) + phi)).sum(axis=1)
    return {"road_t0": 0.0, "road_dt": dt, "road_zr": zr, "road_zr_dot": zr_dot}


def osc_request(**overrides: object) -> dict:
    request = {
        "p": P_OSC,
        "x0": [0.0, 0.0, 0.0],
        "t_out": np.linspace(0.0, 2.9, 291),
        **multisine_road(),
    }
    request.update(overrides)
    return request


# ---- models and manifests --------------------------------------------------------------------


def test_toy_models_load_with_sizes_and_manifest(osc: _core.Model, stop: _core.Model) -> None:
    assert (osc.name, osc.nx, osc.nu, osc.np, osc.ny, osc.ng) == ("toy_oscillator", 3, 2, 3, 4, 0)
    assert (stop.nx, stop.np, stop.ny, stop.ng) == (2, 6, 2, 1)
    manifest = json.loads(osc.manifest)
    assert [s["name"] for s in manifest["states"]] == osc.state_names == ["z", "v", "W"]
    assert osc.output_names == ["F_d", "P", "dz", "E"]
    assert stop.switch_names == ["stop_contact"]
    assert len(manifest["hash"]) == 64


def test_evaluate_is_column_major_contract(osc: _core.Model) -> None:
    x, u = [0.01, -0.2, 0.0], [0.002, 0.1]
    jac = osc.evaluate("jac_x", 0.0, x, u, P_OSC)
    m, k, c = P_OSC
    assert jac.shape == (3, 3)
    np.testing.assert_allclose(jac[1], [-k / m, -c / m, 0.0])
    np.testing.assert_allclose(jac[0], [0.0, 1.0, 0.0])
    assert osc.evaluate("switches", 0.0, x, u, P_OSC).shape == (0, 1)


def test_the_product_extension_holds_no_toy_model() -> None:
    # The toy models are test fixtures: compiled at test time, never into shockheat._core.
    assert set(_core.builtin_model_names()).isdisjoint(TOY_MODEL_NAMES)
    with pytest.raises(_core.ModelError, match="no built-in model 'toy_oscillator'"):
        _core.builtin_model("toy_oscillator")


# ---- numerics ----------------------------------------------------------------------------------


def test_rk4_agrees_with_cvodes(osc: _core.Model) -> None:
    ref = _core.simulate(osc, osc_request(rtol=1e-11, atol=1e-13))
    rk4 = _core.simulate(osc, osc_request(method="rk4", fixed_step=1e-3))
    assert rk4["stats"]["steps"] == 2900
    scale_x = np.abs(ref["x"]).max(axis=0)
    scale_y = np.abs(ref["y"]).max(axis=0)
    assert np.all(np.abs(rk4["x"] - ref["x"]).max(axis=0) < 1e-6 * scale_x)
    assert np.all(np.abs(rk4["y"] - ref["y"]).max(axis=0) < 1e-5 * scale_y)


def test_both_integrators_pass_the_time_to_the_model(toy_library: pathlib.Path) -> None:
    # ds/dt = a t: s(t) = s0 + a (t^2 - t0^2) / 2. RK4 (Simpson's rule for an integrand linear in
    # t) and its cubic Hermite output are exact for it; CVODES is held to its tolerance.
    clock = _core.load_model(str(toy_library), "toy_clock")
    a, s0, t0 = 0.8, 0.1, 0.5
    t_out = np.linspace(t0, 2.9, 37)  # off the RK4 step grid
    exact = s0 + a * (t_out**2 - t0**2) / 2
    for method, tol in (("rk4", 1e-12), ("cvodes", 1e-6)):
        res = _core.simulate(
            clock, p=[a], x0=[s0], t0=t0, t_out=t_out, method=method, fixed_step=0.01, **multisine_road()
        )
        np.testing.assert_allclose(res["x"][:, 0], exact, rtol=tol, atol=tol * exact.max())
        np.testing.assert_allclose(res["y"][:, 0], a * t_out, rtol=1e-14)


def test_rk4_dense_output_between_steps(osc: _core.Model) -> None:
    # Output times off the step grid (h = 1 ms, outputs every 0.7 ms): Hermite dense output.
    t_out = np.arange(0.0, 2.5, 7e-4)
    ref = _core.simulate(osc, osc_request(t_out=t_out, rtol=1e-11, atol=1e-13))
    rk4 = _core.simulate(osc, osc_request(t_out=t_out, method="rk4", fixed_step=1e-3))
    scale = np.abs(ref["x"]).max(axis=0)
    assert np.all(np.abs(rk4["x"] - ref["x"]).max(axis=0) < 1e-6 * scale)


def test_sensitivities_match_central_differences(osc: _core.Model) -> None:
    tight = {"rtol": 1e-11, "atol": 1e-14}
    res = _core.simulate(osc, osc_request(sens_params=[0, 1, 2], **tight))
    assert res["sens"].shape == (291, 4, 3)
    for k, pk in enumerate(P_OSC):
        h = 1e-5 * pk
        plus, minus = list(P_OSC), list(P_OSC)
        plus[k] += h
        minus[k] -= h
        yp = _core.simulate(osc, osc_request(p=plus, **tight))["y"]
        ym = _core.simulate(osc, osc_request(p=minus, **tight))["y"]
        fd = (yp - ym) / (2 * h)
        scale = np.abs(fd).max(axis=0) + 1e-300
        err = np.abs(res["sens"][:, :, k] - fd).max(axis=0) / scale
        assert np.all(err < 1e-4), (k, err)


def test_sensitivity_subset_and_order(osc: _core.Model) -> None:
    # Different sensitivity sets take different steps: equal to the tolerance, not bit-for-bit.
    tight = {"rtol": 1e-10, "atol": 1e-13}
    full = _core.simulate(osc, osc_request(sens_params=[0, 1, 2], **tight))["sens"]
    sub = _core.simulate(osc, osc_request(sens_params=[2, 0], **tight))["sens"]
    for j, k in ((0, 2), (1, 0)):
        scale = np.abs(full[:, :, k]).max(axis=0)
        assert np.all(np.abs(sub[:, :, j] - full[:, :, k]).max(axis=0) < 1e-6 * scale)


def test_roots_restart_at_the_stop(stop: _core.Model) -> None:
    from scipy.integrate import solve_ivp

    road = multisine_road(amplitude=0.02)
    t_out = np.linspace(0.0, 2.9, 59)
    res = _core.simulate(stop, p=P_STOP, x0=[0.0, 0.0], t_out=t_out, rtol=1e-10, atol=1e-12, **road)
    assert res["stats"]["roots"] > 2
    assert res["stats"]["roots"] == res["stats"]["roots_stop_contact"]

    # Reference: scipy, integrating each smooth piece separately, the road from the same table.
    table = _core.RoadTable(road["road_t0"], road["road_dt"], road["road_zr"], road["road_zr_dot"])
    m, k, c, k_s, c_s, gap = P_STOP

    def piece(engaged: bool):
        def f(t, x):
            zr, zr_dot = table.evaluate([t])[0]
            dz, dv = x[0] - zr, x[1] - zr_dot
            f_stop = k_s * (dz - gap) + c_s * dv if engaged else 0.0
            return [x[1], (-k * dz - c * dv - f_stop) / m]

        def g(t, x):
            return x[0] - table.evaluate([t])[0][0] - gap

        g.terminal = True
        g.direction = -1.0 if engaged else 1.0
        return f, g

    t, x, engaged, ref = 0.0, np.array([0.0, 0.0]), False, []
    while t < t_out[-1]:
        f, g = piece(engaged)
        sol = solve_ivp(f, (t, t_out[-1]), x, method="DOP853", rtol=1e-11, atol=1e-13, events=g, dense_output=True)
        t_next = sol.t[-1]
        mask = (t_out >= t) & (t_out <= t_next)
        ref += [(ti, sol.sol(ti)) for ti in t_out[mask] if not ref or ti > ref[-1][0]]
        t, x, engaged = t_next, sol.y[:, -1], not engaged
    ref_x = np.array([xi for _, xi in ref])
    np.testing.assert_allclose(res["x"], ref_x, rtol=0, atol=1e-7 * np.abs(ref_x).max())


def test_road_table_hermite_is_exact_for_cubics() -> None:
    c = np.array([0.3, -1.2, 0.7, 0.25])  # zr = c0 + c1 t + c2 t^2 + c3 t^3

    def zr(t):
        return c[0] + c[1] * t + c[2] * t**2 + c[3] * t**3

    def zr_dot(t):
        return c[1] + 2 * c[2] * t + 3 * c[3] * t**2

    t0, dt, n = -0.5, 0.37, 12
    nodes = t0 + dt * np.arange(n)
    table = _core.RoadTable(t0, dt, zr(nodes), zr_dot(nodes))
    assert table.t_end == pytest.approx(t0 + (n - 1) * dt)
    t = np.concatenate([np.random.default_rng(0).uniform(t0, table.t_end, 500), nodes])
    u = table.evaluate(t)
    np.testing.assert_allclose(u[:, 0], zr(t), rtol=0, atol=1e-12)
    np.testing.assert_allclose(u[:, 1], zr_dot(t), rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match=r"t = 4\.1.*outside its range"):
        table.evaluate([4.1])


def test_outputs_at_t0_and_repeated_times(osc: _core.Model) -> None:
    t_out = np.array([0.0, 0.0, 0.5, 0.5, 1.0])
    for method in ("cvodes", "rk4"):
        res = _core.simulate(osc, osc_request(t_out=t_out, method=method, x0=[0.01, 0.0, 0.0]))
        np.testing.assert_array_equal(res["t"], t_out)
        np.testing.assert_array_equal(res["x"][0], [0.01, 0.0, 0.0])
        np.testing.assert_array_equal(res["x"][0], res["x"][1])
        np.testing.assert_array_equal(res["x"][2], res["x"][3])


# ---- batches -----------------------------------------------------------------------------------


def test_batch_equals_single_runs_bit_for_bit(osc: _core.Model) -> None:
    requests = [osc_request(p=[250.0, 20000.0 * (1 + 0.1 * i), 1500.0], sens_params=[1, 2]) for i in range(5)]
    requests += [osc_request(p=[250.0, 20000.0, 1000.0 + 200 * i], method="rk4") for i in range(4)]
    single = [_core.simulate(osc, r) for r in requests]
    for n_threads in (1, 2):
        batch = _core.simulate_batch(osc, requests, n_threads=n_threads)
        assert len(batch) == len(requests)
        for a, b in zip(single, batch):
            for key in ("t", "x", "y"):
                np.testing.assert_array_equal(a[key], b[key])
            assert ("sens" in a) == ("sens" in b)
            if "sens" in a:
                np.testing.assert_array_equal(a["sens"], b["sens"])
            assert a["stats"]["steps"] == b["stats"]["steps"]


def test_batch_error_names_the_request(osc: _core.Model) -> None:
    requests = [osc_request(), osc_request(max_steps=5), osc_request()]
    with pytest.raises(_core.SolverError, match=r"request 1: CVode failed at t = .* CV_TOO_MUCH_WORK"):
        _core.simulate_batch(osc, requests, n_threads=2)
    with pytest.raises(ValueError, match=r"request 2: .*x0"):
        _core.simulate_batch(osc, [osc_request(), osc_request(), osc_request(x0=[0.0])])


# ---- errors ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("overrides", "pattern"),
    [
        ({"p": [1.0, 2.0]}, r"^p has 2 values; the model needs 3"),
        ({"x0": [0.0] * 4}, r"^x0 has 4 values; the model needs 3"),
        ({"p": [250.0, float("nan"), 1500.0]}, r"p\[1\] \(k\) is not finite"),
        ({"x0": [0.0, float("inf"), 0.0]}, r"x0\[1\] \(v\) is not finite"),
        ({"t_out": [0.0, 5.0]}, r"road table covers \[0, 3\] s but the simulation needs \[0, 5\] s"),
        ({"t0": -1.0}, r"road table covers"),
        ({"t_out": [1.0, 0.5]}, r"t_out is not sorted"),
        ({"t_out": []}, r"t_out is empty"),
        ({"t0": 1.0, "t_out": [0.5, 1.5]}, r"t_out\[0\] = 0.5 s is before t0 = 1 s"),
        ({"road_zr_dot": [0.0, 1.0]}, r"road_zr_dot has 2 values but road_zr has"),
        ({"road_dt": -1e-3}, r"road_dt must be finite and > 0"),
        ({"rtol": 0.0}, r"rtol must be finite and > 0"),
        ({"method": "euler"}, r"method must be 'cvodes' or 'rk4'"),
        ({"sens_params": [3]}, r"sens_params\[0\] = 3 is not a parameter index"),
        ({"rtoll": 1e-6}, r"unknown request key 'rtoll'"),
        ({"p": [[1.0, 2.0, 3.0]]}, r"p must be 1-D"),
        ({"p": "abc"}, r"p must be a 1-D array of numbers"),
        ({"method": "rk4", "fixed_step": 0.0}, r"fixed_step must be finite and > 0"),
        ({"max_steps_per_second": 0.0}, r"max_steps_per_second must be finite and > 0"),
        ({"max_steps": 0}, r"max_steps must be a positive integer"),
        ({"max_steps": 2.5}, r"max_steps must be a positive integer"),
    ],
)
def test_bad_requests_raise_value_error_naming_the_argument(osc: _core.Model, overrides: dict, pattern: str) -> None:
    with pytest.raises(ValueError, match=pattern):
        _core.simulate(osc, osc_request(**overrides))


def test_missing_key(osc: _core.Model) -> None:
    request = osc_request()
    del request["road_zr"]
    with pytest.raises(ValueError, match="missing request key 'road_zr'"):
        _core.simulate(osc, request)


def _time_in_message(err: _core.SolverError) -> float:
    match = re.search(r"failed at t = ([0-9.e+-]+) s", str(err))
    assert match is not None, str(err)
    return float(match.group(1))


def test_diverging_model_raises_solver_error_with_flag_and_time(osc: _core.Model) -> None:
    diverging = osc_request(p=[1.0, 0.0, -1.0e4])  # negative damping: x grows like exp(1e4 t)
    with pytest.raises(_core.SolverError, match=r"CVode failed at t = [0-9.e-]+ s: CV_\w+") as cvodes:
        _core.simulate(osc, diverging)
    assert cvodes.value.flag.startswith("CV_") and cvodes.value.flag in str(cvodes.value)
    with pytest.raises(_core.SolverError, match=r"RK4 failed at t = [0-9.e-]+ s: the state became non-finite") as rk4:
        _core.simulate(osc, {**diverging, "method": "rk4"})
    assert rk4.value.flag == "nonfinite"
    # The work W ~ |v - zr_dot|^2 grows like exp(2e4 t) from |v - zr_dot| >= 1e-6 m/s and overflows
    # a double (1.8e308 = exp(709.8)) before t = (709.8 + ln 2e12) / 2e4 s = 0.038 s. RK4 at
    # h = 1 ms grows by R(h lambda = 10)^2 = 644.3^2 per step instead: overflow within
    # (709.8 + ln 2e12) / (2 ln 644.3) = 57.1 steps, t <= 0.058 s.
    for err, bound in ((cvodes.value, 0.038), (rk4.value, 0.058)):
        assert err.t == pytest.approx(_time_in_message(err), rel=1e-6)
        assert 0.0 < err.t < bound


def test_too_few_steps_raises_too_much_work(osc: _core.Model) -> None:
    with pytest.raises(_core.SolverError, match=r"CVode failed at t = [0-9.e-]+ s: CV_TOO_MUCH_WORK") as err:
        _core.simulate(osc, osc_request(max_steps=20))
    assert err.value.flag == "CV_TOO_MUCH_WORK"
    assert err.value.t == pytest.approx(_time_in_message(err.value), rel=1e-6)
    # 20 steps from t0 = 0 cannot reach the last output at 2.9 s.
    assert 0.0 < err.value.t < 2.9


def drive(t_end: float, **overrides: object) -> dict:
    """An osc_request over [0, t_end] s with outputs every 10 ms."""
    return osc_request(t_out=np.linspace(0.0, t_end, int(round(100 * t_end)) + 1), **multisine_road(t_end), **overrides)


def test_step_budget_scales_with_the_simulated_time(osc: _core.Model) -> None:
    short = _core.simulate(osc, drive(3.0))
    budget = int(1.5 * short["stats"]["steps"])  # the 3 s run's steps with a 50 % margin
    # As a cap of the whole run, a short run's budget stops a ten times longer run early ...
    with pytest.raises(_core.SolverError, match=rf"\({budget} steps for the whole run: max_steps\)") as err:
        _core.simulate(osc, drive(30.0, max_steps=budget))
    assert err.value.flag == "CV_TOO_MUCH_WORK" and err.value.t < 30.0
    # ... the same budget per simulated second carries it to the end, and the budget does not
    # change the steps CVODES takes.
    long = _core.simulate(osc, drive(30.0, max_steps_per_second=budget / 3.0))
    default = _core.simulate(osc, drive(30.0))  # default: 20000 steps per simulated second
    np.testing.assert_array_equal(long["x"], default["x"])
    assert long["stats"]["steps"] <= 10 * budget
    # The budget is ceil(max_steps_per_second * duration): one step short of the steps taken fails,
    # exactly the steps taken suffice.
    needed = default["stats"]["steps"]
    with pytest.raises(_core.SolverError, match=r"max_steps_per_second = [0-9.e+-]+ 1/s") as err:
        _core.simulate(osc, drive(30.0, max_steps_per_second=(needed - 1.5) / 30.0))
    assert err.value.flag == "CV_TOO_MUCH_WORK"
    assert _core.simulate(osc, drive(30.0, max_steps_per_second=needed / 30.0))["stats"]["steps"] == needed


def test_solver_error_attributes_survive_batches_and_pickling(osc: _core.Model) -> None:
    with pytest.raises(_core.SolverError, match="request 1: ") as err:
        _core.simulate_batch(osc, [osc_request(), osc_request(max_steps=20)], n_threads=2)
    assert err.value.flag == "CV_TOO_MUCH_WORK"
    assert err.value.t == pytest.approx(_time_in_message(err.value), rel=1e-6)
    copy = pickle.loads(pickle.dumps(err.value))
    assert (type(copy), str(copy), copy.t, copy.flag) == (
        _core.SolverError,
        str(err.value),
        err.value.t,
        err.value.flag,
    )
    plain = _core.SolverError("raised by a caller")
    assert math.isnan(plain.t) and plain.flag == ""


def test_rk4_refuses_switches(stop: _core.Model) -> None:
    with pytest.raises(ValueError, match="does not locate discontinuities; use method='cvodes'"):
        _core.simulate(stop, p=P_STOP, x0=[0.0, 0.0], t_out=[0.0, 1.0], method="rk4", **multisine_road())


def test_load_model_errors_name_library_and_symbol(toy_library: pathlib.Path, tmp_path) -> None:
    missing = tmp_path / "nope.so"
    with pytest.raises(_core.ModelError, match=rf"'{missing}' not found .*'toy_oscillator'"):
        _core.load_model(str(missing), "toy_oscillator")
    with pytest.raises(_core.ModelError, match=rf"'qc_missing_rhs_sparsity_in' not found in library '{toy_library}'"):
        _core.load_model(str(toy_library), "qc_missing")
    not_a_library = tmp_path / "junk.so"
    not_a_library.write_text("not ELF")
    with pytest.raises(_core.ModelError, match="cannot load model library"):
        _core.load_model(str(not_a_library), "toy_oscillator")
    with pytest.raises(_core.ModelError, match="no built-in model 'qc_nope'"):
        _core.builtin_model("qc_nope")


def test_solver_error_is_a_runtime_error() -> None:
    assert issubclass(_core.SolverError, RuntimeError)
    assert issubclass(_core.ModelError, RuntimeError)


def test_outputs_up_to_the_end_of_the_road(osc: _core.Model) -> None:
    road = multisine_road()
    t_end = road["road_dt"] * (len(road["road_zr"]) - 1)
    for last in (t_end, t_end + 1e-14):  # the second: rounding of a caller's grid
        for method in ("cvodes", "rk4"):
            res = _core.simulate(osc, osc_request(t_out=[0.0, 1.0, last], method=method))
            assert np.all(np.isfinite(res["x"]))


def test_sensitivities_refuse_to_cross_a_discontinuity(stop: _core.Model) -> None:
    road = multisine_road(amplitude=0.02)
    request = {"p": P_STOP, "x0": [0.0, 0.0], "t_out": np.linspace(0.0, 2.9, 30), **road}
    with pytest.raises(_core.SolverError, match=r"switch 'stop_contact' crossed zero at t = .*sens"):
        _core.simulate(stop, request, sens_params=[1])
    far = {**request, "p": [*P_STOP[:5], 1.0]}  # gap of 1 m: never reached
    res = _core.simulate(stop, far, sens_params=[1])
    assert res["stats"]["roots"] == 0 and res["sens"].shape == (30, 2, 1)
