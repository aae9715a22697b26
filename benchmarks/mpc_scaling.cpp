// Scaling of one MPC step with the horizons (issue 8): P ∈ {10, 35, 70, 140, 280} at M = 10 and
// M ∈ {2, 5, 10, 20, 40} at P = 70, for LinearMpc and AdaptiveMpc (A(θ̂), B(θ̂) new every step)
// on the pendulum model (Nx = 4, Nu = 2, Ny = 2, the paper's tuning), square-wave scenario
// (the Δu limits are active after every jump), closed loop as in mpc_controllers.cpp.
// Every size is its own instantiation and costs compile time, so this executable is built only
// with AMPC_BENCH_SCALING=ON (the release preset). Plot: benchmarks/plot_scaling.py.
#include "mpc_closed_loop.hpp"

#include <benchmark/benchmark.h>

namespace {

using ampc::mpc_bench::adaptive_mpc_loop;
using ampc::mpc_bench::linear_mpc_loop;

template <int P, int M>
void BM_LinearMpcScaling(benchmark::State& state) {
  linear_mpc_loop<P, M>(state);
}

template <int P, int M>
void BM_AdaptiveMpcScaling(benchmark::State& state) {
  adaptive_mpc_loop<P, M>(state);
}

void square_wave(benchmark::internal::Benchmark* b) {
  b->ArgName("scenario")->Arg(1)->MinTime(0.05)->Repetitions(5)->ReportAggregatesOnly(true);
  b->Unit(benchmark::kMicrosecond);
}

}  // namespace

// P sweep at M = 10.
BENCHMARK(BM_LinearMpcScaling<10, 10>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<35, 10>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<70, 10>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<140, 10>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<280, 10>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<10, 10>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<35, 10>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<70, 10>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<140, 10>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<280, 10>)->Apply(square_wave);

// M sweep at P = 70 (M = 10 is the P sweep's 70 × 10).
BENCHMARK(BM_LinearMpcScaling<70, 2>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<70, 5>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<70, 20>)->Apply(square_wave);
BENCHMARK(BM_LinearMpcScaling<70, 40>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<70, 2>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<70, 5>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<70, 20>)->Apply(square_wave);
BENCHMARK(BM_AdaptiveMpcScaling<70, 40>)->Apply(square_wave);

BENCHMARK_MAIN();
