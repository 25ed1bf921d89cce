"""The quarter-car model in CasADi: elements, effects, observables and their assembly."""

from . import elements
from .effects import (
    CoulombFriction,
    DamperTemperature,
    Effect,
    ModelContext,
    TyreDamping,
    effect_by_name,
    effect_class,
    register_effect,
    registered_effects,
)
from .elements import CubicSpring, CubicTyre, DemicBelingardiDamper, Element, ElementContext
from .observables import OBSERVABLES, Observable
from .quantities import Quantity
from .quarter_car import BASE_PARAMETERS, BASE_STATES, INPUTS, QuarterCar
from .symbolic import SymbolicModel

__all__ = [
    "BASE_PARAMETERS", "BASE_STATES", "INPUTS", "OBSERVABLES", "CoulombFriction", "CubicSpring", "CubicTyre",
    "DamperTemperature", "DemicBelingardiDamper", "Effect", "Element", "ElementContext", "ModelContext",
    "Observable", "Quantity", "QuarterCar", "SymbolicModel", "TyreDamping", "effect_by_name", "effect_class",
    "elements", "register_effect", "registered_effects",
]  # fmt: skip
