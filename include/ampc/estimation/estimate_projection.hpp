#pragma once
/// @file
/// Projection of a Gaussian estimate onto linear inequality constraints (constrained Kalman
/// filtering by estimate projection, Simon & Chia 2002): the parameter estimates of the adaptive
/// MPC kept inside a set where the adapted model stays physical.

#include <ampc/core/cholesky.hpp>
#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>
#include <ampc/estimation/estimation_status.hpp>
#include <ampc/estimation/parameter_constraints.hpp>
#include <ampc/qp/active_set_solver.hpp>

#include <cmath>
#include <limits>

namespace ampc {

/// Projects an estimate \f$(\hat z, P)\f$ onto \f$\{z : G z \le h\}\f$ in the covariance-weighted
/// norm,
/// \f[\tilde z = \arg\min_{G z \le h} (z - \hat z)^T P^{-1} (z - \hat z),\f]
/// the most probable state of the Gaussian posterior inside the set. Coordinates that are
/// correlated with a constrained one move with it (through P), unconstrained ones with no
/// correlation stay.
///
/// With \f$P = L L^T\f$ and \f$z = \hat z + L w\f$ the problem is the QP
/// \f$\min \tfrac12 w^T w\f$ s.t. \f$G L w \le h - G \hat z\f$, solved by the bundled
/// `ActiveSetSolver` on a Hessian I factorized once: per call one Cholesky factorization of P,
/// one product G L and a warm-started dual active-set solve. An estimate that already satisfies
/// every row costs one product G ẑ and is returned unchanged. The covariance is not changed
/// (the projection moves the mean only). Allocation-free and `noexcept`.
/// @tparam N length of the estimate, @tparam Nc rows of G
template <int N, int Nc, typename Scalar = double>
class EstimateProjection {
 public:
  using Constraints = LinearConstraints<Nc, N, Scalar>;  ///< G z ≤ h
  using StateVector = Vector<N, Scalar>;                 ///< ẑ, N
  using Covariance = Matrix<N, N, Scalar>;               ///< P, N×N

  /// Not configured: `project` returns NotConfigured.
  EstimateProjection() noexcept = default;

  /// Stores the constraint set.
  /// @return Success, or InvalidParameters (nothing changes) for a non-finite G, a NaN or −∞ in
  ///         h
  [[nodiscard]] EstimationStatus configure(const Constraints& constraints) noexcept {
    if (!constraints.is_valid()) return EstimationStatus::InvalidParameters;
    constraints_ = constraints;
    problem_ = Problem{};
    if (solver_.set_hessian(problem_.H) != QpStatus::Success) {
      return EstimationStatus::NumericalIssue;
    }
    solver_.reset();
    configured_ = true;
    return EstimationStatus::Success;
  }

  /// Projects (ẑ, P); the result is @ref projected (ẑ itself when it satisfies every row).
  /// @param z N estimate, finite; @param P N×N covariance, symmetric positive definite
  /// @return Success; NotConfigured; NonFiniteInput (non-finite ẑ or P); NumericalIssue (the
  ///         solver did not converge, or its point violates a row by more than √ε relative);
  ///         CovarianceNotPositiveDefinite; ConstraintsInfeasible (the set is
  ///         empty). On failure @ref projected is ẑ when finite, else zero.
  [[nodiscard]] EstimationStatus project(const StateVector& z, const Covariance& P) noexcept {
    active_rows_ = 0;
    projected_ = all_finite(z) ? z : StateVector::Zero();
    if (!configured_) return EstimationStatus::NotConfigured;
    if (!all_finite(z) || !all_finite(P)) return EstimationStatus::NonFiniteInput;
    const Vector<Nc, Scalar> slack = constraints_.h - constraints_.G * z;
    if ((slack.array() >= Scalar(0)).all()) return EstimationStatus::Success;
    const Cholesky<N, Scalar> llt(P);
    if (!llt.ok()) return EstimationStatus::CovarianceNotPositiveDefinite;
    // Entries below the smallest normal number (tiny covariances, in float) are zero to the
    // solver's precision, and the solver refuses subnormal data (its numeric domain).
    problem_.A = flush_subnormals(constraints_.G * llt.matrixL());
    problem_.ubA = flush_subnormals(slack);
    const auto& qp = solver_.resolve(problem_);
    if (qp.status == QpStatus::Infeasible) {
      solver_.reset();
      return EstimationStatus::ConstraintsInfeasible;
    }
    if (qp.status != QpStatus::Success) {
      solver_.reset();
      return EstimationStatus::NumericalIssue;
    }
    const StateVector moved = z + llt.matrixL() * qp.x;
    if (!all_finite(moved)) return EstimationStatus::NumericalIssue;
    // Re-check the solver's answer on the original rows: a row whose norm overflows (entries
    // near the largest finite value) escapes the solver's scaled violation test, and it then
    // reported Success at a point violating another row by 1.06 (found by fuzzing). Allowed:
    // √ε relative to the row's size at ẑ and z̃; +∞ rows pass (−∞ ≤ anything).
    const Vector<Nc, Scalar> residual = constraints_.G * moved - constraints_.h;
    const Scalar size = z.cwiseAbs().maxCoeff() + moved.cwiseAbs().maxCoeff();
    const Scalar relative = std::sqrt(std::numeric_limits<Scalar>::epsilon());
    for (int i = 0; i < Nc; ++i) {
      // (‖G_i‖₁ and the size may overflow to +∞; ∞ times a zero one would be NaN.)
      const Scalar row_norm = constraints_.G.row(i).cwiseAbs().sum();
      const Scalar row_size =
          row_norm > Scalar(0) && size > Scalar(0) ? row_norm * size : Scalar(0);
      const Scalar allowed = relative * (Scalar(1) + std::abs(constraints_.h(i)) + row_size);
      if (!(residual(i) <= allowed)) {
        solver_.reset();
        return EstimationStatus::NumericalIssue;
      }
    }
    projected_ = moved;
    active_rows_ = qp.active_constraints;
    return EstimationStatus::Success;
  }

  /// The projected estimate of the last @ref project call.
  [[nodiscard]] const StateVector& projected() const noexcept { return projected_; }
  /// Rows active at the projection (0: the estimate was inside the set).
  [[nodiscard]] int active_rows() const noexcept { return active_rows_; }
  /// The constraint set.
  [[nodiscard]] const Constraints& constraints() const noexcept { return constraints_; }
  /// True after a successful @ref configure.
  [[nodiscard]] bool is_configured() const noexcept { return configured_; }

 private:
  using Problem = QpProblem<N, Nc, Scalar>;
  Constraints constraints_{};
  Problem problem_{};
  ActiveSetSolver<N, Nc, Scalar> solver_{};
  StateVector projected_ = StateVector::Zero();
  int active_rows_ = 0;
  bool configured_ = false;
};

}  // namespace ampc
