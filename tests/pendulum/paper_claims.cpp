// The paper's claims about the three controllers (Section 4), checked in simulation on the
// nonlinear plant with the demo's default settings. Claims that hold are asserted; claims the
// simulation contradicts are asserted as the deviation docs/pendulum.md reports, and the
// results tables there and in README.md must equal these runs, so the pages cannot drift.
#include <pendulum/controllers.hpp>

#include <docs_snippet.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>

namespace {

using pendulum::ControllerKind;
using pendulum::Scenario;

// Summaries of every scenario × controller, indexed like the enums' `all_…` arrays.
struct Results {
  std::array<std::array<pendulum::RunSummary, 3>, 3> runs{};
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
      CHECK(std::isfinite(s.rms_tracking_error));
      CHECK(s.max_cart_travel < pendulum::cart_travel_limit * std::sqrt(2.0));
    }
  }
}

TEST_CASE("paper claims: under the pulse, dr deflects least (holds); adaptive is not below mpc") {
  const auto& r = results();
  const double mpc = r(Scenario::Pulse, ControllerKind::Mpc).max_deflection;
  const double adaptive = r(Scenario::Pulse, ControllerKind::Adaptive).max_deflection;
  const double dr = r(Scenario::Pulse, ControllerKind::DisturbanceRejection).max_deflection;
  MESSAGE("max deflection [cm]: mpc " << 100 * mpc << ", adaptive " << 100 * adaptive << ", dr "
                                      << 100 * dr);
  CHECK(dr < mpc);       // the paper's claim
  CHECK(dr < adaptive);  // the paper's claim
  // The paper has adaptive < mpc; here the UKF explains the pulse by θ and over-reacts.
  CHECK(adaptive > mpc);
}

TEST_CASE("paper claims: within 10 s on the circle and with the added mass, mpc tracks best") {
  const auto& r = results();
  for (const Scenario scenario : {Scenario::Circle, Scenario::AddedMass}) {
    CAPTURE(pendulum::to_string(scenario));
    const double mpc = r(scenario, ControllerKind::Mpc).rms_tracking_error;
    const double adaptive = r(scenario, ControllerKind::Adaptive).rms_tracking_error;
    const double dr = r(scenario, ControllerKind::DisturbanceRejection).rms_tracking_error;
    MESSAGE("rms e_r [cm²]: mpc " << 1e4 * mpc << ", adaptive " << 1e4 * adaptive << ", dr "
                                  << 1e4 * dr);
    // The paper has adaptive and dr below mpc: the simulation contradicts it (docs/pendulum.md).
    CHECK(mpc < adaptive);
    CHECK(mpc < dr);
  }
  // All three track the 30 cm circle to within a centimetre RMS.
  for (const ControllerKind kind : pendulum::all_controllers) {
    CHECK(std::sqrt(r(Scenario::Circle, kind).rms_tracking_error) < 0.01);
  }
  // The added mass degrades every controller's tracking; dr's swings grow (see the soak).
  for (const ControllerKind kind : pendulum::all_controllers) {
    CHECK(r(Scenario::AddedMass, kind).rms_tracking_error >
          r(Scenario::Circle, kind).rms_tracking_error);
  }
  CHECK(r(Scenario::AddedMass, ControllerKind::DisturbanceRejection).rms_tracking_error >
        5 * r(Scenario::AddedMass, ControllerKind::Mpc).rms_tracking_error);
}

TEST_CASE("paper claims: once adapted (after 40 s) adaptive tracks the added mass best (holds)") {
  pendulum::RunConfig config;
  config.scenario = Scenario::AddedMass;
  config.settings.duration = 60;
  const double mpc = pendulum::rms_tracking_error_after(
      pendulum::run_closed_loop(config, ControllerKind::Mpc), 40);
  const double adaptive = pendulum::rms_tracking_error_after(
      pendulum::run_closed_loop(config, ControllerKind::Adaptive), 40);
  MESSAGE("rms e_r over 40..60 s [cm²]: mpc " << 1e4 * mpc << ", adaptive " << 1e4 * adaptive);
  // The paper's claim, once θ̂ has settled: mpc keeps its offset, adaptive removes most of it.
  CHECK(adaptive < 0.5 * mpc);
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
      // | scenario | controller | rms e_r | max e_r | max deflection | max cart |
      std::istringstream cells(line);
      std::string bar, scenario_name, controller_name;
      double rms = 0, max_error = 0, deflection = 0, cart = 0;
      cells >> bar >> scenario_name >> bar >> controller_name >> bar >> rms >> bar >> max_error >>
          bar >> deflection >> bar >> cart;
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
    }
    CHECK(rows == 9);
  }
}
