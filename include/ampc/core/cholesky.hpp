#pragma once
/// @file
/// Cholesky factorization \f$m = L L^T\f$ of a small fixed-size symmetric positive definite
/// matrix, with the triangular solves the filters and the QP solver need.
///
/// Why not Eigen::LLT: for fixed sizes Eigen's LLT and triangular solves go through its
/// blocked algorithms and general matrix-product kernels, which cost about a second of compile
/// time per size and scalar (dominating the build of every estimator and controller). The
/// unblocked loops here do the same N³/6 multiply-adds, are as fast for the sizes of this
/// library (N ≲ 50), allocate nothing and never throw.

#include <ampc/core/types.hpp>

#include <cmath>

namespace ampc {

/// \f$m = L L^T\f$ by the column-by-column (Cholesky–Crout) algorithm; only the lower
/// triangle of m is read.
/// @tparam N size (≥ 1), @tparam Scalar double or float
template <int N, typename Scalar = double>
class Cholesky {
  static_assert(N >= 1, "Cholesky: the matrix needs at least one row");

 public:
  using MatrixType = Matrix<N, N, Scalar>;  ///< the N×N matrix m (and the factor L)

  /// No factor yet (ok() is false).
  Cholesky() noexcept = default;
  /// Factorizes @p m (see compute()).
  explicit Cholesky(const MatrixType& m) noexcept { compute(m); }

  /// Factorizes @p m. Fails (ok() false, L undefined) when a pivot is not positive or not
  /// finite: m is not positive definite to working precision, or holds NaN/Inf.
  /// @return ok()
  bool compute(const MatrixType& m) noexcept {
    l_.setZero();
    ok_ = false;
    for (int j = 0; j < N; ++j) {
      Scalar pivot = m(j, j);
      for (int k = 0; k < j; ++k) pivot -= l_(j, k) * l_(j, k);
      if (!(pivot > Scalar(0)) || !std::isfinite(pivot)) return false;
      const Scalar diagonal = std::sqrt(pivot);
      l_(j, j) = diagonal;
      for (int i = j + 1; i < N; ++i) {
        Scalar value = m(i, j);
        for (int k = 0; k < j; ++k) value -= l_(i, k) * l_(j, k);
        l_(i, j) = value / diagonal;
      }
    }
    ok_ = l_.allFinite();
    return ok_;
  }

  /// Whether the last compute() succeeded.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  /// The lower-triangular factor L (upper triangle zero).
  [[nodiscard]] const MatrixType& matrixL() const noexcept { return l_; }

  /// \f$L^{-1} b\f$ (forward substitution), for each of the C columns of @p b.
  template <int C>
  [[nodiscard]] Matrix<N, C, Scalar> solve_lower(const Matrix<N, C, Scalar>& b) const noexcept {
    Matrix<N, C, Scalar> x = b;
    for (int c = 0; c < C; ++c) {
      for (int i = 0; i < N; ++i) {
        Scalar value = x(i, c);
        for (int k = 0; k < i; ++k) value -= l_(i, k) * x(k, c);
        x(i, c) = value / l_(i, i);
      }
    }
    return x;
  }

  /// \f$L^{-T} b\f$ (back substitution), for each of the C columns of @p b.
  template <int C>
  [[nodiscard]] Matrix<N, C, Scalar> solve_upper(const Matrix<N, C, Scalar>& b) const noexcept {
    Matrix<N, C, Scalar> x = b;
    for (int c = 0; c < C; ++c) {
      for (int i = N - 1; i >= 0; --i) {
        Scalar value = x(i, c);
        for (int k = i + 1; k < N; ++k) value -= l_(k, i) * x(k, c);
        x(i, c) = value / l_(i, i);
      }
    }
    return x;
  }

  /// \f$m^{-1} b = L^{-T} L^{-1} b\f$.
  template <int C>
  [[nodiscard]] Matrix<N, C, Scalar> solve(const Matrix<N, C, Scalar>& b) const noexcept {
    return solve_upper<C>(solve_lower<C>(b));
  }

 private:
  MatrixType l_ = MatrixType::Zero();
  bool ok_ = false;
};

}  // namespace ampc
