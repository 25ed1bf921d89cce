"""Roads as sums of sines: random-phase harmonic synthesis of a PSD, and the paper's good asphalt."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from .base import FloatArray, Road
from .iso8608 import ISO8608_N_MAX, ISO8608_N_MIN, iso8608_gd0, iso8608_psd

__all__ = ["HarmonicRoad", "polyharmonic_good_asphalt"]

#: Points x harmonics evaluated at once by :meth:`HarmonicRoad.elevation` and its kin (bounds
#: temporary memory to about 8 MB per work array).
_CHUNK_ELEMENTS = 1 << 20
#: Most points between two anchors of :meth:`HarmonicRoad.sample` (where every phase is evaluated
#: directly).
_ANCHOR_SPACING = 1024


def _checked_psd(psd_function: Callable[[FloatArray], ArrayLike], n: FloatArray) -> FloatArray:
    gd = np.asarray(psd_function(n), dtype=float)
    if gd.shape != n.shape or not np.all(np.isfinite(gd)) or np.any(gd < 0.0):
        raise InputError("from_psd: psd_function must return finite values >= 0, one per n")
    return gd


def _cell_integrals(psd_function: Callable[[FloatArray], ArrayLike], edges: FloatArray) -> FloatArray:
    """∫ Gd dn [m^2] over each cell [e_k, e_k+1], by 8-point Gauss-Legendre in u = ln n
    (dn = n du: exact to round-off for the power laws of ISO 8608 over cells of a few %)."""
    nodes, weights = np.polynomial.legendre.leggauss(8)
    lo, hi = np.log(edges[:-1]), np.log(edges[1:])
    u = 0.5 * (lo + hi)[:, None] + 0.5 * (hi - lo)[:, None] * nodes[None, :]
    n = np.exp(u)
    gd = _checked_psd(psd_function, n.ravel()).reshape(n.shape)
    return np.asarray(0.5 * (hi - lo) * ((gd * n) @ weights), dtype=float)


class HarmonicRoad(Road):
    """Sum of sines: z(x) = sum_k a_k sin(2 pi n_k x + phi_k).

    Parameters
    ----------
    spatial_frequencies : n_k [cycles/m], finite, > 0.
    amplitudes : a_k [m], finite.
    phases : phi_k [rad], finite.
    bandwidths : optional Δn_k [cycles/m] each harmonic represents (set by :meth:`from_psd`);
        used by :meth:`realised_psd` and :meth:`psd` documentation only.
    target_psd : optional callable Gd(n) [m^3] the harmonics were drawn from; returned by
        :meth:`psd` (inside the synthesised band, zero outside).
    band : (n_min, n_max) [cycles/m] of the synthesis, used with ``target_psd``.

    The derivative is analytic: dz/dx = sum_k 2 pi n_k a_k cos(2 pi n_k x + phi_k).
    Evaluation is vectorised in chunks of about 2**20 (point, harmonic) pairs, so 400 harmonics
    on 1e5 points need ~8 MB of temporaries rather than 320 MB.
    """

    def __init__(
        self,
        spatial_frequencies: ArrayLike,
        amplitudes: ArrayLike,
        phases: ArrayLike,
        *,
        bandwidths: ArrayLike | None = None,
        target_psd: Callable[[FloatArray], FloatArray] | None = None,
        band: tuple[float, float] | None = None,
    ) -> None:
        n = np.atleast_1d(np.asarray(spatial_frequencies, dtype=float)).copy()
        a = np.atleast_1d(np.asarray(amplitudes, dtype=float)).copy()
        p = np.atleast_1d(np.asarray(phases, dtype=float)).copy()
        if not (n.ndim == a.ndim == p.ndim == 1) or not (n.size == a.size == p.size):
            raise InputError(
                "HarmonicRoad: spatial_frequencies, amplitudes and phases must be 1-D and of equal "
                f"length (got {n.shape}, {a.shape}, {p.shape})"
            )
        if not (np.all(np.isfinite(n)) and np.all(np.isfinite(a)) and np.all(np.isfinite(p))):
            raise InputError("HarmonicRoad: frequencies, amplitudes and phases must be finite")
        if np.any(n <= 0.0):
            raise InputError("HarmonicRoad: spatial frequencies [cycles/m] must be > 0")
        self.spatial_frequencies: FloatArray = n
        self.amplitudes: FloatArray = a
        self.phases: FloatArray = p
        self.bandwidths: FloatArray | None = None if bandwidths is None else np.asarray(bandwidths, dtype=float).copy()
        self._target_psd = target_psd
        self.band = band
        for arr in (self.spatial_frequencies, self.amplitudes, self.phases):
            arr.setflags(write=False)

    # -- constructors ------------------------------------------------------------------------
    @classmethod
    def from_psd(
        cls,
        psd_function: Callable[[FloatArray], ArrayLike],
        n_min: float,
        n_max: float,
        n_harmonics: int,
        seed: int | None,
        spacing: str = "linear",
    ) -> HarmonicRoad:
        """Harmonic sum whose expected PSD is ``psd_function`` over [n_min, n_max].

        The band is split into n_harmonics cells [e_k, e_k+1] (equal widths for
        spacing="linear", equal ratios for "log" and "log-jittered"). For "linear" and "log"
        harmonic k sits at the cell centre (arithmetic, geometric) with

            a_k = sqrt(2 Gd(n_k) Δn_k),    phi_k ~ U[0, 2 pi)  (numpy default_rng(seed)),

        so each harmonic carries the variance a_k^2 / 2 = Gd(n_k) Δn_k of its cell and
        sum_k a_k^2/2 ≈ ∫ Gd dn (the random-phase harmonic synthesis of Shinozuka & Jan, J. Sound
        Vib. 25 (1972) 111-128). Evenly spaced harmonics recur: z(x + 1/Δn) is z(x) with every
        phase advanced by one angle (see :meth:`repeat_length`). For "log-jittered" harmonic k
        sits at a point drawn log-uniformly inside its cell (after the phases, from the same
        generator) and carries the PSD integrated over its own cell,
        a_k = sqrt(2 ∫_{e_k}^{e_k+1} Gd dn) (8-point Gauss-Legendre in log n), so no two
        harmonics keep a common spacing and the profile does not recur. The same seed gives the
        same bits.

        Parameters
        ----------
        psd_function : Gd(n) [m^3] of n [cycles/m].
        n_min, n_max : band [cycles/m], 0 < n_min < n_max.
        n_harmonics : number of harmonics, >= 1.
        seed : seed for ``numpy.random.default_rng`` (phases, and the jitter of "log-jittered").
        spacing : "linear", "log" or "log-jittered".
        """
        if not (math.isfinite(n_min) and math.isfinite(n_max) and 0.0 < n_min < n_max):
            raise InputError(f"from_psd: need 0 < n_min < n_max, got n_min={n_min}, n_max={n_max}")
        if int(n_harmonics) != n_harmonics or n_harmonics < 1:
            raise InputError(f"from_psd: n_harmonics must be an integer >= 1, got {n_harmonics!r}")
        n_harmonics = int(n_harmonics)
        if spacing == "linear":
            edges = np.linspace(n_min, n_max, n_harmonics + 1)
            centres = 0.5 * (edges[:-1] + edges[1:])
        elif spacing in ("log", "log-jittered"):
            edges = np.geomspace(n_min, n_max, n_harmonics + 1)
            centres = np.sqrt(edges[:-1] * edges[1:])
        else:
            raise InputError(f"from_psd: spacing must be 'linear', 'log' or 'log-jittered', got {spacing!r}")
        widths = np.diff(edges)
        rng = np.random.default_rng(seed)
        phases = rng.uniform(0.0, 2.0 * np.pi, size=n_harmonics)
        if spacing == "log-jittered":
            centres = np.exp(rng.uniform(np.log(edges[:-1]), np.log(edges[1:])))
            variances = _cell_integrals(psd_function, edges)
        else:
            variances = _checked_psd(psd_function, centres) * widths
        amplitudes = np.sqrt(2.0 * variances)

        def target(n: FloatArray) -> FloatArray:
            return np.asarray(psd_function(n), dtype=float)

        return cls(
            centres,
            amplitudes,
            phases,
            bandwidths=widths,
            target_psd=target,
            band=(float(n_min), float(n_max)),
        )

    @classmethod
    def iso8608(
        cls,
        road_class: str,
        n_min: float = ISO8608_N_MIN,
        n_max: float = ISO8608_N_MAX,
        n_harmonics: int = 400,
        seed: int | None = 0,
        spacing: str = "linear",
        waviness: float = 2.0,
    ) -> HarmonicRoad:
        """Random-phase harmonic realisation of an ISO 8608 class (see :meth:`from_psd`).

        Defaults cover the ISO 8608:2016 classification band 0.011 .. 2.83 cycles/m; a wider band
        is allowed (e.g. up to 10 cycles/m for short wavelengths the tyre still feels, or
        down to 0.005 cycles/m). Gd is :func:`iso8608_psd` with waviness w.
        """
        iso8608_gd0(road_class)  # validate early with the class-listing message

        def gd(n: FloatArray) -> FloatArray:
            return iso8608_psd(n, road_class, waviness)

        return cls.from_psd(gd, n_min, n_max, n_harmonics, seed, spacing)

    # -- evaluation --------------------------------------------------------------------------
    def _sum(self, x: ArrayLike, derivative: int) -> FloatArray:
        x_arr = np.asarray(x, dtype=float)
        flat = x_arr.ravel()
        out = np.empty_like(flat)
        omega = 2.0 * np.pi * self.spatial_frequencies  # [rad/m]
        func: Callable[..., FloatArray]
        if derivative == 0:
            weights = self.amplitudes
            func = np.sin
        elif derivative == 1:
            weights = self.amplitudes * omega
            func = np.cos
        else:  # derivative == -1: antiderivative  -a/omega cos(...)
            weights = -self.amplitudes / omega
            func = np.cos
        chunk = max(1, _CHUNK_ELEMENTS // max(1, omega.size))
        for start in range(0, flat.size, chunk):
            xs = flat[start : start + chunk]
            arg = np.multiply.outer(xs, omega)
            arg += self.phases
            out[start : start + chunk] = func(arg, out=arg) @ weights
        return out.reshape(x_arr.shape)

    def sample(self, x0: float, dx: float, n_points: int) -> tuple[FloatArray, FloatArray]:
        """Elevation [m] and slope [-] on x_j = x0 + j*dx, by the core's phase rotation.

        The points are split into blocks of B = min(n, 1024, max(64, isqrt(n))) starting at the
        anchors X_a = x0 + (dx B) a. At each anchor every phase theta_ak = omega_k X_a + phi_k
        (omega_k = 2 pi n_k) is evaluated directly, so no round-off accumulates along the road;
        inside a block the phasors a_k e^{i theta_ak} are rotated by exactly evaluated steps
        e^{i omega_k dx b} and, within tiles of 64 points, carried by the three-term recurrence of
        the sine (``shockheat._core.sample_harmonics``, vectorised, the GIL released), which keeps
        the sum within a few 1e-16 of sum_k |a_k| of the direct sum with the same anchors (an
        hour's table at 1 ms, 3.6e6 points x 400 harmonics, in about 0.2 s). One thread: on a
        busy 2-core machine a second one gained nothing. Without the compiled core,
        the direct NumPy sum of :meth:`elevation` and :meth:`slope`.
        """
        if not (math.isfinite(dx) and dx > 0.0) or int(n_points) != n_points or n_points < 1:
            raise InputError(f"sample: need dx > 0 m and n_points >= 1, got {dx!r}, {n_points!r}")
        n_points = int(n_points)
        try:
            from .. import _core
        except ImportError:  # pragma: no cover - only without a built extension
            return super().sample(x0, dx, n_points)
        block = min(n_points, _ANCHOR_SPACING, max(64, math.isqrt(n_points)))
        anchors = np.asarray(x0 + dx * block * np.arange(-(-n_points // block)), dtype=np.float64)
        omega = 2.0 * np.pi * self.spatial_frequencies
        return _core.sample_harmonics(omega, self.amplitudes, self.phases, anchors, block, dx, n_points, threads=1)

    def elevation(self, x: ArrayLike) -> FloatArray:
        """z(x) = sum_k a_k sin(2 pi n_k x + phi_k) [m]."""
        return self._sum(x, 0)

    def slope(self, x: ArrayLike) -> FloatArray:
        """dz/dx = sum_k 2 pi n_k a_k cos(2 pi n_k x + phi_k) [-] (exact)."""
        return self._sum(x, 1)

    def antiderivative(self, x: ArrayLike) -> FloatArray:
        """F(x) = -sum_k a_k / (2 pi n_k) cos(2 pi n_k x + phi_k) [m^2]."""
        return self._sum(x, -1)

    # -- spectra -----------------------------------------------------------------------------
    def psd(self, n: ArrayLike) -> FloatArray:
        """Target PSD Gd(n) [m^3] the harmonics stand for (zero outside the synthesis band).

        Only defined for roads built by :meth:`from_psd` / :meth:`iso8608`; a hand-built
        harmonic sum is a line spectrum, for which use :meth:`realised_psd`.
        """
        if self._target_psd is None or self.band is None:
            raise NotImplementedError(
                "this HarmonicRoad was built from explicit harmonics and stands for no continuous "
                "PSD; use realised_psd(n_edges) for its band-averaged line spectrum"
            )
        n_arr = np.asarray(n, dtype=float)
        inside = (n_arr >= self.band[0]) & (n_arr <= self.band[1])
        out = np.zeros_like(n_arr)
        if np.any(inside):
            out[inside] = self._target_psd(n_arr[inside])
        return out

    def variance(self) -> float:
        """Variance of z over a long distance: sum_k a_k^2 / 2 [m^2] (distinct n_k)."""
        return float(0.5 * np.sum(self.amplitudes**2))

    def realised_psd(self, n_edges: ArrayLike) -> FloatArray:
        """Band-averaged PSD [m^3] the harmonics actually realise.

        For bands [e_i, e_i+1): G_i = sum_{n_k in band} (a_k^2 / 2) / (e_i+1 - e_i), i.e. the
        variance of the harmonics in the band divided by its width (Parseval for a sum of
        sines with distinct frequencies). Returns len(n_edges) - 1 values.
        """
        edges = np.asarray(n_edges, dtype=float)
        if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0.0):
            raise InputError("realised_psd: n_edges must be a strictly increasing 1-D array")
        power, _ = np.histogram(self.spatial_frequencies, bins=edges, weights=0.5 * self.amplitudes**2)
        return power / np.diff(edges)

    def autocorrelation(self, lag: ArrayLike) -> FloatArray:
        """Autocorrelation coefficient [-] of z over a long distance at ``lag`` [m]:
        sum_k (a_k^2/2) cos(2 pi n_k lag) / sum_k (a_k^2/2) (distinct n_k)."""
        lags = np.asarray(lag, dtype=float)
        weights = 0.5 * self.amplitudes**2
        cos = np.cos(2.0 * np.pi * np.multiply.outer(lags, self.spatial_frequencies))
        return np.asarray(cos @ weights / weights.sum(), dtype=float)

    def repeat_length(self) -> float | None:
        """Distance [m] after which the profile recurs, or None where it does not.

        Harmonics evenly spaced by Δn (to 1e-9 relative) recur after 1/Δn: z(x + 1/Δn) is z(x)
        with every phase advanced by the one angle 2 pi n_1/Δn, an exact repeat when the n_k
        are multiples of Δn, otherwise one with the correlation :meth:`autocorrelation` (1/Δn).
        """
        n = self.spatial_frequencies
        if n.size < 2:
            return 1.0 / float(n[0])
        spacing = np.diff(np.sort(n))
        if np.ptp(spacing) <= 1e-9 * spacing.mean():
            return float(1.0 / spacing.mean())
        return None

    def describe(self) -> str:
        """Harmonics, band [cycles/m], rms [m], and the repeat length [m] with the correlation
        at that lag where the harmonics are evenly spaced (:meth:`repeat_length`)."""
        n = self.spatial_frequencies
        head = (
            f"{n.size} harmonics, n = {n.min():.4g}..{n.max():.4g} cycles/m, rms elevation "
            f"{1e3 * math.sqrt(self.variance()):.3g} mm; "
        )
        length = self.repeat_length()
        if length is None:
            return head + "irregularly spaced: does not recur"
        correlation = float(self.autocorrelation(length))
        return head + f"evenly spaced: recurs every {length:.6g} m (correlation {correlation:.3f} at that lag)"

    def __repr__(self) -> str:
        n = self.spatial_frequencies
        return (
            f"HarmonicRoad({n.size} harmonics, n = {n.min():.4g}..{n.max():.4g} cycles/m, "
            f"rms = {math.sqrt(self.variance()):.4g} m)"
        )


def polyharmonic_good_asphalt(seed: int | None = 0, n_harmonics: int = 400) -> HarmonicRoad:
    """The paper's "polyharmonic" good-asphalt excitation — our reading of it.

    The paper (Demić, Diligenski, Milovanović, J. Appl. Eng. Sci. 11(1), article 246: "a
    poliharmonial function ... good approximation for the actual road microprofile", Fig. 2) does
    not give the harmonics, their amplitudes or the band. This is a
    documented model choice, not the paper's data:

    - ISO 8608:2016 class A (Gd(n0) = 16e-6 m^3 at n0 = 0.1 cycles/m, waviness w = 2), the class
      of very good / good asphalt;
    - band 0.011 .. 2.83 cycles/m (the ISO 8608 classification band: wavelengths 0.35 .. 91 m;
      at 10 m/s this is 0.11 .. 28 Hz, at 35 m/s 0.39 .. 99 Hz, covering both body and wheel
      modes);
    - ``n_harmonics`` harmonics in cells of equal frequency ratio (1.4 % apart for 400), each at
      a log-uniform random point of its cell and carrying Gd integrated over its cell, with
      uniform phases, all from ``numpy.random.default_rng(seed)`` (``spacing="log-jittered"`` of
      :meth:`HarmonicRoad.from_psd`).

    The irregular spacing keeps the road from recurring: 400 evenly spaced harmonics 0.00705
    cycles/m apart would recur (correlation 0.93) every 142 m, 14 s at 10 m/s, so an hour's
    record would re-drive one short stretch. The rms elevation is the class integral over the
    band, ≈ 3.8 mm (∫Gd dn = Gd(n0) n0^2 (1/n_min - 1/n_max)).
    """
    return HarmonicRoad.iso8608(
        "A", n_min=ISO8608_N_MIN, n_max=ISO8608_N_MAX, n_harmonics=n_harmonics, seed=seed, spacing="log-jittered"
    )
