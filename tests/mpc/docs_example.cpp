// The usage example of docs/mpc.md, compiled and run here. The text between the two markers
// must appear verbatim in the document (checked below), so the docs cannot go stale.

#include <ampc_test_support.hpp>
#include <docs_snippet.hpp>
#include "mpc_test_models.hpp"

#include <string>

// [mpc-example]
#include <ampc/estimation/estimation.hpp>
#include <ampc/mpc/mpc.hpp>

#include <memory>

// The paper's three outer-loop controllers at its sizes: Nx = 4, Nu = 2 (cart positions),
// Ny = 2 (sphere position), P = 70, M = 10, Q = diag(10, 10), R = diag(80, 80).
constexpr int P = 70;
constexpr int M = 10;
using Reference = ampc::Vector<2 * P>;  // Y_d = [y_d,k; …; y_d,k+P−1]

ampc::MpcTuning<2, 2> paper_tuning() {
  ampc::MpcTuning<2, 2> tuning;
  tuning.Q = 10 * ampc::Matrix<2, 2>::Identity();
  tuning.R = 80 * ampc::Matrix<2, 2>::Identity();
  tuning.input_limits.u_min << -0.45, -0.45;  // cart travel (m)
  tuning.input_limits.u_max << 0.45, 0.45;
  tuning.input_limits.du_min << -0.02, -0.02;  // per 10 ms sample
  tuning.input_limits.du_max << 0.02, 0.02;
  return tuning;
}

// Runs `steps` samples of each controller with its estimator on the model itself and returns
// the number of steps whose QP was solved (the others applied the safe input).
int run_three_controllers(const ampc::DiscreteStateSpace<4, 2, 2>& sys, const Reference& y_ref,
                          int steps) {
  using ampc::Matrix;
  using ampc::MpcStatus;
  using ampc::Vector;
  const Matrix<2, 2> Rn = 1e-6 * Matrix<2, 2>::Identity();  // measurement noise
  int solved = 0;

  // Nominal MPC (eq. 6-7) + Kalman filter. The controllers are large (tens of KB): heap or member.
  const auto mpc = std::make_unique<ampc::LinearMpc<4, 2, 2, P, M>>();
  ampc::KalmanFilter<4, 2, 2> kf;
  if (mpc->configure(sys, paper_tuning()) != MpcStatus::Success ||
      kf.configure(sys, 1e-6 * Matrix<4, 4>::Identity(), Rn) != ampc::EstimationStatus::Success) {
    return -1;
  }
  // MPC with disturbance rejection (eq. 13-17): d enters like the input (E = B).
  const auto dr = std::make_unique<ampc::OffsetFreeMpc<4, 2, 2, 2, P, M>>();
  ampc::KalmanFilter<6, 2, 2> dkf;
  const Matrix<6, 6> Qe = ampc::augmented_covariance(Matrix<4, 4>(1e-6 * Matrix<4, 4>::Identity()),
                                                     Matrix<2, 2>(1e-6 * Matrix<2, 2>::Identity()));
  if (dr->configure(sys, sys.B, paper_tuning()) != MpcStatus::Success ||
      dkf.configure(ampc::augment_with_disturbance(sys, sys.B), Qe, Rn) !=
          ampc::EstimationStatus::Success) {
    return -1;
  }
  // Adaptive MPC (eq. 8-12): UKF on [x; θ] (eq. 10 structure); H(θ̂) is rebuilt every step.
  const auto adaptive = std::make_unique<ampc::AdaptiveMpc<4, 2, 2, P, M>>();
  const auto model = ampc::make_acceleration_parameter_model(sys);
  auto ukf = ampc::make_unscented_kalman_filter<10, 2, 2>(model.process(), model.measurement());
  const Matrix<10, 10> Qa = ampc::augmented_covariance(
      Matrix<4, 4>(1e-6 * Matrix<4, 4>::Identity()), Matrix<6, 6>(1e-8 * Matrix<6, 6>::Identity()));
  if (adaptive->configure(sys, paper_tuning()) != MpcStatus::Success ||
      ukf.configure(Qa, Rn) != ampc::EstimationStatus::Success ||
      ukf.reset(Vector<10>::Zero(), 1e-4 * Matrix<10, 10>::Identity()) !=
          ampc::EstimationStatus::Success) {
    return -1;
  }

  Vector<4> x[3] = {Vector<4>::Zero(), Vector<4>::Zero(), Vector<4>::Zero()};  // plants
  Vector<2> u[3] = {Vector<2>::Zero(), Vector<2>::Zero(), Vector<2>::Zero()};  // u_{k-1}
  for (int k = 0; k < steps; ++k) {
    // Measurements taken while u_{k-1} is applied; each estimator sees its own plant.
    const Vector<2> y0 = sys.output(x[0], u[0]);
    const Vector<2> y1 = sys.output(x[1], u[1]);
    const Vector<2> y2 = sys.output(x[2], u[2]);
    if (kf.step(y0, u[0]) != ampc::EstimationStatus::Success ||
        dkf.step(y1, u[1]) != ampc::EstimationStatus::Success ||
        !ampc::succeeded(ukf.step(y2, u[2]))) {
      return -1;
    }
    const auto& r0 = mpc->step(kf.state(), y_ref, u[0]);
    const Vector<4> x_hat = dkf.state().head<4>();
    const Vector<2> d_hat = dkf.state().tail<2>();
    const auto& r1 = dr->step(x_hat, d_hat, y_ref, u[1]);
    const Vector<6> theta = model.parameters(ukf.state());
    const auto& r2 =
        adaptive->step(model.A(theta), model.B(theta), model.state(ukf.state()), y_ref, u[2]);
    // r.u is always finite: the optimum, or the safe input when r.status != Success.
    solved += (r0.status == MpcStatus::Success) + (r1.status == MpcStatus::Success) +
              (r2.status == MpcStatus::Success);
    u[0] = r0.u;  // also: r.delta_u (ΔU), r.predicted_outputs (Y), r.qp_status, r.iterations
    u[1] = r1.u;
    u[2] = r2.u;
    for (int i = 0; i < 3; ++i) x[i] = sys.next_state(x[i], u[i]);
  }
  return solved;
}
// [mpc-example]

namespace mpc_docs_example_test {

using ampc::test::read_file;
using ampc::test::region;

TEST_CASE("docs/mpc.md: the usage example runs and every QP is solved") {
  const auto sys = ampc::test::pendulum_model<double>(0.01, true);
  const Reference y_ref = ampc::constant_reference<P>(ampc::Vector<2>(0.1, -0.05));
  CHECK(run_three_controllers(sys, y_ref, 50) == 150);
}

TEST_CASE("docs/mpc.md: the usage example matches this file") {
  const std::string here = __FILE__;
  const std::string root = here.substr(0, here.rfind("/tests/mpc/"));
  const std::string code = region(read_file(here), "// [mpc-example]");
  REQUIRE_FALSE(code.empty());
  const std::string docs = read_file(root + "/docs/mpc.md");
  REQUIRE_FALSE(docs.empty());
  CHECK(docs.find(code) != std::string::npos);
}

}  // namespace mpc_docs_example_test
