#pragma once
/// @file
/// Status and result of one MPC step (and the status of the setup calls).

#include <ampc/core/types.hpp>
#include <ampc/mpc/model_validity.hpp>
#include <ampc/qp/qp_status.hpp>

namespace ampc {

/// Outcome of an MPC setup (`configure`) or step (codes shared with the other modules: see
/// <ampc/core/status.hpp>). Every status other than Success returned by
/// a step comes with the documented safe input (see @ref MpcResult), never NaN.
enum class MpcStatus {
  Success,         ///< setup accepted / QP solved: u = u_{k-1} + Δu_k
  SolverFailed,    ///< the QP did not return Success (see MpcResult::qp_status): safe input
  NonFiniteInput,  ///< NaN/Inf in x̂, d̂, Y_d or u_{k-1}: safe input
  InvalidModel,    ///< NaN/Inf model matrices or an overflowing prediction (setup or adaptive step)
  InvalidWeights,  ///< setup: Q not symmetric PSD, R not symmetric PD, or H not positive definite
  InvalidLimits,   ///< setup: crossed or NaN limits, Δu limits excluding 0, bad penalties
  NotConfigured,   ///< step before a successful configure: safe input
  InvalidInput,    ///< a finite argument outside the `NumericDomain` (setup: not configured;
                   ///< step: safe input)
};

/// Human-readable name of an @ref MpcStatus.
[[nodiscard]] constexpr const char* to_string(MpcStatus s) noexcept {
  switch (s) {
    case MpcStatus::Success:
      return "Success";
    case MpcStatus::SolverFailed:
      return "SolverFailed";
    case MpcStatus::NonFiniteInput:
      return "NonFiniteInput";
    case MpcStatus::InvalidModel:
      return "InvalidModel";
    case MpcStatus::InvalidWeights:
      return "InvalidWeights";
    case MpcStatus::InvalidLimits:
      return "InvalidLimits";
    case MpcStatus::NotConfigured:
      return "NotConfigured";
    case MpcStatus::InvalidInput:
      return "InvalidInput";
  }
  return "Unknown";
}

/// What one MPC step returns (held by the controller, returned by const reference).
///
/// **Failure policy.** When @ref status is not Success, @ref u is the *safe input*: the
/// previous input (its non-finite components replaced by the controller's last output)
/// projected onto the input box [u_min, u_max], then limited to one admissible move
/// [du_min, du_max] from the previous input. It is finite and satisfies every input limit
/// that one move can reach (all of them when u_{k-1} was within limits). @ref delta_u then
/// holds that single move followed by zeros, and @ref predicted_outputs its prediction (zeros
/// when x̂ or the model is not finite). The QP warm start is reset after a solver failure.
/// @tparam Nu inputs, @tparam Ny outputs, @tparam P prediction, @tparam M control horizon
template <int Nu, int Ny, int P, int M, typename Scalar = double>
struct MpcResult {
  /// Success, or why the step failed (then @ref u is the safe input described above).
  MpcStatus status = MpcStatus::NotConfigured;
  /// Status of the QP; NotConfigured when the step was rejected before the QP was posed.
  QpStatus qp_status = QpStatus::NotConfigured;
  int iterations = 0;                                 ///< QP working-set changes
  Vector<Nu, Scalar> u = Vector<Nu, Scalar>::Zero();  ///< input to apply, u_k (Nu)
  /// \f$\Delta U = [\Delta u_k; \dots; \Delta u_{k+M-1}]\f$ (Nu·M).
  Vector<Nu * M, Scalar> delta_u = Vector<Nu * M, Scalar>::Zero();
  /// Predicted outputs \f$Y = \Psi x_k + \Gamma u_{k-1} + \Theta \Delta U (+ \Xi d)\f$ over
  /// the output window (P·Ny, stacked like Y_d).
  Vector<Ny * P, Scalar> predicted_outputs = Vector<Ny * P, Scalar>::Zero();
  /// Soft output-limit slack ε ≥ 0 (largest relaxation of any output limit; 0 without
  /// soft limits).
  Scalar slack = Scalar(0);
  /// Adaptive MPCs: whether this step's model was used (Accepted) or rejected by the
  /// @ref ModelValidityPolicy (then the last accepted model predicted). Always Accepted for the
  /// controllers with a fixed model.
  ModelCheck model_check = ModelCheck::Accepted;

  /// True when @ref status is MpcStatus::Success.
  [[nodiscard]] explicit operator bool() const noexcept { return status == MpcStatus::Success; }
};

}  // namespace ampc
