"""Effects the paper's base model lacks, and the open registry they are found in by name."""

from .base import Effect, ModelContext
from .registry import (
    ENTRY_POINT_GROUP,
    effect_by_name,
    effect_class,
    register_effect,
    registered_effects,
    unregister_effect,
)

# The shipped effects register themselves on import.
from .coulomb_friction import CoulombFriction  # noqa: E402  (after the registry)
from .damper_temperature import DamperTemperature  # noqa: E402
from .tyre_damping import TyreDamping  # noqa: E402

__all__ = [
    "ENTRY_POINT_GROUP", "CoulombFriction", "DamperTemperature", "Effect", "ModelContext", "TyreDamping",
    "effect_by_name", "effect_class", "register_effect", "registered_effects", "unregister_effect",
]  # fmt: skip
