#pragma once
/// @file
/// Solution, multipliers and diagnostics of a QP solve.

#include <ampc/core/types.hpp>
#include <ampc/qp/qp_status.hpp>

namespace ampc {

/// Result of @ref ActiveSetSolver::solve / @ref ActiveSetSolver::resolve.
///
/// **Multiplier sign convention** (the one of qpOASES): at the returned point
/// \f[ H x + g = A^T \lambda_A + \lambda_b , \f]
/// with \f$\lambda\f$ = `constraint_multipliers` (Nc) and \f$\lambda_b\f$ = `bound_multipliers`
/// (Nv). A multiplier is ≥ 0 when its lower side is active, ≤ 0 when its upper side is active,
/// 0 when the constraint is inactive, and of either sign for an equality.
///
/// **What x holds** (always finite, never NaN):
/// - `Success`: the optimum.
/// - `MaxIterations`, `Infeasible`: the last iterate of the dual method, i.e. the minimizer of
///   the objective subject to the constraints of the final working set held as equalities (the
///   unconstrained minimizer \f$-H^{-1}g\f$ when crossed bounds are found before iterating). It
///   satisfies the working-set constraints but may violate others: see `max_violation`.
/// - `NotConfigured`, `NonFiniteInput`, `InvalidInput`, `NonConvex`, `NumericalIssue`: x = 0,
/// multipliers 0, objective 0 (for the
///   Δu formulation of the MPC, x = 0 means "keep the previous input").
template <int Nv, int Nc, typename Scalar = double>
struct QpResult {
  QpStatus status = QpStatus::NotConfigured;          ///< NotConfigured until the first solve
  Vector<Nv, Scalar> x = Vector<Nv, Scalar>::Zero();  ///< Nv primal point
  Vector<Nv, Scalar> bound_multipliers = Vector<Nv, Scalar>::Zero();       ///< Nv, see above
  Vector<Nc, Scalar> constraint_multipliers = Vector<Nc, Scalar>::Zero();  ///< Nc, see above
  int iterations = 0;  ///< working-set changes made (0 when the unconstrained optimum is feasible)
  int active_constraints = 0;        ///< size of the final working set (bounds + rows)
  Scalar objective = Scalar(0);      ///< \f$\tfrac12 x^T H x + g^T x\f$ at x
  Scalar max_violation = Scalar(0);  ///< largest constraint violation at x (0 when feasible)

  /// True when @ref status is QpStatus::Success.
  [[nodiscard]] explicit operator bool() const noexcept { return status == QpStatus::Success; }
};

}  // namespace ampc
