#!/usr/bin/env python3
"""A custom effect from start to finish: write it, register it, simulate it, check it, then
compare it with a measurement, fit it and watch the error fall.

    python studies/custom_effect/run.py            # writes results/ beside this script

The effect is :class:`seal_friction.WarmingSealFriction` (seal friction falling as the damper
warms). The script runs the consistent Zastava 1100 set on the paper's good-asphalt road, with
the damper's temperature and with and without the new friction, then checks what the effect
must do: the friction level follows its law in the simulated temperature, the energy balance
closes with it, its work heats the damper, and at its off value the run is the base run.
Then :mod:`against_measurement` compares the base model with a damper-dyno record that hides
the friction, fits the base model, adds the effect and fits again.
"""

from __future__ import annotations

import csv
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import against_measurement  # noqa: E402
from seal_friction import WarmingSealFriction  # noqa: E402  (registers the effect)
from shockheat import Scenario, simulate  # noqa: E402
from shockheat.io import write_measurement  # noqa: E402
from shockheat.road import polyharmonic_good_asphalt  # noqa: E402

#: A small heat capacity (100 J/K, the lowest the parameter's bounds accept, a fifteenth of a
#: damper's) so a one-minute run warms the damper; the physics is the same with a real capacity
#: over a longer drive.
THERMAL = {"C_th": 100.0, "h_conv": 30.0, "S_cool": 0.05, "T_amb": 293.15}
FRICTION = {"F_c_cold": 80.0, "T_cold": 293.15, "T_fric": 5.0, "v_fric": 0.005}


def scenario(effects: tuple[str, ...], parameters: dict[str, float]) -> Scenario:
    return Scenario(vehicle="zastava1100-consistent", speed=25.0, duration=60.0, output_step=0.01,
                    road=polyharmonic_good_asphalt(seed=1), effects=effects, parameters={**THERMAL, **parameters},
                    rtol=1e-8, atol=1e-10)  # fmt: skip


def main() -> int:
    out = HERE / "results"
    out.mkdir(exist_ok=True)
    with_friction = simulate(scenario(("damper_temperature", WarmingSealFriction.name), FRICTION))
    base = simulate(scenario(("damper_temperature",), {}))
    off = simulate(scenario(("damper_temperature", WarmingSealFriction.name), {**FRICTION, "F_c_cold": 0.0}))

    r = with_friction
    law = FRICTION["F_c_cold"] * np.exp(-(r["T_sh"] - FRICTION["T_cold"]) / FRICTION["T_fric"])
    checks = {
        "friction level follows its law in T_sh (max error, N)": float(np.max(np.abs(r["F_seal_level"] - law))),
        "energy balance W_road - (A + A_other + E - E0) (max, J)": float(
            np.max(np.abs(r["W_road"] - (r["A"] + r["A_other"] + r["E"] - r["E"][0])))
        ),
        "off value against the base run, max |dT_sh| (K)": float(np.max(np.abs(off["T_sh"] - base["T_sh"]))),
        # the friction's own work, part of the damper's heat A (eq. 7) in the same run
        "seal friction work (J)": float(
            np.sum(0.5 * (r["F_seal"] * r["dv"])[1:] + 0.5 * (r["F_seal"] * r["dv"])[:-1]) * (r.t[1] - r.t[0])
        ),
    }
    rows = [
        ("damper work A at 60 s [J]", base["A"][-1], r["A"][-1]),
        ("damper temperature rise at 60 s [K]", base["T_sh"][-1] - base["T_sh"][0], r["T_sh"][-1] - r["T_sh"][0]),
        ("seal friction level at 60 s [N]", math.nan, r["F_seal_level"][-1]),
        ("rms body acceleration a2 [m/s^2]", float(np.sqrt(np.mean(base["a2"] ** 2))),
         float(np.sqrt(np.mean(r["a2"] ** 2)))),
    ]  # fmt: skip
    with open(out / "summary.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["quantity", "damper_temperature only", "with warming_seal_friction"])
        writer.writerows([(name, f"{a:.6g}", f"{b:.6g}") for name, a, b in rows])
        writer.writerows([(name, f"{value:.3g}", "") for name, value in checks.items()])
    for name, a, b in rows:
        print(f"{name:45s} {a:12.5g} {b:12.5g}")
    for name, value in checks.items():
        print(f"{name:60s} {value:.3g}")
    _plot(base, r, out / "seal_friction.png")
    measured_ok = _against_measurement(out)
    ok = measured_ok and (checks["friction level follows its law in T_sh (max error, N)"] < 1e-9
          and checks["energy balance W_road - (A + A_other + E - E0) (max, J)"] < 1e-5 * r["A"][-1]
          and checks["off value against the base run, max |dT_sh| (K)"] == 0.0
          and 0.0 < checks["seal friction work (J)"] < r["A"][-1] - r["A"][0])  # fmt: skip
    print("checks passed" if ok else "CHECKS FAILED")
    return 0 if ok else 1


def _against_measurement(out: Path) -> bool:
    """Compare, fit, add the effect, fit again (:mod:`against_measurement`); the record, a table,
    the fits as JSON and the figure into ``out``. True when the error falls to within 10 % of the
    sensor-noise floor and every 95 % interval holds the record's truth."""
    steps = against_measurement.run()
    r = steps.record
    write_measurement(out / "dyno_record.csv", r.t, r.channels, r.units, r.metadata)
    with open(out / "error_falls.csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["model", "channel", "nrmse", "noise_floor"])
        writer.writerows([(m, c, f"{v:.5g}", f"{fl:.5g}") for m, c, v, fl in steps.rows()])
    (out / "fits.json").write_text(json.dumps(steps.as_dict(), indent=2) + "\n")
    against_measurement.plot(steps, out / "error_falls.png")
    for m, c, v, fl in steps.rows():
        print(f"{m:34s} {c:5s} NRMSE {v:8.4f}   (noise floor {fl:.4f})")
    truth, ci = steps.truth(), steps.with_effect.ci95
    for name, value in truth.items():
        lo, hi = ci[name] or (math.nan, math.nan)
        print(
            f"{name:14s} truth {value:10.4g}  fitted {steps.with_effect.values[name]:10.4g}  95 % CI [{lo:.4g}, {hi:.4g}]"
        )
    falls = all(steps.with_effect.nrmse_after[c] <= 1.1 * steps.noise_floor[c] for c in steps.noise_floor)
    covered = all(ci[n] is not None and ci[n][0] <= v <= ci[n][1] for n, v in truth.items())
    return falls and covered


def _plot(base, r, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_T, ax_F) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    ax_T.plot(base.t, base["T_sh"] - 273.15, label="damper_temperature only")
    ax_T.plot(r.t, r["T_sh"] - 273.15, label="with warming_seal_friction")
    ax_T.set(xlabel="t [s]", ylabel="damper temperature T_sh [°C]")
    ax_T.legend()
    ax_F.plot(r["T_sh"] - 273.15, r["F_seal_level"])
    ax_F.set(xlabel="damper temperature T_sh [°C]", ylabel="seal friction level F_c(T) [N]")
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    raise SystemExit(main())
