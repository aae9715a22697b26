#include "estimation_test_support.hpp"

#include <docs_snippet.hpp>

#include <string>

// The usage example of docs/estimation.md, compiled and run here. The text between the two
// markers must appear verbatim in the document (checked below), so the docs cannot go stale.
// [estimation-example]
#include <ampc/estimation/estimation.hpp>

// One sample of each estimator for the pendulum sizes (Nx = 4, Nu = 2, Ny = 2); `sys` is the
// discrete model of eq. 4-5, y the measurement and u the input applied since the last sample.
bool estimate_once(const ampc::DiscreteStateSpace<4, 2, 2>& sys, const ampc::Vector<2>& y,
                   const ampc::Vector<2>& u) {
  using ampc::EstimationStatus;
  using ampc::Matrix;
  const Matrix<2, 2> R = 1e-4 * Matrix<2, 2>::Identity();

  // Nominal MPC: Kalman filter with the constant steady-state (DARE) gain.
  ampc::KalmanFilter<4, 2, 2> kf;
  if (kf.configure(sys, 1e-3 * Matrix<4, 4>::Identity(), R) != EstimationStatus::Success ||
      kf.use_steady_state_gain() != EstimationStatus::Success) {
    return false;
  }
  if (kf.step(y, u) != EstimationStatus::Success) return false;  // x̂ = kf.state()

  // MPC with disturbance rejection (eq. 13, 16, 17): d enters like the input, E = B.
  if (!ampc::check_disturbance_observability(sys, sys.B).observable()) return false;
  ampc::KalmanFilter<6, 2, 2> disturbance_kf;
  const Matrix<6, 6> Qe = ampc::augmented_covariance(Matrix<4, 4>(1e-3 * Matrix<4, 4>::Identity()),
                                                     Matrix<2, 2>(1e-5 * Matrix<2, 2>::Identity()));
  if (disturbance_kf.configure(ampc::augment_with_disturbance(sys, sys.B), Qe, R) !=
      EstimationStatus::Success) {
    return false;
  }
  if (disturbance_kf.step(y, u) != EstimationStatus::Success) return false;
  const ampc::Vector<2> d_hat = disturbance_kf.state().tail<2>();  // for F's d-term (eq. 15)

  // Adaptive MPC (eq. 8-12): UKF on x_e = [x; θ] with the eq. 10 structure.
  const auto model = ampc::make_acceleration_parameter_model(sys);
  auto ukf = ampc::make_unscented_kalman_filter<10, 2, 2>(model.process(), model.measurement());
  const Matrix<10, 10> Qa = ampc::augmented_covariance(
      Matrix<4, 4>(1e-3 * Matrix<4, 4>::Identity()), Matrix<6, 6>(1e-6 * Matrix<6, 6>::Identity()));
  if (ukf.configure(Qa, R) != EstimationStatus::Success ||
      ukf.reset(ampc::Vector<10>::Zero(), Matrix<10, 10>::Identity()) !=
          EstimationStatus::Success) {
    return false;
  }
  if (!ampc::succeeded(ukf.step(y, u))) return false;
  const ampc::Vector<6> theta = model.parameters(ukf.state());
  const ampc::DiscreteStateSpace<4, 2, 2> adapted = model.system(theta);  // A(θ̂), B(θ̂) for H, F
  return adapted.is_finite() && d_hat.allFinite();
}
// [estimation-example]

namespace estimation_docs_example_test {

using ampc::test::read_file;
using ampc::test::region;

TEST_CASE("docs/estimation.md: the usage example runs") {
  const auto sys = ampc::test::oscillator_pair();
  CHECK(estimate_once(sys, ampc::Vector<2>(0.01, -0.02), ampc::Vector<2>(0.1, 0.0)));
}

TEST_CASE("docs/estimation.md: the usage example matches this file") {
  const std::string here = __FILE__;
  const std::string root = here.substr(0, here.rfind("/tests/estimation/"));
  const std::string code = region(read_file(here), "// [estimation-example]");
  REQUIRE_FALSE(code.empty());
  const std::string docs = read_file(root + "/docs/estimation.md");
  REQUIRE_FALSE(docs.empty());
  CHECK(docs.find(code) != std::string::npos);
}

}  // namespace estimation_docs_example_test
