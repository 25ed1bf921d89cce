"""Does a run stay in the range where the model describes a real car? One check, run by run.

The quarter car of Demić et al. integrates happily through states no car reaches. These checks
find them from the output channels, segment by segment (so a streamed run needs no record of
its own), and say so in words:

- the wheel falling past the second zero of force D* of the tyre cubic read from equilibrium
  (eq. 4 literally) into the cubic's far rest point near D = -0.99 m: a regime the model
  allows but no tyre has;
- the tyre in tension: the contact force ``(m1 + m2) g - F_t`` below zero, where a real wheel
  would lift off (the base model has no lift-off; the effect ``tyre_lift_off`` adds it);
- suspension travel ``|dz|`` beyond :data:`TRAVEL_LIMIT` (no bump or rebound stops modelled);
- the damper injecting energy: ``P = F_sh dv < 0`` for more than :data:`INJECTION_NOISE` of the
  damper's absolute work (a dissipative damper never does; the literal Table 1 law does).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

__all__ = ["INJECTION_NOISE", "TRAVEL_LIMIT", "RangeFindings", "RangeMonitor", "tyre_second_zero"]

#: Suspension travel |dz| [m] beyond which a run is a runaway (no stops are modelled).
TRAVEL_LIMIT = 0.2
#: Share of the damper's absolute work ∫|P| dt done on the car (∫ min(P, 0) dt) [-] above which
#: the damper is said to inject energy: far above round-off of F_sh·dv, far below any real injection.
INJECTION_NOISE = 1e-6


def tyre_second_zero(c3: float, c4: float, c5: float) -> float | None:
    """The negative root D* [m] nearest 0 of c3 + c4 D + c5 D^2 (the equilibrium-referenced tyre
    cubic's second zero of force, a spurious rest point), or None if it has none."""
    if c5 == 0:
        roots = [-c3 / c4] if c4 != 0 else []
    else:
        discriminant = c4 * c4 - 4.0 * c5 * c3
        if discriminant < 0:
            return None
        # the root of larger magnitude first, the other from Vieta's c3 / c5 (no cancellation)
        q = -0.5 * (c4 + math.copysign(math.sqrt(discriminant), c4))
        roots = [q / c5, c3 / q] if q != 0 else [0.0]
    negative = [r for r in roots if r < 0]
    return max(negative) if negative else None


@dataclass
class RangeFindings:
    """What :class:`RangeMonitor` found over a run (from sample ``start`` on, except ``fell_at``).

    ``nonfinite``: the first channel holding NaN or inf, or None; ``d_star`` [m] the tyre cubic's
    second zero (equilibrium reference only); ``fell_at`` [s] the first time D < D* (from the
    start of the run); ``settled_far``: the mean D over the last 10 % of the samples is below D*;
    ``tail_mean_D`` [m] that mean; ``below_share``, ``tension_share`` [-] the fractions of samples
    with D < D* and with the tyre in tension; ``max_travel`` [m] the largest |dz|;
    ``negative_share`` [-] the fraction of samples with P < 0; ``injected_share`` [-]
    -∑min(P, 0) / ∑|P|.
    """

    nonfinite: str | None = None
    d_star: float | None = None
    fell_at: float | None = None
    settled_far: bool = False
    tail_mean_D: float = math.nan
    below_share: float = 0.0
    tension_share: float = 0.0
    max_travel: float = 0.0
    negative_share: float = 0.0
    injected_share: float = 0.0

    @property
    def fell(self) -> bool:
        """The wheel settled in the tyre cubic's far rest point."""
        return self.settled_far and self.fell_at is not None

    def tyre_flags(self) -> list[str]:
        """The tyre's findings in words (the far rest point, D below D*, tension)."""
        flags: list[str] = []
        if self.d_star is not None and self.fell_at is not None:
            if self.settled_far:
                flags.append(f"fell into the tyre cubic's far rest point at t = {self.fell_at:.2f} s (D < D* = "
                             f"{self.d_star * 1e3:.2f} mm; mean D over the last 10 % {self.tail_mean_D * 1e3:.0f} mm)")  # fmt: skip
                return flags
            flags.append(
                f"D below the tyre cubic's second zero {self.d_star * 1e3:.2f} mm for {100 * self.below_share:.2f} % of the time"
            )
        if self.tension_share > 0:
            flags.append(f"tyre in tension (would lift off) for {100 * self.tension_share:.2f} % of the time")
        return flags

    def travel_flags(self) -> list[str]:
        """Travel beyond :data:`TRAVEL_LIMIT`, in words (starting with ``runaway``)."""
        if self.max_travel > TRAVEL_LIMIT:
            return [f"runaway: suspension travel {self.max_travel * 1e3:.0f} mm (no stops are modelled)"]
        return []

    def warnings(self) -> list[str]:
        """Every finding, one sentence each; empty for a run in the physical range."""
        found = [f"non-finite values in {self.nonfinite}"] if self.nonfinite else []
        found += self.tyre_flags() + self.travel_flags()
        if self.injected_share > INJECTION_NOISE:
            found.append(
                f"the damper injects energy: F_sh*dv < 0 for {100 * self.negative_share:.2f} % of the time, "
                f"{100 * self.injected_share:.2f} % of its absolute work (a passive damper only dissipates)"
            )
        return found


@dataclass
class RangeMonitor:
    """Accumulates the checks over a run's output, one block of consecutive samples at a time.

    ``parameters``: the run's model parameter values [SI] by name (m1, m2, g, c3, c4, c5);
    ``tyre_reference``: ``"equilibrium"`` or ``"free_radius"``; ``n_samples``: the samples the
    run will have; ``start``: the first sample of the analysed part (earlier samples count only
    for the time the wheel first fell).
    """

    parameters: Mapping[str, float]
    tyre_reference: str
    n_samples: int
    start: int = 0
    _seen: int = 0
    _counted: int = 0
    _below: int = 0
    _tension: int = 0
    _negative: int = 0
    _tail_sum: float = 0.0
    _tail_count: int = 0
    _negative_work: float = 0.0
    _absolute_work: float = 0.0
    _findings: RangeFindings = field(default_factory=RangeFindings)

    def __post_init__(self) -> None:
        p = self.parameters
        if self.tyre_reference == "equilibrium":
            self._findings.d_star = tyre_second_zero(p["c3"], p["c4"], p["c5"])
        self._static_load = (p["m1"] + p["m2"]) * p["g"]  # [N], the tyre's force at rest
        self._tail_from = self.n_samples - max(1, (self.n_samples - self.start) // 10)

    def update(
        self, first: int, t: np.ndarray, channels: Mapping[str, np.ndarray], all_finite: bool | None = None
    ) -> None:
        """Take samples ``first .. first + len(t) - 1`` (``t`` [s]; channels D, F_t, dz, P in SI).
        ``all_finite``: the caller's test of every channel at once (None: each is tested here)."""
        found = self._findings
        if first != self._seen:
            raise ValueError(f"samples must come in order: expected sample {self._seen}, got {first}")
        self._seen += t.size
        if found.nonfinite is None and not all_finite:
            for name, values in channels.items():
                if not np.all(np.isfinite(values)):
                    found.nonfinite = name
                    break
        D = channels["D"]
        if found.d_star is not None and found.fell_at is None and np.any(D < found.d_star):
            found.fell_at = float(t[np.argmax(D < found.d_star)])
        skip = max(0, self.start - first)
        if skip >= t.size:
            return
        D, P = D[skip:], channels["P"][skip:]
        self._counted += D.size
        if found.d_star is not None:
            self._below += int(np.count_nonzero(D < found.d_star))
        self._tension += int(np.count_nonzero(self._static_load - channels["F_t"][skip:] < 0))
        found.max_travel = max(found.max_travel, float(np.max(np.abs(channels["dz"][skip:]))))
        self._negative += int(np.count_nonzero(P < 0))
        self._negative_work -= float(np.sum(np.minimum(P, 0.0)))
        self._absolute_work += float(np.sum(np.abs(P)))
        tail = D[max(0, self._tail_from - (first + skip)) :]
        self._tail_sum += float(np.sum(tail))
        self._tail_count += tail.size

    def findings(self) -> RangeFindings:
        """The findings over the samples taken so far."""
        found = self._findings
        n = max(self._counted, 1)
        found.below_share = self._below / n
        found.tension_share = self._tension / n
        found.negative_share = self._negative / n
        found.injected_share = self._negative_work / self._absolute_work if self._absolute_work > 0 else 0.0
        found.tail_mean_D = self._tail_sum / self._tail_count if self._tail_count else math.nan
        found.settled_far = found.d_star is not None and found.tail_mean_D < found.d_star
        return found
