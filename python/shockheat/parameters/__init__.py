"""Vehicle parameter sets (TOML data shipped with the package or offered by installed packages)
and their degradation with mileage."""

from .catalog import ENTRY_POINT_GROUP, available_parameter_sets, load_parameter_set
from .degradation import DegradationFactors
from .parameter_set import ParameterSet

__all__ = ["ENTRY_POINT_GROUP", "DegradationFactors", "ParameterSet", "available_parameter_sets", "load_parameter_set"]
