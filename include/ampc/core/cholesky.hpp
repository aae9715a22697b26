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
    ok_ = false;
    if constexpr (simd) {
      // Left-looking on whole fixed-size columns: column j is m(:, j) − Σ_{k<j} L(j, k) L(:, k)
      // (rows above j discarded), summed in two independent accumulators so that the
      // multiply-adds are not one dependent chain. Fully unrolled packets beat runtime-length
      // segments (≈ 1.5× at N = 20 with AVX-512) for 3× the multiply-adds of the triangle.
      for (int j = 0; j < N; ++j) {
        Vector<N, Scalar> even = m.col(j);
        Vector<N, Scalar> odd = Vector<N, Scalar>::Zero();
        int k = 0;
        for (; k + 1 < j; k += 2) {
          even -= l_(j, k) * l_.col(k);
          odd -= l_(j, k + 1) * l_.col(k + 1);
        }
        if (k < j) even -= l_(j, k) * l_.col(k);
        even += odd;
        const Scalar diagonal = pivot_root(j, even(j));
        if (!(diagonal > Scalar(0))) return false;
        l_.col(j) = even * inverse_diagonal_(j);
        l_.col(j).head(j).setZero();
        l_(j, j) = diagonal;
      }
    } else {
      // Scalar targets (a Cortex-M FPU): left-looking on the column segments below the
      // diagonal, the N³/6 multiply-adds of the triangle: column j is
      // m(j:, j) − Σ_{k<j} L(j, k) L(j:, k).
      for (int j = 0; j < N; ++j) {
        auto column = l_.col(j).tail(N - j);
        column = m.col(j).tail(N - j);
        for (int k = 0; k < j; ++k) column -= l_(j, k) * l_.col(k).tail(N - j);
        const Scalar diagonal = pivot_root(j, column(0));
        if (!(diagonal > Scalar(0))) return false;
        column *= inverse_diagonal_(j);
        column(0) = diagonal;
        l_.col(j).head(j).setZero();
      }
    }
    ok_ = true;
    return ok_;
  }

  /// Whether the last compute() succeeded.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  /// The lower-triangular factor L (upper triangle zero).
  [[nodiscard]] const MatrixType& matrixL() const noexcept { return l_; }
  /// \f$1 / L_{ii}\f$: the substitutions multiply by it instead of dividing (a division is
  /// ~4× the latency of a multiply, and the substitutions are serial chains of them).
  [[nodiscard]] const Vector<N, Scalar>& inverse_diagonal() const noexcept {
    return inverse_diagonal_;
  }

  /// \f$L^{-1} b\f$ (forward substitution), for each of the C columns of @p b.
  template <int C>
  [[nodiscard]] Matrix<N, C, Scalar> solve_lower(const Matrix<N, C, Scalar>& b) const noexcept {
    Matrix<N, C, Scalar> x = b;
    for (int c = 0; c < C; ++c) {
      // Column-oriented: each finished entry is eliminated from the rest of the column with a
      // contiguous segment of L.
      for (int i = 0; i < N; ++i) {
        const Scalar value = x(i, c) * inverse_diagonal_(i);
        x(i, c) = value;
        x.col(c).tail(N - 1 - i) -= value * l_.col(i).tail(N - 1 - i);
      }
    }
    return x;
  }

  /// \f$L^{-T} b\f$ (back substitution), for each of the C columns of @p b.
  template <int C>
  [[nodiscard]] Matrix<N, C, Scalar> solve_upper(const Matrix<N, C, Scalar>& b) const noexcept {
    Matrix<N, C, Scalar> x = b;
    for (int c = 0; c < C; ++c) {
      // Row i of Lᵀ is the contiguous column i of L below the diagonal.
      for (int i = N - 1; i >= 0; --i) {
        const Scalar value = x(i, c) - l_.col(i).tail(N - 1 - i).dot(x.col(c).tail(N - 1 - i));
        x(i, c) = value * inverse_diagonal_(i);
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
  /// √pivot, and 1/√pivot stored for column j; 0 when the pivot is not positive and finite.
  /// Every entry of L enters a later pivot squared, so a NaN or an overflow anywhere in the
  /// factor surfaces here: no separate finiteness pass over L is needed.
  Scalar pivot_root(int j, Scalar pivot) noexcept {
    if (!(pivot > Scalar(0)) || !std::isfinite(pivot)) return Scalar(0);
    const Scalar diagonal = std::sqrt(pivot);
    inverse_diagonal_(j) = Scalar(1) / diagonal;
    return diagonal;
  }

  // Whether Eigen vectorizes Scalar on this target (SSE/AVX/NEON; not a Cortex-M4).
  static constexpr bool simd = Eigen::internal::packet_traits<Scalar>::Vectorizable;

  MatrixType l_ = MatrixType::Zero();
  Vector<N, Scalar> inverse_diagonal_ = Vector<N, Scalar>::Ones();
  bool ok_ = false;
};

}  // namespace ampc
