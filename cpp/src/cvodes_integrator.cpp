// BDF + Newton with a dense linear solver (Jacobian from jac_x), root-finding on `switches` with
// a restart at each root, forward sensitivities (staggered), output at the user's grid.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cvodes_callbacks.hpp"
#include "small_vector.hpp"
#include "shockheat/errors.hpp"
#include "shockheat/simulation.hpp"
#include "shockheat/sundials_compat.hpp"
#include "sundials_raii.hpp"

namespace shockheat {

namespace {

// ---- the driver -------------------------------------------------------------------------------

class CvodesRun {
 public:
  CvodesRun(const Model& model, const Request& req, Workspace& ws)
      : model_(model),
        req_(req),
        nx_(model.nx()),
        ns_(static_cast<int>(req.sens_params.size())),
        d_(model.derive(req.p, ws)) {
    cb_.model = &model;
    cb_.road = &req.road;
    cb_.p = req.p.data();
    cb_.d = d_.data();
    cb_.ws = &ws;
    cb_.nx = nx_;
    cb_.np = model.np();
    cb_.plist = req.sens_params;
    cb_.u = model.default_inputs();
    cb_.jx.assign(static_cast<std::size_t>(nx_) * nx_, 0.0);
    cb_.jp.assign(static_cast<std::size_t>(nx_) * model.np(), 0.0);
  }

  Result run();

 private:
  // The one place where SUNDIALS results become exceptions: a negative return flag, or a null
  // object from a constructor.
  void check(int flag, const char* call) {
    if (flag < 0) fail(flag, call);
  }
  template <class T>
  T* check(T* object, const char* call) {
    if (object == nullptr)
      throw SolverError(std::string(call) + " failed (out of memory?)", req_.t0, solver_flag::out_of_memory);
    return object;
  }
  [[noreturn]] void fail(int flag, const char* call);

  // The end of the integration: the last output time, or the end of the road table when the
  // last output lies beyond it by no more than the table's rounding tolerance.
  double t_stop() const { return std::min(req_.t_out.back(), req_.road.t_end()); }

  // f(t, x, u(t), p) into out at an output time (cb_.u holds u(t)); throws on an error return.
  void eval_at_output(Fn f, double t, const double* x, double* out) {
    if (model_.eval(f, t, x, cb_.u.data(), req_.p.data(), d_.data(), out, *cb_.ws) != 0) {
      std::ostringstream msg;
      msg.precision(8);
      msg << "generated function '" << model_.fn(f).name() << "' returned an error at t = " << t
          << " s";
      throw SolverError(msg.str(), t, solver_flag::function_error);
    }
  }

  void setup();
  void restart(double t);  // CVodeReInit at a root: a true discontinuity
  void accumulate_stats();
  long steps_so_far();

  const Model& model_;
  const Request& req_;
  const int nx_, ns_;
  const std::vector<double> d_;  // derived parameters, computed once (Model::derive)
  Callback cb_;
  std::string last_message_;
  std::map<std::string, double> stats_;
  long steps_before_ = 0;  // steps of the segments before the last restart

  // Declaration order = reverse destruction order: CVODE memory first, the context last.
  ContextPtr ctx_;
  VectorPtr y_;
  VectorPtr atol_;  // per-state absolute tolerances (when the request gives nx of them)
  VectorArray yS_;
  MatrixPtr A_;
  SolverPtr LS_;
  NonlinearSolverPtr NLS_, NLS_sens_;  // Adams: the fixed-point iterations
  CvodePtr mem_;
};

void CvodesRun::fail(int flag, const char* call) {
  if (cb_.error) std::rethrow_exception(cb_.error);
  std::ostringstream msg;
  msg.precision(8);
  msg << call << " failed";
  sun::real t = req_.t0;
  if (mem_ && CVodeGetCurrentTime(mem_.get(), &t) == CV_SUCCESS) msg << " at t = " << t << " s";
  const std::string name = sun::flag_name(flag);
  msg << ": " << name;
  if (flag == CV_TOO_MUCH_WORK) {
    msg << " (" << step_budget(req_) << " steps for the whole run: ";
    if (req_.max_steps > 0)
      msg << "max_steps";
    else
      msg << "max_steps_per_second = " << req_.max_steps_per_second << " 1/s";
    msg << ")";
  }
  if (cb_.nonfinite > 0)
    msg << "; the " << cb_.nonfinite_fn << " was non-finite " << cb_.nonfinite
        << " time(s), first at t = " << cb_.nonfinite_t << " s";
  if (!last_message_.empty()) msg << " [" << last_message_ << "]";
  throw SolverError(msg.str(), t, name);
}

void CvodesRun::setup() {
  SUNContext ctx = nullptr;
  check(sun::context_create(&ctx), "SUNContext_Create");
  ctx_.reset(check(ctx, "SUNContext_Create"));
  y_.reset(check(new_small_vector(nx_, ctx), "N_VNew_Serial"));
  std::copy(req_.x0.begin(), req_.x0.end(), N_VGetArrayPointer(y_.get()));

  const bool adams = req_.multistep == Multistep::adams;
  mem_.reset(check(CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx), "CVodeCreate"));
  void* mem = mem_.get();
  check(sun::capture_errors(ctx, mem, &last_message_), "CVodeSetErrHandlerFn");
  check(CVodeInit(mem, rhs_cb, req_.t0, y_.get()), "CVodeInit");
  check(CVodeSetUserData(mem, &cb_), "CVodeSetUserData");
  if (req_.atol.size() == 1) {
    check(CVodeSStolerances(mem, req_.rtol, req_.atol[0]), "CVodeSStolerances");
  } else {
    atol_.reset(check(N_VClone(y_.get()), "N_VClone"));
    std::copy(req_.atol.begin(), req_.atol.end(), N_VGetArrayPointer(atol_.get()));
    check(CVodeSVtolerances(mem, req_.rtol, atol_.get()), "CVodeSVtolerances");
  }

  if (adams) {  // fixed-point iteration: no Jacobian, no linear solver
    NLS_.reset(check(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx), "SUNNonlinSol_FixedPoint"));
    check(CVodeSetNonlinearSolver(mem, NLS_.get()), "CVodeSetNonlinearSolver");
  } else {
    A_.reset(check(SUNDenseMatrix(nx_, nx_, ctx), "SUNDenseMatrix"));
    LS_.reset(check(SUNLinSol_Dense(y_.get(), A_.get(), ctx), "SUNLinSol_Dense"));
    check(CVodeSetLinearSolver(mem, LS_.get(), A_.get()), "CVodeSetLinearSolver");
    check(CVodeSetJacFn(mem, jac_cb), "CVodeSetJacFn");
  }

  if (req_.max_step > 0) check(CVodeSetMaxStep(mem, req_.max_step), "CVodeSetMaxStep");
  if (req_.initial_step > 0) check(CVodeSetInitStep(mem, req_.initial_step), "CVodeSetInitStep");
  // Never step beyond the road table, nor beyond the last output (CV_NORMAL would step past it).
  check(CVodeSetStopTime(mem, t_stop()), "CVodeSetStopTime");
  if (model_.ng() > 0) check(CVodeRootInit(mem, model_.ng(), roots_cb), "CVodeRootInit");

  if (ns_ > 0) {
    yS_.reset(ns_, y_.get());
    check(yS_.get(), "N_VCloneVectorArray");
    // s_k(t0) = d x0 / d p_k: the initial state may depend on the parameters (a rest point).
    for (int k = 0; k < ns_; ++k) {
      double* s = N_VGetArrayPointer(yS_[k]);
      for (int i = 0; i < nx_; ++i) s[i] = req_.sx0.empty() ? 0.0 : req_.sx0[i * ns_ + k];
    }
    check(CVodeSensInit(mem, ns_, CV_STAGGERED, sens_cb, yS_.get()), "CVodeSensInit");
    if (adams) {
      NLS_sens_.reset(check(SUNNonlinSol_FixedPointSens(ns_, yS_[0], 0, ctx),
                            "SUNNonlinSol_FixedPointSens"));
      check(CVodeSetNonlinearSolverSensStg(mem, NLS_sens_.get()), "CVodeSetNonlinearSolverSensStg");
    }
    // Tolerances of s_k scaled by the parameter's magnitude (atol / |p_k|).
    std::vector<double> pbar(ns_);
    for (int k = 0; k < ns_; ++k) {
      double pk = std::abs(req_.p[req_.sens_params[k]]);
      pbar[k] = pk > 0 ? pk : 1.0;
    }
    check(CVodeSetSensParams(mem, nullptr, pbar.data(), nullptr), "CVodeSetSensParams");
    check(CVodeSensEEtolerances(mem), "CVodeSensEEtolerances");
    check(CVodeSetSensErrCon(mem, SUNTRUE), "CVodeSetSensErrCon");
  }
}

void CvodesRun::accumulate_stats() {
  void* mem = mem_.get();
  long v = 0;
  auto add = [this](const char* key, long value) { stats_[key] += static_cast<double>(value); };
  check(CVodeGetNumSteps(mem, &v), "CVodeGetNumSteps");
  add("steps", v);
  check(CVodeGetNumRhsEvals(mem, &v), "CVodeGetNumRhsEvals");
  add("rhs_evals", v);
  if (req_.multistep == Multistep::bdf) {  // the linear solver's counters (Adams has none)
    check(CVodeGetNumJacEvals(mem, &v), "CVodeGetNumJacEvals");
    add("jac_evals", v);
  }
  check(CVodeGetNumErrTestFails(mem, &v), "CVodeGetNumErrTestFails");
  add("error_test_fails", v);
  check(CVodeGetNumNonlinSolvIters(mem, &v), "CVodeGetNumNonlinSolvIters");
  add("nonlinear_iters", v);
  check(CVodeGetNumNonlinSolvConvFails(mem, &v), "CVodeGetNumNonlinSolvConvFails");
  add("nonlinear_conv_fails", v);
  if (req_.multistep == Multistep::bdf) {
    check(CVodeGetNumLinSolvSetups(mem, &v), "CVodeGetNumLinSolvSetups");
    add("lin_setups", v);
  }
  if (model_.ng() > 0) {
    check(CVodeGetNumGEvals(mem, &v), "CVodeGetNumGEvals");
    add("switch_evals", v);
  }
  if (ns_ > 0) {
    long nfS = 0, nfeS = 0, netfS = 0, nsetupsS = 0;
    check(CVodeGetSensStats(mem, &nfS, &nfeS, &netfS, &nsetupsS), "CVodeGetSensStats");
    add("sens_rhs_evals", nfS);
    add("sens_error_test_fails", netfS);
    check(CVodeGetSensNumNonlinSolvIters(mem, &v), "CVodeGetSensNumNonlinSolvIters");
    add("sens_nonlinear_iters", v);
  }
}

long CvodesRun::steps_so_far() {
  long v = 0;
  check(CVodeGetNumSteps(mem_.get(), &v), "CVodeGetNumSteps");
  return steps_before_ + v;
}

void CvodesRun::restart(double t) {
  void* mem = mem_.get();
  accumulate_stats();
  steps_before_ = static_cast<long>(stats_["steps"]);
  if (ns_ > 0) {
    sun::real ts = 0;
    check(CVodeGetSens(mem, &ts, yS_.get()), "CVodeGetSens");
  }
  check(CVodeReInit(mem, t, y_.get()), "CVodeReInit");
  if (ns_ > 0) check(CVodeSensReInit(mem, CV_STAGGERED, yS_.get()), "CVodeSensReInit");
  check(CVodeSetStopTime(mem, t_stop()), "CVodeSetStopTime");
}

Result CvodesRun::run() {
  const auto start = std::chrono::steady_clock::now();
  setup();
  void* mem = mem_.get();
  const int ny = model_.ny(), np = model_.np();
  const std::size_t nt = req_.t_out.size();

  Result res;
  res.nx = nx_;
  res.ny = ny;
  res.ns = ns_;
  res.t = req_.t_out;
  res.x.resize(nt * nx_);
  res.y.resize(nt * ny);
  res.sens.resize(nt * ny * ns_);
  std::vector<double> ojx(static_cast<std::size_t>(ny) * nx_), ojp(static_cast<std::size_t>(ny) * np);
  std::vector<double> sk(static_cast<std::size_t>(nx_) * ns_);  // S = dx/dp, nx x ns, column-major

  std::vector<int> root_info(model_.ng());
  std::vector<double> roots_per_switch(model_.ng(), 0.0);
  long roots = 0;
  sun::real t_reached = req_.t0;
  bool advanced = false;  // CVode called at least once (sensitivities exist beyond t0)
  const long budget = step_budget(req_);
  const long max_roots = budget;

  for (std::size_t k = 0; k < nt; ++k) {
    const double tout = req_.t_out[k];
    const double t_target = std::min(tout, t_stop());
    while (t_reached < t_target) {
      const long remaining = budget - steps_so_far();
      if (remaining <= 0) {
        // The budget is spent: still fine when the last step went past t_target (CVode then
        // interpolates and takes no step), else the run stops here.
        sun::real tn = 0;
        check(CVodeGetCurrentTime(mem, &tn), "CVodeGetCurrentTime");
        if (tn < t_target) fail(CV_TOO_MUCH_WORK, "CVode");
      }
      check(CVodeSetMaxNumSteps(mem, std::max(remaining, 1L)), "CVodeSetMaxNumSteps");
      const int flag = CVode(mem, t_target, y_.get(), &t_reached, CV_NORMAL);
      check(flag, "CVode");
      advanced = true;
      if (flag == CV_ROOT_RETURN) {
        ++roots;
        check(CVodeGetRootInfo(mem, root_info.data()), "CVodeGetRootInfo");
        for (int i = 0; i < model_.ng(); ++i)
          if (root_info[i] != 0) roots_per_switch[i] += 1;
        if (ns_ > 0) {
          // A true discontinuity makes dx/dp jump; the jump conditions need d g / d x, which the
          // contract does not provide. Refuse rather than return wrong sensitivities.
          std::string names;
          for (int i = 0; i < model_.ng(); ++i)
            if (root_info[i] != 0)
              names += (names.empty() ? "'" : ", '") + model_.switch_names()[i] + "'";
          std::ostringstream msg;
          msg.precision(8);
          msg << "CVode: switch " << names << " crossed zero at t = " << t_reached
              << " s; forward sensitivities across a discontinuity (jump conditions) are not "
                 "supported: drop sens_params or keep the run away from the switch";
          throw SolverError(msg.str(), t_reached, solver_flag::sensitivity_at_root);
        }
        if (roots > max_roots) {
          std::ostringstream msg;
          msg.precision(8);
          msg << "CVode: more than " << max_roots
              << " roots of the switches (chattering?) before t = " << t_reached << " s";
          throw SolverError(msg.str(), t_reached, solver_flag::too_many_roots);
        }
        restart(t_reached);
      }
    }
    const double* x = N_VGetArrayPointer(y_.get());
    std::copy(x, x + nx_, res.x.begin() + k * nx_);
    req_.road.eval_checked(tout, cb_.u.data());
    eval_at_output(Fn::outputs, tout, x, res.y.data() + k * ny);
    if (ns_ > 0) {
      if (advanced) {  // else yS_ still holds the initial sensitivities sx0
        sun::real ts = 0;
        check(CVodeGetSens(mem, &ts, yS_.get()), "CVodeGetSens");
      }
      for (int s = 0; s < ns_; ++s)
        std::copy(N_VGetArrayPointer(yS_[s]), N_VGetArrayPointer(yS_[s]) + nx_,
                  sk.begin() + static_cast<std::size_t>(s) * nx_);
      eval_at_output(Fn::out_jac_x, tout, x, ojx.data());
      eval_at_output(Fn::out_jac_p, tout, x, ojp.data());
      Eigen::Map<const Eigen::MatrixXd> Gx(ojx.data(), ny, nx_), Gp(ojp.data(), ny, np);
      Eigen::Map<const Eigen::MatrixXd> S(sk.data(), nx_, ns_);
      // dy/dp = out_jac_x S + out_jac_p[:, sens_params]; stored row-major as (ny, ns) per time.
      Eigen::MatrixXd dy = Gx * S;
      for (int s = 0; s < ns_; ++s) dy.col(s) += Gp.col(req_.sens_params[s]);
      double* out = res.sens.data() + k * ny * ns_;
      for (int j = 0; j < ny; ++j)
        for (int s = 0; s < ns_; ++s) out[j * ns_ + s] = dy(j, s);
    }
  }

  accumulate_stats();
  stats_["roots"] = static_cast<double>(roots);
  stats_["restarts"] = static_cast<double>(roots);
  for (int i = 0; i < model_.ng(); ++i)
    stats_["roots_" + (model_.switch_names()[i].empty() ? std::to_string(i)
                                                        : model_.switch_names()[i])] =
        roots_per_switch[i];
  stats_["rhs_nonfinite"] = static_cast<double>(cb_.nonfinite);
  stats_["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  res.stats = std::move(stats_);
  return res;
}

}  // namespace

Result integrate_cvodes(const Model& model, const Request& request, Workspace& ws) {
  CvodesRun run(model, request, ws);
  return run.run();
}

}  // namespace shockheat
