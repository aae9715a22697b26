// Writes the firmware's input sequence (replay.hpp) to the file named by the argument:
//   pendulum_make_replay_data tests/data/pendulum_replay.bin
// It runs the demo's 10 s pulse and circle scenarios with mpc, adaptive and dr in double on the
// simulated plant, records y_k and r_d(t_k), and replays the recorded inputs through the float
// controllers for the expected u_k. Rerun it when a controller's arithmetic changes on purpose.
#include <pendulum/controllers.hpp>
#include <pendulum/embedded/replay.hpp>

#include <cstdio>
#include <memory>

namespace {

using pendulum::embedded::ReplayData;

bool record(ReplayData& data) {
  const auto model = pendulum::make_prediction_model(pendulum::Parameters{});
  if (!model) return false;
  const auto m = pendulum::cast_model<float>(model.value.discrete);
  Eigen::Map<ampc::Matrix<4, 4, float>>(data.A.data()) = m.A;
  Eigen::Map<ampc::Matrix<4, 2, float>>(data.B.data()) = m.B;
  Eigen::Map<ampc::Matrix<2, 4, float>>(data.C.data()) = m.C;
  Eigen::Map<ampc::Matrix<2, 2, float>>(data.D.data()) = m.D;
  data.dt = m.dt;
  constexpr pendulum::Scenario scenarios[] = {pendulum::Scenario::Pulse,
                                              pendulum::Scenario::Circle};
  for (int s = 0; s < pendulum::embedded::replay_scenarios; ++s) {
    pendulum::RunConfig config;
    config.scenario = scenarios[s];
    const auto reference = pendulum::scenario_reference(config.scenario, config.settings);
    for (int k = 0; k < pendulum::embedded::replay_references; ++k) {
      const pendulum::Vector2 r = reference(k * pendulum::outer_sample_time);
      data.reference[s][k] = {float(r(0)), float(r(1))};
    }
    for (int c = 0; c < pendulum::embedded::replay_controllers; ++c) {
      const pendulum::ControllerKind kind = pendulum::all_controllers[c];
      const pendulum::RunResult run = pendulum::run_closed_loop(config, kind);
      if (static_cast<int>(run.samples.size()) != pendulum::embedded::replay_samples) return false;
      auto& recorded = data.runs[c][s];
      for (int k = 0; k < pendulum::embedded::replay_samples; ++k) {
        const pendulum::Vector2& y = run.samples[k].measurement;
        recorded.y[k] = {float(y(0)), float(y(1))};
      }
      const auto replayed = pendulum::with_controller<float>(
          kind, pendulum::ControllerSettings{}, [&](auto& controller) {
            ampc::Vector<2, float> y;
            pendulum::BasicReferencePreview<float> preview;
            pendulum::BasicControlDecision<float> decision;
            for (int k = 0; k < pendulum::embedded::replay_samples; ++k) {
              data.inputs(c, s, k, y, preview);
              controller.step(y, preview, decision);
              recorded.u_float[k] = {decision.u(0), decision.u(1)};
            }
            return true;
          });
      if (!replayed) return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.bin\n", argv[0]);
    return 2;
  }
  const auto data = std::make_unique<ReplayData>();
  if (!record(*data)) {
    std::fprintf(stderr, "%s: a run or a controller setup failed\n", argv[0]);
    return 1;
  }
  std::FILE* out = std::fopen(argv[1], "wb");
  const bool written = out && std::fwrite(data.get(), sizeof(ReplayData), 1, out) == 1;
  if (out && std::fclose(out) != 0) return 1;
  if (!written) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], argv[1]);
    return 1;
  }
  std::printf("%s: %zu bytes\n", argv[1], sizeof(ReplayData));
  return 0;
}
