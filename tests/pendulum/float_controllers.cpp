// The controllers and their filters in float against double (issue 19's "float throughout"):
// on the recorded inputs of tests/data/pendulum_replay.bin (open loop: both see the same y_k)
// and in the closed loop on the simulated plant (each sees its own), for the 10 s pulse and
// circle runs; and the host float run against the blob's expected u, which the firmware must
// also match (examples/pendulum/embedded).
#include <pendulum/controllers.hpp>
#include <pendulum/embedded/replay.hpp>

#include <ampc_test_support.hpp>

#include <algorithm>
#include <fstream>
#include <memory>
#include <string>

namespace pendulum_float_controllers_test {

namespace {

using pendulum::ControllerKind;
using pendulum::embedded::ReplayData;

const ReplayData& replay_data() {
  static const std::unique_ptr<ReplayData> data = [] {
    auto d = std::make_unique<ReplayData>();
    std::ifstream in(AMPC_REPLAY_DATA, std::ios::binary);
    in.read(reinterpret_cast<char*>(d.get()), sizeof(ReplayData));
    return d;
  }();
  return *data;
}

// One controller in one scalar along a recorded run: u_k, the filter's estimate and the
// failed cycles.
struct Replayed {
  std::vector<ampc::Vector<2>> u;
  std::vector<Eigen::VectorXd> estimate;
  int failures = 0;
};

template <typename Scalar>
Replayed replay(int c, int s) {
  const ReplayData& data = replay_data();
  const auto run = pendulum::with_controller<Scalar>(
      pendulum::all_controllers[c], pendulum::ControllerSettings{}, [&](auto& controller) {
        Replayed r;
        ampc::Vector<2, Scalar> y;
        pendulum::BasicReferencePreview<Scalar> preview;
        pendulum::BasicControlDecision<Scalar> decision;
        for (int k = 0; k < pendulum::embedded::replay_samples; ++k) {
          data.inputs(c, s, k, y, preview);
          controller.step(y, preview, decision);
          r.u.push_back(decision.u.template cast<double>());
          r.estimate.push_back(controller.filter().state().template cast<double>());
          if (!decision.solved() || !decision.estimator_ok()) ++r.failures;
        }
        return r;
      });
  REQUIRE(run);
  return *run;
}

constexpr const char* scenario_names[] = {"pulse", "circle"};

}  // namespace

TEST_CASE("float controllers: the replay data has this build's format") {
  const ReplayData& data = replay_data();
  REQUIRE(data.valid());
  // The stored model is the double prediction model rounded to float.
  const auto model = pendulum::make_prediction_model(pendulum::Parameters{});
  REQUIRE(model);
  CHECK(data.model().A == model.value.discrete.A.cast<float>());
  CHECK(data.model().D == model.value.discrete.D.cast<float>());
}

TEST_CASE("float controllers: the host float run reproduces the replay data's u") {
  // The blob's u was computed by the float controllers of another compiler run (and the firmware
  // is checked against it with the same tolerance): rounding differs, the result must not.
  for (int c = 0; c < pendulum::embedded::replay_controllers; ++c) {
    for (int s = 0; s < pendulum::embedded::replay_scenarios; ++s) {
      const Replayed f = replay<float>(c, s);
      double deviation = 0;
      for (int k = 0; k < pendulum::embedded::replay_samples; ++k) {
        const auto& expected = replay_data().runs[c][s].u_float[k];
        deviation = std::max(
            {deviation, std::abs(f.u[k](0) - expected[0]), std::abs(f.u[k](1) - expected[1])});
      }
      CAPTURE(pendulum::to_string(pendulum::all_controllers[c]));
      CAPTURE(scenario_names[s]);
      CHECK(f.failures == 0);
      CHECK(deviation <= 1e-4);
    }
  }
}

TEST_CASE("float controllers: float matches double on the recorded inputs, filters included") {
  for (int c = 0; c < pendulum::embedded::replay_controllers; ++c) {
    for (int s = 0; s < pendulum::embedded::replay_scenarios; ++s) {
      const Replayed f = replay<float>(c, s);
      const Replayed d = replay<double>(c, s);
      double du = 0, dx = 0, x_scale = 0;
      for (int k = 0; k < pendulum::embedded::replay_samples; ++k) {
        du = std::max(du, (f.u[k] - d.u[k]).cwiseAbs().maxCoeff());
        dx = std::max(dx, (f.estimate[k] - d.estimate[k]).cwiseAbs().maxCoeff());
        x_scale = std::max(x_scale, d.estimate[k].cwiseAbs().maxCoeff());
      }
      MESSAGE(std::string(pendulum::to_string(pendulum::all_controllers[c]))
              << " " << std::string(scenario_names[s])
              << " (recorded inputs): max |u_float - u_double| = " << du
              << " m, max |x̂_float - x̂_double| = " << dx << " (max |x̂| " << x_scale << ")");
      CAPTURE(pendulum::to_string(pendulum::all_controllers[c]));
      CAPTURE(scenario_names[s]);
      CHECK(f.failures == 0);
      CHECK(d.failures == 0);
      CHECK(du <= 2e-4);
      CHECK(dx <= 1e-3 * x_scale);
    }
  }
}

TEST_CASE("float controllers: every controller in float tracks like double in the closed loop") {
  for (const pendulum::Scenario scenario :
       {pendulum::Scenario::Pulse, pendulum::Scenario::Circle}) {
    pendulum::RunConfig config;
    config.scenario = scenario;
    for (const ControllerKind kind : pendulum::all_controllers) {
      const pendulum::RunResult d = pendulum::run_closed_loop<double>(config, kind);
      const pendulum::RunResult f = pendulum::run_closed_loop<float>(config, kind);
      REQUIRE(d.samples.size() == f.samples.size());
      double du = 0;
      for (std::size_t k = 0; k < d.samples.size(); ++k) {
        du = std::max(du, (f.samples[k].u - d.samples[k].u).cwiseAbs().maxCoeff());
      }
      const double rms_d = d.summary.rms_tracking_error, rms_f = f.summary.rms_tracking_error;
      MESSAGE(std::string(pendulum::to_string(kind))
              << " " << std::string(pendulum::to_string(scenario))
              << " (closed loop): rms e_r double " << rms_d * 1e4 << " cm², float " << rms_f * 1e4
              << " cm² (" << 100 * (rms_f - rms_d) / rms_d
              << " %), max |u_float - u_double| = " << du << " m");
      CAPTURE(pendulum::to_string(kind));
      CAPTURE(pendulum::to_string(scenario));
      CHECK(f.summary.plant_status == ampc::sim::SimStatus::Success);
      CHECK(f.summary.unsolved_cycles == 0);
      CHECK(f.summary.estimator_failures == 0);
      CHECK(std::abs(rms_f - rms_d) <= 0.01 * rms_d);
      CHECK(du <= 2e-3);
    }
  }
}

}  // namespace pendulum_float_controllers_test
