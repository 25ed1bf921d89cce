"""Effects the paper's base model lacks, and the open registry they are found in by name.

The shipped effects register themselves (``@register_effect``) when their modules are imported
here.
"""

from .base import Effect, ModelContext
from .coulomb_friction import CoulombFriction
from .damper_asymmetry import DamperAsymmetry
from .damper_compliance import DamperCompliance
from .damper_temperature import DamperTemperature
from .digressive_valve import DigressiveValve
from .end_stops import BumpStop, ReboundStop
from .gas_preload import GasPreload
from .registry import (
    ENTRY_POINT_GROUP,
    effect_by_name,
    effect_class,
    register_effect,
    registered_effects,
    unregister_effect,
)
from .semi_active_damper import SemiActiveDamper
from .tyre_damping import TyreDamping
from .tyre_lift_off import TyreLiftOff

__all__ = [
    "ENTRY_POINT_GROUP", "BumpStop", "CoulombFriction", "DamperAsymmetry", "DamperCompliance", "DamperTemperature",
    "DigressiveValve",
    "Effect", "GasPreload", "ModelContext", "ReboundStop", "SemiActiveDamper", "TyreDamping", "TyreLiftOff",
    "effect_by_name", "effect_class", "register_effect", "registered_effects", "unregister_effect",
]  # fmt: skip
