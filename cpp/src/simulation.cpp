#include "shockheat/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "shockheat/errors.hpp"

namespace shockheat {

namespace {

void require_size(const std::vector<double>& v, int n, const char* key, const char* what) {
  if (static_cast<int>(v.size()) != n)
    throw RequestError(std::string(key) + " has " + std::to_string(v.size()) +
                       " values; the model needs " + std::to_string(n) + " (" + what + ")");
}

void require_finite(const std::vector<double>& v, const char* key,
                    const std::vector<std::string>& names = {}) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) {
      std::string label = i < names.size() && !names[i].empty() ? " (" + names[i] + ")" : "";
      throw RequestError(std::string(key) + "[" + std::to_string(i) + "]" + label +
                         " is not finite");
    }
}

void require_positive(double v, const char* key) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw RequestError(std::string(key) + " must be finite and > 0, got " + std::to_string(v));
}

}  // namespace

void validate(const Model& model, const Request& r) {
  require_size(r.p, model.np(), "p", "np parameters");
  require_size(r.x0, model.nx(), "x0", "nx states");
  require_finite(r.p, "p", model.parameter_names());
  require_finite(r.x0, "x0", model.state_names());
  if (!std::isfinite(r.t0)) throw RequestError("t0 must be finite");
  if (r.t_out.empty()) throw RequestError("t_out is empty");
  require_finite(r.t_out, "t_out");
  if (r.t_out.front() < r.t0) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "t_out[0] = " << r.t_out.front() << " s is before t0 = " << r.t0 << " s";
    throw RequestError(msg.str());
  }
  for (std::size_t i = 1; i < r.t_out.size(); ++i)
    if (r.t_out[i] < r.t_out[i - 1])
      throw RequestError("t_out is not sorted: t_out[" + std::to_string(i) + "] < t_out[" +
                         std::to_string(i - 1) + "]");
  if (r.road.size() < 2) throw RequestError("the road table (road_zr) is missing");
  // Command columns: none (the model's default inputs hold) or one per command input.
  const std::size_t commands = static_cast<std::size_t>(model.nu() - 2);
  if (r.road.n_commands() != 0 && r.road.n_commands() != commands) {
    std::string names;
    for (std::size_t i = 2; i < model.input_names().size(); ++i)
      names += (names.empty() ? "" : ", ") + model.input_names()[i];
    throw RequestError("road_inputs has " + std::to_string(r.road.n_commands()) +
                       " column(s); model '" + model.identifier() + "' has " +
                       std::to_string(commands) + " command input(s)" +
                       (names.empty() ? std::string() : " (" + names + ")") +
                       " (give one column each, or none for their defaults)");
  }
  try {
    r.road.require_covers(r.t0);
    r.road.require_covers(r.t_out.back());
  } catch (const std::domain_error& e) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "the road table covers [" << r.road.t0() << ", " << r.road.t_end()
        << "] s but the simulation needs [" << r.t0 << ", " << r.t_out.back() << "] s ("
        << e.what() << ")";
    throw RequestError(msg.str());
  }
  if (r.method == Method::cvodes) {
    require_positive(r.rtol, "rtol");
    if (r.atol.size() != 1 && static_cast<int>(r.atol.size()) != model.nx())
      throw RequestError("atol has " + std::to_string(r.atol.size()) +
                         " values; give one (every state) or nx = " + std::to_string(model.nx()) +
                         " (one per state)");
    for (std::size_t i = 0; i < r.atol.size(); ++i) {
      const std::string key = r.atol.size() == 1 ? "atol" : "atol[" + std::to_string(i) + "] (" +
                                                                model.state_names()[i] + ")";
      require_positive(r.atol[i], key.c_str());
    }
    if (r.max_step < 0 || !std::isfinite(r.max_step))
      throw RequestError("max_step must be >= 0 (0 = unlimited)");
    if (r.initial_step < 0 || !std::isfinite(r.initial_step))
      throw RequestError("initial_step must be >= 0 (0 = CVODES's estimate)");
    if (r.max_steps < 0) throw RequestError("max_steps must be > 0 (0 = from max_steps_per_second)");
    require_positive(r.max_steps_per_second, "max_steps_per_second");
  } else {
    require_positive(r.fixed_step, "fixed_step");
    if (model.ng() > 0)
      throw RequestError("model '" + model.identifier() + "' has " + std::to_string(model.ng()) +
                         " switching function(s); the fixed-step integrator does not locate "
                         "discontinuities; use method='cvodes'");
  }
  for (std::size_t k = 0; k < r.sens_params.size(); ++k) {
    const int i = r.sens_params[k];
    if (i < 0 || i >= model.np())
      throw RequestError("sens_params[" + std::to_string(k) + "] = " + std::to_string(i) +
                         " is not a parameter index (np = " + std::to_string(model.np()) + ")");
    for (std::size_t j = 0; j < k; ++j)
      if (r.sens_params[j] == i)
        throw RequestError("sens_params lists parameter " + std::to_string(i) + " twice");
  }
  if (!r.sx0.empty()) {
    const std::size_t want = static_cast<std::size_t>(model.nx()) * r.sens_params.size();
    if (r.sx0.size() != want)
      throw RequestError("sx0 must have shape (nx, ns) = (" + std::to_string(model.nx()) + ", " +
                         std::to_string(r.sens_params.size()) + ")");
    require_finite(r.sx0, "sx0");
  }
}

long step_budget(const Request& r) {
  if (r.max_steps > 0) return r.max_steps;
  const double duration = std::min(r.t_out.back(), r.road.t_end()) - r.t0;
  const double steps = std::ceil(r.max_steps_per_second * std::max(duration, 0.0));
  return steps >= 1e15 ? static_cast<long>(1e15) : std::max(kMinStepBudget, static_cast<long>(steps));
}

Result simulate(const Model& model, const Request& request, Workspace& ws) {
  validate(model, request);
  if (request.method == Method::cvodes) return integrate_cvodes(model, request, ws);
  return request.sens_params.empty() ? integrate_rk4(model, request, ws)
                                     : integrate_rk4_sensitivities(model, request, ws);
}

}  // namespace shockheat
