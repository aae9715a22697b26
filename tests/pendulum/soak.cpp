// Soak: each controller runs for minutes of simulated time on the nonlinear plant with noisy
// encoders, following the circle — mpc and adaptive with the added mass (7 DOF), dr without it:
// on the added-mass plant dr loses stability after ≈ 25 s (the last test case; see
// docs/pendulum.md). The default suite runs 120 s per controller (12,000 MPC steps); set
// AMPC_SOAK_SECONDS=3600 for the hour-long run (360,000 steps) of docs/robustness.md.
#include <pendulum/controllers.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

namespace {

double soak_seconds() {
  const char* env = std::getenv("AMPC_SOAK_SECONDS");
  if (env == nullptr) return 120.0;
  const double seconds = std::atof(env);
  return seconds > 0 ? seconds : 120.0;
}

// Controller outputs over a run: non-finite values, set-points beyond the travel limit, max |θ̂|.
struct OutputCheck {
  int non_finite = 0;
  int out_of_limits = 0;
  double theta_max = 0;
};

OutputCheck check_outputs(const pendulum::RunResult& run) {
  OutputCheck c;
  for (const pendulum::Sample& sample : run.samples) {
    if (!sample.u.allFinite() || !sample.decision.parameters.allFinite() ||
        !sample.decision.disturbance.allFinite()) {
      ++c.non_finite;
    }
    if ((sample.u.cwiseAbs().array() > pendulum::cart_travel_limit + 1e-12).any()) {
      ++c.out_of_limits;
    }
    c.theta_max = std::max(c.theta_max, sample.decision.parameters.cwiseAbs().maxCoeff());
  }
  return c;
}

}  // namespace

TEST_CASE("soak: minutes of closed loop stay finite, solved, bounded and in limits") {
  const double seconds = soak_seconds();
  for (const pendulum::ControllerKind kind : pendulum::all_controllers) {
    const std::string name = pendulum::to_string(kind);
    CAPTURE(name);
    pendulum::RunConfig config;
    config.scenario = kind == pendulum::ControllerKind::DisturbanceRejection
                          ? pendulum::Scenario::Circle
                          : pendulum::Scenario::AddedMass;
    config.settings.duration = seconds;
    config.seed = 7;
    const pendulum::RunResult run = pendulum::run_closed_loop(config, kind);
    const pendulum::RunSummary& s = run.summary;
    REQUIRE(s.plant_status == ampc::sim::SimStatus::Success);
    CHECK(s.samples == static_cast<int>(std::lround(seconds * 100)));
    CHECK(s.unsolved_cycles == 0);
    CHECK(std::isfinite(s.rms_tracking_error));
    const OutputCheck outputs = check_outputs(run);
    CHECK(outputs.non_finite == 0);
    CHECK(outputs.out_of_limits == 0);  // the set-points respect the cart travel limits
    CHECK(s.max_cart_travel < pendulum::cart_travel_limit * std::sqrt(2.0));
    // θ̂ stays bounded: eq. 10's entries perturb A and B entries of size ≤ 1.
    CHECK(outputs.theta_max < 0.5);
    // Tracking does not degrade over time: the last minute is no worse than twice the RMS.
    double late = 0;
    int late_count = 0;
    for (const pendulum::Sample& sample : run.samples) {
      if (sample.t >= seconds - 60) {
        late += sample.tracking_error * sample.tracking_error;
        ++late_count;
      }
    }
    REQUIRE(late_count > 0);
    CHECK(std::sqrt(late / late_count) <= 2 * s.rms_tracking_error + 1e-6);
    MESSAGE(name << ": " << s.samples << " steps, rms e_r " << 1e4 * s.rms_tracking_error
                 << " cm², max |θ̂| " << outputs.theta_max << ", cycle mean " << s.cycle_mean_us
                 << " µs, p99 " << s.cycle_p99_us << " µs, max " << s.cycle_max_us << " µs");
  }
}

TEST_CASE("soak: dr on the added-mass plant loses stability, its outputs stay finite and limited") {
  pendulum::RunConfig config;
  config.scenario = pendulum::Scenario::AddedMass;
  config.settings.duration = 60;
  config.seed = 7;
  const pendulum::RunResult run =
      pendulum::run_closed_loop(config, pendulum::ControllerKind::DisturbanceRejection);
  const pendulum::RunSummary& s = run.summary;
  double late = 0;
  int late_count = 0;
  for (const pendulum::Sample& sample : run.samples) {
    if (sample.t < 40) continue;
    late += sample.tracking_error * sample.tracking_error;
    ++late_count;
  }
  REQUIRE(late_count > 0);
  const double late_rms = std::sqrt(late / late_count);
  MESSAGE("dr, added mass: plant " << std::string(ampc::sim::to_string(s.plant_status)) << " after "
                                   << s.samples << " samples, rms e_r over 40..60 s "
                                   << 1e4 * late_rms << " cm², max cart " << s.max_cart_travel);
  // The swing of the mass grows into a limit cycle held by the travel limits (documented in
  // docs/pendulum.md, not hidden): two orders of magnitude above mpc's 0.33 cm² on this plant...
  REQUIRE(s.plant_status == ampc::sim::SimStatus::Success);
  CHECK(s.samples == 6000);
  CHECK(1e4 * late_rms > 30.0);
  // ...while the controller's outputs stay finite, solved and within the travel limits.
  const OutputCheck outputs = check_outputs(run);
  CHECK(outputs.non_finite == 0);
  CHECK(outputs.out_of_limits == 0);
  CHECK(s.unsolved_cycles == 0);
}
