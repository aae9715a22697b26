#pragma once
/// @file
/// Continuous and discrete linear time-invariant state-space models.

#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>

#include <cmath>

namespace ampc {

/// Continuous-time LTI model \f$\dot x = A x + B u,\; y = C x + D u\f$.
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs.
template <int Nx, int Nu, int Ny, typename Scalar = double>
struct StateSpace {
  static constexpr int num_states = Nx;              ///< Nx
  static constexpr int num_inputs = Nu;              ///< Nu
  static constexpr int num_outputs = Ny;             ///< Ny
  using scalar_type = Scalar;                        ///< floating-point type
  using StateVector = Vector<Nx, Scalar>;            ///< x, Nx
  using InputVector = Vector<Nu, Scalar>;            ///< u, Nu
  using OutputVector = Vector<Ny, Scalar>;           ///< y, Ny
  using StateMatrix = Matrix<Nx, Nx, Scalar>;        ///< A, Nx×Nx
  using InputMatrix = Matrix<Nx, Nu, Scalar>;        ///< B, Nx×Nu
  using OutputMatrix = Matrix<Ny, Nx, Scalar>;       ///< C, Ny×Nx
  using FeedthroughMatrix = Matrix<Ny, Nu, Scalar>;  ///< D, Ny×Nu

  StateMatrix A = StateMatrix::Zero();              ///< Nx×Nx system matrix
  InputMatrix B = InputMatrix::Zero();              ///< Nx×Nu input matrix
  OutputMatrix C = OutputMatrix::Zero();            ///< Ny×Nx output matrix
  FeedthroughMatrix D = FeedthroughMatrix::Zero();  ///< Ny×Nu feedthrough

  /// \f$\dot x = A x + B u\f$.
  [[nodiscard]] StateVector derivative(const StateVector& x, const InputVector& u) const noexcept {
    return A * x + B * u;
  }
  /// \f$y = C x + D u\f$.
  [[nodiscard]] OutputVector output(const StateVector& x, const InputVector& u) const noexcept {
    return C * x + D * u;
  }
  /// True when A, B, C and D hold no NaN or ±Inf.
  [[nodiscard]] bool is_finite() const noexcept {
    return A.allFinite() && B.allFinite() && C.allFinite() && D.allFinite();
  }
};

/// Discrete-time LTI model \f$x_{k+1} = A x_k + B u_k,\; y_k = C x_k + D u_k\f$
/// (the paper's eq. 4–5) with sample time `dt`.
template <int Nx, int Nu, int Ny, typename Scalar = double>
struct DiscreteStateSpace {
  static constexpr int num_states = Nx;              ///< Nx
  static constexpr int num_inputs = Nu;              ///< Nu
  static constexpr int num_outputs = Ny;             ///< Ny
  using scalar_type = Scalar;                        ///< floating-point type
  using StateVector = Vector<Nx, Scalar>;            ///< x, Nx
  using InputVector = Vector<Nu, Scalar>;            ///< u, Nu
  using OutputVector = Vector<Ny, Scalar>;           ///< y, Ny
  using StateMatrix = Matrix<Nx, Nx, Scalar>;        ///< A, Nx×Nx
  using InputMatrix = Matrix<Nx, Nu, Scalar>;        ///< B, Nx×Nu
  using OutputMatrix = Matrix<Ny, Nx, Scalar>;       ///< C, Ny×Nx
  using FeedthroughMatrix = Matrix<Ny, Nu, Scalar>;  ///< D, Ny×Nu

  StateMatrix A = StateMatrix::Identity();          ///< Nx×Nx transition matrix
  InputMatrix B = InputMatrix::Zero();              ///< Nx×Nu input matrix
  OutputMatrix C = OutputMatrix::Zero();            ///< Ny×Nx output matrix
  FeedthroughMatrix D = FeedthroughMatrix::Zero();  ///< Ny×Nu feedthrough
  Scalar dt = Scalar(1);                            ///< sample time in seconds (> 0)

  /// \f$x_{k+1} = A x_k + B u_k\f$ (eq. 4).
  [[nodiscard]] StateVector next_state(const StateVector& x, const InputVector& u) const noexcept {
    return A * x + B * u;
  }
  /// \f$y_k = C x_k + D u_k\f$ (eq. 5).
  [[nodiscard]] OutputVector output(const StateVector& x, const InputVector& u) const noexcept {
    return C * x + D * u;
  }
  /// True when the matrices hold no NaN or ±Inf and dt is finite and positive.
  [[nodiscard]] bool is_finite() const noexcept {
    return A.allFinite() && B.allFinite() && C.allFinite() && D.allFinite() && std::isfinite(dt) &&
           dt > Scalar(0);
  }
  /// True when every finite entry of A, B, C, D and dt lies in the numeric domain
  /// (`ampc::NumericDomain`).
  [[nodiscard]] bool is_in_numeric_domain() const noexcept {
    return in_numeric_domain(A) && in_numeric_domain(B) && in_numeric_domain(C) &&
           in_numeric_domain(D) && NumericDomain<Scalar>::contains(dt);
  }
};

}  // namespace ampc
