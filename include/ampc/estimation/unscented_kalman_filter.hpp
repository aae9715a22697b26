#pragma once
/// @file
/// Unscented Kalman filter with additive noise, generic over process and measurement callables
/// (used for the parameter estimation of the adaptive MPC, eq. 11–12).

#include <ampc/core/cholesky.hpp>
#include <ampc/core/types.hpp>
#include <ampc/estimation/covariance.hpp>
#include <ampc/estimation/estimation_status.hpp>
#include <ampc/estimation/kalman_filter_base.hpp>
#include <ampc/estimation/unscented_transform.hpp>

#include <concepts>
#include <type_traits>
#include <utility>

namespace ampc {

/// A callable `f(x, u)` mapping Vector<Nx, Scalar> and Vector<Nu, Scalar> to a fixed-size
/// Eigen column vector of `Scalar` with @p Nout rows (or an expression of one). Its call must
/// be `const`; it should not allocate or throw if the filter is to stay real-time.
///
/// | expression | type | meaning |
/// |---|---|---|
/// | `f(x, u)` with `const Vector<Nx, Scalar>& x`, `const Vector<Nu, Scalar>& u` | Eigen column
/// vector, `Nout` rows, scalar `Scalar` | value at (x, u) |
template <typename F, int Nx, int Nu, int Nout, typename Scalar>
concept VectorFunctionOf = std::invocable < const F&,
        const Vector<Nx, Scalar>
&, const Vector<Nu, Scalar>& >
       &&requires(const F& f, const Vector<Nx, Scalar>& x, const Vector<Nu, Scalar>& u) {
  requires std::decay_t<decltype(f(x, u))>::ColsAtCompileTime == 1;
  requires std::decay_t<decltype(f(x, u))>::RowsAtCompileTime == Nout;
  requires std::same_as<typename std::decay_t<decltype(f(x, u))>::Scalar, Scalar>;
};

/// Discrete process model \f$x_{k+1} = f(x_k, u_k)\f$ (a `VectorFunctionOf` with Nx rows).
template <typename F, int Nx, int Nu, typename Scalar>
concept ProcessFunction = VectorFunctionOf<F, Nx, Nu, Nx, Scalar>;

/// Measurement model \f$y_k = h(x_k, u_k)\f$ (a `VectorFunctionOf` with Ny rows).
template <typename H, int Nx, int Nu, int Ny, typename Scalar>
concept MeasurementFunction = VectorFunctionOf<H, Nx, Nu, Ny, Scalar>;

/// Unscented Kalman filter for \f$x_{k+1} = f(x_k, u_k) + w_k,\; y_k = h(x_k, u_k) + v_k\f$
/// with additive \f$w \sim \mathcal N(0, Q),\ v \sim \mathcal N(0, R)\f$ (Wan & van der Merwe
/// 2000, additive-noise form; the paper's eq. 11–12 for the parameter-augmented state).
///
/// - predict: sigma points \f$\chi_i\f$ of \f$(\hat x, P)\f$ (`SigmaPoints`), \f$X_i =
///   f(\chi_i, u)\f$, \f$\hat x^- = \sum W^m_i X_i\f$,
///   \f$P^- = \sum W^c_i (X_i - \hat x^-)(X_i - \hat x^-)^T + Q\f$;
/// - update: sigma points redrawn from \f$(\hat x^-, P^-)\f$ (so the filter equals the linear
///   Kalman filter on a linear model), \f$Y_i = h(\chi_i, u)\f$, \f$\hat y = \sum W^m_i Y_i\f$,
///   \f$S = \sum W^c_i (Y_i - \hat y)(\cdot)^T + R\f$,
///   \f$P_{xy} = \sum W^c_i (\chi_i - \hat x^-)(Y_i - \hat y)^T\f$, \f$K = P_{xy} S^{-1}\f$
///   (Cholesky solve), \f$\hat x = \hat x^- + K(y - \hat y)\f$, \f$P = P^- - K S K^T\f$
///   (symmetrized), NIS \f$= \nu^T S^{-1} \nu\f$.
///
/// A covariance that round-off made slightly indefinite gets a documented diagonal jitter
/// before the Cholesky factorization (`detail::robust_cholesky`) and the call returns
/// Regularized; one that stays non-factorizable makes the call fail with nothing changed.
/// Create it with `make_unscented_kalman_filter`. `predict`, `update` and `step` are
/// `noexcept` and allocation-free when f and h are.
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs
/// @tparam Process a `ProcessFunction`, @tparam Measurement a `MeasurementFunction`
template <int Nx, int Nu, int Ny, typename Process, typename Measurement, typename Scalar = double>
requires ProcessFunction<Process, Nx, Nu, Scalar> &&
    MeasurementFunction<Measurement, Nx, Nu, Ny, Scalar>
class UnscentedKalmanFilter : public KalmanFilterBase<Nx, Nu, Ny, Scalar> {
  using Base = KalmanFilterBase<Nx, Nu, Ny, Scalar>;

 public:
  // The shared types of the signatures below (documented on KalmanFilterBase).
  using typename Base::GainMatrix, typename Base::InputVector, typename Base::OutputCovariance,
      typename Base::OutputVector, typename Base::StateCovariance, typename Base::StateVector;
  static constexpr int num_sigma_points = 2 * Nx + 1;  ///< 2Nx + 1

  /// Stores the callables; the filter is unconfigured (x̂ = 0, P = I) until `configure`.
  /// @param f process function, @param h measurement function
  UnscentedKalmanFilter(Process f, Measurement h) noexcept(
      std::is_nothrow_move_constructible_v<Process>&&
          std::is_nothrow_move_constructible_v<Measurement>)
      : f_(std::move(f)), h_(std::move(h)) {}

  /// Sets the noise covariances and the unscented-transform parameters; keeps the estimate.
  /// @param Q Nx×Nx process-noise covariance, symmetric positive semidefinite
  /// @param R Ny×Ny measurement-noise covariance, symmetric positive definite
  /// @param parameters α, β, κ (defaults documented at `UnscentedParameters`)
  /// @return Success, InvalidCovariance, InvalidParameters, or InvalidInput for a finite
  ///         entry of Q, R, α, β or κ outside the `NumericDomain` (then nothing changes)
  [[nodiscard]] EstimationStatus configure(
      const StateCovariance& Q, const OutputCovariance& R,
      const UnscentedParameters<Scalar>& parameters = {}) noexcept {
    if (!all_finite(Q) || !all_finite(R)) return EstimationStatus::InvalidCovariance;
    const Vector<3, Scalar> transform(parameters.alpha, parameters.beta, parameters.kappa);
    if (!in_numeric_domain(Q) || !in_numeric_domain(R) || !in_numeric_domain(transform)) {
      return EstimationStatus::InvalidInput;
    }
    if (!detail::is_positive_semidefinite(Q) || !detail::is_positive_definite(R)) {
      return EstimationStatus::InvalidCovariance;
    }
    SigmaPoints<Nx, Scalar> sigma;
    if (sigma.configure(parameters) != EstimationStatus::Success) {
      return EstimationStatus::InvalidParameters;
    }
    sigma_ = sigma;
    this->set_noise(Q, R);
    configured_ = true;
    return EstimationStatus::Success;
  }

  /// Sets the estimate and its covariance.
  /// @param x0 Nx initial estimate, finite
  /// @param P0 Nx×Nx initial covariance, symmetric positive definite
  /// @return Success, NonFiniteInput (non-finite x0), InvalidInput (an entry outside the
  ///         `NumericDomain`) or CovarianceNotPositiveDefinite
  [[nodiscard]] EstimationStatus reset(const StateVector& x0, const StateCovariance& P0) noexcept {
    const EstimationStatus status = detail::assign_estimate(x0, P0, x_, p_);
    if (status == EstimationStatus::Success) p_factor_valid_ = false;
    return status;
  }

  /// Replaces the estimate and keeps its covariance, e.g. with the projection of the estimate
  /// onto constraints (`EstimateProjection`) after an update.
  /// @param x Nx new estimate, finite
  /// @return Success, or NonFiniteInput / InvalidInput (nothing changes) for a non-finite x or
  ///         one outside the `NumericDomain`
  [[nodiscard]] EstimationStatus set_state(const StateVector& x) noexcept {
    if (!all_finite(x)) return EstimationStatus::NonFiniteInput;
    if (!in_numeric_domain(x)) return EstimationStatus::InvalidInput;
    x_ = x;
    return EstimationStatus::Success;
  }

  /// Time update through f with the input applied over the coming sample.
  /// @param u Nu input, finite
  /// @return Success, Regularized, NotConfigured, NonFiniteInput, InvalidInput (u outside the
  ///         `NumericDomain`), CovarianceNotPositiveDefinite or NumericalIssue (f returned
  ///         NaN/Inf); on failure nothing changes
  [[nodiscard]] EstimationStatus predict(const InputVector& u) noexcept {
    if (!configured_) return EstimationStatus::NotConfigured;
    if (!all_finite(u)) return EstimationStatus::NonFiniteInput;
    if (!in_numeric_domain(u)) return EstimationStatus::InvalidInput;
    const EstimationStatus drawn = draw_sigma_points();
    if (!succeeded(drawn)) return drawn;
    for (int i = 0; i < num_sigma_points; ++i) propagated_.col(i) = f_(sigma_.point(i), u);
    if (!all_finite(propagated_)) return EstimationStatus::NumericalIssue;
    const StateVector x = sigma_.mean_of(propagated_);
    StateCovariance p = sigma_.covariance_of(propagated_, x, propagated_, x) + q_;
    detail::symmetrize(p);
    if (!all_finite(x) || !all_finite(p)) return EstimationStatus::NumericalIssue;
    // A negative centre weight (small α) can make the sample covariance indefinite.
    if (!accept_covariance(p)) return EstimationStatus::CovarianceNotPositiveDefinite;
    x_ = x;
    p_ = p;
    return drawn;
  }

  /// Measurement update through h; stores the innovation ν = y − ŷ, S, K and NIS.
  /// @param y Ny measurement, finite
  /// @param u Nu input in effect when y was measured, finite
  /// @return Success, Regularized, NotConfigured, NonFiniteInput (u or y), InvalidInput (u or y
  ///         outside the `NumericDomain`), CovarianceNotPositiveDefinite,
  ///         InnovationNotPositiveDefinite or NumericalIssue; on failure nothing changes
  [[nodiscard]] EstimationStatus update(const OutputVector& y, const InputVector& u) noexcept {
    if (!configured_) return EstimationStatus::NotConfigured;
    if (!all_finite(u)) return EstimationStatus::NonFiniteInput;
    if (!all_finite(y)) return EstimationStatus::NonFiniteInput;
    if (!in_numeric_domain(u) || !in_numeric_domain(y)) return EstimationStatus::InvalidInput;
    const EstimationStatus drawn = draw_sigma_points();
    if (!succeeded(drawn)) return drawn;
    for (int i = 0; i < num_sigma_points; ++i) measured_.col(i) = h_(sigma_.point(i), u);
    if (!all_finite(measured_)) return EstimationStatus::NumericalIssue;
    const OutputVector y_mean = sigma_.mean_of(measured_);
    OutputCovariance s = sigma_.covariance_of(measured_, y_mean, measured_, y_mean) + r_;
    detail::symmetrize(s);
    const GainMatrix cross = sigma_.covariance_of(sigma_.points(), x_, measured_, y_mean);
    if (!all_finite(s)) return EstimationStatus::NumericalIssue;
    const Cholesky<Ny, Scalar> llt(s);
    if (!llt.ok()) return EstimationStatus::InnovationNotPositiveDefinite;
    // K = P_xy S⁻¹, i.e. Kᵀ = S⁻¹ P_xyᵀ with S symmetric.
    const GainMatrix k = llt.solve(Matrix<Ny, Nx, Scalar>(cross.transpose())).transpose();
    const OutputVector nu = y - y_mean;
    const StateVector x = x_ + k * nu;
    StateCovariance p = p_ - k * s * k.transpose();
    detail::symmetrize(p);
    if (!all_finite(x) || !all_finite(p) || !all_finite(nu)) {
      return EstimationStatus::NumericalIssue;
    }
    // P − K S Kᵀ is not a Joseph form: with extreme data round-off can make it indefinite.
    if (!accept_covariance(p)) return EstimationStatus::CovarianceNotPositiveDefinite;
    this->commit_update(x, p, nu, s, k, llt);
    return drawn;
  }

  /// One sample: `predict` with u, then `update` with (y, u). A rejected update keeps the
  /// prediction (right for a lost sample) and returns its status; otherwise Regularized if
  /// either half needed jitter, else Success. A finite y outside the `NumericDomain` is a
  /// caller error, not a lost sample: InvalidInput before the prediction, nothing changes.
  /// @param y Ny measurement at the new sample, @param u Nu input
  [[nodiscard]] EstimationStatus step(const OutputVector& y, const InputVector& u) noexcept {
    if (configured_ && !in_numeric_domain(y)) return EstimationStatus::InvalidInput;
    const EstimationStatus predicted = predict(u);
    if (!succeeded(predicted)) return predicted;
    const EstimationStatus updated = update(y, u);
    if (updated == EstimationStatus::Success) return predicted;
    return updated;
  }

  /// The unscented-transform parameters in use.
  [[nodiscard]] const UnscentedParameters<Scalar>& parameters() const noexcept {
    return sigma_.parameters();
  }
  /// The process function (mutable, e.g. to change a model parameter between samples).
  [[nodiscard]] Process& process() noexcept { return f_; }
  /// The process function.
  [[nodiscard]] const Process& process() const noexcept { return f_; }
  /// The measurement function (mutable).
  [[nodiscard]] Measurement& measurement() noexcept { return h_; }
  /// The measurement function.
  [[nodiscard]] const Measurement& measurement() const noexcept { return h_; }
  /// True once `configure` has succeeded.
  [[nodiscard]] bool is_configured() const noexcept { return configured_; }

 private:
  using Base::p_, Base::q_, Base::r_, Base::x_;

  /// Sigma points of (x̂, P): from the factor kept when P was accepted, else through
  /// `detail::robust_cholesky` (which may regularize).
  [[nodiscard]] EstimationStatus draw_sigma_points() noexcept {
    if (p_factor_valid_) {
      sigma_.generate_from_factor(x_, p_factor_);
      return EstimationStatus::Success;
    }
    return sigma_.generate(x_, p_);
  }

  /// Whether the new (symmetrized, finite) covariance @p p may replace P. Its plain Cholesky
  /// factor, when it exists, proves p positive definite and is exactly what the next sigma
  /// points need (robust_cholesky of a symmetric p factorizes p itself), so it is kept for them:
  /// one factorization per half step instead of two. Otherwise the tolerant test
  /// `detail::is_acceptable_covariance` decides and the next draw goes through robust_cholesky.
  /// Commits the factor only on acceptance (on failure nothing changes).
  [[nodiscard]] bool accept_covariance(const StateCovariance& p) noexcept {
    const Cholesky<Nx, Scalar> llt(p);
    if (llt.ok()) {
      p_factor_ = llt.matrixL();
      p_factor_valid_ = true;
      return true;
    }
    if (!detail::is_acceptable_covariance(p)) return false;
    p_factor_valid_ = false;
    return true;
  }

  Process f_;
  Measurement h_;
  SigmaPoints<Nx, Scalar> sigma_{};
  Matrix<Nx, 2 * Nx + 1, Scalar> propagated_ = Matrix<Nx, 2 * Nx + 1, Scalar>::Zero();
  Matrix<Ny, 2 * Nx + 1, Scalar> measured_ = Matrix<Ny, 2 * Nx + 1, Scalar>::Zero();
  StateCovariance p_factor_ = StateCovariance::Identity();  // Cholesky factor of p_ (if valid)
  bool p_factor_valid_ = true;                              // p_ = I: its factor is I
  bool configured_ = false;
};

/// Creates an `UnscentedKalmanFilter`, deducing the callable types:
/// `auto ukf = make_unscented_kalman_filter<Nx, Nu, Ny>(f, h);`
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam Scalar double or float
/// @param f `ProcessFunction`, @param h `MeasurementFunction` (both stored by value)
template <int Nx, int Nu, int Ny, typename Scalar = double, typename Process, typename Measurement>
requires ProcessFunction<Process, Nx, Nu, Scalar> &&
    MeasurementFunction<Measurement, Nx, Nu, Ny, Scalar>
[[nodiscard]] UnscentedKalmanFilter<Nx, Nu, Ny, Process, Measurement, Scalar>
make_unscented_kalman_filter(Process f, Measurement h) {
  return UnscentedKalmanFilter<Nx, Nu, Ny, Process, Measurement, Scalar>(std::move(f),
                                                                         std::move(h));
}

}  // namespace ampc
