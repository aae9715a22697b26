#pragma once
/// @file
/// Outcome of a QP solve or of a Hessian setup (codes shared with the other modules: see
/// <ampc/core/status.hpp>).

#include <ampc/core/status.hpp>

namespace ampc {

/// Status of @ref ActiveSetSolver::set_hessian, @ref ActiveSetSolver::solve and
/// @ref ActiveSetSolver::resolve. What the result's `x` holds in each case is documented on
/// @ref QpResult.
enum class QpStatus {
  Success,         ///< optimal to the tolerances of @ref QpSettings (setup: H accepted)
  MaxIterations,   ///< QpSettings::max_iterations working-set changes did not reach optimality
  Infeasible,      ///< the constraints admit no point (crossed bounds, contradictory rows, ...)
  NonConvex,       ///< H is not (numerically) positive definite
  NotConfigured,   ///< resolve() before a Hessian was accepted
  NonFiniteInput,  ///< NaN/Inf in H, g, A or a bound (a bound may be ±∞ on its own side)
  InvalidInput,    ///< asymmetric H, invalid settings, lb = +∞ / ub = −∞, or a finite entry
                   ///< outside the `NumericDomain`
  NumericalIssue,  ///< finite data, but −H⁻¹g, the iteration or the result overflowed
};

/// Human-readable name of a @ref QpStatus.
[[nodiscard]] constexpr const char* to_string(QpStatus s) noexcept {
  switch (s) {
    case QpStatus::Success:
      return "Success";
    case QpStatus::MaxIterations:
      return "MaxIterations";
    case QpStatus::Infeasible:
      return "Infeasible";
    case QpStatus::NonConvex:
      return "NonConvex";
    case QpStatus::NotConfigured:
      return "NotConfigured";
    case QpStatus::NonFiniteInput:
      return "NonFiniteInput";
    case QpStatus::InvalidInput:
      return "InvalidInput";
    case QpStatus::NumericalIssue:
      return "NumericalIssue";
  }
  return "Unknown";
}

}  // namespace ampc
