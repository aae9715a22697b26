// The double controllers (outer_controllers.hpp), linear_loop_radius and run_closed_loop:
// compiled once into the pendulum_controllers library. Instantiating the MPCs, the QP solver,
// the filters and the plant at the pendulum's sizes costs GCC minutes; the demo, the fuzzy
// study, the tests and the benchmarks that include controllers.hpp link this one object instead
// of each repeating it.
#include <pendulum/controllers.hpp>
#include <pendulum/outer_controllers_impl.hpp>

#include <limits>

namespace pendulum {

template BasicParameterConstraints<double> parameter_constraints(const BasicParameterModel<double>&,
                                                                 const EstimatorTuning&);
template class BasicNominalController<double>;
template class BasicAdaptiveController<double>;
template class BasicDisturbanceRejectionController<double>;
template class BasicAdaptiveDisturbanceRejectionController<double>;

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
        !ampc::succeeded(kf.configure(nominal, detail::state_process_noise<double>(t),
                                      detail::measurement_noise<double>(t)))) {
      return failed;
    }
    return radius(*mpc, kf);
  }
  const double qd = kind == ControllerKind::DisturbanceRejection ? t.disturbance_variance
                                                                 : t.joint_disturbance_variance;
  const ampc::Matrix<4, 2> E = nominal.B;
  const auto mpc = std::make_unique<OffsetFreeMpc>();
  ampc::KalmanFilter<6, 2, 2> kf;
  const ampc::Matrix<6, 6> q = ampc::augmented_covariance(detail::state_process_noise<double>(t),
                                                          detail::disturbance_noise<double>(qd));
  if (mpc->configure(nominal, E, settings.mpc) != ampc::MpcStatus::Success ||
      !ampc::succeeded(kf.configure(ampc::augment_with_disturbance(nominal, E), q,
                                    detail::measurement_noise<double>(t)))) {
    return failed;
  }
  return radius(*mpc, kf);
}

template RunResult run_closed_loop<double>(const RunConfig&, ControllerKind,
                                           const ControllerSettings&);

}  // namespace pendulum
