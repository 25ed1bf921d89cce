"""The piecewise-linear damper: passive and monotone for any admissible parameters, and its file table.

Expected values come from the definition (a linear damper when all slopes are equal) and from the
physics the element must respect (``F * dv >= 0``, ``dF/d(dv) >= 0``), not from the code's output.
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shockheat.errors import ParameterError
from shockheat.model import QuarterCar
from shockheat.model.elements import ElementContext, PiecewiseLinearDamper, slope_names
from shockheat.parameters import ParameterSet, load_parameter_set
from shockheat.parameters.damper_tables import PiecewiseDamperTable


def _force_function(damper: PiecewiseLinearDamper) -> ca.Function:
    dv = ca.SX.sym("dv")
    p = {q.name: ca.SX.sym(q.name) for q in damper.parameters}
    zero = ca.SX(0)
    ctx = ElementContext({"dz": zero, "dv": dv, "D": zero, "D_dot": zero}, p, ca.SX(1))
    return ca.Function("F", [dv, ca.vertcat(*p.values())], [damper.force(ctx)])


knots_strategy = st.lists(st.floats(0.01, 2.0), min_size=0, max_size=5, unique=True).map(sorted)


@settings(max_examples=60, deadline=None)
@given(knots=knots_strategy, data=st.data())
def test_passive_and_monotone_for_any_admissible_slopes(knots: list[float], data: st.DataObject) -> None:
    damper = PiecewiseLinearDamper(knots)
    slopes = data.draw(st.lists(st.floats(0.0, 1e5), min_size=2 * damper.n_segments, max_size=2 * damper.n_segments))
    force = _force_function(damper)
    dv = np.linspace(-3.0, 3.0, 601)
    F = np.asarray(force.map(dv.size)(dv, np.array(slopes)), dtype=float).ravel()
    assert np.all(F * dv >= 0)  # passive: F_sh * dv >= 0
    assert np.all(np.diff(F) >= -1e-9 * max(1.0, float(np.max(np.abs(F)))))  # non-decreasing in dv
    assert float(force(0.0, np.array(slopes))) == 0.0


def test_equal_slopes_are_a_linear_damper_and_knots_change_the_slope_where_they_sit() -> None:
    damper = PiecewiseLinearDamper([0.1, 0.3])
    force = _force_function(damper)
    c = 1500.0
    for dv in (-1.0, -0.2, -0.05, 0.02, 0.15, 0.8):
        assert float(force(dv, [c] * 6)) == pytest.approx(c * dv, rel=1e-12)
    # rebound 2000 / 1000 / 500 N*s/m over [0, 0.1], [0.1, 0.3], beyond: F(0.5) by hand
    slopes = [2000.0, 1000.0, 500.0, 700.0, 400.0, 200.0]
    assert float(force(0.5, slopes)) == pytest.approx(2000 * 0.1 + 1000 * 0.2 + 500 * 0.2)
    assert float(force(-0.5, slopes)) == pytest.approx(-(700 * 0.1 + 400 * 0.2 + 200 * 0.2))


def test_the_quarter_car_takes_it_as_its_damper_with_bounded_parameters() -> None:
    model = QuarterCar("free_radius", damper=PiecewiseLinearDamper([0.2]))
    rebound, compression = slope_names(2)
    bounds = {q.name: (q.lower, q.upper) for q in model.parameters}
    for name in rebound + compression:
        assert bounds[name][0] == 0.0 and bounds[name][1] > 0
    assert "k5" not in model.parameter_names and "sigma_dz" not in model.parameter_names
    assert model.key() != QuarterCar("free_radius", damper=PiecewiseLinearDamper([0.3])).key()


def test_refused_knots() -> None:
    for knots in ([0.3, 0.1], [0.0], [float("nan")]):
        with pytest.raises(ValueError, match="knots"):
            PiecewiseLinearDamper(knots)


PIECEWISE_FILE = """
name = "pwl"
[model]
damper = "piecewise_linear"
tyre_reference = "free_radius"
[damper]
knots_m_s = [0.1, 0.3]
rebound_N_s_m = [2000.0, 1200.0, 600.0]
compression_N_s_m = [700.0, 400.0, 200.0]
[values]
m1 = 27.5
m2 = 250.0
c1 = 50000.0
c2 = 10000.0
c3 = 5000.0
c4 = 500000.0
c5 = 500000.0
g = 9.80665
"""


def test_a_parameter_file_selects_it_and_degrades_its_slopes(tmp_path: Path) -> None:
    path = tmp_path / "pwl.toml"
    path.write_text(PIECEWISE_FILE, encoding="utf-8")
    pset = ParameterSet.from_file(path)
    assert isinstance(pset.damper_element(), PiecewiseLinearDamper)
    assert pset.piecewise_damper is not None and pset.piecewise_damper.knots_m_s == (0.1, 0.3)
    xi = pset.degradation.at(200_000.0)["damper"]
    assert pset.at_mileage(200_000.0).model_values()["c_rebound_0"] == pytest.approx(2000.0 * xi)
    assert load_parameter_set(path).model_values()["c_compression_2"] == 200.0


@pytest.mark.parametrize(
    "change, match",
    [
        (("rebound_N_s_m = [2000.0, 1200.0, 600.0]", "rebound_N_s_m = [2000.0, -1.0, 600.0]"), "negative slope"),
        (("rebound_N_s_m = [2000.0, 1200.0, 600.0]", "rebound_N_s_m = [2000.0, 600.0]"), "needs 3 slopes"),
        (("knots_m_s = [0.1, 0.3]", "knots_m_s = [0.1, 0.3]\nsigma_dz = 0.01"), "no key 'sigma_dz'"),
        (("knots_m_s = [0.1, 0.3]", "knotz_m_s = [0.1, 0.3]"), "did you mean 'knots_m_s'"),
        (("g = 9.80665", "g = 9.80665\nk5 = 1.0"), "unknown values"),
        (('damper = "piecewise_linear"', 'damper = "spline"'), "model.damper must be one of"),
    ],
)
def test_a_wrong_table_is_refused_naming_the_key(tmp_path: Path, change: tuple[str, str], match: str) -> None:
    path = tmp_path / "bad.toml"
    path.write_text(PIECEWISE_FILE.replace(*change), encoding="utf-8")
    with pytest.raises(ValueError, match=match):
        ParameterSet.from_file(path)


def test_the_table_refuses_a_wrong_slope_in_python() -> None:
    with pytest.raises(ParameterError, match="damper.compression_N_s_m"):
        PiecewiseDamperTable((0.1,), (1.0, 1.0), (1.0, float("inf")))
