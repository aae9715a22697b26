// AdaptiveMpc (eq. 8–10): equals the nominal MPC step for step at θ = 0, removes the
// model-mismatch error with the true θ, rejects bad models.

#include <ampc/estimation/parameter_augmented_model.hpp>
#include <ampc/mpc/adaptive_mpc.hpp>
#include <ampc/mpc/linear_mpc.hpp>

#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace mpc_adaptive_mpc_test {

namespace {

constexpr int P = 70, M = 10;

template <typename Scalar>
ampc::MpcTuning<2, 2, Scalar> paper_tuning() {
  ampc::MpcTuning<2, 2, Scalar> tuning;
  tuning.Q = Scalar(10) * ampc::Matrix<2, 2, Scalar>::Identity();
  tuning.R = Scalar(80) * ampc::Matrix<2, 2, Scalar>::Identity();
  tuning.input_limits.u_min = ampc::Vector<2, Scalar>::Constant(Scalar(-0.45));
  tuning.input_limits.u_max = ampc::Vector<2, Scalar>::Constant(Scalar(0.45));
  tuning.input_limits.du_min = ampc::Vector<2, Scalar>::Constant(Scalar(-0.01));
  tuning.input_limits.du_max = ampc::Vector<2, Scalar>::Constant(Scalar(0.01));
  return tuning;
}

/// Circular reference of radius 0.3 m and period 4 s, previewed over the horizon.
template <typename Scalar>
ampc::Vector<2 * P, Scalar> circle(int k) {
  ampc::Vector<2 * P, Scalar> y_ref;
  for (int j = 0; j < P; ++j) {
    const double t = 0.01 * (k + j);
    y_ref(2 * j) = static_cast<Scalar>(0.3 * std::cos(2 * 3.14159265358979 * t / 4));
    y_ref(2 * j + 1) = static_cast<Scalar>(0.3 * std::sin(2 * 3.14159265358979 * t / 4));
  }
  return y_ref;
}

template <typename Scalar>
void check_equals_nominal(double tolerance) {
  const auto sys = ampc::test::pendulum_model<Scalar>(Scalar(0.01), true);
  const auto model = ampc::make_acceleration_parameter_model(sys);
  const auto nominal = std::make_unique<ampc::LinearMpc<4, 2, 2, P, M, Scalar>>();
  const auto adaptive = std::make_unique<ampc::AdaptiveMpc<4, 2, 2, P, M, Scalar>>();
  REQUIRE(nominal->configure(sys, paper_tuning<Scalar>()) == ampc::MpcStatus::Success);
  REQUIRE(adaptive->configure(sys, paper_tuning<Scalar>()) == ampc::MpcStatus::Success);
  const ampc::Vector<6, Scalar> theta = ampc::Vector<6, Scalar>::Zero();
  ampc::Vector<4, Scalar> x = ampc::Vector<4, Scalar>::Zero();
  ampc::Vector<2, Scalar> u = ampc::Vector<2, Scalar>::Zero();
  int constrained = 0;
  for (int k = 0; k < 150; ++k) {
    CAPTURE(k);
    const auto y_ref = circle<Scalar>(k);
    const auto& rn = nominal->step(x, y_ref, u);
    const auto& ra = adaptive->step(model.A(theta), model.B(theta), x, y_ref, u);
    REQUIRE(rn.status == ampc::MpcStatus::Success);
    REQUIRE(ra.status == ampc::MpcStatus::Success);
    CHECK(ampc::test::relative_error(ra.delta_u, rn.delta_u) <= tolerance);
    CHECK(ampc::test::relative_error(ra.u, rn.u) <= tolerance);
    CHECK(ampc::test::relative_error(ra.predicted_outputs, rn.predicted_outputs) <= tolerance);
    CHECK(ra.iterations == rn.iterations);
    constrained += rn.iterations > 0 ? 1 : 0;
    x = sys.A * x + sys.B * rn.u;
    u = rn.u;
  }
  CHECK(constrained > 10);  // the Δu limits were active at the start of the circle
  CHECK(ampc::test::relative_error(adaptive->hessian(), nominal->hessian()) == 0.0);
}

}  // namespace

TEST_CASE("AdaptiveMpc with θ = 0 equals LinearMpc step for step (pendulum, limits active)") {
  check_equals_nominal<double>(1e-10);
}

TEST_CASE("AdaptiveMpc with θ = 0 equals LinearMpc step for step: float") {
  check_equals_nominal<float>(1e-4);
}

TEST_CASE("AdaptiveMpc with the true θ removes the model-mismatch error of the nominal MPC") {
  const auto sys = ampc::test::pendulum_model<double>(0.01, true);
  const auto model = ampc::make_acceleration_parameter_model(sys);
  // The plant: eq. 8 with θ acting on the accelerations (damping and input gain change).
  ampc::Vector<6> theta;
  theta << 0.0, 0.0, -0.01, -0.01, 0.004, 0.003;
  const ampc::Matrix<4, 4> A_true = model.A(theta);
  const ampc::Matrix<4, 2> B_true = model.B(theta);
  const auto tuning = paper_tuning<double>();
  const auto nominal = std::make_unique<ampc::LinearMpc<4, 2, 2, P, M>>();
  const auto adaptive = std::make_unique<ampc::AdaptiveMpc<4, 2, 2, P, M>>();
  REQUIRE(nominal->configure(sys, tuning) == ampc::MpcStatus::Success);
  REQUIRE(adaptive->configure(sys, tuning) == ampc::MpcStatus::Success);
  const ampc::Vector<2> target(0.2, -0.1);
  const auto y_ref = ampc::constant_reference<P>(target);
  const auto run = [&](auto&& controller) {
    ampc::Vector<4> x = ampc::Vector<4>::Zero();
    ampc::Vector<2> u = ampc::Vector<2>::Zero();
    for (int k = 0; k < 1500; ++k) {
      u = controller(x, u);
      x = A_true * x + B_true * u;
    }
    return ampc::Vector<2>(sys.C * x + sys.D * u);  // C, D are not uncertain (eq. 9)
  };
  const ampc::Vector<2> y_nominal = run([&](const auto& x, const auto& u) {
    const auto& r = nominal->step(x, y_ref, u);
    REQUIRE(r.status == ampc::MpcStatus::Success);
    return r.u;
  });
  const ampc::Vector<2> y_adaptive = run([&](const auto& x, const auto& u) {
    const auto& r = adaptive->step(A_true, B_true, x, y_ref, u);
    REQUIRE(r.status == ampc::MpcStatus::Success);
    return r.u;
  });
  MESSAGE("steady-state error: nominal " << (y_nominal - target).norm() << ", adaptive "
                                         << (y_adaptive - target).norm());
  CHECK((y_nominal - target).norm() >= 5e-3);
  CHECK((y_adaptive - target).norm() <= 1e-6);
}

TEST_CASE("AdaptiveMpc: non-finite models give InvalidModel; overflowing ones are rejected") {
  const auto sys = ampc::test::pendulum_model<double>(0.01, true);
  using Mpc = ampc::AdaptiveMpc<4, 2, 2, P, M>;
  const auto mpc = std::make_unique<Mpc>();
  const ampc::Vector<4> x = ampc::Vector<4>::Constant(0.01);
  const auto y_ref = ampc::constant_reference<P>(ampc::Vector<2>(0.1, 0.1));
  const ampc::Vector<2> u(0.1, -0.2);
  CHECK(mpc->step(sys.A, sys.B, x, y_ref, u).status == ampc::MpcStatus::NotConfigured);
  REQUIRE(mpc->configure(sys, paper_tuning<double>()) == ampc::MpcStatus::Success);
  ampc::Matrix<4, 4> A_nan = sys.A;
  A_nan(2, 0) = std::numeric_limits<double>::quiet_NaN();
  const auto& r1 = mpc->step(A_nan, sys.B, x, y_ref, u);
  CHECK(r1.status == ampc::MpcStatus::InvalidModel);
  CHECK(r1.model_check == ampc::ModelCheck::NonFinite);
  CHECK(r1.u == u);
  CHECK(r1.predicted_outputs.allFinite());
  // 1e10·A is finite but (1e10)^70 overflows the prediction. Under the default validity policy
  // its spectral radius (1e10) rejects it before the prediction is built: the step predicts
  // with the nominal model and succeeds (tests/mpc/model_validity.cpp checks that result).
  const auto& r2 = mpc->step(1e10 * sys.A, sys.B, x, y_ref, u);
  CHECK(r2.model_check == ampc::ModelCheck::Unstable);
  CHECK(r2.status == ampc::MpcStatus::Success);
  CHECK(r2.u.allFinite());
  // With the policy disabled (the paper's eq. 8–10 as written) the overflow is InvalidModel.
  Mpc::ValidityPolicy off;
  off.enabled = false;
  REQUIRE(mpc->set_validity_policy(off));
  const auto& r3 = mpc->step(1e10 * sys.A, sys.B, x, y_ref, u);
  CHECK(r3.status == ampc::MpcStatus::InvalidModel);
  CHECK(r3.u == u);
  CHECK(r3.predicted_outputs.allFinite());
  const auto& r4 = mpc->step(sys.A, sys.B, x, y_ref, u);
  CHECK(r4.status == ampc::MpcStatus::Success);
  CHECK(r4.u.allFinite());
}

TEST_CASE("AdaptiveMpc: the domain is judged before NaN and before the model is used") {
  const auto sys = ampc::test::pendulum_model<double>(0.01, true);
  const auto mpc = std::make_unique<ampc::AdaptiveMpc<4, 2, 2, P, M>>();
  REQUIRE(mpc->configure(sys, paper_tuning<double>()) == ampc::MpcStatus::Success);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double outside = 4 * ampc::NumericDomain<double>::max_magnitude;
  const ampc::Vector<2> u(0.1, -0.2);
  ampc::Vector<4> x_nan = ampc::Vector<4>::Constant(0.01);
  x_nan(1) = nan;
  auto y_outside = ampc::constant_reference<P>(ampc::Vector<2>(0.1, 0.1));
  y_outside(7) = outside;
  const ampc::Matrix<4, 4> A_changed = 1.001 * sys.A;  // an accepted model if it were used
  // A NaN state beside a reference outside the domain: InvalidInput before the model is judged
  // (no rejection counted).
  const auto& r1 = mpc->step(A_changed, sys.B, x_nan, y_outside, u);
  CHECK(r1.status == ampc::MpcStatus::InvalidInput);
  CHECK(r1.u == u);
  CHECK(mpc->rejected_models() == 0);
  // The NaN alone: NonFiniteInput; the reference alone: InvalidInput.
  const auto y_ref = ampc::constant_reference<P>(ampc::Vector<2>(0.1, 0.1));
  CHECK(mpc->step(A_changed, sys.B, x_nan, y_ref, u).status == ampc::MpcStatus::NonFiniteInput);
  const ampc::Vector<4> x = ampc::Vector<4>::Constant(0.01);
  CHECK(mpc->step(A_changed, sys.B, x, y_outside, u).status == ampc::MpcStatus::InvalidInput);
  CHECK(mpc->step(A_changed, sys.B, x, y_ref, u).status == ampc::MpcStatus::Success);
}

}  // namespace mpc_adaptive_mpc_test
