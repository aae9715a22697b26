#pragma once
/// @file
/// Validity policy for the models an adaptive MPC receives every step (eq. 8–10): an estimator
/// can produce A(θ̂), B(θ̂) that are finite but unstable or far from anything physical (a force
/// pulse fitted as parameters), and an MPC predicting with such a model over-reacts.

#include <ampc/core/stability.hpp>
#include <ampc/core/types.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ampc {

/// Outcome of the validity check of an adapted model (see `ModelValidityPolicy`).
enum class ModelCheck {
  Accepted,    ///< the step predicted with this model
  NonFinite,   ///< NaN/Inf in A or B, or a prediction from them that overflows: the step
               ///< failed with InvalidModel (the last accepted model stays)
  Unstable,    ///< spectral radius of A not below the policy's bound: the last accepted model
               ///< was used
  OutsideBox,  ///< A or B left the box around the nominal model: the last accepted model was
               ///< used
};

/// Human-readable name of a @ref ModelCheck.
[[nodiscard]] constexpr const char* to_string(ModelCheck c) noexcept {
  switch (c) {
    case ModelCheck::Accepted:
      return "Accepted";
    case ModelCheck::NonFinite:
      return "NonFinite";
    case ModelCheck::Unstable:
      return "Unstable";
    case ModelCheck::OutsideBox:
      return "OutsideBox";
  }
  return "Unknown";
}

/// Which adapted models the adaptive MPCs accept. A rejected (finite) model is not used: the
/// step predicts with the last accepted model, its Hessian and factorization, and reports the
/// rejection in `MpcResult::model_check`. On by default.
///
/// - **Stability**: the spectral radius of A must be below `max_spectral_radius`
///   (`spectral_radius_below`: characteristic polynomial and Schur–Cohn test, O(Nx⁴), no
///   eigenvalue solver). The bound is raised to the nominal model's own spectral radius times
///   `max_spectral_radius` (at least ρ(A₀)) when the nominal model is less stable than that, so
///   the nominal model is never rejected. The default 1 + 1e-4 accepts marginally stable
///   models (an undamped pendulum's ZOH model has spectral radius 1) and rejects growth faster
///   than 1e-4 per sample.
/// - **Box** (optional, infinite by default): \f$|A - A_0| \le\f$ `max_state_deviation` and
///   \f$|B - B_0| \le\f$ `max_input_deviation` element by element, with \f$A_0, B_0\f$ the model
///   given to `configure`.
template <int Nx, int Nu, typename Scalar = double>
struct ModelValidityPolicy {
  bool enabled = true;  ///< false: every finite model is used (the paper's eq. 8–10 as written)
  /// Models whose spectral radius is not below this are rejected (> 0).
  Scalar max_spectral_radius = Scalar(1) + Scalar(1e-4);
  /// Largest |A − A₀| per element (≥ 0; +∞: no bound).
  Matrix<Nx, Nx, Scalar> max_state_deviation = Matrix<Nx, Nx, Scalar>::Constant(infinity<Scalar>);
  /// Largest |B − B₀| per element (≥ 0; +∞: no bound).
  Matrix<Nx, Nu, Scalar> max_input_deviation = Matrix<Nx, Nu, Scalar>::Constant(infinity<Scalar>);

  /// A finite positive radius bound and non-negative, non-NaN boxes.
  [[nodiscard]] bool is_valid() const noexcept {
    return std::isfinite(max_spectral_radius) && max_spectral_radius > Scalar(0) &&
           (max_state_deviation.array() >= Scalar(0)).all() &&
           (max_input_deviation.array() >= Scalar(0)).all();
  }

  /// Checks (A, B) against the nominal (A₀, B₀) with the stability bound @p radius_bound (the
  /// effective bound computed at setup, see the class comment). Disabled: only finiteness.
  [[nodiscard]] ModelCheck check(const Matrix<Nx, Nx, Scalar>& A, const Matrix<Nx, Nu, Scalar>& B,
                                 const Matrix<Nx, Nx, Scalar>& A0, const Matrix<Nx, Nu, Scalar>& B0,
                                 Scalar radius_bound) const noexcept {
    if (!A.allFinite() || !B.allFinite()) return ModelCheck::NonFinite;
    if (!enabled) return ModelCheck::Accepted;
    if (!((A - A0).cwiseAbs().array() <= max_state_deviation.array()).all() ||
        !((B - B0).cwiseAbs().array() <= max_input_deviation.array()).all()) {
      return ModelCheck::OutsideBox;
    }
    return spectral_radius_below(A, radius_bound) ? ModelCheck::Accepted : ModelCheck::Unstable;
  }

  /// The stability bound used for the nominal A₀: `max_spectral_radius`, raised to
  /// ρ(A₀)·`max_spectral_radius` when A₀ itself is not below it (to ρ(A₀) when
  /// `max_spectral_radius` < 1: the factor never lowers the bound below the nominal model's
  /// radius), and further until `spectral_radius_below(A₀, bound)` holds.
  [[nodiscard]] Scalar radius_bound_for(const Matrix<Nx, Nx, Scalar>& A0) const noexcept {
    if (spectral_radius_below(A0, max_spectral_radius)) return max_spectral_radius;
    Scalar bound = spectral_radius(A0) * std::max(max_spectral_radius, Scalar(1));
    // Near a multiple eigenvalue the test is decided by round-off, not monotonically in the
    // radius: raise the bound until A₀ itself passes, so that `check(A₀, …)` accepts it.
    Scalar step = std::sqrt(std::numeric_limits<Scalar>::epsilon());
    for (int i = 0; i < 40 && !spectral_radius_below(A0, bound); ++i, step *= Scalar(2)) {
      bound *= Scalar(1) + step;
    }
    return bound;
  }
};

}  // namespace ampc
