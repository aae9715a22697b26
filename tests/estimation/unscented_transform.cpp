#include "estimation_test_support.hpp"

#include <cmath>
#include <limits>

namespace estimation_unscented_transform_test {

using ampc::EstimationStatus;

TEST_CASE_TEMPLATE("unscented_transform: y = x^2 has the closed-form mean and variance", Scalar,
                   double, float) {
  // x ~ N(μ, σ²), sigma points μ, μ ± √(α²(1+κ)) σ:
  //   E[y] = μ² + σ²,  Var[y] = 4μ²σ² + (α²κ + β)σ⁴  (the true variance has α²κ + β = 2).
  auto square = [](const ampc::Vector<1, Scalar>& x) {
    return ampc::Vector<1, Scalar>(x(0) * x(0));
  };
  static_assert(ampc::TransformFunction<decltype(square), 1, Scalar>);
  const double tol = std::is_same_v<Scalar, float> ? 1e-5 : 1e-13;
  struct Case {
    double alpha, beta, kappa;
  };
  for (const Case c :
       {Case{1, 2, 0}, Case{1e-3, 2, 0}, Case{0.5, 0, 2}, Case{1, 2, 2}, Case{2, 1, -0.5}}) {
    // α = 1e-3 cancels about six digits in the weights, too many for float.
    if (std::is_same_v<Scalar, float> && c.alpha < 0.01) continue;
    for (const double mu : {0.0, 1.5, -3.0}) {
      const double sigma = 0.7;
      CAPTURE(c.alpha);
      CAPTURE(c.kappa);
      CAPTURE(mu);
      const ampc::UnscentedParameters<Scalar> params{Scalar(c.alpha), Scalar(c.beta),
                                                     Scalar(c.kappa)};
      const auto ut =
          ampc::unscented_transform(square, ampc::Vector<1, Scalar>(Scalar(mu)),
                                    ampc::Matrix<1, 1, Scalar>(Scalar(sigma * sigma)), params);
      REQUIRE(ut.status == EstimationStatus::Success);
      const double mean = mu * mu + sigma * sigma;
      const double variance =
          4 * mu * mu * sigma * sigma + (c.alpha * c.alpha * c.kappa + c.beta) * std::pow(sigma, 4);
      const double scale = c.alpha < 0.01 ? 1e6 : 1.0;
      CHECK(static_cast<double>(ut.mean(0)) == doctest::Approx(mean).epsilon(tol * scale));
      CHECK(static_cast<double>(ut.covariance(0, 0)) ==
            doctest::Approx(variance).epsilon(tol * scale * 10));
      // Cov[x, x²] = 2μσ² exactly for a symmetric distribution.
      CHECK(static_cast<double>(ut.cross_covariance(0, 0)) ==
            doctest::Approx(2 * mu * sigma * sigma).epsilon(tol * scale).scale(1.0));
    }
  }
}

TEST_CASE_TEMPLATE("unscented_transform: a linear map is exact", Scalar, double, float) {
  ampc::Matrix<2, 3> m_double;
  m_double << 1, -2, 0.5, 0.3, 0, 4;
  const ampc::Matrix<2, 3, Scalar> m = m_double.cast<Scalar>();
  const ampc::Vector<2, Scalar> offset(Scalar(1), Scalar(-1));
  auto linear = [&](const ampc::Vector<3, Scalar>& x) -> ampc::Vector<2, Scalar> {
    return m * x + offset;
  };
  ampc::Matrix<3, 3> p_double;
  p_double << 2, 0.5, 0.1, 0.5, 1, -0.3, 0.1, -0.3, 0.7;
  const ampc::Matrix<3, 3, Scalar> p = p_double.cast<Scalar>();
  const ampc::Vector<3, Scalar> mean(Scalar(0.2), Scalar(-1), Scalar(3));
  const auto ut = ampc::unscented_transform(linear, mean, p);
  REQUIRE(ut.status == EstimationStatus::Success);
  const Scalar tol = Scalar(10) * ampc::test::tight_tolerance<Scalar>();
  CHECK((ut.mean - (m * mean + offset)).norm() <= tol * (m * mean + offset).norm());
  const ampc::Matrix<2, 2, Scalar> cov = m * p * m.transpose();
  CHECK((ut.covariance - cov).norm() <= tol * cov.norm());
  const ampc::Matrix<3, 2, Scalar> cross = p * m.transpose();
  CHECK((ut.cross_covariance - cross).norm() <= tol * cross.norm());
}

TEST_CASE("SigmaPoints: weights and placement") {
  ampc::SigmaPoints<3> sigma;
  REQUIRE(sigma.configure({0.5, 2.0, 1.0}) == EstimationStatus::Success);
  // λ = α²(N + κ) − N = 0.25·4 − 3 = −2; N + λ = 1.
  CHECK(sigma.mean_weights().sum() == doctest::Approx(1.0).epsilon(1e-15));
  CHECK(sigma.mean_weights()(0) == doctest::Approx(-2.0));
  CHECK(sigma.covariance_weights()(0) == doctest::Approx(-2.0 + 1 - 0.25 + 2));
  CHECK(sigma.mean_weights()(4) == doctest::Approx(0.5));
  ampc::Matrix<3, 3> p;
  p << 4, 1, 0, 1, 2, 0.5, 0, 0.5, 1;
  const ampc::Vector<3> mean(1, 2, 3);
  REQUIRE(sigma.generate(mean, p) == EstimationStatus::Success);
  CHECK(sigma.point(0) == mean);
  // Σ Wc (χ − x̄)(χ − x̄)ᵀ reproduces P, the defining property of the sigma points.
  const ampc::Matrix<3, 3> back = sigma.covariance_of(sigma.points(), mean, sigma.points(), mean);
  CHECK((back - p).norm() <= 1e-14 * p.norm());
  CHECK((sigma.mean_of(sigma.points()) - mean).norm() <= 1e-14 * mean.norm());
  const ampc::Matrix<3, 3> l = p.llt().matrixL();
  CHECK((sigma.point(2) - (mean + l.col(1))).norm() <= 1e-15 * mean.norm());
  CHECK((sigma.point(6) - (mean - l.col(2))).norm() <= 1e-15 * mean.norm());

  CHECK(sigma.configure({0.0, 2.0, 0.0}) == EstimationStatus::InvalidParameters);
  CHECK(sigma.configure({1.0, 2.0, -3.0}) == EstimationStatus::InvalidParameters);
  CHECK(sigma.configure({1.0, std::numeric_limits<double>::infinity(), 0.0}) ==
        EstimationStatus::InvalidParameters);
  CHECK(sigma.parameters().alpha == 0.5);  // unchanged after the failures
}

TEST_CASE("SigmaPoints: covariances that are not positive definite") {
  ampc::SigmaPoints<3> sigma;
  const ampc::Vector<3> mean(1, -1, 0.5);
  SUBCASE("rank-deficient PSD: jitter, Regularized, finite points") {
    const ampc::Vector<3> v(1, 2, -1);
    const ampc::Matrix<3, 3> p = v * v.transpose();
    const EstimationStatus status = sigma.generate(mean, p);
    CHECK(status == EstimationStatus::Regularized);
    CHECK(ampc::succeeded(status));
    CHECK(sigma.points().allFinite());
    const ampc::Matrix<3, 3> back = sigma.covariance_of(sigma.points(), mean, sigma.points(), mean);
    CHECK((back - p).norm() <= 1e-7 * p.norm());  // within the documented jitter
  }
  SUBCASE("zero covariance: every point at the mean") {
    CHECK(sigma.generate(mean, ampc::Matrix<3, 3>::Zero()) == EstimationStatus::Success);
    for (int i = 0; i < 7; ++i) CHECK(sigma.point(i) == mean);
  }
  SUBCASE("indefinite or non-finite: rejected, points unchanged") {
    REQUIRE(sigma.generate(mean, ampc::Matrix<3, 3>::Identity()) == EstimationStatus::Success);
    const auto before = sigma.points();
    ampc::Matrix<3, 3> indefinite;
    indefinite << 1, 2, 0, 2, 1, 0, 0, 0, 1;  // eigenvalues 3, 1, −1
    CHECK(sigma.generate(mean, indefinite) == EstimationStatus::CovarianceNotPositiveDefinite);
    CHECK(sigma.generate(mean, -ampc::Matrix<3, 3>::Identity()) ==
          EstimationStatus::CovarianceNotPositiveDefinite);
    ampc::Matrix<3, 3> nan_cov = ampc::Matrix<3, 3>::Identity();
    nan_cov(1, 2) = std::numeric_limits<double>::quiet_NaN();
    CHECK(sigma.generate(mean, nan_cov) == EstimationStatus::CovarianceNotPositiveDefinite);
    CHECK(sigma.points() == before);
  }
  SUBCASE("indefinite with a denormal diagonal: rejected, no endless jitter loop") {
    // Found by the issue 23 campaign (regression_jitter_underflow_hang): a filter covariance
    // that shrank to denormals; the jitter N·ε·max m_ii underflowed to 0 and ×10 stayed 0.
    const double d = 4.9e-324;
    ampc::Matrix<3, 3> tiny;
    tiny << d, 2 * d, 0, 2 * d, d, 0, 0, 0, d;
    CHECK(sigma.generate(mean, tiny) == EstimationStatus::CovarianceNotPositiveDefinite);
  }
}

TEST_CASE("unscented_transform: failures are reported and the result stays finite") {
  auto bad = [](const ampc::Vector<2>& x) { return ampc::Vector<1>(std::log(x(0))); };  // log(<0)
  const auto failed =
      ampc::unscented_transform(bad, ampc::Vector<2>(0.1, 0.0), ampc::Matrix<2, 2>::Identity());
  CHECK(failed.status == EstimationStatus::NumericalIssue);
  CHECK(failed.mean.allFinite());
  CHECK(failed.covariance.allFinite());
  const auto invalid =
      ampc::unscented_transform(bad, ampc::Vector<2>(1.0, 0.0), ampc::Matrix<2, 2>::Identity(),
                                ampc::UnscentedParameters<double>{-1.0, 2.0, 0.0});
  CHECK(invalid.status == EstimationStatus::InvalidParameters);
}

}  // namespace estimation_unscented_transform_test
