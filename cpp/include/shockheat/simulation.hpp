// One simulation: what is asked (Request), what comes back (Result), and the two integrators.
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shockheat/generated_function.hpp"
#include "shockheat/model.hpp"
#include "shockheat/road_table.hpp"

namespace shockheat {

enum class Method { cvodes, rk4 };

// CVODES's linear multistep family: BDF with Newton iteration and the dense linear solver
// (stiff problems), or Adams-Moulton with fixed-point iteration (non-stiff: no Jacobian, no
// linear solves).
enum class Multistep { bdf, adams };

struct Request {
  std::vector<double> p;        // np, SI, manifest order
  std::vector<double> x0;       // nx, state at t0
  double t0 = 0.0;              // s; initial time (bindings default: road_t0)
  std::vector<double> t_out;    // s; non-decreasing, t_out[0] >= t0, within the road table
  RoadTable road;
  Method method = Method::cvodes;
  Multistep multistep = Multistep::bdf;  // CVODES only
  double rtol = 1e-6;           // CVODES relative tolerance
  // CVODES absolute tolerances in the units of the states: one value for every state, or nx
  // values, one per state (CVodeSVtolerances).
  std::vector<double> atol = {1e-8};
  double max_step = 0.0;        // CVODES max step [s]; 0 = unlimited
  double initial_step = 0.0;    // CVODES first step [s]; 0 = CVODES's estimate
  // CVODES step budget of the whole run (across restarts), see step_budget(): max_steps when
  // given (> 0), else max_steps_per_second per simulated second.
  long max_steps = 0;                     // explicit cap; 0 = from max_steps_per_second
  double max_steps_per_second = 20000.0;  // steps per simulated second [1/s]
  double fixed_step = 1e-3;     // RK4 step [s]
  std::vector<int> sens_params; // parameter indices for forward sensitivities (CVODES: of the ODE;
                                // RK4: the exact derivative of the discrete scheme)
  std::vector<double> sx0;      // nx x ns, row-major: sx0[i*ns + k] = d x0_i / d p[sens_params[k]];
                                // empty = zeros (x0 independent of p)
};

struct Result {
  std::vector<double> t;     // nt
  std::vector<double> x;     // nt x nx, row-major
  std::vector<double> y;     // nt x ny, row-major
  std::vector<double> sens;  // nt x ny x ns, row-major (dy_j / dp_{sens_params[k]})
  std::size_t nx = 0, ny = 0, ns = 0;
  std::map<std::string, double> stats;  // counts (as double) and times
};

// The fewest CVODES steps any run may take (a short run's start-up: CVODES's own per-call default).
inline constexpr long kMinStepBudget = 500;

// The CVODES steps a run may take in all: max_steps when given (> 0), else
// max(kMinStepBudget, ceil(max_steps_per_second * (t_end - t0))), t_end = the last output time
// (within the road table). The roots of the switches are capped by the same number.
long step_budget(const Request& request);

// Throws RequestError (ValueError) naming the offending key: sizes, finiteness, ordering, range,
// method restrictions.
void validate(const Model& model, const Request& request);

// validate() then integrate. `ws` is this thread's workspace (Model::make_workspace()).
Result simulate(const Model& model, const Request& request, Workspace& ws);

// The integrators (requests already validated).
Result integrate_cvodes(const Model& model, const Request& request, Workspace& ws);
Result integrate_rk4(const Model& model, const Request& request, Workspace& ws);
// RK4 with forward sensitivities (sens_params non-empty): the derivative of the discrete map.
Result integrate_rk4_sensitivities(const Model& model, const Request& request, Workspace& ws);

// Many requests on one model across n_threads threads (0 = hardware concurrency), one
// workspace per thread; results in request order. A failure is rethrown with the request index
// (same exception type) after all threads have stopped.
std::vector<Result> simulate_batch(const Model& model, const std::vector<Request>& requests,
                                   int n_threads);

}  // namespace shockheat
