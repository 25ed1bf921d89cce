// shockheat._core's tables: the synthesis of a harmonic road's table, the road table the
// integrators interpolate, and the numeric rows of a text table (the fast path of the reader of
// shockheat.io.table). The GIL is released in the long loops.
#include "tables.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <vector>

#include "arrays.hpp"
#include "shockheat/harmonic_road.hpp"
#include "shockheat/number_rows.hpp"
#include "shockheat/road_table.hpp"

namespace py = pybind11;

namespace shockheat::bindings {

void bind_tables(py::module_& m) {
  m.def(
      "sample_harmonics",
      [](std::vector<double> omega, std::vector<double> amplitude, std::vector<double> phase,
         const std::vector<double>& anchors, std::size_t block, double dx, std::size_t n,
         unsigned threads) {
        shockheat::Harmonics h{std::move(omega), std::move(amplitude), std::move(phase)};
        std::vector<double> z(n), dzdx(n);
        {
          py::gil_scoped_release release;
          shockheat::sample_harmonics(h, anchors, block, dx, n, z.data(), dzdx.data(), threads);
        }
        const auto size = static_cast<py::ssize_t>(n);
        return py::make_tuple(array(std::move(z), {size}), array(std::move(dzdx), {size}));
      },
      py::arg("omega"), py::arg("amplitude"), py::arg("phase"), py::arg("anchors"),
      py::arg("block"), py::arg("dx"), py::arg("n"), py::arg("threads") = 0,
      "z = sum_k a_k sin(omega_k x + phi_k) [m] and dz/dx [-] at x_j = x0 + j dx, j < n (omega [rad/m],\n"
      "a [m], phi [rad]); anchors[a] [m]: point a * block. GIL released; threads = 0: every core.");

  py::class_<shockheat::RoadTable>(m, "RoadTable",
                                   "Uniform road table with cubic Hermite interpolation.")
      .def(py::init([](double t0, double dt, std::vector<double> zr, std::vector<double> zr_dot,
                       std::vector<std::vector<double>> commands) {
             return shockheat::RoadTable(t0, dt, std::move(zr), std::move(zr_dot), std::move(commands));
           }),
           py::arg("t0"), py::arg("dt"), py::arg("zr"), py::arg("zr_dot"),
           py::arg("commands") = std::vector<std::vector<double>>{})
      .def_property_readonly("n_commands", &shockheat::RoadTable::n_commands)
      .def_property_readonly("t0", &shockheat::RoadTable::t0)
      .def_property_readonly("dt", &shockheat::RoadTable::dt)
      .def_property_readonly("t_end", &shockheat::RoadTable::t_end)
      .def(
          "evaluate",
          [](const shockheat::RoadTable& road,
             py::array_t<double, py::array::c_style | py::array::forcecast> t) {
            const auto nu = static_cast<py::ssize_t>(2 + road.n_commands());
            py::array_t<double> out({t.size(), nu});
            const double* tp = t.data();
            double* op = out.mutable_data();
            for (py::ssize_t i = 0; i < t.size(); ++i) road.eval_checked(tp[i], op + nu * i);
            return out;
          },
          py::arg("t"),
          "u = [zr, zr_dot, commands...] at each t (flattened): an (n, 2 + n_commands) array.");

  m.def(
      "parse_number_rows",
      [](const py::str& text, std::size_t start, std::size_t n_columns, unsigned threads) -> py::object {
        PyObject* object = text.ptr();
        if (PyUnicode_READY(object) != 0) throw py::error_already_set();
        if (!PyUnicode_IS_ASCII(object)) return py::none();  // not the plain rows of this path
        Py_ssize_t size = 0;
        const char* data = PyUnicode_AsUTF8AndSize(object, &size);  // ASCII: the str's own buffer
        if (data == nullptr) throw py::error_already_set();
        if (start > static_cast<std::size_t>(size)) return py::none();
        std::vector<double> columns;
        std::size_t rows = 0;
        bool parsed = false;
        {
          py::gil_scoped_release release;
          parsed = shockheat::parse_number_rows(data + start, data + size, n_columns, columns, rows, threads);
        }
        if (!parsed) return py::none();
        return array(std::move(columns), {static_cast<py::ssize_t>(n_columns), static_cast<py::ssize_t>(rows)});
      },
      py::arg("text"), py::arg("start"), py::arg("n_columns"), py::arg("threads") = 1,
      "The rows of text[start:] as an (n_columns, rows) array (one row per column), or None where\n"
      "the text is not plain rows of n_columns finite numbers (cpp/include/shockheat/number_rows.hpp).\n"
      "GIL released; the text is read in place (an ASCII str), not copied.");
}

}  // namespace shockheat::bindings
