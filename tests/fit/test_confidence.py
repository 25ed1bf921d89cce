"""The confidence layer on problems with known answers: the HAC widening against an analytic
regression with autocorrelated noise, unidentifiable parameters named, and several files."""

from __future__ import annotations

import numpy as np
import pytest
from records import dyno_record, vehicle_record
from shockheat.fit import FitProblem, UnidentifiableWarning, estimate
from shockheat.fit.covariance import confidence
from shockheat.simulation import Scenario

NOMINAL = dict(zip(Scenario().model().parameter_names, Scenario().parameter_vector().tolist()))


def _ar1(rng: np.random.Generator, n: int, phi: float) -> np.ndarray:
    e = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = e[0] / np.sqrt(1 - phi**2)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + e[i]
    return x


def test_hac_intervals_cover_under_autocorrelated_residuals_where_fisher_does_not():
    """Linear regression y = a + b s(t) + AR(1) noise (phi = 0.8), s a slow regressor: least
    squares is exact in one step, so the estimate's spread is known by simulation. The Fisher
    interval assumes white residuals and covers far less than 95 % (the variance of a mean of
    AR(1) noise is (1 + phi)/(1 - phi) = 9 times the white one's); the HAC intervals come close to
    the nominal joint coverage of both (about 90 %; 84 % measured on these seeds, the Bartlett
    kernel's known finite-sample shortfall), so the bound is 80 %."""
    rng = np.random.default_rng(0)
    n, trials = 2000, 200
    t = np.arange(n) / n
    design = np.column_stack([np.ones(n), np.sin(2 * np.pi * 3 * t)])
    fisher_hits = hac_hits = 0
    for _ in range(trials):
        y = design @ np.array([1.0, 0.5]) + 0.1 * _ar1(rng, n, 0.8)
        theta, *_ = np.linalg.lstsq(design, y, rcond=None)
        r = y - design @ theta
        c = confidence(["a", "b"], -design, r, [[slice(0, n)]], np.ones(2))
        z = 1.959963984540054
        sd_fisher = np.sqrt(np.diag(c.fisher))
        fisher_hits += int(np.all(np.abs(theta - [1.0, 0.5]) <= z * sd_fisher))
        hac_hits += int(np.all(np.abs(theta - [1.0, 0.5]) <= c.half_width))
    joint = 0.95**2  # both intervals covering (independent-ish estimates)
    print(f"Fisher covers both {fisher_hits / trials:.0%}, HAC {hac_hits / trials:.0%} (nominal about {joint:.0%})")
    assert fisher_hits / trials < 0.6
    assert hac_hits / trials > 0.8


def test_parameters_that_enter_as_a_product_are_named_unidentifiable():
    """The damper force of eq. 3 is (k23 dv)(k5 + k6 tanh): scaling k5 by c and both slopes by
    1/c leaves it unchanged (k1 = k4 = 0 and k6 = 0 in this set), so k_rebound, k_compression and
    k5 cannot be told apart on a dyno; k6 can."""
    record = dyno_record({}, seed=0, duration=4.0)
    problem = FitProblem([record], free=["k_rebound", "k_compression", "k5"], fixed={"k6": 0.0})
    with pytest.warns(UnidentifiableWarning, match="k_rebound, k_compression, k5"):
        result = estimate(problem)
    assert set(result.unidentifiable) == {"k_rebound", "k_compression", "k5"}
    assert all(result.ci95[n] is None for n in result.unidentifiable)
    assert result.to_dict()["unidentifiable"] == ["k_rebound", "k_compression", "k5"]


def test_a_parameter_the_data_cannot_see_is_named():
    """A mass on a dyno record has no influence (a zero column): unidentifiable, the damper's
    slope beside it is fitted with an interval."""
    record = dyno_record({}, seed=1, duration=3.0)
    with pytest.warns(UnidentifiableWarning, match="m2"):
        result = estimate(FitProblem([record], free=["k_rebound", "m2"]))
    assert result.unidentifiable == ("m2",)
    assert result.ci95["k_rebound"] is not None


def test_two_files_with_different_roads_fit_narrower_than_one():
    """Two drives (ISO C and ISO D roads, other seeds) share the parameters: the intervals of the
    joint fit are narrower than those from either file alone (more information; by about 1/sqrt(2)
    for equal information), and both files' residuals are in the stacked vector."""
    truth = {"sigma_dz": 0.0094}
    one = vehicle_record(truth, 1, road="iso-C")
    two = vehicle_record(truth, 2, road="iso-D", speed=10.0)
    free = ["m2", "k_rebound", "k_compression"]
    fixed = {"sigma_dz": 0.0094, "m2": 270.0, "k_rebound": 1800.0}
    alone = [estimate(FitProblem([r], free=free, fixed=fixed)) for r in (one, two)]
    joint = estimate(FitProblem([one, two], free=free, fixed=fixed))
    assert len(joint.problem.files) == 2
    assert joint.problem.size == sum(a.problem.size for a in alone)
    for name in free:
        width = {k: np.diff(r.ci95[name])[0] for k, r in (("one", alone[0]), ("two", alone[1]), ("joint", joint))}
        assert width["joint"] < min(width["one"], width["two"]), (name, width)
        low, high = joint.ci95[name]
        assert low <= NOMINAL[name] <= high  # the records were made with the set's values


def test_a_direction_the_data_do_not_fix_is_undetermined_not_narrow():
    """y = (a + b) s(t) + noise: only a + b is fixed by the data (the gas spring in parallel with
    the main spring is such a pair). The pseudo-inverse leaves the null direction a - b out, so
    its marginal variances come out as small as those of a + b alone; both are therefore named
    ``undetermined``, and the diagnosis's marginal interval for them is unbounded. A third
    parameter c with its own regressor stays determined."""
    from types import SimpleNamespace

    from shockheat.diagnosis.fitting import _marginal

    rng = np.random.default_rng(3)
    n = 2000
    t = np.arange(n) / n
    s = np.sin(2 * np.pi * 3 * t)
    design = np.column_stack([s, s, np.cos(2 * np.pi * 5 * t)])
    r = 0.1 * rng.standard_normal(n)
    c = confidence(["a", "b", "c"], -design, r, [[slice(0, n)]], np.ones(3))
    assert set(c.undetermined) == {"a", "b"}
    assert np.diag(c.covariance)[0] < 1.0  # the pseudo-inverse's marginal: no uncertainty left
    result = SimpleNamespace(problem=SimpleNamespace(free=("a", "b", "c")), confidence=c,
                             values={"a": 0.3, "b": 0.2, "c": 1.0})  # fmt: skip
    assert _marginal(result, "a") == (-np.inf, np.inf)  # type: ignore[arg-type]
    lo, hi = _marginal(result, "c")  # type: ignore[arg-type]
    assert np.isfinite(lo) and np.isfinite(hi) and lo < 1.0 < hi


def test_a_poorly_determined_direction_widens_the_intervals_as_ordinary_least_squares_says():
    """y = a s(t) + b (s(t) + 1e-5 c(t)) + noise: a and b are nearly collinear (relative singular
    value about 1e-5, below the identifiability limit, above the numerical one). The inverse keeps
    that direction, so their variances are those of ordinary least squares, s² (JᵀJ)⁻¹ by
    numpy's inverse of the 2 × 2 normal matrix (an independent path): wide, not the
    pseudo-inverse's narrow marginal, and the parameters are unidentifiable but not undetermined."""
    rng = np.random.default_rng(4)
    n = 4000
    t = np.arange(n) / n
    s = np.sin(2 * np.pi * 3 * t)
    design = np.column_stack([s, s + 1e-5 * np.cos(2 * np.pi * 5 * t)])
    r = 0.1 * rng.standard_normal(n)
    c = confidence(["a", "b"], -design, r, [[slice(0, n)]], np.ones(2))
    assert 1e-7 < c.singular_values[-1] < 1e-4
    assert set(c.unidentifiable) == {"a", "b"} and c.undetermined == ()
    expected = float(r @ r) / (n - 2) * np.linalg.inv(design.T @ design)
    np.testing.assert_allclose(np.diag(c.fisher), np.diag(expected), rtol=1e-4)
    assert np.sqrt(c.covariance[0, 0]) > 100.0  # some 1e5 times the noise-only deviation 0.1/sqrt(n/2)
