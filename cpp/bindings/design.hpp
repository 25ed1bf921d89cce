// shockheat._core's design kernel: the rollout of a compiled RK4 step with its forward
// sensitivities (python/shockheat/optimize/design_kernel.py).
#pragma once

#include <pybind11/pybind11.h>

namespace shockheat::bindings {

void bind_design(pybind11::module_& m);

}  // namespace shockheat::bindings
