#pragma once
/// @file
/// Karush–Kuhn–Tucker residuals of a QP result: an independent optimality check.

#include <ampc/qp/qp_problem.hpp>
#include <ampc/qp/qp_result.hpp>

#include <algorithm>
#include <cmath>

namespace ampc {

/// The four parts of the KKT conditions of @ref QpProblem at a @ref QpResult, each as an
/// absolute ∞-norm (sign convention of @ref QpResult, \f$Hx + g = A^T\lambda_A + \lambda_b\f$).
template <typename Scalar>
struct KktResiduals {
  Scalar stationarity = Scalar(0);  ///< \f$\|Hx + g - A^T\lambda_A - \lambda_b\|_\infty\f$
  Scalar primal = Scalar(0);        ///< largest bound or row violation
  Scalar dual = Scalar(0);          ///< largest multiplier pushing against an infinite side
  Scalar complementarity =
      Scalar(0);  ///< largest \f$|\lambda_i| \cdot\f$ slack of the side its sign selects

  /// The largest of the four.
  [[nodiscard]] Scalar max() const noexcept {
    return std::max(std::max(stationarity, primal), std::max(dual, complementarity));
  }
};

namespace detail {

/// Accumulates primal, dual and complementarity residuals of one two-sided constraint
/// `lower ≤ value ≤ upper` with multiplier `lambda` (≥ 0 pushes from below, ≤ 0 from above).
template <typename Scalar>
void accumulate_kkt(Scalar value, Scalar lower, Scalar upper, Scalar lambda,
                    KktResiduals<Scalar>& r) noexcept {
  r.primal = std::max(r.primal, std::max(lower - value, value - upper));
  if (lambda > Scalar(0)) {
    if (std::isfinite(lower)) {
      r.complementarity = std::max(r.complementarity, lambda * std::abs(value - lower));
    } else {
      r.dual = std::max(r.dual, lambda);
    }
  } else if (lambda < Scalar(0)) {
    if (std::isfinite(upper)) {
      r.complementarity = std::max(r.complementarity, -lambda * std::abs(upper - value));
    } else {
      r.dual = std::max(r.dual, -lambda);
    }
  }
}

}  // namespace detail

/// KKT residuals of @p result for @p problem, evaluated with the problem's own H (so it checks
/// a solver independently of its factorization). A non-finite x or multiplier gives +infinity.
/// @param problem the QP (Nv variables, Nc rows), @param result a point with multipliers
template <int Nv, int Nc, typename Scalar>
[[nodiscard]] KktResiduals<Scalar> kkt_residuals(const QpProblem<Nv, Nc, Scalar>& problem,
                                                 const QpResult<Nv, Nc, Scalar>& result) noexcept {
  KktResiduals<Scalar> r;
  if (!result.x.allFinite() || !result.bound_multipliers.allFinite() ||
      !result.constraint_multipliers.allFinite()) {
    r.stationarity = infinity<Scalar>;
    return r;
  }
  const Vector<Nv, Scalar> gradient = problem.H * result.x + problem.g -
                                      problem.A.transpose() * result.constraint_multipliers -
                                      result.bound_multipliers;
  r.stationarity = gradient.cwiseAbs().maxCoeff();
  for (int i = 0; i < Nv; ++i) {
    detail::accumulate_kkt(result.x(i), problem.lb(i), problem.ub(i), result.bound_multipliers(i),
                           r);
  }
  const Vector<Nc, Scalar> ax = problem.A * result.x;
  for (int i = 0; i < Nc; ++i) {
    detail::accumulate_kkt(ax(i), problem.lbA(i), problem.ubA(i), result.constraint_multipliers(i),
                           r);
  }
  if (!std::isfinite(r.stationarity)) r.stationarity = infinity<Scalar>;  // NaN in the data
  return r;
}

/// The largest KKT residual (@ref KktResiduals::max) of @p result for @p problem; 0 at an exact
/// optimum. Absolute: compare it with a tolerance scaled to the problem's data.
template <int Nv, int Nc, typename Scalar>
[[nodiscard]] Scalar kkt_residual(const QpProblem<Nv, Nc, Scalar>& problem,
                                  const QpResult<Nv, Nc, Scalar>& result) noexcept {
  return kkt_residuals(problem, result).max();
}

}  // namespace ampc
