// The four controllers' setup and step, and run_closed_loop: compiled once into the
// pendulum_controllers library. Instantiating the MPCs, the QP solver, the filters and the
// plant at the pendulum's sizes costs GCC minutes; the demo, the fuzzy study, the tests and the
// benchmarks that include controllers.hpp link this one object instead of each repeating it.
#include <pendulum/controllers.hpp>

#include <limits>

namespace pendulum {

namespace {

[[nodiscard]] ampc::Matrix<4, 4> state_process_noise(const EstimatorTuning& t) {
  return ampc::Vector<4>(t.position_variance, t.position_variance, t.rate_variance, t.rate_variance)
      .asDiagonal();
}

[[nodiscard]] ampc::Matrix<2, 2> measurement_noise(const EstimatorTuning& t) {
  return t.measurement_variance * ampc::Matrix<2, 2>::Identity();
}

/// Random-walk covariance of θ₁…θ₆ per sample.
[[nodiscard]] ampc::Matrix<6, 6> parameter_process_noise(const EstimatorTuning& t) {
  return ampc::Vector<6>(t.theta_a_variance, t.theta_a_variance, t.theta_a_variance,
                         t.theta_a_variance, t.theta_b_variance, t.theta_b_variance)
      .asDiagonal();
}

/// Initial covariance of the states other than θ (x, or [x; d]): ten samples of their random
/// walk plus a floor.
template <int N>
[[nodiscard]] ampc::Matrix<N, N> initial_state_covariance(const ampc::Matrix<N, N>& q) {
  return 10 * q + 1e-8 * ampc::Matrix<N, N>::Identity();
}

/// Configures @p filter on [s; θ] (s = x or [x; d], process noise @p q_s) and resets it to zero
/// with the tuning's initial variances.
template <int Ns, typename Filter>
[[nodiscard]] bool configure_parameter_filter(Filter& filter, const ampc::Matrix<Ns, Ns>& q_s,
                                              const EstimatorTuning& t) {
  const ampc::Matrix<Ns + 6, Ns + 6> p0 = ampc::augmented_covariance(
      initial_state_covariance<Ns>(q_s),
      ampc::Matrix<6, 6>(t.theta_initial_variance * ampc::Matrix<6, 6>::Identity()));
  return ampc::succeeded(filter.configure(
             ampc::augmented_covariance(q_s, parameter_process_noise(t)), measurement_noise(t))) &&
         ampc::succeeded(filter.reset(ampc::Vector<Ns + 6>::Zero(), p0));
}

/// The UKF step followed by the projection of its estimate onto the parameter constraints; the
/// decision's estimator status is the first failure (a failed call changes nothing).
template <typename Filter, typename Projection>
void estimate_parameters(Filter& filter, Projection& projection, bool constrained, const Vector2& y,
                         const Vector2& u_prev, ControlDecision& decision) noexcept {
  decision.estimator_status = filter.step(y, u_prev);
  if (!constrained || !decision.estimator_ok()) return;
  const ampc::EstimationStatus projected = projection.project(filter.state(), filter.covariance());
  if (projected != ampc::EstimationStatus::Success) {
    decision.estimator_status = projected;
  } else if (projection.active_rows() > 0) {
    decision.estimator_status = filter.set_state(projection.projected());
  }
}

/// Fills the common part of a decision from an MPC step's result.
template <typename Result>
void report(const Result& result, ControlDecision& decision) noexcept {
  decision.u = result.u;
  decision.qp_iterations = result.iterations;
  decision.mpc_status = result.status;
  decision.qp_status = result.qp_status;
  decision.model_rejected = result.model_check != ampc::ModelCheck::Accepted;
}

}  // namespace

ParameterConstraints parameter_constraints(const ParameterModel& model,
                                           const EstimatorTuning& tuning) {
  // The x axis swings on the canonical states (z₁ˣ, z₂ˣ) = (0, 2), the y axis on (1, 3).
  const auto x_axis = ampc::jury_triangle(model, 0, 2, tuning.stability_radius);
  const auto y_axis = ampc::jury_triangle(model, 1, 3, tuning.stability_radius);
  const double floor = 1.0 - tuning.min_input_gain;
  const auto gains = ampc::stack(ampc::lower_bound<6>(4, -floor * model.nominal().B(2, 0)),
                                 ampc::lower_bound<6>(5, -floor * model.nominal().B(3, 1)));
  ParameterConstraints set = ampc::stack(ampc::stack(x_axis.rows, y_axis.rows), gains);
  // θ enters each block in its acceleration row only, so the triangles are exact polytopes.
  if (!x_axis.affine || !y_axis.affine) set.h.setConstant(-1.0);  // configure rejects −∞ only
  return set;
}

NominalController::NominalController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                                     const ControllerSettings& settings) {
  const EstimatorTuning& t = settings.estimator;
  ok_ = ampc::succeeded(filter_.configure(model, state_process_noise(t), measurement_noise(t))) &&
        ampc::succeeded(filter_.reset(ampc::Vector<4>::Zero(),
                                      initial_state_covariance<4>(state_process_noise(t)))) &&
        mpc_.configure(model, settings.mpc) == ampc::MpcStatus::Success;
}

void NominalController::step(const Vector2& y, const ReferencePreview& preview,
                             ControlDecision& decision) noexcept {
  // y was measured with the carts at the previous set-point, which was applied since the last
  // sample: it is both the filter's input and its feedthrough input.
  decision.estimator_status = filter_.step(y, mpc_.last_input());
  const auto& answer = mpc_.step(filter_.state(), preview);
  report(answer, decision);
}

AdaptiveController::AdaptiveController(const ampc::DiscreteStateSpace<4, 2, 2>& model,
                                       const ControllerSettings& settings)
    : augmented_(ampc::make_acceleration_parameter_model(model)),
      leakage_ok_(augmented_.set_parameter_leakage(settings.estimator.theta_leakage)),
      filter_(augmented_.process(), augmented_.measurement()),
      constrained_(settings.estimator.constrain_parameters) {
  const EstimatorTuning& t = settings.estimator;
  ok_ = leakage_ok_ && configure_parameter_filter<4>(filter_, state_process_noise(t), t) &&
        ampc::succeeded(
            projection_.configure(ampc::on_parameters<4>(parameter_constraints(augmented_, t)))) &&
        mpc_.configure(model, settings.mpc) == ampc::MpcStatus::Success;
}

void AdaptiveController::step(const Vector2& y, const ReferencePreview& preview,
                              ControlDecision& decision) noexcept {
  estimate_parameters(filter_, projection_, constrained_, y, mpc_.last_input(), decision);
  const ampc::Vector<6> theta = Augmented::parameters(filter_.state());
  const auto& answer = mpc_.step(augmented_.A(theta), augmented_.B(theta),
                                 Augmented::state(filter_.state()), preview);
  report(answer, decision);
  decision.has_parameters = true;
  decision.parameters = theta;
}

DisturbanceRejectionController::DisturbanceRejectionController(
    const ampc::DiscreteStateSpace<4, 2, 2>& model, const ControllerSettings& settings) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<4, 2> E = model.B;
  const auto augmented = ampc::augment_with_disturbance(model, E);
  const ampc::Matrix<6, 6> q = ampc::augmented_covariance(
      state_process_noise(t),
      ampc::Matrix<2, 2>(t.disturbance_variance * ampc::Matrix<2, 2>::Identity()));
  const ampc::Matrix<6, 6> p0 = initial_state_covariance<6>(q);
  ok_ = ampc::check_disturbance_observability(model, E).observable() &&
        ampc::succeeded(filter_.configure(augmented, q, measurement_noise(t))) &&
        ampc::succeeded(filter_.reset(ampc::Vector<6>::Zero(), p0)) &&
        mpc_.configure(model, E, settings.mpc) == ampc::MpcStatus::Success;
}

void DisturbanceRejectionController::step(const Vector2& y, const ReferencePreview& preview,
                                          ControlDecision& decision) noexcept {
  decision.estimator_status = filter_.step(y, mpc_.last_input());
  const Vector2 d = filter_.state().tail<2>();
  const auto& answer = mpc_.step(filter_.state().head<4>(), d, preview);
  report(answer, decision);
  decision.has_disturbance = true;
  decision.disturbance = d;
}

namespace {

/// The joint model [x; d; θ] of adaptive-dr: eq. 10's parameters with the leakage of the tuning
/// (left at 0 when invalid; the constructor checks it) and the input disturbance E = B.
[[nodiscard]] ampc::ParameterAugmentedModel<6, 2, 2, 6> joint_model(
    const ampc::DiscreteStateSpace<4, 2, 2>& model, const EstimatorTuning& t) {
  ParameterModel parameters = ampc::make_acceleration_parameter_model(model);
  static_cast<void>(parameters.set_parameter_leakage(t.theta_leakage));
  return ampc::with_disturbance(parameters, ampc::Matrix<4, 2>(model.B));
}

}  // namespace

AdaptiveDisturbanceRejectionController::AdaptiveDisturbanceRejectionController(
    const ampc::DiscreteStateSpace<4, 2, 2>& model, const ControllerSettings& settings)
    : joint_(joint_model(model, settings.estimator)),
      filter_(joint_.process(), joint_.measurement()),
      constrained_(settings.estimator.constrain_parameters) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<6, 6> q_s = ampc::augmented_covariance(
      state_process_noise(t),
      ampc::Matrix<2, 2>(t.joint_disturbance_variance * ampc::Matrix<2, 2>::Identity()));
  const ParameterModel parameters = ampc::make_acceleration_parameter_model(model);
  ok_ = joint_.parameter_leakage() == t.theta_leakage &&
        ampc::check_disturbance_observability(model, ampc::Matrix<4, 2>(model.B)).observable() &&
        configure_parameter_filter<6>(filter_, q_s, t) &&
        ampc::succeeded(
            projection_.configure(ampc::on_parameters<6>(parameter_constraints(parameters, t)))) &&
        mpc_.configure(model, model.B, settings.mpc) == ampc::MpcStatus::Success;
}

void AdaptiveDisturbanceRejectionController::step(const Vector2& y, const ReferencePreview& preview,
                                                  ControlDecision& decision) noexcept {
  estimate_parameters(filter_, projection_, constrained_, y, mpc_.last_input(), decision);
  const ampc::Vector<12>& xe = filter_.state();
  const ampc::Vector<6> theta = Joint::parameters(xe);
  const Vector2 d = xe.segment<2>(4);
  const auto& answer = mpc_.step(joint_.A(theta).topLeftCorner<4, 4>(),
                                 joint_.B(theta).topRows<4>(), xe.head<4>(), d, preview);
  report(answer, decision);
  decision.has_parameters = true;
  decision.parameters = theta;
  decision.has_disturbance = true;
  decision.disturbance = d;
}

double linear_loop_radius(ControllerKind kind, const ControllerSettings& settings,
                          const Parameters& plant) {
  constexpr double failed = std::numeric_limits<double>::quiet_NaN();
  const auto model = make_prediction_model(settings.model_parameters, outer_sample_time);
  const auto truth = make_prediction_model(plant, outer_sample_time);
  if (!model || !truth) return failed;
  const auto& nominal = model.value.discrete;
  const EstimatorTuning& t = settings.estimator;
  const auto radius = [&](const auto& mpc, auto& kf) {
    if (!ampc::succeeded(kf.use_steady_state_gain(1000))) return failed;
    const auto loop =
        ampc::closed_loop_matrix(ampc::closed_loop_plant(truth.value.discrete),
                                 ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()),
                                 ampc::unconstrained_gain(mpc));
    return loop ? loop.spectral_radius : failed;
  };
  if (kind == ControllerKind::Mpc || kind == ControllerKind::Adaptive) {
    const auto mpc = std::make_unique<NominalMpc>();
    ampc::KalmanFilter<4, 2, 2> kf;
    if (mpc->configure(nominal, settings.mpc) != ampc::MpcStatus::Success ||
        !ampc::succeeded(kf.configure(nominal, state_process_noise(t), measurement_noise(t)))) {
      return failed;
    }
    return radius(*mpc, kf);
  }
  const double qd = kind == ControllerKind::DisturbanceRejection ? t.disturbance_variance
                                                                 : t.joint_disturbance_variance;
  const ampc::Matrix<4, 2> E = nominal.B;
  const auto mpc = std::make_unique<OffsetFreeMpc>();
  ampc::KalmanFilter<6, 2, 2> kf;
  const ampc::Matrix<6, 6> q = ampc::augmented_covariance(
      state_process_noise(t), ampc::Matrix<2, 2>(qd * ampc::Matrix<2, 2>::Identity()));
  if (mpc->configure(nominal, E, settings.mpc) != ampc::MpcStatus::Success ||
      !ampc::succeeded(
          kf.configure(ampc::augment_with_disturbance(nominal, E), q, measurement_noise(t)))) {
    return failed;
  }
  return radius(*mpc, kf);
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
