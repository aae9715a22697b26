#include <Eigen/Eigenvalues>
#include "estimation_test_support.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace estimation_kalman_filter_test {

using ampc::EstimationStatus;
using ampc::test::chi_square_quantile;
using ampc::test::z975;

namespace {

using Kf = ampc::KalmanFilter<4, 2, 2>;

ampc::Matrix<4, 4> process_noise() {
  ampc::Matrix<4, 4> q = ampc::Matrix<4, 4>::Zero();
  q.diagonal() << 1e-4, 2e-4, 4e-3, 3e-3;
  q(2, 3) = q(3, 2) = 1e-3;
  return q;
}

ampc::Matrix<2, 2> measurement_noise() {
  ampc::Matrix<2, 2> r;
  r << 4e-4, 1e-4, 1e-4, 2.5e-4;
  return r;
}

// Fraction of the time steps whose Monte-Carlo averaged NEES and NIS lie inside their two-sided
// 95 % χ² bounds (Bar-Shalom, Li, Kirubarajan 2001, ch. 5.4): over `runs` independent runs,
// runs·NEES̄_k ~ χ²(runs·Nx) and runs·NIS̄_k ~ χ²(runs·Ny) when the filter is consistent.
// The filter assumes R·r_scale while the truth uses R, so r_scale ≠ 1 gives a mistuned filter.
template <typename Scalar>
std::pair<double, double> consistency_fractions(double r_scale, bool steady_state) {
  constexpr int runs = 100;
  constexpr int steps = 40;
  const auto sys = ampc::test::oscillator_pair<double>();
  const auto sys_s = ampc::test::oscillator_pair<Scalar>();
  const ampc::Matrix<4, 4> q = process_noise();
  const ampc::Matrix<2, 2> r = measurement_noise();
  const ampc::Matrix<4, 4> p0 = 0.01 * ampc::Matrix<4, 4>::Identity();
  ampc::test::GaussianSampler<4> w(q);
  ampc::test::GaussianSampler<2> v(r);
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> input(-1.0, 1.0);
  std::vector<double> nees(steps, 0.0), nis(steps, 0.0);
  for (int run = 0; run < runs; ++run) {
    ampc::KalmanFilter<4, 2, 2, Scalar> kf;
    REQUIRE(kf.configure(sys_s, q.cast<Scalar>(), (r_scale * r).cast<Scalar>()) ==
            EstimationStatus::Success);
    if (steady_state) REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
    // The truth starts from the filter's prior: P0, or the steady-state a-priori covariance.
    const ampc::Matrix<4, 4> prior =
        steady_state ? kf.steady_state_covariance().template cast<double>() : p0;
    const ampc::Vector<4> x_hat0(0.1, -0.1, 0.0, 0.2);
    ampc::Vector<4> x = x_hat0 + ampc::test::GaussianSampler<4>(prior)(rng);
    REQUIRE(kf.reset(x_hat0.cast<Scalar>(), prior.cast<Scalar>()) == EstimationStatus::Success);
    for (int k = 0; k < steps; ++k) {
      const ampc::Vector<2> u(input(rng), input(rng));
      const ampc::Vector<2> y = sys.output(x, u) + v(rng);
      REQUIRE(kf.update(y.cast<Scalar>(), u.cast<Scalar>()) == EstimationStatus::Success);
      const ampc::Vector<4> error = x - kf.state().template cast<double>();
      const ampc::Matrix<4, 4> p = kf.covariance().template cast<double>();
      nees[k] += error.dot(p.llt().solve(error)) / runs;
      nis[k] += static_cast<double>(kf.nis()) / runs;
      x = sys.next_state(x, u) + w(rng);
      REQUIRE(kf.predict(u.cast<Scalar>()) == EstimationStatus::Success);
    }
  }
  const double nees_low = chi_square_quantile(runs * 4, -z975) / runs;
  const double nees_high = chi_square_quantile(runs * 4, z975) / runs;
  const double nis_low = chi_square_quantile(runs * 2, -z975) / runs;
  const double nis_high = chi_square_quantile(runs * 2, z975) / runs;
  int nees_inside = 0, nis_inside = 0;
  for (int k = 0; k < steps; ++k) {
    nees_inside += nees[k] >= nees_low && nees[k] <= nees_high;
    nis_inside += nis[k] >= nis_low && nis[k] <= nis_high;
  }
  return {double(nees_inside) / steps, double(nis_inside) / steps};
}

}  // namespace

TEST_CASE_TEMPLATE("KalmanFilter: Monte-Carlo NEES and NIS inside their 95% chi-square bounds",
                   Scalar, double, float) {
  // 95 % of the steps are expected inside; below 85 % of 40 steps has probability < 1 %.
  for (const bool steady_state : {false, true}) {
    CAPTURE(steady_state);
    const auto [nees, nis] = consistency_fractions<Scalar>(1.0, steady_state);
    CHECK(nees >= 0.85);
    CHECK(nis >= 0.85);
  }
}

TEST_CASE("KalmanFilter: the chi-square check detects a mistuned filter") {
  // The same check must fail when the filter believes R is 4× smaller or larger than the truth.
  for (const double scale : {0.25, 4.0}) {
    CAPTURE(scale);
    const auto [nees, nis] = consistency_fractions<double>(scale, false);
    CHECK(nees < 0.5);
    CHECK(nis < 0.5);
  }
}

TEST_CASE("KalmanFilter: update matches the information-form equations") {
  // Independent formulation: P⁺ = (P⁻¹ + CᵀR⁻¹C)⁻¹, x⁺ = x⁻ + P⁺CᵀR⁻¹ν.
  const auto sys = ampc::test::oscillator_pair();
  Kf kf;
  REQUIRE(kf.configure(sys, process_noise(), measurement_noise()) == EstimationStatus::Success);
  ampc::Matrix<4, 4> p0;
  p0 << 2, 0.3, 0.1, 0, 0.3, 1, 0, 0.2, 0.1, 0, 0.5, 0.1, 0, 0.2, 0.1, 0.8;
  const ampc::Vector<4> x0(0.5, -0.2, 0.1, 0.3);
  REQUIRE(kf.reset(x0, p0) == EstimationStatus::Success);
  const ampc::Vector<2> y(0.4, 0.1), u(0.2, -0.5);
  REQUIRE(kf.update(y, u) == EstimationStatus::Success);
  const ampc::Matrix<2, 2> r_inv = measurement_noise().inverse();
  const ampc::Matrix<4, 4> p_info = (p0.inverse() + sys.C.transpose() * r_inv * sys.C).inverse();
  const ampc::Vector<2> nu = y - sys.C * x0 - sys.D * u;
  const ampc::Vector<4> x_info = x0 + p_info * sys.C.transpose() * r_inv * nu;
  CHECK((kf.covariance() - p_info).norm() <= 1e-12 * p_info.norm());
  CHECK((kf.state() - x_info).norm() <= 1e-12 * x_info.norm());
  CHECK((kf.innovation() - nu).norm() <= 1e-15);
  const ampc::Matrix<2, 2> s = sys.C * p0 * sys.C.transpose() + measurement_noise();
  CHECK((kf.innovation_covariance() - s).norm() <= 1e-14 * s.norm());
  CHECK(kf.nis() == doctest::Approx(nu.dot(s.inverse() * nu)).epsilon(1e-12));
  CHECK((kf.covariance() - kf.covariance().transpose()).norm() == 0.0);
}

TEST_CASE_TEMPLATE("KalmanFilter: the time-varying gain converges to the steady-state gain", Scalar,
                   double, float) {
  const auto sys = ampc::test::oscillator_pair<Scalar>();
  ampc::KalmanFilter<4, 2, 2, Scalar> tv, ss;
  const ampc::Matrix<4, 4, Scalar> q = process_noise().cast<Scalar>();
  const ampc::Matrix<2, 2, Scalar> r = measurement_noise().cast<Scalar>();
  REQUIRE(tv.configure(sys, q, r) == EstimationStatus::Success);
  REQUIRE(ss.configure(sys, q, r) == EstimationStatus::Success);
  REQUIRE(ss.use_steady_state_gain() == EstimationStatus::Success);
  CHECK(ss.gain_mode() == ampc::KalmanGainMode::SteadyState);
  const ampc::Vector<2, Scalar> u = ampc::Vector<2, Scalar>::Zero();
  const ampc::Vector<2, Scalar> y = ampc::Vector<2, Scalar>::Constant(Scalar(0.1));
  for (int k = 0; k < 600; ++k) REQUIRE(tv.step(y, u) == EstimationStatus::Success);
  const Scalar tol = std::is_same_v<Scalar, float> ? Scalar(2e-4) : Scalar(1e-10);
  CHECK((tv.gain() - ss.steady_state_gain()).norm() <= tol * ss.steady_state_gain().norm());
  // After predict, P is the a-priori covariance, which is what the DARE describes.
  auto tv_prior = tv;
  REQUIRE(tv_prior.predict(u) == EstimationStatus::Success);
  CHECK((tv_prior.covariance() - ss.steady_state_covariance()).norm() <=
        tol * ss.steady_state_covariance().norm());
  // With equal gains, both filters track the same data identically.
  REQUIRE(ss.reset(tv.state(), tv.covariance()) == EstimationStatus::Success);
  for (int k = 0; k < 20; ++k) {
    const ampc::Vector<2, Scalar> yk(Scalar(0.01) * Scalar(k), Scalar(-0.02));
    REQUIRE(tv.step(yk, u) == EstimationStatus::Success);
    REQUIRE(ss.step(yk, u) == EstimationStatus::Success);
  }
  CHECK((tv.state() - ss.state()).norm() <= Scalar(10) * tol * (Scalar(1) + tv.state().norm()));
  CHECK(ss.nis() == doctest::Approx(tv.nis()).epsilon(std::is_same_v<Scalar, float> ? 1e-2 : 1e-8));
  ss.use_time_varying_gain();
  CHECK(ss.gain_mode() == ampc::KalmanGainMode::TimeVarying);
}

TEST_CASE("KalmanFilter: bad input gets a status and leaves the estimate unchanged") {
  const auto sys = ampc::test::oscillator_pair();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Kf kf;
  const ampc::Vector<2> u(0.1, 0.2), y(0.3, 0.4);
  CHECK(kf.predict(u) == EstimationStatus::NotConfigured);
  CHECK(kf.update(y, u) == EstimationStatus::NotConfigured);
  CHECK(kf.use_steady_state_gain() == EstimationStatus::NotConfigured);

  auto bad_model = sys;
  bad_model.B(1, 1) = nan;
  CHECK(kf.configure(bad_model, process_noise(), measurement_noise()) ==
        EstimationStatus::InvalidModel);
  ampc::Matrix<4, 4> q_indefinite = process_noise();
  q_indefinite(0, 0) = -1e-3;
  CHECK(kf.configure(sys, q_indefinite, measurement_noise()) ==
        EstimationStatus::InvalidCovariance);
  ampc::Matrix<4, 4> q_asymmetric = process_noise();
  q_asymmetric(0, 1) = 1e-3;
  CHECK(kf.configure(sys, q_asymmetric, measurement_noise()) ==
        EstimationStatus::InvalidCovariance);
  CHECK(kf.configure(sys, process_noise(), ampc::Matrix<2, 2>::Zero()) ==
        EstimationStatus::InvalidCovariance);
  CHECK_FALSE(kf.is_configured());
  REQUIRE(kf.configure(sys, process_noise(), measurement_noise()) == EstimationStatus::Success);
  CHECK(kf.is_configured());

  ampc::Matrix<4, 4> p_not_spd = ampc::Matrix<4, 4>::Identity();
  p_not_spd(2, 2) = -0.5;
  CHECK(kf.reset(ampc::Vector<4>::Zero(), p_not_spd) ==
        EstimationStatus::CovarianceNotPositiveDefinite);
  CHECK(kf.reset(ampc::Vector<4>::Zero(), ampc::Matrix<4, 4>::Zero()) ==
        EstimationStatus::CovarianceNotPositiveDefinite);
  CHECK(kf.reset(ampc::Vector<4>::Constant(nan), ampc::Matrix<4, 4>::Identity()) ==
        EstimationStatus::NonFiniteInput);
  REQUIRE(kf.reset(ampc::Vector<4>(1, 2, 3, 4), 0.5 * ampc::Matrix<4, 4>::Identity()) ==
          EstimationStatus::Success);
  REQUIRE(kf.update(y, u) == EstimationStatus::Success);

  const Kf before = kf;
  auto unchanged = [&] {
    return kf.state() == before.state() && kf.covariance() == before.covariance() &&
           kf.innovation() == before.innovation() && kf.nis() == before.nis();
  };
  CHECK(kf.update(ampc::Vector<2>(nan, 0.0), u) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(kf.update(ampc::Vector<2>(0.0, inf), u) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(kf.update(y, ampc::Vector<2>(inf, 0.0)) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(kf.predict(ampc::Vector<2>(0.0, -inf)) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(kf.step(y, ampc::Vector<2>(nan, 0.0)) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());

  // A lost measurement inside step keeps the prediction.
  Kf predicted_only = kf;
  REQUIRE(predicted_only.predict(u) == EstimationStatus::Success);
  CHECK(kf.step(ampc::Vector<2>(nan, nan), u) == EstimationStatus::NonFiniteInput);
  CHECK(kf.state() == predicted_only.state());
  CHECK(kf.covariance() == predicted_only.covariance());

  // Overflow is reported, not propagated (inside the numeric domain: A P Aᵀ ≈ 1e100·1e150·1e100).
  auto fast = sys;
  fast.A *= 1e100;
  REQUIRE(kf.configure(fast, process_noise(), measurement_noise()) == EstimationStatus::Success);
  REQUIRE(kf.reset(ampc::Vector<4>::Zero(), 1e150 * ampc::Matrix<4, 4>::Identity()) ==
          EstimationStatus::Success);
  CHECK(kf.predict(u) == EstimationStatus::NumericalIssue);
  CHECK(kf.covariance().allFinite());
  CHECK(kf.state().allFinite());
  CHECK(std::string(ampc::to_string(EstimationStatus::NonFiniteInput)) == "NonFiniteInput");
  CHECK(std::string(ampc::to_string(ampc::KalmanGainMode::SteadyState)) == "SteadyState");
  CHECK(ampc::succeeded(EstimationStatus::Regularized));
  CHECK_FALSE(ampc::succeeded(EstimationStatus::NonFiniteInput));
}

// Found by fuzzing (regression_nis_overflow_nan, with denormal B, C, D, Q and R = 2.6e-231·I):
// with a diagonal S, L⁻¹ν overflows in its first entry and the forward substitution's
// 0·∞ made the second NaN, so an accepted update reported NIS = NaN. The true NIS is beyond
// DBL_MAX: +∞, as for any absurd measurement the state absorbs finitely. Such a y is outside
// the numeric domain now; inside it ‖L⁻¹ν‖² itself can still overflow, to the same +∞.
TEST_CASE("KalmanFilter: an innovation whose NIS overflows gives NIS = +inf, never NaN") {
  ampc::DiscreteStateSpace<2, 1, 2> model;
  model.A.setIdentity();
  model.B.setZero();
  model.C.setIdentity();
  model.D.setZero();
  model.dt = 0.01;
  const ampc::Matrix<2, 2> tiny = 1e-20 * ampc::Matrix<2, 2>::Identity();
  ampc::KalmanFilter<2, 1, 2> kf;
  REQUIRE(kf.configure(model, ampc::Matrix<2, 2>::Zero(), tiny) == EstimationStatus::Success);
  REQUIRE(kf.reset(ampc::Vector<2>::Zero(), tiny) == EstimationStatus::Success);
  // S = 2e-20·I, L = 1.4e-10·I: ν₀/l₀₀ = 1e300/1.4e-10 = ∞, then (0 − 0·∞)/l₁₁.
  CHECK(kf.update(ampc::Vector<2>(1e300, 0.0), ampc::Vector<1>::Zero()) ==
        EstimationStatus::InvalidInput);
  CHECK(kf.state().isZero(0));
  // ν₀/l₀₀ = 1e150/1.4e-10 = 7e159, whose square overflows.
  REQUIRE(kf.update(ampc::Vector<2>(1e150, 0.0), ampc::Vector<1>::Zero()) ==
          EstimationStatus::Success);
  CHECK(kf.nis() == std::numeric_limits<double>::infinity());
  CHECK(kf.state()(0) == doctest::Approx(5e149));  // K = P S⁻¹ = I/2
  CHECK(kf.state().allFinite());
  CHECK(kf.covariance().allFinite());
  // An ordinary measurement next gives an ordinary NIS again.
  REQUIRE(kf.update(kf.state(), ampc::Vector<1>::Zero()) == EstimationStatus::Success);
  CHECK(kf.nis() == 0.0);
}

TEST_CASE("KalmanFilter: the steady-state gain needs a detectable pair") {
  // An unstable mode the output cannot see has no stabilizing Riccati solution.
  ampc::DiscreteStateSpace<2, 1, 1> sys;
  sys.A << 1.2, 0, 0, 0.5;
  sys.B << 1, 1;
  sys.C << 0, 1;
  ampc::KalmanFilter<2, 1, 1> kf;
  REQUIRE(kf.configure(sys, ampc::Matrix<2, 2>::Identity(), ampc::Matrix<1, 1>::Identity()) ==
          EstimationStatus::Success);
  CHECK(kf.use_steady_state_gain() == EstimationStatus::NotConverged);
  CHECK(kf.gain_mode() == ampc::KalmanGainMode::TimeVarying);
}

// The numeric domain (docs/robustness.md): just inside it the filter works as usual (P stays
// symmetric positive semidefinite), just outside every entry point returns InvalidInput and
// changes nothing — a step with such a y does not even predict.
TEST_CASE_TEMPLATE("KalmanFilter: the edges of the numeric domain", Scalar, double, float) {
  using Domain = ampc::NumericDomain<Scalar>;
  using Filter = ampc::KalmanFilter<4, 2, 2, Scalar>;
  const Scalar inf = std::numeric_limits<Scalar>::infinity();
  const Scalar above = std::nextafter(Domain::max_magnitude, inf);
  const Scalar below = std::nextafter(Domain::min_magnitude, Scalar(0));
  const auto sys = ampc::test::oscillator_pair<Scalar>();
  const ampc::Matrix<4, 4, Scalar> q = process_noise().cast<Scalar>();
  const ampc::Matrix<2, 2, Scalar> r = measurement_noise().cast<Scalar>();
  const ampc::Vector<2, Scalar> u(Scalar(0.1), Scalar(0.2)), y(Scalar(0.3), Scalar(0.4));

  // Just inside: entries at m (smallest) next to ordinary ones; inputs and measurements at
  // both edges.
  Filter kf;
  auto sys_tiny = sys;
  sys_tiny.B(0, 1) = Domain::min_magnitude;
  ampc::Matrix<4, 4, Scalar> q_tiny = q;
  q_tiny(0, 0) = Domain::min_magnitude;
  REQUIRE(kf.configure(sys_tiny, q_tiny, r) == EstimationStatus::Success);
  const auto psd = [&] {
    const Eigen::SelfAdjointEigenSolver<ampc::Matrix<4, 4, Scalar>> eig(kf.covariance());
    return kf.covariance() == kf.covariance().transpose() &&
           eig.eigenvalues().minCoeff() >= -Scalar(1e-6) * eig.eigenvalues().cwiseAbs().maxCoeff();
  };
  REQUIRE(kf.step(ampc::Vector<2, Scalar>(Domain::min_magnitude, -Domain::min_magnitude),
                  ampc::Vector<2, Scalar>(-Domain::min_magnitude, 0)) == EstimationStatus::Success);
  CHECK(psd());
  REQUIRE(kf.step(ampc::Vector<2, Scalar>(Domain::max_magnitude, 0), u) ==
          EstimationStatus::Success);
  CHECK(kf.state().allFinite());
  CHECK(psd());
  CHECK(kf.nis() >= 0);

  // Just outside.
  REQUIRE(kf.configure(sys, q, r) == EstimationStatus::Success);
  REQUIRE(kf.reset(ampc::Vector<4, Scalar>(1, 2, 3, 4),
                   Scalar(0.5) * ampc::Matrix<4, 4, Scalar>::Identity()) ==
          EstimationStatus::Success);
  REQUIRE(kf.step(y, u) == EstimationStatus::Success);
  const Filter before = kf;
  const auto unchanged = [&] {
    return kf.state() == before.state() && kf.covariance() == before.covariance() &&
           kf.innovation() == before.innovation() && kf.nis() == before.nis() &&
           kf.model().A == before.model().A && kf.process_noise() == before.process_noise() &&
           kf.measurement_noise() == before.measurement_noise() && kf.is_configured();
  };
  auto model = sys;
  model.A(0, 1) = above;
  CHECK(kf.configure(model, q, r) == EstimationStatus::InvalidInput);
  model = sys;
  model.D(1, 0) = -below;
  CHECK(kf.configure(model, q, r) == EstimationStatus::InvalidInput);
  model = sys;
  model.dt = below;
  CHECK(kf.configure(model, q, r) == EstimationStatus::InvalidInput);
  ampc::Matrix<4, 4, Scalar> q_out = q;
  q_out(0, 0) = below;
  CHECK(kf.configure(sys, q_out, r) == EstimationStatus::InvalidInput);
  ampc::Matrix<2, 2, Scalar> r_out = r;
  r_out(1, 1) = above;
  CHECK(kf.configure(sys, q, r_out) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(kf.reset(ampc::Vector<4, Scalar>(above, 0, 0, 0), ampc::Matrix<4, 4, Scalar>::Identity()) ==
        EstimationStatus::InvalidInput);
  ampc::Matrix<4, 4, Scalar> p_out = ampc::Matrix<4, 4, Scalar>::Identity();
  p_out(2, 3) = p_out(3, 2) = below;
  CHECK(kf.reset(ampc::Vector<4, Scalar>::Zero(), p_out) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(kf.predict(ampc::Vector<2, Scalar>(0, above)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(kf.update(y, ampc::Vector<2, Scalar>(below, 0)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(kf.update(ampc::Vector<2, Scalar>(-above, 0), u) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(kf.step(ampc::Vector<2, Scalar>(0, below), u) == EstimationStatus::InvalidInput);
  CHECK(unchanged());  // not even the prediction
  CHECK(kf.step(y, ampc::Vector<2, Scalar>(above, 0)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(std::string(ampc::to_string(EstimationStatus::InvalidInput)) == "InvalidInput");
}

}  // namespace estimation_kalman_filter_test
