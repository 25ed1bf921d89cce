"""Design of the general damper: the slopes of a piecewise-linear characteristic as decisions.

:func:`fit_piecewise` fits the slopes of :class:`~shockheat.model.elements.PiecewiseLinearDamper`
to a vehicle's damper (its force against ``dv`` at the static deflection, least squares with
non-negative slopes, so the fit is passive and monotone), :func:`piecewise_vehicle` is the
vehicle with that fitted damper, and :func:`piecewise_variables` the slopes as design variables.
:meth:`shockheat.optimize.DamperDesign.piecewise` puts them together: the design starts from the
fit of the vehicle's current damper.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import casadi as ca
import numpy as np
from scipy.optimize import nnls

from ..errors import InputError
from ..model.elements import PiecewiseLinearDamper, slope_names
from ..parameters import ParameterSet
from ..parameters.damper_tables import PiecewiseDamperTable
from ..parameters.parameter_set import DEMIC_BELINGARDI_VALUES
from .variables import DesignVariable

#: Interior knots [m/s] of the designed characteristic: on a class-B road the relative velocity's
#: RMS is about 0.1 m/s at 10 m/s and 0.3 m/s at 35 m/s, so the segments resolve the low-speed
#: (valve bleed), the mid-speed and the blow-off range.
DEFAULT_KNOTS = (0.05, 0.15, 0.4)
#: Bounds [N·s/m] of every segment slope in a design: from a fully open valve to a nearly locked one.
SLOPE_BOUNDS = (0.0, 20_000.0)
#: The fitted speed range, as a multiple of the largest knot (and at least 1 m/s).
FIT_RANGE = 2.0


def piecewise_variables(n_segments: int) -> tuple[DesignVariable, ...]:
    """Every rebound and compression slope of ``n_segments`` segments as a design variable [N·s/m]."""
    rebound, compression = slope_names(n_segments)
    return tuple(
        DesignVariable(name, "N*s/m", SLOPE_BOUNDS[0], SLOPE_BOUNDS[1], 1_000.0, 1, group=group)
        for group, names in (("rebound", rebound), ("compression", compression))
        for name in names
    )


def damper_curve(vehicle: ParameterSet, dv: np.ndarray) -> np.ndarray:
    """The vehicle's damper force [N] at the relative velocities ``dv`` [m/s], at the static
    deflection ``dz = 0`` (the vehicle's own model and parameter values, degraded to its mileage)."""
    from .. import Scenario

    scenario = Scenario(vehicle=vehicle, mileage_km=vehicle.mileage_km)
    model = scenario.model()
    p = scenario.parameter_vector(model)
    sym = model.symbolic()
    force = ca.Function("F_sh", [sym.x, sym.u, sym.p], [sym.output("F_sh")])
    x = np.zeros((sym.x.numel(), dv.size))
    x[model.state_names.index("v2"), :] = dv
    return np.asarray(force.map(dv.size)(x, np.zeros((2, dv.size)), p), dtype=float).ravel()


def fit_piecewise(vehicle: ParameterSet, knots_m_s: Sequence[float] = DEFAULT_KNOTS) -> PiecewiseDamperTable:
    """Slopes over ``knots_m_s`` [m/s] fitting the damper of ``vehicle`` at its mileage, in the
    least-squares sense with every slope >= 0, as the table of a set at 0 km (the slopes undone of
    the damper's degradation).

    A force at rest (``k1`` of eq. 3) and any non-passive part of the curve cannot be followed:
    the fit is the nearest passive, monotone characteristic.
    """
    damper = PiecewiseLinearDamper(knots_m_s)
    v_max = max(1.0, FIT_RANGE * (damper.knots[-1] if damper.knots else 0.5))
    speeds = np.linspace(0.0, v_max, 201)[1:]
    n = damper.n_segments
    s = ca.SX.sym("s")
    slopes = ca.SX.sym("c", n)
    basis_fn = ca.Function("basis", [s], [ca.jacobian(damper.branch_force(s, ca.vertsplit(slopes)), slopes)])
    basis = np.vstack([np.asarray(basis_fn(v), dtype=float).ravel() for v in speeds])
    rebound, _ = nnls(basis, damper_curve(vehicle, speeds))
    compression, _ = nnls(basis, -damper_curve(vehicle, -speeds))
    xi = vehicle.degradation.at(vehicle.mileage_km)["damper"]
    if not xi > 0:
        raise InputError(f"the damper's degradation factor at {vehicle.mileage_km:g} km is {xi:g}", key="mileage_km")
    return PiecewiseDamperTable(damper.knots, tuple(rebound / xi), tuple(compression / xi))


def piecewise_vehicle(vehicle: ParameterSet, table: PiecewiseDamperTable, name: str | None = None) -> ParameterSet:
    """``vehicle`` with the damper ``table`` instead of its own (at 0 km; ``[values]`` without the
    coefficients of eq. 3)."""
    values = {k: v for k, v in vehicle.values.items() if k not in DEMIC_BELINGARDI_VALUES}
    return dataclasses.replace(
        vehicle,
        name=name or f"{vehicle.name}-piecewise",
        values=values,
        piecewise_damper=table,
        mileage_km=0.0,
        rebound_coefficient="k2",
        velocity_unit="m/s",
        sigma_dz="iterate",
        damper_degradation="force",
        damper_shape="tanh",
    )
