// shockheat._core: the C++ core seen from Python. Requests are dicts (or keyword arguments) with
// the keys of shockheat::Request; results are dicts of NumPy arrays. The GIL is released during
// every integration.
#include <pybind11/eval.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <set>

#include "arrays.hpp"
#include "design.hpp"
#include "tables.hpp"

#include "shockheat/errors.hpp"
#include "shockheat/model.hpp"
#include "shockheat/road_table.hpp"
#include "shockheat/simulation.hpp"

namespace py = pybind11;
using shockheat::bindings::array;
using shockheat::Method;
using shockheat::Model;
using shockheat::Request;
using shockheat::RequestError;
using shockheat::Result;

namespace {

using ModelPtr = std::shared_ptr<Model>;

const std::set<std::string> kRequestKeys = {
    "p",      "x0",         "t_out",    "t0",         "road_t0",      "road_dt",
    "road_zr", "road_zr_dot", "road_inputs", "method",  "rtol",       "atol",         "max_step",
    "max_steps", "max_steps_per_second", "initial_step", "fixed_step", "sens_params", "sx0",
    "multistep"};

std::vector<double> vector_arg(const py::dict& d, const char* key) {
  if (!d.contains(key)) throw RequestError(std::string("missing request key '") + key + "'");
  py::object obj = d[key];
  py::array_t<double, py::array::c_style | py::array::forcecast> arr;
  try {
    arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
    arr = py::array_t<double, py::array::c_style | py::array::forcecast>();
  }
  if (!arr) {
    PyErr_Clear();
    throw RequestError(std::string(key) + " must be a 1-D array of numbers");
  }
  if (arr.ndim() == 0) arr = arr.attr("reshape")(1).cast<decltype(arr)>();
  if (arr.ndim() != 1)
    throw RequestError(std::string(key) + " must be 1-D, got " + std::to_string(arr.ndim()) +
                       " dimensions");
  return std::vector<double>(arr.data(), arr.data() + arr.size());
}

// The command columns: absent or None = none; else a 2-D array (m, n_nodes), row k = input 2 + k.
std::vector<std::vector<double>> columns_arg(const py::dict& d, const char* key) {
  if (!d.contains(key) || d[key].is_none()) return {};
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array a = Array::ensure(d[key]);
  if (!a) {
    PyErr_Clear();
    throw RequestError(std::string(key) + " must be a 2-D array of numbers (one row per command input)");
  }
  if (a.ndim() != 2)
    throw RequestError(std::string(key) + " must be 2-D (one row per command input, one column per "
                       "road-table node), got " + std::to_string(a.ndim()) + " dimensions");
  std::vector<std::vector<double>> rows(static_cast<std::size_t>(a.shape(0)));
  const auto n = static_cast<std::size_t>(a.shape(1));
  for (std::size_t k = 0; k < rows.size(); ++k) rows[k].assign(a.data() + k * n, a.data() + (k + 1) * n);
  return rows;
}

double scalar_arg(const py::dict& d, const char* key, double fallback) {
  if (!d.contains(key) || d[key].is_none()) return fallback;
  try {
    return py::float_(d[key]).cast<double>();
  } catch (const py::error_already_set&) {
    throw RequestError(std::string(key) + " must be a number");
  }
}

Request parse_request(const Model& model, const py::dict& d) {
  for (auto item : d) {
    std::string key = py::str(item.first);
    if (kRequestKeys.count(key) == 0) {
      std::string known;
      for (const auto& k : kRequestKeys) known += (known.empty() ? "" : ", ") + k;
      throw RequestError("unknown request key '" + key + "' (known: " + known + ")");
    }
  }
  Request r;
  r.p = vector_arg(d, "p");
  r.x0 = vector_arg(d, "x0");
  r.t_out = vector_arg(d, "t_out");
  const double road_t0 = scalar_arg(d, "road_t0", 0.0);
  if (!d.contains("road_dt")) throw RequestError("missing request key 'road_dt'");
  r.road = shockheat::RoadTable(road_t0, scalar_arg(d, "road_dt", 0.0), vector_arg(d, "road_zr"),
                                vector_arg(d, "road_zr_dot"), columns_arg(d, "road_inputs"));
  r.t0 = scalar_arg(d, "t0", road_t0);
  if (d.contains("method")) {
    std::string m = py::str(d["method"]);
    if (m == "cvodes")
      r.method = Method::cvodes;
    else if (m == "rk4")
      r.method = Method::rk4;
    else
      throw RequestError("method must be 'cvodes' or 'rk4', got '" + m + "'");
  }
  if (d.contains("multistep") && !d["multistep"].is_none()) {
    std::string m = py::str(d["multistep"]);
    if (m == "bdf")
      r.multistep = shockheat::Multistep::bdf;
    else if (m == "adams")
      r.multistep = shockheat::Multistep::adams;
    else
      throw RequestError("multistep must be 'bdf' or 'adams', got '" + m + "'");
  }
  r.rtol = scalar_arg(d, "rtol", r.rtol);
  if (d.contains("atol") && !d["atol"].is_none()) r.atol = vector_arg(d, "atol");
  r.max_step = scalar_arg(d, "max_step", r.max_step);
  r.initial_step = scalar_arg(d, "initial_step", r.initial_step);
  r.fixed_step = scalar_arg(d, "fixed_step", r.fixed_step);
  // max_steps absent or None: the step budget comes from max_steps_per_second (max_steps = 0).
  if (d.contains("max_steps") && !d["max_steps"].is_none()) {
    const double max_steps = scalar_arg(d, "max_steps", 0.0);
    if (!(max_steps >= 1 && max_steps <= 1e15) || max_steps != std::floor(max_steps))
      throw RequestError("max_steps must be a positive integer (or None: max_steps_per_second)");
    r.max_steps = static_cast<long>(max_steps);
  }
  r.max_steps_per_second = scalar_arg(d, "max_steps_per_second", r.max_steps_per_second);
  if (d.contains("sens_params") && !d["sens_params"].is_none()) {
    try {
      r.sens_params = d["sens_params"].cast<std::vector<int>>();
    } catch (const py::cast_error&) {
      throw RequestError("sens_params must be a list of parameter indices (int)");
    }
  }
  if (d.contains("sx0") && !d["sx0"].is_none()) {
    // (nx, ns) array, column k = d x0 / d p[sens_params[k]]; stored row-major.
    using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
    Array a = Array::ensure(d["sx0"]);
    if (!a) {
      PyErr_Clear();
      throw RequestError("sx0 must be a 2-D array of numbers, shape (nx, ns)");
    }
    if (a.ndim() != 2 || a.shape(0) != model.nx() ||
        a.shape(1) != static_cast<py::ssize_t>(r.sens_params.size()))
      throw RequestError("sx0 must have shape (nx, ns) = (" + std::to_string(model.nx()) + ", " +
                         std::to_string(r.sens_params.size()) + ")");
    r.sx0.assign(a.data(), a.data() + a.size());
  }
  shockheat::validate(model, r);
  return r;
}

py::dict merged(const py::object& request, const py::kwargs& kwargs) {
  py::dict d;
  if (!request.is_none()) {
    if (!py::isinstance<py::dict>(request)) throw RequestError("request must be a dict");
    for (auto item : request.cast<py::dict>()) d[item.first] = item.second;
  }
  for (auto item : kwargs) d[item.first] = item.second;
  return d;
}

py::dict to_dict(Result&& r) {
  const auto nt = static_cast<py::ssize_t>(r.t.size());
  const auto nx = static_cast<py::ssize_t>(r.nx), ny = static_cast<py::ssize_t>(r.ny);
  py::dict d;
  d["t"] = array(std::move(r.t), {nt});
  d["x"] = array(std::move(r.x), {nt, nx});
  d["y"] = array(std::move(r.y), {nt, ny});
  if (r.ns > 0) d["sens"] = array(std::move(r.sens), {nt, ny, static_cast<py::ssize_t>(r.ns)});
  py::dict stats;
  for (const auto& [key, value] : r.stats) {
    if (key == "wall_time_s")
      stats[key.c_str()] = value;
    else
      stats[key.c_str()] = static_cast<long long>(value);
  }
  d["stats"] = stats;
  return d;
}

ModelPtr mutable_model(std::shared_ptr<const Model> m) { return std::const_pointer_cast<Model>(m); }

// shockheat._core.SolverError: a RuntimeError carrying the time reached and the failure's flag
// (shockheat::SolverError); picklable with both.
py::object define_solver_error(py::module_& m) {
  py::exec(R"(
class SolverError(RuntimeError):
    """The integration failed.

    ``t`` is the time reached [s] (NaN when no time applies); ``flag`` names the failure: a CVODES
    return flag ("CV_TOO_MUCH_WORK", "CV_CONV_FAILURE", ...) or one of the core's own,
    "nonfinite", "function_error", "out_of_memory", "too_many_roots", "sensitivity_at_root".
    """

    def __init__(self, message, t=float("nan"), flag=""):
        super().__init__(message)
        self.t = float(t)
        self.flag = str(flag)

    def __reduce__(self):
        return (type(self), (str(self), self.t, self.flag))
)",
           m.attr("__dict__"));
  return m.attr("SolverError");
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "shockheat C++ core: CVODES / RK4 integration of CasADi-generated models "
            "(contract: cpp/README.md)";

  PYBIND11_CONSTINIT static py::gil_safe_call_once_and_store<py::object> solver_error;
  solver_error.call_once_and_store_result([&m] { return define_solver_error(m); });
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const shockheat::SolverError& e) {
      const py::object& type = solver_error.get_stored();
      py::set_error(type, type(e.what(), e.t(), e.flag()));
    }
  });
  py::register_exception<shockheat::ModelError>(m, "ModelError", PyExc_RuntimeError);

  py::class_<Model, ModelPtr>(m, "Model", "A compiled model behind the contract of cpp/README.md.")
      .def_property_readonly("name", &Model::identifier, "C identifier {m} of the model")
      .def_property_readonly("source", &Model::source,
                             "where the code lives ('the built-in models' or the library)")
      .def_property_readonly("manifest", &Model::manifest, "the manifest, a JSON string")
      .def_property_readonly("nx", &Model::nx)
      .def_property_readonly("nu", &Model::nu)
      .def_property_readonly("np", &Model::np)
      .def_property_readonly("ny", &Model::ny)
      .def_property_readonly("ng", &Model::ng)
      .def_property_readonly("state_names", &Model::state_names)
      .def_property_readonly("parameter_names", &Model::parameter_names)
      .def_property_readonly("output_names", &Model::output_names)
      .def_property_readonly("switch_names", &Model::switch_names)
      .def_property_readonly("input_names", &Model::input_names,
                             "names of u: zr, zr_dot (or dz, dv), then the command inputs")
      .def_property_readonly("default_inputs", &Model::default_inputs,
                             "u used where a request gives no command columns (manifest defaults)")
      .def(
          "evaluate",
          [](const Model& model, const std::string& function, double t,
             const std::vector<double>& x, const std::vector<double>& u,
             const std::vector<double>& p) {
            int index = -1;
            for (std::size_t i = 0; i < shockheat::kFunctionNames.size(); ++i)
              if (function == shockheat::kFunctionNames[i]) index = static_cast<int>(i);
            if (index < 0) throw RequestError("unknown function '" + function + "'");
            if (static_cast<int>(x.size()) != model.nx()) throw RequestError("x must have nx values");
            if (static_cast<int>(u.size()) != model.nu())
              throw RequestError("u must have nu = " + std::to_string(model.nu()) + " values");
            if (static_cast<int>(p.size()) != model.np()) throw RequestError("p must have np values");
            const auto f = static_cast<shockheat::Fn>(index);
            const auto shape = model.fn(f).out_shape(0);
            std::vector<double> out(static_cast<std::size_t>(shape.rows * shape.cols));
            auto ws = model.make_workspace();
            const std::vector<double> d = model.derive(p, ws);
            if (model.eval(f, t, x.data(), u.data(), p.data(), d.data(), out.data(), ws) != 0)
              throw shockheat::SolverError("generated function '" + function + "' failed", t,
                                           shockheat::solver_flag::function_error);
            // column-major (contract) -> a C-ordered (rows, cols) array
            py::array_t<double> a({static_cast<py::ssize_t>(shape.rows),
                                   static_cast<py::ssize_t>(shape.cols)});
            auto w = a.mutable_unchecked<2>();
            for (long long c = 0; c < shape.cols; ++c)
              for (long long r = 0; r < shape.rows; ++r) w(r, c) = out[c * shape.rows + r];
            return a;
          },
          py::arg("function"), py::arg("t"), py::arg("x"), py::arg("u"), py::arg("p"),
          "Evaluate one of the seven step functions at (t, x, u, p), with the derived parameters\n"
          "d = derived(p) computed first; returns a (rows, cols) array.")
      .def_property_readonly("nd", &Model::nd, "number of derived parameters d = derived(p)")
      .def(
          "derived",
          [](const Model& model, const std::vector<double>& p) {
            if (static_cast<int>(p.size()) != model.np()) throw RequestError("p must have np values");
            auto ws = model.make_workspace();
            return model.derive(p, ws);
          },
          py::arg("p"), "The derived parameters d = derived(p) (the values the core computes once per run).")
      .def("__repr__", [](const Model& model) {
        return "<shockheat._core.Model '" + model.identifier() + "' nx=" +
               std::to_string(model.nx()) + " np=" + std::to_string(model.np()) +
               " ny=" + std::to_string(model.ny()) + " ng=" + std::to_string(model.ng()) +
               " from " + model.source() + ">";
      });

  m.def(
      "builtin_model",
      [](const std::string& name) { return mutable_model(Model::builtin(name)); },
      py::arg("name"), "A model compiled into the extension.");
  m.def("builtin_model_names", &Model::builtin_names, "Names of the built-in models.");
  m.def(
      "load_model",
      [](const std::string& library_path, const std::string& identifier) {
        return mutable_model(Model::load_library(library_path, identifier));
      },
      py::arg("library_path"), py::arg("identifier"),
      "dlopen a shared object built from generated code and load model {identifier} from it.");

  m.def(
      "simulate",
      [](const ModelPtr& model, const py::object& request, const py::kwargs& kwargs) {
        Request r = parse_request(*model, merged(request, kwargs));
        Result res;
        {
          py::gil_scoped_release release;
          auto ws = model->make_workspace();
          res = shockheat::simulate(*model, r, ws);
        }
        return to_dict(std::move(res));
      },
      py::arg("model"), py::arg("request") = py::none(),
      "Simulate one request (a dict and/or keyword arguments; keys as in _core.pyi).");

  m.def(
      "simulate_batch",
      [](const ModelPtr& model, const py::sequence& requests, int n_threads) {
        std::vector<Request> rs;
        rs.reserve(requests.size());
        for (std::size_t i = 0; i < requests.size(); ++i) {
          try {
            py::object item = requests[i];
            rs.push_back(parse_request(*model, merged(item, py::kwargs())));
          } catch (const RequestError& e) {
            throw RequestError("request " + std::to_string(i) + ": " + e.what());
          }
        }
        std::vector<Result> results;
        {
          py::gil_scoped_release release;
          results = shockheat::simulate_batch(*model, rs, n_threads);
        }
        py::list out;
        for (auto& r : results) out.append(to_dict(std::move(r)));
        return out;
      },
      py::arg("model"), py::arg("requests"), py::arg("n_threads") = 0,
      "Simulate many requests across n_threads threads (0 = all cores); results in order.");

  shockheat::bindings::bind_tables(m);
  shockheat::bindings::bind_design(m);
}
