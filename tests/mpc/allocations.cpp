// Every step of the three controllers is allocation-free (global new counter and
// EIGEN_RUNTIME_NO_MALLOC), on the solved path and on the failure paths (for AdaptiveMpc also
// rejected, non-finite and overflowing models), double and float.

#include <ampc/mpc/mpc.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <cmath>
#include <limits>
#include <memory>

namespace mpc_allocations_test {

namespace {

constexpr int P = 70, M = 10;

template <typename Scalar>
ampc::MpcTuning<2, 2, Scalar> tuning_with_limits() {
  ampc::MpcTuning<2, 2, Scalar> tuning;
  tuning.Q = Scalar(10) * ampc::Matrix<2, 2, Scalar>::Identity();
  tuning.R = Scalar(80) * ampc::Matrix<2, 2, Scalar>::Identity();
  tuning.input_limits.u_min = ampc::Vector<2, Scalar>::Constant(Scalar(-0.45));
  tuning.input_limits.u_max = ampc::Vector<2, Scalar>::Constant(Scalar(0.45));
  tuning.input_limits.du_min = ampc::Vector<2, Scalar>::Constant(Scalar(-0.01));
  tuning.input_limits.du_max = ampc::Vector<2, Scalar>::Constant(Scalar(0.01));
  return tuning;
}

/// Runs 30 closed-loop steps of @p step(x, y_ref, u) and a NaN-state step with the heap
/// locked, and returns the number of allocations; also counts the QP iterations seen.
template <typename Scalar, typename Step>
long count_allocations(const ampc::DiscreteStateSpace<4, 2, 2, Scalar>& sys, Step&& step,
                       int& iterations) {
  ampc::Vector<4, Scalar> x = ampc::Vector<4, Scalar>::Zero();
  ampc::Vector<2, Scalar> u = ampc::Vector<2, Scalar>::Zero();
  const auto y_ref =
      ampc::constant_reference<P>(ampc::Vector<2, Scalar>(Scalar(0.3), Scalar(-0.2)));
  ampc::Vector<4, Scalar> bad_x = x;
  bad_x(0) = std::numeric_limits<Scalar>::quiet_NaN();
  bool all_ok = true;
  iterations = 0;
  const ampc::test::AllocationScope scope;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 30; ++k) {
    const auto& r = step(x, y_ref, u);
    all_ok = all_ok && r.status == ampc::MpcStatus::Success;
    iterations += r.iterations;
    x = sys.A * x + sys.B * r.u;
    u = r.u;
  }
  const auto& failed = step(bad_x, y_ref, u);
  all_ok = all_ok && failed.status == ampc::MpcStatus::NonFiniteInput;
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(all_ok);
  return scope.count();
}

}  // namespace

TEST_CASE_TEMPLATE("LinearMpc, OffsetFreeMpc, AdaptiveMpc: step is allocation-free", Scalar, double,
                   float) {
  const auto sys = ampc::test::pendulum_model<Scalar>(Scalar(0.01), true);
  const auto tuning = tuning_with_limits<Scalar>();
  int iterations = 0;

  const auto linear = std::make_unique<ampc::LinearMpc<4, 2, 2, P, M, Scalar>>();
  REQUIRE(linear->configure(sys, tuning) == ampc::MpcStatus::Success);
  CHECK(count_allocations(
            sys,
            [&](const auto& x, const auto& y, const auto& u) -> const auto& {
              return linear->step(x, y, u);
            },
            iterations) == 0);
  CHECK(iterations > 0);  // the constrained path ran

  const auto offset_free = std::make_unique<ampc::OffsetFreeMpc<4, 2, 2, 2, P, M, Scalar>>();
  REQUIRE(offset_free->configure(sys, sys.B, tuning) == ampc::MpcStatus::Success);
  const ampc::Vector<2, Scalar> d(Scalar(0.01), Scalar(-0.02));
  CHECK(count_allocations(
            sys,
            [&](const auto& x, const auto& y, const auto& u) -> const auto& {
              return offset_free->step(x, d, y, u);
            },
            iterations) == 0);
  CHECK(iterations > 0);

  const auto adaptive = std::make_unique<ampc::AdaptiveMpc<4, 2, 2, P, M, Scalar>>();
  REQUIRE(adaptive->configure(sys, tuning) == ampc::MpcStatus::Success);
  ampc::Matrix<4, 4, Scalar> A = sys.A;
  A(2, 2) -= Scalar(0.001);
  CHECK(count_allocations(
            sys,
            [&](const auto& x, const auto& y, const auto& u) -> const auto& {
              return adaptive->step(A, sys.B, x, y, u);
            },
            iterations) == 0);
  CHECK(iterations > 0);

  // The model validity policy: rejected (unstable) models predict with the last accepted one,
  // a non-finite model fails and a huge one (outside the numeric domain) is refused; none of
  // these paths allocates.
  const ampc::Matrix<4, 4, Scalar> unstable = Scalar(1.01) * sys.A;  // ρ = 1.01
  CHECK(count_allocations(
            sys,
            [&](const auto& x, const auto& y, const auto& u) -> const auto& {
              return adaptive->step(unstable, sys.B, x, y, u);
            },
            iterations) == 0);
  CHECK(adaptive->rejected_models() >= 31);
  CHECK(adaptive->result().model_check == ampc::ModelCheck::Unstable);
  ampc::Matrix<4, 4, Scalar> nan_model = sys.A;
  nan_model(2, 0) = std::numeric_limits<Scalar>::quiet_NaN();
  // B's largest entry at the numeric domain's edge: H = ΘᵀQΘ leaves the domain (in double and
  // float), so the rebuilt prediction is refused.
  const ampc::Matrix<4, 2, Scalar> overflowing =
      ampc::NumericDomain<Scalar>::max_magnitude / sys.B.cwiseAbs().maxCoeff() * sys.B;
  const ampc::Vector<4, Scalar> x0 = ampc::Vector<4, Scalar>::Constant(Scalar(0.01));
  const auto y0 = ampc::constant_reference<P>(ampc::Vector<2, Scalar>(Scalar(0.3), Scalar(0)));
  const ampc::Vector<2, Scalar> u0 = ampc::Vector<2, Scalar>::Zero();
  ampc::MpcStatus statuses[3] = {};
  {
    const ampc::test::AllocationScope scope;
    Eigen::internal::set_is_malloc_allowed(false);
    statuses[0] = adaptive->step(nan_model, sys.B, x0, y0, u0).status;
    statuses[1] = adaptive->step(sys.A, overflowing, x0, y0, u0).status;
    statuses[2] = adaptive->step(unstable, sys.B, x0, y0, u0).status;
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(scope.count() == 0);
  }
  CHECK(statuses[0] == ampc::MpcStatus::InvalidModel);
  CHECK(statuses[1] == ampc::MpcStatus::InvalidModel);
  CHECK(statuses[2] == ampc::MpcStatus::Success);

  // Soft output limits (constraint horizon 10): the larger QP is allocation-free too.
  ampc::SoftLimitedMpcTuning<2, 2, Scalar> soft_tuning;
  static_cast<ampc::MpcTuning<2, 2, Scalar>&>(soft_tuning) = tuning;
  soft_tuning.output_limits.y_max = ampc::Vector<2, Scalar>::Constant(Scalar(0.25));
  const auto soft = std::make_unique<ampc::LinearMpc<4, 2, 2, P, M, Scalar, 10>>();
  REQUIRE(soft->configure(sys, soft_tuning) == ampc::MpcStatus::Success);
  CHECK(count_allocations(
            sys,
            [&](const auto& x, const auto& y, const auto& u) -> const auto& {
              return soft->step(x, y, u);
            },
            iterations) == 0);
}

}  // namespace mpc_allocations_test
