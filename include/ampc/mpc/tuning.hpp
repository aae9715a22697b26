#pragma once
/// @file
/// Tuning of the condensed MPC: the weights of eq. 6, the limits and the output window.

#include <ampc/core/matrix_checks.hpp>
#include <ampc/core/types.hpp>
#include <ampc/mpc/constraints.hpp>
#include <ampc/mpc/prediction.hpp>

#include <cmath>
#include <limits>

namespace ampc {

/// Everything `configure` needs besides the model. The paper's values are Q = diag(10, 10),
/// R = diag(80, 80). Controllers with soft output limits (Pc > 0) take
/// @ref SoftLimitedMpcTuning instead, so limits cannot be given to a controller that would
/// ignore them.
template <int Nu, int Ny, typename Scalar = double>
struct MpcTuning {
  /// Output weight Q of eq. 6 (Ny×Ny), symmetric positive semidefinite.
  Matrix<Ny, Ny, Scalar> Q = Matrix<Ny, Ny, Scalar>::Identity();
  /// Move weight R of eq. 6 (Nu×Nu), symmetric positive definite.
  Matrix<Nu, Nu, Scalar> R = Matrix<Nu, Nu, Scalar>::Identity();
  InputLimits<Nu, Scalar> input_limits{};  ///< hard limits on u and Δu
  /// Output window of the cost: eq. 6 literally (default) or y_{k+1} … y_{k+P}.
  OutputWindow window = OutputWindow::CurrentStep;
};

/// The tuning of a controller with a constraint horizon Pc > 0: @ref MpcTuning plus the soft
/// output limits over the first Pc predicted outputs (the controller's `Tuning` type).
template <int Nu, int Ny, typename Scalar = double>
struct SoftLimitedMpcTuning : MpcTuning<Nu, Ny, Scalar> {
  OutputLimits<Ny, Scalar> output_limits{};  ///< soft limits with their penalties
};

namespace detail {

/// Q symmetric positive semidefinite and R symmetric positive definite, both to 100·ε relative.
template <int Nu, int Ny, typename Scalar>
[[nodiscard]] bool weights_are_valid(const MpcTuning<Nu, Ny, Scalar>& tuning) noexcept {
  const Scalar tolerance = Scalar(100) * std::numeric_limits<Scalar>::epsilon();
  return ampc::is_positive_semidefinite(tuning.Q, tolerance) &&
         ampc::is_positive_definite(tuning.R, tolerance);
}

}  // namespace detail

}  // namespace ampc
