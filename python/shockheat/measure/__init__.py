"""Former home of the measurement files, now :mod:`shockheat.io`; kept so that existing
``from shockheat.measure import read_measurement`` keeps working."""

from ..io.measurement import CHANNELS, Measurement, read_measurement, write_measurement

__all__ = ["CHANNELS", "Measurement", "read_measurement", "write_measurement"]
