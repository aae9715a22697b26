// The three controllers' setup and step, and run_closed_loop: compiled once into the
// pendulum_controllers library. Instantiating the MPCs, the QP solver, the filters and the
// plant at the pendulum's sizes costs GCC minutes; the demo, the fuzzy study, the tests and the
// benchmarks that include controllers.hpp link this one object instead of each repeating it.
#include <pendulum/controllers.hpp>

namespace pendulum {

namespace {

[[nodiscard]] ampc::Matrix<4, 4> state_process_noise(const EstimatorTuning& t) {
  return ampc::Vector<4>(t.position_variance, t.position_variance, t.rate_variance, t.rate_variance)
      .asDiagonal();
}

[[nodiscard]] ampc::Matrix<2, 2> measurement_noise(const EstimatorTuning& t) {
  return t.measurement_variance * ampc::Matrix<2, 2>::Identity();
}

/// Fills the common part of a decision from an MPC step's result: a cycle counts as solved
/// when the MPC succeeded (its QP returned Solved); the status names the QP outcome or, when
/// the MPC rejected the step before the QP, the MPC status.
template <typename Result>
void report(const Result& result, ControlDecision& decision) noexcept {
  decision.u = result.u;
  decision.qp_iterations = result.iterations;
  decision.solved = result.status == ampc::MpcStatus::Success;
  decision.status =
      result.status == ampc::MpcStatus::SolverFailed || result.status == ampc::MpcStatus::Success
          ? ampc::to_string(result.qp_status)
          : ampc::to_string(result.status);
}

}  // namespace

NominalController::NominalController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                                     const ControllerSettings& settings) {
  const EstimatorTuning& t = settings.estimator;
  ok_ = ampc::succeeded(filter_.configure(model, state_process_noise(t), measurement_noise(t))) &&
        ampc::succeeded(
            filter_.reset(ampc::Vector<4>::Zero(),
                          10 * state_process_noise(t) + 1e-8 * ampc::Matrix<4, 4>::Identity())) &&
        mpc_.configure(model, settings.mpc) == ampc::MpcStatus::Success;
}

void NominalController::step(const Vector2& y, const ReferencePreview& preview,
                             ControlDecision& decision) noexcept {
  // y was measured with the carts at the previous set-point, which was applied since the last
  // sample: it is both the filter's input and its feedthrough input.
  static_cast<void>(filter_.step(y, u_prev_));
  const auto& answer = mpc_.step(filter_.state(), preview, u_prev_);
  report(answer, decision);
  u_prev_ = answer.u;
}

AdaptiveController::AdaptiveController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                                       const ControllerSettings& settings)
    : augmented_(ampc::make_acceleration_parameter_model(model)),
      leakage_ok_(augmented_.set_parameter_leakage(settings.estimator.theta_leakage)),
      filter_(augmented_.process(), augmented_.measurement()) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<6, 6> theta_noise =
      ampc::Vector<6>(t.theta_a_variance, t.theta_a_variance, t.theta_a_variance,
                      t.theta_a_variance, t.theta_b_variance, t.theta_b_variance)
          .asDiagonal();
  const ampc::Matrix<4, 4> x_noise = state_process_noise(t);
  const ampc::Matrix<10, 10> p0 = ampc::augmented_covariance(
      ampc::Matrix<4, 4>(10 * x_noise + 1e-8 * ampc::Matrix<4, 4>::Identity()),
      ampc::Matrix<6, 6>(t.theta_initial_variance * ampc::Matrix<6, 6>::Identity()));
  ok_ = leakage_ok_ &&
        ampc::succeeded(filter_.configure(ampc::augmented_covariance(x_noise, theta_noise),
                                          measurement_noise(t))) &&
        ampc::succeeded(filter_.reset(ampc::Vector<10>::Zero(), p0)) &&
        mpc_.configure(model, settings.mpc) == ampc::MpcStatus::Success;
}

void AdaptiveController::step(const Vector2& y, const ReferencePreview& preview,
                              ControlDecision& decision) noexcept {
  static_cast<void>(filter_.step(y, u_prev_));
  const ampc::Vector<6> theta = Augmented::parameters(filter_.state());
  const auto& answer = mpc_.step(augmented_.A(theta), augmented_.B(theta),
                                 Augmented::state(filter_.state()), preview, u_prev_);
  report(answer, decision);
  decision.has_parameters = true;
  decision.parameters = theta;
  u_prev_ = answer.u;
}

DisturbanceRejectionController::DisturbanceRejectionController(
    const ampc::DiscreteStateSpace<4, 2, 2>& model, const ControllerSettings& settings) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<4, 2> E = model.B;
  const auto augmented = ampc::augment_with_disturbance(model, E);
  const ampc::Matrix<6, 6> q = ampc::augmented_covariance(
      state_process_noise(t),
      ampc::Matrix<2, 2>(t.disturbance_variance * ampc::Matrix<2, 2>::Identity()));
  const ampc::Matrix<6, 6> p0 = 10 * q + 1e-8 * ampc::Matrix<6, 6>::Identity();
  ok_ = ampc::check_disturbance_observability(model, E).observable() &&
        ampc::succeeded(filter_.configure(augmented, q, measurement_noise(t))) &&
        ampc::succeeded(filter_.reset(ampc::Vector<6>::Zero(), p0)) &&
        mpc_.configure(model, E, settings.mpc) == ampc::MpcStatus::Success;
}

void DisturbanceRejectionController::step(const Vector2& y, const ReferencePreview& preview,
                                          ControlDecision& decision) noexcept {
  static_cast<void>(filter_.step(y, u_prev_));
  const Vector2 d = filter_.state().tail<2>();
  const auto& answer = mpc_.step(filter_.state().head<4>(), d, preview, u_prev_);
  report(answer, decision);
  decision.has_disturbance = true;
  decision.disturbance = d;
  u_prev_ = answer.u;
}

RunResult run_closed_loop(const RunConfig& config, ControllerKind kind,
                          const ControllerSettings& settings) {
  auto result = with_controller(kind, settings, [&config](auto& controller) {
    return config.scenario == Scenario::AddedMass ? simulate<7>(config, controller)
                                                  : simulate<4>(config, controller);
  });
  if (result) return std::move(*result);
  RunResult failed;
  failed.summary.plant_status = ampc::sim::SimStatus::InvalidOptions;
  return failed;
}

}  // namespace pendulum
