// The model validity policy of the adaptive MPC (mpc/model_validity.hpp): a rejected model is
// not used, and the step is then exactly the step of a LinearMpc configured with the last
// accepted model (same x̂, Y_d, u_prev, same warm start and factorization history); the box;
// the policy disabled; an unstable nominal model; invalid policies; NaN and overflowing models.
// The pendulum model's ZOH A has spectral radius exactly 1 (undamped, simple eigenvalues
// e^{±iωΔt}), so s·A has spectral radius s: the unstable models below have a closed-form
// radius.

#include <ampc/mpc/adaptive_mpc.hpp>
#include <ampc/mpc/linear_mpc.hpp>

#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace mpc_model_validity_test {

namespace {

constexpr int P = 30, M = 5;
using Adaptive = ampc::AdaptiveMpc<4, 2, 2, P, M>;
using Linear = ampc::LinearMpc<4, 2, 2, P, M>;
using Model = ampc::DiscreteStateSpace<4, 2, 2>;
using ampc::ModelCheck;
using ampc::MpcStatus;

ampc::MpcTuning<2, 2> tuning() {
  return ampc::test::pendulum_like_tuning();
}

Model with(const Model& nominal, const ampc::Matrix<4, 4>& A, const ampc::Matrix<4, 2>& B) {
  Model m = nominal;
  m.A = A;
  m.B = B;
  return m;
}

/// One sample's controller inputs; the reference is far enough that the Δu limits bind.
struct Sample {
  ampc::Vector<4> x;
  ampc::Vector<2> u_prev;
  ampc::Vector<2 * P> y_ref;
};

Sample sample(int k) {
  Sample s;
  s.x << 0.01 * k, -0.02, 0.003 * k, 0.01;
  s.u_prev << 0.05 - 0.01 * k, -0.1;
  s.y_ref = ampc::constant_reference<P>(ampc::Vector<2>(0.3 + 0.01 * k, -0.2));
  return s;
}

/// Bit-for-bit the same step.
template <typename R>
void check_same(const R& a, const R& b) {
  CHECK(a.status == b.status);
  CHECK(a.qp_status == b.qp_status);
  CHECK(a.iterations == b.iterations);
  CHECK(a.u == b.u);
  CHECK(a.delta_u == b.delta_u);
  CHECK(a.predicted_outputs == b.predicted_outputs);
}

struct Fixture {
  Model sys = ampc::test::pendulum_model<double>(0.01, true);
  std::unique_ptr<Adaptive> adaptive = std::make_unique<Adaptive>();
  std::unique_ptr<Linear> linear = std::make_unique<Linear>();
};

}  // namespace

TEST_CASE(
    "model validity: a rejected model gives exactly the LinearMpc step of the last accepted") {
  Fixture f;
  REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
  CHECK(f.adaptive->model_radius_bound() == 1.0 + 1e-4);  // ρ(A₀) = 1 is below the default
  CHECK(f.adaptive->accepted_A() == f.sys.A);
  CHECK(f.adaptive->rejected_models() == 0);
  const ampc::Matrix<4, 4> unstable = 1.01 * f.sys.A;  // ρ = 1.01
  int constrained = 0;

  // Step 0: rejected → the nominal model, as a LinearMpc on the nominal model.
  REQUIRE(f.linear->configure(f.sys, tuning()) == MpcStatus::Success);
  const Sample s0 = sample(0);
  const auto& r0 = f.adaptive->step(unstable, f.sys.B, s0.x, s0.y_ref, s0.u_prev);
  CHECK(r0.model_check == ModelCheck::Unstable);
  CHECK(r0.status == MpcStatus::Success);
  check_same(r0, f.linear->step(s0.x, s0.y_ref, s0.u_prev));
  CHECK(f.adaptive->rejected_models() == 1);
  CHECK(f.adaptive->accepted_A() == f.sys.A);
  constrained += r0.iterations > 0;

  // Step 1: an accepted, different model (ρ = 0.99, input gain +10 %) → LinearMpc of it.
  const ampc::Matrix<4, 4> A1 = 0.99 * f.sys.A;
  const ampc::Matrix<4, 2> B1 = 1.1 * f.sys.B;
  const auto accepted = std::make_unique<Linear>();
  REQUIRE(accepted->configure(with(f.sys, A1, B1), tuning()) == MpcStatus::Success);
  const Sample s1 = sample(1);
  const auto& r1 = f.adaptive->step(A1, B1, s1.x, s1.y_ref, s1.u_prev);
  CHECK(r1.model_check == ModelCheck::Accepted);
  // A fresh LinearMpc is cold; the adaptive step is warm from step 0's working set: the same
  // optimum, not necessarily the same iterations. Reset the warm start for a bitwise
  // comparison (the factorization history is the same: H(A1, B1) factorized once, one solve).
  f.adaptive->reset_warm_start();
  const auto& r1_cold = f.adaptive->step(A1, B1, s1.x, s1.y_ref, s1.u_prev);
  check_same(r1_cold, accepted->step(s1.x, s1.y_ref, s1.u_prev));
  CHECK(f.adaptive->accepted_A() == A1);
  CHECK(f.adaptive->accepted_B() == B1);
  constrained += r1_cold.iterations > 0;

  // Steps 2–4: rejected (unstable A, then an unstable A with another B) → (A1, B1), exactly
  // as the LinearMpc of (A1, B1) continues (warm start and H⁻¹ fast path in step).
  for (int k = 2; k < 5; ++k) {
    CAPTURE(k);
    const Sample s = sample(k);
    const ampc::Matrix<4, 2> Bk = k == 3 ? ampc::Matrix<4, 2>(0.5 * f.sys.B) : f.sys.B;
    const auto& r = f.adaptive->step(unstable, Bk, s.x, s.y_ref, s.u_prev);
    CHECK(r.model_check == ModelCheck::Unstable);
    check_same(r, accepted->step(s.x, s.y_ref, s.u_prev));
    constrained += r.iterations > 0;
  }
  CHECK(f.adaptive->rejected_models() == 4);
  CHECK(f.adaptive->accepted_A() == A1);
  CHECK(constrained >= 2);  // the QP's limits were active, not only the unconstrained path
  // The Hessian is still the accepted model's.
  CHECK(ampc::test::relative_error(f.adaptive->hessian(), accepted->hessian()) == 0.0);
}

TEST_CASE("model validity: a long run equals a LinearMpc reconfigured at every accepted model") {
  // Accepted and rejected models alternate irregularly; the shadow LinearMpc is reconfigured
  // (cold) at each accepted model, so the two agree to the QP's accuracy, not bitwise.
  Fixture f;
  REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
  REQUIRE(f.linear->configure(f.sys, tuning()) == MpcStatus::Success);
  long rejected = 0;
  ampc::Vector<4> x = ampc::Vector<4>::Zero();
  ampc::Vector<2> u = ampc::Vector<2>::Zero();
  for (int k = 0; k < 60; ++k) {
    CAPTURE(k);
    const double damping = 0.995 - 0.0001 * k;
    const bool stable = (k * 7) % 5 < 2;
    const ampc::Matrix<4, 4> A = (stable ? damping : 1.0 + 0.001 * (k % 4 + 1)) * f.sys.A;
    const ampc::Matrix<4, 2> B = (1.0 + 0.002 * k) * f.sys.B;
    if (stable) {
      REQUIRE(f.linear->configure(with(f.sys, A, B), tuning()) == MpcStatus::Success);
    } else {
      ++rejected;
    }
    const auto y_ref = ampc::constant_reference<P>(ampc::Vector<2>(0.3 * std::cos(0.1 * k), 0.2));
    const auto& ra = f.adaptive->step(A, B, x, y_ref, u);
    const auto& rl = f.linear->step(x, y_ref, u);
    REQUIRE(ra.status == MpcStatus::Success);
    CHECK(ra.model_check == (stable ? ModelCheck::Accepted : ModelCheck::Unstable));
    CHECK(ampc::test::relative_error(ra.u, rl.u) <= 1e-9);
    CHECK(ampc::test::relative_error(ra.predicted_outputs, rl.predicted_outputs) <= 1e-9);
    x = f.sys.A * x + f.sys.B * ra.u;
    u = ra.u;
  }
  CHECK(f.adaptive->rejected_models() == rejected);
  CHECK(rejected >= 30);
}

TEST_CASE("model validity: the box around the nominal model") {
  Fixture f;
  Adaptive::ValidityPolicy policy;
  policy.max_state_deviation(2, 2) = 0.05;  // one bounded entry, the others +∞
  policy.max_input_deviation = ampc::Matrix<4, 2>::Constant(0.01);
  REQUIRE(f.adaptive->set_validity_policy(policy));
  REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
  REQUIRE(f.linear->configure(f.sys, tuning()) == MpcStatus::Success);
  const Sample s = sample(0);

  ampc::Matrix<4, 4> outside = f.sys.A;
  outside(2, 2) -= 0.06;  // more damping: stable, but outside the box
  const auto& r0 = f.adaptive->step(outside, f.sys.B, s.x, s.y_ref, s.u_prev);
  CHECK(r0.model_check == ModelCheck::OutsideBox);
  check_same(r0, f.linear->step(s.x, s.y_ref, s.u_prev));

  ampc::Matrix<4, 2> b_outside = f.sys.B;
  b_outside(3, 1) += 0.011;
  const auto& r1 = f.adaptive->step(f.sys.A, b_outside, s.x, s.y_ref, s.u_prev);
  CHECK(r1.model_check == ModelCheck::OutsideBox);
  check_same(r1, f.linear->step(s.x, s.y_ref, s.u_prev));
  CHECK(f.adaptive->rejected_models() == 2);

  ampc::Matrix<4, 4> inside = f.sys.A;
  inside(2, 2) -= 0.04;  // within 0.05 (and stable: more damping)
  ampc::Matrix<4, 2> b_inside = f.sys.B;
  b_inside(3, 1) += 0.009;
  b_inside(0, 0) -= 0.01;  // |ΔB| = 0.01 is on the bound: allowed (≤)
  const auto& r2 = f.adaptive->step(inside, b_inside, s.x, s.y_ref, s.u_prev);
  CHECK(r2.model_check == ModelCheck::Accepted);
  CHECK(f.adaptive->accepted_B() == b_inside);

  // An entry with no box bound may move freely; an unstable model inside the box is Unstable.
  ampc::Matrix<4, 4> unbounded = 0.98 * f.sys.A;
  unbounded(2, 2) = f.sys.A(2, 2);  // the bounded entry kept
  CHECK(f.adaptive->step(unbounded, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::Accepted);
  ampc::Matrix<4, 4> unstable = 1.01 * f.sys.A;
  unstable(2, 2) = f.sys.A(2, 2);
  CHECK(f.adaptive->step(unstable, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::Unstable);
  CHECK(f.adaptive->rejected_models() == 3);
}

TEST_CASE("model validity: disabled, every finite model is used (the old behaviour)") {
  Fixture f;
  Adaptive::ValidityPolicy off;
  off.enabled = false;
  REQUIRE(f.adaptive->set_validity_policy(off));
  REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
  const ampc::Matrix<4, 4> unstable = 1.01 * f.sys.A;
  REQUIRE(f.linear->configure(with(f.sys, unstable, f.sys.B), tuning()) == MpcStatus::Success);
  const Sample s = sample(0);
  const auto& r = f.adaptive->step(unstable, f.sys.B, s.x, s.y_ref, s.u_prev);
  CHECK(r.model_check == ModelCheck::Accepted);
  check_same(r, f.linear->step(s.x, s.y_ref, s.u_prev));
  CHECK(f.adaptive->accepted_A() == unstable);
  CHECK(f.adaptive->rejected_models() == 0);
  // The box is ignored too.
  off.max_state_deviation.setZero();
  REQUIRE(f.adaptive->set_validity_policy(off));
  CHECK(f.adaptive->step(0.5 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::Accepted);
}

TEST_CASE("model validity: an unstable nominal model is never rejected (the bound is raised)") {
  Fixture f;
  const Sample s = sample(0);
  SUBCASE("ρ(A₀) = 1.02 above the default 1 + 1e-4") {
    const Model nominal = with(f.sys, 1.02 * f.sys.A, f.sys.B);
    REQUIRE(f.adaptive->configure(nominal, tuning()) == MpcStatus::Success);
    const double bound = f.adaptive->model_radius_bound();
    // ρ(A₀) to the resolution of its double eigenvalues (the two axes are equal): ~1e-7.
    CHECK(std::abs(bound - 1.02 * (1.0 + 1e-4)) <= 1e-6);
    CHECK(f.adaptive->step(nominal.A, nominal.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Accepted);
    CHECK(f.adaptive->step(1.0201 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Accepted);
    CHECK(f.adaptive->step(1.021 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Unstable);
  }
  SUBCASE("a bound below 1 is raised to ρ(A₀), not lowered below it") {
    // Before the fix the bound became ρ(A₀)·0.9 = 0.9 and the nominal model was rejected.
    Adaptive::ValidityPolicy strict;
    strict.max_spectral_radius = 0.9;
    REQUIRE(f.adaptive->set_validity_policy(strict));
    REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
    CHECK(f.adaptive->model_radius_bound() >= 1.0);
    CHECK(f.adaptive->model_radius_bound() <= 1.0 + 1e-6);
    CHECK(f.adaptive->step(f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Accepted);
    CHECK(f.adaptive->step(1.001 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Unstable);
    // A nominal model inside the bound keeps it: 0.8·A with the bound 0.9.
    REQUIRE(f.adaptive->configure(with(f.sys, 0.8 * f.sys.A, f.sys.B), tuning()) ==
            MpcStatus::Success);
    CHECK(f.adaptive->model_radius_bound() == 0.9);
    CHECK(f.adaptive->step(0.85 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Accepted);
    CHECK(f.adaptive->step(0.95 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Unstable);
  }
  SUBCASE("two double integrators: a four-fold eigenvalue 1 the test cannot resolve at 1e-4") {
    Model carts = f.sys;
    carts.A.setIdentity();
    carts.A(0, 2) = carts.A(1, 3) = 0.01;
    carts.B << 5e-5, 0, 0, 5e-5, 0.01, 0, 0, 0.01;
    carts.C.setZero();
    carts.C(0, 0) = carts.C(1, 1) = 1.0;
    carts.D.setZero();
    REQUIRE(f.adaptive->configure(carts, tuning()) == MpcStatus::Success);
    MESSAGE("radius bound for two double integrators: " << f.adaptive->model_radius_bound());
    CHECK(f.adaptive->model_radius_bound() >= 1.0);
    CHECK(f.adaptive->model_radius_bound() <= 1.01);
    CHECK(f.adaptive->step(carts.A, carts.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Accepted);
    CHECK(f.adaptive->step(1.02 * carts.A, carts.B, s.x, s.y_ref, s.u_prev).model_check ==
          ModelCheck::Unstable);
  }
}

TEST_CASE("model validity: invalid policies are refused and change nothing") {
  Fixture f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double radius : {0.0, -1.0, nan, inf}) {
    CAPTURE(radius);
    Adaptive::ValidityPolicy bad;
    bad.max_spectral_radius = radius;
    CHECK_FALSE(bad.is_valid());
    CHECK_FALSE(f.adaptive->set_validity_policy(bad));
  }
  Adaptive::ValidityPolicy bad_box;
  bad_box.max_state_deviation(1, 3) = -0.1;
  CHECK_FALSE(f.adaptive->set_validity_policy(bad_box));
  bad_box.max_state_deviation(1, 3) = nan;
  CHECK_FALSE(f.adaptive->set_validity_policy(bad_box));
  Adaptive::ValidityPolicy bad_input_box;
  bad_input_box.max_input_deviation(0, 1) = nan;
  CHECK_FALSE(f.adaptive->set_validity_policy(bad_input_box));
  CHECK(f.adaptive->validity_policy().enabled);
  CHECK(f.adaptive->validity_policy().max_spectral_radius == 1.0 + 1e-4);
  CHECK(f.adaptive->validity_policy().max_state_deviation.array().isInf().all());

  // A zero box is valid (only the nominal model passes); a policy set after configure takes
  // effect with a recomputed bound.
  Adaptive::ValidityPolicy zero_box;
  zero_box.max_state_deviation.setZero();
  CHECK(zero_box.is_valid());
  REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
  const Sample s = sample(0);
  CHECK(f.adaptive->step(1.01 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::Unstable);
  Adaptive::ValidityPolicy loose;
  loose.max_spectral_radius = 1.5;
  REQUIRE(f.adaptive->set_validity_policy(loose));
  CHECK(f.adaptive->model_radius_bound() == 1.5);
  CHECK(f.adaptive->step(1.01 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::Accepted);
  CHECK(f.adaptive->step(1.6 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::Unstable);
  CHECK(ampc::to_string(ModelCheck::OutsideBox) == std::string("OutsideBox"));
  CHECK(ampc::to_string(ModelCheck::NonFinite) == std::string("NonFinite"));
}

TEST_CASE("model validity: NaN and overflowing models give InvalidModel; the fallback survives") {
  Fixture f;
  REQUIRE(f.adaptive->configure(f.sys, tuning()) == MpcStatus::Success);
  REQUIRE(f.linear->configure(f.sys, tuning()) == MpcStatus::Success);
  const auto safe = tuning().input_limits;
  const Sample s = sample(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  ampc::Matrix<4, 4> a_nan = f.sys.A;
  a_nan(2, 0) = nan;
  const auto& r0 = f.adaptive->step(a_nan, f.sys.B, s.x, s.y_ref, s.u_prev);
  CHECK(r0.status == MpcStatus::InvalidModel);
  CHECK(r0.model_check == ModelCheck::NonFinite);
  CHECK(r0.u == safe.safe_input(s.u_prev));
  CHECK(r0.u.allFinite());
  CHECK(r0.predicted_outputs.allFinite());
  ampc::Matrix<4, 2> b_inf = f.sys.B;
  b_inf(3, 1) = std::numeric_limits<double>::infinity();
  CHECK(f.adaptive->step(f.sys.A, b_inf, s.x, s.y_ref, s.u_prev).model_check ==
        ModelCheck::NonFinite);
  CHECK(f.adaptive->rejected_models() == 0);  // non-finite models fail, they are not counted

  // 1e200·B is outside the numeric domain: refused before the model is used.
  const auto& r_out = f.adaptive->step(f.sys.A, 1e200 * f.sys.B, s.x, s.y_ref, s.u_prev);
  CHECK(r_out.status == MpcStatus::InvalidInput);
  CHECK(r_out.u == safe.safe_input(s.u_prev));
  CHECK(f.adaptive->accepted_B() == f.sys.B);
  CHECK(f.adaptive->rejected_models() == 0);
  // A finite model inside the domain whose prediction leaves it: stable A, the largest entry of
  // B at the domain's edge (H = ΘᵀQΘ ≈ 7e305, finite but outside the domain the QP is solved
  // in). It passes the policy, so the rebuild fails: InvalidModel, and the last accepted model
  // is restored for later rejected models.
  const ampc::Matrix<4, 2> b_huge =
      ampc::NumericDomain<double>::max_magnitude / f.sys.B.cwiseAbs().maxCoeff() * f.sys.B;
  const auto& r1 = f.adaptive->step(f.sys.A, b_huge, s.x, s.y_ref, s.u_prev);
  CHECK(r1.status == MpcStatus::InvalidModel);
  CHECK(r1.model_check == ModelCheck::NonFinite);  // the prediction is not usable
  CHECK(r1.u == safe.safe_input(s.u_prev));
  CHECK(r1.predicted_outputs.allFinite());
  CHECK(f.adaptive->accepted_B() == f.sys.B);
  CHECK(ampc::test::relative_error(f.adaptive->hessian(), f.linear->hessian()) == 0.0);

  // A rejected model now predicts with the nominal model: exactly the LinearMpc step.
  const auto& r2 = f.adaptive->step(1.05 * f.sys.A, f.sys.B, s.x, s.y_ref, s.u_prev);
  CHECK(r2.model_check == ModelCheck::Unstable);
  CHECK(r2.status == MpcStatus::Success);
  check_same(r2, f.linear->step(s.x, s.y_ref, s.u_prev));
  CHECK(f.adaptive->rejected_models() == 1);
}

}  // namespace mpc_model_validity_test
