"""The outcome of a damper design: optimal coefficients, their heat and ride metrics, a parameter set."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.elements import slope_names
from ..parameters import ParameterSet, write_parameter_set
from ..parameters.damper_tables import PiecewiseDamperTable
from .limits import CONSTRAINT_UNITS, DesignLimits
from .variables import DesignVariable


class InfeasibleDesignError(InputError):
    """No damper within the variables' bounds meets the limits asked for.

    ``key`` names the binding constraint; ``best`` is the best value of it any damper within the
    bounds reaches (in the constraint's unit, see :data:`~shockheat.optimize.limits.CONSTRAINT_UNITS`).
    """

    def __init__(self, message: str, *, key: str, best: float) -> None:
        super().__init__(message, key=key)
        self.best = best

    @classmethod
    def unreachable(
        cls, key: str, limit: float, best: float, variables: tuple[DesignVariable, ...], theta: np.ndarray
    ) -> InfeasibleDesignError:
        """No damper within the bounds meets ``key <= limit`` alone: the ``best`` value reached,
        at the scaled decisions ``theta``."""
        unit = CONSTRAINT_UNITS[key]
        return cls(
            f"no damper within the bounds meets {key} <= {limit:.4g} {unit}: the best reachable is "
            f"{best:.4g} {unit} (at {describe_point(variables, theta)})",
            key=key,
            best=best,
        )


def describe_point(variables: tuple[DesignVariable, ...], theta: np.ndarray) -> str:
    """The scaled decisions ``theta`` as ``name = value unit`` in SI."""
    return ", ".join(f"{v.name} = {theta[i] * v.scale:.4g} {v.unit}" for i, v in enumerate(variables))


@dataclass(frozen=True)
class DesignResult:
    """An optimal damper and what it does on the design drive.

    ``values`` [SI] the chosen coefficients by name (N·s/m for the slopes, N·s²/m² for ``k4``);
    ``objective`` [W] the mean heat flux of the optimiser's model (RK4, smoothed switch);
    ``constraints`` the ride metrics of the optimiser's model (``weighted_acceleration_rms``
    [m/s²], ``tyre_load_ratio`` [-], ``travel_rms``, ``travel_peak`` [m]), set as limits or not;
    ``initial_*`` the same of the optimiser's model at the warm start (the vehicle's damper); ``status``, ``iterations``, ``solve_time`` [s] of
    IPOPT; ``base`` the vehicle's parameter set the design changes.
    """

    variables: tuple[DesignVariable, ...]
    values: Mapping[str, float]
    objective: float
    constraints: Mapping[str, float]
    limits: DesignLimits
    initial_values: Mapping[str, float]
    initial_objective: float
    initial_constraints: Mapping[str, float]
    status: str
    converged: bool
    iterations: int
    solve_time: float
    base: ParameterSet
    mileage_km: float
    step: float
    dv_smooth: float

    # ------------------------------------------------------------------ parameter set
    def to_parameter_set(self, name: str | None = None) -> ParameterSet:
        """The base set with the designed damper, at 0 km (values undone of the degradation at
        :attr:`mileage_km`, so the set degraded to that mileage has the designed damper)."""
        base = self.base
        xi_damper = base.degradation.at(self.mileage_km)["damper"]
        chosen = ", ".join(f"{v.name} = {self.values[v.name]:.6g} {v.unit}" for v in self.variables)
        description = f"{base.name} with a damper designed for least heat: {chosen}."
        if base.piecewise_damper is not None:
            table = base.piecewise_damper
            slopes = {**table.model_values(), **{k: v / xi_damper for k, v in self.values.items()}}
            rebound, compression = slope_names(len(table.knots_m_s) + 1)
            designed = PiecewiseDamperTable(
                table.knots_m_s, tuple(slopes[n] for n in rebound), tuple(slopes[n] for n in compression)
            )
            return dataclasses.replace(
                base, name=name or f"{base.name}-design", description=description, source=self._source(base),
                piecewise_damper=designed, mileage_km=0.0,
            )  # fmt: skip
        v_scale = base.model_values()["v_scale"]
        compression_key = "k3" if base.rebound_coefficient == "k2" else "k2"
        file_key = {"k_rebound": base.rebound_coefficient, "k_compression": compression_key, "k4": "k4"}
        changes: dict[str, float] = {}
        for v in self.variables:
            changes[file_key[v.name]] = v.to_model(self.values[v.name], v_scale) / xi_damper
        return base.replace(
            name=name or f"{base.name}-design", description=description, source=self._source(base), mileage_km=0.0,
            **changes,
        )  # fmt: skip

    def _source(self, base: ParameterSet) -> str:
        return (
            f"shockheat.optimize: mean heat flux {self.objective:.4g} W under {self.limits.describe()} "
            f"(IPOPT {self.status}, {self.iterations} iterations; RK4 step {self.step * 1e3:g} ms, "
            f"switch smoothed over {self.dv_smooth * 1e3:g} mm/s). Base set: {base.source}"
        )

    def write_toml(self, path: str | Path, name: str | None = None) -> Path:
        """Write :meth:`to_parameter_set` as a parameter TOML (``shockheat simulate --vehicle PATH``)."""
        return write_parameter_set(self.to_parameter_set(name), path)

    # ------------------------------------------------------------------ reporting
    def summary(self) -> str:
        """A few lines: the damper, heat and ride metrics before and after, the solver's account."""
        lines = [f"IPOPT: {self.status}, {self.iterations} iterations, {self.solve_time:.2f} s"]
        for v in self.variables:
            lines.append(f"  {v.name:15s} {self.initial_values[v.name]:10.5g} -> {self.values[v.name]:10.5g} {v.unit}")
        lines.append(f"  {'heat':15s} {self.initial_objective:10.5g} -> {self.objective:10.5g} W")
        for key, value in self.constraints.items():
            limit = getattr(self.limits, key)
            bound = f"  (limit {limit:.4g})" if limit is not None else ""
            unit = CONSTRAINT_UNITS[key]
            lines.append(f"  {key:15s} {self.initial_constraints[key]:10.5g} -> {value:10.5g} {unit}{bound}")
        return "\n".join(lines)
