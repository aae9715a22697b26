#pragma once
/// @file
/// A continuous plant \f$\dot x = f(x, u, t)\f$ sampled with zero-order-hold inputs, integrated
/// by Boost.Odeint's Dormand–Prince 5(4) stepper under Odeint's adaptive step-size control.

#include <ampc/core/types.hpp>
#include <ampc/sim/sim_status.hpp>

#include <boost/numeric/odeint/algebra/default_operations.hpp>
#include <boost/numeric/odeint/algebra/range_algebra.hpp>
#include <boost/numeric/odeint/stepper/controlled_runge_kutta.hpp>
#include <boost/numeric/odeint/stepper/controlled_step_result.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/util/resizer.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

namespace ampc::sim {

/// An ODE right-hand side with a held input: `f(x, u, t)` returns \f$\dot x\f$.
///
/// | expression | type | meaning |
/// |---|---|---|
/// | `f(x, u, t)` | convertible to `Vector<Nx, Scalar>` (Nx rows) | \f$\dot x\f$ at state x, input
/// u, time t |
///
/// `f` is called from a `noexcept` function: it must not throw.
template <typename F, int Nx, int Nu, typename Scalar = double>
concept OdeRightHandSide = requires(const F& f, const Vector<Nx, Scalar>& x,
                                    const Vector<Nu, Scalar>& u, Scalar t) {
  { f(x, u, t) } -> std::convertible_to<Vector<Nx, Scalar>>;
  requires std::decay_t<decltype(f(x, u, t))>::RowsAtCompileTime == Nx;
};

/// Step-size control of `ZohPlant`: Boost.Odeint's `controlled_runge_kutta` around
/// `runge_kutta_dopri5`, built as `make_controlled(abs, rel, max_step, stepper)` builds it
/// (`default_error_checker` with \f$a_x = a_{\dot x} = 1\f$, `default_step_adjuster`).
///
/// - **Error**: \f$\mathrm{err} = \max_i |e_i| / (\mathrm{abs} + \mathrm{rel}\,(|x_i| +
///   h\,|\dot x_i|))\f$, where e is the difference of the 5th- and embedded 4th-order
///   solutions and x, \f$\dot x\f$ are taken at the start of the step of size h. The step
///   is accepted when err ≤ 1.
/// - **Rejected**: \f$h \leftarrow h \cdot \max(0.2,\ 0.9\,\mathrm{err}^{-1/3})\f$ (the
///   exponent is −1/(error order − 1) with error order 4).
/// - **Accepted**: if err < 0.5, \f$h \leftarrow h \cdot 0.9\,\max(\mathrm{err},
///   5^{-5})^{-1/5}\f$ (at most 4.5×); for 0.5 ≤ err ≤ 1 the step is kept. Never above
///   max_step.
///
/// `ZohPlant` adds: the last step of an interval is shortened to end on it, and after it the
/// next interval starts from the larger of the unshortened step and Odeint's proposal; a step
/// whose result or derivative is not finite is rejected with \f$h \leftarrow 0.2\,h\f$
/// (Odeint would accept a NaN error); a rejected step below
/// \f$16\,\varepsilon \max(1, |t|)\f$ ends the interval with a failure.
template <typename Scalar = double>
struct IntegratorOptions {
  /// Absolute tolerance per state component (defaults: 1e-9 in double, 1e-5 in float).
  Scalar absolute_tolerance = std::is_same_v<Scalar, float> ? Scalar(1e-5) : Scalar(1e-9);
  /// Relative tolerance per state component (same defaults).
  Scalar relative_tolerance = std::is_same_v<Scalar, float> ? Scalar(1e-5) : Scalar(1e-9);
  /// First trial step in seconds; later advances start from the last proposed step.
  Scalar initial_step = Scalar(1e-4);
  /// Upper bound of the step in seconds (+∞: none).
  Scalar max_step = infinity<Scalar>;
  /// Bound on accepted + rejected step attempts within one `ZohPlant::advance`.
  int max_attempts_per_advance = 100000;
};

/// Work counters of a `ZohPlant` since construction or the last `reset`.
struct IntegrationStatistics {
  std::uint64_t accepted_steps = 0;   ///< steps that met the tolerances
  std::uint64_t rejected_steps = 0;   ///< steps retried with a smaller size
  std::uint64_t rhs_evaluations = 0;  ///< calls of the right-hand side
};

/// A sampled plant: the input is held constant (zero-order hold) while the continuous dynamics
/// \f$\dot x = f(x, u, t)\f$ are integrated over the interval with Boost.Odeint's
/// `runge_kutta_dopri5` (5th order, embedded 4th-order error, first-same-as-last) under its
/// `controlled_runge_kutta` step-size control, as documented in `IntegratorOptions`. Each interval
/// is integrated exactly to its end, so the input switches exactly at the sample instants.
///
/// `advance` is `noexcept`, allocation-free (fixed-size Eigen storage) and bounded; on failure
/// the state and time stay at the last accepted step, which is finite.
/// @tparam Nx  number of states, @tparam Nu number of held inputs
/// @tparam Rhs an `OdeRightHandSide`
template <int Nx, int Nu, typename Rhs, typename Scalar = double>
requires OdeRightHandSide<Rhs, Nx, Nu, Scalar>
class ZohPlant {
 public:
  static constexpr int num_states = Nx;       ///< state dimension
  static constexpr int num_inputs = Nu;       ///< input dimension
  using scalar_type = Scalar;                 ///< scalar type
  using StateVector = Vector<Nx, Scalar>;     ///< Nx state
  using InputVector = Vector<Nu, Scalar>;     ///< Nu held input
  using Options = IntegratorOptions<Scalar>;  ///< step-size control

  /// @param rhs     the right-hand side f(x, u, t)
  /// @param x0      initial state (Nx)
  /// @param t0      initial time in seconds
  /// @param options step-size control; invalid options make every `advance` fail with
  ///                `InvalidOptions` (check with `set_options`)
  explicit ZohPlant(Rhs rhs, const StateVector& x0 = StateVector::Zero(), Scalar t0 = Scalar(0),
                    const Options& options = Options{})
      : rhs_(std::move(rhs)) {
    (void)set_options(options);
    reset(x0, t0);
  }

  /// Replaces the step-size control. Setup-time.
  /// @return `InvalidOptions` (options unchanged) unless both tolerances and both step bounds
  ///         are positive (max_step may be +∞) and the attempt bound is positive.
  [[nodiscard]] SimStatus set_options(const Options& options) noexcept {
    const bool valid = positive_finite(options.absolute_tolerance) &&
                       positive_finite(options.relative_tolerance) &&
                       positive_finite(options.initial_step) && options.max_step > Scalar(0) &&
                       !std::isnan(options.max_step) && options.max_attempts_per_advance > 0;
    if (!valid) return SimStatus::InvalidOptions;
    options_ = options;
    options_valid_ = true;
    step_ = std::min(options_.initial_step, options_.max_step);
    return SimStatus::Success;
  }

  /// Restarts at state @p x0 and time @p t0; the held input becomes zero, counters restart.
  void reset(const StateVector& x0, Scalar t0 = Scalar(0)) noexcept {
    x_ = x0;
    t_ = t0;
    u_.setZero();
    step_ = std::min(options_.initial_step, options_.max_step);
    statistics_ = IntegrationStatistics{};
  }

  /// Holds @p u for @p duration seconds and integrates the dynamics to the end of the interval.
  /// @param u        input held over the interval (Nu), finite
  /// @param duration interval length in seconds, finite and > 0
  [[nodiscard]] SimStatus advance(const InputVector& u, Scalar duration) noexcept {
    if (!options_valid_) return SimStatus::InvalidOptions;
    if (!u.allFinite()) return SimStatus::NonFiniteInput;
    if (!positive_finite(duration)) return SimStatus::InvalidInput;
    u_ = u;
    const Scalar t_end = t_ + duration;
    auto system = [this](const StateVector& x, StateVector& dxdt, Scalar t) {
      dxdt = rhs_(x, u_, t);
    };
    // The input just changed, so the first-same-as-last derivative of the previous interval
    // is stale: evaluate it afresh.
    StateVector dxdt = rhs_(x_, u_, t_);
    ++statistics_.rhs_evaluations;
    if (!dxdt.allFinite()) return SimStatus::NumericalIssue;

    // Built per interval from the options: it holds no state between intervals (the step
    // proposal is step_), so copies of the plant share nothing.
    const Scalar max_dt = std::isinf(options_.max_step) ? Scalar(0) : options_.max_step;  // 0: none
    Controller controller(ErrorChecker(options_.absolute_tolerance, options_.relative_tolerance),
                          StepAdjuster(max_dt));
    StateVector x_next;
    StateVector dxdt_next;
    Scalar h = step_;  // ≤ max_step, so Odeint never rejects a step unevaluated for its size
    for (int attempt = 0; t_ < t_end; ++attempt) {
      if (attempt >= options_.max_attempts_per_advance) return SimStatus::StepLimit;
      const Scalar remaining = t_end - t_;
      const bool last = h >= remaining;
      const Scalar h_tried = last ? remaining : h;
      // The in/out form leaves x_ and dxdt untouched, so a bad step cannot corrupt them.
      Scalar t = t_;
      Scalar h_next = h_tried;
      const bool passed = controller.try_step(system, x_, dxdt, t, x_next, dxdt_next, h_next) ==
                          boost::numeric::odeint::success;
      statistics_.rhs_evaluations += 6;
      // Odeint rejects when err > 1, which a NaN error is not: only a finite step may pass.
      const bool finite = x_next.allFinite() && dxdt_next.allFinite();
      if (passed && finite) {
        ++statistics_.accepted_steps;
        t_ = last ? t_end : t;
        x_ = x_next;
        dxdt = dxdt_next;
        // A step shortened to hit the interval end says little about the next interval's.
        h = last ? std::max(h, h_next) : h_next;
      } else {
        ++statistics_.rejected_steps;
        h = finite ? h_next : Scalar(0.2) * h_tried;
        const Scalar smallest =
            Scalar(16) * std::numeric_limits<Scalar>::epsilon() * std::max(Scalar(1), std::abs(t_));
        if (h < smallest) return finite ? SimStatus::StepSizeUnderflow : SimStatus::NumericalIssue;
      }
    }
    step_ = h;
    return SimStatus::Success;
  }

  /// Current state (Nx).
  [[nodiscard]] const StateVector& state() const noexcept { return x_; }
  /// Current time in seconds.
  [[nodiscard]] Scalar time() const noexcept { return t_; }
  /// The input held during the last `advance` (Nu).
  [[nodiscard]] const InputVector& input() const noexcept { return u_; }
  /// The right-hand side (e.g. to change a parameter between intervals).
  [[nodiscard]] Rhs& rhs() noexcept { return rhs_; }
  /// The right-hand side.
  [[nodiscard]] const Rhs& rhs() const noexcept { return rhs_; }
  /// The step-size control in use.
  [[nodiscard]] const Options& options() const noexcept { return options_; }
  /// Work counters since construction or the last `reset`.
  [[nodiscard]] const IntegrationStatistics& statistics() const noexcept { return statistics_; }

 private:
  using Stepper = boost::numeric::odeint::runge_kutta_dopri5<
      StateVector, Scalar, StateVector, Scalar, boost::numeric::odeint::range_algebra,
      boost::numeric::odeint::default_operations, boost::numeric::odeint::never_resizer>;
  using Controller = boost::numeric::odeint::controlled_runge_kutta<Stepper>;
  using ErrorChecker = typename Controller::error_checker_type;
  using StepAdjuster = typename Controller::step_adjuster_type;

  [[nodiscard]] static bool positive_finite(Scalar v) noexcept {
    return std::isfinite(v) && v > Scalar(0);
  }

  Rhs rhs_;
  Options options_{};
  bool options_valid_ = false;
  StateVector x_ = StateVector::Zero();
  InputVector u_ = InputVector::Zero();
  Scalar t_ = Scalar(0);
  Scalar step_ = Scalar(1e-4);
  IntegrationStatistics statistics_{};
};

}  // namespace ampc::sim
