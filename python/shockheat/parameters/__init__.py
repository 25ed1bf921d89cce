"""Vehicle parameter sets (TOML data shipped with the package or offered by installed packages)
their file layout, their degradation with mileage, and the resolution of a model's parameter
values (each checked against its declared bounds)."""

from .catalog import ENTRY_POINT_GROUP, available_parameter_sets, load_parameter_set
from .degradation import DegradationFactors
from .file_layout import FILE_VALUES, TABLE_KEYS
from .parameter_set import ParameterSet
from .resolution import check_parameter_bounds, model_parameter_values
from .toml_writer import parameter_set_toml, write_parameter_set

__all__ = [
    "ENTRY_POINT_GROUP", "FILE_VALUES", "TABLE_KEYS", "DegradationFactors", "ParameterSet",
    "available_parameter_sets", "check_parameter_bounds", "load_parameter_set", "model_parameter_values",
    "parameter_set_toml", "write_parameter_set",
]  # fmt: skip
