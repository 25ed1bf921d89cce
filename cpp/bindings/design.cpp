// shockheat._core.DesignKernel: the design kernel's rollout, with the GIL released.
#include "design.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "shockheat/design_kernel.hpp"
#include "shockheat/errors.hpp"

namespace py = pybind11;

namespace shockheat::bindings {

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array matrix(const Array& a, long cols, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw RequestError(std::string(what) + " must be a 2-D array with " + std::to_string(cols) +
                       " columns");
  return a;
}

}  // namespace

void bind_design(py::module_& m) {
  py::class_<DesignKernel, std::shared_ptr<DesignKernel>>(
      m, "DesignKernel",
      "A design kernel's functions {prefix}_{name} from a shared library or built in, and their\n"
      "rollout.")
      .def(py::init([](const std::vector<std::string>& library_paths, const std::string& prefix) {
             return std::const_pointer_cast<DesignKernel>(
                 DesignKernel::load_libraries(library_paths, prefix));
           }),
           py::arg("library_paths"), py::arg("prefix"),
           "dlopen the kernel's libraries (its first-order part, and its second-order part).")
      .def_static(
          "builtin",
          [](const std::string& prefix) {
            return std::const_pointer_cast<DesignKernel>(DesignKernel::builtin(prefix));
          },
          py::arg("prefix"), "A kernel compiled into the extension.")
      .def_static("builtin_names", &DesignKernel::builtin_names, "Prefixes of the built-in kernels.")
      .def_property_readonly("n_states", &DesignKernel::n_states, "length of the augmented state")
      .def_property_readonly("n_parameters", &DesignKernel::n_parameters,
                             "length of q = (p; h; dv_smooth)")
      .def_property_readonly("n_derived", &DesignKernel::n_derived, "length of d = derived(q)")
      .def_property_readonly("max_second_order", &DesignKernel::max_second_order,
                             "most directions of a second-order rollout")
      .def(
          "rollout",
          [](const DesignKernel& kernel, const std::vector<double>& x0, const std::vector<double>& q,
             const Array& road, const Array& directions, int order, const std::vector<long>& rows) {
            const Array r = matrix(road, 6, "road");
            const Array dirs = matrix(directions, kernel.n_parameters(), "directions");
            const std::vector<double> flat(dirs.data(), dirs.data() + dirs.size());
            const long steps = static_cast<long>(r.shape(0));
            DesignKernel::Rollout out;
            {
              py::gil_scoped_release release;
              out = kernel.rollout(x0, q, r.data(), steps, flat, static_cast<int>(dirs.shape(0)),
                                   order, rows);
            }
            const auto size = static_cast<py::ssize_t>(out.final.size());
            return py::make_tuple(
                array(std::move(out.final), {size}),
                array(std::move(out.traced),
                      {static_cast<py::ssize_t>(steps), static_cast<py::ssize_t>(rows.size())}));
          },
          py::arg("x0"), py::arg("q"), py::arg("road"), py::arg("directions"), py::arg("order"),
          py::arg("rows"),
          "Roll the kernel out from x0 over road (n_steps, 6) with parameters q along the rows of\n"
          "directions (m, nq): order 0 the states, 1 with first-order, 2 with second-order\n"
          "sensitivities. Returns (final, traced): the carried vector at the end (x, the m s_i,\n"
          "the pairs' w_ij) and its entries `rows` after every step (n_steps, len(rows)).");
}

}  // namespace shockheat::bindings
