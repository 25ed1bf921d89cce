// Exception types of the core. Each maps to one Python exception in the bindings.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace shockheat {

// The integration failed. Python: shockheat._core.SolverError, with the attributes `t` and `flag`.
//   t     the time reached [s] (the failing step's time; NaN when no time applies)
//   flag  what failed: a CVODES return flag name ("CV_TOO_MUCH_WORK", "CV_CONV_FAILURE", ...) or
//         one of the core's own flags below.
class SolverError : public std::runtime_error {
 public:
  SolverError(const std::string& message, double t, std::string flag)
      : std::runtime_error(message), t_(t), flag_(std::move(flag)) {}

  double t() const { return t_; }
  const std::string& flag() const { return flag_; }

 private:
  double t_;
  std::string flag_;
};

// The core's own SolverError flags (beside CVODES's).
namespace solver_flag {
inline constexpr const char* nonfinite = "nonfinite";            // the state became non-finite
inline constexpr const char* function_error = "function_error";  // generated code returned != 0
inline constexpr const char* out_of_memory = "out_of_memory";    // a SUNDIALS constructor failed
inline constexpr const char* too_many_roots = "too_many_roots";  // switches chatter
// forward sensitivities asked across a root of a switch (jump conditions not supported)
inline constexpr const char* sensitivity_at_root = "sensitivity_at_root";
}  // namespace solver_flag

// A model cannot be loaded or does not fulfil the contract of cpp/README.md.
// Python: shockheat._core.ModelError.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A request is malformed (sizes, non-finite values, ranges). Python: ValueError.
class RequestError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace shockheat
