"""An independent NumPy transcription of the paper's equations, for tests and benchmarks only.

This is deliberately *not* derived from the product: it is the test oracle, written from the paper
(eqs. 2-6 and 11, Tables 1 and 2) so that an error in the symbolic model, its generated code or
the product's parameter handling shows as a disagreement. It prepares its own inputs:
:func:`oracle_parameters` reads a parameter TOML file with :mod:`tomllib` and applies the rebound
choice, the damper's velocity unit and the Table 2 degradation by its own code;
:meth:`PaperQuarterCar.rest_point` finds the rest point with scipy's root finder. The product
never uses this module.

Sign conventions: z positive up from static equilibrium; ``dz = z2 - z1``, ``dv = v2 - v1``,
``D = z1 - zr``; ``m1 z1'' = F_s + F_sh - F_t``, ``m2 z2'' = -F_s - F_sh`` (eqs. 5-6).
"""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.optimize import brentq, root

#: Table 2 of the paper: factor of each element group at 200 000 km, linear from 1 at 0 km (eq. 11).
TABLE2 = {"spring": 0.95, "damper": 0.83, "tyre": 0.70}
TABLE2_KM = 200_000.0
#: Units of the damper's relative velocity in 1 m/s.
VELOCITY_UNITS = {"m/s": 1.0, "cm/s": 100.0, "mm/s": 1000.0}

Road = Callable[[float], tuple[float, float]]


def table2_factors(mileage_km: float) -> dict[str, float]:
    """ξ of each element group after ``mileage_km`` [km]: ``1 - (1 - ξ_200000) τ / 200 000``."""
    return {group: 1.0 - (1.0 - xi) * mileage_km / TABLE2_KM for group, xi in TABLE2.items()}


def oracle_parameters(toml_path: str | Path, mileage_km: float, sigma_dz: float) -> tuple[dict[str, float], str]:
    """Model parameters [SI] and the tyre reference read from a parameter file, by this module's code.

    ``[damper] rebound_coefficient`` names the coefficient acting for dv > 0 (the other one acts
    in compression); ``velocity_unit`` the unit of dv the k's are read in; ``degradation`` is
    ``force`` (ξ2 on the velocity factor k1, k23, k4) or ``all_coefficients`` (ξ2 on k1..k6).
    Springs age with ξ1, the tyre with ξ3. ``sigma_dz`` [m] is fixed by the caller.
    """
    data = tomllib.loads(Path(toml_path).read_text(encoding="utf-8"))
    stated = data.get("degradation", {})
    for group, factor in TABLE2.items():
        if stated.get(group, factor) != factor or stated.get("reference_km", TABLE2_KM) != TABLE2_KM:
            raise ValueError(f"{toml_path}: the oracle knows only the factors of Table 2")
    v = {k: float(x) for k, x in data["values"].items()}
    damper = data.get("damper", {})
    rebound = damper.get("rebound_coefficient", "k2")
    compression = {"k2": "k3", "k3": "k2"}[rebound]
    mode = damper.get("degradation", "force")
    xi = table2_factors(mileage_km)
    position = xi["damper"] if mode == "all_coefficients" else 1.0
    p = {
        "m1": v["m1"], "m2": v["m2"], "g": v["g"],
        "c1": v["c1"] * xi["spring"], "c2": v["c2"] * xi["spring"],
        "k1": v["k1"] * xi["damper"], "k_rebound": v[rebound] * xi["damper"],
        "k_compression": v[compression] * xi["damper"], "k4": v["k4"] * xi["damper"],
        "k5": v["k5"] * position, "k6": v["k6"] * position,
        "sigma_dz": float(sigma_dz), "v_scale": VELOCITY_UNITS[damper.get("velocity_unit", "m/s")],
        "c3": v["c3"] * xi["tyre"], "c4": v["c4"] * xi["tyre"], "c5": v["c5"] * xi["tyre"],
    }  # fmt: skip
    return p, data.get("model", {}).get("tyre_reference", "equilibrium")


class PaperQuarterCar:
    """Right-hand side of eqs. 5-6 with states (z1, z2, v1, v2, A) for a road ``road(t) -> (zr, zr_dot)``.

    ``p`` holds the model parameter values by name (:func:`oracle_parameters`).
    """

    def __init__(self, p: dict[str, float], road: Road, tyre_reference: str = "equilibrium") -> None:
        self.p, self.road, self.tyre_reference = dict(p), road, tyre_reference
        self.n_rhs = 0
        if tyre_reference == "free_radius":
            load = (p["m1"] + p["m2"]) * p["g"]
            self.delta0 = brentq(lambda d: self._cubic(d) - load, 0.0, 1.0, xtol=1e-15)

    def _cubic(self, d: float) -> float:
        p = self.p
        return p["c3"] * d + p["c4"] * d**2 + p["c5"] * d**3

    def forces(self, t: float, x: np.ndarray) -> tuple[float, float, float, float]:
        z1, z2, v1, v2 = x[0], x[1], x[2], x[3]
        zr, _ = self.road(t)
        return self._forces(z1, z2, v1, v2, zr)

    def _forces(self, z1: float, z2: float, v1: float, v2: float, zr: float) -> tuple[float, float, float, float]:
        p = self.p
        dz, dv, D = z2 - z1, v2 - v1, z1 - zr
        F_s = p["c1"] * dz + p["c2"] * dz**3
        w = p["v_scale"] * dv
        k23 = np.where(dv > 0, p["k_rebound"], p["k_compression"])
        F_sh = (p["k1"] + k23 * w + p["k4"] * w * np.abs(w)) * (p["k5"] + p["k6"] * np.tanh(dz / (3 * p["sigma_dz"])))
        if self.tyre_reference == "equilibrium":
            F_t = self._cubic(D)
        else:
            F_t = self._cubic(self.delta0) - self._cubic(self.delta0 - D)
        return F_s, F_sh, F_t, dv

    def __call__(self, t: float, x: np.ndarray) -> np.ndarray:
        self.n_rhs += 1
        p = self.p
        F_s, F_sh, F_t, dv = self.forces(t, x)
        return np.array([x[2], x[3], (F_s + F_sh - F_t) / p["m1"], (-F_s - F_sh) / p["m2"], F_sh * dv])

    def rest_point(self, zr: float = 0.0) -> np.ndarray:
        """State (z1, z2, 0, 0, 0) at rest on a flat road at height ``zr`` [m] (scipy ``root``).

        A damper law with a force at zero velocity (Table 1: k1*k5 = -42.3 N) moves the rest point
        off the static equilibrium z = 0, so it is solved for, from z = zr.
        """
        p = self.p

        def accelerations(z: np.ndarray) -> np.ndarray:
            F_s, F_sh, F_t, _ = self._forces(z[0], z[1], 0.0, 0.0, zr)
            return np.array([(F_s + F_sh - F_t) / p["m1"], (-F_s - F_sh) / p["m2"]])

        sol = root(accelerations, np.array([zr, zr]), method="hybr", tol=1e-14)
        if not sol.success or np.max(np.abs(accelerations(sol.x))) > 1e-9:
            raise RuntimeError(f"oracle: no rest point found ({sol.message})")
        return np.array([sol.x[0], sol.x[1], 0.0, 0.0, 0.0])


def harmonic_road(amplitudes: np.ndarray, omegas: np.ndarray, phases: np.ndarray) -> Road:
    """``zr(t) = Σ a sin(ω t + φ)`` [m] and its derivative, as a callable for the oracle."""
    a, w, ph = (np.asarray(v, dtype=float) for v in (amplitudes, omegas, phases))

    def road(t: float) -> tuple[float, float]:
        arg = w * t + ph
        return float(np.sum(a * np.sin(arg))), float(np.sum(a * w * np.cos(arg)))

    return road
