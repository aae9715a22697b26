// The paper's claims about the controllers (Section 4), checked in simulation on the nonlinear
// plant with the demo's default settings (and the claims' own variants: 10 N pulse, seed 2, the
// added mass from 0.5 to 2 kg over 60 s, a rod 10 % shorter than the model's). Claims that hold
// are asserted; a claim the simulation contradicts is asserted as the deviation that
// docs/pendulum.md reports with its measured cause. The results tables there and in README.md
// must equal these runs, so the pages cannot drift.
#include <pendulum/controllers.hpp>

#include <docs_snippet.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

namespace pendulum_paper_claims_test {

namespace {

using pendulum::ControllerKind;
using pendulum::Scenario;
constexpr std::size_t num_controllers = pendulum::all_controllers.size();

// Summaries of every scenario × controller, indexed like the enums' `all_…` arrays.
struct Results {
  std::array<std::array<pendulum::RunSummary, num_controllers>, 3> runs{};
  const pendulum::RunSummary& operator()(Scenario s, ControllerKind c) const {
    return runs[static_cast<std::size_t>(s)][static_cast<std::size_t>(c)];
  }
};

const Results& results() {
  static const Results all = [] {
    Results r;
    for (const Scenario scenario : pendulum::all_scenarios) {
      for (const ControllerKind kind : pendulum::all_controllers) {
        pendulum::RunConfig config;
        config.scenario = scenario;
        config.record = false;
        r.runs[static_cast<std::size_t>(scenario)][static_cast<std::size_t>(kind)] =
            pendulum::run_closed_loop(config, kind).summary;
      }
    }
    return r;
  }();
  return all;
}

// One measure per controller for a variant of a scenario.
using PerController = std::array<double, num_controllers>;

PerController pulse_deflections(double amplitude, std::uint64_t seed) {
  PerController d{};
  for (const ControllerKind kind : pendulum::all_controllers) {
    pendulum::RunConfig config;
    config.scenario = Scenario::Pulse;
    config.settings.pulse_amplitude = amplitude;
    config.seed = seed;
    config.record = false;
    d[static_cast<std::size_t>(kind)] =
        pendulum::run_closed_loop(config, kind).summary.max_deflection;
  }
  return d;
}

double at(const PerController& values, ControllerKind kind) {
  return values[static_cast<std::size_t>(kind)];
}

}  // namespace

TEST_CASE("paper claims: every run completes with finite results and every QP solved") {
  for (const Scenario scenario : pendulum::all_scenarios) {
    for (const ControllerKind kind : pendulum::all_controllers) {
      const pendulum::RunSummary& s = results()(scenario, kind);
      CAPTURE(pendulum::to_string(scenario));
      CAPTURE(pendulum::to_string(kind));
      CHECK(s.plant_status == ampc::sim::SimStatus::Success);
      CHECK(s.samples == 1000);
      CHECK(s.unsolved_cycles == 0);
      CHECK(s.estimator_failures == 0);
      CHECK(std::isfinite(s.rms_tracking_error));
      CHECK(s.max_cart_travel < pendulum::cart_travel_limit * std::sqrt(2.0));
    }
  }
}

TEST_CASE("paper claims: under the 5 and 10 N pulse dr and adaptive-dr deflect less than mpc") {
  for (const std::uint64_t seed : {1U, 2U}) {
    for (const double amplitude : {5.0, 10.0}) {
      const PerController d = pulse_deflections(amplitude, seed);
      CAPTURE(seed);
      CAPTURE(amplitude);
      const double mpc = at(d, ControllerKind::Mpc);
      const double adaptive = at(d, ControllerKind::Adaptive);
      const double dr = at(d, ControllerKind::DisturbanceRejection);
      const double joint = at(d, ControllerKind::AdaptiveDisturbanceRejection);
      MESSAGE("max deflection [cm]: mpc " << 100 * mpc << ", adaptive " << 100 * adaptive << ", dr "
                                          << 100 * dr << ", adaptive-dr " << 100 * joint);
      CHECK(dr < mpc);          // the paper's claim
      CHECK(joint < adaptive);  // the combination rejects the pulse best of all
      CHECK(joint < dr);
      // The paper has adaptive < mpc. With the tuning pendulum_tuning chooses (worst case over
      // its training set) θ adapts slowly and the pulse barely moves it: adaptive is within 2 %
      // of mpc, below it at 10 N and not at 5 N (docs/pendulum.md). It never over-reacts (it
      // did by 89 % before θ̂ was constrained and its models checked).
      CHECK(adaptive < 1.02 * mpc);
      if (amplitude == 10.0) CHECK(adaptive < mpc);
    }
  }
}

TEST_CASE(
    "paper claims: on a plant whose rod is 10 % short, every model-correcting MPC tracks "
    "the circle better than mpc") {
  pendulum::RunConfig config;
  config.scenario = Scenario::Circle;
  config.settings.duration = 20;
  config.plant.rod_length *= 0.9;
  config.record = false;
  PerController rms{};
  for (const ControllerKind kind : pendulum::all_controllers) {
    rms[static_cast<std::size_t>(kind)] =
        pendulum::run_closed_loop(config, kind).summary.rms_tracking_error;
  }
  MESSAGE("rms e_r [cm²]: mpc " << 1e4 * at(rms, ControllerKind::Mpc) << ", adaptive "
                                << 1e4 * at(rms, ControllerKind::Adaptive) << ", dr "
                                << 1e4 * at(rms, ControllerKind::DisturbanceRejection)
                                << ", adaptive-dr "
                                << 1e4 * at(rms, ControllerKind::AdaptiveDisturbanceRejection));
  for (const ControllerKind kind : pendulum::all_controllers) {
    if (kind != ControllerKind::Mpc) CHECK(at(rms, kind) < at(rms, ControllerKind::Mpc));
  }
}

TEST_CASE("paper claims: on the nominal plant the circle's order is dr < mpc < adaptive") {
  const auto& r = results();
  const double mpc = r(Scenario::Circle, ControllerKind::Mpc).rms_tracking_error;
  const double adaptive = r(Scenario::Circle, ControllerKind::Adaptive).rms_tracking_error;
  const double dr = r(Scenario::Circle, ControllerKind::DisturbanceRejection).rms_tracking_error;
  MESSAGE("rms e_r [cm²]: mpc " << 1e4 * mpc << ", adaptive " << 1e4 * adaptive << ", dr "
                                << 1e4 * dr);
  // The paper has adaptive < mpc. Here the prediction model's only mismatch is the inner loop's
  // lag, which happens to help the nominal MPC under Q = 10, R = 80; θ̂ removes part of it and
  // tracking gets worse (docs/pendulum.md gives the exact-model figure).
  CHECK(dr < mpc);
  CHECK(mpc < adaptive);
  for (const ControllerKind kind : pendulum::all_controllers) {
    CHECK(std::sqrt(r(Scenario::Circle, kind).rms_tracking_error) < 0.01);  // within 1 cm RMS
  }
}

TEST_CASE("paper claims: with the added mass from 0.5 to 2 kg every controller copes for 60 s") {
  for (const double mass : {0.5, 1.0, 1.5, 2.0}) {
    PerController late{};
    for (const ControllerKind kind : pendulum::all_controllers) {
      pendulum::RunConfig config;
      config.scenario = Scenario::AddedMass;
      config.settings.added_mass = mass;
      config.settings.duration = 60;
      const pendulum::RunResult run = pendulum::run_closed_loop(config, kind);
      CAPTURE(mass);
      CAPTURE(pendulum::to_string(kind));
      REQUIRE(run.summary.plant_status == ampc::sim::SimStatus::Success);
      // Bounded: no limit cycle, no travel-limit hit, every QP solved (Fig. 9: all three cope).
      CHECK(run.summary.max_cart_travel < pendulum::cart_travel_limit);
      CHECK(run.summary.unsolved_cycles == 0);
      late[static_cast<std::size_t>(kind)] = pendulum::rms_tracking_error_after(run, 40);
      CHECK(std::sqrt(late[static_cast<std::size_t>(kind)]) < 0.01);  // within 1 cm RMS
    }
    MESSAGE("m_a " << mass << " kg, rms e_r over 40..60 s [cm²]: mpc "
                   << 1e4 * at(late, ControllerKind::Mpc) << ", adaptive "
                   << 1e4 * at(late, ControllerKind::Adaptive) << ", dr "
                   << 1e4 * at(late, ControllerKind::DisturbanceRejection) << ", adaptive-dr "
                   << 1e4 * at(late, ControllerKind::AdaptiveDisturbanceRejection));
    // The paper has adaptive best once adapted; here adaptive and adaptive-dr stay above mpc (the
    // same cause as on the nominal circle, docs/pendulum.md).
    CHECK(at(late, ControllerKind::Adaptive) > at(late, ControllerKind::Mpc));
  }
}

TEST_CASE("paper claims: the results tables of docs/pendulum.md and README.md equal the runs") {
  const std::string here = __FILE__;
  const std::string root = here.substr(0, here.rfind("/tests/pendulum/"));
  for (const char* page : {"/docs/pendulum.md", "/README.md"}) {
    CAPTURE(page);
    const std::string table =
        ampc::test::region(ampc::test::read_file(root + page), "<!-- results table -->");
    REQUIRE_FALSE(table.empty());
    int rows = 0;
    std::istringstream lines(table);
    for (std::string line; std::getline(lines, line);) {
      // | scenario | controller | rms e_r | max e_r | max deflection | max cart | rejected |
      std::istringstream cells(line);
      std::string bar, scenario_name, controller_name;
      double rms = 0, max_error = 0, deflection = 0, cart = 0;
      int rejected = 0;
      cells >> bar >> scenario_name >> bar >> controller_name >> bar >> rms >> bar >> max_error >>
          bar >> deflection >> bar >> cart >> bar >> rejected;
      const auto scenario = pendulum::parse_scenario(scenario_name);
      const auto kind = pendulum::parse_controller(controller_name);
      if (!cells || !scenario || !kind) continue;  // header and separator rows
      ++rows;
      CAPTURE(line);
      const pendulum::RunSummary& s = results()(*scenario, *kind);
      // Two percent: the pages were written from the demo's -O3 -march=native build.
      CHECK(1e4 * s.rms_tracking_error == doctest::Approx(rms).epsilon(0.02));
      CHECK(1e4 * s.max_tracking_error == doctest::Approx(max_error).epsilon(0.02));
      CHECK(100 * s.max_deflection == doctest::Approx(deflection).epsilon(0.02));
      CHECK(100 * s.max_cart_travel == doctest::Approx(cart).epsilon(0.02));
      // Rejections are counted per sample; other compilers' round-off may shift a few.
      CHECK(std::abs(s.rejected_models - rejected) <= std::max(3, rejected / 10));
    }
    CHECK(rows == static_cast<int>(3 * num_controllers));
  }
}

}  // namespace pendulum_paper_claims_test
