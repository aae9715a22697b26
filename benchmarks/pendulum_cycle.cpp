// The full control cycle of the three pendulum controllers — measurement → estimator →
// (adaptive: A(θ̂), B(θ̂), H(θ)/F(θ) rebuild and refactorization) → warm-started QP → input —
// and the closed loops of the demo.
//
// BM_FullCycle/<controller>/<input>: input 0 = a fixed operating point (constant 2 cm sphere
// offset, reference at rest), 1 = replay of the measurements and references recorded from the
// demo's `pulse` run of that controller, 2 = the same for `added-mass` (active limits, moving θ̂).
// Each iteration replays the 1,000 cycles on a freshly configured controller; every cycle is
// timed on its own and the counters give the median, p99 and max over all timed cycles and
// 10 ms / max. BM_ClosedLoop10s: one 10 s run (1,000 MPC cycles, 10,000 inner-loop ticks, the
// ODE integration) per scenario and controller; BM_DemoAll: the whole 3 × 3 demo.
#include <pendulum/controllers.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

namespace {

using pendulum::ControllerKind;
using pendulum::Scenario;

struct CycleInput {
  pendulum::Vector2 y;
  pendulum::ReferencePreview preview;
};

// The measurement and reference sequence seen by @p kind in @p scenario (or the fixed point).
std::vector<CycleInput> recorded_inputs(ControllerKind kind, int input) {
  std::vector<CycleInput> inputs(1000);
  if (input == 0) {
    for (auto& in : inputs) {
      in.y = pendulum::Vector2(0.02, -0.02);
      in.preview.setZero();
    }
    return inputs;
  }
  pendulum::RunConfig config;
  config.scenario = input == 1 ? Scenario::Pulse : Scenario::AddedMass;
  const auto run = pendulum::run_closed_loop(config, kind);
  const auto reference = pendulum::scenario_reference(config.scenario, config.settings);
  for (std::size_t k = 0; k < inputs.size() && k < run.samples.size(); ++k) {
    inputs[k].y = run.samples[k].measurement;
    for (int i = 0; i < pendulum::prediction_horizon; ++i) {
      inputs[k].preview.segment<2>(2 * i) =
          reference(run.samples[k].t + i * pendulum::outer_sample_time);
    }
  }
  return inputs;
}

template <typename Controller>
void replay(benchmark::State& state, ControllerKind kind) {
  const auto model = pendulum::make_prediction_model(pendulum::Parameters{});
  if (!model) {
    state.SkipWithError("prediction model failed");
    return;
  }
  const pendulum::ControllerSettings settings;
  const std::vector<CycleInput> inputs = recorded_inputs(kind, static_cast<int>(state.range(0)));
  std::vector<double> cycle_us;
  cycle_us.reserve(inputs.size() * 64);
  int unsolved = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto controller = std::make_unique<Controller>(model.system.discrete, settings);
    if (!controller->ok()) state.SkipWithError("controller setup failed");
    state.ResumeTiming();
    pendulum::ControlDecision decision;
    for (const CycleInput& in : inputs) {
      const auto start = std::chrono::steady_clock::now();
      controller->step(in.y, in.preview, decision);
      const std::chrono::duration<double, std::micro> elapsed =
          std::chrono::steady_clock::now() - start;
      cycle_us.push_back(elapsed.count());
      if (!decision.solved) ++unsolved;
    }
    benchmark::DoNotOptimize(decision.u);
  }
  std::sort(cycle_us.begin(), cycle_us.end());
  const auto at = [&](double q) {
    return cycle_us[static_cast<std::size_t>(q * static_cast<double>(cycle_us.size() - 1))];
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = cycle_us.back();
  state.counters["margin_10ms_over_max"] = 1e4 / cycle_us.back();
  state.counters["unsolved"] = unsolved;
}

void BM_FullCycleMpc(benchmark::State& state) {
  replay<pendulum::NominalController>(state, ControllerKind::Mpc);
}
void BM_FullCycleAdaptive(benchmark::State& state) {
  replay<pendulum::AdaptiveController>(state, ControllerKind::Adaptive);
}
void BM_FullCycleDr(benchmark::State& state) {
  replay<pendulum::DisturbanceRejectionController>(state, ControllerKind::DisturbanceRejection);
}

void BM_ClosedLoop10s(benchmark::State& state) {
  pendulum::RunConfig config;
  config.scenario = pendulum::all_scenarios[static_cast<std::size_t>(state.range(0))];
  config.record = false;
  const ControllerKind kind = pendulum::all_controllers[static_cast<std::size_t>(state.range(1))];
  for (auto _ : state) {
    const auto result = pendulum::run_closed_loop(config, kind);
    if (result.summary.plant_status != ampc::sim::SimStatus::Success) {
      state.SkipWithError("plant failed");
    }
    benchmark::DoNotOptimize(result.summary.rms_tracking_error);
  }
}

void BM_DemoAll(benchmark::State& state) {
  for (auto _ : state) {
    for (const Scenario scenario : pendulum::all_scenarios) {
      for (const ControllerKind kind : pendulum::all_controllers) {
        pendulum::RunConfig config;
        config.scenario = scenario;
        benchmark::DoNotOptimize(pendulum::run_closed_loop(config, kind).summary);
      }
    }
  }
}

void inputs(benchmark::internal::Benchmark* b) {
  b->ArgName("input")->DenseRange(0, 2)->Unit(benchmark::kMicrosecond)->Iterations(20);
}

}  // namespace

BENCHMARK(BM_FullCycleMpc)->Apply(inputs);
BENCHMARK(BM_FullCycleDr)->Apply(inputs);
BENCHMARK(BM_FullCycleAdaptive)->Apply(inputs);
BENCHMARK(BM_ClosedLoop10s)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2}})
    ->ArgNames({"scenario", "controller"})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_DemoAll)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
