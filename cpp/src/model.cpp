#include "shockheat/model.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <unordered_map>

#include "shockheat/builtin_models.hpp"
#include "shockheat/errors.hpp"
#include "shockheat/json_lite.hpp"

namespace shockheat {

namespace {

std::vector<std::string> names_of(const json::Value& manifest, const char* key, int expected,
                                  bool optional_when_empty, const std::string& who) {
  const json::Value* list = manifest.find(key);
  if (list == nullptr) {
    if (optional_when_empty && expected == 0) return {};
    throw ModelError(who + ": the manifest has no \"" + key + "\" list");
  }
  if (list->type != json::Value::Type::Array)
    throw ModelError(who + ": manifest \"" + key + "\" is not a list");
  if (static_cast<int>(list->items.size()) != expected)
    throw ModelError(who + ": the manifest lists " + std::to_string(list->items.size()) + " " +
                     key + " but the generated code has " + std::to_string(expected));
  std::vector<std::string> names;
  for (const auto& item : list->items) {
    const json::Value* name = item.find("name");
    names.push_back(name != nullptr && name->type == json::Value::Type::String ? name->string
                                                                               : std::string());
  }
  return names;
}

// The manifest's "default" of each command input (u[2] ..); zr, zr_dot (u[0], u[1]) start at 0.
std::vector<double> defaults_of(const json::Value& manifest, int nu) {
  std::vector<double> values(static_cast<std::size_t>(nu), 0.0);
  const json::Value* list = manifest.find("inputs");
  for (int i = 2; list != nullptr && i < nu; ++i) {
    const json::Value* value = list->items[static_cast<std::size_t>(i)].find("default");
    if (value != nullptr && value->type == json::Value::Type::Number) values[i] = value->number;
  }
  return values;
}

int size_of(cs_int n, const std::string& what, const std::string& who) {
  if (n < 0 || n > 1000000) throw ModelError(who + ": implausible size " + what);
  return static_cast<int>(n);
}

}  // namespace

std::shared_ptr<const Model> Model::from_lookup(const std::string& identifier,
                                                const SymbolLookup& lookup,
                                                const std::string& where,
                                                std::shared_ptr<void> keep_alive) {
  const std::string who = "model '" + identifier + "' in " + where;
  const std::string rhs = identifier + "_rhs";
  // Sizes from the generated code: nx, np from rhs's inputs, ny, ng from outputs/switches.
  const Shape x_shape = GeneratedFunction::input_shape(rhs, lookup, where, 1);
  const Shape u_shape = GeneratedFunction::input_shape(rhs, lookup, where, 2);
  const Shape p_shape = GeneratedFunction::input_shape(rhs, lookup, where, 3);
  const Shape y_shape = GeneratedFunction::output_shape(identifier + "_outputs", lookup, where, 0);
  const Shape g_shape = GeneratedFunction::output_shape(identifier + "_switches", lookup, where, 0);
  const Shape d_shape = GeneratedFunction::output_shape(identifier + "_derived", lookup, where, 0);

  auto model = std::make_shared<Model>(Private{});
  model->identifier_ = identifier;
  model->source_ = where;
  model->keep_alive_ = std::move(keep_alive);
  const int nx = model->nx_ = size_of(x_shape.rows, "nx", who);
  const int nu = model->nu_ = size_of(u_shape.rows, "nu", who);
  if (nu < 2)
    throw ModelError(who + ": u has " + std::to_string(nu) +
                     " entries; the contract needs at least 2 (zr, zr_dot)");
  const int np = model->np_ = size_of(p_shape.rows, "np", who);
  const int ny = model->ny_ = size_of(y_shape.rows, "ny", who);
  const int ng = model->ng_ = size_of(g_shape.rows, "ng", who);
  const int nd = model->nd_ = size_of(d_shape.rows, "nd", who);

  model->derived_ = GeneratedFunction(identifier + "_derived", lookup, where, {{np, 1}}, {{nd, 1}});
  const std::vector<Shape> in = {{1, 1}, {nx, 1}, {nu, 1}, {np, 1}, {nd, 1}};
  const std::array<Shape, 7> out = {
      Shape{nx, 1}, Shape{nx, nx}, Shape{nx, np}, Shape{ny, 1},
      Shape{ny, nx}, Shape{ny, np}, Shape{ng, 1}};
  for (std::size_t i = 0; i < kFunctionNames.size(); ++i)
    model->functions_[i] = GeneratedFunction(identifier + "_" + kFunctionNames[i], lookup, where,
                                             in, {out[i]});

  // Optional CasADi self-description: refuse code generated with other scalar types.
  using SizeFn = int (*)(void);
  for (const char* suffix : {"_casadi_int_size", "_casadi_real_size"}) {
    if (void* f = lookup(identifier + suffix)) {
      int bytes = reinterpret_cast<SizeFn>(f)();
      if (bytes != 8)
        throw ModelError(who + ": " + identifier + suffix + "() = " + std::to_string(bytes) +
                         "; the contract needs 8 (casadi_int = long long int, casadi_real = double)");
    }
  }

  using ManifestFn = const char* (*)(void);
  void* manifest_fn = lookup(identifier + "_manifest");
  if (manifest_fn == nullptr)
    throw ModelError("model symbol '" + identifier + "_manifest' not found in " + where);
  const char* text = reinterpret_cast<ManifestFn>(manifest_fn)();
  if (text == nullptr) throw ModelError(who + ": the manifest is null");
  model->manifest_ = text;
  json::Value manifest;
  try {
    manifest = json::parse(model->manifest_);
  } catch (const std::exception& e) {
    throw ModelError(who + ": " + e.what() + " in the manifest");
  }
  if (manifest.type != json::Value::Type::Object)
    throw ModelError(who + ": the manifest is not a JSON object");
  model->state_names_ = names_of(manifest, "states", nx, false, who);
  // "nu" is optional (older manifests state the inputs by their list only).
  if (const json::Value* stated = manifest.find("nu")) {
    if (stated->type != json::Value::Type::Number || stated->number != static_cast<double>(nu))
      throw ModelError(who + ": the manifest states nu = " +
                       (stated->type == json::Value::Type::Number ? std::to_string(stated->number)
                                                                  : std::string("(not a number)")) +
                       " but the generated code has " + std::to_string(nu) + " inputs");
  }
  model->input_names_ = names_of(manifest, "inputs", nu, false, who);
  model->default_inputs_ = defaults_of(manifest, nu);
  model->parameter_names_ = names_of(manifest, "parameters", np, false, who);
  model->output_names_ = names_of(manifest, "outputs", ny, false, who);
  model->switch_names_ = names_of(manifest, "switches", ng, true, who);
  return model;
}

std::shared_ptr<const Model> Model::load_library(const std::string& library_path,
                                                 const std::string& identifier) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(library_path, ec))
    throw ModelError("model library '" + library_path + "' not found (looking for model '" +
                     identifier + "')");
  void* handle = dlopen(library_path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* err = dlerror();
    throw ModelError("cannot load model library '" + library_path + "' (model '" + identifier +
                     "'): " + (err != nullptr ? err : "dlopen failed"));
  }
  std::shared_ptr<void> library(handle, [](void* h) { dlclose(h); });
  SymbolLookup lookup = [handle](const std::string& symbol) -> void* {
    dlerror();
    return dlsym(handle, symbol.c_str());
  };
  return from_lookup(identifier, lookup, "library '" + library_path + "'", std::move(library));
}

namespace {

struct BuiltinTable {
  std::unordered_map<std::string, void*> symbols;
  std::vector<std::string> names;
};

const BuiltinTable& builtin_table() {
  static const BuiltinTable table = [] {
    BuiltinTable t;
    for (const auto& s : builtin_symbols()) t.symbols.emplace(s.name, s.address);
    t.names = builtin_model_names();
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> Model::builtin_names() { return builtin_table().names; }

std::shared_ptr<const Model> Model::builtin(const std::string& identifier) {
  const BuiltinTable& table = builtin_table();
  if (std::find(table.names.begin(), table.names.end(), identifier) == table.names.end()) {
    std::string known;
    for (const auto& n : table.names) known += (known.empty() ? "" : ", ") + n;
    throw ModelError("no built-in model '" + identifier + "' (built-in: " + known + ")");
  }
  SymbolLookup lookup = [&table](const std::string& symbol) -> void* {
    auto it = table.symbols.find(symbol);
    return it == table.symbols.end() ? nullptr : it->second;
  };
  return from_lookup(identifier, lookup, "the built-in models", nullptr);
}

Workspace Model::make_workspace() const {
  std::size_t a = derived_.sz_arg(), r = derived_.sz_res(), iw = derived_.sz_iw(), w = derived_.sz_w();
  for (const auto& f : functions_) {
    a = std::max(a, f.sz_arg());
    r = std::max(r, f.sz_res());
    iw = std::max(iw, f.sz_iw());
    w = std::max(w, f.sz_w());
  }
  return Workspace(a, r, iw, w);
}

std::vector<double> Model::derive(const std::vector<double>& p, Workspace& ws) const {
  std::vector<double> d(static_cast<std::size_t>(nd_));
  const double* arg[1] = {p.data()};
  double* res[1] = {d.data()};
  if (derived_(arg, res, ws) != 0)
    throw SolverError("generated function '" + derived_.name() + "' returned an error",
                      std::numeric_limits<double>::quiet_NaN(), solver_flag::function_error);
  return d;
}

}  // namespace shockheat
