// OffsetFreeMpc with the disturbance-augmented Kalman filter (eq. 13–17): zero steady-state
// error on a mismatched plant with an unknown constant disturbance, where the nominal MPC
// with a plain Kalman filter keeps an offset.

#include <ampc/estimation/disturbance_model.hpp>
#include <ampc/estimation/kalman_filter.hpp>
#include <ampc/mpc/linear_mpc.hpp>
#include <ampc/mpc/offset_free_mpc.hpp>

#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <memory>

namespace mpc_offset_free_mpc_test {

namespace {

constexpr int Nx = 3, Nu = 2, Ny = 2, Nd = 2, P = 20, M = 5;

template <typename Scalar>
struct Loop {
  using Model = ampc::DiscreteStateSpace<Nx, Nu, Ny, Scalar>;
  Model model;  ///< the controller's model
  Model plant;  ///< the truth: other A and B, plus a disturbance through B
  ampc::Vector<Nu, Scalar> disturbance;
  ampc::Vector<Ny, Scalar> reference;
  ampc::MpcTuning<Nu, Ny, Scalar> tuning;

  Loop() {
    const auto dense = ampc::test::random_model(Nx, Nu, Ny, 0, 0.9, 17u);
    model = ampc::test::to_fixed<Nx, Nu, Ny, Scalar>(dense);
    plant = model;
    plant.A += (0.04 * ampc::test::random_model(Nx, Nu, Ny, 0, 1.0, 18u).A).cast<Scalar>();
    plant.B *= Scalar(1.3);
    disturbance << Scalar(0.2), Scalar(-0.1);
    reference << Scalar(0.5), Scalar(-0.3);
    tuning.R = Scalar(0.1) * ampc::Matrix<Nu, Nu, Scalar>::Identity();
    tuning.input_limits.u_min = ampc::Vector<Nu, Scalar>::Constant(Scalar(-20));
    tuning.input_limits.u_max = ampc::Vector<Nu, Scalar>::Constant(Scalar(20));
  }

  /// Runs the closed loop for @p steps samples and returns the last two measured outputs.
  /// The estimator sees y_k = C x_k + D u_{k−1} (u_k is computed from it) and the controller
  /// returns u_k from (x̂_k, d̂_k).
  template <typename Estimator, typename Controller>
  std::pair<ampc::Vector<Ny, Scalar>, ampc::Vector<Ny, Scalar>> run(Estimator& kf,
                                                                    const Controller& ctrl,
                                                                    int steps) const {
    ampc::Vector<Nx, Scalar> x = ampc::Vector<Nx, Scalar>::Zero();
    ampc::Vector<Nu, Scalar> u = ampc::Vector<Nu, Scalar>::Zero();
    ampc::Vector<Ny, Scalar> y_prev = ampc::Vector<Ny, Scalar>::Zero();
    ampc::Vector<Ny, Scalar> y = y_prev;
    const auto y_ref = ampc::constant_reference<P>(reference);
    for (int k = 0; k < steps; ++k) {
      y_prev = y;
      y = plant.C * x + plant.D * u;
      REQUIRE(kf.step(y, u) == ampc::EstimationStatus::Success);
      u = ctrl(kf.state(), y_ref, u);
      x = plant.A * x + plant.B * (u + disturbance);
    }
    return {y_prev, y};
  }
};

template <typename Scalar>
void check_offset_free(Scalar offset_tolerance) {
  const Loop<Scalar> loop;
  const auto Qkf = (Scalar(1e-2) * ampc::Matrix<Nx, Nx, Scalar>::Identity()).eval();
  const auto Rkf = (Scalar(1e-2) * ampc::Matrix<Ny, Ny, Scalar>::Identity()).eval();

  // Nominal: plain Kalman filter + LinearMpc.
  ampc::KalmanFilter<Nx, Nu, Ny, Scalar> kf;
  REQUIRE(kf.configure(loop.model, Qkf, Rkf) == ampc::EstimationStatus::Success);
  const auto nominal = std::make_unique<ampc::LinearMpc<Nx, Nu, Ny, P, M, Scalar>>();
  REQUIRE(nominal->configure(loop.model, loop.tuning) == ampc::MpcStatus::Success);
  const auto [nominal_prev, nominal_last] = loop.run(
      kf,
      [&](const auto& xhat, const auto& y_ref, const auto& u) {
        const auto& r = nominal->step(xhat, y_ref, u);
        REQUIRE(r.status == ampc::MpcStatus::Success);
        return r.u;
      },
      400);

  // Disturbance rejection: Kalman filter on [x; d] (eq. 16–17) + OffsetFreeMpc (eq. 15).
  const ampc::Matrix<Nx, Nd, Scalar> E = loop.model.B;
  REQUIRE(ampc::check_disturbance_observability(loop.model, E).observable());
  ampc::KalmanFilter<Nx + Nd, Nu, Ny, Scalar> dkf;
  const auto Qd = (Scalar(1e-3) * ampc::Matrix<Nd, Nd, Scalar>::Identity()).eval();
  REQUIRE(dkf.configure(ampc::augment_with_disturbance(loop.model, E),
                        ampc::augmented_covariance(Qkf, Qd),
                        Rkf) == ampc::EstimationStatus::Success);
  const auto offset_free = std::make_unique<ampc::OffsetFreeMpc<Nx, Nu, Ny, Nd, P, M, Scalar>>();
  REQUIRE(offset_free->configure(loop.model, E, loop.tuning) == ampc::MpcStatus::Success);
  const auto [free_prev, free_last] = loop.run(
      dkf,
      [&](const auto& xe, const auto& y_ref, const auto& u) {
        const ampc::Vector<Nx, Scalar> xhat = xe.template head<Nx>();
        const ampc::Vector<Nd, Scalar> dhat = xe.template tail<Nd>();
        const auto& r = offset_free->step(xhat, dhat, y_ref, u);
        REQUIRE(r.status == ampc::MpcStatus::Success);
        return r.u;
      },
      400);

  // Both loops have settled; only the offset-free one on the reference.
  CHECK((nominal_last - nominal_prev).norm() <= offset_tolerance);
  CHECK((free_last - free_prev).norm() <= offset_tolerance);
  CHECK((free_last - loop.reference).norm() <= offset_tolerance);
  CHECK((nominal_last - loop.reference).norm() >= Scalar(0.02));
  MESSAGE("steady-state error: nominal " << (nominal_last - loop.reference).norm()
                                         << ", offset-free "
                                         << (free_last - loop.reference).norm());
}

}  // namespace

TEST_CASE(
    "OffsetFreeMpc + augmented Kalman filter: zero steady-state error, nominal keeps offset") {
  check_offset_free<double>(1e-8);
}

TEST_CASE("OffsetFreeMpc: float") {
  check_offset_free<float>(2e-4f);
}

TEST_CASE("OffsetFreeMpc: d̂ enters the prediction through Ξ and NaN d̂ is rejected") {
  using Mpc = ampc::OffsetFreeMpc<Nx, Nu, Ny, Nd, P, M>;
  const Loop<double> loop;
  const auto mpc = std::make_unique<Mpc>();
  REQUIRE(mpc->configure(loop.model, loop.model.B, loop.tuning) == ampc::MpcStatus::Success);
  const Mpc::StateVector x(0.1, -0.2, 0.3);
  const Mpc::InputVector u(0.05, 0.1);
  const Mpc::DisturbanceVector d(0.2, -0.1);
  const auto y_ref = ampc::constant_reference<P>(loop.reference);
  const auto& r = mpc->step(x, d, y_ref, u);
  REQUIRE(r.status == ampc::MpcStatus::Success);
  const Eigen::VectorXd y_sim =
      ampc::test::simulate({loop.model.A, loop.model.B, loop.model.C, loop.model.D, loop.model.B},
                           x, u, r.delta_u, d, P, M, 0);
  CHECK(ampc::test::relative_error(r.predicted_outputs, y_sim) <= 1e-12);
  const auto& bad =
      mpc->step(x, Mpc::DisturbanceVector(std::numeric_limits<double>::quiet_NaN(), 0), y_ref, u);
  CHECK(bad.status == ampc::MpcStatus::NonFiniteInput);
  CHECK(bad.u == u);
}

}  // namespace mpc_offset_free_mpc_test
