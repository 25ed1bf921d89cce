// NumPy arrays of the core's vectors, shared by the binding files.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <vector>

namespace shockheat::bindings {

// A NumPy array that takes over v's buffer: the outputs are not copied.
inline pybind11::array_t<double> array(std::vector<double>&& v, std::vector<pybind11::ssize_t> shape) {
  auto owner = std::make_unique<std::vector<double>>(std::move(v));
  double* data = owner->data();
  pybind11::capsule free_when_done(owner.get(),
                                   [](void* p) { delete static_cast<std::vector<double>*>(p); });
  owner.release();  // the capsule owns it now
  return pybind11::array_t<double>(shape, data, free_when_done);
}

}  // namespace shockheat::bindings
