#pragma once
/// @file
/// Linear Kalman filter with Joseph-form covariance update, innovation monitoring (NIS) and an
/// optional constant steady-state gain from the discrete algebraic Riccati equation.

#include <ampc/core/cholesky.hpp>
#include <ampc/core/state_space.hpp>
#include <ampc/estimation/covariance.hpp>
#include <ampc/estimation/estimation_status.hpp>
#include <ampc/estimation/kalman_filter_base.hpp>
#include <ampc/estimation/riccati.hpp>

namespace ampc {

/// How `KalmanFilter` computes its gain.
enum class KalmanGainMode {
  TimeVarying,  ///< propagate P and compute K_k each sample (optimal from any initial P)
  SteadyState,  ///< constant K from the DARE; P and S stay at their steady-state values
};

/// Human-readable name of a `KalmanGainMode`.
[[nodiscard]] constexpr const char* to_string(KalmanGainMode m) noexcept {
  return m == KalmanGainMode::TimeVarying ? "TimeVarying" : "SteadyState";
}

/// Discrete Kalman filter for
/// \f$x_{k+1} = A x_k + B u_k + w_k,\; y_k = C x_k + D u_k + v_k\f$,
/// \f$w \sim \mathcal N(0, Q),\ v \sim \mathcal N(0, R)\f$ (the paper's eq. 4–5 with noise; the
/// disturbance-augmented model of eq. 16–17 is the same filter on the model returned by
/// `augment_with_disturbance`).
///
/// Equations (time-varying mode):
/// - predict: \f$\hat x^- = A\hat x + B u,\quad P^- = A P A^T + Q\f$;
/// - update: \f$\nu = y - C\hat x^- - D u,\ S = C P^- C^T + R,\ K = P^- C^T S^{-1},
///   \hat x = \hat x^- + K\nu,\ P = (I - KC) P^- (I - KC)^T + K R K^T\f$ (Joseph form, valid
///   for any K and keeps P symmetric positive semidefinite), NIS \f$= \nu^T S^{-1}\nu\f$.
///
/// S is factorized by Cholesky (never inverted). Setup (`configure`, `reset`,
/// `use_steady_state_gain`) validates its input; `predict`, `update` and `step` are `noexcept`,
/// allocation-free, and leave the estimate untouched when they return a failure status.
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam Scalar double or float
template <int Nx, int Nu, int Ny, typename Scalar = double>
class KalmanFilter : public KalmanFilterBase<Nx, Nu, Ny, Scalar> {
  using Base = KalmanFilterBase<Nx, Nu, Ny, Scalar>;

 public:
  // The shared types of the signatures below (documented on KalmanFilterBase).
  using typename Base::GainMatrix, typename Base::InputVector, typename Base::OutputCovariance,
      typename Base::OutputVector, typename Base::StateCovariance, typename Base::StateVector;
  using Model = DiscreteStateSpace<Nx, Nu, Ny, Scalar>;  ///< the filter's model

  /// Unconfigured filter (x̂ = 0, P = I); cycle calls return NotConfigured until
  /// `configure` succeeds.
  KalmanFilter() = default;

  /// Sets the model and the noise covariances and switches to the time-varying gain. The
  /// estimate (x̂, P) is kept, so a filter can be re-configured while running.
  /// @param model discrete model (A, B, C, D), finite, dt > 0
  /// @param Q     Nx×Nx process-noise covariance, symmetric positive semidefinite
  /// @param R     Ny×Ny measurement-noise covariance, symmetric positive definite
  /// @return Success, InvalidModel, InvalidCovariance, or InvalidInput for a finite entry
  ///         outside the `NumericDomain` (then nothing changes)
  [[nodiscard]] EstimationStatus configure(const Model& model, const StateCovariance& Q,
                                           const OutputCovariance& R) noexcept {
    if (!model.is_finite()) return EstimationStatus::InvalidModel;
    if (!all_finite(Q) || !all_finite(R)) return EstimationStatus::InvalidCovariance;
    if (!model.is_in_numeric_domain() || !in_numeric_domain(Q) || !in_numeric_domain(R)) {
      return EstimationStatus::InvalidInput;
    }
    if (!detail::is_positive_semidefinite(Q) || !detail::is_positive_definite(R)) {
      return EstimationStatus::InvalidCovariance;
    }
    model_ = model;
    this->set_noise(Q, R);
    mode_ = KalmanGainMode::TimeVarying;
    configured_ = true;
    return EstimationStatus::Success;
  }

  /// Sets the estimate and its covariance (in steady-state mode P is overwritten by the
  /// steady-state covariance at the next predict or update).
  /// @param x0 Nx initial estimate, finite
  /// @param P0 Nx×Nx initial covariance, symmetric positive definite
  /// @return Success, NonFiniteInput (non-finite x0), InvalidInput (an entry outside the
  ///         `NumericDomain`) or CovarianceNotPositiveDefinite
  [[nodiscard]] EstimationStatus reset(const StateVector& x0, const StateCovariance& P0) noexcept {
    return detail::assign_estimate(x0, P0, x_, p_);
  }

  /// Solves the filter DARE \f$P = A P A^T - A P C^T (C P C^T + R)^{-1} C P A^T + Q\f$ (via
  /// `solve_dare` on the dual pair \f$(A^T, C^T)\f$) and switches to the constant gain
  /// \f$K_\infty = P C^T (C P C^T + R)^{-1}\f$: the cheapest cycle (no covariance algebra).
  /// P becomes the steady-state a-priori covariance. Needs (A, C) detectable and
  /// (A, Q^{1/2}) stabilizable.
  /// @param max_iterations bound on the doubling steps of `solve_dare`
  /// @return Success, NotConfigured, NotConverged, InnovationNotPositiveDefinite, or
  ///         CovarianceNotPositiveDefinite when round-off (e.g. a Q spanning 1e127 to 0.1) left
  ///         the DARE solution or its posterior indefinite (the mode then stays as it was)
  [[nodiscard]] EstimationStatus use_steady_state_gain(int max_iterations = 100) noexcept {
    if (!configured_) return EstimationStatus::NotConfigured;
    const auto dare = solve_dare<Nx, Ny, Scalar>(model_.A.transpose(), model_.C.transpose(), q_, r_,
                                                 max_iterations);
    if (dare.status != EstimationStatus::Success) return dare.status;
    const Matrix<Ny, Nx, Scalar> cp = model_.C * dare.X;
    OutputCovariance s = cp * model_.C.transpose() + r_;
    detail::symmetrize(s);
    const Cholesky<Ny, Scalar> llt(s);
    if (!llt.ok()) return EstimationStatus::InnovationNotPositiveDefinite;
    // Every P the filter hands out passes the same test, the constant ones included.
    const GainMatrix gain = llt.solve(cp).transpose();
    const StateCovariance posterior = joseph(dare.X, gain);
    if (!detail::is_acceptable_covariance(dare.X) || !detail::is_acceptable_covariance(posterior)) {
      return EstimationStatus::CovarianceNotPositiveDefinite;
    }
    steady_.prior = dare.X;
    steady_.gain = gain;
    steady_.posterior = posterior;
    steady_.s = s;
    steady_.s_llt = llt;
    mode_ = KalmanGainMode::SteadyState;
    p_ = steady_.prior;
    return EstimationStatus::Success;
  }

  /// Returns to the time-varying gain, continuing from the current P.
  void use_time_varying_gain() noexcept { mode_ = KalmanGainMode::TimeVarying; }

  /// Time update with the input applied over the coming sample:
  /// \f$\hat x \leftarrow A\hat x + B u,\ P \leftarrow A P A^T + Q\f$.
  /// @param u Nu input, finite
  /// @return Success, NotConfigured, NonFiniteInput, InvalidInput (u outside the
  ///         `NumericDomain`), NumericalIssue (overflow) or CovarianceNotPositiveDefinite
  ///         (round-off made P indefinite); on failure nothing changes
  [[nodiscard]] EstimationStatus predict(const InputVector& u) noexcept {
    if (!configured_) return EstimationStatus::NotConfigured;
    if (!all_finite(u)) return EstimationStatus::NonFiniteInput;
    if (!in_numeric_domain(u)) return EstimationStatus::InvalidInput;
    const StateVector x = model_.A * x_ + model_.B * u;
    if (!all_finite(x)) return EstimationStatus::NumericalIssue;
    if (mode_ == KalmanGainMode::SteadyState) {
      x_ = x;
      p_ = steady_.prior;
      return EstimationStatus::Success;
    }
    StateCovariance p = model_.A * p_ * model_.A.transpose() + q_;
    detail::symmetrize(p);
    if (!all_finite(p)) return EstimationStatus::NumericalIssue;
    if (!detail::is_acceptable_covariance(p))
      return EstimationStatus::CovarianceNotPositiveDefinite;
    x_ = x;
    p_ = p;
    return EstimationStatus::Success;
  }

  /// Measurement update with \f$y = C x + D u + v\f$; stores the innovation ν, its covariance S,
  /// the gain K and NIS = νᵀS⁻¹ν (χ²-distributed with Ny degrees of freedom when the filter
  /// is consistent).
  /// @param y Ny measurement, finite
  /// @param u Nu input in effect when y was measured (enters through D), finite
  /// @return Success, NotConfigured, NonFiniteInput (u or y), InvalidInput (u or y outside the
  ///         `NumericDomain`), InnovationNotPositiveDefinite, CovarianceNotPositiveDefinite
  ///         (round-off made the Joseph-form P indefinite) or NumericalIssue; on failure
  ///         nothing changes
  [[nodiscard]] EstimationStatus update(const OutputVector& y, const InputVector& u) noexcept {
    if (!configured_) return EstimationStatus::NotConfigured;
    if (!all_finite(u)) return EstimationStatus::NonFiniteInput;
    if (!all_finite(y)) return EstimationStatus::NonFiniteInput;
    if (!in_numeric_domain(u) || !in_numeric_domain(y)) return EstimationStatus::InvalidInput;
    const OutputVector nu = y - model_.C * x_ - model_.D * u;
    if (mode_ == KalmanGainMode::SteadyState) {
      const StateVector x = x_ + steady_.gain * nu;
      if (!all_finite(x) || !all_finite(nu)) return EstimationStatus::NumericalIssue;
      this->commit_update(x, steady_.posterior, nu, steady_.s, steady_.gain, steady_.s_llt);
      return EstimationStatus::Success;
    }
    const Matrix<Ny, Nx, Scalar> cp = model_.C * p_;
    OutputCovariance s = cp * model_.C.transpose() + r_;
    detail::symmetrize(s);
    if (!all_finite(s)) return EstimationStatus::NumericalIssue;
    const Cholesky<Ny, Scalar> llt(s);
    if (!llt.ok()) return EstimationStatus::InnovationNotPositiveDefinite;
    // K = P Cᵀ S⁻¹, i.e. Kᵀ = S⁻¹ (C P) because P and S are symmetric.
    const GainMatrix k = llt.solve(cp).transpose();
    const StateVector x = x_ + k * nu;
    const StateCovariance p = joseph(p_, k);
    if (!all_finite(x) || !all_finite(p) || !all_finite(nu)) {
      return EstimationStatus::NumericalIssue;
    }
    if (!detail::is_acceptable_covariance(p))
      return EstimationStatus::CovarianceNotPositiveDefinite;
    this->commit_update(x, p, nu, s, k, llt);
    return EstimationStatus::Success;
  }

  /// One sample: `predict` with u (the input applied since the previous sample), then
  /// `update` with (y, u). A rejected update (e.g. a NaN measurement) keeps the prediction,
  /// which is the right estimate for a lost sample; its status is returned. A finite y outside
  /// the `NumericDomain` is a caller error, not a lost sample: InvalidInput before the
  /// prediction, nothing changes.
  /// @param y Ny measurement at the new sample, @param u Nu input
  /// @return InvalidInput (see above), the predict status if it failed (nothing changed), else
  ///         the update status
  [[nodiscard]] EstimationStatus step(const OutputVector& y, const InputVector& u) noexcept {
    if (configured_ && !in_numeric_domain(y)) return EstimationStatus::InvalidInput;
    const EstimationStatus predicted = predict(u);
    if (predicted != EstimationStatus::Success) return predicted;
    return update(y, u);
  }

  /// Steady-state gain K∞ (zero until `use_steady_state_gain` succeeded), Nx×Ny.
  [[nodiscard]] const GainMatrix& steady_state_gain() const noexcept { return steady_.gain; }
  /// Steady-state a-priori covariance (the DARE solution; zero until computed), Nx×Nx.
  [[nodiscard]] const StateCovariance& steady_state_covariance() const noexcept {
    return steady_.prior;
  }
  /// The model in use.
  [[nodiscard]] const Model& model() const noexcept { return model_; }
  /// Current gain mode.
  [[nodiscard]] KalmanGainMode gain_mode() const noexcept { return mode_; }
  /// True once `configure` has succeeded.
  [[nodiscard]] bool is_configured() const noexcept { return configured_; }

 private:
  using Base::p_, Base::q_, Base::r_, Base::x_;

  // (I − K C) P (I − K C)ᵀ + K R Kᵀ, symmetrized.
  [[nodiscard]] StateCovariance joseph(const StateCovariance& p,
                                       const GainMatrix& k) const noexcept {
    const StateCovariance i_kc = StateCovariance::Identity() - k * model_.C;
    StateCovariance result = i_kc * p * i_kc.transpose() + k * r_ * k.transpose();
    detail::symmetrize(result);
    return result;
  }

  struct SteadyState {
    StateCovariance prior = StateCovariance::Zero();
    StateCovariance posterior = StateCovariance::Zero();
    GainMatrix gain = GainMatrix::Zero();
    OutputCovariance s = OutputCovariance::Identity();
    Cholesky<Ny, Scalar> s_llt{OutputCovariance::Identity()};
  };

  Model model_{};
  SteadyState steady_{};
  KalmanGainMode mode_ = KalmanGainMode::TimeVarying;
  bool configured_ = false;
};

}  // namespace ampc
