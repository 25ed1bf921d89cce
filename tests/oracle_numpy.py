"""An independent NumPy transcription of the paper's equations, for tests and benchmarks only.

This is deliberately *not* derived from the CasADi model: it is the test oracle, written from the
paper (eqs. 2-6, Table 1) and its readings (free-radius tyre), so that an error in the symbolic model or its
generated code shows as a disagreement. The product never uses it.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq


class PaperQuarterCar:
    """Right-hand side of eqs. 5-6 with states (z1, z2, v1, v2, A) for a road ``road(t) -> (zr, zr_dot)``.

    ``p`` holds the model parameter values by name (``shockheat.model.BASE_PARAMETERS`` names).
    """

    def __init__(self, p: dict, road, tyre_reference: str = "equilibrium"):
        self.p, self.road, self.tyre_reference = dict(p), road, tyre_reference
        self.n_rhs = 0
        if tyre_reference == "free_radius":
            load = (p["m1"] + p["m2"]) * p["g"]
            self.delta0 = brentq(lambda d: self._cubic(d) - load, 0.0, 1.0, xtol=1e-15)

    def _cubic(self, d):
        p = self.p
        return p["c3"] * d + p["c4"] * d**2 + p["c5"] * d**3

    def forces(self, t, x):
        p = self.p
        z1, z2, v1, v2 = x[0], x[1], x[2], x[3]
        zr, _ = self.road(t)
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

    def __call__(self, t, x):
        self.n_rhs += 1
        p = self.p
        F_s, F_sh, F_t, dv = self.forces(t, x)
        return np.array([x[2], x[3], (F_s + F_sh - F_t) / p["m1"], (-F_s - F_sh) / p["m2"], F_sh * dv])


def harmonic_road(amplitudes, omegas, phases):
    """``zr(t) = Σ a sin(ω t + φ)`` [m] and its derivative, as a callable for the oracle."""
    a, w, ph = (np.asarray(v, dtype=float) for v in (amplitudes, omegas, phases))

    def road(t):
        arg = w * t + ph
        return float(np.sum(a * np.sin(arg))), float(np.sum(a * w * np.cos(arg)))

    return road
