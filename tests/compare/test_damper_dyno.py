"""The damper-dyno model: the quarter car's damper force by an independent path, run by the core."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from shockheat.codegen import identifier
from shockheat.engine import CoreRequest, load_core_model, run
from shockheat.model import QuarterCar, effect_by_name
from shockheat.model.damper_dyno import DamperDyno, DynoEffectError


@pytest.mark.parametrize("effects", [(), ("coulomb_friction",), ("coulomb_friction", "damper_temperature")])
def test_dyno_force_is_the_quarter_cars_damper_force(effects):
    """F_sh of the dyno at (dz, dv) equals F_sh of the quarter car in a state with z2 - z1 = dz,
    v2 - v1 = dv (the quarter car's own assembly, evaluated symbolically)."""
    car = QuarterCar(effects=[effect_by_name(e) for e in effects])
    dyno = DamperDyno(car.damper, [effect_by_name(e) for e in effects])
    s_car, s_dyno = car.symbolic(), dyno.symbolic()
    f_car = ca.Function("car", [s_car.x, s_car.u, s_car.p], [s_car.output("F_sh")])
    f_dyno = ca.Function("dyno", [s_dyno.x, s_dyno.u, s_dyno.p], [s_dyno.output("F_sh")])
    p_car = car.default_parameters()
    values = dict(zip(car.parameter_names, p_car))
    p_dyno = np.array([values[n] for n in dyno.parameter_names])
    rng = np.random.default_rng(0)
    for dz, dv in rng.normal(0.0, [0.02, 0.3], size=(20, 2)):
        x = np.zeros(len(car.states))
        x[car.state_names.index("z2")], x[car.state_names.index("v2")] = dz, dv
        xd = dyno.initial_state(p_dyno)
        if "T_sh" in car.state_names:
            x[car.state_names.index("T_sh")] = xd[dyno.state_names.index("T_sh")] = 310.0
        assert float(f_dyno(xd, [dz, dv], p_dyno)) == pytest.approx(float(f_car(x, [0.0, 0.0], p_car)), rel=1e-12)


def test_dyno_runs_on_the_core_and_its_work_is_the_integral_of_the_power():
    """A = ∫ F_sh dv dt (eq. 7): the quadrature against the trapezoidal rule of the output power."""
    dyno = DamperDyno(effects=[effect_by_name("coulomb_friction")])
    assert identifier(dyno).startswith("dyno_")
    p = dyno.default_parameters()
    dt = 1e-3
    t = np.arange(0.0, 2.0, dt)
    dz, dv = 0.02 * np.sin(2 * np.pi * 1.5 * t), 0.02 * 2 * np.pi * 1.5 * np.cos(2 * np.pi * 1.5 * t)
    request = CoreRequest(p=p, x0=dyno.initial_state(p), t_out=t[:-1], road_t0=0.0, road_dt=dt, road_zr=dz,
                          road_zr_dot=dv, max_step=dt)  # fmt: skip
    y = np.asarray(run(load_core_model(dyno), [request])[0]["y"])
    names = dyno.output_names
    power, work = y[:, names.index("P")], y[:, names.index("A")]
    trapezoid = np.concatenate([[0.0], np.cumsum((power[1:] + power[:-1]) / 2 * dt)])
    assert work[-1] > 0  # a damper dissipates
    assert np.max(np.abs(work - trapezoid)) < 1e-3 * work[-1]
    assert np.allclose(y[:, names.index("dz")], dz[:-1]) and np.allclose(y[:, names.index("dv")], dv[:-1])


def test_an_effect_on_the_tyre_is_refused_by_name():
    with pytest.raises(DynoEffectError, match="tyre_damping"):
        DamperDyno(effects=[effect_by_name("tyre_damping")])
