"""A batch's outcome: the results that ran, and for each scenario that did not, why.

One scenario whose integration fails, or whose sigma_dz iteration does not converge, does not
lose the batch: :func:`~shockheat.simulation.simulate_many` returns a :class:`BatchResult`, a
sequence in the order of the scenarios holding a :class:`~shockheat.simulation.SimulationResult`
or a :class:`SimulationFailure` at each place.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import NoReturn, overload

from ..errors import ShockheatError
from .result import SimulationResult

__all__ = ["BatchError", "BatchResult", "SigmaDzConvergenceError", "SimulationFailure"]


class SigmaDzConvergenceError(ShockheatError, RuntimeError):
    """The sigma_dz iteration (sigma_dz = std of dz, found by re-simulating) did not converge.

    ``flag`` is ``"sigma_dz_not_converged"``; ``t`` [s] the end of the drive (every pass ran to it).
    """

    flag = "sigma_dz_not_converged"

    def __init__(self, message: str, t: float = math.nan) -> None:
        super().__init__(message)
        self.t = t


class BatchError(ShockheatError, RuntimeError):
    """Scenarios of a batch failed (raised by :meth:`BatchResult.raise_for_failures`)."""

    def __init__(self, failures: Sequence[SimulationFailure]) -> None:
        self.failures = list(failures)
        super().__init__(f"{len(self.failures)} scenario(s) failed: " + "; ".join(str(f) for f in self.failures))


@dataclass(frozen=True)
class SimulationFailure:
    """A scenario of a batch that did not give a result.

    ``index``: its place in the batch; ``label``: the scenario's label (or a description of it);
    ``cause``: what went wrong, in words; ``t`` [s]: the simulated time reached when it failed
    (NaN when no time applies); ``flag``: the core's failure flag (e.g. ``"CV_TOO_MUCH_WORK"``,
    ``"nonfinite"``) or ``"sigma_dz_not_converged"``; ``error``: the exception itself.
    """

    index: int
    label: str
    cause: str
    t: float
    flag: str
    error: Exception

    def __str__(self) -> str:
        return f"{self.label}: {self.cause}"

    def as_exception(self) -> Exception:
        """The failure as an exception whose message names the scenario: a ``SolverError`` or a
        :class:`SigmaDzConvergenceError` anew with the label (``t`` and ``flag`` kept); any other
        error (its message names its own source) as it was raised."""
        error = self.error
        if type(error).__name__ == "SolverError":
            return type(error)(str(self), self.t, self.flag)
        if isinstance(error, SigmaDzConvergenceError):
            return SigmaDzConvergenceError(str(self), self.t)
        return error

    def reraise(self) -> NoReturn:
        """Raise :meth:`as_exception` (chained to the original error where it is a new one)."""
        error = self.as_exception()
        if error is self.error:
            raise error
        raise error from self.error

    @classmethod
    def of(cls, index: int, label: str, error: Exception) -> SimulationFailure:
        """The failure of scenario ``index`` from the exception that stopped it."""
        t = float(getattr(error, "t", math.nan))
        flag = str(getattr(error, "flag", "") or type(error).__name__)
        return cls(index, label, str(error), t, flag, error)


class BatchResult(Sequence["SimulationResult | SimulationFailure"]):
    """The outcome of a batch, in the order of its scenarios.

    Each item is a :class:`SimulationResult` or a :class:`SimulationFailure`; ``failures`` maps
    the index of every failed scenario to its failure, ``results`` lists the results that ran
    (in order); ``ok`` is True when every scenario ran.
    """

    def __init__(self, items: Sequence[SimulationResult | SimulationFailure]) -> None:
        self._items = list(items)

    @overload
    def __getitem__(self, index: int) -> SimulationResult | SimulationFailure: ...
    @overload
    def __getitem__(self, index: slice) -> list[SimulationResult | SimulationFailure]: ...
    def __getitem__(
        self, index: int | slice
    ) -> SimulationResult | SimulationFailure | list[SimulationResult | SimulationFailure]:
        return self._items[index]

    def __len__(self) -> int:
        return len(self._items)

    def __iter__(self) -> Iterator[SimulationResult | SimulationFailure]:
        return iter(self._items)

    def __repr__(self) -> str:
        return f"BatchResult({len(self.results)} results, {len(self.failures)} failures)"

    @property
    def failures(self) -> dict[int, SimulationFailure]:
        return {i: item for i, item in enumerate(self._items) if isinstance(item, SimulationFailure)}

    @property
    def results(self) -> list[SimulationResult]:
        return [item for item in self._items if isinstance(item, SimulationResult)]

    @property
    def ok(self) -> bool:
        return not self.failures

    def raise_for_failures(self) -> list[SimulationResult]:
        """Every result, or :class:`BatchError` naming each failed scenario and its cause."""
        if self.failures:
            raise BatchError(list(self.failures.values()))
        return self.results
