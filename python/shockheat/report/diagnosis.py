"""The HTML report of a diagnosis: which effects the base model lacks, in plain words first.

The diagnosis result is a plain dict (as its JSON file holds it)::

    {"baseline": {"nrmse": 0.31},
     "candidates": [{"effect": "coulomb_friction", "accepted": true, "params": {"F_c": 48.2},
                     "ci95": {"F_c": [41.0, 55.4]}, "heldout_nrmse": 0.06, "delta_bic": -812.0}, ...],
     "verdict": {"effects": ["coulomb_friction"], "error_before": 0.31, "error_after": 0.06}}

NRMSEs are the fit metric of the comparison (``||y - ŷ|| / ||y - mean(y)||``, [-]); ``delta_bic``
[-] is the candidate's Bayesian information criterion minus the baseline's (negative: better);
``params`` are in the parameter's SI unit and ``ci95`` gives each one's 95 % confidence interval
as ``[low, high]`` or as a half-width. The candidates are shown in the order of the list (the
diagnosis' ranking). A result that does not have this layout is an
:class:`~shockheat.errors.InputError` naming the key (e.g. ``candidates[2].delta_bic``).
"""

from __future__ import annotations

import datetime as _dt
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..io.output import check_output_file
from .document import Bullets, Column, Facts, Figure, Report, Section, Table
from .provenance import made_with
from .render import write_report

__all__ = ["FigureSource", "diagnosis_document", "diagnosis_report", "known_parameter_units"]

_SOURCE = "diagnosis result"

#: A figure of the report: a PNG file's path, its bytes, or a ready :class:`Figure`.
FigureSource = str | os.PathLike[str] | bytes | Figure


def _field(mapping: Any, key: str, where: str) -> Any:
    if not isinstance(mapping, Mapping):
        raise InputError(f"expected a mapping with '{key}', got {type(mapping).__name__}", source=_SOURCE, key=where)
    if key not in mapping:
        raise InputError(f"missing '{key}'", source=_SOURCE, key=f"{where}.{key}" if where else key)
    return mapping[key]


def _number(value: Any, key: str) -> float:
    """A real number (infinity allowed, NaN not); anything else is an error naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value):
        raise InputError(f"expected a number, got {value!r}", source=_SOURCE, key=key)
    return float(value)


def _optional_number(value: Any, key: str) -> float | None:
    """A real number or ``None`` (not computed: shown as "–")."""
    return None if value is None else _number(value, key)


def _interval(value: Any, key: str) -> str:
    """A 95 % interval as text: ``[low, high]`` from a pair, ``± h`` from a half-width. An end
    given as ``None`` (JSON's null, which has no infinity) or infinite is an unbounded side: the
    records do not determine the parameter."""
    if value is None:
        return "interval not available"
    if isinstance(value, Sequence) and not isinstance(value, str) and len(value) == 2:
        low, high = (math.inf * sign if v is None else _number(v, key) for v, sign in zip(value, (-1, 1)))
        if not (math.isfinite(low) and math.isfinite(high)):
            return "95 % interval unbounded (not determined by these records)"
        return f"95 % interval {low:.4g} to {high:.4g}"
    return f"95 % interval ± {_number(value, key):.4g}"


def known_parameter_units() -> dict[str, str]:
    """The SI unit of every parameter of the base model and the registered effects."""
    from ..model import BASE_PARAMETERS, registered_effects

    units = {q.name: q.unit for q in BASE_PARAMETERS}
    for effect in registered_effects().values():
        units.update({q.name: q.unit for q in effect.parameters})
    return units


def _parameters(candidate: Mapping[str, Any], where: str, units: Mapping[str, str]) -> str:
    params = _field(candidate, "params", where)
    ci95 = _field(candidate, "ci95", where)
    if not isinstance(params, Mapping) or not isinstance(ci95, Mapping):
        raise InputError("'params' and 'ci95' must be mappings of parameter name to value", source=_SOURCE, key=where)
    parts = []
    for name, value in params.items():
        number = _number(value, f"{where}.params.{name}")
        unit = f" {units[name]}" if units.get(name, "-") not in ("-", "") else ""
        parts.append(f"{name} = {number:.4g}{unit} ({_interval(ci95.get(name), f'{where}.ci95.{name}')})")
    return "; ".join(parts) or "no parameters"


def _verdict(result: Mapping[str, Any], names: list[str]) -> tuple[list[str], float, float]:
    verdict = _field(result, "verdict", "")
    effects = _field(verdict, "effects", "verdict")
    if not isinstance(effects, Sequence) or isinstance(effects, str) or not all(isinstance(e, str) for e in effects):
        raise InputError("expected a list of effect names", source=_SOURCE, key="verdict.effects")
    unknown = [e for e in effects if e not in names]
    if unknown:
        raise InputError(f"{', '.join(unknown)} is not among the candidates", source=_SOURCE, key="verdict.effects")
    before = _number(_field(verdict, "error_before", "verdict"), "verdict.error_before")
    after = _number(_field(verdict, "error_after", "verdict"), "verdict.error_after")
    return list(effects), before, after


def _summary(effects: list[str], rejected: list[str], before: float, after: float) -> tuple[str | Bullets, ...]:
    change = f"from NRMSE {before:.3g} to {after:.3g}"
    if before > 0 and math.isfinite(before):
        change += f" ({100 * (before - after) / before:.0f} % lower)" if after <= before else " (higher)"
    if effects:
        lead = (
            f"The measurement shows {len(effects)} effect{'s' if len(effects) > 1 else ''} the base model lacks: "
            f"{', '.join(effects)}. With {'them' if len(effects) > 1 else 'it'} the error changes {change}."
        )
    else:
        lead = (
            f"No candidate effect is accepted: none explains the measurement enough better than the base "
            f"model, whose error stays at NRMSE {before:.3g}."
        )
    items = [f"Accepted: {', '.join(effects) or 'none'}.", f"Tried and not accepted: {', '.join(rejected) or 'none'}."]
    return (lead, Bullets(tuple(items)))


def diagnosis_document(
    result: Mapping[str, Any],
    figures: Mapping[str, FigureSource],
    *,
    title: str = "Diagnosis: what the model lacks",
    model: str = "quarter car (base model)",
    files: Mapping[str, str | os.PathLike[str]] | None = None,
    parameter_units: Mapping[str, str] | None = None,
    command: str | None = None,
    created: _dt.datetime | None = None,
) -> Report:
    """The :class:`~shockheat.report.document.Report` of a diagnosis ``result`` (the layout of
    this module's docstring) with ``figures`` (caption -> PNG path, PNG bytes or
    :class:`~shockheat.report.document.Figure`, in the order shown: overlays, residual maps,
    spectra, loops before and after). See :func:`diagnosis_report` for the other arguments."""
    baseline = _number(_field(_field(result, "baseline", ""), "nrmse", "baseline"), "baseline.nrmse")
    candidates = _field(result, "candidates", "")
    if not isinstance(candidates, Sequence) or isinstance(candidates, str):
        raise InputError("expected a list of candidates", source=_SOURCE, key="candidates")
    units = dict(known_parameter_units() if parameter_units is None else parameter_units)
    rows, accepted, names = [], [], []
    for rank, candidate in enumerate(candidates, start=1):
        where = f"candidates[{rank - 1}]"
        name = _field(candidate, "effect", where)
        is_accepted = _field(candidate, "accepted", where)
        if not isinstance(name, str) or not isinstance(is_accepted, bool):
            raise InputError("'effect' must be a name and 'accepted' true or false", source=_SOURCE, key=where)
        heldout = _optional_number(_field(candidate, "heldout_nrmse", where), f"{where}.heldout_nrmse")
        delta_bic = _optional_number(_field(candidate, "delta_bic", where), f"{where}.delta_bic")
        rows.append((name, rank, is_accepted, heldout, delta_bic, _parameters(candidate, where, units)))
        names.append(name)
        if is_accepted:
            accepted.append(rank - 1)
    effects, before, after = _verdict(result, names)
    table = Table.build(
        "Candidate effects, in the diagnosis' ranking: the error on held-out data and the change of the "
        "Bayesian information criterion against the base model (negative: better), with the fitted parameters.",
        [Column("effect"), Column("rank"), Column("accepted"), Column("held-out NRMSE", "-", ".4g"),
         Column("ΔBIC", "-", ".1f"), Column("fitted parameters (SI units)")],
        rows, highlight=accepted, highlight_label="accepted",
    )  # fmt: skip
    facts = Facts({
        "base model error": f"NRMSE {baseline:.4g} [-]",
        "error before / after the accepted effects": f"NRMSE {before:.4g} / {after:.4g} [-]",
        "candidates tried": str(len(rows)),
    })  # fmt: skip
    shown = [
        value if isinstance(value, Figure) else Figure.load(value, alt=caption, caption=caption, name=caption)
        for caption, value in figures.items()
    ]
    rejected = [n for i, n in enumerate(names) if i not in accepted]
    sections = [Section("Candidates", (facts, table))]
    if shown:
        sections.append(Section("Before and after", tuple(shown)))
    provenance = made_with(model=model, files=files, command=command, created=created)
    return Report(title, _summary(effects, rejected, before, after), tuple(sections), provenance)


def diagnosis_report(
    result: Mapping[str, Any],
    figures: Mapping[str, FigureSource],
    path: str | os.PathLike[str],
    *,
    option: str | None = None,
    title: str = "Diagnosis: what the model lacks",
    model: str = "quarter car (base model)",
    files: Mapping[str, str | os.PathLike[str]] | None = None,
    parameter_units: Mapping[str, str] | None = None,
    command: str | None = None,
    created: _dt.datetime | None = None,
) -> Path:
    """Write the self-contained HTML report of a diagnosis ``result`` to ``path``; returns it.

    ``figures``: caption -> PNG file path, PNG bytes or a :class:`~shockheat.report.document.Figure`
    (alt text and caption of their own), shown in this order; a path or bytes get the caption as
    their alt text. ``option``: the command-line option ``path`` came from (named in a message);
    ``model``: the base model's description; ``files``: role -> path of the inputs (e.g.
    ``{"measurement": "drive.csv"}``); ``parameter_units``: parameter name -> SI unit (default:
    the units the base model and the registered effects declare); ``command``: the command line
    that made it; ``created``: the date shown (default: now, UTC).

    ``path`` is checked first (:func:`~shockheat.io.output.check_output_file`), then the result,
    then the file is written atomically. Raises :class:`~shockheat.errors.OutputPathError` or
    :class:`~shockheat.errors.InputError` (naming the key of the result or the figure file).
    """
    check_output_file(path, option, suffixes=(".html", ".htm"), what="HTML report")
    report = diagnosis_document(result, figures, title=title, model=model, files=files,
                                parameter_units=parameter_units, command=command, created=created)  # fmt: skip
    return write_report(report, path)
