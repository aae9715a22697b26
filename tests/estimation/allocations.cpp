#include "estimation_test_support.hpp"

#include <allocation_counter.hpp>

#include <limits>

AMPC_DEFINE_ALLOCATION_COUNTER

namespace estimation_allocations_test {

using ampc::EstimationStatus;

namespace {

// Runs `cycle` with Eigen's runtime malloc check armed and the global new/delete counter
// watching; both must stay silent.
template <typename Cycle>
long allocations_in(Cycle&& cycle) {
  const ampc::test::AllocationScope scope;
  Eigen::internal::set_is_malloc_allowed(false);
  cycle();
  Eigen::internal::set_is_malloc_allowed(true);
  return scope.count();
}

}  // namespace

TEST_CASE_TEMPLATE("estimation hot paths allocate nothing", Scalar, double, float) {
  const auto sys = ampc::test::oscillator_pair<Scalar>();
  const ampc::Vector<2, Scalar> u(Scalar(0.1), Scalar(-0.2));
  const ampc::Vector<2, Scalar> y(Scalar(0.05), Scalar(0.02));
  const ampc::Matrix<2, 2, Scalar> r = Scalar(1e-3) * ampc::Matrix<2, 2, Scalar>::Identity();
  int failures = 0;
  auto count_failure = [&](EstimationStatus s) { failures += ampc::succeeded(s) ? 0 : 1; };

  SUBCASE("KalmanFilter, time-varying and steady-state, Nx = 4") {
    ampc::KalmanFilter<4, 2, 2, Scalar> kf;
    REQUIRE(kf.configure(sys, Scalar(1e-3) * ampc::Matrix<4, 4, Scalar>::Identity(), r) ==
            EstimationStatus::Success);
    CHECK(allocations_in([&] {
            for (int k = 0; k < 10; ++k) {
              count_failure(kf.predict(u));
              count_failure(kf.update(y, u));
              count_failure(kf.step(y, u));
            }
          }) == 0);
    REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
    CHECK(allocations_in([&] {
            for (int k = 0; k < 10; ++k) count_failure(kf.step(y, u));
          }) == 0);
    // Rejected calls allocate nothing either.
    const ampc::Vector<2, Scalar> bad(std::numeric_limits<Scalar>::quiet_NaN(), Scalar(0));
    EstimationStatus rejected = EstimationStatus::Success;
    CHECK(allocations_in([&] { rejected = kf.update(bad, u); }) == 0);
    CHECK(rejected == EstimationStatus::NonFiniteInput);
  }
  SUBCASE("disturbance-augmented KalmanFilter, Nx + Nd = 7") {
    ampc::Matrix<4, 3, Scalar> e = ampc::Matrix<4, 3, Scalar>::Zero();
    e.template bottomLeftCorner<2, 2>() = sys.B.template bottomRows<2>();
    e(0, 2) = Scalar(1);
    const auto aug = ampc::augment_with_disturbance(sys, e);
    ampc::KalmanFilter<7, 2, 2, Scalar> kf;
    REQUIRE(kf.configure(aug, Scalar(1e-3) * ampc::Matrix<7, 7, Scalar>::Identity(), r) ==
            EstimationStatus::Success);
    CHECK(allocations_in([&] {
            for (int k = 0; k < 10; ++k) count_failure(kf.step(y, u));
          }) == 0);
  }
  SUBCASE("UnscentedKalmanFilter on the 10-state parameter-augmented model") {
    const auto model = ampc::make_acceleration_parameter_model(sys);
    auto ukf =
        ampc::make_unscented_kalman_filter<10, 2, 2, Scalar>(model.process(), model.measurement());
    REQUIRE(ukf.configure(Scalar(1e-4) * ampc::Matrix<10, 10, Scalar>::Identity(), r) ==
            EstimationStatus::Success);
    CHECK(allocations_in([&] {
            for (int k = 0; k < 10; ++k) {
              count_failure(ukf.predict(u));
              count_failure(ukf.update(y, u));
              count_failure(ukf.step(y, u));
            }
            const auto a = model.A(decltype(model)::parameters(ukf.state()));
            const auto b = model.B(decltype(model)::parameters(ukf.state()));
            failures += a.allFinite() && b.allFinite() ? 0 : 1;
          }) == 0);
  }
  SUBCASE("EstimateProjection of the 10-state estimate onto the Jury triangle of one axis") {
    const auto model = ampc::make_acceleration_parameter_model(sys);
    const auto jury = ampc::jury_triangle(model, 0, 2);
    REQUIRE(jury.affine);
    ampc::EstimateProjection<10, 3, Scalar> projection;
    REQUIRE(projection.configure(ampc::on_parameters<4>(jury.rows)) == EstimationStatus::Success);
    ampc::Vector<10, Scalar> outside = ampc::Vector<10, Scalar>::Zero();
    outside(4) = Scalar(0.8);  // θ₁ beyond the triangle
    ampc::Vector<10, Scalar> nan_estimate = outside;
    nan_estimate(0) = std::numeric_limits<Scalar>::quiet_NaN();
    const ampc::Matrix<10, 10, Scalar> P = Scalar(0.01) * ampc::Matrix<10, 10, Scalar>::Identity();
    int active = 0;
    EstimationStatus bad = EstimationStatus::Success;
    CHECK(allocations_in([&] {
            for (int k = 0; k < 10; ++k) {
              count_failure(projection.project(outside, P));
              active += projection.active_rows();
              count_failure(projection.project(ampc::Vector<10, Scalar>::Zero(), P));  // inside
            }
            bad = projection.project(nan_estimate, P);
          }) == 0);
    CHECK(active >= 10);  // every projection of the outside estimate moved it
    CHECK(bad == EstimationStatus::NonFiniteInput);
    // The empty set and a non-positive-definite P: statuses, no allocation either.
    ampc::LinearConstraints<3, 10, Scalar> empty;
    empty.G(0, 4) = Scalar(1);
    empty.G(1, 4) = Scalar(-1);
    empty.h << Scalar(-1), Scalar(-1), ampc::infinity<Scalar>;
    REQUIRE(projection.configure(empty) == EstimationStatus::Success);
    EstimationStatus infeasible = EstimationStatus::Success, indefinite = EstimationStatus::Success;
    CHECK(allocations_in([&] {
            infeasible = projection.project(outside, P);
            indefinite = projection.project(outside, -P);
          }) == 0);
    CHECK(infeasible == EstimationStatus::ConstraintsInfeasible);
    CHECK(indefinite == EstimationStatus::CovarianceNotPositiveDefinite);
  }
  CHECK(failures == 0);
}

}  // namespace estimation_allocations_test
