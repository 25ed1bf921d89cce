"""A progress line for long runs: simulated time against total, and the rate, on stderr.

A :class:`ProgressBar` is the ``progress(simulated, total)`` callback of
:func:`~shockheat.simulation.simulate_many` and :func:`~shockheat.simulation.simulate_to_file`.
It stays silent for runs that end within ``delay`` seconds of wall time, and, unless asked
(``enabled=True``), when the stream is not a terminal.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["ProgressBar"]


class ProgressBar:
    """``simulated 1200.0 / 3600.0 s  33 %  410 s/s  eta 6 s`` rewritten in place on ``stream``.

    ``enabled``: True always draws, False never, None (default) only when ``stream`` is a
    terminal; ``delay`` [s]: wall time before the first line; ``interval`` [s]: least wall time
    between redraws; ``width``: characters of the bar.
    """

    def __init__(
        self,
        stream: TextIO | None = None,
        enabled: bool | None = None,
        delay: float = 2.0,
        interval: float = 0.2,
        width: int = 24,
    ) -> None:
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.enabled = enabled if enabled is not None else bool(isatty and isatty())
        self.delay, self.interval, self.width = delay, interval, width
        self._start = time.perf_counter()
        self._last_draw = -float("inf")
        self.drawn = False

    def __call__(self, simulated: float, total: float) -> None:
        """Report ``simulated`` of ``total`` seconds of simulated time done."""
        if not self.enabled:
            return
        now = time.perf_counter()
        elapsed = now - self._start
        if elapsed < self.delay or (now - self._last_draw < self.interval and simulated < total):
            return
        self._last_draw = now
        self.stream.write("\r" + self.line(simulated, total, elapsed))
        self.stream.flush()
        self.drawn = True

    def line(self, simulated: float, total: float, elapsed: float) -> str:
        """The progress line for ``simulated`` of ``total`` [s] after ``elapsed`` [s] of wall time."""
        share = min(1.0, simulated / total) if total > 0 else 1.0
        filled = int(round(share * self.width))
        rate = simulated / elapsed if elapsed > 0 else float("inf")
        eta = (total - simulated) / rate if rate > 0 else float("inf")
        return (
            f"[{'#' * filled}{'.' * (self.width - filled)}] simulated {simulated:.1f} / {total:.1f} s "
            f"{100 * share:3.0f} %  {rate:.3g} s/s  eta {eta:.0f} s"
        )

    def close(self) -> None:
        """End the line (if one was drawn)."""
        if self.drawn:
            self.stream.write("\n")
            self.stream.flush()
            self.drawn = False
