#include "cvodes_callbacks.hpp"

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Core>
#include <cmath>
#include <sstream>

#include "shockheat/errors.hpp"

namespace shockheat {

namespace {

bool all_finite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Non-finite values: a recoverable failure (1), CVODES retries with a smaller step.
int report_nonfinite(Callback& c, double t, const char* fn) {
  if (c.nonfinite++ == 0) {
    c.nonfinite_t = t;
    c.nonfinite_fn = fn;
  }
  return 1;
}

int generated_failed(Callback& c, Fn f, double t) {
  std::ostringstream msg;
  msg << "generated function '" << c.model->fn(f).name() << "' returned an error at t = " << t
      << " s";
  c.error = std::make_exception_ptr(SolverError(msg.str(), t, solver_flag::function_error));
  return -1;
}

}  // namespace

int rhs_cb(sun::real t, N_Vector y, N_Vector ydot, void* data) {
  auto& c = *static_cast<Callback*>(data);
  try {
    c.road->eval_checked(t, c.u.data());
    double* out = N_VGetArrayPointer(ydot);
    if (c.model->eval(Fn::rhs, t, N_VGetArrayPointer(y), c.u.data(), c.p, c.d, out, *c.ws) != 0)
      return generated_failed(c, Fn::rhs, t);
    if (!all_finite(out, c.nx)) return report_nonfinite(c, t, "rhs");
    return 0;
  } catch (...) {
    c.error = std::current_exception();
    return -1;
  }
}

int jac_cb(sun::real t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* data, N_Vector, N_Vector,
           N_Vector) {
  auto& c = *static_cast<Callback*>(data);
  try {
    c.road->eval_checked(t, c.u.data());
    // Dense SUNMatrix storage is column-major with leading dimension nx: the contract's layout.
    double* out = SUNDenseMatrix_Data(J);
    if (c.model->eval(Fn::jac_x, t, N_VGetArrayPointer(y), c.u.data(), c.p, c.d, out, *c.ws) != 0)
      return generated_failed(c, Fn::jac_x, t);
    if (!all_finite(out, static_cast<std::size_t>(c.nx) * c.nx))
      return report_nonfinite(c, t, "jac_x");
    return 0;
  } catch (...) {
    c.error = std::current_exception();
    return -1;
  }
}

// s_k' = J s_k + df/dp_{plist[k]}, one jac_x and one jac_p evaluation for all k.
int sens_cb(int ns, sun::real t, N_Vector y, N_Vector /*ydot*/, N_Vector* yS, N_Vector* ySdot,
            void* data, N_Vector, N_Vector) {
  auto& c = *static_cast<Callback*>(data);
  try {
    c.road->eval_checked(t, c.u.data());
    const double* x = N_VGetArrayPointer(y);
    if (c.model->eval(Fn::jac_x, t, x, c.u.data(), c.p, c.d, c.jx.data(), *c.ws) != 0)
      return generated_failed(c, Fn::jac_x, t);
    if (c.model->eval(Fn::jac_p, t, x, c.u.data(), c.p, c.d, c.jp.data(), *c.ws) != 0)
      return generated_failed(c, Fn::jac_p, t);
    Eigen::Map<const Eigen::MatrixXd> J(c.jx.data(), c.nx, c.nx);
    for (int k = 0; k < ns; ++k) {
      Eigen::Map<const Eigen::VectorXd> s(N_VGetArrayPointer(yS[k]), c.nx);
      Eigen::Map<const Eigen::VectorXd> dfdp(c.jp.data() + static_cast<std::size_t>(c.plist[k]) * c.nx,
                                             c.nx);
      Eigen::Map<Eigen::VectorXd> out(N_VGetArrayPointer(ySdot[k]), c.nx);
      out.noalias() = J * s + dfdp;
      if (!out.allFinite()) return report_nonfinite(c, t, "sensitivity rhs");
    }
    return 0;
  } catch (...) {
    c.error = std::current_exception();
    return -1;
  }
}

int roots_cb(sun::real t, N_Vector y, sun::real* g, void* data) {
  auto& c = *static_cast<Callback*>(data);
  try {
    c.road->eval_checked(t, c.u.data());
    if (c.model->eval(Fn::switches, t, N_VGetArrayPointer(y), c.u.data(), c.p, c.d, g, *c.ws) != 0)
      return generated_failed(c, Fn::switches, t);
    return 0;
  } catch (...) {
    c.error = std::current_exception();
    return -1;
  }
}

}  // namespace shockheat
