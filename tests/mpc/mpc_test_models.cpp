// The reference computations and the pendulum model of mpc_test_models.hpp, compiled once for
// the mpc suite: they instantiate decompositions and the ZOH, which cost GCC seconds per TU.

#include "mpc_test_models.hpp"

#include <ampc/core/discretize.hpp>
#include <ampc/core/realization.hpp>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <random>

namespace ampc::test {

DenseModel random_model(int nx, int nu, int ny, int nd, double radius, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  const auto fill = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j) {
      for (int i = 0; i < r; ++i) m(i, j) = dist(gen);
    }
    return m;
  };
  DenseModel model{fill(nx, nx), fill(nx, nu), fill(ny, nx), fill(ny, nu), fill(nx, nd)};
  const double rho = model.A.eigenvalues().cwiseAbs().maxCoeff();
  model.A *= radius / rho;
  return model;
}

Eigen::VectorXd simulate(const DenseModel& m, const Eigen::VectorXd& x0,
                         const Eigen::VectorXd& u_prev, const Eigen::VectorXd& du,
                         const Eigen::VectorXd& d, int P, int M, int s) {
  const auto nu = m.B.cols();
  const auto ny = m.C.rows();
  Eigen::VectorXd x = x0;
  Eigen::VectorXd u = u_prev;
  Eigen::VectorXd y(ny * P);
  for (int t = 0; t <= P - 1 + s; ++t) {
    if (t < M) u += du.segment(t * nu, nu);
    if (t >= s) y.segment((t - s) * ny, ny) = m.C * x + m.D * u;
    x = m.A * x + m.B * u + m.E * d;
  }
  return y;
}

Eigen::MatrixXd simulated_theta(const DenseModel& m, int P, int M, int s) {
  const auto nu = m.B.cols();
  const auto nx = m.A.rows();
  Eigen::MatrixXd theta(m.C.rows() * P, nu * M);
  for (int i = 0; i < nu * M; ++i) {
    theta.col(i) =
        simulate(m, Eigen::VectorXd::Zero(nx), Eigen::VectorXd::Zero(nu),
                 Eigen::VectorXd::Unit(nu * M, i), Eigen::VectorXd::Zero(m.E.cols()), P, M, s);
  }
  return theta;
}

Eigen::VectorXd batch_least_squares(const DenseModel& m, const Eigen::MatrixXd& Q,
                                    const Eigen::MatrixXd& R, const Eigen::VectorXd& x0,
                                    const Eigen::VectorXd& u_prev, const Eigen::VectorXd& d,
                                    const Eigen::VectorXd& y_ref, int P, int M, int s) {
  const auto nu = m.B.cols();
  const auto ny = m.C.rows();
  const Eigen::MatrixXd theta = simulated_theta(m, P, M, s);
  const Eigen::VectorXd free = simulate(m, x0, u_prev, Eigen::VectorXd::Zero(nu * M), d, P, M, s);
  const Eigen::MatrixXd lq = Q.llt().matrixU();  // Q = Lqᵀ Lq
  const Eigen::MatrixXd lr = R.llt().matrixU();
  Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(ny * P + nu * M, nu * M);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(ny * P + nu * M);
  for (int j = 0; j < P; ++j) {
    lhs.middleRows(j * ny, ny) = lq * theta.middleRows(j * ny, ny);
    rhs.segment(j * ny, ny) = lq * (y_ref - free).segment(j * ny, ny);
  }
  for (int i = 0; i < M; ++i) lhs.block(ny * P + i * nu, i * nu, nu, nu) = lr;
  return lhs.colPivHouseholderQr().solve(rhs);
}

Eigen::VectorXd random_vector(int n, double scale, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = dist(gen);
  return v;
}

Eigen::MatrixXd random_spd(int n, double lo, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  Eigen::MatrixXd a(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) a(i, j) = dist(gen);
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd ev(n);
  for (int i = 0; i < n; ++i) ev(i) = lo + 0.5 * (dist(gen) + 1.0);
  return q * ev.asDiagonal() * q.transpose();
}

template <typename Scalar>
DiscreteStateSpace<4, 2, 2, Scalar> pendulum_model(Scalar dt, bool interleaved) {
  constexpr double J = 5.5728;
  constexpr double c = 5.152;
  constexpr double k = 9.81 * c;
  constexpr double L = 1.12;
  TransferFunction<2, Scalar> g;
  g.numerator << static_cast<Scalar>(J - L * c), Scalar(0), static_cast<Scalar>(k);
  g.denominator << static_cast<Scalar>(J), Scalar(0), static_cast<Scalar>(k);
  const auto axis = controllable_canonical(g).value;
  auto sys = block_diagonal(axis, axis);
  if (interleaved) {
    Eigen::PermutationMatrix<4, 4, int> swap_middle;
    swap_middle.indices() << 0, 2, 1, 3;  // an involution: the direction does not matter
    sys = permute_states(sys, swap_middle);
  }
  return discretize_zoh(sys, dt).value;
}

MpcTuning<2, 2> pendulum_like_tuning() {
  MpcTuning<2, 2> t;
  t.Q = 10.0 * Matrix<2, 2>::Identity();
  t.R = 80.0 * Matrix<2, 2>::Identity();
  t.input_limits.u_min = Vector<2>::Constant(-0.45);
  t.input_limits.u_max = Vector<2>::Constant(0.45);
  t.input_limits.du_min = Vector<2>::Constant(-0.01);
  t.input_limits.du_max = Vector<2>::Constant(0.01);
  return t;
}

template DiscreteStateSpace<4, 2, 2, double> pendulum_model(double, bool);
template DiscreteStateSpace<4, 2, 2, float> pendulum_model(float, bool);

}  // namespace ampc::test
