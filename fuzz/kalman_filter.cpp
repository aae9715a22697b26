// Fuzz target: KalmanFilter<3, 1, 2> with byte-built models, covariances, initial estimates
// and a sequence of predict / update / step calls with arbitrary inputs and measurements
// (NaN, ±Inf, huge and denormal values included), sometimes in steady-state-gain mode.
// Contract (fuzz/estimator_checks.hpp): named statuses; rejected calls change nothing;
// accepted ones keep x̂ and P finite, P symmetric PSD; no allocation. Setup rejections must
// leave the filter unconfigured, and an unconfigured filter answers NotConfigured. Finite
// arguments outside the numeric domain give InvalidInput (a step with such a y rejects it
// before predicting, so nothing changes).
#include <ampc/estimation/kalman_filter.hpp>

#include <estimator_checks.hpp>
#include <fuzz_input.hpp>
#include <fuzz_support.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace {

using ampc::EstimationStatus;
using ampc::fuzz::FuzzInput;
using ampc::fuzz::require;

constexpr int Nx = 3, Nu = 1, Ny = 2;
using Filter = ampc::KalmanFilter<Nx, Nu, Ny>;

template <int R, int C>
void fill(FuzzInput& in, ampc::Matrix<R, C>& m, double scale) {
  for (int i = 0; i < R * C; ++i) m(i) = in.choice(16) == 0 ? in.value(scale) : in.number(scale);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  Filter::Model model;
  fill(in, model.A, 1.0);
  fill(in, model.B, 1.0);
  fill(in, model.C, 1.0);
  if (in.choice(2) == 0) fill(in, model.D, 1.0);
  model.dt = in.choice(8) == 0 ? in.value(0.1) : 0.01;
  const ampc::Matrix<Nx, Nx> Q = ampc::fuzz::covariance<Nx>(in, 0.3);
  const ampc::Matrix<Ny, Ny> R = ampc::fuzz::covariance<Ny>(in, 0.3);

  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
    const Eigen::IOFormat full(Eigen::FullPrecision);
    std::cerr << "A =\n"
              << model.A.format(full) << "\nB =\n"
              << model.B.format(full) << "\nC =\n"
              << model.C.format(full) << "\nD =\n"
              << model.D.format(full) << "\nQ =\n"
              << Q.format(full) << "\nR =\n"
              << R.format(full) << "\n";
  }
  Filter filter;
  const EstimationStatus configured = filter.configure(model, Q, R);
  require(ampc::fuzz::is_named(to_string(configured)), "configure status named");
  const bool finite_setup = model.is_finite() && Q.allFinite() && R.allFinite();
  if (finite_setup &&
      ampc::fuzz::any_outside_domain(model.A, model.B, model.C, model.D, model.dt, Q, R)) {
    require(configured == EstimationStatus::InvalidInput, "configure outside the domain");
  }
  require(filter.is_configured() == (configured == EstimationStatus::Success),
          "configure failure leaves the filter unconfigured");
  ampc::Vector<Nx> x0;
  for (int i = 0; i < Nx; ++i) x0(i) = in.value();
  const ampc::Matrix<Nx, Nx> P0 = ampc::fuzz::covariance<Nx>(in, 1.0);
  const EstimationStatus reset = filter.reset(x0, P0);
  require(ampc::fuzz::is_named(to_string(reset)), "reset status named");
  if (x0.allFinite() && P0.allFinite() && ampc::fuzz::any_outside_domain(x0, P0)) {
    require(reset == EstimationStatus::InvalidInput, "reset outside the domain");
  }
  if (!ampc::succeeded(reset)) {
    require(filter.state().isZero(0) && filter.covariance().isIdentity(0),
            "a rejected reset keeps the default estimate");
  }
  if (configured == EstimationStatus::Success && in.choice(4) == 0) {
    const EstimationStatus steady = filter.use_steady_state_gain(static_cast<int>(in.choice(64)));
    require(ampc::fuzz::is_named(to_string(steady)), "steady-state status named");
    require((filter.gain_mode() == ampc::KalmanGainMode::SteadyState) ==
                (steady == EstimationStatus::Success),
            "steady-state mode only after success");
  }

  for (int k = 0; k < 12 && !in.empty(); ++k) {
    Filter::InputVector u;
    Filter::OutputVector y;
    u(0) = in.value();
    for (int i = 0; i < Ny; ++i) y(i) = in.value();
    const unsigned op = in.choice(3);
    if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
      std::fprintf(stderr, "call %d: %s u = %.17g, y = (%.17g, %.17g)\n", k,
                   op == 0   ? "predict"
                   : op == 1 ? "update"
                             : "step",
                   u(0), y(0), y(1));
    }
    const EstimationStatus status = ampc::fuzz::checked_cycle_call(filter, op, u, y);
    // A successful update, or step (whose update succeeded): its NIS.
    if (op != 0 && status == EstimationStatus::Success) ampc::fuzz::check_nis(filter);
  }
  return 0;
}
