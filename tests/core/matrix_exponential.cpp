// matrix_exponential against closed forms (rotations, Jordan blocks, similarity transforms) at
// norms that select every Padé degree and the scaling branch, and the group identity
// e^{A} e^{-A} = I.
#include <ampc/core/lu.hpp>
#include <ampc/core/matrix_exponential.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace core_matrix_exponential_test {

namespace {

template <int N, typename Scalar>
double relative_error(const ampc::Matrix<N, N, Scalar>& value,
                      const ampc::Matrix<N, N, double>& reference) {
  return (value.template cast<double>() - reference).norm() / reference.norm();
}

}  // namespace

TEST_CASE_TEMPLATE("matrix_exponential: a rotation generator gives the rotation", Scalar, double,
                   float) {
  const double tolerance = std::is_same_v<Scalar, double> ? 1e-14 : 2e-6;
  // From below the smallest Padé bound to far above the largest (scaling and squaring).
  for (const double angle : {1e-4, 0.01, 0.2, 0.9, 2.0, 5.0, 12.0, 60.0}) {
    ampc::Matrix<2, 2, Scalar> generator;
    generator << Scalar(0), Scalar(-angle), Scalar(angle), Scalar(0);
    ampc::Matrix<2, 2, Scalar> result;
    REQUIRE(ampc::matrix_exponential(generator, result));
    ampc::Matrix<2, 2> rotation;
    const double a = double(Scalar(angle));
    rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    // Squarings amplify the round-off of the scaled exponential by about the angle.
    CHECK(relative_error(result, rotation) < tolerance * std::max(1.0, angle));
  }
}

TEST_CASE("matrix_exponential: a Jordan block gives the truncated series exactly") {
  // J = λI + N with N nilpotent (N⁴ = 0): e^{J} = e^{λ} (I + N + N²/2 + N³/6).
  for (const double lambda : {-3.0, 0.0, 0.5, 4.0}) {
    ampc::Matrix<4, 4> nilpotent = ampc::Matrix<4, 4>::Zero();
    nilpotent(0, 1) = nilpotent(1, 2) = nilpotent(2, 3) = 1.5;
    const ampc::Matrix<4, 4> jordan = lambda * ampc::Matrix<4, 4>::Identity() + nilpotent;
    const ampc::Matrix<4, 4> n2 = nilpotent * nilpotent;
    const ampc::Matrix<4, 4> expected =
        std::exp(lambda) *
        (ampc::Matrix<4, 4>::Identity() + nilpotent + n2 / 2.0 + n2 * nilpotent / 6.0);
    ampc::Matrix<4, 4> result;
    REQUIRE(ampc::matrix_exponential(jordan, result));
    CHECK(relative_error(result, expected) < 1e-14);
  }
}

TEST_CASE("matrix_exponential: a similarity transform of a diagonal matrix") {
  // A = S D S⁻¹ with a well-conditioned S: e^{A} = S e^{D} S⁻¹.
  ampc::Matrix<5, 5> S = ampc::Matrix<5, 5>::Identity();
  for (int i = 0; i < 5; ++i) {
    for (int j = i + 1; j < 5; ++j) S(i, j) = 0.3 / (1 + i + j);
  }
  const ampc::Matrix<5, 5> S_inverse =
      ampc::PartialPivotLu<5>(S).solve(ampc::Matrix<5, 5>(ampc::Matrix<5, 5>::Identity()));
  for (const double scale : {1e-3, 0.1, 1.0, 3.0, 10.0}) {
    ampc::Vector<5> eigenvalues;
    eigenvalues << -2.0, -0.5, 0.0, 0.7, 1.3;
    eigenvalues *= scale;
    const ampc::Matrix<5, 5> A = S * eigenvalues.asDiagonal() * S_inverse;
    const ampc::Matrix<5, 5> expected =
        S * eigenvalues.array().exp().matrix().asDiagonal() * S_inverse;
    ampc::Matrix<5, 5> result;
    REQUIRE(ampc::matrix_exponential(A, result));
    CHECK(relative_error(result, expected) < 1e-13 * std::max(1.0, scale));
  }
}

TEST_CASE("matrix_exponential: e^{A} e^{-A} = I for a dense matrix at several norms") {
  ampc::Matrix<6, 6> base;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) base(i, j) = std::sin(1.0 + 3.0 * i + 7.0 * j);
  }
  for (const double scale : {1e-5, 0.05, 0.5, 1.5, 4.0, 8.0}) {
    const ampc::Matrix<6, 6> A = scale * base;
    ampc::Matrix<6, 6> forward;
    ampc::Matrix<6, 6> backward;
    REQUIRE(ampc::matrix_exponential(A, forward));
    REQUIRE(ampc::matrix_exponential(ampc::Matrix<6, 6>(-A), backward));
    const double error = (forward * backward - ampc::Matrix<6, 6>::Identity()).norm();
    // The product's round-off grows with the condition of e^{A}.
    CHECK(error < 1e-14 * forward.norm() * backward.norm());
  }
}

TEST_CASE("matrix_exponential: NaN, Inf and overflow are reported") {
  ampc::Matrix<2, 2> result;
  ampc::Matrix<2, 2> A = ampc::Matrix<2, 2>::Zero();
  A(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(ampc::matrix_exponential(A, result));
  A(0, 1) = std::numeric_limits<double>::infinity();
  CHECK_FALSE(ampc::matrix_exponential(A, result));
  A.setZero();
  A(0, 0) = 1e4;  // e^{10000} overflows
  CHECK_FALSE(ampc::matrix_exponential(A, result));
  REQUIRE(ampc::matrix_exponential(ampc::Matrix<2, 2>(ampc::Matrix<2, 2>::Zero()), result));
  CHECK(result == ampc::Matrix<2, 2>::Identity());
}

}  // namespace core_matrix_exponential_test
