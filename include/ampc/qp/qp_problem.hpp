#pragma once
/// @file
/// Dense convex QP with simple bounds and two-sided general rows.

#include <ampc/core/types.hpp>

namespace ampc {

/// The data of a @ref QpProblem that change from one QP of a sequence to the next when H and A
/// stay: the gradient and the bounds. `ActiveSetSolver::resolve` takes them alone once
/// `set_hessian` and `set_constraints` have fixed H and A (the MPC's hot path).
/// @tparam Nv number of variables (≥ 1), @tparam Nc number of general rows (≥ 0).
template <int Nv, int Nc, typename Scalar = double>
struct QpVectors {
  static_assert(Nv >= 1, "QpProblem: at least one variable");
  static_assert(Nc >= 0, "QpProblem: the number of rows cannot be negative");
  static constexpr int num_variables = Nv;    ///< Nv
  static constexpr int num_constraints = Nc;  ///< Nc, general rows of A (bounds not counted)
  using scalar_type = Scalar;                 ///< floating-point type

  Vector<Nv, Scalar> g = Vector<Nv, Scalar>::Zero();  ///< Nv gradient
  Vector<Nc, Scalar> lbA =
      Vector<Nc, Scalar>::Constant(-infinity<Scalar>);                      ///< Nc row lower bounds
  Vector<Nc, Scalar> ubA = Vector<Nc, Scalar>::Constant(infinity<Scalar>);  ///< Nc row upper bounds
  Vector<Nv, Scalar> lb =
      Vector<Nv, Scalar>::Constant(-infinity<Scalar>);  ///< Nv variable lower bounds
  Vector<Nv, Scalar> ub =
      Vector<Nv, Scalar>::Constant(infinity<Scalar>);  ///< Nv variable upper bounds
};

/// \f[ \min_x\ \tfrac12 x^T H x + g^T x \quad\text{s.t.}\quad lb \le x \le ub,\quad
///     lbA \le A x \le ubA, \f]
/// the form of the paper's condensed MPC problem (eq. 7 and 15) with input constraints.
/// `±infinity<Scalar>` means "no bound"; `lbA(i) == ubA(i)` (or `lb(i) == ub(i)`) makes the
/// row (variable) an equality. Each general row is one two-sided constraint, not two rows.
/// g and the bounds are the inherited @ref QpVectors; @ref vectors() passes them alone.
///
/// A default-constructed problem is valid and well posed: H = I, g = 0, A = 0 and every bound
/// infinite (its solution is x = 0).
/// @tparam Nv number of variables (≥ 1), @tparam Nc number of general rows (≥ 0).
template <int Nv, int Nc, typename Scalar = double>
struct QpProblem : QpVectors<Nv, Nc, Scalar> {
  using Vectors = QpVectors<Nv, Nc, Scalar>;  ///< g and the bounds

  Matrix<Nv, Nv, Scalar> H =
      Matrix<Nv, Nv, Scalar>::Identity();  ///< Nv×Nv, symmetric positive definite
  Matrix<Nc, Nv, Scalar> A = Matrix<Nc, Nv, Scalar>::Zero();  ///< Nc×Nv general rows

  /// g and the bounds alone (for `ActiveSetSolver::resolve` with H and A set).
  [[nodiscard]] const Vectors& vectors() const noexcept { return *this; }

  /// \f$\tfrac12 x^T H x + g^T x\f$.
  [[nodiscard]] Scalar objective(const Vector<Nv, Scalar>& x) const noexcept {
    return Scalar(0.5) * x.dot(H * x) + this->g.dot(x);
  }
};

}  // namespace ampc
