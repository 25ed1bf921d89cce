"""Damper design by optimal control on the model the simulator runs (CasADi + IPOPT).

>>> from shockheat import Scenario
>>> from shockheat.optimize import DamperDesign, DesignLimits
>>> design = DamperDesign(Scenario(vehicle="zastava1100-consistent"), limits=DesignLimits())
>>> result = design.solve()              # doctest: +SKIP
>>> result.write_toml("design.toml")     # doctest: +SKIP
"""

from ..parameters import parameter_set_toml
from .limits import CONSTRAINT_UNITS, DesignLimits
from .piecewise import DEFAULT_KNOTS, fit_piecewise, piecewise_variables, piecewise_vehicle
from .problem import DamperDesign
from .result import DesignResult, InfeasibleDesignError
from .semi_active import SemiActiveBound, SemiActiveResult
from .variables import STANDARD_VARIABLES, DesignVariable
from .verify import DesignCheck, DriveCheck, verify_design

__all__ = [
    "CONSTRAINT_UNITS",
    "DEFAULT_KNOTS",
    "STANDARD_VARIABLES",
    "DamperDesign",
    "DesignCheck",
    "DesignLimits",
    "DesignResult",
    "DesignVariable",
    "DriveCheck",
    "InfeasibleDesignError",
    "SemiActiveBound",
    "SemiActiveResult",
    "fit_piecewise",
    "parameter_set_toml",
    "piecewise_variables",
    "piecewise_vehicle",
    "verify_design",
]
