#pragma once
/// @file
/// Executors of the transformation method: who evaluates the grid points — the calling thread,
/// a pool of threads, or (target ampc::fuzzy_mpi, <ampc/fuzzy_mpi/mpi_executor.hpp>) the ranks
/// of an MPI job. The result never depends on the executor.

#include <ampc/fuzzy/status.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <optional>
#include <span>
#include <system_error>
#include <thread>
#include <vector>

namespace ampc::fuzzy {

/// The evaluation of one transformation's grid, as an executor sees it. Every point is
/// evaluated by `evaluate` wherever the executor likes (another thread, another process with
/// its own copy of the work) and its outcome handed to `complete` in the process that holds
/// the results.
///
/// | expression                 | type                         | meaning                        |
/// |----------------------------|------------------------------|--------------------------------|
/// | `W::scalar_type`           | floating-point type `S`      | output value type              |
/// | `w.next()`                 | `std::optional<std::size_t>` | the next point to evaluate, or |
/// |                            |                              | none: all handed out, failed or|
/// |                            |                              | cancelled (thread-safe)        |
/// | `cw.evaluate(p, y)`        | `FuzzyStatus`                | the model at point p into the  |
/// |                            |                              | `std::vector<S>& y` (const,    |
/// |                            |                              | any thread or process)         |
/// | `w.complete(p, status, v)` | `void`                       | records p's outcome, v a       |
/// |                            |                              | `std::span<const S>` of y      |
/// |                            |                              | (thread-safe)                  |
///
/// `next` and `complete` are called only in the process that holds the results; every point
/// `next` hands out must be completed before the executor's run returns.
template <typename W>
concept GridWork = std::floating_point<typename W::scalar_type> &&
    requires(W& w, const W& cw, std::size_t p, FuzzyStatus status,
             std::vector<typename W::scalar_type>& y) {
  { w.next() } -> std::same_as<std::optional<std::size_t>>;
  { cw.evaluate(p, y) } -> std::same_as<FuzzyStatus>;
  w.complete(p, status, std::span<const typename W::scalar_type>(y));
};

namespace detail {

/// The least a GridWork offers: checks the Executor concept without a model.
struct GridWorkArchetype {
  using scalar_type = double;
  std::optional<std::size_t> next();
  FuzzyStatus evaluate(std::size_t p, std::vector<double>& y) const;
  void complete(std::size_t p, FuzzyStatus status, std::span<const double> y);
};
static_assert(GridWork<GridWorkArchetype>);

/// Evaluates and completes points from @p work until it has none left.
template <GridWork W>
void drain(W& work) {
  std::vector<typename W::scalar_type> y;
  while (const std::optional<std::size_t> p = work.next()) {
    const FuzzyStatus status = work.evaluate(*p, y);
    work.complete(*p, status, y);
  }
}

}  // namespace detail

/// Who evaluates the grid points of a transformation.
///
/// | expression          | type   | meaning                                                  |
/// |---------------------|--------|----------------------------------------------------------|
/// | `ce.holds_results()`| `bool` | this process receives the outcomes (calls `next`,        |
/// |                     |        | `complete`, reads and writes the checkpoint)             |
/// | `e.run(w)`          | —      | evaluates points of the @ref ampc::fuzzy::GridWork `w`   |
/// |                     |        | until `w.next()` has none; returns when every point      |
/// |                     |        | handed out is completed                                  |
///
/// Every process of a distributed executor calls the transformation with the same arguments;
/// those for which `holds_results()` is false only evaluate (their result has status
/// RemoteResult).
template <typename E>
concept Executor = requires(E& e, const E& ce, detail::GridWorkArchetype& w) {
  { ce.holds_results() } -> std::same_as<bool>;
  e.run(w);
};

/// Evaluates every point in the calling thread, in ascending order.
struct SerialExecutor {
  /// Always true: one process.
  [[nodiscard]] bool holds_results() const noexcept { return true; }
  /// Runs @p work to the end in this thread.
  template <GridWork W>
  void run(W& work) const {
    detail::drain(work);
  }
};

/// Evaluates the points on a pool of threads, the calling thread one of them; each takes the
/// next point when it finishes one (dynamic load balancing).
struct ThreadExecutor {
  /// Worker threads, the calling thread included; 0 means all hardware threads.
  unsigned threads = std::thread::hardware_concurrency();

  /// Always true: one process.
  [[nodiscard]] bool holds_results() const noexcept { return true; }

  /// Runs @p work to the end on the pool; if the system refuses to start a thread, on those
  /// that started.
  template <GridWork W>
  void run(W& work) const {
    const std::size_t workers =
        std::max<std::size_t>(threads != 0 ? threads : std::thread::hardware_concurrency(), 1);
    std::vector<std::jthread> helpers;
    helpers.reserve(workers - 1);
#if defined(__cpp_exceptions)
    try {
      for (std::size_t t = 1; t < workers; ++t)
        helpers.emplace_back([&work] { detail::drain(work); });
    } catch (const std::system_error&) {
      // Carry on with the threads that started.
    }
#else
    for (std::size_t t = 1; t < workers; ++t)
      helpers.emplace_back([&work] { detail::drain(work); });
#endif
    detail::drain(work);
  }  // the helpers join here
};

static_assert(Executor<SerialExecutor>);
static_assert(Executor<ThreadExecutor>);

}  // namespace ampc::fuzzy
