#pragma once
/// @file
/// Small dense kernels of the QP solver, written for the fixed sizes of MPC problems.

#include <ampc/core/types.hpp>

namespace ampc::detail {

/// \f$X = L^{-1}\f$ for a lower-triangular N×N @p L with non-zero diagonal (only its lower
/// triangle is read, e.g. `Cholesky::matrixL()`); X is lower triangular. Rows of X are
/// finished from the top down; each finished row is eliminated from the rows below it with
/// column updates that are contiguous in column-major storage and independent of each other, so
/// the N³/6 multiply-adds are not one serial chain of divisions (as solving the columns one
/// after another would be). @p inverse_diagonal holds \f$1/L_{ll}\f$
/// (`Cholesky::inverse_diagonal()`).
template <int N, typename Scalar>
void invert_lower_triangular(const Matrix<N, N, Scalar>& L,
                             const Vector<N, Scalar>& inverse_diagonal,
                             Matrix<N, N, Scalar>& X) noexcept {
  X.setIdentity();
  for (int l = 0; l < N; ++l) {
    const Scalar inverse_pivot = inverse_diagonal(l);
    for (int j = 0; j <= l; ++j) {
      const Scalar x = X(l, j) * inverse_pivot;
      X(l, j) = x;
      X.col(j).tail(N - 1 - l) -= x * L.col(l).tail(N - 1 - l);
    }
  }
}

/// \f$y = M v\f$ as a sum of scaled columns of the R×C column-major @p M. For the small fixed
/// sizes of MPC QPs this fully unrolled packet code is about twice as fast as Eigen's general
/// matrix–vector kernel, which is tuned for large dynamic sizes.
template <int R, int C, typename Scalar>
void multiply(const Matrix<R, C, Scalar>& M, const Vector<C, Scalar>& v,
              Vector<R, Scalar>& y) noexcept {
  y.setZero();
  for (int j = 0; j < C; ++j) y += v(j) * M.col(j);
}

/// \f$y = M^T v\f$ as dot products with the contiguous columns of the R×C @p M.
template <int R, int C, typename Scalar>
void multiply_transposed(const Matrix<R, C, Scalar>& M, const Vector<R, Scalar>& v,
                         Vector<C, Scalar>& y) noexcept {
  for (int j = 0; j < C; ++j) y(j) = M.col(j).dot(v);
}

}  // namespace ampc::detail
