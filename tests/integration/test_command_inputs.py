"""Command inputs through the core: the input table's command columns, their defaults and checks.

The reference of the round trip is an independent path: CasADi's own CVODES integrator on the
symbolic model (not the generated C), fed on every input-table interval the same input the core
interpolates (the cubic Hermite zr with its exact derivative, the command column linear).
"""

import json

import casadi as ca
import numpy as np
import pytest
from shockheat import Scenario, simulate
from shockheat.cli import main
from shockheat.engine import CoreRequest, load_core_model, run
from shockheat.io import read_measurement
from shockheat.model import QuarterCar, effect_by_name
from shockheat.road import HarmonicRoad

ROAD = HarmonicRoad([0.3, 1.1], [0.004, 0.001], [0.0, 1.0])
#: A valve current switching between soft and hard every 0.1 s (a ramp of 20 ms between).
T_SIGNAL = np.array([0.0, 0.1, 0.12, 0.2, 0.22, 0.3, 0.32, 1.0])
I_SIGNAL = np.array([0.2, 0.2, 1.6, 1.6, 0.4, 0.4, 1.2, 1.2])


def _scenario(duration=0.5, parameters=None, **kwargs):
    return Scenario(speed=10.0, duration=duration, road=ROAD, effects=("semi_active_damper",), rtol=1e-10,
                    atol=1e-12, parameters={"sigma_dz": 0.004, **(parameters or {})}, **kwargs)  # fmt: skip


def _casadi_reference(model, table, command, p, x0, t_out):
    """States and outputs at t_out (nodes of the table) by CasADi's CVODES on the symbolic model,
    one integration per table interval with the core's interpolants of that interval."""
    s = model.symbolic()
    tau, t_i = ca.SX.sym("tau"), ca.SX.sym("t_i")
    y0, y1, v0, v1, c0, c1 = (ca.SX.sym(n) for n in ("y0", "y1", "v0", "v1", "c0", "c1"))
    h = table.dt
    r = tau / h
    m0, m1 = v0 * h, v1 * h
    zr = (2 * r**3 - 3 * r**2 + 1) * y0 + (r**3 - 2 * r**2 + r) * m0 + (-2 * r**3 + 3 * r**2) * y1 + (r**3 - r**2) * m1
    u = ca.vertcat(zr, ca.jacobian(zr, tau), c0 + r * (c1 - c0))
    rhs = ca.substitute(s.rhs, ca.vertcat(s.u, s.t), ca.vertcat(u, t_i + tau))
    q = ca.vertcat(s.p, y0, y1, v0, v1, c0, c1, t_i)
    step = ca.integrator("step", "cvodes", {"x": s.x, "t": tau, "p": q, "ode": rhs}, 0.0, h,
                         {"abstol": 1e-13, "reltol": 1e-12})  # fmt: skip
    outputs = ca.Function("y", [s.x, s.u, s.p], [s.y])
    n_last = int(round(t_out[-1] / h))
    x, xs, ys = np.asarray(x0, dtype=float), [], []
    every = int(round((t_out[1] - t_out[0]) / h))
    for i in range(n_last + 1):
        if i % every == 0:
            xs.append(x.copy())
            ys.append(np.asarray(outputs(x, [table.zr[i], table.zr_dot[i], command[i]], p)).ravel())
        if i < n_last:
            args = np.r_[p, table.zr[i], table.zr[i + 1], table.zr_dot[i], table.zr_dot[i + 1], command[i],
                         command[i + 1], i * h]  # fmt: skip
            x = np.asarray(step(x0=x, p=args)["xf"]).ravel()
    return np.array(xs), np.array(ys)


def test_a_model_with_an_input_runs_in_the_core_as_in_casadis_integrator():
    scenario = _scenario(signals={"I_valve": (T_SIGNAL, I_SIGNAL)})
    result = simulate(scenario)
    model = scenario.model()
    p = scenario.parameter_vector(model)
    table = scenario.road_table()
    command = np.interp(table.t, T_SIGNAL, I_SIGNAL)
    x0 = model.rest_point(p)
    x0[:2] += table.zr[0]
    _, y = _casadi_reference(model, table, command, p, x0, result.t)
    for j, name in enumerate(model.output_names):
        scale = max(np.max(np.abs(y[:, j])), 1e-12)
        np.testing.assert_allclose(result[name], y[:, j], rtol=0, atol=1e-6 * scale, err_msg=name)
    # the command reached the model: the output channel is the signal at the output times
    np.testing.assert_allclose(result["I_valve"], np.interp(result.t, T_SIGNAL, I_SIGNAL), rtol=0, atol=1e-15)
    assert np.ptp(result["i_eff"]) > 1.0  # and the valve followed it


def test_without_a_signal_the_input_runs_at_its_declared_default():
    default = effect_by_name("semi_active_damper").inputs[0].default
    implicit = simulate(_scenario())
    explicit = simulate(_scenario(signals={"I_valve": ([0.0, 1.0], [default, default])}))
    np.testing.assert_array_equal(implicit["I_valve"], default)
    for name, values in implicit.channels.items():  # the core's default and a constant column: same bits
        np.testing.assert_array_equal(explicit[name], values, err_msg=name)


def test_the_core_reads_nu_and_the_input_names_from_the_model():
    handle = load_core_model(QuarterCar(effects=[effect_by_name("semi_active_damper")]))
    default = effect_by_name("semi_active_damper").inputs[0].default
    assert handle.nu == 3 and list(handle.input_names) == ["zr", "zr_dot", "I_valve"]
    assert list(handle.default_inputs) == [0.0, 0.0, default]
    assert json.loads(handle.manifest)["nu"] == 3
    base = load_core_model(QuarterCar())
    assert base.nu == 2 and list(base.default_inputs) == [0.0, 0.0]


def _request(model, columns):
    p = model.default_parameters()
    t = np.linspace(0.0, 0.1, 11)
    return CoreRequest(p=p, x0=model.rest_point(p), t_out=t, road_t0=0.0, road_dt=0.01, road_zr=np.zeros(11),
                       road_zr_dot=np.zeros(11), road_inputs=columns)  # fmt: skip


@pytest.mark.parametrize(
    ("effects", "columns", "message"),
    [
        ((), np.zeros((1, 11)), r"road_inputs has 1 column\(s\); model .* has 0 command input"),
        (("semi_active_damper",), np.zeros((2, 11)), r"has 1 command input\(s\) \(I_valve\)"),
        (("semi_active_damper",), np.zeros((1, 7)), r"road_inputs\[0\] has 7 values but road_zr has 11"),
        (("semi_active_damper",), np.full((1, 11), np.nan), r"road_inputs\[0\]\[0\] is not finite"),
        (("semi_active_damper",), np.zeros(11), "must be 2-D"),
    ],
)
def test_the_core_refuses_command_columns_that_do_not_fit(effects, columns, message):
    model = QuarterCar(effects=[effect_by_name(e) for e in effects])
    with pytest.raises(ValueError, match=message):
        run(load_core_model(model), [_request(model, columns)])


def test_sensitivities_of_a_model_with_an_input_match_central_differences():
    """CVODES sensitivities (w.r.t. parameters; the command enters like zr) against central
    differences of two runs, on the channels each parameter moves."""
    scenario = _scenario(duration=0.4, signals={"I_valve": (T_SIGNAL, I_SIGNAL)})
    result = simulate(scenario, sensitivities=["c_valve", "tau_valve"])
    values = dict(zip(scenario.model().parameter_names, scenario.parameter_vector()))
    for name, h, channels in (("c_valve", 1.0, ("dz", "A")), ("tau_valve", 1e-5, ("i_eff", "dz", "A"))):
        hi, lo = (
            simulate(_scenario(duration=0.4, signals=scenario.signals, parameters={name: v}))
            for v in (values[name] + h, values[name] - h)
        )
        k = result.sensitivity_parameters.index(name)
        for channel in channels:
            fd = (hi[channel] - lo[channel]) / (2 * h)
            scale = np.max(np.abs(fd))
            assert scale > 0, f"{channel} does not move with {name}"
            np.testing.assert_allclose(result.sensitivities[channel][:, k], fd, rtol=0, atol=1e-4 * scale,
                                       err_msg=f"{channel} by {name}")  # fmt: skip


def test_simulate_reads_a_signal_file_from_the_command_line(tmp_path, capsys):
    signal = tmp_path / "valve.csv"
    rows = "\n".join(f"{t:.3f},{i * 1000:.1f}" for t, i in zip(T_SIGNAL, I_SIGNAL))
    signal.write_text("t [s],I_valve [mA]\n" + rows + "\n")
    out = tmp_path / "run.csv"
    status = main(["simulate", "--effect", "semi_active_damper", "--signal", f"I_valve={signal}", "--duration", "0.5",
                   "--out", str(out)])  # fmt: skip
    assert status == 0
    measured = read_measurement(out)
    np.testing.assert_allclose(measured["I_valve"], np.interp(measured.t, T_SIGNAL, I_SIGNAL), rtol=1e-6, atol=1e-9)
    assert measured.metadata["signals"] == [f"I_valve={signal}"]


def test_a_signal_the_model_does_not_read_is_a_clear_error_on_the_command_line(tmp_path, capsys):
    signal = tmp_path / "valve.csv"
    signal.write_text("t [s],I_valve [A]\n0,0.5\n1,0.5\n")
    status = main(["simulate", "--signal", f"I_valve={signal}", "--duration", "0.5"])
    assert status == 2
    assert "no effect of the model reads a signal 'I_valve'" in capsys.readouterr().err


def test_the_input_table_interpolates_a_command_linearly_and_the_road_by_hermite():
    from shockheat.engine import core_module

    table = core_module().RoadTable(0.0, 0.5, [0.0, 1.0, 0.0], [0.0, 0.0, 0.0], [[1.0, 3.0, 2.0]])
    u = table.evaluate(np.array([0.25, 0.5, 0.875]))
    assert table.n_commands == 1 and u.shape == (3, 3)
    np.testing.assert_allclose(u[:, 2], [2.0, 3.0, 2.25], rtol=1e-15)  # the straight lines between nodes
    # the road column: the cubic Hermite with zero slopes, 3 s^2 - 2 s^3 at s = 1/2 of the first interval
    assert u[0, 0] == pytest.approx(0.5, rel=1e-15) and u[1, 0] == 1.0


def test_a_changed_input_default_is_another_model_for_the_cache():
    """The core runs a request without command columns at the manifest's defaults: a default
    changed in Python (same equations) must not be served by a library compiled with the old one."""
    from shockheat.codegen import content_hash
    from shockheat.model.effects import SemiActiveDamper
    from shockheat.model.quantities import Quantity

    class NominalHigher(SemiActiveDamper):  # the same equations, another nominal current
        inputs = (Quantity("I_valve", "A", "command current of the damper valve", 0.9, 0.0, 3.0),)

    a, b = QuarterCar(effects=[SemiActiveDamper()]), QuarterCar(effects=[NominalHigher()])
    assert content_hash(a) != content_hash(b)
    assert list(load_core_model(b).default_inputs) == [0.0, 0.0, 0.9]


def test_a_signal_that_ends_before_a_later_segment_is_refused_before_the_run(tmp_path):
    from shockheat.errors import InputError
    from shockheat.simulation import simulate_to_file

    short = _scenario(duration=2.0, segment_duration=0.5, signals={"I_valve": ([0.0, 1.0], [0.5, 0.5])})
    out = tmp_path / "run.csv"
    with pytest.raises(InputError, match=r"covers \[0, 1\] s but the run needs \[0, 2\] s"):
        simulate_to_file(short, out)
    assert not out.exists()
