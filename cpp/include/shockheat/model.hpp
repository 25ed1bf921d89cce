// A model = the generated functions of the contract (cpp/README.md): derived(p) -> d, evaluated
// once per run, and the seven step functions of (t, x, u, p, d); their sizes, the manifest, and
// whatever keeps the code alive (a dlopen'd library).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "shockheat/generated_function.hpp"

namespace shockheat {

enum class Fn : int { rhs = 0, jac_x, jac_p, outputs, out_jac_x, out_jac_p, switches };
inline constexpr std::array<const char*, 7> kFunctionNames = {
    "rhs", "jac_x", "jac_p", "outputs", "out_jac_x", "out_jac_p", "switches"};

class Model {
  struct Private {};  // only the factories below construct a Model

 public:
  explicit Model(Private) {}

  // Resolves {identifier}_{f} for the eight functions and {identifier}_manifest through
  // `lookup`, checks the sizes against each other and the manifest. `where` names the source in
  // messages; `keep_alive` owns whatever the symbols live in (may be null for built-ins).
  static std::shared_ptr<const Model> from_lookup(const std::string& identifier,
                                                  const SymbolLookup& lookup,
                                                  const std::string& where,
                                                  std::shared_ptr<void> keep_alive);

  // dlopen(library_path) + dlsym; the library stays loaded while the Model (or a copy of the
  // shared_ptr) lives. Throws ModelError naming the path and the symbol.
  static std::shared_ptr<const Model> load_library(const std::string& library_path,
                                                   const std::string& identifier);

  // A model compiled into the extension (builtin_models.hpp). Throws ModelError listing the
  // available names.
  static std::shared_ptr<const Model> builtin(const std::string& identifier);
  static std::vector<std::string> builtin_names();

  const std::string& identifier() const { return identifier_; }
  const std::string& source() const { return source_; }
  const std::string& manifest() const { return manifest_; }
  const std::vector<std::string>& state_names() const { return state_names_; }
  const std::vector<std::string>& parameter_names() const { return parameter_names_; }
  const std::vector<std::string>& output_names() const { return output_names_; }
  const std::vector<std::string>& input_names() const { return input_names_; }
  // nu values: 0 for zr, zr_dot, then each command input's manifest "default" (0 when the
  // manifest states none), the values a request without command columns runs with.
  const std::vector<double>& default_inputs() const { return default_inputs_; }
  const std::vector<std::string>& switch_names() const { return switch_names_; }

  int nx() const { return nx_; }
  // Inputs: zr, zr_dot (or the dyno's dz, dv), then nu - 2 command inputs; read from the
  // generated code's sparsity of u (2 for every model without command inputs).
  int nu() const { return nu_; }
  int np() const { return np_; }
  int ny() const { return ny_; }
  int ng() const { return ng_; }
  int nd() const { return nd_; }  // derived parameters (parameter-only subexpressions)

  const GeneratedFunction& fn(Fn f) const { return functions_[static_cast<int>(f)]; }
  const GeneratedFunction& derived_fn() const { return derived_; }

  // Buffers large enough for any of the eight functions.
  Workspace make_workspace() const;

  // The derived parameters d = derived(p) (nd values) of a run. Throws SolverError (flag
  // "function_error") when the generated code returns an error. Non-finite values are passed on:
  // a branch of the model that is not taken may hold them, as it did before the extraction.
  std::vector<double> derive(const std::vector<double>& p, Workspace& ws) const;

  // Evaluates f(t, x, u, p, d) into out (dense, column-major, sized rows*cols of its output).
  int eval(Fn f, double t, const double* x, const double* u, const double* p, const double* d,
           double* out, Workspace& ws) const {
    const double* arg[5] = {&t, x, u, p, d};
    double* res[1] = {out};
    return fn(f)(arg, res, ws);
  }

 private:
  std::string identifier_, source_, manifest_;
  std::vector<std::string> state_names_, parameter_names_, output_names_, switch_names_,
      input_names_;
  std::vector<double> default_inputs_;
  int nx_ = 0, nu_ = 2, np_ = 0, ny_ = 0, ng_ = 0, nd_ = 0;
  std::array<GeneratedFunction, 7> functions_;
  GeneratedFunction derived_;
  std::shared_ptr<void> keep_alive_;
};

}  // namespace shockheat
