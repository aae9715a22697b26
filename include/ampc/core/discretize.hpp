#pragma once
/// @file
/// Exact zero-order-hold discretization of a continuous LTI model.

#include <ampc/core/matrix_exponential.hpp>
#include <ampc/core/model_status.hpp>
#include <ampc/core/state_space.hpp>

#include <cmath>
#include <type_traits>

namespace ampc {

/// Exact zero-order-hold discretization:
/// \f$\exp\!\left(\begin{bmatrix}A & B\\ 0 & 0\end{bmatrix} dt\right) =
/// \begin{bmatrix}A_d & B_d\\ 0 & I\end{bmatrix}\f$, \f$C_d = C,\; D_d = D\f$.
/// The exponential is @ref matrix_exponential (scaling and squaring with a Padé approximant,
/// Higham 2005). On failure the result holds a status and the harmless default model (A = I,
/// rest 0). Setup-time function; allocation-free.
/// @param sys continuous model (Nx states, Nu inputs, Ny outputs)
/// @param dt  sample time, finite and > 0
template <int Nx, int Nu, int Ny, typename Scalar>
[[nodiscard]] ModelResult<DiscreteStateSpace<Nx, Nu, Ny, Scalar>> discretize_zoh(
    const StateSpace<Nx, Nu, Ny, Scalar>& sys, std::type_identity_t<Scalar> dt) noexcept {
  ModelResult<DiscreteStateSpace<Nx, Nu, Ny, Scalar>> result;
  if (!(std::isfinite(dt) && dt > Scalar(0))) {
    result.status = ModelStatus::InvalidTimeStep;
    return result;
  }
  if (!sys.is_finite()) {
    result.status = ModelStatus::NonFiniteInput;
    return result;
  }
  Matrix<Nx + Nu, Nx + Nu, Scalar> augmented = Matrix<Nx + Nu, Nx + Nu, Scalar>::Zero();
  augmented.template topLeftCorner<Nx, Nx>() = sys.A * dt;
  augmented.template topRightCorner<Nx, Nu>() = sys.B * dt;
  Matrix<Nx + Nu, Nx + Nu, Scalar> phi;
  if (!matrix_exponential(augmented, phi)) {
    result.status = ModelStatus::NumericalIssue;
    return result;
  }
  result.value.A = phi.template topLeftCorner<Nx, Nx>();
  result.value.B = phi.template topRightCorner<Nx, Nu>();
  result.value.C = sys.C;
  result.value.D = sys.D;
  result.value.dt = dt;
  return result;
}

}  // namespace ampc
