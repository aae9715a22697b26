#pragma once
// The outer-loop controllers of outer_controllers.hpp on the simulated plant:
// with_controller(kind, settings, use) builds one of them, run_closed_loop(config, kind) runs one
// scenario with it on the nonlinear plant, in double (the demo's) or in float (the embedded
// targets' arithmetic, tests/pendulum/float_controllers.cpp). The double instantiations and
// run_closed_loop are compiled once into the pendulum_controllers library (controllers.cpp), the
// float ones next to them (controllers_float.cpp); link it with this header.

#include <pendulum/closed_loop.hpp>
#include <pendulum/outer_controllers.hpp>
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

extern template BasicParameterConstraints<double> parameter_constraints(
    const BasicParameterModel<double>&, const EstimatorTuning&);
extern template BasicParameterConstraints<float> parameter_constraints(
    const BasicParameterModel<float>&, const EstimatorTuning&);
extern template class BasicNominalController<double>;
extern template class BasicAdaptiveController<double>;
extern template class BasicDisturbanceRejectionController<double>;
extern template class BasicAdaptiveDisturbanceRejectionController<double>;
extern template class BasicNominalController<float>;
extern template class BasicAdaptiveController<float>;
extern template class BasicDisturbanceRejectionController<float>;
extern template class BasicAdaptiveDisturbanceRejectionController<float>;

/// Builds the controller @p kind in @p Scalar on the prediction model of
/// @p settings.model_parameters (the controllers never see the plant's parameters or the added
/// mass; a float controller gets the double model rounded to float) and returns
/// `use(controller)`, or std::nullopt when the model or the controller's setup fails.
/// The controllers hold their filters and QP data by value (tens of kB): they live on the heap.
template <typename Scalar = double, typename Use>
[[nodiscard]] auto with_controller(ControllerKind kind, const ControllerSettings& settings,
                                   Use&& use)
    -> std::optional<std::invoke_result_t<Use&, BasicNominalController<Scalar>&>> {
  using Result = std::optional<std::invoke_result_t<Use&, BasicNominalController<Scalar>&>>;
  const auto model = make_prediction_model(settings.model_parameters, outer_sample_time);
  if (!model) return std::nullopt;
  const DiscreteModel<Scalar> discrete = cast_model<Scalar>(model.value.discrete);
  const auto build_and_use = [&](auto tag) -> Result {
    using Controller = typename decltype(tag)::type;
    const auto c = std::make_unique<Controller>(discrete, settings);
    if (!c->ok()) return std::nullopt;
    return use(*c);
  };
  switch (kind) {
    case ControllerKind::Mpc:
      return build_and_use(std::type_identity<BasicNominalController<Scalar>>{});
    case ControllerKind::Adaptive:
      return build_and_use(std::type_identity<BasicAdaptiveController<Scalar>>{});
    case ControllerKind::DisturbanceRejection:
      return build_and_use(std::type_identity<BasicDisturbanceRejectionController<Scalar>>{});
    case ControllerKind::AdaptiveDisturbanceRejection:
      return build_and_use(
          std::type_identity<BasicAdaptiveDisturbanceRejectionController<Scalar>>{});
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

/// Runs @p config's scenario with the controller @p kind in @p Scalar (see @ref
/// with_controller; double and float are instantiated). Thread-safe: no global state, every run
/// owns its plant, encoders and controller. A setup failure returns a result with
/// `plant_status = InvalidOptions` and no samples.
template <typename Scalar = double>
[[nodiscard]] RunResult run_closed_loop(const RunConfig& config, ControllerKind kind,
                                        const ControllerSettings& settings = {}) {
  auto result = with_controller<Scalar>(kind, settings, [&config](auto& controller) {
    return config.scenario == Scenario::AddedMass ? simulate<7>(config, controller)
                                                  : simulate<4>(config, controller);
  });
  if (result) return std::move(*result);
  RunResult failed;
  failed.summary.plant_status = ampc::sim::SimStatus::InvalidOptions;
  return failed;
}

extern template RunResult run_closed_loop<double>(const RunConfig&, ControllerKind,
                                                  const ControllerSettings&);
extern template RunResult run_closed_loop<float>(const RunConfig&, ControllerKind,
                                                 const ControllerSettings&);

}  // namespace pendulum
