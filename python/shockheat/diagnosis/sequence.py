"""Add effects one at a time and watch the error fall: base → + effect → + effect.

:func:`model_sequence` fits the base model's free parameters, then the model with the first
effect added (its switch parameters free too), then with the second, each on the training blocks
of every record (:func:`~shockheat.diagnosis.selection.blocked_split`), started from the fit
before it; every model is weighted by the baseline's noise levels, so the errors compare. The
figure :func:`sequence_figure` shows the training and held-out NRMSE across the sequence with the
noise floor.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..io import Measurement
from ..plots import new_figure, save_figure
from .candidates import switches
from .fitting import ModelFit, base_fit, fit_model, load_records, noise_floor_nrmse
from .steps import SMALL_STEP, ordered

__all__ = ["ModelSequence", "error_figure", "model_sequence", "sequence_figure"]


@dataclass
class ModelSequence:
    """The fits of the sequence (``fits[0]`` the base model) and the noise floor [-]."""

    fits: list[ModelFit]
    noise_floor: float

    def labels(self) -> list[str]:
        """``base``, then per fit the effect it added (``+ name``) or dropped (``- name``)."""
        out = ["base"]
        for before, after in zip(self.fits, self.fits[1:]):
            added = [e for e in after.effects if e not in before.effects]
            dropped = [e for e in before.effects if e not in after.effects]
            out.append(" ".join([f"+ {e}" for e in added] + [f"- {e}" for e in dropped]) or "refit")
        return out

    def as_dict(self) -> dict[str, Any]:
        """Per model: its effects, training and held-out NRMSE, the fitted free values [SI]."""
        return {
            "noise_floor_nrmse": self.noise_floor,
            "models": [{"step": label, "effects": list(f.effects), "train_nrmse": f.combined_nrmse("train"),
                        "heldout_nrmse": f.combined_nrmse("held"),
                        "values": {n: f.values[n] for n in f.free}} for label, f in zip(self.labels(), self.fits)],
        }  # fmt: skip


def model_sequence(
    data: Sequence[str | os.PathLike[str] | Measurement],
    add: Sequence[str],
    free: Sequence[str],
    *,
    vehicle: Any = None,
    kind: str | None = None,
    progress: Callable[[str], None] | None = None,
) -> ModelSequence:
    """Fit base → base + ``add[0]`` → ... on ``data``; ``free`` the base parameters fitted."""
    say = progress or (lambda message: None)
    _, experiments = load_records(data, kind)
    for name in add:
        switches(name)  # an unknown or untestable effect stops here, before any work
    say(f"fitting {', '.join(free)} (base model)")
    records, base = base_fit(experiments, vehicle, free)
    fits = [base]
    for name in add:
        before = fits[-1]
        effects = ordered((*before.effects, name))
        start = dict(before.values)
        start.update({s.name: s.off + SMALL_STEP * (s.default - s.off) for s in switches(name)})
        names = tuple(before.free) + tuple(s.name for s in switches(name))
        say(f"fitting with {' + '.join(effects)}")
        fits.append(fit_model(records.problem(effects, names, start), records.channels))
    return ModelSequence(fits, noise_floor_nrmse(fits[-1]))


def error_figure(sequence: ModelSequence) -> Figure:
    """The training and held-out NRMSE [-] across the sequence, with the noise floor."""
    fig = new_figure(6, 3.5)
    ax = fig.add_subplot(1, 1, 1)
    labels = sequence.labels()
    x = np.arange(len(sequence.fits))
    ax.plot(x, [f.combined_nrmse("train") for f in sequence.fits], "o-", label="training blocks")
    ax.plot(x, [f.combined_nrmse("held") for f in sequence.fits], "s-", label="held-out blocks")
    ax.axhline(sequence.noise_floor, color="0.4", ls="--", lw=1, label="noise floor")
    ax.set_xticks(x, labels)
    ax.set_ylabel("NRMSE [-]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def sequence_figure(sequence: ModelSequence, path: str | os.PathLike[str]) -> Path:
    """:func:`error_figure` written as a PNG at ``path``."""
    return save_figure(error_figure(sequence), Path(path), dpi=100)
