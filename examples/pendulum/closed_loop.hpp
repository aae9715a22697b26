#pragma once
// The closed loop of Fig. 4 in simulation: the nonlinear plant (Boost.Odeint), encoders, the
// 1 kHz cart-position PD loop, and an outer controller at Δt = 10 ms whose inputs are the cart
// set-points u = [x_c, y_c]. One call runs one scenario with one controller and returns the
// time series and its summary; it has no global state, so independent runs may execute in
// parallel threads (the fuzzy study does).

#include <ampc/monitor/cycle_monitor.hpp>
#include <ampc/monitor/running_statistics.hpp>
#include <ampc/sim/sim.hpp>

#include <pendulum/cascade.hpp>
#include <pendulum/model.hpp>
#include <pendulum/outer_controllers.hpp>
#include <pendulum/scenarios.hpp>
#include <pendulum/sensors.hpp>

#include <chrono>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <vector>

namespace pendulum {

/// Inner-loop ticks per outer sample (1 kHz / 100 Hz).
inline constexpr int inner_ticks = 10;

/// The encoders of the runs: quantization plus white noise of 5 µm (carts) and 0.2 mrad
/// (angles), about twice the quantization's own standard deviation.
[[nodiscard]] inline EncoderSpec noisy_encoders() {
  EncoderSpec spec;
  spec.cart_noise = 5e-6;
  spec.angle_noise = 2e-4;
  return spec;
}

/// Everything a closed-loop run needs.
struct RunConfig {
  Scenario scenario = Scenario::Circle;
  ScenarioSettings settings{};
  /// The simulated plant. Its `added_mass.mass` is overwritten by `settings.added_mass`.
  Parameters plant{};
  EncoderSpec encoders = noisy_encoders();  ///< quantization and noise of the readings
  InnerLoopDesign inner_loop{};
  std::uint64_t seed = 1;                       ///< encoder noise seed
  bool record = true;                           ///< keep the time series (off: summary only)
  ampc::sim::IntegratorOptions<> integrator{};  ///< plant integration tolerances
};

/// One outer sample of a run (the CSV row).
struct Sample {
  double t = 0;
  Vector2 reference = Vector2::Zero();          ///< r_d
  Vector2 measurement = Vector2::Zero();        ///< y given to the controller (from the encoders)
  Vector3 sphere = Vector3::Zero();             ///< r (true)
  ampc::Vector<4> q = ampc::Vector<4>::Zero();  ///< x_c, y_c, α, β (true)
  Vector2 u = Vector2::Zero();                  ///< set-points
  double tracking_error = 0;                    ///< e_r = ‖r_d − r‖² (horizontal)
  ControlDecision decision{};
  double cycle_us = 0;  ///< controller time of this sample
};

/// The comparison-table numbers of a run.
struct RunSummary {
  double rms_tracking_error = 0;  ///< RMS of e_r (m²)
  double max_tracking_error = 0;  ///< max of e_r (m²)
  double max_deflection = 0;   ///< max ‖[r_x, r_y]‖: sphere distance from its rest position (m)
  double max_cart_travel = 0;  ///< max ‖[x_c, y_c]‖ (m)
  double cycle_mean_us = 0;    ///< controller time per sample: mean (µs)
  double cycle_p99_us = 0;     ///< 99th percentile (µs, 1 µs histogram bins)
  double cycle_max_us = 0;     ///< maximum (µs)
  int deadline_misses = 0;     ///< samples whose controller time exceeded the sample time Δt
  int max_qp_iterations = 0;   ///< largest QP iteration count
  int unsolved_cycles = 0;     ///< samples whose MPC step did not succeed
  int rejected_models = 0;     ///< samples whose adapted model the MPC rejected (used the last)
  int estimator_failures = 0;  ///< samples whose estimator step or projection failed
  int samples = 0;             ///< outer samples simulated
  ampc::sim::SimStatus plant_status = ampc::sim::SimStatus::Success;  ///< integration outcome
};

/// Time series and summary of one run.
struct RunResult {
  RunSummary summary{};
  std::vector<Sample> samples;  ///< empty unless RunConfig::record
};

/// RMS of the recorded e_r over the samples at t ≥ @p from (m²); 0 when there are none (e.g.
/// a run without `RunConfig::record`). The summary's `rms_tracking_error` is the whole run's.
[[nodiscard]] inline double rms_tracking_error_after(const RunResult& run, double from) {
  ampc::RunningStatistics<> window;
  for (const Sample& s : run.samples) {
    if (s.t >= from) window.add(s.tracking_error);
  }
  return window.rms();
}

/// The simulated plant of `simulate<Dof>`: the model of model.hpp under a zero-order hold.
template <int Dof>
using ClosedLoopPlant = ampc::sim::ZohPlant<2 * Dof, 2, Dynamics<Dof, SpherePulse>>;

/// Scenario events between samples: none.
struct NoEvents {
  template <int Dof>
  void operator()(double /*t*/, ClosedLoopPlant<Dof>& /*plant*/) noexcept {}
};

/// Runs @p config's scenario with @p controller on the plant with Dof = 4 (pendulum) or 7
/// (added mass). The plant starts at rest in the lower equilibrium, the set-point at 0. A
/// controller in another scalar than double (float) gets y and the preview rounded to it; its
/// decision is recorded in double.
/// @param events called as `events.template operator()<Dof>(t, plant)` at every sample
///               time t before the measurement, to change the plant (disturbance schedules,
///               attaching the mass); see tests/pendulum/soak.cpp
template <int Dof, OuterLoopController Controller, typename Events = NoEvents>
[[nodiscard]] RunResult simulate(const RunConfig& config, Controller& controller,
                                 Events&& events = {}) {
  Parameters plant_parameters = config.plant;
  plant_parameters.added_mass.mass = config.settings.added_mass;
  const SphereReference reference = scenario_reference(config.scenario, config.settings);
  ClosedLoopPlant<Dof> plant(
      Dynamics<Dof, SpherePulse>(plant_parameters,
                                 scenario_force(config.scenario, config.settings)),
      equilibrium_state<Dof>(plant_parameters), 0.0, config.integrator);
  Encoders encoders(config.encoders, config.seed);
  CartPositionLoop inner;
  RunResult result;
  if (inner.configure(plant_parameters, config.inner_loop) != ampc::PidStatus::Success) {
    result.summary.plant_status = ampc::sim::SimStatus::InvalidOptions;
    return result;
  }
  const int steps = static_cast<int>(std::lround(config.settings.duration / outer_sample_time));
  if (config.record) result.samples.reserve(static_cast<std::size_t>(steps));

  ampc::RunningStatistics<> error_stats;
  ampc::CycleMonitor<5000> cycles(std::chrono::duration<double>(outer_sample_time),
                                  std::chrono::duration<double>(5e-3));
  RunSummary& summary = result.summary;
  using Scalar = typename controller_scalar<Controller>::type;
  ReferencePreview preview;
  ControlDecision decision;
  [[maybe_unused]] BasicReferencePreview<Scalar> preview_s;
  [[maybe_unused]] BasicControlDecision<Scalar> decision_s;
  for (int k = 0; k < steps; ++k) {
    const double t = k * outer_sample_time;
    events.template operator()<Dof>(t, plant);
    const ampc::Vector<4> q = plant.state().template head<4>();
    const Vector2 y = measured_sphere_position(plant_parameters, encoders.read(q));
    for (int i = 0; i < prediction_horizon; ++i) {
      preview.segment<2>(2 * i) = reference(t + i * outer_sample_time);
    }
    std::chrono::duration<double> elapsed{};
    if constexpr (std::same_as<Scalar, double>) {
      const auto start = std::chrono::steady_clock::now();
      controller.step(y, preview, decision);
      elapsed = std::chrono::steady_clock::now() - start;
    } else {
      const ampc::Vector<2, Scalar> y_s = y.template cast<Scalar>();
      preview_s = preview.template cast<Scalar>();
      const auto start = std::chrono::steady_clock::now();
      controller.step(y_s, preview_s, decision_s);
      elapsed = std::chrono::steady_clock::now() - start;
      decision = decision_s.template cast<double>();
    }
    cycles.record(elapsed, decision.solved());

    const Vector3 sphere = sphere_position(plant_parameters, q);
    const Vector2 r_d = preview.head<2>();
    const double e_r = (r_d - sphere.head<2>()).squaredNorm();
    error_stats.add(e_r);
    summary.max_deflection = std::max(summary.max_deflection, sphere.head<2>().norm());
    summary.max_cart_travel = std::max(summary.max_cart_travel, q.head<2>().norm());
    summary.max_qp_iterations = std::max(summary.max_qp_iterations, decision.qp_iterations);
    if (!decision.solved()) ++summary.unsolved_cycles;
    if (decision.model_rejected) ++summary.rejected_models;
    if (!decision.estimator_ok()) ++summary.estimator_failures;
    if (config.record) {
      result.samples.push_back(
          Sample{t, r_d, y, sphere, q, decision.u, e_r, decision, elapsed.count() * 1e6});
    }
    ++summary.samples;

    for (int tick = 0; tick < inner_ticks; ++tick) {
      const ampc::Vector<4> reading = encoders.read(plant.state().template head<4>());
      Vector2 torque;
      (void)inner.update(decision.u, reading.head<2>(), torque);
      const ampc::sim::SimStatus status = plant.advance(torque, outer_sample_time / inner_ticks);
      if (status != ampc::sim::SimStatus::Success) {
        summary.plant_status = status;
        break;
      }
    }
    if (summary.plant_status != ampc::sim::SimStatus::Success) break;
  }
  summary.rms_tracking_error = error_stats.rms();
  summary.max_tracking_error = error_stats.max();
  summary.cycle_mean_us = cycles.mean() * 1e6;
  summary.cycle_p99_us = cycles.p99() * 1e6;
  summary.cycle_max_us = cycles.max() * 1e6;
  summary.deadline_misses = static_cast<int>(cycles.deadline_misses());
  return result;
}

}  // namespace pendulum
