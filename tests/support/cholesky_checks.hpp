#pragma once
// Cholesky checks shared by the core suite and the scalar-kernel suite (the same checks with
// Eigen's vectorization off, where ampc::Cholesky takes its scalar-target branch).
#include <ampc/core/cholesky.hpp>

#include <doctest/doctest.h>

#include <limits>
#include <random>

namespace ampc::test {

/// m = L Lᵀ, L lower triangular with a positive diagonal, and the three solves, on one random
/// SPD N×N matrix.
template <int N, typename Scalar>
void check_cholesky(std::mt19937& rng, Scalar tol) {
  std::normal_distribution<double> normal;
  const Matrix<N, N, Scalar> a =
      Matrix<N, N, double>::NullaryExpr([&] { return normal(rng); }).template cast<Scalar>();
  const Matrix<N, N, Scalar> m = a * a.transpose() + Scalar(0.1) * Matrix<N, N, Scalar>::Identity();
  const Cholesky<N, Scalar> chol(m);
  REQUIRE(chol.ok());
  const Matrix<N, N, Scalar>& l = chol.matrixL();
  CHECK(l.template triangularView<Eigen::StrictlyUpper>().toDenseMatrix().isZero(0));
  CHECK((l.diagonal().array() > Scalar(0)).all());
  CHECK((l * l.transpose() - m).norm() <= tol * m.norm());
  const Matrix<N, 3, Scalar> b = Matrix<N, 3, double>::Random().template cast<Scalar>();
  CHECK((m * chol.solve(b) - b).norm() <= Scalar(100) * tol * b.norm());
  CHECK((l * chol.solve_lower(b) - b).norm() <= tol * b.norm() * Scalar(10));
  CHECK((l.transpose() * chol.solve_upper(b) - b).norm() <= tol * b.norm() * Scalar(10));
}

/// check_cholesky on 20 random matrices each of size 1, 4 and 20.
template <typename Scalar>
void check_cholesky_on_random_matrices() {
  std::mt19937 rng(3u);
  const Scalar tol = Scalar(50) * std::numeric_limits<Scalar>::epsilon();
  for (int trial = 0; trial < 20; ++trial) {
    check_cholesky<1, Scalar>(rng, tol);
    check_cholesky<4, Scalar>(rng, tol);
    check_cholesky<20, Scalar>(rng, tol);
  }
}

}  // namespace ampc::test
