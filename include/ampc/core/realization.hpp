#pragma once
/// @file
/// State-space realization of proper transfer functions (controllable canonical form) and
/// block-diagonal MIMO composition; used for the paper's eq. 4–5, where the cart position
/// drives the pendulum through its second derivative so that D ≠ 0.

#include <ampc/core/model_status.hpp>
#include <ampc/core/state_space.hpp>

#include <Eigen/LU>

#include <complex>

namespace ampc {

/// Proper SISO transfer function of order N,
/// \f$G(s) = \frac{b_0 s^N + \dots + b_N}{a_0 s^N + \dots + a_N}\f$, coefficients highest power
/// first.
template <int N, typename Scalar = double>
struct TransferFunction {
  static_assert(N >= 1, "TransferFunction: the order N must be at least 1");
  static constexpr int order = N;  ///< N, the degree of the denominator
  using scalar_type = Scalar;      ///< coefficient type
  Vector<N + 1, Scalar> numerator = Vector<N + 1, Scalar>::Zero();    ///< b_0 … b_N
  Vector<N + 1, Scalar> denominator = Vector<N + 1, Scalar>::Zero();  ///< a_0 … a_N, a_0 ≠ 0

  /// G(s) by Horner's scheme.
  [[nodiscard]] std::complex<Scalar> operator()(std::complex<Scalar> s) const noexcept {
    std::complex<Scalar> num(0), den(0);
    for (int i = 0; i <= N; ++i) {
      num = num * s + numerator(i);
      den = den * s + denominator(i);
    }
    return num / den;
  }
};

/// Controllable canonical realization of a proper SISO transfer function:
/// \f$\dot x_i = x_{i+1}\f$ (i < N), \f$\dot x_N = -\sum_i \bar a_{N+1-i} x_i + u\f$,
/// \f$y = \sum_i (\bar b_{N+1-i} - \bar b_0 \bar a_{N+1-i}) x_i + \bar b_0 u\f$, with
/// \f$\bar a = a/a_0,\ \bar b = b/a_0\f$. The feedthrough is \f$D = b_0/a_0\f$.
template <int N, typename Scalar>
[[nodiscard]] ModelResult<StateSpace<N, 1, 1, Scalar>> controllable_canonical(
    const TransferFunction<N, Scalar>& tf) noexcept {
  ModelResult<StateSpace<N, 1, 1, Scalar>> result;
  if (!tf.numerator.allFinite() || !tf.denominator.allFinite()) {
    result.status = ModelStatus::NonFiniteInput;
    return result;
  }
  if (tf.denominator(0) == Scalar(0)) {
    result.status = ModelStatus::ImproperDenominator;
    return result;
  }
  const Vector<N + 1, Scalar> a = tf.denominator / tf.denominator(0);
  const Vector<N + 1, Scalar> b = tf.numerator / tf.denominator(0);
  auto& sys = result.value;
  sys.A.template topRightCorner<N - 1, N - 1>().setIdentity();
  for (int i = 0; i < N; ++i) {
    sys.A(N - 1, i) = -a(N - i);
    sys.C(0, i) = b(N - i) - b(0) * a(N - i);
  }
  sys.B(N - 1, 0) = Scalar(1);
  sys.D(0, 0) = b(0);
  return result;
}

/// Block-diagonal composition: the systems act in parallel on disjoint inputs and outputs,
/// \f$x = [x_1; x_2],\ u = [u_1; u_2],\ y = [y_1; y_2]\f$.
template <int Nx1, int Nu1, int Ny1, int Nx2, int Nu2, int Ny2, typename Scalar>
[[nodiscard]] StateSpace<Nx1 + Nx2, Nu1 + Nu2, Ny1 + Ny2, Scalar> block_diagonal(
    const StateSpace<Nx1, Nu1, Ny1, Scalar>& first,
    const StateSpace<Nx2, Nu2, Ny2, Scalar>& second) noexcept {
  StateSpace<Nx1 + Nx2, Nu1 + Nu2, Ny1 + Ny2, Scalar> sys;
  sys.A.template topLeftCorner<Nx1, Nx1>() = first.A;
  sys.A.template bottomRightCorner<Nx2, Nx2>() = second.A;
  sys.B.template topLeftCorner<Nx1, Nu1>() = first.B;
  sys.B.template bottomRightCorner<Nx2, Nu2>() = second.B;
  sys.C.template topLeftCorner<Ny1, Nx1>() = first.C;
  sys.C.template bottomRightCorner<Ny2, Nx2>() = second.C;
  sys.D.template topLeftCorner<Ny1, Nu1>() = first.D;
  sys.D.template bottomRightCorner<Ny2, Nu2>() = second.D;
  return sys;
}

/// Block-diagonal composition of three or more systems, left to right.
template <typename First, typename Second, typename... Rest>
requires(sizeof...(Rest) > 0)
    [[nodiscard]] auto block_diagonal(const First& first, const Second& second,
                                      const Rest&... rest) noexcept {
  return block_diagonal(block_diagonal(first, second), rest...);
}

/// State reordering \f$x_{new}(i) = x_{old}(p_i)\f$; the input-output behaviour is unchanged.
/// Used, e.g., to interleave the per-axis states of a block-diagonal model (eq. 10's layout).
template <int Nx, int Nu, int Ny, typename Scalar>
[[nodiscard]] StateSpace<Nx, Nu, Ny, Scalar> permute_states(
    const StateSpace<Nx, Nu, Ny, Scalar>& sys,
    const Eigen::PermutationMatrix<Nx, Nx, int>& new_from_old) noexcept {
  StateSpace<Nx, Nu, Ny, Scalar> out = sys;
  out.A = new_from_old * sys.A * new_from_old.transpose();
  out.B = new_from_old * sys.B;
  out.C = sys.C * new_from_old.transpose();
  return out;
}

/// Transfer matrix \f$G(s) = C (sI - A)^{-1} B + D\f$ of a continuous model at complex s.
template <int Nx, int Nu, int Ny, typename Scalar>
[[nodiscard]] Matrix<Ny, Nu, std::complex<Scalar>> frequency_response(
    const StateSpace<Nx, Nu, Ny, Scalar>& sys, std::complex<Scalar> s) {
  using Complex = std::complex<Scalar>;
  const Matrix<Nx, Nx, Complex> resolvent =
      Matrix<Nx, Nx, Complex>::Identity() * s - sys.A.template cast<Complex>();
  const Matrix<Nx, Nu, Complex> solved =
      resolvent.partialPivLu().solve(sys.B.template cast<Complex>());
  return sys.C.template cast<Complex>() * solved + sys.D.template cast<Complex>();
}

}  // namespace ampc
