#pragma once
/// @file
/// Dense convex QP with simple bounds and two-sided general rows.

#include <ampc/core/types.hpp>

namespace ampc {

/// \f[ \min_x\ \tfrac12 x^T H x + g^T x \quad\text{s.t.}\quad lb \le x \le ub,\quad
///     lbA \le A x \le ubA, \f]
/// the form of the paper's condensed MPC problem (eq. 7 and 15) with input constraints.
/// `±infinity<Scalar>` means "no bound"; `lbA(i) == ubA(i)` (or `lb(i) == ub(i)`) makes the
/// row (variable) an equality. Each general row is one two-sided constraint, not two rows.
///
/// A default-constructed problem is valid and well posed: H = I, g = 0, A = 0 and every bound
/// infinite (its solution is x = 0).
/// @tparam Nv number of variables (≥ 1), @tparam Nc number of general rows (≥ 0).
template <int Nv, int Nc, typename Scalar = double>
struct QpProblem {
  static_assert(Nv >= 1, "QpProblem: at least one variable");
  static_assert(Nc >= 0, "QpProblem: the number of rows cannot be negative");
  static constexpr int num_variables = Nv;    ///< Nv
  static constexpr int num_constraints = Nc;  ///< Nc, general rows of A (bounds not counted)
  using scalar_type = Scalar;                 ///< floating-point type

  Matrix<Nv, Nv, Scalar> H =
      Matrix<Nv, Nv, Scalar>::Identity();             ///< Nv×Nv, symmetric positive definite
  Vector<Nv, Scalar> g = Vector<Nv, Scalar>::Zero();  ///< Nv gradient
  Matrix<Nc, Nv, Scalar> A = Matrix<Nc, Nv, Scalar>::Zero();  ///< Nc×Nv general rows
  Vector<Nc, Scalar> lbA =
      Vector<Nc, Scalar>::Constant(-infinity<Scalar>);                      ///< Nc row lower bounds
  Vector<Nc, Scalar> ubA = Vector<Nc, Scalar>::Constant(infinity<Scalar>);  ///< Nc row upper bounds
  Vector<Nv, Scalar> lb =
      Vector<Nv, Scalar>::Constant(-infinity<Scalar>);  ///< Nv variable lower bounds
  Vector<Nv, Scalar> ub =
      Vector<Nv, Scalar>::Constant(infinity<Scalar>);  ///< Nv variable upper bounds

  /// \f$\tfrac12 x^T H x + g^T x\f$.
  [[nodiscard]] Scalar objective(const Vector<Nv, Scalar>& x) const noexcept {
    return Scalar(0.5) * x.dot(H * x) + g.dot(x);
  }
};

}  // namespace ampc
