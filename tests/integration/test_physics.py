"""Physics invariants through the C++ core: rest, linear limit, energy balance."""

import numpy as np
import pytest
from shockheat import Scenario, simulate, simulate_many
from shockheat.road import FlatRoad, HarmonicRoad, polyharmonic_good_asphalt


@pytest.mark.parametrize("vehicle", ["zastava1100-paper", "zastava1100-consistent"])
@pytest.mark.parametrize("method", ["cvodes", "rk4"])
def test_rest_stays_at_rest_on_a_flat_road(vehicle, method):
    r = simulate(Scenario(vehicle=vehicle, road=FlatRoad(), duration=5.0, method=method, parameters={"sigma_dz": 0.01}))
    # Started at the computed static equilibrium, nothing may move (round-off only).
    for name in ("v1", "v2", "a1", "a2", "P"):
        assert np.max(np.abs(r[name])) < 1e-12, name
    assert np.ptp(r["z2"]) < 1e-14 and r.mean_heat_flux == pytest.approx(0.0, abs=1e-12)


# Linear quarter car: spring k, symmetric linear damper c, linear tyre kt (sources: the
# element laws with c2 = k4 = k6 = k1 = c4 = c5 = 0, k5 = 1, k2 = k3 = c).
K, C, KT, M1, M2 = 50_000.0, 1_500.0, 150_000.0, 27.5, 250.0
LINEAR = {"c2": 0.0, "k1": 0.0, "k2": C, "k3": C, "k4": 0.0, "k5": 1.0, "k6": 0.0, "c3": KT, "c4": 0.0, "c5": 0.0}


def analytic_body_response(f):
    """Z2/Zr of the linear 2-DOF quarter car at frequency f [Hz] (Newton's law, eqs. 5-6)."""
    s = 2j * np.pi * f
    A = np.array([[M1 * s**2 + K + C * s + KT, -(K + C * s)], [-(K + C * s), M2 * s**2 + K + C * s]])
    return np.linalg.solve(A, np.array([KT, 0.0]))[1]


def test_linear_limit_matches_analytic_transfer_function():
    from shockheat.parameters import load_parameter_set

    vehicle = load_parameter_set("zastava1100-paper").replace(sigma_dz=0.01, **LINEAR)
    freqs = np.array([0.7, 1.5, 2.2, 4.0, 9.0, 14.0])
    speed, amplitude, duration = 10.0, 1e-4, 12.0
    scenarios = [
        Scenario(vehicle=vehicle, speed=speed, duration=duration, output_step=0.002,
                 road=HarmonicRoad([f / speed], [amplitude], [0.0]), rtol=1e-9, atol=1e-13)
        for f in freqs
    ]  # fmt: skip
    for f, r in zip(freqs, simulate_many(scenarios)):
        keep = r.t > duration - 6.0  # transients (decay time < 1 s) are gone
        t = r.t[keep]
        basis = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t), np.ones_like(t)])
        (a, b, _), *_ = np.linalg.lstsq(basis, r["z2"][keep], rcond=None)
        measured = (a + 1j * b) / amplitude  # road is amplitude*sin(2 pi f t)
        expected = analytic_body_response(f)
        assert abs(measured - expected) < 1e-4 * max(abs(expected), 1e-3), f


@pytest.mark.parametrize("vehicle", ["zastava1100-paper", "zastava1100-consistent"])
@pytest.mark.parametrize("effects", [(), ("coulomb_friction", "tyre_damping", "damper_temperature")])
def test_energy_balance_road_work_equals_damper_work_plus_stored_energy(vehicle, effects):
    r = simulate(Scenario(vehicle=vehicle, speed=20.0, duration=5.0, effects=effects, rtol=1e-9, atol=1e-12,
                          road=polyharmonic_good_asphalt(seed=3)))  # fmt: skip
    balance = r["W_road"] - (r["A"] + r["A_other"] + r["E"] - r["E"][0])
    scale = np.max(np.abs(r["A"])) + np.max(np.abs(r["E"]))
    # Each quantity is integrated to rtol 1e-9 per step; over the ~3e4 steps of the violent
    # literal case (the wheel falls into the tyre cubic's second rest point) the local errors
    # add up to ~1e-6 of the energy scale, so the bound is 1e-5 of it. The balance is exact for
    # the equations (tests/unit/test_model.py), so a modelling error would show at O(1).
    assert np.max(np.abs(balance)) < 1e-5 * scale


def test_sensitivities_match_finite_differences():
    # An evenly spaced class-A road on which dv crosses zero cleanly: where dv only grazes zero
    # (a kink touched tangentially, as at t = 1.19 s of the default road with seed 1) a crossing
    # appears in one perturbed run and not in the other, and no central difference follows that.
    road = HarmonicRoad.iso8608("A", n_harmonics=400, seed=1, spacing="linear")
    base = Scenario(vehicle="zastava1100-consistent", speed=20.0, duration=3.0, rtol=1e-10, atol=1e-13,
                    road=road, parameters={"sigma_dz": 0.005})  # fmt: skip
    names = ["c1", "k_rebound", "m2"]
    r = simulate(base, sensitivities=names)
    for j, name in enumerate(names):
        value = r.parameters[name]
        # h = 1e-3 relative: truncation error O(h^2) ~ 1e-6; smaller h lets the integration
        # noise (rtol 1e-10) divided by 2h dominate (measured: 1e-5 gives 4e-4 relative noise).
        h = 1e-3 * abs(value)
        plus = simulate(Scenario(**{**base.__dict__, "parameters": {**base.parameters, name: value + h}}))
        minus = simulate(Scenario(**{**base.__dict__, "parameters": {**base.parameters, name: value - h}}))
        # F_sh has a kink at dv = 0 (the k_rebound/k_compression switch): at samples within a
        # perturbation's reach of it a central difference straddles the kink, so F_sh is compared
        # away from dv = 0; z2 and A are integrals and smooth in the parameters.
        smooth = np.abs(r["dv"]) > 0.01 * np.max(np.abs(r["dv"]))
        for channel, where in (("z2", slice(None)), ("A", slice(None)), ("F_sh", smooth)):
            fd = ((plus[channel] - minus[channel]) / (2 * h))[where]
            sens = r.sensitivities[channel][:, j][where]
            assert np.max(np.abs(sens - fd)) < 1e-4 * np.max(np.abs(fd)) + 1e-12, (name, channel)


def test_batch_equals_single_runs_on_one_and_two_threads():
    scenarios = [Scenario(speed=v, mileage_km=km) for v in (10.0, 35.0) for km in (0.0, 200_000.0)]
    singles = [simulate(s) for s in scenarios]
    for threads in (1, 2):
        for a, b in zip(simulate_many(scenarios, threads=threads), singles):
            np.testing.assert_array_equal(a["F_sh"], b["F_sh"])


def test_iterated_sigma_dz_is_the_standard_deviation_of_dz():
    # sigma_dz = "iterate" (the shipped sets): the value used equals std(dz) of its own run.
    from shockheat.simulation import SIGMA_DZ_TOLERANCE

    r = simulate(Scenario(vehicle="zastava1100-consistent", speed=20.0, duration=5.0))
    assert r.stats["sigma_dz_iterations"] >= 2
    assert r.sigma_dz == pytest.approx(np.std(r["dz"]), rel=SIGMA_DZ_TOLERANCE)
