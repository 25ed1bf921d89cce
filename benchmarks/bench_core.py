"""Speed of the simulation core against baselines, all run in this one script.

The paper scenario: case D (10 m/s, new), 10.24 s of the polyharmonic good-asphalt road
(400 harmonics), outputs every 0.01 s, for both shipped parameter sets: Table 1 read literally
(``zastava1100-paper``, whose wheel falls into the tyre cubic's far rest point: a regime no user
simulates, kept because it is the paper's own reading) and the physically consistent set
(``zastava1100-consistent``, free-radius tyre: the headline figure). Every path is checked against a tight
reference (scipy Radau, rtol 1e-10, on the NumPy oracle with the analytic road), so speed is
compared at stated accuracy. Prints absolute times (best of several repeats), ratios, RHS
evaluation counts and errors.

    python benchmarks/bench_core.py
"""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from oracle_numpy import PaperQuarterCar  # noqa: E402
from shockheat import Scenario, engine  # noqa: E402
from shockheat.road import FlatRoad, HarmonicRoad, polyharmonic_good_asphalt  # noqa: E402
from shockheat.simulation import core_request  # noqa: E402

DURATION, SPEED, RTOL, ATOL = 10.24, 10.0, 1e-6, 1e-9


def best_time(fn, repeats=7):
    best, out = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return best, out


VEHICLES = ("zastava1100-consistent", "zastava1100-paper")


def main() -> None:
    for vehicle in VEHICLES:
        print(f"\n================ {vehicle} ================")
        bench_paths(vehicle)
    bench_road_and_batch(VEHICLES[0])


def bench_paths(vehicle: str) -> None:
    """Every path on the paper scenario for ``vehicle``, against a tight scipy reference."""
    road = polyharmonic_good_asphalt(seed=0)
    scenario = Scenario(vehicle=vehicle, speed=SPEED, duration=DURATION, road=road,
                        parameters={"sigma_dz": 0.005}, rtol=RTOL, atol=ATOL)  # fmt: skip
    model, request = core_request(scenario)
    p = request.p
    handle = engine.load_core_model(model)
    t_out = request.t_out
    names = model.output_names
    pdict = dict(zip(model.parameter_names, p))
    x0 = request.x0
    iz2 = names.index("z2")

    # ---------------------------------------------------------------- reference
    w = 2 * np.pi * road.spatial_frequencies * SPEED
    a, ph = road.amplitudes, road.phases

    def analytic_road(t):
        arg = w * t + ph
        return float(a @ np.sin(arg)), float((a * w) @ np.cos(arg))

    ref_model = PaperQuarterCar(pdict, analytic_road, model.tyre_reference)
    start = time.perf_counter()
    ref = solve_ivp(ref_model, (0, DURATION), x0[:5], method="Radau", t_eval=t_out, rtol=1e-10, atol=1e-13)
    print(f"reference: scipy Radau rtol 1e-10, analytic road: {time.perf_counter() - start:.1f} s, "
          f"{ref_model.n_rhs} RHS evaluations")  # fmt: skip
    z2_ref, A_ref = ref.y[1], ref.y[4]
    z2_scale = np.ptp(z2_ref)

    def errors(z2, A_end):
        return np.max(np.abs(z2 - z2_ref)) / z2_scale, abs(A_end - A_ref[-1]) / abs(A_ref[-1])

    rows = []

    # ---------------------------------------------------------------- our core
    def core_run(method, req=request, **kw):
        r = engine.CoreRequest(**{**req.__dict__, "method": method, **kw})
        return engine.run(handle, [r])[0]

    t_cv, out = best_time(lambda: core_run("cvodes", multistep="bdf"))
    err_cv = errors(out["y"][:, iz2], out["x"][-1, 4])
    rows.append(("shockheat core, CVODES BDF rtol 1e-6", t_cv, out["stats"].get("rhs_evals"), *err_cv))
    t_adams, o = best_time(lambda: core_run("cvodes", multistep="adams"))
    rows.append(
        (
            "shockheat core, CVODES Adams rtol 1e-6",
            t_adams,
            o["stats"].get("rhs_evals"),
            *errors(o["y"][:, iz2], o["x"][-1, 4]),
        )
    )
    tighter = {}
    for rtol in (1e-7, 1e-8):
        t_tight, o = best_time(lambda rtol=rtol: core_run("cvodes", multistep="bdf", rtol=rtol, atol=rtol * 1e-3))
        tighter[rtol] = (t_tight, *errors(o["y"][:, iz2], o["x"][-1, 4]))
        rows.append(
            (f"shockheat core, CVODES BDF rtol {rtol:.0e}", t_tight, o["stats"].get("rhs_evals"), *tighter[rtol][1:])
        )
    t_rk, out = best_time(lambda: core_run("rk4", fixed_step=1e-3))
    rows.append(
        ("shockheat core, RK4 1 kHz", t_rk, out["stats"].get("rhs_evals"), *errors(out["y"][:, iz2], out["x"][-1, 4]))
    )

    # ---------------------------------------------------------------- CasADi integrator
    s = model.symbolic()
    grid = request.road_t0 + request.road_dt * np.arange(request.road_zr.size)
    zr_i = ca.interpolant("zr", "linear", [grid], request.road_zr)
    zrd_i = ca.interpolant("zrd", "linear", [grid], request.road_zr_dot)
    ode = ca.substitute(s.rhs, s.u, ca.vertcat(zr_i(s.t), zrd_i(s.t)))
    integ = ca.integrator("I", "cvodes", {"t": s.t, "x": s.x, "p": s.p, "ode": ode}, 0.0, t_out[1:],
                          {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 500000})  # fmt: skip
    t_ca, X = best_time(lambda: np.asarray(integ(x0=x0, p=p)["xf"]))
    rows.append(("CasADi integrator('cvodes')", t_ca, None, *errors(np.r_[x0[1], X[1]], X[4, -1])))

    # ---------------------------------------------------------------- scipy
    table_road = lambda t: (np.interp(t, grid, request.road_zr), np.interp(t, grid, request.road_zr_dot))  # noqa: E731
    for method in ("LSODA", "RK45"):
        rhs = PaperQuarterCar(pdict, table_road, model.tyre_reference)
        t_sp, sol = best_time(lambda rhs=rhs, method=method: solve_ivp(rhs, (0, DURATION), x0[:5], method=method,
                                                                       t_eval=t_out, rtol=RTOL, atol=ATOL),
                              repeats=2)  # fmt: skip
        n_per_run = rhs.n_rhs // 2  # best_time ran it twice
        rows.append((f"scipy solve_ivp {method}, NumPy RHS", t_sp, n_per_run, *errors(sol.y[1], sol.y[4, -1])))

    # ---------------------------------------------------------------- hand-written C RK4
    t_c, (z2_c, A_c) = hand_written_rk4(road, pdict, x0, t_out, model.tyre_reference, ref_model)
    rows.append(("hand-written C RK4 1 kHz (limit)", t_c, 4 * int(DURATION / 1e-3), *errors(z2_c, A_c)))

    print(f"\n{'path':<38}{'time [ms]':>10}{'RHS evals':>11}{'z2 err':>10}{'Psr err':>10}")
    for name, t, n, ez, ea in rows:
        print(f"{name:<38}{t * 1e3:>10.2f}{(n if n else 0):>11}{ez:>10.1e}{ea:>10.1e}")

    scipy_lsoda, lsoda_err = next((r[1], r[3]) for r in rows if "LSODA" in r[0])
    # At equal or better accuracy: the loosest CVODES tolerance whose z2 error is <= LSODA's.
    candidates = [(t_cv, err_cv[0], 1e-6)] + [(v[0], v[1], k) for k, v in tighter.items()]
    t_eq, err_eq, rtol_eq = next(((t, e, k) for t, e, k in candidates if e <= lsoda_err), candidates[-1])
    print("\nratios (baseline time / ours; > 1 means we are faster):")
    print(f"  CVODES core vs scipy LSODA, both rtol 1e-6 {scipy_lsoda / t_cv:8.1f}x")
    print(
        f"  CVODES core (rtol {rtol_eq:.0e}, z2 err {err_eq:.1e}) vs scipy LSODA (z2 err {lsoda_err:.1e}) "
        f"{scipy_lsoda / t_eq:8.1f}x   (target >= 10 at equal or better accuracy)"
    )
    print(f"  CVODES core vs CasADi integrator  {t_ca / t_cv:8.1f}x   (target >= 1.5)")
    print(f"  RK4 core vs scipy LSODA           {scipy_lsoda / t_rk:8.1f}x")
    print(f"  RK4 core / hand-written C RK4     {t_rk / t_c:8.2f}    (target <= 2)")


def bench_road_and_batch(vehicle: str) -> None:
    """What the road's harmonics cost, and the batch speed-up on threads, for ``vehicle``."""
    road = polyharmonic_good_asphalt(seed=0)
    model, request = core_request(
        Scenario(vehicle=vehicle, speed=SPEED, duration=DURATION, road=road, parameters={"sigma_dz": 0.005},
                 rtol=RTOL, atol=ATOL)
    )  # fmt: skip
    handle = engine.load_core_model(model)

    def core_run(method, req=request, **kw):
        r = engine.CoreRequest(**{**req.__dict__, "method": method, **kw})
        return engine.run(handle, [r])[0]

    t_rk, _ = best_time(lambda: core_run("rk4", fixed_step=1e-3))
    t_cv, _ = best_time(lambda: core_run("cvodes"))
    print(f"\n================ road cost and batches ({vehicle}) ================")
    flat_req = core_request(Scenario(vehicle=vehicle, speed=SPEED, duration=DURATION, road=FlatRoad(),
                                     parameters={"sigma_dz": 0.005}))[1]  # fmt: skip
    few = HarmonicRoad(road.spatial_frequencies[::100], road.amplitudes[::100] * 10, road.phases[::100])
    few_req = core_request(Scenario(vehicle=vehicle, speed=SPEED, duration=DURATION, road=few,
                                    parameters={"sigma_dz": 0.005}))[1]  # fmt: skip
    t_rk_flat, _ = best_time(lambda: core_run("rk4", req=flat_req, fixed_step=1e-3))
    t_cv_few, o_few = best_time(lambda: core_run("cvodes", req=few_req))
    _, o_400 = best_time(lambda: core_run("cvodes"), repeats=1)
    per_rhs_400 = t_cv / o_400["stats"]["rhs_evals"]
    per_rhs_few = t_cv_few / o_few["stats"]["rhs_evals"]
    print("\nroad cost (400 harmonics, tabulated):")
    print(f"  RK4: 400-harmonic road / flat road              {t_rk / t_rk_flat:6.3f}  (target <= 1.2)")
    print(f"  CVODES time per RHS evaluation, 400 / 4 harmonics {per_rhs_400 / per_rhs_few:6.3f}")

    # ---------------------------------------------------------------- batch throughput
    scen = [Scenario(vehicle=vehicle, speed=v, duration=DURATION, road=polyharmonic_good_asphalt(seed=k),
                     parameters={"sigma_dz": 0.005}) for k in range(16) for v in (10.0, 35.0)]  # fmt: skip
    reqs = [core_request(sc)[1] for sc in scen]
    t1, _ = best_time(lambda: engine.run(handle, reqs, threads=1), repeats=3)
    t2, _ = best_time(lambda: engine.run(handle, reqs, threads=2), repeats=3)
    print(f"\nbatch of {len(reqs)} CVODES runs: 1 thread {t1 * 1e3:.0f} ms, 2 threads {t2 * 1e3:.0f} ms, "
          f"speed-up {t1 / t2:.2f}x (target >= 1.8; {os.cpu_count()} cores)")  # fmt: skip


C_RK4 = r"""
#include <math.h>
typedef struct { double m1, m2, c1, c2, k1, kr, kc, k4, k5, k6, sig, vs, c3, c4, c5, delta0; long free_radius; } P;
static double cubic(const P* p, double d) { return p->c3 * d + p->c4 * d * d + p->c5 * d * d * d; }
static void f(const P* p, double zr, double zrd, const double* x, double* d) {
  double dz = x[1] - x[0], dv = x[3] - x[2], D = x[0] - zr;
  double Fs = p->c1 * dz + p->c2 * dz * dz * dz;
  double w = p->vs * dv, k23 = dv > 0 ? p->kr : p->kc;
  double Fsh = (p->k1 + k23 * w + p->k4 * w * fabs(w)) * (p->k5 + p->k6 * tanh(dz / (3 * p->sig)));
  /* eq. 4 from equilibrium, or from the free radius with the static compression delta0 computed once */
  double Ft = p->free_radius ? cubic(p, p->delta0) - cubic(p, p->delta0 - D) : cubic(p, D);
  d[0] = x[2]; d[1] = x[3]; d[2] = (Fs + Fsh - Ft) / p->m1; d[3] = (-Fs - Fsh) / p->m2; d[4] = Fsh * dv;
}
/* road tables at h/2: zr[2i], zr[2i+1], zr[2i+2] are the values at t_i, t_i + h/2, t_i + h */
void rk4(const P* p, const double* zr, const double* zrd, long n_steps, double h, long every,
         double* x, double* z2_out) {
  double k1[5], k2[5], k3[5], k4[5], y[5];
  long k = 0;
  z2_out[k++] = x[1];
  for (long i = 0; i < n_steps; ++i) {
    f(p, zr[2*i], zrd[2*i], x, k1);
    for (int j = 0; j < 5; ++j) y[j] = x[j] + 0.5 * h * k1[j];
    f(p, zr[2*i+1], zrd[2*i+1], y, k2);
    for (int j = 0; j < 5; ++j) y[j] = x[j] + 0.5 * h * k2[j];
    f(p, zr[2*i+1], zrd[2*i+1], y, k3);
    for (int j = 0; j < 5; ++j) y[j] = x[j] + h * k3[j];
    f(p, zr[2*i+2], zrd[2*i+2], y, k4);
    for (int j = 0; j < 5; ++j) x[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    if ((i + 1) % every == 0) z2_out[k++] = x[1];
  }
}
"""


class _CParameters(ctypes.Structure):
    _fields_ = [(name, ctypes.c_double) for name in ("m1", "m2", "c1", "c2", "k1", "kr", "kc", "k4", "k5", "k6",
                                                     "sig", "vs", "c3", "c4", "c5", "delta0")] + [
        ("free_radius", ctypes.c_long)]  # fmt: skip


def hand_written_rk4(road, p, x0, t_out, tyre_reference, oracle):
    """The practical limit: a plain C RK4 at 1 kHz on a road pre-tabulated at 0.5 ms (for the
    free-radius tyre the static compression comes from the oracle, computed once per run)."""
    tmp = Path(tempfile.mkdtemp(prefix="shockheat-bench-"))
    (tmp / "rk4.c").write_text(C_RK4)
    subprocess.run(["cc", "-O2", "-fPIC", "-shared", "-o", str(tmp / "rk4.so"), str(tmp / "rk4.c"), "-lm"], check=True)
    lib = ctypes.CDLL(str(tmp / "rk4.so"))
    h, n_steps = 1e-3, int(round(DURATION / 1e-3))
    table = road.time_table(SPEED, DURATION, dt=h / 2)
    values = [p[k] for k in ("m1", "m2", "c1", "c2", "k1", "k_rebound", "k_compression", "k4", "k5", "k6", "sigma_dz",
                             "v_scale", "c3", "c4", "c5")]  # fmt: skip
    free_radius = tyre_reference == "free_radius"
    params = _CParameters(*values, getattr(oracle, "delta0", 0.0) if free_radius else 0.0, int(free_radius))
    dbl = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")
    lib.rk4.argtypes = [ctypes.c_void_p, dbl, dbl, ctypes.c_long, ctypes.c_double, ctypes.c_long, dbl, dbl]
    every = int(round((t_out[1] - t_out[0]) / h))

    def run():
        x = np.ascontiguousarray(x0[:5], dtype=float).copy()
        z2 = np.zeros(len(t_out))
        lib.rk4(ctypes.addressof(params), table.zr, table.zr_dot, n_steps, h, every, x, z2)
        return z2, x[4]

    return best_time(run)


if __name__ == "__main__":
    main()
