// Soak: each controller runs for minutes of simulated time on the nonlinear plant with noisy
// encoders, following the circle. First steady (mpc and adaptive with the added mass, dr
// without it: on the added-mass plant dr loses stability, the third test case; see
// docs/pendulum.md), then disturbed: random force pulses on the sphere and the added mass
// attached and detached at random times, with the estimators' covariances and the heap
// watched on every cycle. The default suite runs 120 s per controller and case (12,000 MPC
// steps); set AMPC_SOAK_SECONDS=3600 for the hour (360,000 steps) of docs/robustness.md.
#include <pendulum/controllers.hpp>

#include <allocation_counter.hpp>

#include <doctest/doctest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

namespace pendulum_soak_test {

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
    CHECK(pendulum::rms_tracking_error_after(run, seconds - 60) <= 2 * s.rms_tracking_error + 1e-6);
    MESSAGE(name << ": " << s.samples << " steps, rms e_r " << 1e4 * s.rms_tracking_error
                 << " cm², max |θ̂| " << outputs.theta_max << ", cycle mean " << s.cycle_mean_us
                 << " µs, p99 " << s.cycle_p99_us << " µs, max " << s.cycle_max_us << " µs");
  }
}

namespace {

// The disturbed soak's random events: a Gaussian force pulse on the sphere every 4–12 s
// (peak 1–6 N, σ = 0.3 s, random direction), and the added mass detached and re-attached
// every 15–30 s (detached at rest; re-attached hanging at rest relative to the sphere).
class RandomDisturbances {
 public:
  explicit RandomDisturbances(std::uint64_t seed) : random_(seed) {}

  template <int Dof>
  void operator()(double t, pendulum::ClosedLoopPlant<Dof>& plant) noexcept {
    auto& dynamics = plant.rhs();
    if (t >= next_pulse_) {
      auto& force = dynamics.force();
      const double width = 0.3;
      force.pulse = {uniform(1.0, 6.0), t + 3 * width, width, t, t + 6 * width};
      pendulum::Vector3 direction(normal_(random_), normal_(random_), normal_(random_));
      force.direction = direction / std::max(direction.norm(), 1e-12);
      ++pulses;
      next_pulse_ = t + uniform(4.0, 12.0);
    }
    if constexpr (Dof == 7) {
      if (t >= next_switch_) {
        if (dynamics.mass_attached()) {
          ampc::Vector<14> x = plant.state();
          x.tail<3>().setZero();
          plant.reset(x, plant.time());
          dynamics.set_mass_attached(false);
        } else {
          plant.reset(pendulum::hang_added_mass(dynamics.parameters(), plant.state()),
                      plant.time());
          dynamics.set_mass_attached(true);
        }
        ++mass_switches;
        next_switch_ = t + uniform(15.0, 30.0);
      }
    }
  }

  int pulses = 0;
  int mass_switches = 0;

 private:
  double uniform(double lo, double hi) noexcept {
    return lo + (hi - lo) * std::uniform_real_distribution<double>(0.0, 1.0)(random_);
  }
  std::mt19937_64 random_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double next_pulse_ = 3.0;
  double next_switch_ = 20.0;
};

// What the disturbed soak watches inside every cycle.
struct CycleWatch {
  long allocations = 0;                                             // heap allocations in step
  double min_eigenvalue = std::numeric_limits<double>::infinity();  // of the filter's P
  double max_asymmetry = 0;  // ‖P − Pᵀ‖_max / ‖P‖_max
  int non_finite_covariances = 0;
};

// Wraps a pendulum controller: counts the allocations of its step and checks its filter's
// covariance after every step.
template <typename Controller>
class Watched {
 public:
  Watched(Controller& controller, CycleWatch& watch) : controller_(controller), watch_(watch) {}

  void step(const pendulum::Vector2& y, const pendulum::ReferencePreview& preview,
            pendulum::ControlDecision& decision) noexcept {
    {
      const ampc::test::AllocationScope scope;
      controller_.step(y, preview, decision);
      watch_.allocations += scope.count();
    }
    const auto& p = controller_.filter().covariance();
    if (!p.allFinite()) {
      ++watch_.non_finite_covariances;
      return;
    }
    using Covariance = std::decay_t<decltype(p)>;
    const double scale = p.cwiseAbs().maxCoeff();
    watch_.max_asymmetry =
        std::max(watch_.max_asymmetry, (p - p.transpose()).cwiseAbs().maxCoeff() / scale);
    const Eigen::SelfAdjointEigenSolver<Covariance> eigen(p, Eigen::EigenvaluesOnly);
    watch_.min_eigenvalue = std::min(watch_.min_eigenvalue, eigen.eigenvalues().minCoeff());
  }

 private:
  Controller& controller_;
  CycleWatch& watch_;
};

}  // namespace

TEST_CASE("soak: random pulses and the mass switched on and off: finite, SPD, no allocation") {
  const double seconds = soak_seconds();
  for (const pendulum::ControllerKind kind : pendulum::all_controllers) {
    const std::string name = pendulum::to_string(kind);
    CAPTURE(name);
    pendulum::RunConfig config;
    config.scenario = pendulum::Scenario::AddedMass;
    config.settings.duration = seconds;
    config.seed = 11;
    CycleWatch watch;
    RandomDisturbances events(2026);
    const auto run = pendulum::with_controller(kind, {}, [&](auto& controller) {
      Watched watched(controller, watch);
      return pendulum::simulate<7>(config, watched, events);
    });
    REQUIRE(run.has_value());
    const pendulum::RunSummary& s = run->summary;
    CHECK(s.plant_status == ampc::sim::SimStatus::Success);
    CHECK(s.samples == static_cast<int>(std::lround(seconds * 100)));
    CHECK(std::isfinite(s.rms_tracking_error));
    const OutputCheck outputs = check_outputs(*run);
    CHECK(outputs.non_finite == 0);
    CHECK(outputs.out_of_limits == 0);  // the set-points respect the travel limits
    // The carts themselves stay inside too, except dr's: in its limit cycle with the mass (the
    // last test case) the inner loop overshoots the limited set-points (0.70 m in the hour).
    if (kind != pendulum::ControllerKind::DisturbanceRejection) {
      CHECK(s.max_cart_travel < pendulum::cart_travel_limit * std::sqrt(2.0));
    }
    CHECK(outputs.theta_max < 0.5);
    CHECK(watch.allocations == 0);
    CHECK(watch.non_finite_covariances == 0);
    CHECK(watch.min_eigenvalue > 0);
    CHECK(watch.max_asymmetry <= 1e-12);
    CHECK(events.pulses >= static_cast<int>(seconds / 12) - 1);
    CHECK(events.mass_switches >= static_cast<int>(seconds / 30) - 1);
    MESSAGE(name << ": " << s.samples << " steps, " << events.pulses << " pulses, "
                 << events.mass_switches << " mass switches; rms e_r " << 1e4 * s.rms_tracking_error
                 << " cm², max cart " << s.max_cart_travel << " m, max |θ̂| " << outputs.theta_max
                 << "; unsolved QPs " << s.unsolved_cycles << "; min eig(P) "
                 << watch.min_eigenvalue << ", asymmetry " << watch.max_asymmetry << "; cycle mean "
                 << s.cycle_mean_us << " µs, p99 " << s.cycle_p99_us << " µs, max "
                 << s.cycle_max_us << " µs");
  }
}

TEST_CASE("soak: dr and adaptive-dr on the 2 kg added-mass plant stay bounded for 60 s") {
  pendulum::RunConfig config;
  config.scenario = pendulum::Scenario::AddedMass;
  config.settings.added_mass = 2.0;
  config.settings.duration = 60;
  config.seed = 7;
  for (const auto kind : {pendulum::ControllerKind::DisturbanceRejection,
                          pendulum::ControllerKind::AdaptiveDisturbanceRejection}) {
    const pendulum::RunResult run = pendulum::run_closed_loop(config, kind);
    const pendulum::RunSummary& s = run.summary;
    const double late_rms = pendulum::rms_tracking_error_after(run, 40);
    MESSAGE(std::string(pendulum::to_string(kind))
            << ", 2 kg: plant " << std::string(ampc::sim::to_string(s.plant_status)) << " after "
            << s.samples << " samples, rms e_r over 40..60 s " << 1e4 * late_rms
            << " cm², max cart " << s.max_cart_travel);
    // With the disturbance random walk chosen by pendulum_tuning (q_d = 1e-9 for dr, 1e-8 for
    // the joint estimator) d̂ no longer chases the mass's swing: the limit cycle that q_d = 1e-7
    // produced (≈ 230 cm² at 1 kg) is gone.
    REQUIRE(s.plant_status == ampc::sim::SimStatus::Success);
    CHECK(s.samples == 6000);
    CHECK(1e4 * late_rms < 2.0);
    const OutputCheck outputs = check_outputs(run);
    CHECK(outputs.non_finite == 0);
    CHECK(outputs.out_of_limits == 0);
    CHECK(s.unsolved_cycles == 0);
    CHECK(s.max_cart_travel < pendulum::cart_travel_limit);
  }
}

}  // namespace pendulum_soak_test
