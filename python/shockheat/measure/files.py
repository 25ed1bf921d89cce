"""Former module of the measurement files, now :mod:`shockheat.io.measurement` (re-exported)."""

from ..io.measurement import CHANNELS, Measurement, read_measurement, write_measurement

__all__ = ["CHANNELS", "Measurement", "read_measurement", "write_measurement"]
