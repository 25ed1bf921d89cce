"""Three independent paths agree: the C++ core (CVODES and RK4), CasADi's own CVODES integrator
on the same symbolic model, and scipy's Radau on an independent NumPy transcription of the
paper's equations (tests/oracle_numpy.py), which builds its parameters from the TOML file and
Table 2 and finds its rest point by its own code.

The grid: both shipped sets new and at 200 000 km (Table 2 degradation), and the consistent set
written with its damper in cm/s (coefficients divided by 100 here, so the same damper), new and
at 200 000 km. The literal set is not run in cm/s: it diverges there (README).
"""

import re
from dataclasses import replace
from importlib import resources

import casadi as ca
import numpy as np
import pytest
from oracle_numpy import PaperQuarterCar, harmonic_road, oracle_parameters
from scipy.integrate import solve_ivp
from shockheat import Scenario, simulate
from shockheat.road import HarmonicRoad

# A road of five harmonics between 0.5 and 12 Hz at 10 m/s, amplitudes 0.3-1 mm.
N = np.array([0.05, 0.13, 0.31, 0.62, 1.2])  # cycles/m
AMPLITUDES = np.array([1.0e-3, 0.8e-3, 0.5e-3, 0.4e-3, 0.3e-3])  # m
PHASES = np.array([0.3, 1.9, 4.0, 2.2, 5.5])  # rad
SPEED, DURATION, SIGMA_DZ = 10.0, 2.0, 0.004


def shipped_set_file(name: str):
    return resources.files("shockheat.parameters") / "sets" / f"{name}.toml"


def consistent_set_in_cm_per_s(folder):
    """The consistent set's TOML with ``velocity_unit = "cm/s"`` and k2, k3, k4 rescaled (N per cm/s)."""
    text = shipped_set_file("zastava1100-consistent").read_text(encoding="utf-8")
    text, n_unit = re.subn(r'(?m)^velocity_unit\s*=\s*"m/s"', 'velocity_unit = "cm/s"', text)

    def rescale(match, factor):
        return f"{match.group(1)}{float(match.group(2)) / factor!r}"

    for key, factor in (("k2", 100.0), ("k3", 100.0), ("k4", 1e4)):
        text, n = re.subn(rf"(?m)^({key}\s*=\s*)([-+0-9.eE]+)", lambda m, f=factor: rescale(m, f), text)
        assert n == 1, key
    assert n_unit == 1
    path = folder / "zastava1100-consistent-cm.toml"
    path.write_text(text, encoding="utf-8")
    return path


CASES = [("zastava1100-paper", 0.0), ("zastava1100-paper", 200_000.0), ("zastava1100-consistent", 0.0),
         ("zastava1100-consistent", 200_000.0), ("consistent-cm/s", 0.0), ("consistent-cm/s", 200_000.0)]  # fmt: skip


@pytest.fixture(scope="module", params=CASES, ids=[f"{v}@{km:g}km" for v, km in CASES])
def case(request, tmp_path_factory):
    vehicle, km = request.param
    if vehicle == "consistent-cm/s":
        path = consistent_set_in_cm_per_s(tmp_path_factory.mktemp("sets"))
    else:
        with resources.as_file(shipped_set_file(vehicle)) as p:
            path = p
    scenario = Scenario(
        vehicle=str(path), mileage_km=km, speed=SPEED, duration=DURATION, output_step=0.01,
        road=HarmonicRoad(N, AMPLITUDES, PHASES), parameters={"sigma_dz": SIGMA_DZ}, rtol=1e-9, atol=1e-12,
    )  # fmt: skip
    return path, scenario, simulate(scenario)


def _scale(r, name):
    return np.max(np.abs(r[name]))


def test_core_cvodes_agrees_with_scipy_radau_on_numpy_oracle(case):
    path, scenario, r = case
    p, tyre_reference = oracle_parameters(path, scenario.mileage_km, SIGMA_DZ)
    road = harmonic_road(AMPLITUDES, 2 * np.pi * N * SPEED, PHASES)
    oracle = PaperQuarterCar(p, road, tyre_reference)
    x0 = oracle.rest_point(zr=road(0.0)[0])
    ref = solve_ivp(oracle, (0, DURATION), x0, method="Radau", t_eval=r.t, rtol=1e-11, atol=1e-13)
    assert ref.success
    # Agreement to 1e-6 of each signal's range: the oracle's road is the analytic sum of sines,
    # the core's a cubic-Hermite table at 1 ms (interpolation error ~ (w h)^4/384 ~ 1e-9).
    for k, name in enumerate(["z1", "z2", "v1", "v2"]):
        err = np.max(np.abs(r[name] - ref.y[k]))
        assert err < 1e-6 * _scale(r, name), name
    assert abs(r["A"][-1] - ref.y[4][-1]) < 1e-6 * np.max(np.abs(ref.y[4]))


def test_core_cvodes_agrees_with_casadi_integrator(case):
    _, scenario, r = case
    model = scenario.model()
    s = model.symbolic()
    omegas = 2 * np.pi * N * SPEED
    t = s.t
    zr = ca.sum1(ca.DM(AMPLITUDES) * ca.sin(ca.DM(omegas) * t + ca.DM(PHASES)))
    zr_dot = ca.sum1(ca.DM(AMPLITUDES * omegas) * ca.cos(ca.DM(omegas) * t + ca.DM(PHASES)))
    ode = ca.substitute(s.rhs, s.u, ca.vertcat(zr, zr_dot))
    integrator = ca.integrator(
        "I", "cvodes", {"t": t, "x": s.x, "p": s.p, "ode": ode}, 0.0, r.t[1:],
        {"abstol": 1e-12, "reltol": 1e-10, "max_num_steps": 100000},
    )  # fmt: skip
    p = scenario.parameter_vector(model)
    x0 = model.rest_point(p)
    x0[:2] += r["zr"][0]
    X = np.asarray(integrator(x0=x0, p=p)["xf"])
    for k, name in enumerate(["z1", "z2", "v1", "v2", "A"]):
        err = np.max(np.abs(r[name][1:] - X[k]))
        assert err < 1e-6 * _scale(r, name), name


def test_fixed_step_rk4_agrees_with_cvodes(case):
    _, scenario, r = case
    rk = simulate(replace(scenario, method="rk4", fixed_step=5e-4))
    # RK4 at 0.5 ms on body and wheel modes up to ~12 Hz: global error O(h^4), well under 1e-4.
    for name in ["z1", "z2", "F_sh", "P"]:
        assert np.max(np.abs(rk[name] - r[name])) < 1e-4 * _scale(r, name), name
    assert rk.mean_heat_flux == pytest.approx(r.mean_heat_flux, rel=1e-4)
