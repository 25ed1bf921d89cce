// The design kernel (python/shockheat/optimize/design_kernel.py): one RK4 step of the augmented
// quarter car with every parameter an input, and its first and second-order forward
// sensitivities along directions in the parameters; rolled out here over a road record.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "shockheat/generated_function.hpp"

namespace shockheat {

// The kernel's functions {prefix}_{name}: derived, derived_first, derived_second, step, first1,
// first2, first4, ... and second1, second2, ... resolved through a symbol lookup; whatever holds the code (a
// dlopen'd library) stays alive while the kernel lives.
class DesignKernel {
  struct Private {};  // only the factories below construct a DesignKernel

 public:
  DesignKernel(Private, const std::string& prefix, const SymbolLookup& lookup,
               const std::string& where, std::shared_ptr<void> keep_alive);

  // dlopen every path + dlsym across them (the first-order part, and the second-order part
  // where given). Throws ModelError naming the path and the symbol.
  static std::shared_ptr<const DesignKernel> load_libraries(
      const std::vector<std::string>& library_paths, const std::string& prefix);
  // A kernel compiled into the extension (builtin_kernels.hpp). Throws ModelError listing them.
  static std::shared_ptr<const DesignKernel> builtin(const std::string& prefix);
  static std::vector<std::string> builtin_names();

  int n_states() const { return n_; }      // the augmented state x
  int n_parameters() const { return nq_; }  // q = (p; h; dv_smooth)
  int n_derived() const { return nd_; }     // d = derived(q)
  // Most directions of a second-order rollout (0: loaded without the second-order part).
  int max_second_order() const { return static_cast<int>(second_.size()); }

  // The carried vector's layout: x (n), then the m first-order sensitivities s_i (n each), then
  // for order 2 the m(m+1)/2 second-order ones w_ij (i <= j in order, n each).
  struct Rollout {
    std::vector<double> final;   // the carried vector at the record's end
    std::vector<double> traced;  // (n_steps, rows.size()) row-major: the rows after every step
  };

  // From x0 over n_steps road columns (road: n_steps x 6 row-major, (zr, zr_dot) at each step's
  // start, middle and end) with parameters q, along m directions (m x nq row-major): order 0
  // the states alone, 1 with first-order, 2 with second-order sensitivities (m <= 3). `rows`
  // index the carried vector. Throws SolverError at the first non-finite value.
  Rollout rollout(const std::vector<double>& x0, const std::vector<double>& q, const double* road,
                  long n_steps, const std::vector<double>& directions, int m, int order,
                  const std::vector<long>& rows) const;

 private:
  std::shared_ptr<void> keep_alive_;
  std::string where_;
  int n_ = 0, nq_ = 0, nd_ = 0;
  GeneratedFunction derived_, derived_first_, derived_second_, step_;
  std::vector<std::pair<int, GeneratedFunction>> first_;  // (block size, first{b}), largest first
  std::vector<GeneratedFunction> second_;                 // second_[m - 1]: m directions
};

}  // namespace shockheat
