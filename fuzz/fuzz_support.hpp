#pragma once
// Contract checks shared by the fuzz targets: an abort-on-failure `require`, and a heap
// allocation counter fed by the sanitizer allocator's malloc/free hooks (the count and its scope
// are the tests', tests/support/allocation_scope.hpp). The hooks see every allocation of the
// process (operator new and Eigen's std::malloc alike), which a replacement operator new alone
// would miss. The count is per thread: libFuzzer's own threads (the RSS monitor wakes every
// second and allocates) must not be blamed on the code under test.

#include <ampc/core/numeric_domain.hpp>

#include <allocation_scope.hpp>

#include <sanitizer/allocator_interface.h>
#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace ampc::fuzz {

/// Counts the heap allocations the calling thread makes while it is alive (the hooks below feed
/// its count).
using test::AllocationScope;

namespace detail {
inline void count_malloc(const volatile void*, std::size_t) {
  ++test::heap_allocations;
}
inline void ignore_free(const volatile void*) {}
// Installed before LLVMFuzzerTestOneInput first runs (static initialization of the target).
inline const int hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(count_malloc, ignore_free);
}  // namespace detail

/// Aborts (a libFuzzer crash with the input saved) when a contract clause fails.
inline void require(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "contract violated: %s\n", what);
  std::abort();
}

/// True when @p name is a real enumerator name (every to_string returns "Unknown" otherwise).
[[nodiscard]] inline bool is_named(const char* name) noexcept {
  return name != nullptr && std::strcmp(name, "Unknown") != 0;
}

/// True when @p x is finite, nonzero and outside the library's documented numeric domain: the
/// harnesses' own scalar test, independent of the library's vectorized one.
[[nodiscard]] inline bool outside_domain(double x) noexcept {
  const double magnitude = std::abs(x);
  return std::isfinite(x) && x != 0.0 &&
         (magnitude > NumericDomain<double>::max_magnitude ||
          magnitude < NumericDomain<double>::min_magnitude);
}

/// True when some coefficient of @p m is outside the domain (see the scalar overload).
template <typename Derived>
[[nodiscard]] bool outside_domain(const Eigen::DenseBase<Derived>& m) noexcept {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (outside_domain(double(m.derived().coeff(i, j)))) return true;
    }
  }
  return false;
}

/// True when any argument (scalars or Eigen objects) holds a value outside the domain.
template <typename... Values>
[[nodiscard]] bool any_outside_domain(const Values&... values) noexcept {
  return (outside_domain(values) || ...);
}

}  // namespace ampc::fuzz
