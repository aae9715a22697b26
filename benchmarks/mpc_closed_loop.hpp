#pragma once
// The closed-loop harness shared by the MPC benchmarks (mpc_controllers.cpp, mpc_scaling.cpp):
// the pendulum's prediction model (examples/pendulum), the paper's tuning, the reference
// previews of both scenarios, the adapted A(θ̂), B(θ̂) and the timed loop. Scenarios: 0 = circular
// reference (radius 0.3 m, period 4 s), 1 = square wave ±0.3 m every 1.5 s.

#include <ampc/mpc/mpc.hpp>

#include <benchmark/benchmark.h>
#include <pendulum/prediction_model.hpp>

#include <cmath>
#include <cstddef>
#include <memory>
#include <numbers>
#include <vector>

namespace ampc::mpc_bench {

/// The pendulum's prediction model of eq. 4–5 (the example's, compiled once in
/// pendulum_controllers): states interleaved as eq. 10 expects, ZOH at 10 ms.
inline DiscreteStateSpace<4, 2, 2> pendulum_model() {
  return pendulum::make_prediction_model(pendulum::Parameters{}, 0.01).value.discrete;
}

/// Q = diag(10, 10), R = diag(80, 80), |u| ≤ 0.45, |Δu| ≤ 0.01.
inline MpcTuning<2, 2> paper_tuning() {
  MpcTuning<2, 2> tuning;
  tuning.Q = 10 * Matrix<2, 2>::Identity();
  tuning.R = 80 * Matrix<2, 2>::Identity();
  tuning.input_limits.u_min = Vector<2>::Constant(-0.45);
  tuning.input_limits.u_max = Vector<2>::Constant(0.45);
  tuning.input_limits.du_min = Vector<2>::Constant(-0.01);
  tuning.input_limits.du_max = Vector<2>::Constant(0.01);
  return tuning;
}

/// One period of reference previews (P·Ny each), replayed cyclically.
template <int P>
std::vector<Vector<2 * P>> reference_previews(int scenario) {
  constexpr int period = 600;  // 6 s: a multiple of both the circle's and the square's period
  std::vector<Vector<2 * P>> previews(period);
  for (int k = 0; k < period; ++k) {
    for (int j = 0; j < P; ++j) {
      const double t = 0.01 * ((k + j) % period);
      if (scenario == 0) {
        previews[k](2 * j) = 0.3 * std::cos(2 * std::numbers::pi * t / 4);
        previews[k](2 * j + 1) = 0.3 * std::sin(2 * std::numbers::pi * t / 4);
      } else {
        const double level = std::fmod(t, 3.0) < 1.5 ? 0.3 : -0.3;
        previews[k](2 * j) = level;
        previews[k](2 * j + 1) = -level;
      }
    }
  }
  return previews;
}

/// Closed loop around `step(k, x, y_ref, u) -> const MpcResult&` on the linear model (the plant
/// update is inside the timing, so the warm start sees realistic consecutive problems); the
/// scenario is `state.range(0)`. Reports the mean QP iterations; a failed step is an error.
template <int P, typename Step>
void run_loop(benchmark::State& state, Step&& step) {
  const auto sys = pendulum_model();
  const auto previews = reference_previews<P>(static_cast<int>(state.range(0)));
  Vector<4> x = Vector<4>::Zero();
  Vector<2> u = Vector<2>::Zero();
  long k = 0;
  long iterations = 0;
  long failures = 0;
  for (auto _ : state) {
    const auto& r = step(k, x, previews[static_cast<std::size_t>(k) % previews.size()], u);
    iterations += r.iterations;
    failures += r.status == MpcStatus::Success ? 0 : 1;
    u = r.u;
    x = sys.A * x + sys.B * u;
    benchmark::DoNotOptimize(x.data());
    ++k;
  }
  state.counters["qp_iterations"] =
      benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kAvgIterations);
  if (failures > 0) state.SkipWithError("an MPC step failed");
}

/// θ̂ as a UKF would deliver it: slowly varying, so every step has a new A(θ̂), B(θ̂).
inline Vector<6> theta_estimate(long k) {
  const double s = std::sin(0.01 * static_cast<double>(k));
  Vector<6> theta;
  theta << 0.0, 0.0, -0.01 * s, -0.01 * s, 0.004 * s, 0.003 * s;
  return theta;
}

/// A(θ), B(θ) in eq. 10's structure: θ₁…θ₄ on rows 3–4 of A, θ₅, θ₆ on rows 3–4 of B.
inline void adapted_model(const DiscreteStateSpace<4, 2, 2>& sys, const Vector<6>& theta,
                          Matrix<4, 4>& A, Matrix<4, 2>& B) {
  A = sys.A;
  B = sys.B;
  A(2, 0) += theta(0);
  A(3, 1) += theta(1);
  A(2, 2) += theta(2);
  A(3, 3) += theta(3);
  B(2, 0) += theta(4);
  B(3, 1) += theta(5);
}

/// `LinearMpc<4, 2, 2, P, M>` in the loop.
template <int P, int M>
void linear_mpc_loop(benchmark::State& state) {
  using Mpc = LinearMpc<4, 2, 2, P, M>;
  const auto mpc = std::make_unique<Mpc>();
  if (mpc->configure(pendulum_model(), paper_tuning()) != MpcStatus::Success) {
    state.SkipWithError("configure failed");
    return;
  }
  state.counters["sizeof_bytes"] = sizeof(Mpc);
  run_loop<P>(
      state, [&](long, const auto& x, const auto& y_ref, const auto& u) -> const auto& {
        return mpc->step(x, y_ref, u);
      });
}

/// `AdaptiveMpc<4, 2, 2, P, M>` in the loop, A(θ̂), B(θ̂) new every step.
template <int P, int M>
void adaptive_mpc_loop(benchmark::State& state) {
  using Mpc = AdaptiveMpc<4, 2, 2, P, M>;
  const auto sys = pendulum_model();
  const auto mpc = std::make_unique<Mpc>();
  if (mpc->configure(sys, paper_tuning()) != MpcStatus::Success) {
    state.SkipWithError("configure failed");
    return;
  }
  state.counters["sizeof_bytes"] = sizeof(Mpc);
  Matrix<4, 4> A;
  Matrix<4, 2> B;
  run_loop<P>(
      state, [&](long k, const auto& x, const auto& y_ref, const auto& u) -> const auto& {
        adapted_model(sys, theta_estimate(k), A, B);
        return mpc->step(A, B, x, y_ref, u);
      });
}

}  // namespace ampc::mpc_bench
