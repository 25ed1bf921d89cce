"""Which physical effect the model lacks: baseline fit, failure location, screen, refits, verdict.

>>> from shockheat.diagnosis import diagnose
>>> result = diagnose(["rig.csv"])                       # doctest: +SKIP
>>> result.as_dict()["verdict"]["effects"]               # doctest: +SKIP

The steps, every decision a test at the false-alarm probability α = :data:`ALPHA`:

1. **baseline**: the base model's free parameters (:data:`DEFAULT_FREE` per kind, or ``free``)
   fitted on the training blocks of every record (contiguous blocks, alternately training and
   held out, :func:`~shockheat.diagnosis.selection.blocked_split`); then the failure location of
   :func:`~shockheat.compare.compare` at the fitted values.
2. **screen**: the score test (:mod:`~shockheat.diagnosis.score`) of every registered effect that
   applies to the kind, at its ``off`` values, from one simulation with sensitivities for every
   candidate's switch parameters at once. A switch whose Jacobian column vanishes at ``off`` (a
   law switched by an if-else, a gap not reached) is tested at a small step from off,
   :data:`SMALL_STEP` of the way to its default, in one more simulation. An effect that begins
   at a threshold (an end stop's free travel, :attr:`~shockheat.model.Effect.thresholds`) is
   tested at several levels of it instead, the most significant counted with a Bonferroni factor
   (:mod:`~shockheat.diagnosis.threshold_screen`), and refitted with the level free from there:
   at the declared level alone the score vanishes where the fitted motion does not reach it,
   whatever the switch. The screen is a cheap
   filter: candidates with a score p-value under :data:`SCREEN_ALPHA` are refitted, the
   :data:`MAX_REFITS` most significant first.
3. **refits and acceptance**: each promising effect is added and refitted (its switches free,
   started at the screen's Gauss–Newton step, the base parameters free again). It is accepted
   when all hold: the LR test with effective samples rejects the smaller model at α/m (m the
   candidates refitted in the round, Bonferroni); ΔBIC with n_eff is negative; the held-out error
   falls beyond noise (forecast encompassing, p < α, or from a held-out residual significantly
   above the noise to one that is not); the 95 % interval of at least one switch excludes
   ``off``; and the fall agrees with the located failure (the fall per sample inside the located
   samples is not significantly smaller than outside, p ≥ α, or there is no evidence, or the
   candidate leaves no excess over the noise in the located held-out samples: it removed the
   failure there, wherever else it helped too, or no failure is left anywhere).
   When no screened candidate is accepted and the model still fails materially (its held-out
   residual significantly above the noise and its NRMSE more than 10 % above the floor), every
   candidate not yet refitted is refitted from its declared default magnitude (the score test
   is local: base parameters that absorbed part of an effect can turn its slope at off away).
   When still none is accepted and the model still fails materially, the failure may be that of
   several missing effects, each of which removes less of the located failure than of the rest
   and so fails the agreement alone: the candidate of least ΔBIC that passed every other test and
   removes a significant part of the located failure (its fall there, p < α) is accepted, marked
   so (:func:`~shockheat.diagnosis.steps.part_of_the_failure`), and the next round looks for the
   rest; the backward check below drops it should it turn out not to be needed.
   A candidate that passes is confirmed against the smaller model refitted from its solution
   with the effect at off (where that fits better, the optimizer had stopped short, and the fall
   the base parameters reach alone is not credited to the effect).
   The accepted candidate with the lowest BIC joins the model (refitted once more from its own
   solution: the trust-region solver may stop short when a new effect moves the base parameters far), and the screen runs again on the
   remaining effects (greedy forward addition), up to :data:`MAX_EFFECTS` rounds. After each
   addition every effect accepted before is checked backward: the model without it is refitted,
   and it must pass the acceptance tests against that model again, or it is dropped (an effect
   that stood in for a later one, e.g. a friction absorbing a blow-off knee, is not kept); after
   a drop the new effect is checked the same way (it was accepted beside the dropped one).
4. **verdict**: the effects found with their parameters ± 95 % CI and the held-out error before
   and after; or no missing effect; or, when the baseline's held-out error exceeds the noise
   floor (a one-sided test of the weighted mean square against 1 with n_eff, p < α) and the
   comparison flagged a view but no effect was accepted, "a located failure no registered effect
   explains" with the residual characterised (:func:`~shockheat.diagnosis.located.characterise`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..compare.comparison import Comparison, compare
from ..compare.prediction import DEFAULT_VEHICLE
from ..io import Measurement
from .acceptance import ALPHA
from .candidates import applicable_effects, requirements_met
from .fitting import ModelFit, base_fit, load_records, noise_floor_nrmse
from .located import located_samples
from .sequence import ModelSequence
from .steps import (
    MAX_EFFECTS,
    MAX_REFITS,
    SCREEN_ALPHA,
    SMALL_STEP,
    Candidate,
    free_values,
    part_of_the_failure,
    polished,
    refit,
    restarts,
    screen,
    still_needed,
    verdict,
)
from .threshold_screen import THRESHOLD_FRACTIONS

__all__ = ["DEFAULT_FREE", "Diagnosis", "diagnose", "load_records"]

#: Base parameters fitted by default, per kind: the body mass, spring, damper slopes and tyre
#: stiffness a vehicle's channels tell apart; a dyno's damper slopes and its force at rest k1
#: (which also takes up a load-cell offset).
DEFAULT_FREE: dict[str, tuple[str, ...]] = {
    "vehicle": ("m2", "c1", "k_rebound", "k_compression", "c3"),
    "damper_dyno": ("k_rebound", "k_compression", "k1"),
}

Progress = Callable[[str], None]


@dataclass
class Diagnosis:
    """The outcome of :func:`diagnose` (see :meth:`as_dict` for the JSON layout)."""

    kind: str
    sources: list[str]
    baseline: ModelFit
    sequence: list[ModelFit]
    candidates: list[Candidate]
    comparisons: list[Comparison]
    verdict: dict[str, Any]
    timings: dict[str, float]
    noise_floor: float

    def as_dict(self) -> dict[str, Any]:
        """``{"baseline": {"nrmse": ..}, "candidates": [{"effect", "accepted", "params", "ci95",
        "heldout_nrmse", "delta_bic", ..}], "verdict": {"effects", "error_before", "error_after",
        ..}}`` plus the model sequence, the noise floor, timings and the method's constants; NRMSEs
        are held-out unless named ``train_``, values SI; ``delta_bic`` is against the model the
        candidate was added to (the base model in the first round); candidates in the order of
        :func:`ranked`."""
        b = self.baseline
        return {
            "baseline": {"nrmse": b.combined_nrmse("held"), "train_nrmse": b.combined_nrmse("train"),
                         "nrmse_by_channel": b.nrmse("held"), "free": list(b.free), "values": dict(free_values(b)),
                         "ci95": {n: list(b.ci95[n]) for n in b.free if n in b.ci95}},
            "candidates": [c.as_dict() for c in ranked(self.candidates)],
            "verdict": self.verdict,
            "kind": self.kind,
            "sources": self.sources,
            "sequence": ModelSequence(self.sequence, self.noise_floor).as_dict()["models"],
            "noise_floor_nrmse": self.noise_floor,
            "timings_s": self.timings,
            "method": {"alpha": ALPHA, "screen_alpha": SCREEN_ALPHA, "max_refits": MAX_REFITS,
                       "max_effects": MAX_EFFECTS, "small_step": SMALL_STEP,
                       "threshold_fractions": list(THRESHOLD_FRACTIONS)},
        }  # fmt: skip


def ranked(candidates: Sequence[Candidate]) -> list[Candidate]:
    """The candidates in the diagnosis's ranking: the accepted (in the order they joined), then
    the refitted by ΔBIC (lowest first), then the rest by their score p-value."""

    def key(c: Candidate) -> tuple[int, float, float]:
        if c.accepted:
            return (0, float(c.round), 0.0)
        if c.refitted and c.tests:
            return (1, float(c.tests["delta_bic"]), 0.0)
        return (2, c.score.p_value, -c.score.statistic)

    return sorted(candidates, key=key)


def diagnose(
    data: Sequence[str | os.PathLike[str] | Measurement],
    vehicle: Any = None,
    free: Sequence[str] | None = None,
    *,
    kind: str | None = None,
    candidates: Sequence[str] | None = None,
    progress: Progress | None = None,
) -> Diagnosis:
    """Diagnose the model of ``vehicle`` (default: the first sidecar's, else the consistent set)
    against the measurement files ``data`` (see the module's description). ``free``: the base
    parameters fitted (default :data:`DEFAULT_FREE` of the kind); ``candidates``: the effects
    tried (default: every registered effect that applies to the kind and whose command inputs,
    if it has any, every record holds)."""
    say = progress or (lambda message: None)
    clock = {"baseline_fit": 0.0, "locate": 0.0, "screen": 0.0, "refits": 0.0}
    measurements, experiments = load_records(data, kind)
    kind = experiments[0].kind
    vehicle = vehicle if vehicle is not None else experiments[0].metadata.get("vehicle", DEFAULT_VEHICLE)
    free = tuple(free) if free is not None else DEFAULT_FREE[kind]
    common = set.intersection(*(set(e.channels) for e in experiments))
    pool = list(candidates) if candidates is not None else list(applicable_effects(kind, common))

    tic = time.perf_counter()
    say(f"baseline: fitting {', '.join(free)} on the training blocks of {len(experiments)} record(s)")
    records, baseline = base_fit(experiments, vehicle, free)
    clock["baseline_fit"] = time.perf_counter() - tic

    tic = time.perf_counter()
    say("baseline: locating the failure (compare's windows, bands, state bins, auxiliary channels)")
    comparisons = [compare(m, vehicle, (), kind=kind, settle=records.settle, parameters=free_values(baseline))
                   for m in measurements]  # fmt: skip
    located = _located(comparisons, baseline)
    clock["locate"] = time.perf_counter() - tic

    current, sequence, tried = baseline, [baseline], []
    for round_number in range(1, MAX_EFFECTS + 1):
        remaining = [e for e in pool if e not in current.effects and requirements_met(e, current.effects)]
        if not remaining:
            break
        tic = time.perf_counter()
        say(f"round {round_number}: screening {len(remaining)} effects by their score at off")
        screened = screen(records, current, remaining, round_number)
        clock["screen"] += time.perf_counter() - tic
        tried.extend(screened)
        promising = sorted((c for c in screened if c.score.p_value < SCREEN_ALPHA),
                           key=lambda c: (c.score.p_value, -c.score.statistic / c.score.degrees))  # fmt: skip
        promising = promising[:MAX_REFITS]
        tic = time.perf_counter()
        for c in promising:
            say(f"round {round_number}: refitting with {c.effect} (score p = {c.score.p_value:.2g})")
            refit(c, records, current, len(promising), located)
        accepted = [c for c in promising if c.accepted]
        second: list[Candidate] = []
        if not accepted:
            second = restarts(screened, current)
            for c in second:
                say(f"round {round_number}: the model still fails; refitting with {c.effect} from its default")
                refit(c, records, current, len(second), located)
            accepted = [c for c in second if c.accepted]
        if not accepted and (part := part_of_the_failure([*promising, *second], current)) is not None:
            say(f"round {round_number}: {part.effect} removes part of a failure of several effects")
            accepted = [part]
        clock["refits"] += time.perf_counter() - tic
        if not accepted:
            break
        best = min(accepted, key=lambda c: float(c.tests["delta_bic"]))
        for c in accepted:
            if c is not best:
                c.accepted = False
                c.failed.append(f"not the lowest BIC of the round ({best.effect})")
        assert best.fit is not None
        say(f"round {round_number}: accepted {best.effect}; refitting it from its own solution")
        tic = time.perf_counter()
        best.fit = polished(records, best.fit)
        clock["refits"] += time.perf_counter() - tic
        current = best.fit
        sequence.append(current)
        # every effect accepted before, then (when one of them was dropped) the new one itself:
        # it was accepted against a model that held the dropped effect
        checks = [c for c in tried if c.accepted and c is not best]
        while checks:
            earlier = checks.pop(0)
            tic = time.perf_counter()
            say(f"round {round_number}: checking that {earlier.effect} is still needed")
            reduced = still_needed(earlier, records, current, located, round_number)
            clock["refits"] += time.perf_counter() - tic
            if reduced is not None:
                say(f"round {round_number}: dropped {earlier.effect}")
                current = reduced
                sequence.append(current)
                if earlier is not best and best.accepted and all(c is not best for c in checks):
                    checks.append(best)

    floor = noise_floor_nrmse(current)
    result = verdict(baseline, current, tried, comparisons, floor)
    say(f"verdict: {result['finding']}")
    return Diagnosis(kind, [e.source for e in experiments], baseline, sequence, tried, comparisons, result,
                     clock, floor)  # fmt: skip


def _located(comparisons: Sequence[Comparison], fit: ModelFit) -> list[np.ndarray]:
    """Per series of ``fit``, the samples of the located failure (none for a channel the
    comparison lacks or whose samples do not line up)."""
    masks: dict[tuple[str, str], np.ndarray] = {}
    for c in comparisons:
        for channel, mask in located_samples(c).items():
            masks[(c.experiment.source, channel)] = mask
    out = []
    for s in fit.series:
        found = masks.get((s.source, s.channel))
        out.append(found if found is not None and found.size == s.measured.size else np.zeros(s.measured.size, bool))
    return out
