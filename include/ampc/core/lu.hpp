#pragma once
/// @file
/// LU factorization with partial pivoting, \f$P m = L U\f$, of a small fixed-size square matrix,
/// for setup-time linear solves with a non-symmetric matrix (the Riccati doubling iteration).
/// Unblocked loops for the same reason as @ref ampc::Cholesky (Eigen's blocked LU instantiates
/// its general matrix-product kernels for every size, which dominates compile times).

#include <ampc/core/types.hpp>

#include <array>
#include <cmath>
#include <utility>

namespace ampc {

/// \f$P m = L U\f$ (Doolittle, row pivoting on the largest magnitude in the column).
/// @tparam N size (≥ 1), @tparam Scalar double or float
template <int N, typename Scalar = double>
class PartialPivotLu {
  static_assert(N >= 1, "PartialPivotLu: the matrix needs at least one row");

 public:
  using MatrixType = Matrix<N, N, Scalar>;  ///< the N×N matrix m

  /// Factorizes @p m (see compute()).
  explicit PartialPivotLu(const MatrixType& m) noexcept { compute(m); }

  /// Factorizes @p m. Fails (ok() false) when a pivot is exactly zero or not finite: m is
  /// singular or holds NaN/Inf.
  /// @return ok()
  bool compute(const MatrixType& m) noexcept {
    lu_ = m;
    ok_ = false;
    for (int i = 0; i < N; ++i) row_of_[i] = i;
    for (int k = 0; k < N; ++k) {
      int pivot_row = k;
      for (int i = k + 1; i < N; ++i) {
        if (std::abs(lu_(i, k)) > std::abs(lu_(pivot_row, k))) pivot_row = i;
      }
      const Scalar pivot = lu_(pivot_row, k);
      if (!(pivot != Scalar(0)) || !std::isfinite(pivot)) return false;
      if (pivot_row != k) {
        lu_.row(k).swap(lu_.row(pivot_row));
        std::swap(row_of_[k], row_of_[pivot_row]);
      }
      for (int i = k + 1; i < N; ++i) {
        const Scalar factor = lu_(i, k) / pivot;
        lu_(i, k) = factor;
        for (int j = k + 1; j < N; ++j) lu_(i, j) -= factor * lu_(k, j);
      }
    }
    ok_ = lu_.allFinite();
    return ok_;
  }

  /// Whether the last compute() succeeded.
  [[nodiscard]] bool ok() const noexcept { return ok_; }

  /// \f$m^{-1} b\f$ for each of the C columns of @p b (forward, then back substitution).
  template <int C>
  [[nodiscard]] Matrix<N, C, Scalar> solve(const Matrix<N, C, Scalar>& b) const noexcept {
    Matrix<N, C, Scalar> x;
    for (int i = 0; i < N; ++i) x.row(i) = b.row(row_of_[i]);
    for (int c = 0; c < C; ++c) {
      for (int i = 0; i < N; ++i) {
        for (int k = 0; k < i; ++k) x(i, c) -= lu_(i, k) * x(k, c);
      }
      for (int i = N - 1; i >= 0; --i) {
        for (int k = i + 1; k < N; ++k) x(i, c) -= lu_(i, k) * x(k, c);
        x(i, c) /= lu_(i, i);
      }
    }
    return x;
  }

 private:
  MatrixType lu_;
  std::array<int, N> row_of_{};  // row i of P m is row row_of_[i] of m
  bool ok_ = false;
};

}  // namespace ampc
