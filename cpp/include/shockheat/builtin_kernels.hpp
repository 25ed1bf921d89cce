// The design kernels compiled into shockheat._core at build time, one per built-in model. The
// definitions are written by python/shockheat/optimize/generate_builtin_kernels.py into
// ${build}/generated/builtin_kernels.cpp.
#pragma once

#include <string>
#include <vector>

#include "shockheat/builtin_models.hpp"

namespace shockheat {

// Every symbol of every built-in kernel: for each kernel {k} and each of its functions f,
// {k}_{f}, {k}_{f}_work, {k}_{f}_sparsity_in, {k}_{f}_sparsity_out, {k}_{f}_n_in, {k}_{f}_n_out.
const std::vector<BuiltinSymbol>& builtin_kernel_symbols();
const std::vector<std::string>& builtin_kernel_names();

}  // namespace shockheat
