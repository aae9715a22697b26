#pragma once
/// @file
/// Setup-time checks of matrix properties shared by the estimators and controllers.
/// Definiteness is decided by Cholesky factorizations of shifted matrices, not by
/// eigendecompositions: as reliable for a yes/no answer, and far cheaper to compile and run.

#include <ampc/core/cholesky.hpp>

#include <Eigen/Core>

#include <limits>

namespace ampc {

/// True when @p m is finite and symmetric to round-off:
/// \f$\max_{ij} |m_{ij} - m_{ji}| \le \mathrm{relative\_tolerance} \cdot \max_{ij} |m_{ij}|\f$.
/// @param m                 square matrix
/// @param relative_tolerance tolerance relative to the largest entry (e.g. 100·ε)
template <typename Derived>
[[nodiscard]] bool is_symmetric(const Eigen::MatrixBase<Derived>& m,
                                typename Derived::Scalar relative_tolerance) noexcept {
  if (m.rows() != m.cols() || !all_finite(m)) return false;
  const auto scale = m.cwiseAbs().maxCoeff();
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= relative_tolerance * scale;
}

namespace detail {

/// Whether the symmetric @p m shifted by \f$\delta I\f$ has a Cholesky factor.
template <typename Derived>
[[nodiscard]] bool has_cholesky_factor(const Eigen::MatrixBase<Derived>& m,
                                       typename Derived::Scalar delta) noexcept {
  constexpr int N = Derived::RowsAtCompileTime;
  static_assert(N > 0 && N == Derived::ColsAtCompileTime, "a fixed-size square matrix");
  using Square = Matrix<N, N, typename Derived::Scalar>;
  return Cholesky<N, typename Derived::Scalar>(Square(m + delta * Square::Identity())).ok();
}

}  // namespace detail

/// True when @p m is symmetric (@ref is_symmetric with @p relative_tolerance) and positive
/// semidefinite to round-off: \f$\lambda_{\min}(m) > -\delta\f$ with
/// \f$\delta = \mathrm{relative\_tolerance}\cdot\max_{ij}|m_{ij}|\f$ plus the smallest normal
/// number (so that m = 0 passes).
template <typename Derived>
[[nodiscard]] bool is_positive_semidefinite(const Eigen::MatrixBase<Derived>& m,
                                            typename Derived::Scalar relative_tolerance) noexcept {
  using Scalar = typename Derived::Scalar;
  if (!is_symmetric(m, relative_tolerance)) return false;
  const Scalar delta =
      relative_tolerance * m.cwiseAbs().maxCoeff() + std::numeric_limits<Scalar>::min();
  return detail::has_cholesky_factor(m, delta);
}

/// True when @p m is symmetric (@ref is_symmetric with @p relative_tolerance) and positive
/// definite beyond round-off: \f$\lambda_{\min}(m) > \mathrm{relative\_tolerance}\cdot
/// \max_{ij}|m_{ij}|\f$.
template <typename Derived>
[[nodiscard]] bool is_positive_definite(const Eigen::MatrixBase<Derived>& m,
                                        typename Derived::Scalar relative_tolerance) noexcept {
  if (!is_symmetric(m, relative_tolerance)) return false;
  return detail::has_cholesky_factor(m, -relative_tolerance * m.cwiseAbs().maxCoeff());
}

}  // namespace ampc
