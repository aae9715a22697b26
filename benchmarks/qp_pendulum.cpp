// Per-QP solve times of the bundled active-set solver on pendulum-like condensed MPC sequences
// (benchmarks/qp_pendulum_sequences.hpp): 20 variables, 20 two-sided rows, 20 two-sided bounds,
// H constant. Each benchmark iteration replays a whole closed-loop sequence in order and times
// every QP on its own; the counters are the median, 90th percentile and maximum over the QPs of
// each QP's median time over all passes (robust to the noise of a shared machine), in µs, with
// the clock's own overhead subtracted; max_after_first_us leaves out the first QP of the
// sequence, which no solver can warm-start.
//   warm      resolve(): the hot path, warm-started from the previous QP's working set
//   cold      reset() before every resolve(): fast path + cold dual method (no warm start)
//   refactor  solve(): factorizes H every QP (the adaptive MPC case) and still warm-starts
//   floor     x = −H⁻¹g with a precomputed H⁻¹: the unconstrained lower bound
//   llt       Eigen::LLT of H and its solve for −g every QP: the machine's unit, so that runs on
//             different (or differently loaded) machines compare as ratios to it

#include "qp_pendulum_sequences.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace {

using ampc::bench::QpSequence;
using ampc::bench::Scenario;
using Clock = std::chrono::steady_clock;

// Limits that make the constraints active in part of the steps (see docs/qp.md): tracking
// ≈ 35 % of the steps (mostly Δu bounds, some cart rows), disturbance ≈ 17 % (both kinds).
const QpSequence& sequence(Scenario scenario) {
  static const QpSequence tracking =
      ampc::bench::record_sequence(Scenario::CircleTracking, 1000, {0.25, 0.009});
  static const QpSequence disturbance =
      ampc::bench::record_sequence(Scenario::DisturbanceRejection, 600, {0.08, 0.01});
  return scenario == Scenario::CircleTracking ? tracking : disturbance;
}

/// Median cost of an empty now()–now() interval, subtracted from every sample.
double clock_overhead_ns() {
  static const double overhead = [] {
    std::vector<double> samples(20000);
    for (auto& s : samples) {
      const auto t0 = Clock::now();
      const auto t1 = Clock::now();
      s = std::chrono::duration<double, std::nano>(t1 - t0).count();
    }
    std::nth_element(samples.begin(), samples.begin() + samples.size() / 2, samples.end());
    return samples[samples.size() / 2];
  }();
  return overhead;
}

double quantile(std::vector<double> v, double q) {
  const auto index = static_cast<std::size_t>(q * double(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(index), v.end());
  return v[index];
}

enum class Mode { Warm, Cold, Refactor, Floor, Llt };

void pendulum_sequence(benchmark::State& state, Scenario scenario, Mode mode) {
  const QpSequence& seq = sequence(scenario);
  const std::size_t n = seq.steps.size();
  const double overhead = clock_overhead_ns();
  std::vector<std::vector<double>> samples(n);
  for (auto& s : samples) s.reserve(static_cast<std::size_t>(state.max_iterations));
  ampc::bench::PendulumQp problem = seq.base;
  ampc::ActiveSetSolver<ampc::bench::qp_variables, ampc::bench::qp_rows> solver;
  if (solver.set_hessian(seq.base.H) != ampc::QpStatus::Success) {
    state.SkipWithError("H rejected");
    return;
  }
  const ampc::Matrix<ampc::bench::qp_variables, ampc::bench::qp_variables> h_inverse =
      seq.base.H.llt().solve(decltype(seq.base.H)::Identity());
  ampc::Vector<ampc::bench::qp_variables> x_floor;
  Eigen::LLT<ampc::Matrix<ampc::bench::qp_variables, ampc::bench::qp_variables>> llt;
  long iterations = 0;
  long failures = 0;
  for (auto _ : state) {
    solver.reset();
    for (std::size_t k = 0; k < n; ++k) {
      seq.load(k, problem);
      if (mode == Mode::Cold) solver.reset();
      const auto t0 = Clock::now();
      if (mode == Mode::Floor) {
        x_floor.noalias() = h_inverse * problem.g;
        x_floor = -x_floor;
        benchmark::DoNotOptimize(x_floor.data());
      } else if (mode == Mode::Llt) {
        llt.compute(problem.H);
        x_floor = llt.solve(-problem.g);
        benchmark::DoNotOptimize(x_floor.data());
      } else {
        const auto& r = mode == Mode::Refactor ? solver.solve(problem) : solver.resolve(problem);
        benchmark::DoNotOptimize(&r);
        iterations += r.iterations;
        failures += r.status != ampc::QpStatus::Success;
      }
      const auto t1 = Clock::now();
      benchmark::ClobberMemory();
      samples[k].push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() - overhead);
    }
  }
  std::vector<double> per_qp(n);
  for (std::size_t k = 0; k < n; ++k) per_qp[k] = quantile(samples[k], 0.5);
  const double passes = double(state.iterations());
  state.counters["median_us"] = quantile(per_qp, 0.5) / 1e3;
  state.counters["p90_us"] = quantile(per_qp, 0.9) / 1e3;
  state.counters["max_us"] = *std::max_element(per_qp.begin(), per_qp.end()) / 1e3;
  // The first QP of a sequence has no previous working set (every solver starts it cold).
  state.counters["max_after_first_us"] = *std::max_element(per_qp.begin() + 1, per_qp.end()) / 1e3;
  state.counters["constrained"] = seq.constrained_fraction;
  state.counters["iterations"] = double(iterations) / (passes * double(n));
  state.counters["failures"] = double(failures);
  state.counters["qps"] = double(n);
}

constexpr int passes = 300;

}  // namespace

BENCHMARK_CAPTURE(pendulum_sequence, tracking_warm, Scenario::CircleTracking, Mode::Warm)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, tracking_cold, Scenario::CircleTracking, Mode::Cold)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, tracking_refactor, Scenario::CircleTracking, Mode::Refactor)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, tracking_floor, Scenario::CircleTracking, Mode::Floor)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, tracking_llt, Scenario::CircleTracking, Mode::Llt)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, disturbance_warm, Scenario::DisturbanceRejection, Mode::Warm)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, disturbance_cold, Scenario::DisturbanceRejection, Mode::Cold)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, disturbance_refactor, Scenario::DisturbanceRejection,
                  Mode::Refactor)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(pendulum_sequence, disturbance_floor, Scenario::DisturbanceRejection, Mode::Floor)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_CAPTURE(pendulum_sequence, disturbance_llt, Scenario::DisturbanceRejection, Mode::Llt)
    ->Iterations(passes)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
