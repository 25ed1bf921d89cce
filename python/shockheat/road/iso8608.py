"""ISO 8608 road classes: the displacement PSD of a class and its reference level.

Spatial frequency n in cycles/m, PSD Gd in m^3 = m^2/(cycles/m), one-sided.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from .base import FloatArray

__all__ = ["ISO8608_CLASSES", "ISO8608_N0", "ISO8608_N_MAX", "ISO8608_N_MIN", "iso8608_gd0", "iso8608_psd"]

#: ISO 8608:2016 road classes, from A (very good) to H (very poor).
ISO8608_CLASSES: tuple[str, ...] = ("A", "B", "C", "D", "E", "F", "G", "H")
#: ISO 8608 reference spatial frequency n0 [cycles/m].
ISO8608_N0: float = 0.1
#: Lower end of the ISO 8608 classification band [cycles/m] (wavelength ~ 91 m).
ISO8608_N_MIN: float = 0.011
#: Upper end of the ISO 8608 classification band [cycles/m] (wavelength ~ 0.35 m).
ISO8608_N_MAX: float = 2.83


def iso8608_gd0(road_class: str) -> float:
    """Geometric-mean displacement PSD Gd(n0) [m^3] of an ISO 8608 road class.

    Gd(n0) = 16 * 4**k * 1e-6 m^3 for classes A..H (k = 0..7), at n0 = 0.1 cycles/m
    (ISO 8608:2016 road classification, class geometric means: A 16, B 64, C 256, ... H 262144
    x 1e-6 m^3; the table and equation numbers differ between the 1995 and 2016 editions).
    These are the class *centres*, not the class upper limits (which are twice as large).

    Raises ValueError for anything other than one letter A..H (case-insensitive).
    """
    if not isinstance(road_class, str) or road_class.strip().upper() not in ISO8608_CLASSES:
        raise InputError(
            f"unknown ISO 8608 road class {road_class!r}; expected one of "
            f"{', '.join(ISO8608_CLASSES)} (A very good ... H very poor)"
        )
    k = ISO8608_CLASSES.index(road_class.strip().upper())
    return 16.0 * 4.0**k * 1e-6


def iso8608_psd(n: ArrayLike, road_class: str, waviness: float = 2.0) -> FloatArray:
    """One-sided displacement PSD Gd(n) [m^3] of an ISO 8608 road class.

    Gd(n) = Gd(n0) * (n / n0)**(-w),   n0 = 0.1 cycles/m,  w = waviness [-]
    (ISO 8608:2016, fitted PSD of the road classification, with the class geometric mean Gd(n0)
    of :func:`iso8608_gd0`).

    Parameters
    ----------
    n : spatial frequency [cycles/m], > 0.
    road_class : "A".."H".
    waviness : w [-], 2 in ISO 8608's simplified classification.
    """
    gd0 = iso8608_gd0(road_class)
    n_arr = np.asarray(n, dtype=float)
    if not np.all(np.isfinite(n_arr)) or np.any(n_arr <= 0.0):
        raise InputError("iso8608_psd: spatial frequency n [cycles/m] must be finite and > 0")
    if not math.isfinite(waviness):
        raise InputError(f"iso8608_psd: waviness must be finite, got {waviness!r}")
    return gd0 * (n_arr / ISO8608_N0) ** (-float(waviness))
