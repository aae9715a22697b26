// Per-step cost of the three MPC controllers at the pendulum's sizes (Nx = 4, Nu = 2, Ny = 2,
// P = 70, M = 10, the paper's Q = diag(10, 10), R = diag(80, 80), |u| ≤ 0.45, |Δu| ≤ 0.01),
// estimator excluded, and the structured H(θ) rebuild against a dense rebuild. Each step runs
// inside a closed loop on the linear model (the plant update, 24 multiply-adds, is inside the
// timing), so the warm start sees realistic consecutive problems. Scenarios: 0 = circular
// reference (radius 0.3 m, period 4 s, limits active in the transients), 1 = square wave
// ±0.3 m every 1.5 s (the Δu limits are active after each jump). Medians over 10 repetitions;
// the machine is a shared 2-core box, so expect noise. The scaling over P and M is in
// mpc_scaling.cpp (built with AMPC_BENCH_SCALING=ON). BM_Argument*Check: the cost of the step's
// entry check of its arguments, without and with the numeric domain.
#include "mpc_closed_loop.hpp"

#include <benchmark/benchmark.h>

#include <memory>

namespace {

using namespace ampc::mpc_bench;

void BM_LinearMpc(benchmark::State& state) {
  linear_mpc_loop<70, 10>(state);
}

void BM_OffsetFreeMpc(benchmark::State& state) {
  using Mpc = ampc::OffsetFreeMpc<4, 2, 2, 2, 70, 10>;
  const auto sys = pendulum_model();
  const auto mpc = std::make_unique<Mpc>();
  if (mpc->configure(sys, sys.B, paper_tuning()) != ampc::MpcStatus::Success) {
    state.SkipWithError("configure failed");
    return;
  }
  state.counters["sizeof_bytes"] = sizeof(Mpc);
  const ampc::Vector<2> d(0.01, -0.005);
  run_loop<70>(
      state, [&](long, const auto& x, const auto& y_ref, const auto& u) -> const auto& {
        return mpc->step(x, d, y_ref, u);
      });
}

void BM_AdaptiveMpc(benchmark::State& state) {
  adaptive_mpc_loop<70, 10>(state);
}

/// The H(θ) rebuild of AdaptiveMpc: Markov recursion + Toeplitz Hessian (no F is formed; the
/// gradient comes from the prediction, see docs/mpc.md).
void BM_RebuildStructured(benchmark::State& state) {
  using Pred = ampc::Prediction<4, 2, 2, 0, 70, 10>;
  const auto sys = pendulum_model();
  const auto pred = std::make_unique<Pred>();
  const ampc::Matrix<2, 2> Q = 10 * ampc::Matrix<2, 2>::Identity();
  const ampc::Matrix<2, 2> R = 80 * ampc::Matrix<2, 2>::Identity();
  ampc::Matrix<20, 20> H;
  ampc::Matrix<4, 4> A;
  ampc::Matrix<4, 2> B;
  long k = 0;
  for (auto _ : state) {
    adapted_model(sys, theta_estimate(k++), A, B);
    const auto status =
        pred->build(A, B, sys.C, sys.D, ampc::Matrix<4, 0>(), ampc::OutputWindow::CurrentStep);
    benchmark::DoNotOptimize(status);
    ampc::condensed_hessian(*pred, Q, R, H);
    benchmark::DoNotOptimize(H.data());
  }
}

/// A dense rebuild as commonly written: Markov parameters once, Θ materialized
/// (140 × 20), H = Θᵀ(Q̄Θ) + R̄ and F = [ΨᵀQ̄Θ; −Q̄Θ; ΓᵀQ̄Θ] by dense products (Q̄ applied
/// blockwise, so not even the 140 × 140 Q̄ is formed).
void BM_RebuildDense(benchmark::State& state) {
  struct Work {
    ampc::Matrix<140, 4> psi;
    ampc::Matrix<140, 2> gamma;
    ampc::Matrix<140, 20> theta, q_theta;
    ampc::Matrix<20, 20> H;
    ampc::Matrix<4, 20> Fx;
    ampc::Matrix<2, 20> Fu;
  };
  const auto sys = pendulum_model();
  const auto w = std::make_unique<Work>();
  const ampc::Matrix<2, 2> Q = 10 * ampc::Matrix<2, 2>::Identity();
  const ampc::Matrix<2, 2> R = 80 * ampc::Matrix<2, 2>::Identity();
  ampc::Matrix<4, 4> A;
  ampc::Matrix<4, 2> B;
  long k = 0;
  for (auto _ : state) {
    adapted_model(sys, theta_estimate(k++), A, B);
    ampc::Matrix<2, 4> ca = sys.C;  // C A^n
    ampc::Matrix<2, 2> s = sys.D;   // S_n
    for (int n = 0; n < 70; ++n) {
      w->psi.middleRows<2>(2 * n) = ca;
      w->gamma.middleRows<2>(2 * n) = s;
      s.noalias() += ca * B;
      const ampc::Matrix<2, 4> next = ca * A;
      ca = next;
    }
    w->theta.setZero();
    for (int m = 0; m < 10; ++m) {
      w->theta.block(2 * m, 2 * m, 140 - 2 * m, 2) = w->gamma.topRows(140 - 2 * m);
    }
    for (int n = 0; n < 70; ++n) {
      w->q_theta.middleRows<2>(2 * n).noalias() = Q * w->theta.middleRows<2>(2 * n);
    }
    w->H.noalias() = w->theta.transpose() * w->q_theta;
    for (int m = 0; m < 10; ++m) w->H.block<2, 2>(2 * m, 2 * m) += R;
    w->Fx.noalias() = w->psi.transpose() * w->q_theta;
    w->Fu.noalias() = w->gamma.transpose() * w->q_theta;
    benchmark::DoNotOptimize(w->H.data());
    benchmark::DoNotOptimize(w->Fx.data());
    benchmark::DoNotOptimize(w->Fu.data());
  }
}

/// The entry check of one step's arguments at the pendulum's sizes (x̂: 4, d̂: 2, Y_d: 140,
/// u_{k−1}: 2): the finiteness check alone (what the step checked before the numeric domain)
/// against `check_entries` (finiteness and domain: one pass when all are valid), so that the
/// domain's own cost is the difference; the ratio to a step is against BM_LinearMpc of the same
/// run.
template <bool WithDomain>
void BM_ArgumentCheck(benchmark::State& state) {
  ampc::Vector<4> x = ampc::Vector<4>::Constant(0.3);
  ampc::Vector<2> d = ampc::Vector<2>::Constant(0.01);
  ampc::Vector<140> y_ref = ampc::Vector<140>::Constant(0.2);
  ampc::Vector<2> u = ampc::Vector<2>::Constant(0.1);
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(y_ref.data());
    if constexpr (WithDomain) {
      benchmark::DoNotOptimize(ampc::check_entries(x, d, y_ref, u));
    } else {
      benchmark::DoNotOptimize(ampc::all_finite(x) && ampc::all_finite(d) &&
                               ampc::all_finite(y_ref) && ampc::all_finite(u));
    }
  }
}
void BM_ArgumentFiniteCheck(benchmark::State& state) {
  BM_ArgumentCheck<false>(state);
}
void BM_ArgumentDomainCheck(benchmark::State& state) {
  BM_ArgumentCheck<true>(state);
}

void settings(benchmark::internal::Benchmark* b) {
  b->MinTime(0.05)->Repetitions(10)->ReportAggregatesOnly(true)->Unit(benchmark::kMicrosecond);
}
void scenarios(benchmark::internal::Benchmark* b) {
  b->ArgName("scenario")->Arg(0)->Arg(1);
  settings(b);
}

}  // namespace

BENCHMARK(BM_LinearMpc)->Apply(scenarios);
BENCHMARK(BM_OffsetFreeMpc)->Apply(scenarios);
BENCHMARK(BM_AdaptiveMpc)->Apply(scenarios);
BENCHMARK(BM_RebuildStructured)->Apply(settings);
BENCHMARK(BM_RebuildDense)->Apply(settings);
BENCHMARK(BM_ArgumentFiniteCheck)->Apply(settings)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_ArgumentDomainCheck)->Apply(settings)->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();
