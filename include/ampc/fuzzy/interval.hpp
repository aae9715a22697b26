#pragma once
/// @file
/// Closed real interval, the building block of α-cuts.

#include <algorithm>

namespace ampc::fuzzy {

/// Closed interval \f$[\mathrm{lower}, \mathrm{upper}]\f$. A valid interval has
/// lower ≤ upper; a degenerate one (lower == upper) is a crisp value.
template <typename Scalar = double>
struct Interval {
  Scalar lower{};  ///< lower end point (inclusive)
  Scalar upper{};  ///< upper end point (inclusive)

  /// upper − lower.
  [[nodiscard]] constexpr Scalar width() const noexcept { return upper - lower; }
  /// (lower + upper) / 2.
  [[nodiscard]] constexpr Scalar midpoint() const noexcept {
    return lower + (upper - lower) / Scalar(2);
  }
  /// lower ≤ x ≤ upper (false for NaN).
  [[nodiscard]] constexpr bool contains(Scalar x) const noexcept {
    return lower <= x && x <= upper;
  }
  /// True when @p inner lies inside this interval.
  [[nodiscard]] constexpr bool contains(const Interval& inner) const noexcept {
    return lower <= inner.lower && inner.upper <= upper;
  }
  /// Equal end points (memberwise comparison).
  friend constexpr bool operator==(const Interval&, const Interval&) = default;
};

/// Smallest interval holding both arguments.
template <typename Scalar>
[[nodiscard]] constexpr Interval<Scalar> hull(const Interval<Scalar>& a,
                                              const Interval<Scalar>& b) noexcept {
  return {std::min(a.lower, b.lower), std::max(a.upper, b.upper)};
}

}  // namespace ampc::fuzzy
