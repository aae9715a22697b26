// The full control cycle of the three pendulum controllers — measurement → estimator →
// (adaptive: A(θ̂), B(θ̂), H(θ)/F(θ) rebuild and refactorization) → warm-started QP → input —
// and the closed loops of the demo.
//
// BM_FullCycle/<controller>/<input>: input 0 = a fixed operating point (constant 2 cm sphere
// offset, reference at rest), 1 = replay of the measurements and references recorded from the
// demo's `pulse` run of that controller, 2 = the same for `added-mass` (active limits, moving θ̂).
// Each iteration replays the 1,000 cycles on a freshly configured controller; every cycle is
// timed on its own (wall clock). Counters: median, p99 and max over all timed cycles (the max
// includes the preemptions of a shared machine), the worst cycle after filtering those out
// (per cycle the fastest of the 20 replays, then the slowest cycle) and 10 ms over it.
// BM_ClosedLoop10s: one 10 s run (1,000 MPC cycles, 10,000 inner-loop ticks, the ODE integration)
// per scenario and controller; BM_DemoAll: the whole 3 × 3 demo; BM_MpcCycleScalar: the mpc cycle
// in float against double.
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
  const std::size_t cycles = inputs.size();
  std::vector<double> cycle_us;  // replay-major: cycle k of replay r at r · cycles + k
  cycle_us.reserve(cycles * 64);
  int unsolved = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto controller = std::make_unique<Controller>(model.value.discrete, settings);
    if (!controller->ok()) state.SkipWithError("controller setup failed");
    state.ResumeTiming();
    pendulum::ControlDecision decision;
    for (const CycleInput& in : inputs) {
      const auto start = std::chrono::steady_clock::now();
      controller->step(in.y, in.preview, decision);
      const std::chrono::duration<double, std::micro> elapsed =
          std::chrono::steady_clock::now() - start;
      cycle_us.push_back(elapsed.count());
      if (!decision.solved()) ++unsolved;
    }
    benchmark::DoNotOptimize(decision.u);
  }
  // Every replay does the same work, so the fastest of the replays of cycle k is cycle k's cost
  // without the preemptions a shared machine adds at random; the worst such cycle is the
  // controller's worst case over the sequence.
  const std::size_t replays = cycle_us.size() / cycles;
  double worst_cycle_us = 0;
  for (std::size_t k = 0; k < cycles; ++k) {
    double fastest = cycle_us[k];
    for (std::size_t r = 1; r < replays; ++r) fastest = std::min(fastest, cycle_us[r * cycles + k]);
    worst_cycle_us = std::max(worst_cycle_us, fastest);
  }
  std::sort(cycle_us.begin(), cycle_us.end());
  const auto at = [&](double q) {
    return cycle_us[static_cast<std::size_t>(q * static_cast<double>(cycle_us.size() - 1))];
  };
  state.counters["median_us"] = at(0.5);
  state.counters["p99_us"] = at(0.99);
  state.counters["max_us"] = cycle_us.back();
  state.counters["worst_cycle_us"] = worst_cycle_us;
  state.counters["margin_10ms_over_worst"] = 1e4 / worst_cycle_us;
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
void BM_FullCycleAdaptiveDr(benchmark::State& state) {
  replay<pendulum::AdaptiveDisturbanceRejectionController>(
      state, ControllerKind::AdaptiveDisturbanceRejection);
}

// float against double for the mpc cycle (the example's nominal controller, KalmanFilter +
// LinearMpc at the pendulum sizes, in Scalar: the float instance is the one the embedded
// firmware runs), replaying the pulse measurements.
template <typename Scalar>
void BM_MpcCycleScalar(benchmark::State& state) {
  const auto model = pendulum::make_prediction_model(pendulum::Parameters{});
  if (!model) {
    state.SkipWithError("prediction model failed");
    return;
  }
  const auto controller = std::make_unique<pendulum::BasicNominalController<Scalar>>(
      pendulum::cast_model<Scalar>(model.value.discrete), pendulum::ControllerSettings{});
  if (!controller->ok()) {
    state.SkipWithError("setup failed");
    return;
  }
  const std::vector<CycleInput> inputs = recorded_inputs(ControllerKind::Mpc, 1);
  pendulum::BasicControlDecision<Scalar> decision;
  std::size_t k = 0;
  for (auto _ : state) {
    const CycleInput& in = inputs[k++ % inputs.size()];
    controller->step(in.y.cast<Scalar>(), in.preview.cast<Scalar>(), decision);
    benchmark::DoNotOptimize(decision.u);
  }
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
BENCHMARK(BM_FullCycleAdaptiveDr)->Apply(inputs);
BENCHMARK(BM_MpcCycleScalar<double>)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_MpcCycleScalar<float>)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_ClosedLoop10s)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3}})
    ->ArgNames({"scenario", "controller"})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_DemoAll)->Unit(benchmark::kMillisecond)->Iterations(3);

BENCHMARK_MAIN();
