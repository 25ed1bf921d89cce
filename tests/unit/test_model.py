"""The symbolic model: element laws against the paper's equations, invariants of the assembly."""

import casadi as ca
import numpy as np
import pytest
from shockheat.codegen import content_hash, identifier
from shockheat.model import CoulombFriction, DamperTemperature, Element, Quantity, QuarterCar, TyreDamping, elements
from shockheat.parameters import load_parameter_set

RNG = np.random.default_rng(1)


def rhs_function(model):
    """dx/dt = rhs(t, x, u, p) of the model, straight from its symbolic description."""
    s = model.symbolic()
    return ca.Function("rhs", [s.t, s.x, s.u, s.p], [s.rhs])


def _values(model, pset_name):
    values = dict(zip(model.parameter_names, model.default_parameters()))
    values.update(load_parameter_set(pset_name).model_values())
    return np.array([values[n] for n in model.parameter_names])


def test_damper_law_matches_eq3_with_table1():
    # eq. 3 with Table 1 (k2 for dv > 0), evaluated by hand at dz = 5 mm, dv = +-0.3 m/s, sigma = 10 mm.
    dz, sigma = 0.005, 0.01
    for dv, k23 in ((0.3, -9.51), (-0.3, 0.008)):
        expected = (20.25 + k23 * dv + 0.02 * dv * abs(dv)) * (-2.091 + 0.0015 * np.tanh(dz / (3 * sigma)))
        got = float(elements.damper_force(dz, dv, 20.25, -9.51, 0.008, 0.02, -2.091, 0.0015, sigma, 1.0))
        assert got == pytest.approx(expected, rel=1e-14)


def test_maclaurin_shape_error_near_nine_percent_at_one():
    # The paper: third-order Maclaurin approximation of tanh, "relative error about 9 %" on |a| <= 1.
    a = 1.0
    err = abs((a - a**3 / 3) - np.tanh(a)) / np.tanh(a)
    assert 0.08 < err < 0.13
    shape = float(elements.damper_force(0.03, 0.0, 1.0, 0, 0, 0, 0.0, 1.0, 0.01, 1.0, shape="maclaurin3"))
    assert shape == pytest.approx(a - a**3 / 3)


def test_free_radius_tyre_static_compression_and_stiffness():
    # Table 1's cubic under 277.5 kg: static compression ~67 mm, tangent stiffness ~79 kN/m (solved by hand).
    load = 277.5 * 9.80665
    delta0 = float(elements.static_tyre_compression(load, 5000.0, 5e5, 5e5))
    assert 5000 * delta0 + 5e5 * delta0**2 + 5e5 * delta0**3 == pytest.approx(load, rel=1e-12)
    assert delta0 == pytest.approx(0.067, abs=0.001)
    D = ca.SX.sym("D")
    k = ca.Function("k", [D], [ca.jacobian(elements.tyre_force(D, 5000.0, 5e5, 5e5, "free_radius", load), D)])
    assert float(k(0.0)) == pytest.approx(78.7e3, rel=0.01)
    # monotone over every compression the tyre can have (wheel up to lift-off, 50 mm down)
    assert all(float(k(d)) > 0 for d in np.linspace(-0.05, delta0, 50))


def test_literal_tyre_has_second_rest_point_near_minus_10mm():
    # Table 1: F_t(D) = 0 at D^2 + D + 0.01 = 0 (c4/c5 = 1, c3/c5 = 0.01) -> D = -10.1 mm.
    D = (-1 + np.sqrt(1 - 0.04)) / 2
    assert float(elements.tyre_force(D, 5000.0, 5e5, 5e5, "equilibrium", 0.0)) == pytest.approx(0, abs=1e-9)
    assert D == pytest.approx(-0.0101, abs=1e-4)


@pytest.mark.parametrize("tyre", ["equilibrium", "free_radius"])
@pytest.mark.parametrize(
    "effects", [(), (CoulombFriction(), TyreDamping(), DamperTemperature())], ids=["base", "effects"]
)
def test_energy_balance_holds_pointwise(tyre, effects):
    """d/dt W_road = d/dt (A + A_other + E) at random states and inputs: the rates of eq. 7 and of
    the road work close on the stored energy, exactly (symbolic chain rule)."""
    model = QuarterCar(tyre, "tanh", effects)
    s = model.symbolic()
    E = s.output("E")
    dE = ca.jtimes(E, s.x, s.rhs) + ca.jtimes(E, s.u[0], s.u[1])
    i = {n: k for k, n in enumerate(model.state_names)}
    residual = s.rhs[i["W_road"]] - s.rhs[i["A"]] - s.rhs[i["A_other"]] - dE
    f = ca.Function("r", [s.x, s.u, s.p], [residual, s.rhs[i["A"]]])
    p = _values(model, "zastava1100-paper")
    for _ in range(20):
        x = (
            model.initial_state()
            + np.r_[RNG.normal(0, 0.01, 2), RNG.normal(0, 0.3, 2), np.zeros(len(model.states) - 4)]
        )
        u = RNG.normal(0, [0.005, 0.2])
        r, power = (float(v) for v in f(x, u, p))
        assert abs(r) <= 1e-9 * max(1.0, abs(power))


@pytest.mark.parametrize("pset", ["zastava1100-paper", "zastava1100-consistent"])
def test_equilibrium_is_a_rest_point(pset):
    params = load_parameter_set(pset)
    model = QuarterCar(params.tyre_reference, params.damper_shape)
    p = _values(model, pset)
    x = model.rest_point(p)
    xdot = np.asarray(rhs_function(model)(0.0, x, [0.0, 0.0], p)).ravel()
    assert np.max(np.abs(xdot[:4])) < 1e-10
    if pset == "zastava1100-paper":
        # k1*k5 = -42.3 N at rest is carried by the spring: dz = 42.3 N / 50 kN/m = 0.85 mm.
        assert x[1] - x[0] == pytest.approx(20.25 * 2.091 / 50000, rel=1e-3)
    else:
        assert np.allclose(x[:2], 0, atol=1e-15)


def test_effects_off_values_recover_the_base_model():
    base = QuarterCar("free_radius")
    full = QuarterCar("free_radius", effects=(CoulombFriction(), TyreDamping(), DamperTemperature()))
    p_base = _values(base, "zastava1100-consistent")
    values = dict(zip(full.parameter_names, full.default_parameters()))
    values.update(dict(zip(base.parameter_names, p_base)))
    for q in full.parameters:
        if q.off is not None:
            values[q.name] = q.off
    p_full = np.array([values[n] for n in full.parameter_names])
    fb, ff = rhs_function(base), rhs_function(full)
    for _ in range(10):
        xb = np.r_[RNG.normal(0, 0.01, 2), RNG.normal(0, 0.3, 2), np.zeros(3)]
        xf = np.r_[xb, 330.0]
        u = RNG.normal(0, [0.005, 0.2])
        np.testing.assert_allclose(
            np.asarray(ff(0, xf, u, p_full)).ravel()[:7],
            np.asarray(fb(0, xb, u, p_base)).ravel(),
            rtol=1e-13,
            atol=1e-13,
        )


def test_structural_options_are_validated():
    with pytest.raises(ValueError, match="tyre_reference"):
        QuarterCar("bogus")
    with pytest.raises(ValueError, match="damper_shape"):
        QuarterCar(damper_shape="cubic")
    with pytest.raises(ValueError, match="twice"):
        QuarterCar(effects=(TyreDamping(), TyreDamping()))


def test_content_hash_distinguishes_equations():
    assert content_hash(QuarterCar()) == content_hash(QuarterCar())
    hashes = {content_hash(QuarterCar(t, s)) for t in ("equilibrium", "free_radius") for s in ("tanh", "maclaurin3")}
    assert len(hashes) == 4
    assert (
        identifier(QuarterCar(effects=(TyreDamping(),)))
        == f"qc_{content_hash(QuarterCar(effects=(TyreDamping(),)))[:16]}"
    )


class ViscousDamper(Element):
    """A linear damper ``F = c_d * dv`` [N], c_d [N s/m]: a swapped element for the tests."""

    parameters = (Quantity("c_d", "N*s/m", "linear damping", 1500.0, 0.0, 1e5),)

    def force(self, ctx):
        return ctx.p["c_d"] * ctx.kinematics["dv"]


def test_a_swapped_damper_changes_the_law_and_the_parameters_only():
    model = QuarterCar("free_radius", damper=ViscousDamper())
    assert model.parameter_names == ["m1", "m2", "c1", "c2", "c_d", "c3", "c4", "c5", "g"]
    s = model.symbolic()
    F_sh = ca.Function("F", [s.x, s.u, s.p], [s.output("F_sh")])
    x = np.r_[0.001, 0.003, -0.2, 0.1, 0, 0, 0]
    p = model.default_parameters()
    assert float(F_sh(x, [0, 0], p)) == pytest.approx(1500.0 * (0.1 - -0.2), rel=1e-14)  # c_d * dv
    assert identifier(model) != identifier(QuarterCar("free_radius"))
    np.testing.assert_allclose(model.rest_point(p)[:2], 0.0, atol=1e-15)  # no force at rest: rest at 0


def test_observables_are_outputs_with_a_sensor_noise():
    # The channel list and noise levels are the documented sensor choices (observables.py).
    base, thermal = QuarterCar(), QuarterCar(effects=(DamperTemperature(),))
    names = [o.name for o in base.observables]
    assert set(names) <= set(base.output_names) and "T_sh" not in names
    sigma = {o.name: o.sigma for o in thermal.observables}
    assert sigma["a1"] == 0.15 and sigma["a2"] == 0.03 and sigma["dz"] == 1e-4
    assert sigma["F_sh"] == 4.0 and sigma["T_sh"] == 0.2


def test_tyre_cubic_increment_is_the_cubics_difference():
    # tyre_cubic is plain arithmetic, so on fractions it gives F(d + e) - F(d) exactly: the
    # increment, summed without cancellation, must equal that difference to rounding. A change of
    # tyre_cubic that the increment does not follow fails here.
    from fractions import Fraction

    for values in ((0.067, -0.003, 5000.0, 5e5, 5e5), (-0.02, 0.025, 2e5, -4e7, 8e8), (0.1, 1e-7, 1e3, 0.0, -3e9)):
        d, e, c3, c4, c5 = (Fraction(v) for v in values)
        exact = elements.tyre_cubic(d + e, c3, c4, c5) - elements.tyre_cubic(d, c3, c4, c5)
        assert float(elements.tyre_cubic_increment(*values)) == pytest.approx(float(exact), rel=1e-13, abs=1e-300)
