"""Road excitation: longitudinal road profiles in space, sampled excitations in time, their names.

Modules (all SI; spatial frequency n in cycles/m, PSD Gd in m^3 = m^2/(cycles/m)):

- :mod:`~shockheat.road.base`: :class:`Road` (``elevation``, ``slope``, ``time_table``, ``psd``,
  ``describe``), :class:`RoadTable` (what the core interpolates), :class:`FlatRoad`;
- :mod:`~shockheat.road.iso8608`: :func:`iso8608_psd`, :func:`iso8608_gd0`, the class letters;
- :mod:`~shockheat.road.harmonic`: :class:`HarmonicRoad` (sum of sines; ``from_psd``,
  ``iso8608``), :func:`polyharmonic_good_asphalt`;
- :mod:`~shockheat.road.periodic`: :class:`PeriodicHarmonicRoad` (repeats after a stated length);
- :mod:`~shockheat.road.measured`: :class:`MeasuredProfile` (z(x) from a file or arrays);
- :mod:`~shockheat.road.excitation`: :class:`MeasuredExcitation` (zr(t) sampled in time, with a
  smoothing derivative);
- :mod:`~shockheat.road.time_defined`: :class:`TimeDefinedRoad` (one zr(t) at every speed);
- :mod:`~shockheat.road.envelope`: :class:`EnvelopedRoad`, :func:`enveloped` (tyre contact patch);
- :mod:`~shockheat.road.plausibility`: bounds on the speed and the road's roughness that refuse
  mistyped input (:data:`MAX_SPEED`, :data:`MAX_ROUGHNESS_RMS`);
- :mod:`~shockheat.road.names`: :func:`parse_road_name`, the one road-name grammar of the
  command line and the reproduction study;
- :mod:`~shockheat.road.table_cache`: :func:`cached_time_table`, each road's table built once
  per drive.
"""

from .base import FlatRoad, Road, RoadTable
from .envelope import EnvelopedRoad, enveloped
from .excitation import MeasuredExcitation, savgol_cutoff, savgol_window
from .harmonic import HarmonicRoad, polyharmonic_good_asphalt
from .iso8608 import ISO8608_CLASSES, ISO8608_N0, ISO8608_N_MAX, ISO8608_N_MIN, iso8608_gd0, iso8608_psd
from .measured import MeasuredProfile
from .names import RoadName, parse_road_name, road_from_name
from .periodic import PeriodicHarmonicRoad
from .plausibility import MAX_ROUGHNESS_RMS, MAX_SPEED, check_drive_speed, check_road_roughness, road_roughness
from .table_cache import cached_time_table, clear_table_cache
from .time_defined import TimeDefinedRoad

__all__ = [
    "ISO8608_CLASSES",
    "ISO8608_N0",
    "ISO8608_N_MAX",
    "ISO8608_N_MIN",
    "MAX_ROUGHNESS_RMS",
    "MAX_SPEED",
    "EnvelopedRoad",
    "FlatRoad",
    "HarmonicRoad",
    "MeasuredExcitation",
    "MeasuredProfile",
    "PeriodicHarmonicRoad",
    "Road",
    "RoadName",
    "RoadTable",
    "TimeDefinedRoad",
    "cached_time_table",
    "check_drive_speed",
    "check_road_roughness",
    "clear_table_cache",
    "enveloped",
    "iso8608_gd0",
    "iso8608_psd",
    "parse_road_name",
    "polyharmonic_good_asphalt",
    "road_from_name",
    "road_roughness",
    "savgol_cutoff",
    "savgol_window",
]
