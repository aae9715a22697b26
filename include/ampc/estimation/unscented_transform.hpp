#pragma once
/// @file
/// Scaled unscented transform (Julier & Uhlmann 2004; Wan & van der Merwe 2000): parameters,
/// sigma points with weights, and the transform of a Gaussian through a nonlinear function.

#include <ampc/core/types.hpp>
#include <ampc/estimation/covariance.hpp>
#include <ampc/estimation/estimation_status.hpp>

#include <cmath>
#include <concepts>
#include <type_traits>

namespace ampc {

/// Parameters of the scaled unscented transform for an N-dimensional state:
/// \f$\lambda = \alpha^2 (N + \kappa) - N\f$, sigma points \f$\bar x\f$ and
/// \f$\bar x \pm \sqrt{N + \lambda}\,L_{:,i}\f$ with \f$P = L L^T\f$ (lower Cholesky factor),
/// weights \f$W^m_0 = \lambda/(N+\lambda)\f$, \f$W^c_0 = W^m_0 + 1 - \alpha^2 + \beta\f$,
/// \f$W^m_i = W^c_i = 1/(2(N+\lambda))\f$.
///
/// Defaults α = 1, β = 2, κ = 0, i.e. λ = 0: the central point carries no mean weight and a
/// positive covariance weight 2, the others 1/(2N) each. Every covariance weight is then
/// positive, so the transformed covariances are sums of positive semidefinite terms and stay
/// PSD by construction (the popular α = 1e-3 makes \f$W_0 \approx -10^6\f$ and loses that, with
/// cancellation of about six digits). β = 2 is optimal for a Gaussian prior (it matches the
/// fourth moment); the sigma points lie at ±√N standard deviations. Smaller α pulls them in.
/// Valid: α > 0, N + κ > 0, all finite.
template <typename Scalar = double>
struct UnscentedParameters {
  Scalar alpha = Scalar(1);  ///< spread of the sigma points (> 0)
  Scalar beta = Scalar(2);   ///< prior-distribution knowledge (2 for Gaussian)
  Scalar kappa = Scalar(0);  ///< secondary scaling (N + κ > 0)
};

/// The 2N + 1 sigma points of a Gaussian (mean, covariance) and their weights
/// (see `UnscentedParameters`). `configure` once, then `generate` per use; `generate`
/// is `noexcept` and allocation-free.
/// @tparam N state dimension, @tparam Scalar double or float
template <int N, typename Scalar = double>
class SigmaPoints {
 public:
  static constexpr int dimension = N;           ///< N
  static constexpr int count = 2 * N + 1;       ///< number of sigma points
  using scalar_type = Scalar;                   ///< floating-point type
  using StateVector = Vector<N, Scalar>;        ///< a point, N
  using Covariance = Matrix<N, N, Scalar>;      ///< N×N
  using Points = Matrix<N, 2 * N + 1, Scalar>;  ///< column i is sigma point i
  using Weights = Vector<2 * N + 1, Scalar>;    ///< one weight per sigma point

  /// Default parameters (α = 1, β = 2, κ = 0).
  SigmaPoints() noexcept { static_cast<void>(configure(UnscentedParameters<Scalar>{})); }

  /// Sets the parameters and recomputes the weights.
  /// @return Success, or InvalidParameters (α ≤ 0, N + κ ≤ 0, non-finite; nothing changes)
  [[nodiscard]] EstimationStatus configure(const UnscentedParameters<Scalar>& p) noexcept {
    if (!std::isfinite(p.alpha) || !std::isfinite(p.beta) || !std::isfinite(p.kappa) ||
        !(p.alpha > Scalar(0)) || !(Scalar(N) + p.kappa > Scalar(0))) {
      return EstimationStatus::InvalidParameters;
    }
    const Scalar spread = p.alpha * p.alpha * (Scalar(N) + p.kappa);  // N + λ
    const Scalar lambda = spread - Scalar(N);
    if (!std::isfinite(spread) || !(spread > Scalar(0))) return EstimationStatus::InvalidParameters;
    parameters_ = p;
    scale_ = std::sqrt(spread);
    mean_weights_.setConstant(Scalar(1) / (Scalar(2) * spread));
    covariance_weights_ = mean_weights_;
    mean_weights_(0) = lambda / spread;
    covariance_weights_(0) = lambda / spread + Scalar(1) - p.alpha * p.alpha + p.beta;
    return EstimationStatus::Success;
  }

  /// Places the sigma points of \f$\mathcal N(\bar x, P)\f$: column 0 is \f$\bar x\f$, columns
  /// 1…N and N+1…2N are \f$\bar x \pm \sqrt{N+\lambda}\,L_{:,i}\f$. The Cholesky factor comes
  /// from `detail::robust_cholesky` (symmetrize, then jitter if needed).
  /// @param mean N, @param covariance N×N symmetric positive semidefinite
  /// @return Success, Regularized (jitter was added) or CovarianceNotPositiveDefinite (points
  ///         unchanged)
  [[nodiscard]] EstimationStatus generate(const StateVector& mean,
                                          const Covariance& covariance) noexcept {
    Covariance factor;
    const EstimationStatus status = detail::robust_cholesky(covariance, factor);
    if (!succeeded(status)) return status;
    generate_from_factor(mean, factor);
    return status;
  }

  /// The sigma points of \f$\mathcal N(\bar x, L L^T)\f$ from a Cholesky factor L that the
  /// caller already has (a filter that factorized its covariance to accept it).
  /// @param mean N, @param factor N×N lower-triangular L
  void generate_from_factor(const StateVector& mean, const Covariance& factor) noexcept {
    points_.col(0) = mean;
    for (int i = 0; i < N; ++i) {
      points_.col(1 + i) = mean + scale_ * factor.col(i);
      points_.col(1 + N + i) = mean - scale_ * factor.col(i);
    }
  }

  /// The sigma points of the last successful `generate`, N×(2N+1).
  [[nodiscard]] const Points& points() const noexcept { return points_; }
  /// Sigma point i as a vector (0 ≤ i < count).
  [[nodiscard]] StateVector point(int i) const noexcept { return points_.col(i); }
  /// Mean weights \f$W^m\f$ (they sum to 1).
  [[nodiscard]] const Weights& mean_weights() const noexcept { return mean_weights_; }
  /// Covariance weights \f$W^c\f$.
  [[nodiscard]] const Weights& covariance_weights() const noexcept { return covariance_weights_; }
  /// The parameters in use.
  [[nodiscard]] const UnscentedParameters<Scalar>& parameters() const noexcept {
    return parameters_;
  }

  /// Weighted mean \f$\sum_i W^m_i Y_{:,i}\f$ of transformed points (M×(2N+1)).
  template <int M>
  [[nodiscard]] Vector<M, Scalar> mean_of(const Matrix<M, 2 * N + 1, Scalar>& y) const noexcept {
    return y * mean_weights_;
  }
  /// Weighted cross covariance \f$\sum_i W^c_i (X_{:,i} - \bar x)(Y_{:,i} - \bar y)^T\f$ of two
  /// transformed point sets (M1×(2N+1) and M2×(2N+1)) with their means.
  template <int M1, int M2>
  [[nodiscard]] Matrix<M1, M2, Scalar> covariance_of(
      const Matrix<M1, 2 * N + 1, Scalar>& x, const Vector<M1, Scalar>& x_mean,
      const Matrix<M2, 2 * N + 1, Scalar>& y, const Vector<M2, Scalar>& y_mean) const noexcept {
    // A sum of 2N+1 rank-one terms: the same flops as dx·diag(W)·dyᵀ, and small outer products
    // instead of a general matrix product (much cheaper to compile for every size).
    Matrix<M1, M2, Scalar> result = Matrix<M1, M2, Scalar>::Zero();
    for (int i = 0; i < 2 * N + 1; ++i) {
      const Vector<M1, Scalar> dx = covariance_weights_(i) * (x.col(i) - x_mean);
      result.noalias() += dx * (y.col(i) - y_mean).transpose();
    }
    return result;
  }

 private:
  UnscentedParameters<Scalar> parameters_{};
  Scalar scale_ = Scalar(1);
  Weights mean_weights_ = Weights::Zero();
  Weights covariance_weights_ = Weights::Zero();
  Points points_ = Points::Zero();
};

/// A function \f$y = g(x)\f$ for `unscented_transform`.
///
/// | expression | type | meaning |
/// |---|---|---|
/// | `g(x)` with `const Vector<N, Scalar>& x` | fixed-size Eigen column vector of `Scalar` (or an
/// expression of one) | the transformed point |
template <typename G, int N, typename Scalar>
concept TransformFunction = std::invocable < const G&,
        const Vector<N, Scalar>
& > &&requires(const G& g, const Vector<N, Scalar>& x) {
  requires std::decay_t<decltype(g(x))>::ColsAtCompileTime == 1;
  requires std::decay_t<decltype(g(x))>::RowsAtCompileTime >
  0;
  requires std::same_as<typename std::decay_t<decltype(g(x))>::Scalar, Scalar>;
};

/// Result of `unscented_transform` for an N-dimensional input and M-dimensional output.
template <int N, int M, typename Scalar = double>
struct UnscentedTransformResult {
  EstimationStatus status = EstimationStatus::Success;  ///< of the sigma-point generation
  Vector<M, Scalar> mean = Vector<M, Scalar>::Zero();   ///< \f$\bar y\f$, M
  Matrix<M, M, Scalar> covariance = Matrix<M, M, Scalar>::Zero();        ///< \f$P_{yy}\f$, M×M
  Matrix<N, M, Scalar> cross_covariance = Matrix<N, M, Scalar>::Zero();  ///< \f$P_{xy}\f$, N×M
};

/// Unscented transform of \f$x \sim \mathcal N(\bar x, P)\f$ through g: the weighted mean,
/// covariance and cross covariance of the transformed sigma points (no noise added). Exact for
/// the mean and covariance of any quadratic g.
/// @param g  the function, `TransformFunction`
/// @param mean N, @param covariance N×N symmetric PSD, @param parameters α, β, κ
/// @return the statistics; on a failed status (including InvalidParameters, or
///         NumericalIssue when g returned NaN/Inf) they stay zero
template <int N, typename Scalar, typename G>
requires TransformFunction<G, N, Scalar>
[[nodiscard]] auto unscented_transform(
    const G& g, const Vector<N, Scalar>& mean,
    const std::type_identity_t<Matrix<N, N, Scalar>>& covariance,
    const std::type_identity_t<UnscentedParameters<Scalar>>& parameters = {}) noexcept {
  constexpr int M = std::decay_t<decltype(g(mean))>::RowsAtCompileTime;
  UnscentedTransformResult<N, M, Scalar> result;
  SigmaPoints<N, Scalar> sigma;
  result.status = sigma.configure(parameters);
  if (result.status != EstimationStatus::Success) return result;
  const EstimationStatus generated = sigma.generate(mean, covariance);
  if (!succeeded(generated)) {
    result.status = generated;
    return result;
  }
  Matrix<M, 2 * N + 1, Scalar> y;
  for (int i = 0; i < 2 * N + 1; ++i) y.col(i) = g(sigma.point(i));
  if (!all_finite(y)) {
    result.status = EstimationStatus::NumericalIssue;
    return result;
  }
  result.status = generated;
  result.mean = sigma.mean_of(y);
  result.covariance = sigma.covariance_of(y, result.mean, y, result.mean);
  detail::symmetrize(result.covariance);
  result.cross_covariance = sigma.covariance_of(sigma.points(), mean, y, result.mean);
  return result;
}

}  // namespace ampc
