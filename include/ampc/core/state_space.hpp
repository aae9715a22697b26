#pragma once
/// @file
/// Continuous and discrete linear time-invariant state-space models.

#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>

#include <cmath>

namespace ampc {

/// The sizes, types and matrices that `StateSpace` and `DiscreteStateSpace` share: the two
/// models differ only in what the first equation means (ẋ or x_{k+1}), the sample time and the
/// default A. The matrices live here, not in the models, so that both models stay aggregates
/// initialized in the order A, B, C, D: `{A, B, C, D}`, and `{A, B, C, D, dt}` for the discrete
/// one (which clang's -Wmissing-braces would have written `{{A, B, C, D}, dt}`).
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam Scalar floating-point type
/// @tparam IdentityA A defaults to the identity (x_{k+1} = x_k) instead of zero (ẋ = 0): for
///         either model the default holds the state still.
template <int Nx, int Nu, int Ny, typename Scalar, bool IdentityA>
struct StateSpaceMatrices {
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

  /// Nx×Nx system (continuous) or transition (discrete) matrix.
  StateMatrix A =
      IdentityA ? StateMatrix(StateMatrix::Identity()) : StateMatrix(StateMatrix::Zero());
  InputMatrix B = InputMatrix::Zero();              ///< Nx×Nu input matrix
  OutputMatrix C = OutputMatrix::Zero();            ///< Ny×Nx output matrix
  FeedthroughMatrix D = FeedthroughMatrix::Zero();  ///< Ny×Nu feedthrough

  /// \f$y = C x + D u\f$ (eq. 5 for the discrete model).
  [[nodiscard]] OutputVector output(const StateVector& x, const InputVector& u) const noexcept {
    return C * x + D * u;
  }

 protected:
  /// True when A, B, C and D hold no NaN or ±Inf (the models add their own conditions).
  [[nodiscard]] bool matrices_finite() const noexcept {
    return A.allFinite() && B.allFinite() && C.allFinite() && D.allFinite();
  }
};

/// Continuous-time LTI model \f$\dot x = A x + B u,\; y = C x + D u\f$ (A = 0 by default).
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs.
template <int Nx, int Nu, int Ny, typename Scalar = double>
struct StateSpace : StateSpaceMatrices<Nx, Nu, Ny, Scalar, false> {
  /// \f$\dot x = A x + B u\f$.
  [[nodiscard]] Vector<Nx, Scalar> derivative(const Vector<Nx, Scalar>& x,
                                              const Vector<Nu, Scalar>& u) const noexcept {
    return this->A * x + this->B * u;
  }
  /// True when A, B, C and D hold no NaN or ±Inf.
  [[nodiscard]] bool is_finite() const noexcept { return this->matrices_finite(); }
};

/// Discrete-time LTI model \f$x_{k+1} = A x_k + B u_k,\; y_k = C x_k + D u_k\f$
/// (the paper's eq. 4–5) with sample time `dt` (A = I by default).
template <int Nx, int Nu, int Ny, typename Scalar = double>
struct DiscreteStateSpace : StateSpaceMatrices<Nx, Nu, Ny, Scalar, true> {
  Scalar dt = Scalar(1);  ///< sample time in seconds (> 0)

  /// \f$x_{k+1} = A x_k + B u_k\f$ (eq. 4).
  [[nodiscard]] Vector<Nx, Scalar> next_state(const Vector<Nx, Scalar>& x,
                                              const Vector<Nu, Scalar>& u) const noexcept {
    return this->A * x + this->B * u;
  }
  /// True when the matrices hold no NaN or ±Inf and dt is finite and positive.
  [[nodiscard]] bool is_finite() const noexcept {
    return this->matrices_finite() && std::isfinite(dt) && dt > Scalar(0);
  }
  /// True when every finite entry of A, B, C, D and dt lies in the numeric domain
  /// (`ampc::NumericDomain`).
  [[nodiscard]] bool is_in_numeric_domain() const noexcept {
    return in_numeric_domain(this->A) && in_numeric_domain(this->B) && in_numeric_domain(this->C) &&
           in_numeric_domain(this->D) && NumericDomain<Scalar>::contains(dt);
  }
};

}  // namespace ampc
