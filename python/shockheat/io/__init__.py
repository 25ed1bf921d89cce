"""Files shockheat reads and writes: measurements (CSV + JSON sidecar), units, numeric tables.

- :mod:`~shockheat.io.table`: the one reader of numeric text tables (measurements and road
  profiles), vectorised, with errors naming file, line and column;
- :mod:`~shockheat.io.dialect`: a table's separator and decimal mark, found from its header;
- :mod:`~shockheat.io.units`: header cells (``name [unit]`` and other spellings) and their
  conversion to SI;
- :mod:`~shockheat.io.channels`: which column of a measurement file is which channel (the
  header's names, a user's mapping);
- :mod:`~shockheat.io.measurement`: :func:`read_measurement`, :func:`write_measurement`;
- :mod:`~shockheat.io.output`: output paths checked before the work that fills them, and
  :func:`atomic_files` (every file shockheat writes appears whole or not at all).
"""

from .measurement import CHANNELS, SIDECAR_SCHEMA, Measurement, read_measurement, write_measurement
from .output import atomic_files, check_output_directory, check_output_file, write_text_atomic
from .table import NumericTable, read_numeric_table
from .units import UNITS, parse_header_cell

__all__ = [
    "CHANNELS",
    "SIDECAR_SCHEMA",
    "UNITS",
    "Measurement",
    "NumericTable",
    "atomic_files",
    "check_output_directory",
    "check_output_file",
    "parse_header_cell",
    "read_measurement",
    "read_numeric_table",
    "write_measurement",
    "write_text_atomic",
]
