#pragma once
/// @file
/// Covariance helpers shared by the filters: validation, symmetrization, block-diagonal
/// covariances of augmented states, and a Cholesky factorization with documented jitter.

#include <ampc/core/cholesky.hpp>
#include <ampc/core/matrix_checks.hpp>
#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>
#include <ampc/estimation/estimation_status.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ampc {

/// Block-diagonal covariance \f$\mathrm{diag}(Q_1, Q_2)\f$ of an augmented state
/// \f$[x_1; x_2]\f$ with uncorrelated parts, e.g. the process noise of the disturbance model
/// (eq. 16: \f$Q_e = \mathrm{diag}(Q_x, Q_d)\f$) or of the parameter model (eq. 11:
/// \f$\mathrm{diag}(Q_x, Q_\theta)\f$, \f$Q_\theta\f$ being the random-walk intensity).
/// @param first  N1×N1 covariance of the first part
/// @param second N2×N2 covariance of the second part
/// @return (N1+N2)×(N1+N2) covariance
template <int N1, int N2, typename Scalar>
[[nodiscard]] Matrix<N1 + N2, N1 + N2, Scalar> augmented_covariance(
    const Matrix<N1, N1, Scalar>& first, const Matrix<N2, N2, Scalar>& second) noexcept {
  Matrix<N1 + N2, N1 + N2, Scalar> result = Matrix<N1 + N2, N1 + N2, Scalar>::Zero();
  result.template topLeftCorner<N1, N1>() = first;
  result.template bottomRightCorner<N2, N2>() = second;
  return result;
}

namespace detail {

/// \f$(M + M^T)/2\f$: removes the round-off asymmetry that products like \f$A P A^T\f$ leave.
template <int N, typename Scalar>
void symmetrize(Matrix<N, N, Scalar>& m) noexcept {
  m = (Scalar(0.5) * (m + m.transpose())).eval();
}

/// Relative tolerance of the setup-time symmetry and definiteness checks.
template <typename Scalar, int N>
constexpr Scalar covariance_tolerance() noexcept {
  return Scalar(100 * N) * std::numeric_limits<Scalar>::epsilon();
}

/// Setup-time check: finite, symmetric and positive semidefinite to
/// @ref covariance_tolerance, the condition on a process-noise covariance Q.
template <int N, typename Scalar>
[[nodiscard]] bool is_positive_semidefinite(const Matrix<N, N, Scalar>& m) noexcept {
  return ampc::is_positive_semidefinite(m, covariance_tolerance<Scalar, N>());
}

/// Setup-time check: finite, symmetric and positive definite beyond
/// @ref covariance_tolerance, the condition on a measurement-noise covariance R and on an
/// initial state covariance P0.
template <int N, typename Scalar>
[[nodiscard]] bool is_positive_definite(const Matrix<N, N, Scalar>& m) noexcept {
  return ampc::is_positive_definite(m, covariance_tolerance<Scalar, N>());
}

/// Per-cycle acceptance of a computed covariance: finite, symmetric and positive semidefinite
/// to 1000·N·ε relative, the round-off that A P Aᵀ, the Joseph form and P − K S Kᵀ may leave.
/// One Cholesky factorization (N³/6 flops); the filters reject a step that fails it, so a
/// stored P is never indefinite.
template <int N, typename Scalar>
[[nodiscard]] bool is_acceptable_covariance(const Matrix<N, N, Scalar>& p) noexcept {
  return ampc::is_positive_semidefinite(p, Scalar(10) * covariance_tolerance<Scalar, N>());
}

/// Normalized innovation squared \f$\nu^T S^{-1}\nu = \|L^{-1}\nu\|^2\f$ from the Cholesky
/// factor of S; never NaN. Once an entry of \f$w = L^{-1}\nu\f$ overflows, the forward
/// substitution can go on to 0·∞ or ∞ − ∞ (a diagonal S: P = R = 1e-20·I and ν = (1e300, 0)
/// give w₀ = 7e309 = ∞, then w₁ = (0 − 0·∞)/l₁₁ = NaN). The true NIS is then beyond the range
/// anyway: an overflow in row i needs wᵢ, or some |l_ik·w_k| (with |l_ik| ≤ √S_ii ≤ √DBL_MAX),
/// of order DBL_MAX/N, so w_k² is of order DBL_MAX/N². So +∞.
template <int N, typename Scalar>
[[nodiscard]] Scalar normalized_innovation_squared(const Cholesky<N, Scalar>& s_llt,
                                                   const Vector<N, Scalar>& nu) noexcept {
  const Scalar nis = s_llt.solve_lower(nu).squaredNorm();
  return nis == nis ? nis : std::numeric_limits<Scalar>::infinity();
}

/// Stores an initial estimate for a filter's `reset`: x0 finite and P0 symmetric positive
/// definite, both in the `NumericDomain`, else nothing changes.
/// @return Success, NonFiniteInput (non-finite x0), InvalidInput (outside the domain) or
///         CovarianceNotPositiveDefinite
template <int N, typename Scalar>
[[nodiscard]] EstimationStatus assign_estimate(const Vector<N, Scalar>& x0,
                                               const Matrix<N, N, Scalar>& P0, Vector<N, Scalar>& x,
                                               Matrix<N, N, Scalar>& p) noexcept {
  if (!all_finite(x0)) return EstimationStatus::NonFiniteInput;
  if (!all_finite(P0)) return EstimationStatus::CovarianceNotPositiveDefinite;
  if (!in_numeric_domain(x0) || !in_numeric_domain(P0)) return EstimationStatus::InvalidInput;
  if (!is_positive_definite(P0)) return EstimationStatus::CovarianceNotPositiveDefinite;
  x = x0;
  p = P0;
  symmetrize(p);
  return EstimationStatus::Success;
}

/// Lower Cholesky factor L of a symmetric positive semidefinite @p m (\f$m = L L^T\f$), made
/// robust for the sigma points of the unscented transform:
/// 1. the input is symmetrized; non-finite input or a negative diagonal entry fails at once;
/// 2. a zero matrix gives L = 0 (a perfectly known state: all sigma points at the mean);
/// 3. if the plain factorization fails (round-off made m slightly indefinite), a jitter
///    \f$\delta I\f$ is added with \f$\delta = N\varepsilon\max_i m_{ii}\f$, multiplied by 10
///    per retry while \f$\delta \le \sqrt{\varepsilon}\max_i m_{ii}\f$ (about 1.5e-8 relative
///    in double, 3.5e-4 in float; no retry when δ underflows to 0), and the status says
///    `EstimationStatus::Regularized`.
/// When every retry fails, @p factor is left unchanged and the status is
/// `EstimationStatus::CovarianceNotPositiveDefinite`.
template <int N, typename Scalar>
[[nodiscard]] EstimationStatus robust_cholesky(const Matrix<N, N, Scalar>& m,
                                               Matrix<N, N, Scalar>& factor) noexcept {
  if (!all_finite(m)) return EstimationStatus::CovarianceNotPositiveDefinite;
  Matrix<N, N, Scalar> work = m;
  symmetrize(work);
  const Scalar largest = work.diagonal().maxCoeff();
  if (work.diagonal().minCoeff() < Scalar(0))
    return EstimationStatus::CovarianceNotPositiveDefinite;
  if (largest == Scalar(0)) {
    if (work.cwiseAbs().maxCoeff() != Scalar(0)) {
      return EstimationStatus::CovarianceNotPositiveDefinite;
    }
    factor.setZero();
    return EstimationStatus::Success;
  }
  Cholesky<N, Scalar> llt(work);
  if (llt.ok()) {
    factor = llt.matrixL();
    return EstimationStatus::Success;
  }
  constexpr Scalar eps = std::numeric_limits<Scalar>::epsilon();
  const Scalar max_jitter = std::sqrt(eps) * largest;
  // jitter > 0: for a denormal largest diagonal N·ε·largest underflows to 0, which ×10 never
  // leaves, and sqrt(ε)·largest is 0 too (an endless loop that fuzzing found).
  for (Scalar jitter = Scalar(N) * eps * largest; jitter > Scalar(0) && jitter <= max_jitter;
       jitter *= Scalar(10)) {
    if (llt.compute(work + jitter * Matrix<N, N, Scalar>::Identity())) {
      factor = llt.matrixL();
      return EstimationStatus::Regularized;
    }
  }
  return EstimationStatus::CovarianceNotPositiveDefinite;
}

}  // namespace detail

}  // namespace ampc
