#pragma once
// Shared helpers for the doctest suites: tolerances per scalar type, and whether the build runs
// under AddressSanitizer.

#include <doctest/doctest.h>

#include <type_traits>

namespace ampc::test {

/// True under AddressSanitizer (GCC defines __SANITIZE_ADDRESS__; clang only answers
/// __has_feature): the randomized suites run a fraction of their problems there, since the
/// sanitizers look for memory and UB errors, which a few hundred problems exercise as well.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool sanitized_build = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool sanitized_build = true;
#else
inline constexpr bool sanitized_build = false;
#endif
#else
inline constexpr bool sanitized_build = false;
#endif

/// Tolerance for comparisons that should hold to round-off: 1e-12 in double, 1e-4 in float.
template <typename Scalar>
constexpr Scalar tight_tolerance() {
  if constexpr (std::is_same_v<Scalar, float>) {
    return Scalar(1e-4);
  } else {
    return Scalar(1e-12);
  }
}

}  // namespace ampc::test
