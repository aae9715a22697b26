#pragma once
/// @file
/// Status of every estimation call (setup and per-sample), with `to_string` (codes shared with
/// the other modules: see <ampc/core/status.hpp>).

#include <ampc/core/status.hpp>

namespace ampc {

/// Outcome of a filter call. Per-sample calls (`predict`, `update`, `step`) that do not succeed
/// leave the estimate and its covariance exactly as they were, so the output stays finite.
enum class EstimationStatus {
  Success,         ///< the call did what it says
  Regularized,     ///< succeeded, but a covariance needed diagonal jitter before its Cholesky
                   ///< factorization (UKF sigma points); see `succeeded`
  NotConfigured,   ///< `configure` has not succeeded yet; nothing was changed
  NonFiniteInput,  ///< an argument (u, y, x0, P0, ẑ) held NaN/Inf; the call was rejected
  InnovationNotPositiveDefinite,  ///< the innovation covariance S was not SPD; update skipped
  CovarianceNotPositiveDefinite,  ///< a state covariance was not SPD (initial P, or a UKF P
                                  ///< that stayed non-factorizable after jitter); call rejected
  NumericalIssue,     ///< the result would have been non-finite (overflow, or a model callable
                      ///< returned NaN/Inf); the call was rejected
  InvalidModel,       ///< setup: model matrices non-finite or dt not finite and positive
  InvalidCovariance,  ///< setup: Q not finite symmetric positive semidefinite, or R not finite
                      ///< symmetric positive definite
  InvalidParameters,  ///< setup: unscented-transform parameters out of range
  NotConverged,  ///< the Riccati iteration found no stabilizing solution within its bound (pair
                 ///< not stabilizable/detectable)
  ConstraintsInfeasible,  ///< an estimate projection found its constraint set empty; the
                          ///< estimate was not changed
  InvalidInput,           ///< a finite argument outside the `NumericDomain` (a denormal, or beyond
                          ///< ≈ 2.6e151 in double); nothing was changed
};

/// True for `EstimationStatus::Success` and `EstimationStatus::Regularized`, the two
/// outcomes after which the new estimate was stored.
[[nodiscard]] constexpr bool succeeded(EstimationStatus s) noexcept {
  return s == EstimationStatus::Success || s == EstimationStatus::Regularized;
}

/// Human-readable name of an `EstimationStatus`.
[[nodiscard]] constexpr const char* to_string(EstimationStatus s) noexcept {
  switch (s) {
    case EstimationStatus::Success:
      return "Success";
    case EstimationStatus::Regularized:
      return "Regularized";
    case EstimationStatus::NotConfigured:
      return "NotConfigured";
    case EstimationStatus::NonFiniteInput:
      return "NonFiniteInput";
    case EstimationStatus::InnovationNotPositiveDefinite:
      return "InnovationNotPositiveDefinite";
    case EstimationStatus::CovarianceNotPositiveDefinite:
      return "CovarianceNotPositiveDefinite";
    case EstimationStatus::NumericalIssue:
      return "NumericalIssue";
    case EstimationStatus::InvalidModel:
      return "InvalidModel";
    case EstimationStatus::InvalidCovariance:
      return "InvalidCovariance";
    case EstimationStatus::InvalidParameters:
      return "InvalidParameters";
    case EstimationStatus::NotConverged:
      return "NotConverged";
    case EstimationStatus::ConstraintsInfeasible:
      return "ConstraintsInfeasible";
    case EstimationStatus::InvalidInput:
      return "InvalidInput";
  }
  return "Unknown";
}

}  // namespace ampc
