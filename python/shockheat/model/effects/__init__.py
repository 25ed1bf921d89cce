"""Effects the paper's base model lacks, and the open registry they are found in by name.

The shipped effects register themselves (``@register_effect``) when their modules are imported
here.
"""

from .base import Effect, ModelContext
from .coulomb_friction import CoulombFriction
from .damper_temperature import DamperTemperature
from .registry import (
    ENTRY_POINT_GROUP,
    effect_by_name,
    effect_class,
    register_effect,
    registered_effects,
    unregister_effect,
)
from .tyre_damping import TyreDamping

__all__ = [
    "ENTRY_POINT_GROUP", "CoulombFriction", "DamperTemperature", "Effect", "ModelContext", "TyreDamping",
    "effect_by_name", "effect_class", "register_effect", "registered_effects", "unregister_effect",
]  # fmt: skip
