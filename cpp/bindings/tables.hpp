// The bindings of tables: the harmonic road's synthesis, the road table, the numeric rows of a
// text table.
#pragma once

#include <pybind11/pybind11.h>

namespace shockheat::bindings {

void bind_tables(pybind11::module_& m);

}  // namespace shockheat::bindings
