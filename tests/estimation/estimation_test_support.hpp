#pragma once
// Shared by the estimation suite: a test plant, Gaussian sampling and χ² quantiles. (Eigen's
// runtime allocation check, EIGEN_RUNTIME_NO_MALLOC, is on for the whole suite:
// tests/CMakeLists.txt.)

#include <ampc/core/discretize.hpp>
#include <ampc/estimation/estimation.hpp>

#include <ampc_test_support.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <random>

namespace ampc::test {

/// Two damped oscillators in the pendulum's layout: x = [q₁, q₂, q̇₁, q̇₂], u = [u₁, u₂] acting on
/// the accelerations (rows 3–4), y = positions plus a feedthrough (D ≠ 0 as in the paper),
/// discretized exactly with dt = 0.05 s.
template <typename Scalar = double>
DiscreteStateSpace<4, 2, 2, Scalar> oscillator_pair() {
  StateSpace<4, 2, 2, double> sys;
  const double w1 = 2.0, w2 = 3.0, zeta = 0.1;
  sys.A << 0, 0, 1, 0,                 //
      0, 0, 0, 1,                      //
      -w1 * w1, 0, -2 * zeta * w1, 0,  //
      0, -w2 * w2, 0, -2 * zeta * w2;
  sys.B << 0, 0, 0, 0, w1 * w1, 0, 0, w2 * w2;
  sys.C << 1, 0, 0, 0, 0, 1, 0, 0;
  sys.D << 0.3, 0, 0, -0.2;
  const auto discrete = discretize_zoh(sys, 0.05);
  REQUIRE(discrete);
  DiscreteStateSpace<4, 2, 2, Scalar> result;
  result.A = discrete.value.A.cast<Scalar>();
  result.B = discrete.value.B.cast<Scalar>();
  result.C = discrete.value.C.cast<Scalar>();
  result.D = discrete.value.D.cast<Scalar>();
  result.dt = Scalar(0.05);
  return result;
}

/// Draws from N(0, covariance) in double (the truth is simulated in double for every Scalar).
template <int N>
class GaussianSampler {
 public:
  explicit GaussianSampler(const Matrix<N, N, double>& covariance)
      : factor_(covariance.llt().matrixL()) {}
  Vector<N, double> operator()(std::mt19937_64& rng) {
    Vector<N, double> z;
    for (int i = 0; i < N; ++i) z(i) = normal_(rng);
    return factor_ * z;
  }

 private:
  Matrix<N, N, double> factor_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// Quantile of χ²(dof) at the standard-normal quantile z (Wilson–Hilferty; relative error
/// below 1e-3 for dof ≥ 50): z = ±1.959964 gives the two-sided 95 % bounds.
inline double chi_square_quantile(double dof, double z) {
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

/// Standard-normal 97.5 % quantile.
inline constexpr double z975 = 1.959963984540054;

}  // namespace ampc::test
