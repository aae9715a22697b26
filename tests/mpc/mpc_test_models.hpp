#pragma once
// Test models and independent reference computations for the MPC suites: random stable and
// unstable systems, a naive simulation of the Δu-held input sequence, and the batch
// least-squares solution of the unconstrained MPC built from simulated unit moves. All but the
// generic to_fixed and relative_error are compiled once, in mpc_test_models.cpp.

#include <ampc/core/state_space.hpp>
#include <ampc/mpc/tuning.hpp>

#include <Eigen/Core>

#include <algorithm>

namespace ampc::test {

/// Dynamic-size model in double: the reference computations never use the code under test.
struct DenseModel {
  Eigen::MatrixXd A, B, C, D, E;
};

/// Random model with spectral radius @p radius (< 1 stable, > 1 unstable).
DenseModel random_model(int nx, int nu, int ny, int nd, double radius, unsigned seed);

/// The model cast to the fixed-size types of the library.
template <int Nx, int Nu, int Ny, typename Scalar>
DiscreteStateSpace<Nx, Nu, Ny, Scalar> to_fixed(const DenseModel& m) {
  DiscreteStateSpace<Nx, Nu, Ny, Scalar> sys;
  sys.A = m.A.cast<Scalar>();
  sys.B = m.B.cast<Scalar>();
  sys.C = m.C.cast<Scalar>();
  sys.D = m.D.cast<Scalar>();
  sys.dt = Scalar(0.01);
  return sys;
}

/// Simulates x_{t+1} = A x_t + B u_t + E d, y_t = C x_t + D u_t with
/// u_t = u_prev + Σ_{m ≤ min(t, M−1)} Δu_m and returns the P outputs y_{s} … y_{P−1+s}.
Eigen::VectorXd simulate(const DenseModel& m, const Eigen::VectorXd& x0,
                         const Eigen::VectorXd& u_prev, const Eigen::VectorXd& du,
                         const Eigen::VectorXd& d, int P, int M, int s);

/// Θ by simulating unit moves from rest (column i is the response to ΔU = e_i).
Eigen::MatrixXd simulated_theta(const DenseModel& m, int P, int M, int s);

/// Unconstrained MPC by batch least squares: minimizes Σ‖y − y_d‖²_Q + Σ‖Δu‖²_R with the
/// outputs obtained by simulation, via a QR factorization of the stacked weighted system.
Eigen::VectorXd batch_least_squares(const DenseModel& m, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& u_prev, const Eigen::VectorXd& d,
                                    const Eigen::VectorXd& y_ref, int P, int M, int s);

/// Random vector with entries in [−scale, scale].
Eigen::VectorXd random_vector(int n, double scale, unsigned seed);

/// Random symmetric positive definite matrix (eigenvalues in [lo, lo + 1]).
Eigen::MatrixXd random_spd(int n, double lo, unsigned seed);

/// Relative max-norm difference ‖a − b‖∞ / max(1, ‖b‖∞).
template <typename A, typename B>
double relative_error(const A& a, const B& b) {
  const Eigen::MatrixXd da = a.template cast<double>();
  const Eigen::MatrixXd db = b.template cast<double>();
  return (da - db).cwiseAbs().maxCoeff() / std::max(1.0, db.cwiseAbs().maxCoeff());
}

/// The paper's weights Q = 10 I, R = 80 I with |u| ≤ 0.45 and |Δu| ≤ 0.01 (the pendulum-like
/// model's tuning in the adaptive suites).
MpcTuning<2, 2> pendulum_like_tuning();

/// The pendulum-like outer-loop model of the paper (eq. 4–5): per axis
/// G(s) = ((J − L·c) s² + k) / (J s² + k) from cart position to sphere position, realized in
/// controllable canonical form (D ≠ 0), two axes block-diagonal, ZOH at dt. With
/// @p interleaved the states are ordered [z₁ˣ, z₁ʸ, z₂ˣ, z₂ʸ], the layout of eq. 10.
/// Instantiated for double and float in mpc_test_models.cpp.
template <typename Scalar = double>
DiscreteStateSpace<4, 2, 2, Scalar> pendulum_model(Scalar dt = Scalar(0.01),
                                                   bool interleaved = false);

}  // namespace ampc::test
