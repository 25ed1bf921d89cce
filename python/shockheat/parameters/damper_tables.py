"""The damper a parameter file selects: ``[model] damper`` and, for the general characteristic,
its ``[damper]`` table.

``damper = "demic_belingardi"`` (the default) is the law of eq. 3 with its coefficients
``k1``..``k6`` under ``[values]`` and its readings under ``[damper]``. ``damper =
"piecewise_linear"`` is :class:`~shockheat.model.elements.PiecewiseLinearDamper`; its table is::

    [damper]
    knots_m_s = [0.1, 0.3]                       # interior knots of |dv| [m/s], increasing
    rebound_N_s_m = [2000.0, 1200.0, 600.0]      # slope of each segment in rebound [N*s/m], >= 0
    compression_N_s_m = [700.0, 400.0, 200.0]    # and in compression

(one slope more than knots per branch). No other key is accepted in that table, and ``[values]``
then holds no ``k1``..``k6``. Degradation scales the slopes like the force of eq. 3 (``F·ξ``).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..errors import ParameterError
from ..model.elements import PiecewiseLinearDamper, slope_names
from ..model.elements.piecewise_damper import MAX_SLOPE, check_knots

#: Values of ``[model] damper``.
DAMPER_LAWS = ("demic_belingardi", "piecewise_linear")
#: The keys of the ``[damper]`` table of the piecewise-linear damper.
PIECEWISE_KEYS = ("knots_m_s", "rebound_N_s_m", "compression_N_s_m")


@dataclass(frozen=True)
class PiecewiseDamperTable:
    """The piecewise-linear damper of a parameter set: interior knots [m/s] and the slopes of
    each branch's segments [N·s/m] (at 0 km; :meth:`model_values` degrades them)."""

    knots_m_s: tuple[float, ...]
    rebound_N_s_m: tuple[float, ...]
    compression_N_s_m: tuple[float, ...]

    def __post_init__(self) -> None:
        try:
            knots = check_knots(self.knots_m_s)
        except ValueError as err:
            raise ParameterError(str(err), key="damper.knots_m_s") from None
        object.__setattr__(self, "knots_m_s", knots)
        for key in ("rebound_N_s_m", "compression_N_s_m"):
            slopes = tuple(getattr(self, key))
            if len(slopes) != len(knots) + 1:
                raise ParameterError(
                    f"damper.{key} needs {len(knots) + 1} slopes (one more than knots_m_s), got {len(slopes)}",
                    key=f"damper.{key}",
                )
            for s in slopes:
                if isinstance(s, bool) or not isinstance(s, (int, float)) or not math.isfinite(s):
                    raise ParameterError(f"damper.{key} must hold finite numbers, got {s!r}", key=f"damper.{key}")
                if not 0 <= s <= MAX_SLOPE:
                    raise ParameterError(
                        f"damper.{key}: every slope must lie in [0, {MAX_SLOPE:g}] N*s/m (a negative slope would "
                        f"not be monotone or passive), got {s!r}",
                        key=f"damper.{key}",
                    )
            object.__setattr__(self, key, tuple(float(s) for s in slopes))

    @classmethod
    def from_table(cls, table: Any, source: str | None = None) -> PiecewiseDamperTable:
        """Read the ``[damper]`` table of a file (``source``), refusing unknown or missing keys."""
        if not isinstance(table, Mapping):
            raise ParameterError("[damper] must be a table", source=source, key="damper")
        for key in table:
            if key not in PIECEWISE_KEYS:
                nearest = difflib.get_close_matches(str(key), PIECEWISE_KEYS, n=1)
                hint = f" (did you mean {nearest[0]!r}?)" if nearest else ""
                raise ParameterError(
                    f"the piecewise_linear damper has no key {key!r}{hint}; its keys: {', '.join(PIECEWISE_KEYS)}",
                    source=source, key=f"damper.{key}",
                )  # fmt: skip
        missing = [k for k in PIECEWISE_KEYS if k not in table]
        if missing:
            raise ParameterError(f"[damper] misses {missing}", source=source, key=f"damper.{missing[0]}")
        for key in PIECEWISE_KEYS:
            if not isinstance(table[key], Sequence) or isinstance(table[key], str):
                raise ParameterError(f"damper.{key} must be an array of numbers", source=source, key=f"damper.{key}")
        try:
            return cls(tuple(table["knots_m_s"]), tuple(table["rebound_N_s_m"]), tuple(table["compression_N_s_m"]))
        except ParameterError as err:
            raise ParameterError(err.reason, source=source, key=err.key) from None

    def element(self) -> PiecewiseLinearDamper:
        """The model element of this characteristic."""
        return PiecewiseLinearDamper(self.knots_m_s)

    def model_values(self, damper_factor: float = 1.0) -> dict[str, float]:
        """The slopes by model-parameter name [N·s/m], times the damper's degradation factor."""
        rebound, compression = slope_names(len(self.knots_m_s) + 1)
        values = {n: s * damper_factor for n, s in zip(rebound, self.rebound_N_s_m)}
        values.update({n: s * damper_factor for n, s in zip(compression, self.compression_N_s_m)})
        return values

    def toml_entries(self) -> dict[str, list[float]]:
        """The ``[damper]`` table's entries."""
        return {
            "knots_m_s": list(self.knots_m_s),
            "rebound_N_s_m": list(self.rebound_N_s_m),
            "compression_N_s_m": list(self.compression_N_s_m),
        }
