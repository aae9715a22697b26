#pragma once
/// @file
/// Linear inequality constraints \f$G z \le h\f$ on an estimated state, and builders for the
/// constraint sets of adaptive control: the Jury stability triangle of a 2×2 block of A(θ) and
/// one-sided bounds. Used with `EstimateProjection` (<ampc/estimation/estimate_projection.hpp>).

#include <ampc/core/types.hpp>
#include <ampc/estimation/parameter_augmented_model.hpp>

#include <cmath>

namespace ampc {

/// The set \f$\{z : G z \le h\}\f$ of Nc linear inequalities on an N-vector. A row with
/// \f$h_i = +\infty\f$ is no constraint.
template <int Nc, int N, typename Scalar = double>
struct LinearConstraints {
  static constexpr int num_rows = Nc;                                     ///< Nc
  static constexpr int size = N;                                          ///< N, the length of z
  Matrix<Nc, N, Scalar> G = Matrix<Nc, N, Scalar>::Zero();                ///< Nc×N
  Vector<Nc, Scalar> h = Vector<Nc, Scalar>::Constant(infinity<Scalar>);  ///< Nc

  /// Finite G, h without NaN or −∞ (−∞ would make the set empty by construction).
  [[nodiscard]] bool is_valid() const noexcept {
    return G.allFinite() && !h.hasNaN() && (h.array() > -infinity<Scalar>).all();
  }
  /// True when \f$G z \le h + \text{tolerance}\f$ row by row.
  [[nodiscard]] bool contains(const Vector<N, Scalar>& z,
                              Scalar tolerance = Scalar(0)) const noexcept {
    return ((G * z - h).array() <= tolerance).all();
  }
};

/// The rows of @p a followed by those of @p b.
template <int Nc1, int Nc2, int N, typename Scalar>
[[nodiscard]] LinearConstraints<Nc1 + Nc2, N, Scalar> stack(
    const LinearConstraints<Nc1, N, Scalar>& a,
    const LinearConstraints<Nc2, N, Scalar>& b) noexcept {
  LinearConstraints<Nc1 + Nc2, N, Scalar> both;
  both.G << a.G, b.G;
  both.h << a.h, b.h;
  return both;
}

/// Constraints on the parameter part θ of an extended state: the same rows acting on
/// \f$[x; \theta]\f$ (zero coefficients on the Nx leading entries).
template <int Nx, int Nc, int Np, typename Scalar>
[[nodiscard]] LinearConstraints<Nc, Nx + Np, Scalar> on_parameters(
    const LinearConstraints<Nc, Np, Scalar>& theta_rows) noexcept {
  LinearConstraints<Nc, Nx + Np, Scalar> rows;
  rows.G.template rightCols<Np>() = theta_rows.G;
  rows.h = theta_rows.h;
  return rows;
}

/// The one-sided bound \f$\theta_i \ge\f$ @p lower as a row \f$-\theta_i \le -\text{lower}\f$
/// (e.g. an input gain that may not fall below half its nominal value).
template <int Np, typename Scalar = double>
[[nodiscard]] LinearConstraints<1, Np, Scalar> lower_bound(int i, Scalar lower) noexcept {
  LinearConstraints<1, Np, Scalar> row;
  if (i >= 0 && i < Np) {
    row.G(0, i) = Scalar(-1);
    row.h(0) = -lower;
  }
  return row;
}

/// The one-sided bound \f$\theta_i \le\f$ @p upper.
template <int Np, typename Scalar = double>
[[nodiscard]] LinearConstraints<1, Np, Scalar> upper_bound(int i, Scalar upper) noexcept {
  LinearConstraints<1, Np, Scalar> row;
  if (i >= 0 && i < Np) {
    row.G(0, i) = Scalar(1);
    row.h(0) = upper;
  }
  return row;
}

/// Result of @ref jury_triangle.
template <int Np, typename Scalar>
struct JuryConstraints {
  LinearConstraints<3, Np, Scalar> rows{};  ///< G θ ≤ h; valid only when `affine`
  /// False when θ enters the block's determinant non-linearly (θ in both rows and both
  /// columns of the block), or an index is out of range: then the set is not a polytope.
  bool affine = false;
};

/// The Jury stability triangle of the 2×2 block of \f$A(\theta)\f$ on the states
/// (@p i, @p j) as linear constraints on θ. A real 2×2 matrix with trace t and determinant d
/// has both eigenvalues in the closed disc of radius ρ iff
/// \f$d \le \rho^2,\ \rho^2 - \rho t + d \ge 0,\ \rho^2 + \rho t + d \ge 0\f$ (the triangle of
/// the characteristic polynomial \f$\lambda^2 - t\lambda + d\f$ scaled by ρ). t is affine in θ;
/// d is when every structure matrix touches the block in one row only (or one column only) —
/// the companion form of eq. 10, where θ enters the acceleration row. The block is the whole
/// story when A(θ) is block-diagonal in such blocks (each axis of the pendulum).
/// @param model parameter model, @param i, j state indices of the block (i ≠ j)
/// @param radius ρ > 0 (1: marginal stability allowed)
template <int Nx, int Nu, int Ny, int Np, typename Scalar>
[[nodiscard]] JuryConstraints<Np, Scalar> jury_triangle(
    const ParameterAugmentedModel<Nx, Nu, Ny, Np, Scalar>& model, int i, int j,
    Scalar radius = Scalar(1)) noexcept {
  JuryConstraints<Np, Scalar> result;
  if (i < 0 || j < 0 || i >= Nx || j >= Nx || i == j ||
      !(std::isfinite(radius) && radius > Scalar(0))) {
    return result;
  }
  const auto block = [i, j](const Matrix<Nx, Nx, Scalar>& a) {
    Matrix<2, 2, Scalar> b;
    b << a(i, i), a(i, j), a(j, i), a(j, j);
    return b;
  };
  const Matrix<2, 2, Scalar> a0 = block(model.nominal().A);
  // d(θ) = det(A₀ + Σ θ_k D_k) is affine iff the D_k together touch one row (or one column).
  bool rows_used[2] = {false, false};
  bool cols_used[2] = {false, false};
  Vector<Np, Scalar> trace_gradient;
  Vector<Np, Scalar> det_gradient;
  for (int k = 0; k < Np; ++k) {
    const Matrix<2, 2, Scalar> dk = block(model.state_structure(k));
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        if (dk(r, c) != Scalar(0)) {
          rows_used[r] = true;
          cols_used[c] = true;
        }
      }
    }
    trace_gradient(k) = dk.trace();
    // ∂det/∂θ_k at any θ when affine: the cofactor expansion ⟨adj(A₀)ᵀ, D_k⟩.
    det_gradient(k) =
        dk(0, 0) * a0(1, 1) + a0(0, 0) * dk(1, 1) - dk(0, 1) * a0(1, 0) - a0(0, 1) * dk(1, 0);
  }
  const bool one_row = !(rows_used[0] && rows_used[1]);
  const bool one_col = !(cols_used[0] && cols_used[1]);
  if (!one_row && !one_col) return result;
  const Scalar t0 = a0.trace();
  const Scalar d0 = a0.determinant();
  const Scalar r2 = radius * radius;
  LinearConstraints<3, Np, Scalar>& rows = result.rows;
  // d ≤ ρ²
  rows.G.row(0) = det_gradient.transpose();
  rows.h(0) = r2 - d0;
  // ρ t − d ≤ ρ²   (ρ² − ρ t + d ≥ 0)
  rows.G.row(1) = (radius * trace_gradient - det_gradient).transpose();
  rows.h(1) = r2 - radius * t0 + d0;
  // −ρ t − d ≤ ρ²  (ρ² + ρ t + d ≥ 0)
  rows.G.row(2) = (-radius * trace_gradient - det_gradient).transpose();
  rows.h(2) = r2 + radius * t0 + d0;
  result.affine = rows.is_valid();
  return result;
}

}  // namespace ampc
