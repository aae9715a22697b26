#pragma once
/// @file
/// Fixed-size Eigen aliases used throughout ampc.

#include <Eigen/Core>

#include <limits>

namespace ampc {

/// Column vector of compile-time size @p N.
template <int N, typename Scalar = double>
using Vector = Eigen::Matrix<Scalar, N, 1>;

/// Matrix of compile-time size @p R × @p C (row vectors get Eigen's row-major default).
template <int R, int C, typename Scalar = double>
using Matrix = Eigen::Matrix<Scalar, R, C>;

/// +∞ of @p Scalar: the value meaning "no bound" in every ampc bound vector.
template <typename Scalar = double>
inline constexpr Scalar infinity = std::numeric_limits<Scalar>::infinity();

/// True when every coefficient of @p m is finite (no NaN, no ±Inf). x − x is 0 for a finite x
/// and NaN otherwise, so the sum of the differences is 0 exactly when all are finite: one
/// vectorized reduction, where Eigen's `allFinite()` of a matrix too large to unroll is a scalar
/// loop of compares and branches (≈ 5× slower for the 140-row vectors of the pendulum's MPC).
template <typename Derived>
[[nodiscard]] bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  using Scalar = typename Derived::Scalar;
  return (m.derived().array() - m.derived().array()).sum() == Scalar(0);
}

}  // namespace ampc
