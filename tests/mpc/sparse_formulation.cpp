// Constrained LinearMpc against the same MPC posed in non-condensed form: inputs and states
// as decision variables, the dynamics as equality rows, solved by the bundled QP solver.

#include <ampc/mpc/linear_mpc.hpp>
#include <ampc/qp/active_set_solver.hpp>

#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <memory>
#include <string>

namespace mpc_sparse_formulation_test {

namespace {

using ampc::MpcStatus;
using ampc::OutputWindow;
using ampc::test::DenseModel;

enum class OutputMode { None, Soft, Hard };

/// Model, weights and limits shared by the sparse formulations of one test.
template <int Nu, int Ny>
struct SparseSetup {
  DenseModel model;
  Eigen::MatrixXd Q, R;
  ampc::InputLimits<Nu> input;
  ampc::OutputLimits<Ny> output;
};

/// The sparse QP in w = [u_0 … u_{M−1}; x_1 … x_N; (ε)], N = P − 1 + S. The cost is half of
/// eq. 6 plus ½ρ‖x_{n+1} − A x_n − B u_n‖² (zero on the feasible set, so the optimum is
/// unchanged, but it makes the Hessian positive definite although CᵀQC is singular).
template <int Nx, int Nu, int Ny, int P, int M, int Pc, int S, OutputMode Mode>
struct SparseMpc {
  static constexpr int N = P - 1 + S;
  static constexpr int num_u = Nu * M;
  static constexpr int Nv = num_u + Nx * N + (Mode == OutputMode::Soft ? 1 : 0);
  static constexpr int Nc = Nx * N + Nu * M + 2 * Pc * Ny;
  using Problem = ampc::QpProblem<Nv, Nc>;

  using Setup = SparseSetup<Nu, Ny>;

  static int u_index(int m) { return std::min(m, M - 1) * Nu; }
  static int x_index(int n) { return num_u + (n - 1) * Nx; }

  /// ΔU = [u_0 − u_prev; u_1 − u_0; …] of the sparse optimum, or an empty vector if the QP fails.
  static Eigen::VectorXd solve(const Setup& s, const Eigen::VectorXd& x0,
                               const Eigen::VectorXd& u_prev, const Eigen::VectorXd& y_ref,
                               ampc::QpStatus& status) {
    const auto& m = s.model;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(Nv, Nv);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(Nv);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(Nc, Nv);
    Eigen::VectorXd lbA = Eigen::VectorXd::Constant(Nc, -ampc::infinity<>);
    Eigen::VectorXd ubA = Eigen::VectorXd::Constant(Nc, ampc::infinity<>);
    Eigen::VectorXd lb = Eigen::VectorXd::Constant(Nv, -ampc::infinity<>);
    Eigen::VectorXd ub = Eigen::VectorXd::Constant(Nv, ampc::infinity<>);
    // Output n as G w + c.
    const auto output = [&](int n, Eigen::MatrixXd& G, Eigen::VectorXd& c) {
      G = Eigen::MatrixXd::Zero(Ny, Nv);
      c = Eigen::VectorXd::Zero(Ny);
      if (n == 0) {
        c = m.C * x0;
      } else {
        G.middleCols(x_index(n), Nx) = m.C;
      }
      G.middleCols(u_index(n), Nu) += m.D;
    };
    Eigen::MatrixXd G;
    Eigen::VectorXd c;
    for (int j = 0; j < P; ++j) {
      output(j + S, G, c);
      H += G.transpose() * s.Q * G;
      g += G.transpose() * s.Q * (c - y_ref.segment(j * Ny, Ny));
    }
    int row = 0;
    for (int k = 0; k < M; ++k, row += Nu) {  // moves: cost and limit rows
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(Nu, Nv);
      Eigen::VectorXd b = Eigen::VectorXd::Zero(Nu);
      L.middleCols(k * Nu, Nu).setIdentity();
      if (k == 0) {
        b = u_prev;
      } else {
        L.middleCols((k - 1) * Nu, Nu) -= Eigen::MatrixXd::Identity(Nu, Nu);
      }
      H += L.transpose() * s.R * L;
      g -= L.transpose() * s.R * b;
      A.middleRows(row, Nu) = L;
      lbA.segment(row, Nu) = s.input.du_min + b;
      ubA.segment(row, Nu) = s.input.du_max + b;
      lb.segment(k * Nu, Nu) = s.input.u_min;
      ub.segment(k * Nu, Nu) = s.input.u_max;
    }
    const double rho = 1.0;
    for (int n = 0; n < N; ++n, row += Nx) {  // dynamics equalities
      Eigen::MatrixXd Ed = Eigen::MatrixXd::Zero(Nx, Nv);
      Eigen::VectorXd e = Eigen::VectorXd::Zero(Nx);
      Ed.middleCols(x_index(n + 1), Nx).setIdentity();
      if (n == 0) {
        e = m.A * x0;
      } else {
        Ed.middleCols(x_index(n), Nx) = -m.A;
      }
      Ed.middleCols(u_index(n), Nu) -= m.B;
      A.middleRows(row, Nx) = Ed;
      lbA.segment(row, Nx) = e;
      ubA.segment(row, Nx) = e;
      H += rho * Ed.transpose() * Ed;
      g -= rho * Ed.transpose() * e;
    }
    for (int j = 0; j < Pc; ++j) {  // output limits over the constraint horizon
      output(j + S, G, c);
      for (int i = 0; i < Ny; ++i, row += 2) {
        A.row(row) = G.row(i);
        A.row(row + 1) = G.row(i);
        ubA(row) = s.output.y_max(i) - c(i);
        lbA(row + 1) = s.output.y_min(i) - c(i);
        if constexpr (Mode == OutputMode::Soft) {
          A(row, Nv - 1) = -1;
          A(row + 1, Nv - 1) = 1;
        }
      }
    }
    if constexpr (Mode == OutputMode::Soft) {
      H(Nv - 1, Nv - 1) = s.output.quadratic_penalty;
      g(Nv - 1) = s.output.linear_penalty;
      lb(Nv - 1) = 0;
    }
    const auto problem = std::make_unique<Problem>();
    problem->H = 0.5 * (H + H.transpose());
    problem->g = g;
    problem->A = A;
    problem->lbA = lbA;
    problem->ubA = ubA;
    problem->lb = lb;
    problem->ub = ub;
    const auto solver = std::make_unique<ampc::ActiveSetSolver<Nv, Nc>>();
    const auto& result = solver->solve(*problem);
    status = result.status;
    if (result.status != ampc::QpStatus::Success) return {};
    Eigen::VectorXd du(num_u);
    for (int k = 0; k < M; ++k) {
      du.segment(k * Nu, Nu) =
          result.x.segment(k * Nu, Nu) -
          (k == 0 ? u_prev : Eigen::VectorXd(result.x.segment((k - 1) * Nu, Nu)));
    }
    return du;
  }
};

template <int Nx, int Nu, int Ny, int P, int M, int S>
void compare_hard_input_limits(double radius, unsigned seed) {
  using Mpc = ampc::LinearMpc<Nx, Nu, Ny, P, M>;
  using Sparse = SparseMpc<Nx, Nu, Ny, P, M, 0, S, OutputMode::None>;
  typename Sparse::Setup setup{ampc::test::random_model(Nx, Nu, Ny, 0, radius, seed),
                               ampc::test::random_spd(Ny, 0.5, seed + 1),
                               ampc::test::random_spd(Nu, 0.05, seed + 2),
                               {},
                               {}};
  setup.input.u_min = -ampc::Vector<Nu>::Constant(0.6);
  setup.input.u_max = ampc::Vector<Nu>::Constant(0.4);
  setup.input.du_min = -ampc::Vector<Nu>::Constant(0.15);
  setup.input.du_max = ampc::Vector<Nu>::Constant(0.25);
  typename Mpc::Tuning tuning;
  tuning.Q = setup.Q;
  tuning.R = setup.R;
  tuning.input_limits = setup.input;
  tuning.window = S == 1 ? OutputWindow::NextStep : OutputWindow::CurrentStep;
  const auto mpc = std::make_unique<Mpc>();
  REQUIRE(mpc->configure(ampc::test::to_fixed<Nx, Nu, Ny, double>(setup.model), tuning) ==
          MpcStatus::Success);
  int constrained = 0;
  for (unsigned trial = 0; trial < 6; ++trial) {
    CAPTURE(trial);
    const Eigen::VectorXd x = ampc::test::random_vector(Nx, 2.0, seed + 10 + trial);
    const Eigen::VectorXd u = ampc::test::random_vector(Nu, 0.35, seed + 20 + trial);
    const Eigen::VectorXd y_ref = ampc::test::random_vector(Ny * P, 3.0, seed + 30 + trial);
    ampc::QpStatus sparse_status{};
    const Eigen::VectorXd du_sparse = Sparse::solve(setup, x, u, y_ref, sparse_status);
    REQUIRE(sparse_status == ampc::QpStatus::Success);
    const auto& r = mpc->step(x, y_ref, u);
    REQUIRE(r.status == MpcStatus::Success);
    CHECK(ampc::test::relative_error(r.delta_u, du_sparse) <= 1e-8);
    constrained += r.iterations > 0 ? 1 : 0;
  }
  CHECK(constrained >= 3);  // the limits were active in most trials
}

}  // namespace

TEST_CASE("LinearMpc with input limits equals the non-condensed formulation (stable, unstable)") {
  for (const double radius : {0.85, 1.15}) {
    for (unsigned seed = 0; seed < 4; ++seed) {
      CAPTURE(radius);
      CAPTURE(seed);
      compare_hard_input_limits<3, 2, 2, 10, 3, 0>(radius, 200u + 50u * seed);
      compare_hard_input_limits<3, 2, 2, 10, 3, 1>(radius, 201u + 50u * seed);
      compare_hard_input_limits<4, 1, 2, 8, 8, 0>(radius, 202u + 50u * seed);
      compare_hard_input_limits<2, 2, 1, 9, 2, 1>(radius, 203u + 50u * seed);
    }
  }
}

TEST_CASE("LinearMpc soft output limits equal the non-condensed soft and hard formulations") {
  constexpr int Nx = 3, Nu = 2, Ny = 2, P = 10, M = 3, Pc = 6;
  using Mpc = ampc::LinearMpc<Nx, Nu, Ny, P, M, double, Pc>;
  using Soft = SparseMpc<Nx, Nu, Ny, P, M, Pc, 0, OutputMode::Soft>;
  using Hard = SparseMpc<Nx, Nu, Ny, P, M, Pc, 0, OutputMode::Hard>;
  int violated = 0;
  int satisfied = 0;
  for (const double radius : {0.85, 1.15}) {
    for (unsigned seed = 0; seed < 5; ++seed) {
      CAPTURE(radius);
      CAPTURE(seed);
      const unsigned base = 300u + 40u * seed;
      typename Soft::Setup setup{ampc::test::random_model(Nx, Nu, Ny, 0, radius, base),
                                 ampc::test::random_spd(Ny, 0.5, base + 1),
                                 ampc::test::random_spd(Nu, 0.05, base + 2),
                                 {},
                                 {}};
      setup.input.u_min = -ampc::Vector<Nu>::Constant(1.0);
      setup.input.u_max = ampc::Vector<Nu>::Constant(1.0);
      setup.input.du_min = -ampc::Vector<Nu>::Constant(0.3);
      setup.input.du_max = ampc::Vector<Nu>::Constant(0.3);
      setup.output.y_min = -ampc::Vector<Ny>::Constant(0.8);
      setup.output.y_max = ampc::Vector<Ny>::Constant(0.5);
      setup.output.linear_penalty = 1e4;
      setup.output.quadratic_penalty = 10;
      Mpc::Tuning tuning;
      tuning.Q = setup.Q;
      tuning.R = setup.R;
      tuning.input_limits = setup.input;
      tuning.output_limits = setup.output;
      const auto mpc = std::make_unique<Mpc>();
      REQUIRE(mpc->configure(ampc::test::to_fixed<Nx, Nu, Ny, double>(setup.model), tuning) ==
              MpcStatus::Success);
      for (unsigned trial = 0; trial < 4; ++trial) {
        CAPTURE(trial);
        // Small states keep the hard problem feasible, large ones make it infeasible.
        const double scale = trial < 2 ? 0.2 : 3.0;
        const Eigen::VectorXd x = ampc::test::random_vector(Nx, scale, base + 10 + trial);
        const Eigen::VectorXd u = ampc::test::random_vector(Nu, 0.5, base + 20 + trial);
        const Eigen::VectorXd y_ref = ampc::test::random_vector(Ny * P, 2.0, base + 30 + trial);
        ampc::QpStatus soft_status{};
        const Eigen::VectorXd du_soft = Soft::solve(setup, x, u, y_ref, soft_status);
        REQUIRE(soft_status == ampc::QpStatus::Success);
        const auto& r = mpc->step(x, y_ref, u);
        REQUIRE(r.status == MpcStatus::Success);
        CHECK(ampc::test::relative_error(r.delta_u, du_soft) <= 1e-8);
        ampc::QpStatus hard_status{};
        const Eigen::VectorXd du_hard = Hard::solve(setup, x, u, y_ref, hard_status);
        if (hard_status == ampc::QpStatus::Success) {
          // Exact penalty: no relaxation when the hard limits can be met.
          CHECK(r.slack <= 1e-9);
          CHECK(ampc::test::relative_error(r.delta_u, du_hard) <= 1e-7);
          ++satisfied;
        } else {
          CHECK(hard_status == ampc::QpStatus::Infeasible);
          CHECK(r.slack > 1e-6);
          ++violated;
        }
        // The reported slack bounds the violation of the predicted outputs.
        for (int j = 0; j < Pc; ++j) {
          const ampc::Vector<Ny> y = r.predicted_outputs.segment<Ny>(j * Ny);
          CHECK(((y - setup.output.y_max).array() <= r.slack + 1e-8).all());
          CHECK(((setup.output.y_min - y).array() <= r.slack + 1e-8).all());
        }
      }
    }
  }
  CHECK(satisfied >= 10);
  CHECK(violated >= 5);
}

}  // namespace mpc_sparse_formulation_test
