#pragma once
/// @file
/// Continuous and discrete linear time-invariant state-space models: one template,
/// `LtiModel`, for both, so that the two share their sizes, types and checks.

#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>

#include <cmath>
#include <type_traits>

namespace ampc {

/// Whether a model's state evolves in continuous time (\f$\dot x\f$) or per sample
/// (\f$x_{k+1}\f$).
enum class TimeDomain {
  Continuous,  ///< \f$\dot x = A x + B u\f$
  Discrete,    ///< \f$x_{k+1} = A x_k + B u_k\f$, sample time dt
};

/// The sample time of a continuous model: none. An empty placeholder that takes no storage
/// and accepts no value, so `StateSpace{A, B, C, D, dt}` does not compile.
struct NoSampleTime {};

/// Linear time-invariant model with the output \f$y = C x + D u\f$ and either
/// \f$\dot x = A x + B u\f$ (TimeDomain::Continuous) or \f$x_{k+1} = A x_k + B u_k\f$ with the
/// sample time `dt` (TimeDomain::Discrete, the paper's eq. 4–5). A flat aggregate: initialized
/// as `{A, B, C, D}` (then `dt`), also with designated initializers. The default model holds
/// its state (A = 0 in continuous time, A = I in discrete time) and has B = C = D = 0. Use it
/// through the aliases `StateSpace` and `DiscreteStateSpace`.
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs.
template <int Nx, int Nu, int Ny, typename Scalar, TimeDomain Domain>
struct LtiModel {
  static constexpr int num_states = Nx;                                ///< Nx
  static constexpr int num_inputs = Nu;                                ///< Nu
  static constexpr int num_outputs = Ny;                               ///< Ny
  static constexpr TimeDomain time_domain = Domain;                    ///< continuous or discrete
  static constexpr bool is_discrete = Domain == TimeDomain::Discrete;  ///< has a sample time
  using scalar_type = Scalar;                                          ///< floating-point type
  using StateVector = Vector<Nx, Scalar>;                              ///< x, Nx
  using InputVector = Vector<Nu, Scalar>;                              ///< u, Nu
  using OutputVector = Vector<Ny, Scalar>;                             ///< y, Ny
  using StateMatrix = Matrix<Nx, Nx, Scalar>;                          ///< A, Nx×Nx
  using InputMatrix = Matrix<Nx, Nu, Scalar>;                          ///< B, Nx×Nu
  using OutputMatrix = Matrix<Ny, Nx, Scalar>;                         ///< C, Ny×Nx
  using FeedthroughMatrix = Matrix<Ny, Nu, Scalar>;                    ///< D, Ny×Nu
  /// dt's type: Scalar for a discrete model, `NoSampleTime` (empty) for a continuous one.
  using SampleTime = std::conditional_t<is_discrete, Scalar, NoSampleTime>;

  StateMatrix A = holding_state_matrix();           ///< Nx×Nx system (transition) matrix
  InputMatrix B = InputMatrix::Zero();              ///< Nx×Nu input matrix
  OutputMatrix C = OutputMatrix::Zero();            ///< Ny×Nx output matrix
  FeedthroughMatrix D = FeedthroughMatrix::Zero();  ///< Ny×Nu feedthrough
  /// Sample time in seconds (> 0; default 1) of a discrete model; empty for a continuous one.
  [[no_unique_address]] SampleTime dt = unit_sample_time();

  /// \f$\dot x = A x + B u\f$ (continuous models).
  [[nodiscard]] StateVector derivative(const StateVector& x, const InputVector& u) const noexcept
      requires(!is_discrete) {
    return A * x + B * u;
  }
  /// \f$x_{k+1} = A x_k + B u_k\f$ (eq. 4; discrete models).
  [[nodiscard]] StateVector next_state(const StateVector& x,
                                       const InputVector& u) const noexcept requires is_discrete {
    return A * x + B * u;
  }
  /// \f$y = C x + D u\f$ (eq. 5).
  [[nodiscard]] OutputVector output(const StateVector& x, const InputVector& u) const noexcept {
    return C * x + D * u;
  }
  /// True when A, B, C and D hold no NaN or ±Inf (and dt, if any, is finite and positive).
  [[nodiscard]] bool is_finite() const noexcept {
    const bool matrices = A.allFinite() && B.allFinite() && C.allFinite() && D.allFinite();
    if constexpr (is_discrete) {
      return matrices && std::isfinite(dt) && dt > Scalar(0);
    } else {
      return matrices;
    }
  }
  /// True when every finite entry of A, B, C, D (and dt, if any) lies in the numeric domain
  /// (`ampc::NumericDomain`).
  [[nodiscard]] bool is_in_numeric_domain() const noexcept {
    const bool matrices = in_numeric_domain(A, B, C, D);
    if constexpr (is_discrete) {
      return matrices && NumericDomain<Scalar>::contains(dt);
    } else {
      return matrices;
    }
  }

 private:
  // The A of a model whose state stays put: ẋ = 0 or x_{k+1} = x_k.
  static StateMatrix holding_state_matrix() noexcept {
    return is_discrete ? StateMatrix(StateMatrix::Identity()) : StateMatrix(StateMatrix::Zero());
  }
  static SampleTime unit_sample_time() noexcept {
    if constexpr (is_discrete) {
      return Scalar(1);
    } else {
      return {};
    }
  }
};

/// Continuous-time LTI model \f$\dot x = A x + B u,\; y = C x + D u\f$.
template <int Nx, int Nu, int Ny, typename Scalar = double>
using StateSpace = LtiModel<Nx, Nu, Ny, Scalar, TimeDomain::Continuous>;

/// Discrete-time LTI model \f$x_{k+1} = A x_k + B u_k,\; y_k = C x_k + D u_k\f$
/// (the paper's eq. 4–5) with sample time `dt`.
template <int Nx, int Nu, int Ny, typename Scalar = double>
using DiscreteStateSpace = LtiModel<Nx, Nu, Ny, Scalar, TimeDomain::Discrete>;

}  // namespace ampc
