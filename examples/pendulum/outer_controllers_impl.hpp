#pragma once
// The member definitions of outer_controllers.hpp. Only the translation units that instantiate
// the controllers for one scalar include this (controllers.cpp, controllers_float.cpp, the
// firmware): instantiating the MPCs and filters at the pendulum's sizes costs GCC minutes.

#include <pendulum/outer_controllers.hpp>

namespace pendulum {

namespace detail {

/// The design values of the tuning (double) in the controller's scalar.
template <typename Scalar>
[[nodiscard]] BasicMpcTuning<Scalar> cast_tuning(const MpcTuning& t) {
  BasicMpcTuning<Scalar> s;
  s.Q = t.Q.cast<Scalar>();
  s.R = t.R.cast<Scalar>();
  s.input_limits.u_min = t.input_limits.u_min.cast<Scalar>();
  s.input_limits.u_max = t.input_limits.u_max.cast<Scalar>();
  s.input_limits.du_min = t.input_limits.du_min.cast<Scalar>();
  s.input_limits.du_max = t.input_limits.du_max.cast<Scalar>();
  s.window = t.window;
  return s;
}

template <typename Scalar>
[[nodiscard]] ampc::Matrix<4, 4, Scalar> state_process_noise(const EstimatorTuning& t) {
  return ampc::Vector<4>(t.position_variance, t.position_variance, t.rate_variance, t.rate_variance)
      .cast<Scalar>()
      .asDiagonal();
}

template <typename Scalar>
[[nodiscard]] ampc::Matrix<2, 2, Scalar> measurement_noise(const EstimatorTuning& t) {
  return Scalar(t.measurement_variance) * ampc::Matrix<2, 2, Scalar>::Identity();
}

/// Random-walk covariance of θ₁…θ₆ per sample.
template <typename Scalar>
[[nodiscard]] ampc::Matrix<6, 6, Scalar> parameter_process_noise(const EstimatorTuning& t) {
  return ampc::Vector<6>(t.theta_a_variance, t.theta_a_variance, t.theta_a_variance,
                         t.theta_a_variance, t.theta_b_variance, t.theta_b_variance)
      .cast<Scalar>()
      .asDiagonal();
}

/// Random-walk covariance of a two-dimensional disturbance with variance @p q per sample.
template <typename Scalar>
[[nodiscard]] ampc::Matrix<2, 2, Scalar> disturbance_noise(double q) {
  return Scalar(q) * ampc::Matrix<2, 2, Scalar>::Identity();
}

/// Initial covariance of the states other than θ (x, or [x; d]): ten samples of their random
/// walk plus a floor.
template <int N, typename Scalar>
[[nodiscard]] ampc::Matrix<N, N, Scalar> initial_state_covariance(
    const ampc::Matrix<N, N, Scalar>& q) {
  return Scalar(10) * q + Scalar(1e-8) * ampc::Matrix<N, N, Scalar>::Identity();
}

/// Configures @p filter on [s; θ] (s = x or [x; d], process noise @p q_s) and resets it to zero
/// with the tuning's initial variances.
template <int Ns, typename Scalar, typename Filter>
[[nodiscard]] bool configure_parameter_filter(Filter& filter,
                                              const ampc::Matrix<Ns, Ns, Scalar>& q_s,
                                              const EstimatorTuning& t) {
  using Theta = ampc::Matrix<6, 6, Scalar>;
  const ampc::Matrix<Ns + 6, Ns + 6, Scalar> p0 =
      ampc::augmented_covariance(initial_state_covariance<Ns>(q_s),
                                 Theta(Scalar(t.theta_initial_variance) * Theta::Identity()));
  return ampc::succeeded(
             filter.configure(ampc::augmented_covariance(q_s, parameter_process_noise<Scalar>(t)),
                              measurement_noise<Scalar>(t))) &&
         ampc::succeeded(filter.reset(ampc::Vector<Ns + 6, Scalar>::Zero(), p0));
}

/// The UKF step followed by the projection of its estimate onto the parameter constraints; the
/// decision's estimator status is the first failure (a failed call changes nothing).
template <typename Filter, typename Projection, typename Scalar>
void estimate_parameters(Filter& filter, Projection& projection, bool constrained,
                         const ampc::Vector<2, Scalar>& y, const ampc::Vector<2, Scalar>& u_prev,
                         BasicControlDecision<Scalar>& decision) noexcept {
  decision.estimator_status =
      filter.step(ampc::flush_subnormals(y), ampc::flush_subnormals(u_prev));
  if (!constrained || !decision.estimator_ok()) return;
  const ampc::EstimationStatus projected = projection.project(filter.state(), filter.covariance());
  if (projected != ampc::EstimationStatus::Success) {
    decision.estimator_status = projected;
  } else if (projection.active_rows() > 0) {
    decision.estimator_status = filter.set_state(ampc::flush_subnormals(projection.projected()));
  }
}

/// Fills the common part of a decision from an MPC step's result.
template <typename Result, typename Scalar>
void report(const Result& result, BasicControlDecision<Scalar>& decision) noexcept {
  decision.u = result.u;
  decision.qp_iterations = result.iterations;
  decision.mpc_status = result.status;
  decision.qp_status = result.qp_status;
  decision.model_rejected = result.model_check != ampc::ModelCheck::Accepted;
}

/// The joint model [x; d; θ] of adaptive-dr: eq. 10's parameters with the leakage of the tuning
/// (left at 0 when invalid; the constructor checks it) and the input disturbance E = B.
template <typename Scalar>
[[nodiscard]] ampc::ParameterAugmentedModel<6, 2, 2, 6, Scalar> joint_model(
    const DiscreteModel<Scalar>& model, const EstimatorTuning& t) {
  BasicParameterModel<Scalar> parameters = ampc::make_acceleration_parameter_model(model);
  static_cast<void>(parameters.set_parameter_leakage(Scalar(t.theta_leakage)));
  return ampc::with_disturbance(parameters, ampc::Matrix<4, 2, Scalar>(model.B));
}

}  // namespace detail

template <typename Scalar>
BasicParameterConstraints<Scalar> parameter_constraints(const BasicParameterModel<Scalar>& model,
                                                        const EstimatorTuning& tuning) {
  // The x axis swings on the canonical states (z₁ˣ, z₂ˣ) = (0, 2), the y axis on (1, 3).
  const Scalar radius = Scalar(tuning.stability_radius);
  const auto x_axis = ampc::jury_triangle(model, 0, 2, radius);
  const auto y_axis = ampc::jury_triangle(model, 1, 3, radius);
  const Scalar floor = Scalar(1.0 - tuning.min_input_gain);
  const auto gains = ampc::stack(ampc::lower_bound<6>(4, -floor * model.nominal().B(2, 0)),
                                 ampc::lower_bound<6>(5, -floor * model.nominal().B(3, 1)));
  BasicParameterConstraints<Scalar> set = ampc::stack(ampc::stack(x_axis.rows, y_axis.rows), gains);
  // θ enters each block in its acceleration row only, so the triangles are exact polytopes.
  if (!x_axis.affine || !y_axis.affine) set.h.setConstant(Scalar(-1));  // configure rejects −∞
  return set;
}

template <typename Scalar>
BasicNominalController<Scalar>::BasicNominalController(const DiscreteModel<Scalar>& model,
                                                       const ControllerSettings& settings) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<4, 4, Scalar> q = detail::state_process_noise<Scalar>(t);
  ok_ =
      ampc::succeeded(filter_.configure(model, q, detail::measurement_noise<Scalar>(t))) &&
      ampc::succeeded(
          filter_.reset(ampc::Vector<4, Scalar>::Zero(), detail::initial_state_covariance<4>(q))) &&
      mpc_.configure(model, detail::cast_tuning<Scalar>(settings.mpc)) == ampc::MpcStatus::Success;
}

template <typename Scalar>
void BasicNominalController<Scalar>::step(const ampc::Vector<2, Scalar>& y,
                                          const BasicReferencePreview<Scalar>& preview,
                                          BasicControlDecision<Scalar>& decision) noexcept {
  // y was measured with the carts at the previous set-point, which was applied since the last
  // sample: it is both the filter's input and its feedthrough input.
  decision.estimator_status =
      filter_.step(ampc::flush_subnormals(y), ampc::flush_subnormals(mpc_.last_input()));
  const auto& answer = mpc_.step(filter_.state(), preview);
  detail::report(answer, decision);
}

template <typename Scalar>
BasicAdaptiveController<Scalar>::BasicAdaptiveController(const DiscreteModel<Scalar>& model,
                                                         const ControllerSettings& settings)
    : augmented_(ampc::make_acceleration_parameter_model(model)),
      leakage_ok_(augmented_.set_parameter_leakage(Scalar(settings.estimator.theta_leakage))),
      filter_(augmented_.process(), augmented_.measurement()),
      constrained_(settings.estimator.constrain_parameters) {
  const EstimatorTuning& t = settings.estimator;
  ok_ =
      leakage_ok_ &&
      detail::configure_parameter_filter<4>(filter_, detail::state_process_noise<Scalar>(t), t) &&
      ampc::succeeded(
          projection_.configure(ampc::on_parameters<4>(parameter_constraints(augmented_, t)))) &&
      mpc_.configure(model, detail::cast_tuning<Scalar>(settings.mpc)) == ampc::MpcStatus::Success;
}

template <typename Scalar>
void BasicAdaptiveController<Scalar>::step(const ampc::Vector<2, Scalar>& y,
                                           const BasicReferencePreview<Scalar>& preview,
                                           BasicControlDecision<Scalar>& decision) noexcept {
  detail::estimate_parameters(filter_, projection_, constrained_, y, mpc_.last_input(), decision);
  const ampc::Vector<6, Scalar> theta = Augmented::parameters(filter_.state());
  const auto& answer = mpc_.step(augmented_.A(theta), augmented_.B(theta),
                                 Augmented::state(filter_.state()), preview);
  detail::report(answer, decision);
  decision.has_parameters = true;
  decision.parameters = theta;
}

template <typename Scalar>
BasicDisturbanceRejectionController<Scalar>::BasicDisturbanceRejectionController(
    const DiscreteModel<Scalar>& model, const ControllerSettings& settings) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<4, 2, Scalar> E = model.B;
  const auto augmented = ampc::augment_with_disturbance(model, E);
  const ampc::Matrix<6, 6, Scalar> q =
      ampc::augmented_covariance(detail::state_process_noise<Scalar>(t),
                                 detail::disturbance_noise<Scalar>(t.disturbance_variance));
  const ampc::Matrix<6, 6, Scalar> p0 = detail::initial_state_covariance<6>(q);
  ok_ = ampc::check_disturbance_observability(model, E).observable() &&
        ampc::succeeded(filter_.configure(augmented, q, detail::measurement_noise<Scalar>(t))) &&
        ampc::succeeded(filter_.reset(ampc::Vector<6, Scalar>::Zero(), p0)) &&
        mpc_.configure(model, E, detail::cast_tuning<Scalar>(settings.mpc)) ==
            ampc::MpcStatus::Success;
}

template <typename Scalar>
void BasicDisturbanceRejectionController<Scalar>::step(
    const ampc::Vector<2, Scalar>& y, const BasicReferencePreview<Scalar>& preview,
    BasicControlDecision<Scalar>& decision) noexcept {
  decision.estimator_status =
      filter_.step(ampc::flush_subnormals(y), ampc::flush_subnormals(mpc_.last_input()));
  const ampc::Vector<2, Scalar> d = filter_.state().template tail<2>();
  const auto& answer = mpc_.step(filter_.state().template head<4>(), d, preview);
  detail::report(answer, decision);
  decision.has_disturbance = true;
  decision.disturbance = d;
}

template <typename Scalar>
BasicAdaptiveDisturbanceRejectionController<Scalar>::BasicAdaptiveDisturbanceRejectionController(
    const DiscreteModel<Scalar>& model, const ControllerSettings& settings)
    : joint_(detail::joint_model(model, settings.estimator)),
      filter_(joint_.process(), joint_.measurement()),
      constrained_(settings.estimator.constrain_parameters) {
  const EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<6, 6, Scalar> q_s =
      ampc::augmented_covariance(detail::state_process_noise<Scalar>(t),
                                 detail::disturbance_noise<Scalar>(t.joint_disturbance_variance));
  const BasicParameterModel<Scalar> parameters = ampc::make_acceleration_parameter_model(model);
  ok_ = joint_.parameter_leakage() == Scalar(t.theta_leakage) &&
        ampc::check_disturbance_observability(model, ampc::Matrix<4, 2, Scalar>(model.B))
            .observable() &&
        detail::configure_parameter_filter<6>(filter_, q_s, t) &&
        ampc::succeeded(
            projection_.configure(ampc::on_parameters<6>(parameter_constraints(parameters, t)))) &&
        mpc_.configure(model, model.B, detail::cast_tuning<Scalar>(settings.mpc)) ==
            ampc::MpcStatus::Success;
}

template <typename Scalar>
void BasicAdaptiveDisturbanceRejectionController<Scalar>::step(
    const ampc::Vector<2, Scalar>& y, const BasicReferencePreview<Scalar>& preview,
    BasicControlDecision<Scalar>& decision) noexcept {
  detail::estimate_parameters(filter_, projection_, constrained_, y, mpc_.last_input(), decision);
  const ampc::Vector<12, Scalar>& xe = filter_.state();
  const ampc::Vector<6, Scalar> theta = Joint::parameters(xe);
  const ampc::Vector<2, Scalar> d = xe.template segment<2>(4);
  const auto& answer =
      mpc_.step(joint_.A(theta).template topLeftCorner<4, 4>(),
                joint_.B(theta).template topRows<4>(), xe.template head<4>(), d, preview);
  detail::report(answer, decision);
  decision.has_parameters = true;
  decision.parameters = theta;
  decision.has_disturbance = true;
  decision.disturbance = d;
}

}  // namespace pendulum
