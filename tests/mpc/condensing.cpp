// Prediction matrices and the condensed QP against naive simulation and dense algebra.

#include <ampc/mpc/condensing.hpp>
#include <ampc/mpc/prediction.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <Eigen/Dense>

#include <memory>
#include <string>

namespace mpc_condensing_test {

namespace {

using ampc::OutputWindow;
using ampc::test::DenseModel;
using ampc::test::relative_error;

template <typename Scalar>
double tolerance() {
  return std::is_same_v<Scalar, float> ? 2e-4 : 1e-11;
}

template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar>
void check_against_simulation(const DenseModel& model, OutputWindow window, unsigned seed) {
  using Pred = ampc::Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>;
  const int s = window == OutputWindow::NextStep ? 1 : 0;
  const auto pred = std::make_unique<Pred>();
  REQUIRE(pred->build(model.A.cast<Scalar>(), model.B.cast<Scalar>(), model.C.cast<Scalar>(),
                      model.D.cast<Scalar>(), model.E.cast<Scalar>(),
                      window) == ampc::ModelStatus::Success);
  CHECK(pred->shift() == s);

  // Θ materialized and block access equal the responses to simulated unit moves.
  const Eigen::MatrixXd theta_sim = ampc::test::simulated_theta(model, P, M, s);
  const Eigen::MatrixXd theta = pred->theta().template cast<double>();
  CHECK(relative_error(theta, theta_sim) <= tolerance<Scalar>());
  for (int j = 0; j < P; ++j) {
    for (int m = 0; m < M; ++m) {
      CHECK(relative_error(pred->theta_block(j, m), theta_sim.block(j * Ny, m * Nu, Ny, Nu)) <=
            tolerance<Scalar>());
    }
  }

  // Free and forced responses equal the simulation of a random situation.
  const Eigen::VectorXd x = ampc::test::random_vector(Nx, 1.0, seed);
  const Eigen::VectorXd u = ampc::test::random_vector(Nu, 1.0, seed + 1);
  const Eigen::VectorXd d = ampc::test::random_vector(Nd, 1.0, seed + 2);
  const Eigen::VectorXd du = ampc::test::random_vector(Nu * M, 1.0, seed + 3);
  typename Pred::OutputSequence y;
  pred->free_response(x.cast<Scalar>(), u.cast<Scalar>(), d.cast<Scalar>(), y);
  const Eigen::VectorXd zero_moves = Eigen::VectorXd::Zero(Nu * M);
  CHECK(relative_error(y, ampc::test::simulate(model, x, u, zero_moves, d, P, M, s)) <=
        tolerance<Scalar>());
  pred->add_forced_response(du.cast<Scalar>(), y);
  CHECK(relative_error(y, ampc::test::simulate(model, x, u, du, d, P, M, s)) <=
        tolerance<Scalar>());

  // Θᵀ w by the Toeplitz loops equals the dense product.
  const Eigen::VectorXd w = ampc::test::random_vector(Ny * P, 1.0, seed + 4);
  typename Pred::MoveVector g;
  pred->forced_response_transpose(w.cast<Scalar>(), g);
  CHECK(relative_error(g, theta_sim.transpose() * w) <= tolerance<Scalar>());
}

template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar>
void check_condensed_qp(const DenseModel& model, OutputWindow window, unsigned seed) {
  using Pred = ampc::Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>;
  const int s = window == OutputWindow::NextStep ? 1 : 0;
  const auto pred = std::make_unique<Pred>();
  REQUIRE(pred->build(model.A.cast<Scalar>(), model.B.cast<Scalar>(), model.C.cast<Scalar>(),
                      model.D.cast<Scalar>(), model.E.cast<Scalar>(),
                      window) == ampc::ModelStatus::Success);
  const Eigen::MatrixXd Q = ampc::test::random_spd(Ny, 0.5, seed);
  const Eigen::MatrixXd R = ampc::test::random_spd(Nu, 0.1, seed + 1);
  const Eigen::MatrixXd theta_sim = ampc::test::simulated_theta(model, P, M, s);

  // H against the dense ΘᵀQ̄Θ + R̄ (Q̄, R̄ as explicit Kronecker products).
  Eigen::MatrixXd Qbar = Eigen::MatrixXd::Zero(Ny * P, Ny * P);
  for (int j = 0; j < P; ++j) Qbar.block(j * Ny, j * Ny, Ny, Ny) = Q;
  Eigen::MatrixXd H_dense = theta_sim.transpose() * Qbar * theta_sim;
  for (int m = 0; m < M; ++m) H_dense.block(m * Nu, m * Nu, Nu, Nu) += R;
  ampc::Matrix<Nu * M, Nu * M, Scalar> H;
  ampc::condensed_hessian(*pred, ampc::Matrix<Ny, Ny, Scalar>(Q.cast<Scalar>()),
                          ampc::Matrix<Nu, Nu, Scalar>(R.cast<Scalar>()), H);
  CHECK(relative_error(H, H_dense) <= tolerance<Scalar>());
  CHECK((H - H.transpose()).cwiseAbs().maxCoeff() == Scalar(0));

  // F against the dense blocks, and Fᵀz against Θᵀ Q̄ (Y_free − Y_d).
  const auto F = std::make_unique<ampc::CondensedLinearTerm<Nx, Nu, Ny, Nd, P, M, Scalar>>();
  ampc::condensed_linear_term(*pred, ampc::Matrix<Ny, Ny, Scalar>(Q.cast<Scalar>()), *F);
  const Eigen::MatrixXd psi_sim = [&] {
    Eigen::MatrixXd psi(Ny * P, Nx);
    for (int i = 0; i < Nx; ++i) {
      psi.col(i) =
          ampc::test::simulate(model, Eigen::VectorXd::Unit(Nx, i), Eigen::VectorXd::Zero(Nu),
                               Eigen::VectorXd::Zero(Nu * M), Eigen::VectorXd::Zero(Nd), P, M, s);
    }
    return psi;
  }();
  CHECK(relative_error(F->Fx, psi_sim.transpose() * Qbar * theta_sim) <= tolerance<Scalar>());
  CHECK(relative_error(F->Fy, -Qbar * theta_sim) <= tolerance<Scalar>());
  const Eigen::MatrixXd gamma = pred->gamma().template cast<double>();
  CHECK(relative_error(F->Fu, gamma.transpose() * Qbar * theta_sim) <= tolerance<Scalar>());
  if constexpr (Nd > 0) {
    const Eigen::MatrixXd xi = pred->xi().template cast<double>();
    CHECK(relative_error(F->Fd, xi.transpose() * Qbar * theta_sim) <= tolerance<Scalar>());
  }

  // The unconstrained minimizer −H⁻¹ Fᵀz equals batch least squares over simulated outputs.
  const Eigen::VectorXd x = ampc::test::random_vector(Nx, 1.0, seed + 2);
  const Eigen::VectorXd u = ampc::test::random_vector(Nu, 1.0, seed + 3);
  const Eigen::VectorXd d = ampc::test::random_vector(Nd, 1.0, seed + 4);
  const Eigen::VectorXd y_ref = ampc::test::random_vector(Ny * P, 1.0, seed + 5);
  const Eigen::VectorXd g =
      F->gradient(x.cast<Scalar>(), y_ref.cast<Scalar>(), u.cast<Scalar>(), d.cast<Scalar>())
          .template cast<double>();
  // Dynamic size: one LLT instance for all the sizes the suite runs.
  const Eigen::VectorXd du = -Eigen::MatrixXd(H.template cast<double>()).llt().solve(g);
  const Eigen::VectorXd du_ls =
      ampc::test::batch_least_squares(model, Q, R, x, u, d, y_ref, P, M, s);
  CHECK(relative_error(du, du_ls) <= 50 * tolerance<Scalar>());
}

}  // namespace

TEST_CASE_TEMPLATE("Prediction: Ψ, Γ, Θ, Ξ equal a naive simulation", Scalar, double, float) {
  for (const double radius : {0.8, 1.08}) {
    for (const auto window : {OutputWindow::CurrentStep, OutputWindow::NextStep}) {
      CAPTURE(radius);
      const std::string window_name = ampc::to_string(window);
      CAPTURE(window_name);
      const DenseModel model = ampc::test::random_model(3, 2, 2, 1, radius, 11u);
      check_against_simulation<3, 2, 2, 1, 12, 4, Scalar>(model, window, 21u);
      if constexpr (std::is_same_v<Scalar, double>) {  // the other shapes once (compile time)
        check_against_simulation<3, 2, 2, 1, 5, 5, Scalar>(model, window, 22u);  // M = P
        check_against_simulation<3, 2, 2, 1, 6, 1, Scalar>(model, window, 23u);  // M = 1
        const DenseModel siso = ampc::test::random_model(2, 1, 1, 0, radius, 12u);
        check_against_simulation<2, 1, 1, 0, 7, 3, Scalar>(siso, window, 24u);
      }
    }
  }
}

TEST_CASE_TEMPLATE("condensed_hessian and condensed_linear_term equal the dense products", Scalar,
                   double, float) {
  for (const double radius : {0.8, 1.08}) {
    for (const auto window : {OutputWindow::CurrentStep, OutputWindow::NextStep}) {
      CAPTURE(radius);
      const std::string window_name = ampc::to_string(window);
      CAPTURE(window_name);
      const DenseModel model = ampc::test::random_model(3, 2, 2, 1, radius, 31u);
      check_condensed_qp<3, 2, 2, 1, 12, 4, Scalar>(model, window, 41u);
      if constexpr (std::is_same_v<Scalar, double>) {
        check_condensed_qp<3, 2, 2, 1, 5, 5, Scalar>(model, window, 42u);
        check_condensed_qp<3, 2, 2, 1, 6, 1, Scalar>(model, window, 43u);
        const DenseModel wide = ampc::test::random_model(4, 3, 2, 2, radius, 32u);
        check_condensed_qp<4, 3, 2, 2, 9, 3, Scalar>(wide, window, 45u);
      }
    }
  }
}

TEST_CASE("condensed_hessian: pendulum sizes (P = 70, M = 10) match the dense product") {
  const auto sys = ampc::test::pendulum_model();
  const DenseModel model{sys.A, sys.B, sys.C, sys.D, Eigen::MatrixXd::Zero(4, 0)};
  check_condensed_qp<4, 2, 2, 0, 70, 10, double>(model, OutputWindow::CurrentStep, 51u);
}

TEST_CASE("Prediction: build, responses and Hessian are allocation-free and reject NaN") {
  using Pred = ampc::Prediction<3, 2, 2, 1, 12, 4>;
  const DenseModel model = ampc::test::random_model(3, 2, 2, 1, 0.9, 61u);
  const auto pred = std::make_unique<Pred>();
  const Pred::StateMatrix A = model.A;
  const Pred::InputMatrix B = model.B;
  const Pred::OutputMatrix C = model.C;
  const Pred::FeedthroughMatrix D = model.D;
  const Pred::DisturbanceMatrix E = model.E;
  Pred::OutputSequence y;
  Pred::MoveVector g;
  ampc::Matrix<8, 8> H;
  const ampc::Matrix<2, 2> Q = ampc::Matrix<2, 2>::Identity();
  const ampc::Matrix<2, 2> R = ampc::Matrix<2, 2>::Identity();
  {
    const ampc::test::AllocationScope scope;
    Eigen::internal::set_is_malloc_allowed(false);
    const auto status = pred->build(A, B, C, D, E, OutputWindow::NextStep);
    pred->free_response(Pred::StateVector::Ones(), Pred::InputVector::Ones(),
                        Pred::DisturbanceVector::Ones(), y);
    pred->add_forced_response(Pred::MoveVector::Ones(), y);
    pred->forced_response_transpose(y, g);
    ampc::condensed_hessian(*pred, Q, R, H);
    Eigen::internal::set_is_malloc_allowed(true);
    CHECK(status == ampc::ModelStatus::Success);
    CHECK(scope.count() == 0);
  }
  Pred::StateMatrix bad = A;
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(pred->build(bad, B, C, D, E, OutputWindow::CurrentStep) ==
        ampc::ModelStatus::NonFiniteInput);
  // An overflowing prediction (spectral radius 1e30 over 12 steps) is reported too.
  CHECK(pred->build(A * 1e30, B, C, D, E, OutputWindow::CurrentStep) ==
        ampc::ModelStatus::NumericalIssue);
}

}  // namespace mpc_condensing_test
