#pragma once
/// @file
/// What the linear and the unscented Kalman filter share: their sizes and types, the estimate
/// (x̂, P), the noise covariances Q and R and the last update's innovation statistics.

#include <ampc/core/cholesky.hpp>
#include <ampc/core/types.hpp>
#include <ampc/estimation/covariance.hpp>

namespace ampc {

/// The part of `KalmanFilter` and `UnscentedKalmanFilter` that does not depend on how the
/// prediction and the gain are computed: the estimate and its covariance, Q and R, the
/// innovation ν, its covariance S, the gain K and NIS of the last successful update, and
/// their accessors. Only a base of the filters (its constructor is protected).
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam Scalar double or float
template <int Nx, int Nu, int Ny, typename Scalar>
class KalmanFilterBase {
 public:
  static constexpr int num_states = Nx;             ///< Nx
  static constexpr int num_inputs = Nu;             ///< Nu
  static constexpr int num_outputs = Ny;            ///< Ny
  using scalar_type = Scalar;                       ///< floating-point type
  using StateVector = Vector<Nx, Scalar>;           ///< x̂, Nx
  using InputVector = Vector<Nu, Scalar>;           ///< u, Nu
  using OutputVector = Vector<Ny, Scalar>;          ///< y and the innovation ν, Ny
  using StateCovariance = Matrix<Nx, Nx, Scalar>;   ///< P and Q, Nx×Nx
  using OutputCovariance = Matrix<Ny, Ny, Scalar>;  ///< R and S, Ny×Ny
  using GainMatrix = Matrix<Nx, Ny, Scalar>;        ///< K, Nx×Ny

  /// Current estimate x̂ (after the last successful call that changed it), Nx.
  [[nodiscard]] const StateVector& state() const noexcept { return x_; }
  /// Covariance P of the current estimate, Nx×Nx.
  [[nodiscard]] const StateCovariance& covariance() const noexcept { return p_; }
  /// Innovation ν of the last successful update, Ny.
  [[nodiscard]] const OutputVector& innovation() const noexcept { return innovation_; }
  /// Innovation covariance S of the last successful update, Ny×Ny.
  [[nodiscard]] const OutputCovariance& innovation_covariance() const noexcept { return s_; }
  /// Normalized innovation squared νᵀS⁻¹ν of the last successful update.
  [[nodiscard]] Scalar nis() const noexcept { return nis_; }
  /// Gain K of the last successful update (the constant K∞ in the steady-state mode of
  /// `KalmanFilter`), Nx×Ny.
  [[nodiscard]] const GainMatrix& gain() const noexcept { return gain_; }
  /// Process-noise covariance Q (symmetrized), Nx×Nx.
  [[nodiscard]] const StateCovariance& process_noise() const noexcept { return q_; }
  /// Measurement-noise covariance R (symmetrized), Ny×Ny.
  [[nodiscard]] const OutputCovariance& measurement_noise() const noexcept { return r_; }

 protected:
  /// x̂ = 0, P = I, Q = 0, R = I, no update yet.
  KalmanFilterBase() = default;

  /// Stores Q and R, symmetrized; the filter's `configure` has validated them.
  void set_noise(const StateCovariance& Q, const OutputCovariance& R) noexcept {
    q_ = Q;
    r_ = R;
    detail::symmetrize(q_);
    detail::symmetrize(r_);
  }

  /// Commits an accepted update: the new estimate (@p x, @p p), the innovation @p nu, its
  /// covariance @p s with the Cholesky factor @p s_llt, and the gain @p k.
  void commit_update(const StateVector& x, const StateCovariance& p, const OutputVector& nu,
                     const OutputCovariance& s, const GainMatrix& k,
                     const Cholesky<Ny, Scalar>& s_llt) noexcept {
    x_ = x;
    p_ = p;
    innovation_ = nu;
    s_ = s;
    gain_ = k;
    // NIS = νᵀ S⁻¹ ν = ‖L⁻¹ν‖² with S = L Lᵀ; +∞ (not NaN) when L⁻¹ν overflows.
    nis_ = detail::normalized_innovation_squared(s_llt, nu);
  }

  StateCovariance q_ = StateCovariance::Zero();        ///< Q
  OutputCovariance r_ = OutputCovariance::Identity();  ///< R
  StateVector x_ = StateVector::Zero();                ///< x̂
  StateCovariance p_ = StateCovariance::Identity();    ///< P
  OutputVector innovation_ = OutputVector::Zero();     ///< ν
  OutputCovariance s_ = OutputCovariance::Identity();  ///< S
  GainMatrix gain_ = GainMatrix::Zero();               ///< K
  Scalar nis_ = Scalar(0);                             ///< NIS
};

}  // namespace ampc
