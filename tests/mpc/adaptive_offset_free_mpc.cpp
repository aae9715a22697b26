// AdaptiveOffsetFreeMpc (eq. 8–10 with eq. 13–15): with the configured model it is the
// OffsetFreeMpc step for step; with a changing model each step is the first step of an
// OffsetFreeMpc configured with that model; its validity policy falls back to the last
// accepted model with d̂ still entering the prediction.

#include <ampc/estimation/parameter_augmented_model.hpp>
#include <ampc/mpc/adaptive_offset_free_mpc.hpp>
#include <ampc/mpc/offset_free_mpc.hpp>

#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace mpc_adaptive_offset_free_mpc_test {

namespace {

constexpr int P = 30, M = 5, Nd = 2;
using Adaptive = ampc::AdaptiveOffsetFreeMpc<4, 2, 2, Nd, P, M>;
using OffsetFree = ampc::OffsetFreeMpc<4, 2, 2, Nd, P, M>;
using Model = ampc::DiscreteStateSpace<4, 2, 2>;

ampc::MpcTuning<2, 2> tuning() {
  return ampc::test::pendulum_like_tuning();
}

ampc::Vector<2 * P> reference(int k) {
  return ampc::constant_reference<P>(ampc::Vector<2>(0.3 * std::cos(0.05 * k), -0.2));
}

template <typename R>
double difference(const R& a, const R& b) {
  return std::max({ampc::test::relative_error(a.u, b.u),
                   ampc::test::relative_error(a.delta_u, b.delta_u),
                   ampc::test::relative_error(a.predicted_outputs, b.predicted_outputs)});
}

template <typename R>
bool same(const R& a, const R& b) {
  return a.status == b.status && a.iterations == b.iterations && a.u == b.u &&
         a.delta_u == b.delta_u && a.predicted_outputs == b.predicted_outputs;
}

}  // namespace

TEST_CASE("AdaptiveOffsetFreeMpc with the configured model equals OffsetFreeMpc step for step") {
  const Model sys = ampc::test::pendulum_model<double>(0.01, true);
  const ampc::Matrix<4, Nd> E = sys.B;  // input disturbance
  const auto adaptive = std::make_unique<Adaptive>();
  const auto nominal = std::make_unique<OffsetFree>();
  REQUIRE(adaptive->configure(sys, E, tuning()) == ampc::MpcStatus::Success);
  REQUIRE(nominal->configure(sys, E, tuning()) == ampc::MpcStatus::Success);
  ampc::Vector<4> x = ampc::Vector<4>::Zero();
  ampc::Vector<2> u = ampc::Vector<2>::Zero();
  const ampc::Vector<Nd> d(0.02, -0.01);
  int constrained = 0;
  double worst = 0.0;
  for (int k = 0; k < 80; ++k) {
    CAPTURE(k);
    const auto y_ref = reference(k);
    const auto& ra = adaptive->step(sys.A, sys.B, x, d, y_ref, u);
    const auto& rn = nominal->step(x, d, y_ref, u);
    REQUIRE(ra.status == ampc::MpcStatus::Success);
    REQUIRE(rn.status == ampc::MpcStatus::Success);
    CHECK(ra.model_check == ampc::ModelCheck::Accepted);
    // The first step is the same computation bit for bit; later ones differ only in the QP's
    // unconstrained fast path (H⁻¹g formed once for a constant H, J₀J₀ᵀg after a refactorization).
    if (k == 0) CHECK(same(ra, rn));
    CHECK(ra.iterations == rn.iterations);
    worst = std::max(worst, difference(ra, rn));
    constrained += rn.iterations > 0;
    x = sys.A * x + sys.B * (rn.u + d);
    u = rn.u;
  }
  MESSAGE("largest relative difference to OffsetFreeMpc: " << worst);
  CHECK(worst <= 1e-10);
  CHECK(constrained >= 10);
  CHECK(adaptive->rejected_models() == 0);
}

TEST_CASE("AdaptiveOffsetFreeMpc with a changing model: the first step of a fresh OffsetFreeMpc") {
  const Model sys = ampc::test::pendulum_model<double>(0.01, true);
  const auto params = ampc::make_acceleration_parameter_model(sys);
  const ampc::Matrix<4, Nd> E = sys.B;
  const auto adaptive = std::make_unique<Adaptive>();
  const auto cold = std::make_unique<Adaptive>();
  REQUIRE(adaptive->configure(sys, E, tuning()) == ampc::MpcStatus::Success);
  REQUIRE(cold->configure(sys, E, tuning()) == ampc::MpcStatus::Success);
  ampc::Vector<4> x = ampc::Vector<4>::Zero();
  ampc::Vector<2> u = ampc::Vector<2>::Zero();
  int constrained = 0;
  double worst_warm = 0.0;
  for (int k = 0; k < 40; ++k) {
    CAPTURE(k);
    // θ moves every step: damping (θ₃, θ₄, negative: more damping, stable) and input gains.
    ampc::Vector<6> theta;
    theta << 0.0, 0.0, -0.001 * (k % 7), -0.0005 * (k % 5), 0.0002 * k, -0.0001 * k;
    const ampc::Matrix<4, 4> A = params.A(theta);
    const ampc::Matrix<4, 2> B = params.B(theta);
    const ampc::Vector<Nd> d(0.01 * std::sin(0.2 * k), 0.005);
    const auto y_ref = reference(k);
    const auto fresh = std::make_unique<OffsetFree>();
    Model model = sys;
    model.A = A;
    model.B = B;
    REQUIRE(fresh->configure(model, E, tuning()) == ampc::MpcStatus::Success);
    const auto& rf = fresh->step(x, d, y_ref, u);
    REQUIRE(rf.status == ampc::MpcStatus::Success);
    // Cold (warm start reset before each step): the same computation as the fresh controller.
    cold->reset_warm_start();
    const auto& rc = cold->step(A, B, x, d, y_ref, u);
    CHECK(rc.model_check == ampc::ModelCheck::Accepted);
    CHECK(same(rc, rf));
    // Warm from the previous step's working set: the same optimum.
    const auto& ra = adaptive->step(A, B, x, d, y_ref, u);
    REQUIRE(ra.status == ampc::MpcStatus::Success);
    worst_warm = std::max(worst_warm, difference(ra, rf));
    constrained += rf.iterations > 0;
    x = A * x + B * (rf.u + d);
    u = rf.u;
  }
  MESSAGE("largest relative difference warm vs fresh: " << worst_warm);
  CHECK(worst_warm <= 1e-9);
  CHECK(constrained >= 5);
  CHECK(adaptive->accepted_A() != sys.A);
}

TEST_CASE("AdaptiveOffsetFreeMpc: rejected and non-finite models, bad d̂") {
  const Model sys = ampc::test::pendulum_model<double>(0.01, true);
  const ampc::Matrix<4, Nd> E = sys.B;
  const auto adaptive = std::make_unique<Adaptive>();
  const auto nominal = std::make_unique<OffsetFree>();
  REQUIRE(adaptive->configure(sys, E, tuning()) == ampc::MpcStatus::Success);
  REQUIRE(nominal->configure(sys, E, tuning()) == ampc::MpcStatus::Success);
  const ampc::Vector<4> x(0.02, -0.01, 0.0, 0.005);
  const ampc::Vector<2> u(0.1, -0.05);
  const ampc::Vector<Nd> d(0.05, -0.03);
  const auto y_ref = reference(3);
  // ρ(1.01·A) = 1.01: rejected, the nominal model predicts, d̂ still enters through E.
  const auto& r0 = adaptive->step(1.01 * sys.A, sys.B, x, d, y_ref, u);
  CHECK(r0.model_check == ampc::ModelCheck::Unstable);
  CHECK(same(r0, nominal->step(x, d, y_ref, u)));
  CHECK(adaptive->rejected_models() == 1);
  // d̂ is not dropped on the fallback path: d̂ = 0 predicts other outputs.
  const ampc::Vector<2 * P> predicted_with_d = r0.predicted_outputs;
  const auto& r1 = adaptive->step(1.01 * sys.A, sys.B, x, ampc::Vector<Nd>::Zero(), y_ref, u);
  CHECK((r1.predicted_outputs - predicted_with_d).norm() > 1e-9);

  ampc::Matrix<4, 2> b_nan = sys.B;
  b_nan(2, 0) = std::numeric_limits<double>::quiet_NaN();
  const auto& r2 = adaptive->step(sys.A, b_nan, x, d, y_ref, u);
  CHECK(r2.status == ampc::MpcStatus::InvalidModel);
  CHECK(r2.model_check == ampc::ModelCheck::NonFinite);
  CHECK(r2.u == tuning().input_limits.safe_input(u));
  CHECK(r2.predicted_outputs.allFinite());

  const ampc::Vector<Nd> d_nan(std::numeric_limits<double>::quiet_NaN(), 0.0);
  const auto& r3 = adaptive->step(sys.A, sys.B, x, d_nan, y_ref, u);
  CHECK(r3.status == ampc::MpcStatus::NonFiniteInput);
  CHECK(r3.u.allFinite());
  CHECK(r3.predicted_outputs.allFinite());
}

}  // namespace mpc_adaptive_offset_free_mpc_test
