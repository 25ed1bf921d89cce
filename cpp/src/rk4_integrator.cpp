// Fixed-step classic RK4 for non-stiff runs without discontinuities. Output between steps by
// cubic Hermite interpolation of (x, xdot) at the step ends; four RHS evaluations per step
// (the derivative at the step end is the next step's k1). No allocation inside the loop.
#include <chrono>
#include <cmath>
#include <sstream>

#include "shockheat/errors.hpp"
#include "shockheat/simulation.hpp"

namespace shockheat {

Result integrate_rk4(const Model& model, const Request& req, Workspace& ws) {
  const auto start = std::chrono::steady_clock::now();
  const int nx = model.nx(), ny = model.ny();
  const std::size_t nt = req.t_out.size();
  const double t0 = req.t0, t_end = req.t_out.back(), h = req.fixed_step;
  const RoadTable& road = req.road;
  const GeneratedFunction& rhs = model.fn(Fn::rhs);
  const std::vector<double> d = model.derive(req.p, ws);  // parameter-only terms, once per run

  Result res;
  res.nx = nx;
  res.ny = ny;
  res.t = req.t_out;
  res.x.resize(nt * nx);
  res.y.resize(nt * ny);

  // One block for every vector: x_a, x_b, stage, k1 (= f_a), k2, k3, k4, f_b.
  std::vector<double> buf(8 * static_cast<std::size_t>(nx));
  double* xa = buf.data();
  double* xb = xa + nx;
  double* xs = xb + nx;
  double* fa = xs + nx;
  double* k2 = fa + nx;
  double* k3 = k2 + nx;
  double* k4 = k3 + nx;
  double* fb = k4 + nx;
  std::copy(req.x0.begin(), req.x0.end(), xa);

  // Inputs at a stage time and at an output time; command inputs without a column keep the
  // model's defaults.
  std::vector<double> ua = model.default_inputs(), um = ua, ue = ua;
  long rhs_evals = 0;
  auto failed = [](const GeneratedFunction& fn, double t) {
    std::ostringstream msg;
    msg.precision(8);
    msg << "generated function '" << fn.name() << "' returned an error at t = " << t << " s";
    return SolverError(msg.str(), t, solver_flag::function_error);
  };
  // Every argument is set on each call: the workspace is shared with the outputs' evaluation.
  auto f = [&](double t, const double* x, const double* u, double* out) {
    ws.arg[0] = &t;
    ws.arg[1] = x;
    ws.arg[2] = u;
    ws.arg[3] = req.p.data();
    ws.arg[4] = d.data();
    ws.res[0] = out;
    if (rhs.call(ws) != 0) throw failed(rhs, t);
    ++rhs_evals;
  };

  std::size_t k_out = 0;
  auto emit = [&](std::size_t k, double t, const double* x) {
    std::copy(x, x + nx, res.x.begin() + k * nx);
    road.eval(t, ue.data());
    if (model.eval(Fn::outputs, t, x, ue.data(), req.p.data(), d.data(), res.y.data() + k * ny, ws) != 0)
      throw failed(model.fn(Fn::outputs), t);
  };
  while (k_out < nt && req.t_out[k_out] <= t0) emit(k_out++, t0, xa);

  road.eval(t0, ua.data());
  f(t0, xa, ua.data(), fa);
  const double span = (t_end - t0) / h;
  const long n_steps = span > 0 ? static_cast<long>(std::ceil(span - 1e-9)) : 0;

  for (long n = 0; n < n_steps; ++n) {
    const double ta = t0 + static_cast<double>(n) * h;
    const double tb = (n + 1 == n_steps) ? t_end : t0 + static_cast<double>(n + 1) * h;
    const double hh = tb - ta, half = 0.5 * hh, tm = ta + half;

    road.eval(tm, um.data());
    for (int i = 0; i < nx; ++i) xs[i] = xa[i] + half * fa[i];
    f(tm, xs, um.data(), k2);
    for (int i = 0; i < nx; ++i) xs[i] = xa[i] + half * k2[i];
    f(tm, xs, um.data(), k3);
    road.eval(tb, ua.data());
    for (int i = 0; i < nx; ++i) xs[i] = xa[i] + hh * k3[i];
    f(tb, xs, ua.data(), k4);
    const double h6 = hh / 6.0;
    bool finite = true;
    for (int i = 0; i < nx; ++i) {
      xb[i] = xa[i] + h6 * (fa[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
      finite = finite && std::isfinite(xb[i]);
    }
    if (!finite) {
      std::ostringstream msg;
      msg.precision(8);
      msg << "RK4 failed at t = " << tb << " s: the state became non-finite (step " << n + 1
          << ", h = " << hh << " s; the run is unstable at this step size or the model diverges)";
      throw SolverError(msg.str(), tb, solver_flag::nonfinite);
    }
    f(tb, xb, ua.data(), fb);

    // Dense output: cubic Hermite on [ta, tb] from (xa, fa) and (xb, fb).
    while (k_out < nt && req.t_out[k_out] <= tb) {
      const double to = req.t_out[k_out];
      const double s = (to - ta) / hh, s2 = s * s, s3 = s2 * s;
      const double c0 = 2.0 * s3 - 3.0 * s2 + 1.0, c1 = (s3 - 2.0 * s2 + s) * hh;
      const double c2 = -2.0 * s3 + 3.0 * s2, c3 = (s3 - s2) * hh;
      for (int i = 0; i < nx; ++i) xs[i] = c0 * xa[i] + c1 * fa[i] + c2 * xb[i] + c3 * fb[i];
      emit(k_out++, to, xs);
    }
    std::swap(xa, xb);
    std::swap(fa, fb);
  }
  // Rounding: any output left sits at t_end.
  for (; k_out < nt; ++k_out) emit(k_out, req.t_out[k_out], xa);

  res.stats["steps"] = static_cast<double>(n_steps);
  res.stats["rhs_evals"] = static_cast<double>(rhs_evals);
  res.stats["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace shockheat
