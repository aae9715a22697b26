// The fixed-size Cholesky and LU factorizations against their defining identities
// (m = L Lᵀ, m x = b) on random matrices, and their failure on singular, indefinite and
// non-finite input.
#include <ampc/core/cholesky.hpp>
#include <ampc/core/lu.hpp>

#include <ampc_test_support.hpp>
#include <cholesky_checks.hpp>

#include <cmath>
#include <limits>
#include <random>

namespace core_decompositions_test {

namespace {

template <int N, typename Scalar>
ampc::Matrix<N, N, Scalar> random_matrix(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return ampc::Matrix<N, N, double>::NullaryExpr([&] { return normal(rng); })
      .template cast<Scalar>();
}

template <int N, typename Scalar>
void check_lu(std::mt19937& rng, Scalar tol) {
  const ampc::Matrix<N, N, Scalar> m = random_matrix<N, Scalar>(rng);
  const ampc::PartialPivotLu<N, Scalar> lu(m);
  REQUIRE(lu.ok());
  const ampc::Matrix<N, 2, Scalar> b = ampc::Matrix<N, 2, double>::Random().template cast<Scalar>();
  const ampc::Matrix<N, 2, Scalar> x = lu.solve(b);
  // Backward stable: the residual is small relative to ‖m‖‖x‖.
  CHECK((m * x - b).norm() <= tol * m.norm() * x.norm());
}

}  // namespace

TEST_CASE_TEMPLATE("Cholesky: L Lᵀ = m and m⁻¹b on random SPD matrices", Scalar, double, float) {
  ampc::test::check_cholesky_on_random_matrices<Scalar>();
}

TEST_CASE("Cholesky: indefinite, singular and non-finite matrices fail") {
  ampc::Matrix<2, 2> m;
  m << 1, 2, 2, 1;  // eigenvalues 3 and −1
  CHECK_FALSE(ampc::Cholesky<2>(m).ok());
  m << 1, 1, 1, 1;  // singular
  CHECK_FALSE(ampc::Cholesky<2>(m).ok());
  m << 1, 0, 0, std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(ampc::Cholesky<2>(m).ok());
  m << std::numeric_limits<double>::infinity(), 0, 0, 1;
  CHECK_FALSE(ampc::Cholesky<2>(m).ok());
  CHECK_FALSE(ampc::Cholesky<2>().ok());  // nothing factorized yet
  m << 4, 2, 2, 3;
  ampc::Cholesky<2> chol;
  CHECK(chol.compute(m));  // only the lower triangle is read
  m(0, 1) = 1e300;
  CHECK(chol.compute(m));
  m(0, 1) = std::numeric_limits<double>::quiet_NaN();  // the upper triangle is never used
  CHECK(chol.compute(m));
  CHECK(chol.matrixL().allFinite());
}

TEST_CASE("Cholesky: a non-finite or overflowing entry below the diagonal fails") {
  // The factorization has no finiteness pass over L: each entry of L enters a later pivot
  // squared, so a NaN, an Inf or an overflow anywhere below the diagonal must reach a pivot.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double bad : {nan, inf, -inf, 1e200}) {
    for (int i = 1; i < 4; ++i) {
      for (int j = 0; j < i; ++j) {
        ampc::Matrix<4, 4> m = 4 * ampc::Matrix<4, 4>::Identity();
        m(i, j) = bad;
        CAPTURE(bad);
        CAPTURE(i);
        CAPTURE(j);
        CHECK_FALSE(ampc::Cholesky<4>(m).ok());
      }
    }
  }
}

TEST_CASE("Cholesky: inverse_diagonal is 1 / diag(L)") {
  ampc::Matrix<3, 3> m;
  m << 4, 2, 0, 2, 5, 1, 0, 1, 3;
  const ampc::Cholesky<3> chol(m);
  REQUIRE(chol.ok());
  for (int i = 0; i < 3; ++i) {
    CHECK(chol.inverse_diagonal()(i) == doctest::Approx(1 / chol.matrixL()(i, i)).epsilon(1e-15));
  }
}

TEST_CASE("all_finite: NaN and ±Inf anywhere, huge finite entries, empty vectors") {
  ampc::Vector<70> v = ampc::Vector<70>::Constant(1e308);
  CHECK(ampc::all_finite(v));
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (const int i : {0, 33, 69}) {
      ampc::Vector<70> w = v;
      w(i) = bad;
      CHECK_FALSE(ampc::all_finite(w));
    }
  }
  CHECK(ampc::all_finite(ampc::Vector<0>()));
  CHECK(ampc::all_finite(ampc::Matrix<3, 2, float>::Constant(3e38f)));
}

TEST_CASE_TEMPLATE("PartialPivotLu: m x = b on random matrices", Scalar, double, float) {
  std::mt19937 rng(5u);
  const Scalar tol = Scalar(50) * std::numeric_limits<Scalar>::epsilon();
  for (int trial = 0; trial < 20; ++trial) {
    check_lu<1, Scalar>(rng, tol);
    check_lu<3, Scalar>(rng, tol);
    check_lu<12, Scalar>(rng, tol);
  }
}

TEST_CASE("PartialPivotLu: pivoting, singular and non-finite matrices") {
  ampc::Matrix<2, 2> m;
  m << 0, 1, 1, 0;  // needs a row exchange
  const ampc::PartialPivotLu<2> swap(m);
  REQUIRE(swap.ok());
  CHECK((swap.solve(ampc::Vector<2>(2.0, 3.0)) - ampc::Vector<2>(3.0, 2.0)).norm() == 0.0);
  m << 1, 2, 2, 4;
  CHECK_FALSE(ampc::PartialPivotLu<2>(m).ok());
  m << 1, 0, 0, std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(ampc::PartialPivotLu<2>(m).ok());
}

}  // namespace core_decompositions_test
