#include "estimation_test_support.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace estimation_unscented_kalman_filter_test {

using ampc::EstimationStatus;

namespace {

using Model = ampc::DiscreteStateSpace<4, 2, 2>;

template <typename Scalar>
auto linear_process(const ampc::DiscreteStateSpace<4, 2, 2, Scalar>& sys) {
  return [sys](const ampc::Vector<4, Scalar>& x, const ampc::Vector<2, Scalar>& u) {
    return sys.next_state(x, u);
  };
}
template <typename Scalar>
auto linear_measurement(const ampc::DiscreteStateSpace<4, 2, 2, Scalar>& sys) {
  return [sys](const ampc::Vector<4, Scalar>& x, const ampc::Vector<2, Scalar>& u) {
    return sys.output(x, u);
  };
}

// Concept checks: the right sizes and scalar, a const call, (x, u) arguments.
[[maybe_unused]] auto generic = [](const auto& x, const auto&) { return x; };
[[maybe_unused]] auto wrong_size = [](const ampc::Vector<4>& x, const ampc::Vector<2>&) {
  return ampc::Vector<3>(x.head<3>());
};
[[maybe_unused]] auto wrong_scalar = [](const ampc::Vector<4>& x, const ampc::Vector<2>&) {
  return ampc::Vector<4, float>(x.cast<float>());
};
[[maybe_unused]] auto matrix_valued = [](const ampc::Vector<4>& x, const ampc::Vector<2>&) {
  return ampc::Matrix<4, 4>(x.asDiagonal());
};
[[maybe_unused]] auto one_argument = [](const ampc::Vector<4>& x) { return x; };
struct NonConstCall {
  ampc::Vector<4> operator()(const ampc::Vector<4>& x, const ampc::Vector<2>&) { return x; }
};
static_assert(ampc::ProcessFunction<decltype(generic), 4, 2, double>);
static_assert(ampc::ProcessFunction<decltype(generic), 4, 2, float>);
static_assert(ampc::MeasurementFunction<decltype(linear_measurement(Model{})), 4, 2, 2, double>);
static_assert(!ampc::MeasurementFunction<decltype(linear_measurement(Model{})), 4, 2, 3, double>);
static_assert(!ampc::ProcessFunction<decltype(wrong_size), 4, 2, double>);
static_assert(!ampc::ProcessFunction<decltype(wrong_scalar), 4, 2, double>);
static_assert(!ampc::ProcessFunction<decltype(matrix_valued), 4, 2, double>);
static_assert(!ampc::ProcessFunction<decltype(one_argument), 4, 2, double>);
static_assert(!ampc::ProcessFunction<NonConstCall, 4, 2, double>);

ampc::Matrix<4, 4> process_noise() {
  ampc::Matrix<4, 4> q = ampc::Matrix<4, 4>::Zero();
  q.diagonal() << 1e-4, 2e-4, 4e-3, 3e-3;
  q(2, 3) = q(3, 2) = 1e-3;
  return q;
}

}  // namespace

TEST_CASE_TEMPLATE("UnscentedKalmanFilter equals the Kalman filter on a linear model", Scalar,
                   double, float) {
  const auto sys = ampc::test::oscillator_pair<Scalar>();
  const ampc::Matrix<4, 4, Scalar> q = process_noise().cast<Scalar>();
  ampc::Matrix<2, 2, Scalar> r;
  r << Scalar(4e-4), Scalar(1e-4), Scalar(1e-4), Scalar(2.5e-4);
  ampc::Matrix<4, 4> p0_double;
  p0_double << 2, 0.3, 0.1, 0, 0.3, 1, 0, 0.2, 0.1, 0, 0.5, 0.1, 0, 0.2, 0.1, 0.8;
  const ampc::Matrix<4, 4, Scalar> p0 = p0_double.cast<Scalar>();
  const ampc::Vector<4, Scalar> x0(Scalar(0.5), Scalar(-0.2), Scalar(0.1), Scalar(0.3));
  ampc::KalmanFilter<4, 2, 2, Scalar> kf;
  REQUIRE(kf.configure(sys, q, r) == EstimationStatus::Success);
  REQUIRE(kf.reset(x0, p0) == EstimationStatus::Success);
  // Two parameter sets: the default (positive weights) and one with a negative central weight.
  for (const ampc::UnscentedParameters<Scalar> params :
       {ampc::UnscentedParameters<Scalar>{},
        ampc::UnscentedParameters<Scalar>{Scalar(0.5), Scalar(2), Scalar(1)}}) {
    CAPTURE(params.alpha);
    auto ukf = ampc::make_unscented_kalman_filter<4, 2, 2, Scalar>(linear_process(sys),
                                                                   linear_measurement(sys));
    REQUIRE(ukf.configure(q, r, params) == EstimationStatus::Success);
    REQUIRE(ukf.reset(x0, p0) == EstimationStatus::Success);
    auto kf_run = kf;
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    const double tol = std::is_same_v<Scalar, float> ? 1e-3 : 1e-9;
    double worst_state = 0, worst_covariance = 0, worst_nis = 0;
    for (int k = 0; k < 100; ++k) {
      const ampc::Vector<2, Scalar> u(Scalar(std::sin(0.1 * k)), Scalar(std::cos(0.13 * k)));
      const ampc::Vector<2, Scalar> y =
          kf_run.model().output(kf_run.state(), u) +
          ampc::Vector<2, Scalar>(Scalar(noise(rng)), Scalar(noise(rng)));
      REQUIRE(kf_run.step(y, u) == EstimationStatus::Success);
      REQUIRE(ukf.step(y, u) == EstimationStatus::Success);
      worst_state = std::max(worst_state, double((ukf.state() - kf_run.state()).norm() /
                                                 (Scalar(1) + kf_run.state().norm())));
      worst_covariance = std::max(
          worst_covariance,
          double((ukf.covariance() - kf_run.covariance()).norm() / kf_run.covariance().norm()));
      worst_nis = std::max(worst_nis,
                           double(std::abs(ukf.nis() - kf_run.nis()) / (Scalar(1) + kf_run.nis())));
    }
    CHECK(worst_state <= tol);
    CHECK(worst_covariance <= tol);
    CHECK(worst_nis <= tol);
    CHECK((ukf.gain() - kf_run.gain()).norm() <= tol * kf_run.gain().norm());
    CHECK((ukf.innovation_covariance() - kf_run.innovation_covariance()).norm() <=
          tol * kf_run.innovation_covariance().norm());
  }
}

TEST_CASE("UnscentedKalmanFilter: nonlinear measurement through a generic callable") {
  // Range and bearing of a slowly moving point: x = [px, py, vx, vy]. A static point measured
  // many times converges to the truth (checks the nonlinear path end to end).
  auto f = [](const auto& x, const auto&) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    ampc::Vector<4, T> next = x;
    next.template head<2>() += T(0.1) * x.template tail<2>();
    return next;
  };
  auto h = [](const ampc::Vector<4>& x, const ampc::Vector<1>&) {
    return ampc::Vector<2>(std::hypot(x(0), x(1)), std::atan2(x(1), x(0)));
  };
  auto ukf = ampc::make_unscented_kalman_filter<4, 1, 2>(f, h);
  ampc::Matrix<2, 2> r = ampc::Matrix<2, 2>::Zero();
  r.diagonal() << 1e-4, 1e-6;
  REQUIRE(ukf.configure(1e-8 * ampc::Matrix<4, 4>::Identity(), r) == EstimationStatus::Success);
  REQUIRE(ukf.reset(ampc::Vector<4>(3.0, 3.0, 0.0, 0.0), ampc::Matrix<4, 4>::Identity()) ==
          EstimationStatus::Success);
  const ampc::Vector<4> truth(4.0, 2.0, 0.0, 0.0);
  std::mt19937_64 rng(3);
  ampc::test::GaussianSampler<2> v(r);
  for (int k = 0; k < 200; ++k) {
    const ampc::Vector<2> y = h(truth, ampc::Vector<1>::Zero()) + v(rng);
    REQUIRE(ampc::succeeded(ukf.step(y, ampc::Vector<1>::Zero())));
  }
  CHECK((ukf.state() - truth).norm() <= 1e-2);
  CHECK(ukf.covariance().allFinite());
}

TEST_CASE("UnscentedKalmanFilter: bad input gets a status and leaves the estimate unchanged") {
  const auto sys = ampc::test::oscillator_pair();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // A process that returns NaN when the first input is above 10 (a broken model).
  auto f = [sys](const ampc::Vector<4>& x, const ampc::Vector<2>& u) -> ampc::Vector<4> {
    return u(0) > 10 ? ampc::Vector<4>::Constant(std::numeric_limits<double>::quiet_NaN())
                     : sys.next_state(x, u);
  };
  auto ukf = ampc::make_unscented_kalman_filter<4, 2, 2>(f, linear_measurement(sys));
  const ampc::Vector<2> u(0.1, 0.2), y(0.3, 0.4);
  CHECK_FALSE(ukf.is_configured());
  CHECK(ukf.predict(u) == EstimationStatus::NotConfigured);
  CHECK(ukf.update(y, u) == EstimationStatus::NotConfigured);
  const ampc::Matrix<2, 2> r = 1e-3 * ampc::Matrix<2, 2>::Identity();
  CHECK(ukf.configure(-process_noise(), r) == EstimationStatus::InvalidCovariance);
  CHECK(ukf.configure(process_noise(), ampc::Matrix<2, 2>::Zero()) ==
        EstimationStatus::InvalidCovariance);
  CHECK(ukf.configure(process_noise(), r, {1.0, 2.0, -4.0}) == EstimationStatus::InvalidParameters);
  CHECK_FALSE(ukf.is_configured());
  REQUIRE(ukf.configure(process_noise(), r) == EstimationStatus::Success);
  CHECK(ukf.parameters().alpha == 1.0);

  ampc::Matrix<4, 4> p_not_spd = ampc::Matrix<4, 4>::Identity();
  p_not_spd(1, 1) = 0.0;
  CHECK(ukf.reset(ampc::Vector<4>::Zero(), p_not_spd) ==
        EstimationStatus::CovarianceNotPositiveDefinite);
  CHECK(ukf.reset(ampc::Vector<4>::Constant(inf), ampc::Matrix<4, 4>::Identity()) ==
        EstimationStatus::NonFiniteInput);
  REQUIRE(ukf.reset(ampc::Vector<4>(1, 2, 3, 4), 0.5 * ampc::Matrix<4, 4>::Identity()) ==
          EstimationStatus::Success);
  REQUIRE(ukf.step(y, u) == EstimationStatus::Success);

  const auto state = ukf.state();
  const auto covariance = ukf.covariance();
  const double nis = ukf.nis();
  auto unchanged = [&] {
    return ukf.state() == state && ukf.covariance() == covariance && ukf.nis() == nis;
  };
  CHECK(ukf.update(ampc::Vector<2>(nan, 0.0), u) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(ukf.update(y, ampc::Vector<2>(0.0, inf)) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(ukf.predict(ampc::Vector<2>(-inf, 0.0)) == EstimationStatus::NonFiniteInput);
  CHECK(unchanged());
  CHECK(ukf.predict(ampc::Vector<2>(11.0, 0.0)) == EstimationStatus::NumericalIssue);
  CHECK(unchanged());
  CHECK(ukf.step(y, ampc::Vector<2>(11.0, 0.0)) == EstimationStatus::NumericalIssue);
  CHECK(unchanged());
}

TEST_CASE("UnscentedKalmanFilter: a degenerate covariance is regularized, never NaN") {
  // Q = 0 and a process that collapses every state onto x₁: P⁻ becomes rank one, so the update's
  // sigma points need the documented jitter.
  auto collapse = [](const ampc::Vector<3>& x, const ampc::Vector<1>&) {
    return ampc::Vector<3>(x(0), x(0), x(0));
  };
  auto h = [](const ampc::Vector<3>& x, const ampc::Vector<1>&) { return ampc::Vector<1>(x(1)); };
  auto ukf = ampc::make_unscented_kalman_filter<3, 1, 1>(collapse, h);
  REQUIRE(ukf.configure(ampc::Matrix<3, 3>::Zero(), ampc::Matrix<1, 1>::Identity()) ==
          EstimationStatus::Success);
  REQUIRE(ukf.reset(ampc::Vector<3>::Zero(), ampc::Matrix<3, 3>::Identity()) ==
          EstimationStatus::Success);
  const EstimationStatus status = ukf.step(ampc::Vector<1>(0.5), ampc::Vector<1>::Zero());
  CHECK(status == EstimationStatus::Regularized);
  CHECK(ampc::succeeded(status));
  CHECK(ukf.state().allFinite());
  CHECK(ukf.covariance().allFinite());
  // x₁ = x₂ = x₃ and one unit measurement with unit prior: the posterior mean is 0.25 each.
  CHECK((ukf.state() - ampc::Vector<3>::Constant(0.25)).norm() <= 1e-6);
}

// The numeric domain (docs/robustness.md): just inside it the filter works, just outside every
// entry point returns InvalidInput and changes nothing.
TEST_CASE("UnscentedKalmanFilter: the edges of the numeric domain") {
  using Domain = ampc::NumericDomain<double>;
  const double inf = std::numeric_limits<double>::infinity();
  const double above = std::nextafter(Domain::max_magnitude, inf);
  const double below = std::nextafter(Domain::min_magnitude, 0.0);
  const auto sys = ampc::test::oscillator_pair();
  auto ukf =
      ampc::make_unscented_kalman_filter<4, 2, 2>(linear_process(sys), linear_measurement(sys));
  const ampc::Matrix<2, 2> r = 1e-3 * ampc::Matrix<2, 2>::Identity();
  const ampc::Vector<2> u(0.1, 0.2), y(0.3, 0.4);

  // Just inside: Q with an entry at m, inputs and measurements at both edges.
  ampc::Matrix<4, 4> q_tiny = process_noise();
  q_tiny(1, 1) = Domain::min_magnitude;
  REQUIRE(ukf.configure(q_tiny, r) == EstimationStatus::Success);
  REQUIRE(ampc::succeeded(ukf.step(ampc::Vector<2>(Domain::min_magnitude, 0.0),
                                   ampc::Vector<2>(0.0, -Domain::min_magnitude))));
  REQUIRE(ampc::succeeded(ukf.step(ampc::Vector<2>(0.0, -Domain::max_magnitude), u)));
  CHECK(ukf.state().allFinite());
  CHECK(ukf.covariance() == ukf.covariance().transpose());
  CHECK(ampc::succeeded(ukf.set_state(ampc::Vector<4>::Constant(Domain::max_magnitude))));

  // Just outside.
  REQUIRE(ukf.configure(process_noise(), r) == EstimationStatus::Success);
  REQUIRE(ukf.reset(ampc::Vector<4>(1, 2, 3, 4), 0.5 * ampc::Matrix<4, 4>::Identity()) ==
          EstimationStatus::Success);
  REQUIRE(ukf.step(y, u) == EstimationStatus::Success);
  const auto state = ukf.state();
  const auto covariance = ukf.covariance();
  const double nis = ukf.nis();
  const auto unchanged = [&] {
    return ukf.state() == state && ukf.covariance() == covariance && ukf.nis() == nis &&
           ukf.process_noise() == process_noise() && ukf.measurement_noise() == r &&
           ukf.parameters().alpha == 1.0 && ukf.is_configured();
  };
  ampc::Matrix<4, 4> q_out = process_noise();
  q_out(3, 3) = above;
  CHECK(ukf.configure(q_out, r) == EstimationStatus::InvalidInput);
  CHECK(ukf.configure(process_noise(), below * ampc::Matrix<2, 2>::Identity()) ==
        EstimationStatus::InvalidInput);
  CHECK(ukf.configure(process_noise(), r, {below, 2.0, 0.0}) == EstimationStatus::InvalidInput);
  CHECK(ukf.configure(process_noise(), r, {1.0, above, 0.0}) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(ukf.reset(ampc::Vector<4>(0, -below, 0, 0), ampc::Matrix<4, 4>::Identity()) ==
        EstimationStatus::InvalidInput);
  CHECK(ukf.reset(ampc::Vector<4>::Zero(), above * ampc::Matrix<4, 4>::Identity()) ==
        EstimationStatus::InvalidInput);
  CHECK(ukf.set_state(ampc::Vector<4>(0, 0, above, 0)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(ukf.predict(ampc::Vector<2>(below, 0.0)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(ukf.update(ampc::Vector<2>(0.0, above), u) == EstimationStatus::InvalidInput);
  CHECK(ukf.update(y, ampc::Vector<2>(-above, 0.0)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
  CHECK(ukf.step(ampc::Vector<2>(below, 0.0), u) == EstimationStatus::InvalidInput);
  CHECK(ukf.step(y, ampc::Vector<2>(0.0, below)) == EstimationStatus::InvalidInput);
  CHECK(unchanged());
}

}  // namespace estimation_unscented_kalman_filter_test
