"""A fitting problem restricted to some of its rows: the training blocks of a held-out split.

:class:`RowView` presents a :class:`~shockheat.fit.FitProblem` to the estimator
(:func:`shockheat.fit.estimate`) with only the chosen rows of its stacked residual and Jacobian:
each file's whole record is still simulated (the state runs through the held-out blocks), but
only the training samples, of the chosen channels, are fitted. Within a (file, channel) series the
kept rows stay in time order, so each series is one contiguous slice of the restricted vector.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..fit import Evaluation, FitProblem

__all__ = ["RowView"]


class _FileView:
    """A file of the problem with only the chosen channels."""

    def __init__(self, setup: Any, channels: tuple[str, ...]) -> None:
        self._setup = setup
        self.channels = channels

    def __getattr__(self, name: str) -> Any:
        return getattr(self._setup, name)


class RowView:
    """``problem`` with only the rows ``rows`` (a boolean mask over its stacked residual)."""

    def __init__(self, problem: FitProblem, rows: NDArray[np.bool_]) -> None:
        if rows.shape != (problem.size,):
            raise ValueError(f"a row mask of shape {rows.shape} for a problem of {problem.size} rows")
        self.problem = problem
        self.rows = rows
        self.free = problem.free
        self.start = problem.start
        self.bounds = problem.bounds
        self.parameters = problem.parameters
        self.effects = problem.effects
        self.size = int(rows.sum())
        self._slices: list[dict[str, slice]] = [{} for _ in problem.files]
        at = 0
        for block in problem.blocks:
            n = int(rows[block.slice].sum())
            if n:
                self._slices[block.file][block.channel] = slice(at, at + n)
                at += n
        self.files = tuple(_FileView(f, tuple(self._slices[i])) for i, f in enumerate(problem.files))

    def channel_slices(self, file: int) -> dict[str, slice]:
        """The slice of each kept channel of file ``file`` in the restricted vector."""
        return dict(self._slices[file])

    def reweighted(self, evaluation: Evaluation) -> RowView:
        """This view itself: a diagnosis holds every model's noise levels at those of the base
        model's problem (:class:`~shockheat.diagnosis.fitting.Records`), so that the residuals of
        the models it compares are weighted alike; the estimator's re-estimation at its optimum
        is not taken."""
        return self

    def values(self, theta: Sequence[float] | np.ndarray) -> dict[str, float]:
        return self.problem.values(theta)

    def evaluate(self, values: Mapping[str, float] | None = None, wrt: Sequence[str] | None = None) -> Evaluation:
        """The problem's evaluation with only the kept rows."""
        ev = self.problem.evaluate(values, wrt)
        jacobian = None if ev.jacobian is None else ev.jacobian[self.rows]
        return replace(ev, residual=ev.residual[self.rows], jacobian=jacobian)
