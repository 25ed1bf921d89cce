// Many requests on one model across threads: an atomic job counter, one workspace per thread,
// each job's exception kept and the first failing job (lowest index) rethrown after the join.
#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <thread>

#include "shockheat/errors.hpp"
#include "shockheat/simulation.hpp"

namespace shockheat {

namespace {

// Same type, message prefixed with the request index.
[[noreturn]] void rethrow_with_index(std::exception_ptr error, std::size_t index) {
  const std::string prefix = "request " + std::to_string(index) + ": ";
  try {
    std::rethrow_exception(error);
  } catch (const SolverError& e) {
    throw SolverError(prefix + e.what(), e.t(), e.flag());
  } catch (const ModelError& e) {
    throw ModelError(prefix + e.what());
  } catch (const RequestError& e) {
    throw RequestError(prefix + e.what());
  } catch (const std::domain_error& e) {
    throw std::domain_error(prefix + e.what());
  } catch (const std::exception& e) {
    throw std::runtime_error(prefix + e.what());
  }
}

}  // namespace

std::vector<Result> simulate_batch(const Model& model, const std::vector<Request>& requests,
                                   int n_threads) {
  const std::size_t n = requests.size();
  for (std::size_t i = 0; i < n; ++i) {  // fail fast, before any thread starts
    try {
      validate(model, requests[i]);
    } catch (...) {
      rethrow_with_index(std::current_exception(), i);
    }
  }
  std::vector<Result> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};

  auto worker = [&] {
    Workspace ws = model.make_workspace();
    for (;;) {
      if (stop.load(std::memory_order_relaxed)) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        results[i] = simulate(model, requests[i], ws);
      } catch (...) {
        errors[i] = std::current_exception();
        stop.store(true, std::memory_order_relaxed);  // no point computing the rest
      }
    }
  };

  unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  std::size_t threads = n_threads > 0 ? static_cast<std::size_t>(n_threads) : hw;
  threads = std::max<std::size_t>(1, std::min(threads, n));
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    try {
      for (std::size_t k = 0; k < threads; ++k) pool.emplace_back(worker);
    } catch (...) {
      stop = true;
      for (auto& t : pool) t.join();
      throw;
    }
    for (auto& t : pool) t.join();
  }
  for (std::size_t i = 0; i < n; ++i)
    if (errors[i]) rethrow_with_index(errors[i], i);
  return results;
}

}  // namespace shockheat
