#include "shockheat/design_kernel.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <unordered_map>

#include "shockheat/builtin_kernels.hpp"
#include "shockheat/errors.hpp"

namespace shockheat {

namespace {

int length_of(const Shape& s) { return static_cast<int>(s.rows * s.cols); }

void check(int status, const GeneratedFunction& fn, long step) {
  if (status != 0) {
    std::ostringstream msg;
    msg << "generated function '" << fn.name() << "' returned an error at step " << step;
    throw SolverError(msg.str(), std::nan(""), solver_flag::function_error);
  }
}

}  // namespace

std::shared_ptr<const DesignKernel> DesignKernel::load_libraries(
    const std::vector<std::string>& library_paths, const std::string& prefix) {
  auto handles = std::make_shared<std::vector<std::shared_ptr<void>>>();
  std::string where;
  for (const auto& path : library_paths) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec))
      throw ModelError("design kernel library '" + path + "' not found");
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* err = dlerror();
      throw ModelError("cannot load design kernel library '" + path +
                       "': " + (err != nullptr ? err : "dlopen failed"));
    }
    handles->emplace_back(handle, [](void* h) { dlclose(h); });
    where += (where.empty() ? "library '" : ", '") + path + "'";
  }
  SymbolLookup lookup = [handles](const std::string& symbol) -> void* {
    for (const auto& handle : *handles) {
      dlerror();
      if (void* address = dlsym(handle.get(), symbol.c_str())) return address;
    }
    return nullptr;
  };
  return std::make_shared<const DesignKernel>(Private{}, prefix, lookup, where, handles);
}

namespace {

const std::unordered_map<std::string, void*>& builtin_table() {
  static const std::unordered_map<std::string, void*> table = [] {
    std::unordered_map<std::string, void*> t;
    for (const auto& s : builtin_kernel_symbols()) t.emplace(s.name, s.address);
    return t;
  }();
  return table;
}

}  // namespace

std::vector<std::string> DesignKernel::builtin_names() { return builtin_kernel_names(); }

std::shared_ptr<const DesignKernel> DesignKernel::builtin(const std::string& prefix) {
  const auto& names = builtin_kernel_names();
  if (std::find(names.begin(), names.end(), prefix) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw ModelError("no built-in design kernel '" + prefix + "' (built-in: " + known + ")");
  }
  SymbolLookup lookup = [](const std::string& symbol) -> void* {
    auto it = builtin_table().find(symbol);
    return it == builtin_table().end() ? nullptr : it->second;
  };
  return std::make_shared<const DesignKernel>(Private{}, prefix, lookup, "the built-in kernels",
                                              nullptr);
}

DesignKernel::DesignKernel(Private, const std::string& prefix, const SymbolLookup& lookup,
                           const std::string& where, std::shared_ptr<void> keep_alive)
    : keep_alive_(std::move(keep_alive)), where_(where) {
  const std::string step = prefix + "_step";
  n_ = length_of(GeneratedFunction::input_shape(step, lookup, where_, 0));
  nq_ = length_of(GeneratedFunction::input_shape(step, lookup, where_, 1));
  nd_ = length_of(GeneratedFunction::input_shape(step, lookup, where_, 2));
  const Shape x{n_, 1}, q{nq_, 1}, d{nd_, 1}, road{6, 1}, z{nq_ + nd_, 1};
  derived_ = GeneratedFunction(prefix + "_derived", lookup, where_, {q}, {d});
  derived_first_ = GeneratedFunction(prefix + "_derived_first", lookup, where_, {q, q}, {d});
  step_ = GeneratedFunction(step, lookup, where_, {x, q, d, road}, {x});
  for (int b = 1;; b *= 2) {  // first1, first2, first4, ... as far as they go
    const std::string name = prefix + "_first" + std::to_string(b);
    if (lookup(name) == nullptr) break;
    first_.emplace_back(b, GeneratedFunction(name, lookup, where_,
                                             {x, q, d, road, {n_ * b, 1}, {(nq_ + nd_) * b, 1}},
                                             {{n_ * (1 + b), 1}}));
  }
  if (first_.empty())
    throw ModelError("design kernel symbol '" + prefix + "_first1' not found in " + where_);
  std::reverse(first_.begin(), first_.end());  // the largest block first
  // the second-order part: optional (a library of the first-order part alone)
  if (lookup(prefix + "_derived_second") != nullptr)
    derived_second_ = GeneratedFunction(prefix + "_derived_second", lookup, where_, {q, q, q}, {d});
  for (int m = 1; lookup(prefix + "_derived_second") != nullptr; ++m) {
    const std::string name = prefix + "_second" + std::to_string(m);
    if (lookup(name) == nullptr) break;
    const int pairs = m * (m + 1) / 2;
    second_.emplace_back(name, lookup, where_,
                         std::vector<Shape>{x, q, d, road, {n_ * m, 1}, {(nq_ + nd_) * m, 1},
                                            {n_ * pairs, 1}, {nd_ * pairs, 1}},
                         std::vector<Shape>{{n_ * (1 + m + pairs), 1}});
  }
}

DesignKernel::Rollout DesignKernel::rollout(const std::vector<double>& x0,
                                            const std::vector<double>& q, const double* road,
                                            long n_steps, const std::vector<double>& directions,
                                            int m, int order, const std::vector<long>& rows) const {
  if (static_cast<int>(x0.size()) != n_)
    throw RequestError("x0 must have " + std::to_string(n_) + " values");
  if (static_cast<int>(q.size()) != nq_)
    throw RequestError("q must have " + std::to_string(nq_) + " values");
  if (order < 0 || order > 2) throw RequestError("order must be 0, 1 or 2");
  if (order == 0) m = 0;
  if (m < 0 || static_cast<int>(directions.size()) < m * nq_)
    throw RequestError("directions must be (m, " + std::to_string(nq_) + ")");
  if (order == 2 && second_.empty())
    throw RequestError("the design kernel was loaded without its second-order functions (" +
                       where_ + ")");
  if (order == 2 && (m < 1 || m > max_second_order()))
    throw RequestError("second-order sensitivities take 1 to " +
                       std::to_string(max_second_order()) + " directions, got " +
                       std::to_string(m));
  const int pairs = order == 2 ? m * (m + 1) / 2 : 0;
  const std::size_t carried = static_cast<std::size_t>(n_) * (1 + (order >= 1 ? m : 0) + pairs);
  for (long r : rows)
    if (r < 0 || static_cast<std::size_t>(r) >= carried)
      throw RequestError("row " + std::to_string(r) + " is outside the carried vector (" +
                         std::to_string(carried) + " values)");

  std::size_t a = 0, r = 0, iw = 0, w = 0;
  auto fit = [&](const GeneratedFunction& f) {
    a = std::max(a, f.sz_arg());
    r = std::max(r, f.sz_res());
    iw = std::max(iw, f.sz_iw());
    w = std::max(w, f.sz_w());
  };
  for (const auto* f : {&derived_, &derived_first_, &step_}) fit(*f);
  if (!second_.empty()) fit(derived_second_);
  for (const auto& entry : first_) fit(entry.second);
  for (const auto& f : second_) fit(f);
  Workspace ws(a, r, iw, w);

  // d = D(q); the directions in z = (q, d): dz_i = (dq_i, D'(q)[dq_i]); ddd_ij = D''(q)[dq_i, dq_j]
  std::vector<double> d(static_cast<std::size_t>(nd_));
  {
    const double* arg[1] = {q.data()};
    double* res[1] = {d.data()};
    check(derived_(arg, res, ws), derived_, 0);
  }
  const std::size_t nz = static_cast<std::size_t>(nq_ + nd_);
  std::vector<double> dz(nz * static_cast<std::size_t>(m)), ddd(static_cast<std::size_t>(nd_) * pairs);
  for (int i = 0; i < m; ++i) {
    const double* dq = directions.data() + static_cast<std::size_t>(i) * nq_;
    std::copy(dq, dq + nq_, dz.begin() + static_cast<long>(i * nz));
    const double* arg[2] = {q.data(), dq};
    double* res[1] = {dz.data() + i * nz + nq_};
    check(derived_first_(arg, res, ws), derived_first_, 0);
  }
  for (int i = 0, k = 0; i < m && order == 2; ++i)
    for (int j = i; j < m; ++j, ++k) {
      const double* arg[3] = {q.data(), directions.data() + static_cast<std::size_t>(i) * nq_,
                              directions.data() + static_cast<std::size_t>(j) * nq_};
      double* res[1] = {ddd.data() + static_cast<std::size_t>(k) * nd_};
      check(derived_second_(arg, res, ws), derived_second_, 0);
    }

  Rollout out;
  out.traced.resize(static_cast<std::size_t>(n_steps) * rows.size());
  std::vector<double> now(carried, 0.0), next(carried, 0.0), block;
  std::copy(x0.begin(), x0.end(), now.begin());
  const std::size_t n = static_cast<std::size_t>(n_);
  for (long k = 0; k < n_steps; ++k) {
    const double* u = road + 6 * k;
    if (order == 2) {
      const GeneratedFunction& f = second_[static_cast<std::size_t>(m - 1)];
      const double* arg[8] = {now.data(), q.data(), d.data(), u, now.data() + n, dz.data(),
                              now.data() + n * (1 + m), ddd.data()};
      double* res[1] = {next.data()};
      check(f(arg, res, ws), f, k);
    } else if (m == 0) {
      const double* arg[4] = {now.data(), q.data(), d.data(), u};
      double* res[1] = {next.data()};
      check(step_(arg, res, ws), step_, k);
    } else {
      // the directions in blocks, the largest that fits first; each block's output (x'; S')
      for (int i = 0; i < m;) {
        const auto& [b, f] = *std::find_if(first_.begin(), first_.end(),
                                           [&](const auto& entry) { return entry.first <= m - i; });
        block.resize(n * (1 + static_cast<std::size_t>(b)));
        const double* arg[6] = {now.data(), q.data(), d.data(), u, now.data() + n * (1 + i),
                                dz.data() + i * nz};
        double* res[1] = {block.data()};
        check(f(arg, res, ws), f, k);
        if (i == 0) std::copy(block.begin(), block.begin() + n_, next.begin());
        std::copy(block.begin() + n_, block.end(), next.begin() + static_cast<long>(n * (1 + i)));
        i += b;
      }
    }
    if (!std::all_of(next.begin(), next.end(), [](double v) { return std::isfinite(v); })) {
      const bool state = !std::all_of(next.begin(), next.begin() + n_,
                                      [](double v) { return std::isfinite(v); });
      std::ostringstream msg;
      msg << "the design rollout's " << (state ? "state" : "sensitivity")
          << " became non-finite at step " << k + 1 << " of " << n_steps
          << " (the damper or the step makes RK4 unstable, or the model diverges)";
      throw SolverError(msg.str(), std::nan(""), solver_flag::nonfinite);
    }
    now.swap(next);
    double* traced = out.traced.data() + static_cast<std::size_t>(k) * rows.size();
    for (std::size_t i = 0; i < rows.size(); ++i) traced[i] = now[static_cast<std::size_t>(rows[i])];
  }
  out.final = std::move(now);
  return out;
}

}  // namespace shockheat
