#!/usr/bin/env python3
"""Hidden-effect study: does ``shockheat diagnose`` name the effect a record hides?

    python studies/hidden_effect/run.py            # the study (both cores: a process per core)
    python studies/hidden_effect/run.py --quick    # a smoke run: two seeds, the dyno only

For each kind (damper dyno, vehicle), every registered effect that applies to it and "none" is
hidden in synthetic records (:mod:`shockheat.diagnosis.synth`: the effect at its default
parameters, base parameters offset by 5-10 %, the sensors' noise) of several seeds, plus pairs of
effects; each record is diagnosed and the named effects are compared with the truth. A record
is made by the drive of :data:`DRIVES` for its kind and effect (the kind's default otherwise): an
effect that shows only under a particular drive (the fade of a warming damper) gets that drive
and, where its default is off, the parameters that switch it on. Writes
``results.json``, ``tables/confusion_<kind>.csv``, ``figures/confusion_<kind>.png``,
``figures/error_falls_<kind>.png`` and ``REPORT.md`` beside this script, every number in the
report computed here.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
#: The drive of a record per kind and hidden effect ("" the kind's default, used for every effect
#: not listed and for the clean records): record length [s], sampling rate [Hz], and keyword
#: arguments of ``synthesize`` (``protocol``, ``road``, ``speed``, ``vehicle``, ``settings``).
DRIVES: dict[str, dict[str, dict[str, Any]]] = {
    "damper_dyno": {
        "": {"duration": 8.0, "rate": 500.0},
        # a minute's warm-up (2-16 Hz at 0.25 m/s per sine, 100 Hz: six samples a period of the
        # fastest sine): the oil warms by some 12 K; a fade
        # of 0.4 %/K, inside the declared bound of 1 %/K (the effect's default is off)
        "damper_temperature": {"duration": 60.0, "rate": 100.0, "protocol": "warm_up",
                               "settings": {"beta": 0.004}},
        # on the consistent set's law (one slope per branch) an asymmetry is a compression slope
        "damper_asymmetry": {"vehicle": str(HERE / "progressive-symmetric.toml")},
    },
    "vehicle": {
        "": {"duration": 20.0, "rate": 200.0},
        "damper_temperature": {"duration": 60.0, "rate": 200.0, "road": "iso-D", "speed": 25.0,
                               "settings": {"beta": 0.004}},
        "damper_asymmetry": {"vehicle": str(HERE / "progressive-symmetric.toml")},
        # end stops: 40 s on a class D (poor) road at 15 m/s, on which the suspension reaches
        # 55-80 mm of compression from the design position (the bump stop's free travel is 50 mm)
        # and 40-50 mm of extension, a few contacts a second (40 s hold enough of them in the
        # held-out half); the rebound stop as a rebound spring engaged 30 mm above the design
        # position (its default 80 mm is reached only with the wheel hanging, the tyre off the
        # road by more than the tyre law holds for)
        "bump_stop": {"duration": 40.0, "rate": 200.0, "road": "iso-D", "speed": 15.0},
        "rebound_stop": {"duration": 40.0, "rate": 200.0, "road": "iso-D", "speed": 15.0,
                         "settings": {"gap_rebound_stop": 0.03}},
        # lift-off: 40 s on a class D road at 35 m/s, on which the wheel leaves the road some 1-3 %
        # of the time, by 20-120 mm (beyond 10 mm the base tyre cubic pushes it away)
        "tyre_lift_off": {"duration": 40.0, "rate": 200.0, "road": "iso-D", "speed": 35.0},
    },
}  # fmt: skip
#: Pairs of effects hidden together, per kind.
PAIRS = {
    "damper_dyno": [("coulomb_friction", "digressive_valve"), ("coulomb_friction", "damper_compliance")],
    "vehicle": [("coulomb_friction", "tyre_damping"), ("digressive_valve", "tyre_damping")],
}


def drive(kind: str, effects: tuple[str, ...]) -> dict[str, Any]:
    """The keyword arguments of ``synthesize`` for a record of ``kind`` hiding ``effects``: the
    kind's default drive updated by each effect's entry of :data:`DRIVES` (settings merged)."""
    out = {k: v for k, v in DRIVES[kind][""].items() if k != "settings"}
    settings: dict[str, float] = dict(DRIVES[kind][""].get("settings", {}))
    for e in effects:
        entry = DRIVES[kind].get(e, {})
        out.update({k: v for k, v in entry.items() if k != "settings"})
        settings.update(entry.get("settings", {}))
    return out | {"settings": settings}


def clean_drives(kind: str) -> list[str]:
    """The effects of :data:`DRIVES` whose drive differs from the kind's default by more than
    the effect's own settings (road, speed, protocol, parameter set, length): one each per
    distinct drive, so that a clean record is diagnosed on every drive the study uses."""
    seen = {json.dumps(drive(kind, ()) | {"settings": {}}, sort_keys=True)}
    out = []
    for effect in DRIVES[kind]:
        key = json.dumps(drive(kind, (effect,)) | {"settings": {}}, sort_keys=True) if effect else ""
        if effect and key not in seen:
            seen.add(key)
            out.append(effect)
    return out


def run_case(kind: str, effects: tuple[str, ...], seed: int, drive_of: str = "") -> dict[str, Any]:
    """Synthesize one record, diagnose it, and return what was hidden and what was named.
    ``drive_of``: for a clean record, the effect whose drive of :data:`DRIVES` it is made on
    (without that effect's settings, which would switch it on)."""
    from shockheat.diagnosis import diagnose, synthesize

    options = drive(kind, effects) if not drive_of else drive(kind, (drive_of,)) | {"settings": {}}
    m = synthesize(effects, kind, seed, **options)
    tic = time.perf_counter()
    d = diagnose([m])
    v = d.verdict
    return {
        "kind": kind, "hidden": list(effects), "seed": seed, "named": v["effects"], "finding": v["finding"],
        "error_before": v["error_before"], "error_after": v["error_after"], "noise_floor": v["noise_floor"],
        "parameters": v["parameters"], "truth": m.metadata["truth"]["effects"], "seconds": time.perf_counter() - tic,
        "timings": d.timings, "drive": {k: Path(v).name if k == "vehicle" else v for k, v in options.items() if k != "settings"},
        "indistinguishable": v["indistinguishable"],
    }  # fmt: skip


def coverage(rows: list[dict[str, Any]]) -> tuple[int, int, int]:
    """Of the hidden effects' fitted parameters (per record, per parameter with a true value and an
    interval), how many bounded 95 % intervals hold the record's true value, how many there are,
    and how many are unbounded (a parameter the records do not determine)."""
    held = fitted = unbounded = 0
    for r in rows:
        for name, p in r["parameters"].items():
            truth = r["truth"].get(p["effect"], {}).get(name)
            if p["effect"] in r["hidden"] and truth is not None and p["ci95"]:
                fitted += 1
                if not all(np.isfinite(p["ci95"])):
                    unbounded += 1
                else:
                    held += p["ci95"][0] <= truth <= p["ci95"][1]
    return held, fitted, unbounded


def confusion(rows: list[dict[str, Any]], labels: list[str]) -> np.ndarray:
    """Counts of (hidden, named) over the single-effect and clean cases; a record naming several
    effects counts once per named effect, one naming none counts under "none"."""
    index = {n: i for i, n in enumerate(labels)}
    out = np.zeros((len(labels), len(labels)), dtype=int)
    for r in rows:
        if len(r["hidden"]) > 1:
            continue
        hidden = r["hidden"][0] if r["hidden"] else "none"
        for named in r["named"] or ["none"]:
            out[index[hidden], index[named]] += 1
    return out


def write_outputs(rows: list[dict[str, Any]], out: Path, kinds: list[str]) -> Path:
    """Tables, figures and REPORT.md from the case rows."""
    from shockheat.diagnosis.candidates import applicable_effects
    from shockheat.io.output import write_text_atomic
    from shockheat.plots import new_figure, save_figure

    (out / "tables").mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "results.json", json.dumps(rows, indent=1) + "\n")
    lines = ["# Hidden-effect study", "",
             "Synthetic records hide one registered effect (at its default parameters), none, or a pair; each is "
             "diagnosed by `shockheat.diagnosis.diagnose` and the named effects are compared with the hidden ones. "
             "Records: base parameters offset by 5-10 % (seeded), the sensors' noise (`model/observables.py`); "
             + ", ".join(f"{k}: {DRIVES[k][''].get('duration')} s at {DRIVES[k][''].get('rate')} Hz" for k in kinds)
             + "; the effects with a drive of their own: "
             + "; ".join(f"{k} {e}: {_describe(DRIVES[k][e])}" for k in kinds for e in DRIVES[k] if e) + ". "
             "Generated by `run.py`; every number below is computed there.", ""]  # fmt: skip
    for kind in kinds:
        mine = [r for r in rows if r["kind"] == kind]
        labels = [*applicable_effects(kind), "none"]
        matrix = confusion(mine, labels)
        header = "hidden \\ named," + ",".join(labels)
        body = "\n".join(f"{label}," + ",".join(str(v) for v in row) for label, row in zip(labels, matrix))
        write_text_atomic(out / "tables" / f"confusion_{kind}.csv", header + "\n" + body + "\n")
        fig = new_figure(8, 6)
        ax = fig.add_subplot(1, 1, 1)
        ax.imshow(matrix, cmap="Blues")
        ax.set_xticks(range(len(labels)), labels, rotation=60, ha="right", fontsize=7)
        ax.set_yticks(range(len(labels)), labels, fontsize=7)
        for i in range(len(labels)):
            for j in range(len(labels)):
                if matrix[i, j]:
                    ax.text(j, i, str(matrix[i, j]), ha="center", va="center", fontsize=7)
        ax.set_xlabel("named by diagnose")
        ax.set_ylabel("hidden in the record")
        ax.set_title(f"{kind}: counts over seeds")
        fig.tight_layout()
        save_figure(fig, out / "figures" / f"confusion_{kind}.png", dpi=100)
        singles = [r for r in mine if len(r["hidden"]) <= 1]
        correct = sum((r["named"] or ["none"]) == (r["hidden"] or ["none"]) for r in singles)
        clean = [r for r in mine if not r["hidden"]]
        pairs = [r for r in mine if len(r["hidden"]) > 1]
        both = sum(set(r["named"]) == set(r["hidden"]) for r in pairs)
        lines += [f"## {kind}", "",
                  f"- single effect or none: {correct} of {len(singles)} records named exactly right;",
                  f"- clean records with an effect accepted (false alarms): "
                  f"{sum(bool(r['named']) for r in clean)} of {len(clean)};",
                  f"- pairs found in full: {both} of {len(pairs)};",
                  f"- mean time per diagnosis: {np.mean([r['seconds'] for r in mine]):.1f} s.", "",
                  f"![confusion](figures/confusion_{kind}.png)", "",
                  "| hidden | records | named exactly | truth in the 95 % CI | held-out NRMSE before | after | noise floor |",
                  "|---|---|---|---|---|---|---|"]  # fmt: skip
        groups: dict[str, list[dict[str, Any]]] = {}
        for r in mine:
            groups.setdefault(" + ".join(r["hidden"]) or "none", []).append(r)
        for name, group in groups.items():
            exact = sum(set(r["named"]) == set(r["hidden"]) for r in group)
            held, fitted, unbounded = coverage(group)
            cell = f"{held} of {fitted}" + (f" ({unbounded} unbounded)" if unbounded else "") if fitted else "-"
            lines.append(f"| {name} | {len(group)} | {exact} | {cell} | "
                         f"{np.mean([r['error_before'] for r in group]):.4g} | "
                         f"{np.mean([r['error_after'] for r in group]):.4g} | "
                         f"{np.mean([r['noise_floor'] for r in group]):.4g} |")  # fmt: skip
        fig = new_figure(8, 4)
        ax = fig.add_subplot(1, 1, 1)
        names = list(groups)
        x = np.arange(len(names))
        ax.bar(x - 0.2, [np.mean([r["error_before"] / r["noise_floor"] for r in groups[n]]) for n in names], 0.4,
               label="baseline")  # fmt: skip
        ax.bar(x + 0.2, [np.mean([r["error_after"] / r["noise_floor"] for r in groups[n]]) for n in names], 0.4,
               label="after the named effects")  # fmt: skip
        ax.axhline(1.0, color="0.3", ls="--", lw=1, label="noise floor")
        ax.set_xticks(x, names, rotation=60, ha="right", fontsize=7)
        ax.set_ylabel("held-out NRMSE / noise floor [-]")
        ax.set_yscale("log")
        ax.legend(fontsize=8)
        fig.tight_layout()
        save_figure(fig, out / "figures" / f"error_falls_{kind}.png", dpi=100)
        lines += ["", f"![error falls](figures/error_falls_{kind}.png)", ""]
        missed = [r for r in mine if r["hidden"] and set(r["named"]) != set(r["hidden"])]
        invisible = sorted({" + ".join(r["hidden"]) for r in missed if r["error_before"] <= 1.1 * r["noise_floor"]})
        visible = [r for r in missed if r["error_before"] > 1.1 * r["noise_floor"]]
        confounded = sorted({f"{e} (a change of {b})" for r in mine for e, b in r.get("indistinguishable", {}).items()
                             if e in r["hidden"]})  # fmt: skip
        if confounded:
            lines += [f"Reported by the diagnosis as indistinguishable from a base parameter on its records: "
                      f"{', '.join(confounded)}.", ""]  # fmt: skip
        if invisible:
            lines += [f"Not named where the base model already reaches the noise floor (held-out NRMSE within 10 % "
                      f"of it: the record does not show the effect, and 'no missing effect' is the right answer): "
                      f"{', '.join(invisible)}.", ""]  # fmt: skip
        if visible:
            lines += [
                "Not named although the record shows a failure (the base model's held-out NRMSE more than "
                "10 % above the floor): diagnosis misses, listed with what was named and the error left:",
                "",
            ]
            lines += [f"- {' + '.join(r['hidden'])} (seed {r['seed']}): named {', '.join(r['named']) or 'none'}, "
                      f"{r['finding']}; held-out NRMSE {r['error_before']:.4g} -> {r['error_after']:.4g} "
                      f"(floor {r['noise_floor']:.4g})" for r in visible]  # fmt: skip
            lines.append("")
    return write_text_atomic(out / "REPORT.md", "\n".join(lines) + "\n")


def _describe(entry: dict[str, Any]) -> str:
    return ", ".join(f"{k} {Path(v).name if k == 'vehicle' else v}" for k, v in entry.items())


def _run(case: tuple[Any, ...]) -> dict[str, Any]:
    return run_case(*case)


def main(argv: list[str] | None = None) -> int:
    from shockheat.diagnosis.candidates import applicable_effects

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two seeds, the dyno only")
    parser.add_argument(
        "--kind",
        choices=("damper_dyno", "vehicle"),
        help="run this kind only; the other kind's rows of an existing results.json are kept in the report",
    )
    parser.add_argument("--seeds", type=int, default=10, help="seeds per single-effect and clean case")
    parser.add_argument(
        "--pair-seeds",
        type=int,
        default=5,
        help="seeds per pair of effects, and of clean records on each effect's own drive",
    )
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes (default: one per core)")
    parser.add_argument("--out", default=str(HERE), help="output folder (default: beside this script)")
    parser.add_argument("--report-only", action="store_true", help="rewrite the report from results.json")
    args = parser.parse_args(argv)
    if args.report_only:
        rows = json.loads((Path(args.out) / "results.json").read_text())
        print(f"wrote {write_outputs(rows, Path(args.out), sorted({r['kind'] for r in rows}))}")
        return 0
    kinds = ["damper_dyno"] if args.quick else [args.kind] if args.kind else ["damper_dyno", "vehicle"]
    kept: list[dict[str, Any]] = []
    if args.kind and (Path(args.out) / "results.json").is_file():
        kept = [r for r in json.loads((Path(args.out) / "results.json").read_text()) if r["kind"] != args.kind]
    singles, pair_seeds = (2, 1) if args.quick else (args.seeds, args.pair_seeds)
    cases = []
    for kind in kinds:
        for effects in [()] + [(e,) for e in applicable_effects(kind)]:
            cases += [(kind, effects, 1000 + seed) for seed in range(singles)]
        for pair in PAIRS[kind]:
            cases += [(kind, tuple(pair), 1000 + seed) for seed in range(pair_seeds)]
        cases += [(kind, (), 1000 + seed, effect) for effect in clean_drives(kind) for seed in range(pair_seeds)]
    rows = []
    with ProcessPoolExecutor(max_workers=max(1, args.workers)) as pool:
        for row in pool.map(_run, cases):
            rows.append(row)
            print(f"{row['kind']} {'+'.join(row['hidden']) or 'none'} seed {row['seed']}: named {row['named']} "
                  f"({row['seconds']:.1f} s)", flush=True)  # fmt: skip
    rows = kept + rows
    print(f"wrote {write_outputs(rows, Path(args.out), sorted({r['kind'] for r in rows}))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
