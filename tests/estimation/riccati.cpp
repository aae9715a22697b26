#include "estimation_test_support.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <complex>

namespace estimation_riccati_test {

using ampc::EstimationStatus;

namespace {

// Filter-form DARE residual  A P Aᵀ − A P Cᵀ (C P Cᵀ + R)⁻¹ C P Aᵀ + Q − P.
template <int N, int M>
ampc::Matrix<N, N> filter_residual(const ampc::Matrix<N, N>& a, const ampc::Matrix<M, N>& c,
                                   const ampc::Matrix<N, N>& q, const ampc::Matrix<M, M>& r,
                                   const ampc::Matrix<N, N>& p) {
  const ampc::Matrix<M, M> s = c * p * c.transpose() + r;
  return a * p * a.transpose() - a * p * c.transpose() * s.inverse() * c * p * a.transpose() + q -
         p;
}

// Control-form DARE by the eigenvectors of the symplectic matrix (Laub 1979, Pappas et al.
// 1980): with G = B R⁻¹ Bᵀ and A invertible,
//   Z = [[A + G A⁻ᵀ Q, −G A⁻ᵀ], [−A⁻ᵀ Q, A⁻ᵀ]],
// and the stabilizing X = U₂ U₁⁻¹ where [U₁; U₂] spans the eigenvectors of |λ| < 1.
// The reference works in dynamic-size matrices: one EigenSolver instance for every N (each
// fixed-size one, e.g. 8×8, costs GCC about six seconds of compile time).
template <int N, int M>
ampc::Matrix<N, N> symplectic_solution(const ampc::Matrix<N, N>& a, const ampc::Matrix<N, M>& b,
                                       const ampc::Matrix<N, N>& q, const ampc::Matrix<M, M>& r) {
  const Eigen::MatrixXd a_inv_t = Eigen::MatrixXd(a).inverse().transpose();
  const Eigen::MatrixXd g = b * Eigen::MatrixXd(r).inverse() * b.transpose();
  Eigen::MatrixXd z(2 * N, 2 * N);
  z << a + g * a_inv_t * q, -g * a_inv_t, -a_inv_t * q, a_inv_t;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(z);
  REQUIRE(eig.info() == Eigen::Success);
  Eigen::MatrixXcd stable(2 * N, N);
  int found = 0;
  for (int i = 0; i < 2 * N; ++i) {
    if (std::abs(eig.eigenvalues()(i)) < 1.0) {
      REQUIRE(found < N);
      stable.col(found++) = eig.eigenvectors().col(i);
    }
  }
  REQUIRE(found == N);
  const Eigen::MatrixXcd x = stable.bottomRows(N) * stable.topRows(N).inverse();
  CHECK(x.imag().norm() <= 1e-10 * x.real().norm());
  return x.real();
}

ampc::Matrix<1, 1> scalar(double value) {
  return ampc::Matrix<1, 1>::Constant(value);
}

}  // namespace

TEST_CASE_TEMPLATE("solve_dare: random walk with Q = R = 1 gives the golden ratio", Scalar, double,
                   float) {
  // P = P − P²/(P + 1) + 1  ⇔  P² − P − 1 = 0  ⇒  P = φ, and the filter gain K = P/(P + 1) = 1/φ.
  const ampc::Matrix<1, 1, Scalar> one = ampc::Matrix<1, 1, Scalar>::Identity();
  const auto dare = ampc::solve_dare(one, one, one, one);
  REQUIRE(dare.status == EstimationStatus::Success);
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const double tol = std::is_same_v<Scalar, float> ? 1e-6 : 1e-15;
  CHECK(static_cast<double>(dare.X(0, 0)) == doctest::Approx(phi).epsilon(tol));
  CHECK(dare.iterations <= 10);

  ampc::DiscreteStateSpace<1, 1, 1, Scalar> walk;
  walk.A << Scalar(1);
  walk.C << Scalar(1);
  ampc::KalmanFilter<1, 1, 1, Scalar> kf;
  REQUIRE(kf.configure(walk, one, one) == EstimationStatus::Success);
  REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
  CHECK(static_cast<double>(kf.steady_state_gain()(0, 0)) == doctest::Approx(phi - 1).epsilon(tol));
  CHECK(static_cast<double>(kf.steady_state_covariance()(0, 0)) ==
        doctest::Approx(phi).epsilon(tol));
}

TEST_CASE("solve_dare: scalar closed form, stable and unstable") {
  // Filter DARE in 1-D: c²p² + (r(1 − a²) − q c²) p − q r = 0, positive root.
  for (const double a : {0.5, 0.95, 1.0, 1.5, -2.0}) {
    for (const double q : {0.01, 1.0}) {
      const double c = 0.7, r = 0.3;
      const double bq = r * (1 - a * a) - q * c * c;
      const double p = (-bq + std::sqrt(bq * bq + 4 * c * c * q * r)) / (2 * c * c);
      const auto dare = ampc::solve_dare(scalar(a), scalar(c), scalar(q), scalar(r));
      CAPTURE(a);
      CAPTURE(q);
      REQUIRE(dare.status == EstimationStatus::Success);
      CHECK(dare.X(0, 0) == doctest::Approx(p).epsilon(1e-13));
    }
  }
}

TEST_CASE("solve_dare: 2x2 case equals the symplectic eigenvector solution") {
  ampc::Matrix<2, 2> a;
  a << 1.1, 0.3, -0.2, 0.8;  // one unstable eigenvalue
  ampc::Matrix<2, 1> b(0.0, 1.0);
  ampc::Matrix<2, 2> q;
  q << 2.0, 0.5, 0.5, 1.0;
  const ampc::Matrix<1, 1> r = scalar(0.4);
  const auto dare = ampc::solve_dare(a, b, q, r);
  REQUIRE(dare.status == EstimationStatus::Success);
  const ampc::Matrix<2, 2> expected = symplectic_solution(a, b, q, r);
  CHECK((dare.X - expected).norm() <= 1e-10 * expected.norm());
  // Also as a filter problem (dual pair): A → Aᵀ, B → Cᵀ.
  const ampc::Matrix<1, 2> c(1.0, 0.5);
  const auto filter = ampc::solve_dare<2, 1, double>(a.transpose(), c.transpose(), q, r);
  REQUIRE(filter.status == EstimationStatus::Success);
  const ampc::Matrix<2, 2> expected_filter =
      symplectic_solution<2, 1>(a.transpose(), c.transpose(), q, r);
  CHECK((filter.X - expected_filter).norm() <= 1e-10 * expected_filter.norm());
  CHECK(filter_residual<2, 1>(a, c, q, r, filter.X).norm() <= 1e-12 * filter.X.norm());
}

TEST_CASE("solve_dare: the 4-state test plant satisfies the filter equation") {
  const auto sys = ampc::test::oscillator_pair();
  ampc::Matrix<4, 4> q = 1e-3 * ampc::Matrix<4, 4>::Identity();
  q(0, 1) = q(1, 0) = 2e-4;
  const ampc::Matrix<2, 2> r = 1e-4 * ampc::Matrix<2, 2>::Identity();
  const auto dare = ampc::solve_dare<4, 2, double>(sys.A.transpose(), sys.C.transpose(), q, r);
  REQUIRE(dare.status == EstimationStatus::Success);
  CHECK(filter_residual<4, 2>(sys.A, sys.C, q, r, dare.X).norm() <= 1e-12 * dare.X.norm());
  const ampc::Matrix<4, 4> expected =
      symplectic_solution<4, 2>(sys.A.transpose(), sys.C.transpose(), q, r);
  CHECK((dare.X - expected).norm() <= 1e-9 * expected.norm());
}

TEST_CASE("solve_dare: invalid and unsolvable problems are reported") {
  const ampc::Matrix<1, 1> one = ampc::Matrix<1, 1>::Identity();
  const ampc::Matrix<1, 1> zero = ampc::Matrix<1, 1>::Zero();
  CHECK(ampc::solve_dare(one, one, scalar(-1.0), one).status ==
        EstimationStatus::InvalidCovariance);
  CHECK(ampc::solve_dare(one, one, one, zero).status == EstimationStatus::InvalidCovariance);
  CHECK(ampc::solve_dare(scalar(std::nan("")), one, one, one).status ==
        EstimationStatus::InvalidModel);
  // Unstable and not stabilizable (B = 0): H grows without bound.
  CHECK(ampc::solve_dare(scalar(2.0), zero, one, one).status == EstimationStatus::NotConverged);
  // Q = 0 with an unstable A: the doubling converges to the non-stabilizing X = 0, rejected.
  const auto degenerate = ampc::solve_dare(scalar(2.0), one, zero, one);
  CHECK(degenerate.status == EstimationStatus::NotConverged);
  CHECK(degenerate.X.allFinite());
}

TEST_CASE("is_schur_stable agrees with the eigenvalues (rotations, Jordan blocks, overflow)") {
  // A rotation by 0.3 rad scaled by r has both eigenvalues on the circle of radius r.
  const auto rotation = [](double r) {
    ampc::Matrix<2, 2> m;
    m << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
    return (r * m).eval();
  };
  CHECK(ampc::detail::is_schur_stable<2, double>(rotation(0.5)));
  CHECK(ampc::detail::is_schur_stable<2, double>(rotation(0.999)));
  CHECK(ampc::detail::is_schur_stable<2, double>(rotation(1.0 - 1e-9)));
  CHECK_FALSE(ampc::detail::is_schur_stable<2, double>(rotation(1.0)));
  CHECK_FALSE(ampc::detail::is_schur_stable<2, double>(rotation(1.001)));
  // Non-normal: ‖m^k‖ grows to ~1e3 before it decays; the eigenvalues (0.9) decide.
  ampc::Matrix<2, 2> jordan;
  jordan << 0.9, 100.0, 0.0, 0.9;
  CHECK(ampc::detail::is_schur_stable<2, double>(jordan));
  jordan(0, 0) = 1.0;  // a defective eigenvalue on the circle: powers grow linearly
  CHECK_FALSE(ampc::detail::is_schur_stable<2, double>(jordan));
  CHECK_FALSE(ampc::detail::is_schur_stable<2, double>(1e200 * ampc::Matrix<2, 2>::Identity()));
  // Random 6×6 matrices against Eigen's eigenvalues, away from the unit circle.
  std::mt19937 rng(7u);
  std::normal_distribution<double> normal;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    ampc::Matrix<6, 6> m = ampc::Matrix<6, 6>::NullaryExpr([&] { return normal(rng); });
    m *= 1.0 / std::sqrt(6.0);
    const double radius =
        Eigen::EigenSolver<Eigen::MatrixXd>(m).eigenvalues().cwiseAbs().maxCoeff();
    if (std::abs(radius - 1.0) < 1e-6) continue;
    CHECK(ampc::detail::is_schur_stable<6, double>(m) == (radius < 1.0));
    ++compared;
  }
  CHECK(compared > 190);
}

}  // namespace estimation_riccati_test
