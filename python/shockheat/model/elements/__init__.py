"""Force laws of the quarter car's elements (paper eqs. 2-4), one small class each.

Every force law of shockheat is written here, once, as a CasADi expression; the generated C, the
C++ core and the optimiser all reach it through :meth:`shockheat.model.QuarterCar.symbolic`.
"""

from .base import Element, ElementContext
from .demic_belingardi import DAMPER_SHAPES, DAMPER_VELOCITY_UNITS, DemicBelingardiDamper, damper_force
from .piecewise_damper import PiecewiseLinearDamper, slope_names
from .spring import CubicSpring, spring_energy, spring_force
from .tyre import (
    TYRE_REFERENCES,
    CubicTyre,
    static_tyre_compression,
    tyre_cubic,
    tyre_cubic_increment,
    tyre_energy,
    tyre_force,
)

__all__ = [
    "DAMPER_SHAPES", "DAMPER_VELOCITY_UNITS", "TYRE_REFERENCES", "CubicSpring", "CubicTyre",
    "DemicBelingardiDamper", "Element", "ElementContext", "PiecewiseLinearDamper", "damper_force", "slope_names", "spring_energy", "spring_force",
    "static_tyre_compression", "tyre_cubic", "tyre_cubic_increment", "tyre_energy", "tyre_force",
]  # fmt: skip
