"""The steps of a diagnosis after the baseline: screen, refit, backward check, verdict.

Each refit is decided by :func:`~shockheat.diagnosis.acceptance.acceptance_tests`. See :mod:`shockheat.diagnosis.diagnose` for what each step decides and on which statistic.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..compare.comparison import Comparison
from ..errors import ParameterError
from ..simulation.batch import SigmaDzConvergenceError
from .acceptance import ALPHA, acceptance_tests, excess_over_noise
from .candidates import Switch, switches, thresholds
from .fitting import ModelFit, Records, fit_model, jacobian_series, noise_floor_nrmse
from .located import characterise
from .score import ScoreTest, collinearity, orthogonal_to, score_test
from .threshold_screen import profiled_scores

__all__ = [
    "Candidate", "fitted_names", "ordered", "polished", "refit", "restarts", "screen", "still_needed",
    "verdict",
]  # fmt: skip

#: Score p-value under which a screened effect is refitted (a loose filter: acceptance decides).
SCREEN_ALPHA = 0.05
#: Effects refitted per round, and effects added in all.
MAX_REFITS = 3
MAX_EFFECTS = 3
#: Where a switch's Jacobian column vanishes at off, the fractions of the way from off to the
#: default at which it is evaluated instead: the first at which the model runs (a tenth is small
#: against the effect's realistic size; a stiff law, e.g. a series compliance, may need a larger
#: step before a fixed-step integrator is stable).
STEP_FRACTIONS = (0.1, 0.2, 0.4, 0.8, 1.0)
SMALL_STEP = STEP_FRACTIONS[0]
#: A Jacobian column is taken as vanishing below this fraction of the base columns' rms norm.
VANISHING = 1e-9
#: A switch whose Jacobian column keeps less than this share of its norm perpendicular to the
#: base parameters' columns (a correlation with their span above 0.999) acts, on these records,
#: as a change of the base parameters: the verdict lists it as indistinguishable from them.
CONFOUNDED = 0.05
#: A model whose combined held-out NRMSE is within this factor of its noise floor explains the
#: record as closely as a diagnosis is asked to (within 10 %): no restart from the defaults.
MATERIAL_EXCESS = 1.1


def run_failures() -> tuple[type[Exception], ...]:
    """How a run fails where the model does not run: the integrator gives up (the core's
    ``SolverError``, looked up when needed so that importing this module needs no compiled core),
    the deflection's standard deviation does not settle, the output is not finite."""
    from ..engine import SolverError

    return (SolverError, SigmaDzConvergenceError, ParameterError)


#: Effects that lag the force of the effects before them go last in a model's effect list.
_LAST = ("damper_compliance",)


@dataclass
class Candidate:
    """One effect tried: the screen's score test and, once refitted, its acceptance tests."""

    effect: str
    round: int
    score: ScoreTest
    screened_at: str
    step_fraction: float = 0.0
    levels: dict[str, float] = field(default_factory=dict)
    #: Refitted from the effect's declared (realistic) magnitude, the screen having found nothing
    #: acceptable while the model still fails (:func:`restarts`), rather than from the screen's step.
    from_default: bool = False
    #: The smallest share [-] of a switch column's norm left perpendicular to the base
    #: parameters' columns at the screen, and the base parameter its column is most parallel to.
    distinct: float = 1.0
    collinear_with: str = ""
    refitted: bool = False
    accepted: bool = False
    fit: ModelFit | None = None
    tests: dict[str, Any] = field(default_factory=dict)
    failed: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "effect": self.effect, "accepted": self.accepted, "round": self.round, "refitted": self.refitted,
            "score": {"statistic": self.score.statistic, "p_value": self.score.p_value, "at": self.screened_at},
            "refit_start": "the default" if self.from_default else "the screen's step",
            "distinct_from_base": self.distinct, "collinear_with": self.collinear_with,
            "params": {}, "ci95": {}, "heldout_nrmse": None, "delta_bic": None, "tests": self.tests,
            "failed": self.failed,
        }  # fmt: skip
        if self.fit is not None:
            names = fitted_names(self.effect)
            out["params"] = {n: self.fit.values[n] for n in names}
            out["ci95"] = {n: list(self.fit.ci95[n]) for n in names if n in self.fit.ci95}
            out["heldout_nrmse"] = self.fit.combined_nrmse("held")
            out["delta_bic"] = self.tests.get("delta_bic")
        return out


def ordered(effects: Sequence[str]) -> tuple[str, ...]:
    """``effects`` with those that lag the others' force (:data:`_LAST`) at the end."""
    return tuple(sorted(effects, key=lambda n: n in _LAST))


def fitted_names(effect: str) -> tuple[str, ...]:
    """The parameters of ``effect`` a refit frees: its switches, then its thresholds."""
    return tuple(s.name for s in switches(effect)) + tuple(t.name for t in thresholds(effect))


def _stack(blocks: Sequence[np.ndarray]) -> np.ndarray:
    return np.concatenate(list(blocks), axis=0)


def _split(stacked: np.ndarray, like: Sequence[np.ndarray]) -> list[np.ndarray]:
    edges = np.cumsum([b.shape[0] for b in like])[:-1]
    return list(np.split(stacked, edges, axis=0))


def screen(records: Records, current: ModelFit, remaining: Sequence[str], round_number: int) -> list[Candidate]:
    """The score test of every effect in ``remaining`` at its off values, at ``current``'s fit:
    one evaluation with every candidate's switches, one more for those whose columns vanish."""
    effects = ordered(tuple(current.effects) + tuple(remaining))
    table = {e: switches(e) for e in remaining}
    values = dict(current.values)
    for e in remaining:
        values.update({s.name: s.off for s in table[e]})
    problem = records.problem(effects, current.free, values)
    channels = records.channels
    names = [s.name for e in remaining for s in table[e]]
    wrt = list(current.free) + names
    residuals, jacobians = jacobian_series(problem, values, wrt, channels)
    nb = len(current.free)
    stacked = _stack(jacobians)
    base_scale = float(np.sqrt(np.mean(np.sum(stacked[:, :nb] ** 2, axis=0)))) if nb else 1.0
    columns = {e: [wrt.index(s.name) for s in table[e]] for e in remaining}
    vanished = [
        e for e in remaining if np.all(np.linalg.norm(stacked[:, columns[e]], axis=0) <= VANISHING * base_scale)
    ]
    # effects that begin at a threshold: profiled over its level instead (a step of the switch
    # does not make a stop that the motion never reaches show)
    starting = [e for e in remaining if thresholds(e)]
    profiled = profiled_scores(records, current, starting, ordered(tuple(current.effects) + tuple(starting)),
                               run_failures())  # fmt: skip
    vanished = [e for e in vanished if e not in profiled]
    stepped: tuple[list[np.ndarray], np.ndarray, list[str], float] | None = None
    if vanished:
        # the vanishing effects alone, at their small step: a model without the other candidates
        # and with only their columns costs less than the whole screen's
        near_effects = ordered(tuple(current.effects) + tuple(vanished))
        near_wrt = list(current.free) + [s.name for e in vanished for s in table[e]]
        for fraction in STEP_FRACTIONS:
            near = dict(current.values)
            for e in vanished:
                near.update({s.name: s.off + fraction * (s.default - s.off) for s in table[e]})
            try:
                near_problem = records.problem(near_effects, current.free, near)
                r_near, j_near = jacobian_series(near_problem, near, near_wrt, channels)
            except run_failures():  # a law too stiff for the integrator this close to off
                continue
            stepped = (r_near, _stack(j_near), near_wrt, fraction)
            break
    out = []
    for e in remaining:
        fraction = 0.0
        if e in profiled:
            found = profiled[e]
            where = "off, at the most significant of {} threshold levels ({}; p-value times {})".format(
                found.tried, ", ".join(f"{n} = {v:g}" for n, v in found.levels.items()), found.tried
            )
            out.append(Candidate(e, round_number, found.test, where, 0.0, dict(found.levels)))
            continue
        if e in vanished and stepped is not None:
            r, jac, fraction = stepped[0], stepped[1], stepped[3]
            where = f"a step of {fraction:g} of the way from off to the default"
            cols = [stepped[2].index(s.name) for s in table[e]]
        else:
            r, jac, where, cols = residuals, stacked, "off", columns[e]
        perpendicular = orthogonal_to(jac[:, :nb], jac[:, cols])
        test = score_test(r, _split(perpendicular, r), [s.direction for s in table[e]])
        distinct, collinear = collinearity(jac[:, :nb], jac[:, cols], perpendicular, current.free)
        out.append(Candidate(e, round_number, test, where, fraction, distinct=distinct, collinear_with=collinear))
    return out


def fails_materially(current: ModelFit) -> bool:
    """Whether ``current`` still fails materially: its held-out residual exceeds the noise
    (:func:`excess_over_noise` at p < :data:`ALPHA`) and its combined held-out NRMSE is more than
    :data:`MATERIAL_EXCESS` times the noise floor."""
    material = current.combined_nrmse("held") > MATERIAL_EXCESS * noise_floor_nrmse(current)
    return material and excess_over_noise(current)[1] < ALPHA


def part_of_the_failure(refitted: Sequence[Candidate], current: ModelFit) -> Candidate | None:
    """The last resort of a round in which no candidate was accepted: where several effects are
    missing, the failure located at the baseline is their sum, and a true one may remove less of
    it than of the rest of the record (a blow-off knee lowers the error everywhere, a damped tyre
    mostly at the wheel hop the comparison flagged), so that each fails the agreement test alone.
    While ``current`` still fails materially (:func:`fails_materially`; a record at the noise gets
    none, so this adds no false alarm there), the candidate of least ΔBIC among those that passed
    every test but the agreement and remove a significant part of the located failure (its fall
    there, p < :data:`ALPHA`) is accepted, marked so; the next round looks for the rest, and the
    backward check drops it should it turn out not to be needed."""
    if not fails_materially(current):
        return None
    partial = [
        c for c in refitted
        if c.fit is not None and c.failed == ["agreement"] and c.tests.get("located_fall_p_value", 1.0) < ALPHA
    ]  # fmt: skip
    if not partial:
        return None
    best = min(partial, key=lambda c: float(c.tests["delta_bic"]))
    best.accepted, best.failed = True, []
    best.tests["accepted_as"] = "part of a failure of several effects (every test but the agreement passed)"
    return best


def restarts(screened: Sequence[Candidate], current: ModelFit) -> list[Candidate]:
    """The second chance of a round in which no screened candidate was accepted: while
    ``current`` still fails materially (its held-out residual exceeds the noise,
    :func:`excess_over_noise` at p < :data:`ALPHA`, and its combined held-out NRMSE is more than
    :data:`MATERIAL_EXCESS` times the noise floor), every candidate not yet refitted, marked to be
    refitted from its declared default magnitude. The score test is local: where the base
    parameters have absorbed part of an effect (a series compliance taken up by a stiffer tyre),
    the slope at ``off`` can point away from the effect that a refit from its realistic size
    finds at once. Records at the noise get none, so the restarts add no false alarm there."""
    if not fails_materially(current):
        return []
    out = [c for c in screened if not c.refitted]
    for c in out:
        c.from_default, c.step_fraction = True, 1.0
    return out


def _start_switch(s: Switch, step: float, fraction: float) -> float:
    """A refit's start of switch ``s``: off plus the screen's Gauss–Newton step, inside the bounds
    and at least ``fraction`` (at least :data:`SMALL_STEP`) of the way from off to the default
    (where the Jacobian may vanish, or a stiff law need a larger step)."""
    value = s.off + step if np.isfinite(step) else s.off
    minimum = max(fraction, SMALL_STEP) * (s.default - s.off)
    if abs(value - s.off) < abs(minimum) or (s.direction != 0 and np.sign(value - s.off) != s.direction):
        value = s.off + minimum
    return float(min(max(value, s.lower), s.upper))


def refit(
    candidate: Candidate, records: Records, current: ModelFit, refits: int, located: Sequence[np.ndarray]
) -> None:
    """Refit with ``candidate``'s effect added and run the acceptance tests (in place)."""
    effects = ordered(tuple(current.effects) + (candidate.effect,))
    table = switches(candidate.effect)
    start = dict(current.values)
    for k, s in enumerate(table):
        start[s.name] = _start_switch(s, float(candidate.score.step[k]), candidate.step_fraction)
    start.update(candidate.levels)
    free = tuple(current.free) + fitted_names(candidate.effect)
    try:
        fit = fit_model(records.problem(effects, free, start), records.channels)
    except run_failures() as err:  # the refit went where the model does not run
        candidate.refitted = True
        candidate.failed = [f"refit: {err}"]
        return
    candidate.fit, candidate.refitted = fit, True
    candidate.tests = acceptance_tests(current, fit, table, refits, located)
    if all(candidate.tests["passed"].values()):
        # Confirmation: the smaller model refitted from the candidate's solution with the effect
        # at off. Where it fits better than before, the optimizer had stopped short, and the
        # candidate must pass against the better smaller fit: a fall the base parameters can
        # reach alone is not the effect's.
        names = set(fitted_names(candidate.effect))
        start = {k: v for k, v in fit.values.items() if k not in names and k in current.values}
        try:
            again = fit_model(records.problem(current.effects, current.free, start), records.channels)
        except run_failures():
            again = current
        if again.train_rss < current.train_rss:
            candidate.tests = acceptance_tests(again, fit, table, refits, located)
            candidate.tests["confirmed_against"] = "the smaller model refitted from this candidate's solution"
    candidate.failed = [name for name, passed in candidate.tests["passed"].items() if not passed]
    candidate.accepted = not candidate.failed


def polished(records: Records, fit: ModelFit) -> ModelFit:
    """``fit`` refitted from its own solution; the better of the two (by training RSS)."""
    try:
        again = fit_model(records.problem(fit.effects, fit.free, fit.values), records.channels)
    except run_failures():
        return fit
    return again if again.train_rss < fit.train_rss else fit


def still_needed(
    earlier: Candidate, records: Records, current: ModelFit, located: Sequence[np.ndarray], round_number: int
) -> ModelFit | None:
    """The backward check of greedy addition: is the effect of ``earlier`` (accepted in an
    earlier round) still needed in ``current``? The model without it is refitted, and ``earlier``
    must pass the acceptance tests against it again; when it does not, it is dropped (marked so
    in place) and the reduced fit is returned, else None."""
    table = switches(earlier.effect)
    names = set(fitted_names(earlier.effect))
    effects = tuple(e for e in current.effects if e != earlier.effect)
    free = tuple(n for n in current.free if n not in names)
    start = {k: v for k, v in current.values.items() if k not in names}
    try:
        reduced = fit_model(records.problem(effects, free, start), records.channels)
    except run_failures():
        return None
    tests = acceptance_tests(reduced, current, table, 1, located)
    if all(tests["passed"].values()):
        return None
    earlier.accepted = False
    failed = [name for name, passed in tests["passed"].items() if not passed]
    earlier.failed.append(f"dropped in round {round_number}: no longer needed ({', '.join(failed)})")
    earlier.tests["backward"] = tests
    return reduced


def _any_flag(comparisons: Sequence[Comparison]) -> bool:
    for c in comparisons:
        for name in c.compared:
            if any(w["flagged"] for w in c.windows[name]) or any(b["flagged"] for b in c.bands[name].values()):
                return True
            if any(m["n_significant"] for m in c.state_bins[name].values()):
                return True
        if any(a.get("significant") for a in c.auxiliary.values()):
            return True
    return False


def verdict(
    baseline: ModelFit, final: ModelFit, candidates: Sequence[Candidate], comparisons: Sequence[Comparison],
    floor: float,
) -> dict[str, Any]:  # fmt: skip
    """The verdict: effects found (parameters ± 95 % CI), no missing effect, or a located failure
    no registered effect explains (with the residual characterised); ``indistinguishable``: the
    effects not found that these records cannot tell from a change of a base parameter (named),
    :data:`CONFOUNDED`."""
    found = [c for c in candidates if c.accepted]
    out: dict[str, Any] = {
        "effects": [c.effect for c in found],
        "error_before": baseline.combined_nrmse("held"),
        "error_after": final.combined_nrmse("held"),
        "noise_floor": floor,
        "parameters": {},
    }
    for c in found:
        assert c.fit is not None
        units = [(s.name, s.unit) for s in switches(c.effect)] + [(t.name, t.unit) for t in thresholds(c.effect)]
        for name, unit in units:
            out["parameters"][name] = {"value": final.values[name], "ci95": list(final.ci95.get(name, ())),
                                       "unit": unit, "effect": c.effect}  # fmt: skip
    z, p = excess_over_noise(final)
    out["remaining_excess"] = {"z": z, "p_value": p}
    accepted = {c.effect for c in found}
    out["indistinguishable"] = {c.effect: c.collinear_with for c in candidates
                                if c.distinct < CONFOUNDED and c.effect not in accepted}  # fmt: skip
    if found:
        out["finding"] = "missing effect(s) found: " + ", ".join(out["effects"])
    elif p < ALPHA and _any_flag(comparisons):
        out["finding"] = "a located failure no registered effect explains"
        out["residual"] = [characterise(c) for c in comparisons]
    else:
        out["finding"] = "no missing effect"
    return out


def free_values(fit: ModelFit) -> Mapping[str, float]:
    """The fitted values of ``fit``'s free parameters [SI]."""
    return {n: fit.values[n] for n in fit.free}
