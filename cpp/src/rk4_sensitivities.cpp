// Fixed-step classic RK4 with forward sensitivities: the exact derivative of the discrete RK4
// map (internal differentiation), so that S = dx/dp is the derivative of the very numbers
// integrate_rk4 returns, not of the ODE's solution to within the step's error. A parameter
// fit then sees a Jacobian consistent with its residual to rounding.
//
// For each stage j with state x_j = x_a + c_j h k_{j-1} and S_j = S_a + c_j h dk_{j-1}:
//   k_j = f(t_j, x_j),  dk_j = jac_x(t_j, x_j) S_j + jac_p(t_j, x_j)[:, sens_params],
// and S_b = S_a + h/6 (dk_1 + 2 dk_2 + 2 dk_3 + dk_4). The dense output x(t) = c0 x_a + c1 f_a +
// c2 x_b + c3 f_b (cubic Hermite) has S(t) = c0 S_a + c1 df_a + c2 S_b + c3 df_b, with
// df = jac_x S + jac_p at the step ends; the outputs' dy/dp = out_jac_x S + out_jac_p.
// The same steps, stages and output formulas as integrate_rk4: x and y are bit-identical to a
// run without sensitivities.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "shockheat/errors.hpp"
#include "shockheat/simulation.hpp"

namespace shockheat {

Result integrate_rk4_sensitivities(const Model& model, const Request& req, Workspace& ws) {
  using Matrix = Eigen::MatrixXd;
  const auto start = std::chrono::steady_clock::now();
  const int nx = model.nx(), ny = model.ny(), np = model.np();
  const int ns = static_cast<int>(req.sens_params.size());
  const std::size_t nt = req.t_out.size();
  const double t0 = req.t0, t_end = req.t_out.back(), h = req.fixed_step;
  const RoadTable& road = req.road;
  const std::vector<double> d = model.derive(req.p, ws);  // parameter-only terms, once per run

  Result res;
  res.nx = nx;
  res.ny = ny;
  res.ns = ns;
  res.t = req.t_out;
  res.x.resize(nt * nx);
  res.y.resize(nt * ny);
  res.sens.resize(nt * ny * ns);

  Eigen::VectorXd xa(nx), xb(nx), xs(nx), fa(nx), k2(nx), k3(nx), k4(nx), fb(nx);
  Matrix Sa(nx, ns), Sb(nx, ns), Ss(nx, ns), dfa(nx, ns), dk2(nx, ns), dk3(nx, ns), dk4(nx, ns),
      dfb(nx, ns);
  Matrix jx(nx, nx), jp(nx, np), ojx(ny, nx), ojp(ny, np), dy(ny, ns);
  std::copy(req.x0.begin(), req.x0.end(), xa.data());
  for (int i = 0; i < nx; ++i)  // sx0 row-major (nx, ns); empty = zeros
    for (int k = 0; k < ns; ++k)
      Sa(i, k) = req.sx0.empty() ? 0.0 : req.sx0[static_cast<std::size_t>(i) * ns + k];

  long rhs_evals = 0, jac_evals = 0;
  auto failed = [](const GeneratedFunction& fn, double t) {
    std::ostringstream msg;
    msg.precision(8);
    msg << "generated function '" << fn.name() << "' returned an error at t = " << t << " s";
    return SolverError(msg.str(), t, solver_flag::function_error);
  };
  auto call = [&](Fn f, double t, const double* x, const double* u, double* out) {
    if (model.eval(f, t, x, u, req.p.data(), d.data(), out, ws) != 0) throw failed(model.fn(f), t);
  };
  // k = f(t, x) and dk = jac_x S + jac_p[:, sens_params] at one stage.
  auto stage = [&](double t, const double* u, const Eigen::VectorXd& x, const Matrix& S,
                   Eigen::VectorXd& k, Matrix& dk) {
    call(Fn::rhs, t, x.data(), u, k.data());
    call(Fn::jac_x, t, x.data(), u, jx.data());
    call(Fn::jac_p, t, x.data(), u, jp.data());
    ++rhs_evals;
    ++jac_evals;
    dk.noalias() = jx * S;
    for (int s = 0; s < ns; ++s) dk.col(s) += jp.col(req.sens_params[s]);
  };
  // Inputs at a stage time and at an output time; command inputs without a column keep the
  // model's defaults (as integrate_rk4).
  std::vector<double> ua = model.default_inputs(), um = ua, ue = ua;
  auto emit = [&](std::size_t k, double t, const Eigen::VectorXd& x, const Matrix& S) {
    std::copy(x.data(), x.data() + nx, res.x.begin() + k * nx);
    road.eval(t, ue.data());
    call(Fn::outputs, t, x.data(), ue.data(), res.y.data() + k * ny);
    call(Fn::out_jac_x, t, x.data(), ue.data(), ojx.data());
    call(Fn::out_jac_p, t, x.data(), ue.data(), ojp.data());
    dy.noalias() = ojx * S;
    double* out = res.sens.data() + k * ny * ns;  // row-major (ny, ns) per time
    for (int j = 0; j < ny; ++j)
      for (int s = 0; s < ns; ++s) out[j * ns + s] = dy(j, s) + ojp(j, req.sens_params[s]);
  };

  std::size_t k_out = 0;
  while (k_out < nt && req.t_out[k_out] <= t0) emit(k_out++, t0, xa, Sa);

  road.eval(t0, ua.data());
  stage(t0, ua.data(), xa, Sa, fa, dfa);
  const double span = (t_end - t0) / h;
  const long n_steps = span > 0 ? static_cast<long>(std::ceil(span - 1e-9)) : 0;

  for (long n = 0; n < n_steps; ++n) {
    const double ta = t0 + static_cast<double>(n) * h;
    const double tb = (n + 1 == n_steps) ? t_end : t0 + static_cast<double>(n + 1) * h;
    const double hh = tb - ta, half = 0.5 * hh, tm = ta + half;

    road.eval(tm, um.data());
    // Element-wise as in integrate_rk4 (x_a + c h k, in that order), so x is bit-identical.
    for (int i = 0; i < nx; ++i) xs[i] = xa[i] + half * fa[i];
    Ss = Sa + half * dfa;
    stage(tm, um.data(), xs, Ss, k2, dk2);
    for (int i = 0; i < nx; ++i) xs[i] = xa[i] + half * k2[i];
    Ss = Sa + half * dk2;
    stage(tm, um.data(), xs, Ss, k3, dk3);
    road.eval(tb, ua.data());
    for (int i = 0; i < nx; ++i) xs[i] = xa[i] + hh * k3[i];
    Ss = Sa + hh * dk3;
    stage(tb, ua.data(), xs, Ss, k4, dk4);
    const double h6 = hh / 6.0;
    bool finite = true;
    for (int i = 0; i < nx; ++i) {
      xb[i] = xa[i] + h6 * (fa[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
      finite = finite && std::isfinite(xb[i]);
    }
    Sb = Sa + h6 * (dfa + 2.0 * (dk2 + dk3) + dk4);
    if (!finite || !Sb.allFinite()) {
      std::ostringstream msg;
      msg.precision(8);
      msg << "RK4 failed at t = " << tb << " s: the " << (finite ? "sensitivity" : "state")
          << " became non-finite (step " << n + 1 << ", h = " << hh
          << " s; the run is unstable at this step size or the model diverges)";
      throw SolverError(msg.str(), tb, solver_flag::nonfinite);
    }
    stage(tb, ua.data(), xb, Sb, fb, dfb);

    // Dense output: cubic Hermite on [ta, tb] from (xa, fa) and (xb, fb), and its derivative.
    while (k_out < nt && req.t_out[k_out] <= tb) {
      const double to = req.t_out[k_out];
      const double s = (to - ta) / hh, s2 = s * s, s3 = s2 * s;
      const double c0 = 2.0 * s3 - 3.0 * s2 + 1.0, c1 = (s3 - 2.0 * s2 + s) * hh;
      const double c2 = -2.0 * s3 + 3.0 * s2, c3 = (s3 - s2) * hh;
      for (int i = 0; i < nx; ++i) xs[i] = c0 * xa[i] + c1 * fa[i] + c2 * xb[i] + c3 * fb[i];
      Ss = c0 * Sa + c1 * dfa + c2 * Sb + c3 * dfb;
      emit(k_out++, to, xs, Ss);
    }
    xa.swap(xb);
    fa.swap(fb);
    Sa.swap(Sb);
    dfa.swap(dfb);
  }
  // Rounding: any output left sits at t_end.
  for (; k_out < nt; ++k_out) emit(k_out, req.t_out[k_out], xa, Sa);

  res.stats["steps"] = static_cast<double>(n_steps);
  res.stats["rhs_evals"] = static_cast<double>(rhs_evals);
  res.stats["sens_jac_evals"] = static_cast<double>(jac_evals);
  res.stats["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace shockheat
