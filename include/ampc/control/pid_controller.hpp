#pragma once
/// @file
/// Discrete multi-channel PID (and PD) controller for the inner loops of a cascade, e.g. the
/// cart-position loop under the paper's MPC (Fig. 4).

#include <ampc/core/status.hpp>
#include <ampc/core/types.hpp>

#include <cmath>

namespace ampc {

/// Outcome of `PidController::configure` and `PidController::update` (codes shared with the
/// other modules: see <ampc/core/status.hpp>).
enum class PidStatus {
  Success,         ///< configured / output computed within the limits
  Saturated,       ///< output computed and clipped to the limits in at least one channel
  NonFiniteInput,  ///< set-point or measurement held NaN/Inf: the previous output is kept
  InvalidInput,    ///< configure: gains, filter times, limits or dt invalid (nothing changed)
  NotConfigured,   ///< update before a successful configure: the previous output is kept
};

/// Human-readable name of a `PidStatus`.
[[nodiscard]] constexpr const char* to_string(PidStatus s) noexcept {
  switch (s) {
    case PidStatus::Success:
      return "Success";
    case PidStatus::Saturated:
      return "Saturated";
    case PidStatus::NonFiniteInput:
      return "NonFiniteInput";
    case PidStatus::InvalidInput:
      return "InvalidInput";
    case PidStatus::NotConfigured:
      return "NotConfigured";
  }
  return "Unknown";
}

/// True for `Success` and `Saturated`: an output was computed from this sample.
[[nodiscard]] constexpr bool succeeded(PidStatus s) noexcept {
  return s == PidStatus::Success || s == PidStatus::Saturated;
}

/// Per-channel gains of `PidController`. A PD controller has `integral = 0`.
template <int N, typename Scalar = double>
struct PidGains {
  Vector<N, Scalar> proportional = Vector<N, Scalar>::Zero();  ///< K_p ≥ 0
  Vector<N, Scalar> integral = Vector<N, Scalar>::Zero();      ///< K_i ≥ 0 (per second)
  Vector<N, Scalar> derivative = Vector<N, Scalar>::Zero();    ///< K_d ≥ 0 (seconds)
  /// Time constant T_f ≥ 0 (s) of the first-order derivative filter; 0 = plain difference.
  Vector<N, Scalar> derivative_filter_time = Vector<N, Scalar>::Zero();
  Vector<N, Scalar> output_min = Vector<N, Scalar>::Constant(-infinity<Scalar>);  ///< lower limit
  Vector<N, Scalar> output_max = Vector<N, Scalar>::Constant(infinity<Scalar>);   ///< upper limit
};

/// N independent discrete PID channels with derivative on the measurement and clamping
/// anti-windup, sampled every dt:
/// \f[ u_k = \mathrm{sat}\big(K_p e_k + I_k + D_k\big),\quad e_k = r_k - y_k, \f]
/// \f[ D_k = \frac{T_f}{T_f + dt} D_{k-1} - \frac{K_d}{T_f + dt}(y_k - y_{k-1}), \f]
/// the backward-Euler discretization of \f$-K_d s / (T_f s + 1)\f$ acting on y, so a step of
/// the set-point causes no derivative kick (the MPC above moves it every outer sample), and
/// \f$I_{k+1} = I_k + K_i\,dt\,e_k\f$ unless the output is clipped and e_k would push it
/// further into the limit (conditional integration).
///
/// `update` is `noexcept`, allocation-free and never returns a non-finite output.
template <int N, typename Scalar = double>
class PidController {
 public:
  static constexpr int num_channels = N;    ///< number of channels
  using scalar_type = Scalar;               ///< scalar type
  using ChannelVector = Vector<N, Scalar>;  ///< one value per channel
  using Gains = PidGains<N, Scalar>;        ///< gain set

  /// An unconfigured controller: `update` returns `NotConfigured` and a zero output.
  PidController() = default;

  /// Validates and installs @p gains for the sample time @p dt (s, > 0) and resets the state.
  /// @return `InvalidInput` (nothing changed) when a gain or filter time is negative or
  ///         not finite, a limit is NaN, `output_min > output_max` in a channel, or dt ≤ 0.
  [[nodiscard]] PidStatus configure(const Gains& gains, Scalar dt) noexcept {
    const auto non_negative = [](const ChannelVector& v) {
      return v.allFinite() && (v.array() >= Scalar(0)).all();
    };
    const bool valid = std::isfinite(dt) && dt > Scalar(0) && non_negative(gains.proportional) &&
                       non_negative(gains.integral) && non_negative(gains.derivative) &&
                       non_negative(gains.derivative_filter_time) && !gains.output_min.hasNaN() &&
                       !gains.output_max.hasNaN() &&
                       (gains.output_min.array() <= gains.output_max.array()).all();
    if (!valid) return PidStatus::InvalidInput;
    gains_ = gains;
    dt_ = dt;
    filter_pole_ =
        gains.derivative_filter_time.array() / (gains.derivative_filter_time.array() + dt);
    derivative_scale_ = gains.derivative.array() / (gains.derivative_filter_time.array() + dt);
    configured_ = true;
    reset();
    return PidStatus::Success;
  }

  /// Clears the integral and derivative states; the next `update` takes its measurement as the
  /// previous one (no derivative kick) and the output restarts from zero.
  void reset() noexcept {
    integral_.setZero();
    derivative_.setZero();
    previous_measurement_.setZero();
    output_.setZero();
    has_previous_ = false;
  }

  /// One sample of the control law.
  /// @param setpoint    r_k (N)
  /// @param measurement y_k (N)
  /// @param output      u_k (N); on `NonFiniteInput` / `NotConfigured` the previous
  ///                    (finite) output, zero before the first successful update
  [[nodiscard]] PidStatus update(const ChannelVector& setpoint, const ChannelVector& measurement,
                                 ChannelVector& output) noexcept {
    if (!configured_) {
      output = output_;
      return PidStatus::NotConfigured;
    }
    if (!setpoint.allFinite() || !measurement.allFinite()) {
      output = output_;
      return PidStatus::NonFiniteInput;
    }
    const ChannelVector error = setpoint - measurement;
    const ChannelVector increment =
        has_previous_ ? ChannelVector(measurement - previous_measurement_) : ChannelVector::Zero();
    derivative_ =
        filter_pole_.cwiseProduct(derivative_) - derivative_scale_.cwiseProduct(increment);
    const ChannelVector unclipped =
        gains_.proportional.cwiseProduct(error) + integral_ + derivative_;
    output_ = unclipped.cwiseMax(gains_.output_min).cwiseMin(gains_.output_max);
    bool saturated = false;
    for (int i = 0; i < N; ++i) {
      const bool high = unclipped(i) > gains_.output_max(i);
      const bool low = unclipped(i) < gains_.output_min(i);
      saturated = saturated || high || low;
      if (!(high && error(i) > Scalar(0)) && !(low && error(i) < Scalar(0))) {
        integral_(i) += gains_.integral(i) * dt_ * error(i);
      }
    }
    previous_measurement_ = measurement;
    has_previous_ = true;
    output = output_;
    return saturated ? PidStatus::Saturated : PidStatus::Success;
  }

  /// The installed gains.
  [[nodiscard]] const Gains& gains() const noexcept { return gains_; }
  /// The sample time in seconds (0 before `configure`).
  [[nodiscard]] Scalar sample_time() const noexcept { return dt_; }
  /// The last output (N).
  [[nodiscard]] const ChannelVector& output() const noexcept { return output_; }
  /// The integral state I_k (N), in output units.
  [[nodiscard]] const ChannelVector& integral_state() const noexcept { return integral_; }
  /// The filtered derivative term D_k (N), in output units.
  [[nodiscard]] const ChannelVector& derivative_state() const noexcept { return derivative_; }

 private:
  Gains gains_{};
  Scalar dt_ = Scalar(0);
  ChannelVector filter_pole_ = ChannelVector::Zero();
  ChannelVector derivative_scale_ = ChannelVector::Zero();
  ChannelVector integral_ = ChannelVector::Zero();
  ChannelVector derivative_ = ChannelVector::Zero();
  ChannelVector previous_measurement_ = ChannelVector::Zero();
  ChannelVector output_ = ChannelVector::Zero();
  bool has_previous_ = false;
  bool configured_ = false;
};

}  // namespace ampc
