"""Degradation of vibration parameters with mileage (paper eq. 11, Table 2)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ParameterError


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class DegradationFactors:
    """Factors ξ of Table 2 at ``reference_km``, with ξ = 1 at 0 km.

    ``spring`` (ξ1) scales c1, c2; ``damper`` (ξ2) the damper (see
    :attr:`~shockheat.parameters.ParameterSet.damper_degradation`); ``tyre`` (ξ3) c3, c4, c5.
    """

    spring: float = 0.95
    damper: float = 0.83
    tyre: float = 0.70
    reference_km: float = 200_000.0

    def __post_init__(self) -> None:
        for name in ("spring", "damper", "tyre"):
            value = getattr(self, name)
            if not (_is_number(value) and value > 0):
                raise ParameterError(f"degradation factor {name} must be a finite number > 0, got {value!r}",
                                     key=f"degradation.{name}")  # fmt: skip
        if not (_is_number(self.reference_km) and self.reference_km > 0):
            raise ParameterError(f"degradation reference_km must be a number of km > 0, got {self.reference_km!r}",
                                 key="degradation.reference_km")  # fmt: skip

    def at(self, mileage_km: float) -> dict[str, float]:
        """ξ for each element group after ``mileage_km`` [km] (eq. 11 with a straight line).

        ``ξ(τ) = 1 - (1 - ξ_ref) τ / τ_ref``. The paper gives the line between 0 and 200 000 km
        only; past ``reference_km`` the same line is extrapolated (our reading, stated in the
        docs), and a mileage at which any factor would reach zero is refused.
        """
        if not _is_number(mileage_km) or mileage_km < 0:
            raise ParameterError(f"mileage must be a finite number of km >= 0, got {mileage_km!r}", key="mileage_km")
        fraction = mileage_km / self.reference_km
        factors = {name: 1.0 - (1.0 - getattr(self, name)) * fraction for name in ("spring", "damper", "tyre")}
        spent = [name for name, xi in factors.items() if xi <= 0]
        if spent:
            raise ParameterError(
                f"at {mileage_km:g} km the linear degradation of {', '.join(spent)} reaches zero; "
                "the straight line of eq. 11 cannot be extrapolated that far",
                key="mileage_km",
            )
        return factors
