#pragma once
// The paper's three outer-loop controllers and their combination on the prediction model of
// eq. 4–5, each an estimator plus an MPC with the paper's tuning (Q = diag(10, 10),
// R = diag(80, 80), P = 70, M = 10, Δt = 10 ms):
//   mpc          LinearMpc + KalmanFilter on x (eq. 4–7);
//   adaptive     AdaptiveMpc + UKF on [x; θ] with θ₁…θ₆ in eq. 10's structure (eq. 8–12), θ̂
//                projected onto a stability set, adapted models checked before use;
//   dr           OffsetFreeMpc + the Kalman filter on [x; d] with d entering like the input,
//                E = B (eq. 13–17);
//   adaptive-dr  AdaptiveOffsetFreeMpc + UKF on [x; d; θ] (eq. 8–17 combined): a force is
//                estimated as d, a model error as θ.
// run_closed_loop(config, kind) runs one scenario with one of them on the nonlinear plant.
// The controllers' setup and step and run_closed_loop are defined in controllers.cpp, compiled
// once into the pendulum_controllers library (link it with this header).

#include <ampc/estimation/estimation.hpp>
#include <ampc/mpc/mpc.hpp>

#include <pendulum/closed_loop.hpp>
#include <pendulum/prediction_model.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>

namespace pendulum {

/// Which outer-loop controller to run.
enum class ControllerKind { Mpc, Adaptive, DisturbanceRejection, AdaptiveDisturbanceRejection };

/// All controllers: the paper's three in its order, then their combination.
inline constexpr std::array<ControllerKind, 4> all_controllers{
    ControllerKind::Mpc, ControllerKind::Adaptive, ControllerKind::DisturbanceRejection,
    ControllerKind::AdaptiveDisturbanceRejection};

/// Command-line / file name of a controller: "mpc", "adaptive", "dr", "adaptive-dr".
[[nodiscard]] constexpr const char* to_string(ControllerKind c) noexcept {
  switch (c) {
    case ControllerKind::Mpc:
      return "mpc";
    case ControllerKind::Adaptive:
      return "adaptive";
    case ControllerKind::DisturbanceRejection:
      return "dr";
    case ControllerKind::AdaptiveDisturbanceRejection:
      return "adaptive-dr";
  }
  return "unknown";
}

/// The controller named @p name, if any.
[[nodiscard]] inline std::optional<ControllerKind> parse_controller(
    std::string_view name) noexcept {
  for (const ControllerKind c : all_controllers) {
    if (name == to_string(c)) return c;
  }
  return std::nullopt;
}

/// Noise models of the three estimators (the tuning knobs; docs/pendulum.md gives the reasons).
/// Covariances are per outer sample, in the units of the canonical states z (y = 9.39 z₁ + D u)
/// and of y (m).
struct EstimatorTuning {
  /// Measurement noise of y: the encoder quantization and noise seen through r(q), ≈ 0.3 mm.
  double measurement_variance = 1e-7;
  /// Process noise of the position-like states z₁.
  double position_variance = 1e-10;
  /// Process noise of the acceleration-row states z₂ (where eq. 10 and E = B act).
  double rate_variance = 1e-8;
  /// Random-walk variance of θ₁…θ₄ (the A entries of eq. 10) per sample (chosen by
  /// pendulum_tuning, as are θ₅, θ₆'s, the initial variance and both q_d).
  double theta_a_variance = 1e-11;
  /// Random-walk variance of θ₅, θ₆ (the B entries of eq. 10) per sample.
  double theta_b_variance = 1e-11;
  /// Initial variance of θ (θ̂₀ = 0): 1000 samples of its random walk.
  double theta_initial_variance = 1e-8;
  /// Leakage σ of θ towards the nominal model per sample (ParameterAugmentedModel::
  /// set_parameter_leakage), a 100 s time constant; 0 is eq. 11's random walk, with which θ̂
  /// drifts for 20 minutes on the added-mass plant and tracking degrades 20× (the soak).
  double theta_leakage = 1e-4;
  /// Random-walk variance of the input disturbance d (m²) per sample.
  double disturbance_variance = 1e-9;
  /// Random-walk variance of d in the joint estimator of adaptive-dr (m²) per sample.
  double joint_disturbance_variance = 1e-8;
  /// Keep θ̂ in the constraint set (the Jury stability triangle of each axis' 2×2 block with
  /// radius `stability_radius`, and input gains ≥ `min_input_gain` × nominal) by projecting the
  /// UKF's estimate after each update (EstimateProjection). On by the choice of pendulum_tuning
  /// (at the chosen adaptation speed on and off score within 1 %, and its tie-break prefers θ̂
  /// kept in the set; the MPC's model check then never has to refuse a model).
  bool constrain_parameters = true;
  /// Radius of the Jury triangles: every eigenvalue of each axis' block within it.
  double stability_radius = 1.0;
  /// Smallest input gain B(3,1) + θ₅, B(4,2) + θ₆ as a fraction of the nominal one (one-sided:
  /// the added mass needs larger gains).
  double min_input_gain = 0.5;
};

/// Weights, limits and output window of the three MPCs.
using MpcTuning = ampc::MpcTuning<2, 2>;

/// Cart travel limit |x_c|, |y_c| ≤ 0.45 m: the usable half-stroke of the cross table's axes.
inline constexpr double cart_travel_limit = 0.45;
/// Set-point move limit |Δu| ≤ 2 cm per 10 ms sample, i.e. 2 m/s cart speed (the inner loop's
/// force limit accelerates the y axis at ≈ 39 m/s², so it follows such steps within a sample).
inline constexpr double cart_move_limit = 0.02;

/// The paper's tuning, Q = diag(10, 10), R = diag(80, 80), with the cart-travel and Δu limits
/// above and the cost of eq. 6 over y_k … y_{k+P−1}.
[[nodiscard]] inline MpcTuning paper_tuning() {
  MpcTuning tuning;
  tuning.Q = 10 * ampc::Matrix<2, 2>::Identity();
  tuning.R = 80 * ampc::Matrix<2, 2>::Identity();
  tuning.input_limits.u_min.setConstant(-cart_travel_limit);
  tuning.input_limits.u_max.setConstant(cart_travel_limit);
  tuning.input_limits.du_min.setConstant(-cart_move_limit);
  tuning.input_limits.du_max.setConstant(cart_move_limit);
  tuning.window = ampc::OutputWindow::CurrentStep;
  return tuning;
}

/// Everything the three controllers share: the prediction model, the MPC tuning, the
/// estimator tuning.
struct ControllerSettings {
  Parameters model_parameters{};   ///< what the controllers believe (Table 1, no added mass)
  MpcTuning mpc = paper_tuning();  ///< weights and limits
  EstimatorTuning estimator{};     ///< noise models
};

/// The pendulum sizes: Nx = 4, Nu = 2, Ny = 2, P = 70, M = 10.
using NominalMpc = ampc::LinearMpc<4, 2, 2, prediction_horizon, control_horizon>;
/// The adaptive MPC of eq. 8–10 at the pendulum sizes.
using AdaptiveMpc = ampc::AdaptiveMpc<4, 2, 2, prediction_horizon, control_horizon>;
/// The MPC with disturbance rejection of eq. 13–15, two input disturbances.
using OffsetFreeMpc = ampc::OffsetFreeMpc<4, 2, 2, 2, prediction_horizon, control_horizon>;
/// The joint adaptive MPC with disturbance rejection (eq. 8–17), two input disturbances.
using AdaptiveOffsetFreeMpc =
    ampc::AdaptiveOffsetFreeMpc<4, 2, 2, 2, prediction_horizon, control_horizon>;
/// The parameter model of eq. 8–10 on the prediction model's states.
using ParameterModel = ampc::ParameterAugmentedModel<4, 2, 2, 6>;
/// The constraint set on θ: two Jury triangles and two input-gain floors.
using ParameterConstraints = ampc::LinearConstraints<8, 6>;

/// The constraint set of `EstimatorTuning::constrain_parameters` for @p model.
[[nodiscard]] ParameterConstraints parameter_constraints(const ParameterModel& model,
                                                         const EstimatorTuning& tuning);

/// `mpc`: the nominal MPC of eq. 6–7 with a Kalman filter on the canonical states.
class NominalController {
 public:
  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  NominalController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                    const ControllerSettings& settings);

  /// True when the filter and the MPC accepted their setup.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const Vector2& y, const ReferencePreview& preview, ControlDecision& decision) noexcept;

 private:
  ampc::KalmanFilter<4, 2, 2> filter_;
  NominalMpc mpc_;
  bool ok_ = false;
};

/// `adaptive`: eq. 8–12. A UKF on [x; θ] estimates the six parameters of eq. 10, θ̂ is
/// projected onto `parameter_constraints`, and the MPC rebuilds its prediction (H(θ̂), F(θ̂))
/// from A(θ̂), B(θ̂) every sample unless its validity policy rejects the model.
class AdaptiveController {
  using Augmented = ParameterModel;
  using Process = decltype(std::declval<const Augmented&>().process());
  using Measurement = decltype(std::declval<const Augmented&>().measurement());

 public:
  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  AdaptiveController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                     const ControllerSettings& settings);

  /// True when the filter and the MPC accepted their setup.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const Vector2& y, const ReferencePreview& preview, ControlDecision& decision) noexcept;

 private:
  Augmented augmented_;
  bool leakage_ok_;  // before filter_: the filter's process copies the model with its leakage
  ampc::UnscentedKalmanFilter<10, 2, 2, Process, Measurement> filter_;
  ampc::EstimateProjection<10, 8> projection_;
  AdaptiveMpc mpc_;
  bool constrained_ = true;
  bool ok_ = false;
};

/// `dr`: eq. 13–17. A Kalman filter on [x; d] with d entering like the input (E = B, an input
/// disturbance: it lumps the pulse force, friction and model errors into cart-position
/// offsets, which the two outputs make observable), and the MPC predicting with d̂.
class DisturbanceRejectionController {
 public:
  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  DisturbanceRejectionController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                                 const ControllerSettings& settings);

  /// True when the filter and the MPC accepted their setup.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const Vector2& y, const ReferencePreview& preview, ControlDecision& decision) noexcept;

 private:
  ampc::KalmanFilter<6, 2, 2> filter_;
  OffsetFreeMpc mpc_;
  bool ok_ = false;
};

/// `adaptive-dr`: eq. 8–17 combined. A UKF on the joint model [x; d; θ]
/// (`ampc::with_disturbance(parameter model, E = B)`) explains a force by d̂ and a model error
/// by θ̂ (projected like `adaptive`'s), and the joint MPC predicts with A(θ̂), B(θ̂) and d̂.
class AdaptiveDisturbanceRejectionController {
  using Joint = ampc::ParameterAugmentedModel<6, 2, 2, 6>;
  using Process = decltype(std::declval<const Joint&>().process());
  using Measurement = decltype(std::declval<const Joint&>().measurement());

 public:
  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  AdaptiveDisturbanceRejectionController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                                         const ControllerSettings& settings);

  /// True when the filter and the MPC accepted their setup.
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const Vector2& y, const ReferencePreview& preview, ControlDecision& decision) noexcept;

 private:
  Joint joint_;
  ampc::UnscentedKalmanFilter<12, 2, 2, Process, Measurement> filter_;
  ampc::EstimateProjection<12, 8> projection_;
  AdaptiveOffsetFreeMpc mpc_;
  bool constrained_ = true;
  bool ok_ = false;
};

static_assert(OuterLoopController<NominalController>);
static_assert(OuterLoopController<AdaptiveController>);
static_assert(OuterLoopController<DisturbanceRejectionController>);
static_assert(OuterLoopController<AdaptiveDisturbanceRejectionController>);

/// Builds the controller @p kind on the prediction model of @p settings.model_parameters
/// (the controllers never see the plant's parameters or the added mass) and returns
/// `use(controller)`, or std::nullopt when the model or the controller's setup fails.
/// The controllers hold their filters and QP data by value (tens of kB): they live on the heap.
template <typename Use>
[[nodiscard]] auto with_controller(ControllerKind kind, const ControllerSettings& settings,
                                   Use&& use)
    -> std::optional<std::invoke_result_t<Use&, NominalController&>> {
  using Result = std::optional<std::invoke_result_t<Use&, NominalController&>>;
  const auto model = make_prediction_model(settings.model_parameters, outer_sample_time);
  if (!model) return std::nullopt;
  const auto& discrete = model.value.discrete;
  const auto build_and_use = [&](auto tag) -> Result {
    using Controller = typename decltype(tag)::type;
    const auto c = std::make_unique<Controller>(discrete, settings);
    if (!c->ok()) return std::nullopt;
    return use(*c);
  };
  switch (kind) {
    case ControllerKind::Mpc:
      return build_and_use(std::type_identity<NominalController>{});
    case ControllerKind::Adaptive:
      return build_and_use(std::type_identity<AdaptiveController>{});
    case ControllerKind::DisturbanceRejection:
      return build_and_use(std::type_identity<DisturbanceRejectionController>{});
    case ControllerKind::AdaptiveDisturbanceRejection:
      return build_and_use(std::type_identity<AdaptiveDisturbanceRejectionController>{});
  }
  return std::nullopt;
}

/// Spectral radius of the *unconstrained* linear loop (`ampc::closed_loop_matrix`) of
/// controller @p kind, with its Kalman filter at the steady-state gain, around the linear plant
/// `make_prediction_model(plant)` (carts that follow their set-points exactly; no friction, lag
/// or added mass): below 1 the loop is stable while no limit is active. The adaptive kinds are
/// taken at θ̂ = 0, where adaptive is mpc and adaptive-dr is dr with the joint q_d. NaN when a
/// model or a setup fails.
[[nodiscard]] double linear_loop_radius(ControllerKind kind, const ControllerSettings& settings,
                                        const Parameters& plant);

/// Runs @p config's scenario with the controller @p kind (see @ref with_controller).
/// Thread-safe: no global state, every run owns its plant, encoders and controller.
/// A setup failure returns a result with `plant_status = InvalidOptions` and no samples.
[[nodiscard]] RunResult run_closed_loop(const RunConfig& config, ControllerKind kind,
                                        const ControllerSettings& settings = {});

}  // namespace pendulum
