// Per-sample cost of the estimators at the pendulum's sizes (Nx = 4, Nu = 2, Ny = 2):
// - KalmanFilter step (predict + Joseph update), time-varying and steady-state gain, Nx = 4;
// - the disturbance-augmented KalmanFilter, Nx + Nd = 4 + 3 = 7, time-varying;
// - UnscentedKalmanFilter step on the 10-state parameter-augmented model of eq. 10-12
//   (21 sigma points, two Cholesky factorizations per step).
// Measurements come from a simulated plant, replayed from a 1024-sample buffer. Medians over
// repetitions; the machine is a shared 2-core box, so expect noise.
#include <ampc/core/discretize.hpp>
#include <ampc/estimation/estimation.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <random>

namespace {

constexpr int samples = 1024;

// Two damped oscillators driven on their accelerations, positions measured with feedthrough.
ampc::DiscreteStateSpace<4, 2, 2> plant_model() {
  ampc::StateSpace<4, 2, 2> sys;
  sys.A << 0, 0, 1, 0, 0, 0, 0, 1, -4, 0, -0.4, 0, 0, -9, 0, -0.6;
  sys.B << 0, 0, 0, 0, 4, 0, 0, 9;
  sys.C << 1, 0, 0, 0, 0, 1, 0, 0;
  sys.D << 0.3, 0, 0, -0.2;
  return ampc::discretize_zoh(sys, 0.05).value;
}

struct Data {
  std::array<ampc::Vector<2>, samples> y;
  std::array<ampc::Vector<2>, samples> u;
};

// Samples of the plant with parameters theta in the eq. 10 structure (zero: nominal).
Data simulate(const ampc::Vector<6>& theta) {
  const auto model = ampc::make_acceleration_parameter_model(plant_model());
  const auto plant = model.system(theta);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> input(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1e-2);
  Data data;
  ampc::Vector<4> x = ampc::Vector<4>::Zero();
  for (int k = 0; k < samples; ++k) {
    data.u[k] = ampc::Vector<2>(input(rng), input(rng));
    data.y[k] = plant.output(x, data.u[k]) + ampc::Vector<2>(noise(rng), noise(rng));
    x = plant.next_state(x, data.u[k]);
  }
  return data;
}

template <typename Filter>
void run(benchmark::State& state, Filter& filter, const Data& data) {
  int k = 0;
  int failures = 0;
  for (auto _ : state) {
    const ampc::EstimationStatus status = filter.step(data.y[k], data.u[k]);
    failures += ampc::succeeded(status) ? 0 : 1;
    benchmark::DoNotOptimize(filter.state().data());
    k = (k + 1) % samples;
  }
  if (failures > 0) state.SkipWithError("a filter step failed");
}

void BM_KalmanStep4(benchmark::State& state) {
  const Data data = simulate(ampc::Vector<6>::Zero());
  ampc::KalmanFilter<4, 2, 2> kf;
  if (kf.configure(plant_model(), 1e-4 * ampc::Matrix<4, 4>::Identity(),
                   1e-4 * ampc::Matrix<2, 2>::Identity()) != ampc::EstimationStatus::Success) {
    state.SkipWithError("configure failed");
    return;
  }
  if (state.range(0) == 1 && kf.use_steady_state_gain() != ampc::EstimationStatus::Success) {
    state.SkipWithError("DARE failed");
    return;
  }
  run(state, kf, data);
}

void BM_DisturbanceKalmanStep7(benchmark::State& state) {
  const Data data = simulate(ampc::Vector<6>::Zero());
  const auto sys = plant_model();
  ampc::Matrix<4, 3> e = ampc::Matrix<4, 3>::Zero();
  e.bottomLeftCorner<2, 2>() = sys.B.bottomRows<2>();
  e(0, 2) = 1.0;
  ampc::KalmanFilter<7, 2, 2> kf;
  if (kf.configure(ampc::augment_with_disturbance(sys, e), 1e-4 * ampc::Matrix<7, 7>::Identity(),
                   1e-4 * ampc::Matrix<2, 2>::Identity()) != ampc::EstimationStatus::Success) {
    state.SkipWithError("configure failed");
    return;
  }
  run(state, kf, data);
}

void BM_UkfParameterStep10(benchmark::State& state) {
  ampc::Vector<6> theta;
  theta << -0.04, -0.06, 0.03, -0.02, 0.05, -0.08;
  const Data data = simulate(theta);
  const auto model = ampc::make_acceleration_parameter_model(plant_model());
  auto ukf = ampc::make_unscented_kalman_filter<10, 2, 2>(model.process(), model.measurement());
  const ampc::Matrix<10, 10> q =
      ampc::augmented_covariance(ampc::Matrix<4, 4>(1e-4 * ampc::Matrix<4, 4>::Identity()),
                                 ampc::Matrix<6, 6>(1e-8 * ampc::Matrix<6, 6>::Identity()));
  if (ukf.configure(q, 1e-4 * ampc::Matrix<2, 2>::Identity()) != ampc::EstimationStatus::Success) {
    state.SkipWithError("configure failed");
    return;
  }
  run(state, ukf, data);
}

}  // namespace

BENCHMARK(BM_KalmanStep4)
    ->ArgName("steady_state")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kNanosecond)
    ->MinTime(0.2)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_DisturbanceKalmanStep7)
    ->Unit(benchmark::kNanosecond)
    ->MinTime(0.2)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_UkfParameterStep10)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.2)
    ->Repetitions(10)
    ->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
