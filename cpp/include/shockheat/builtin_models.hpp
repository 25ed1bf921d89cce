// The models compiled into shockheat._core at build time. The definitions are written by the
// model generator (CMake cache variable SHOCKHEAT_MODEL_GENERATOR) into
// ${build}/generated/builtin_models.cpp; see cpp/README.md, "Built-in models".
#pragma once

#include <string>
#include <vector>

namespace shockheat {

struct BuiltinSymbol {
  const char* name;  // e.g. "qc_equilibrium_tanh_rhs_work"
  void* address;     // the function, cast to void* (as dlsym returns it)
};

// Every symbol of every built-in model: for each model {m} and each function f of the contract,
// {m}_{f}, {m}_{f}_work, {m}_{f}_sparsity_in, {m}_{f}_sparsity_out, {m}_{f}_n_in, {m}_{f}_n_out,
// and {m}_manifest.
const std::vector<BuiltinSymbol>& builtin_symbols();
const std::vector<std::string>& builtin_model_names();

}  // namespace shockheat
