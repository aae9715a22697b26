// Fuzz target: UnscentedKalmanFilter<3, 1, 2> on a parameter-estimating pendulum (state θ, ω
// and the stiffness k = g/l, the structure of eq. 11–12) with byte-chosen model constants,
// covariances, unscented parameters (α, β, κ) and a sequence of predict / update / step calls
// with arbitrary inputs and measurements. The models can overflow or return NaN for extreme
// states, which the filter must report, not store.
// Contract (fuzz/estimator_checks.hpp): named statuses; rejected calls change nothing;
// accepted ones keep x̂ and P finite, P symmetric PSD; no allocation; finite arguments
// outside the numeric domain give InvalidInput (a step with such a y changes nothing).
// Then (appended bytes) an EstimateProjection of the estimate, or of byte-built ẑ and P, onto
// three byte-built rows G z ≤ h (NaN, ±∞, empty sets by construction, zero rows), written back
// with set_state. Contract: configure refuses exactly the invalid sets; project gives a named
// status, allocates nothing and never a non-finite estimate; Success lies in the set (to a
// relative 1e-6) and leaves an estimate inside it unchanged; a failure returns ẑ; an empty set
// is never Success; set_state takes exactly the finite estimates.
#include <ampc/estimation/estimate_projection.hpp>
#include <ampc/estimation/unscented_kalman_filter.hpp>

#include <estimator_checks.hpp>
#include <fuzz_input.hpp>
#include <fuzz_support.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>

namespace {

using ampc::EstimationStatus;
using ampc::fuzz::FuzzInput;
using ampc::fuzz::require;

constexpr int Nx = 3, Nu = 1, Ny = 2;
using State = ampc::Vector<Nx>;
using Input = ampc::Vector<Nu>;

/// θ⁺ = θ + Δt ω, ω⁺ = ω + Δt (−k sin θ − c ω + b u), k⁺ = k (random walk through Q).
struct Process {
  double dt = 0.01, damping = 0.1, input_gain = 1.0;
  State operator()(const State& x, const Input& u) const noexcept {
    State next;
    next << x(0) + dt * x(1),
        x(1) + dt * (-x(2) * std::sin(x(0)) - damping * x(1) + input_gain * u(0)), x(2);
    return next;
  }
};

/// y = [l sin θ, l cos θ]: the sphere's horizontal and vertical offset (strongly nonlinear).
struct Measurement {
  double length = 0.5;
  ampc::Vector<Ny> operator()(const State& x, const Input&) const noexcept {
    return ampc::Vector<Ny>(length * std::sin(x(0)), length * std::cos(x(0)));
  }
};

using Filter = ampc::UnscentedKalmanFilter<Nx, Nu, Ny, Process, Measurement>;

/// Projects the filter's estimate (or a byte-built one) onto byte-built constraints and writes
/// it back (the constrained-estimation step after an update).
void check_projection(FuzzInput& in, Filter& filter) {
  constexpr int Nc = 3;
  ampc::LinearConstraints<Nc, Nx> c;
  for (int i = 0; i < Nc * Nx; ++i) c.G(i) = in.value(2.0);
  for (int i = 0; i < Nc; ++i) c.h(i) = in.value(2.0);
  const unsigned shape = in.choice(5);
  double gap = 0.0;  // > 0: rows 0 and 1 leave a gap of this width, the set is empty
  if (shape == 1 && c.G.row(0).allFinite() && std::isfinite(c.h(0))) {
    // Row 1 is the opposite half-space of row 0, shifted away: g z ≤ h and −g z ≤ −h − δ.
    c.G.row(1) = -c.G.row(0);
    gap = (1.0 + std::abs(in.number(1.0))) * (1.0 + std::abs(c.h(0)));
    c.h(1) = -c.h(0) - gap;
  } else if (shape == 2) {
    c.h(in.choice(Nc)) = ampc::infinity<double>;  // no constraint
  } else if (shape == 3) {
    c.G.row(in.choice(Nc)).setZero();  // 0 ≤ h: all or nothing
  }
  ampc::EstimateProjection<Nx, Nc> projection;
  const EstimationStatus configured = projection.configure(c);
  require(ampc::fuzz::is_named(to_string(configured)), "projection configure status named");
  require((configured == EstimationStatus::Success) == c.is_valid(),
          "projection configure refuses exactly the invalid sets");

  State z = filter.state();
  ampc::Matrix<Nx, Nx> P = filter.covariance();
  if (in.choice(2) == 1) {
    for (int i = 0; i < Nx; ++i) z(i) = in.value(3.0);
    P = ampc::fuzz::covariance<Nx>(in, 1.0);
  }
  ampc::fuzz::AllocationScope allocations;
  const EstimationStatus status = projection.project(z, P);
  require(allocations.count() == 0, "project allocates nothing");
  require(ampc::fuzz::is_named(to_string(status)), "project status named");
  const State& projected = projection.projected();
  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
    std::fprintf(stderr, "projection: configure %s, project %s, active %d, gap %g\n",
                 to_string(configured), to_string(status), projection.active_rows(), gap);
  }
  require(projected.allFinite(), "projected estimate finite");
  if (configured != EstimationStatus::Success) {
    require(status == EstimationStatus::NotConfigured, "unconfigured projection refuses");
  }
  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
    const Eigen::IOFormat full(Eigen::FullPrecision);
    std::cerr << "G =\n"
              << c.G.format(full) << "\nh = " << c.h.transpose().format(full)
              << "\nz = " << z.transpose().format(full) << "\nP =\n"
              << P.format(full) << "\nprojected = " << projected.transpose().format(full)
              << "\nG projected - h = " << (c.G * projected - c.h).transpose() << "\n";
  }
  if (status == EstimationStatus::Success) {
    // Empty beyond round-off: the gap dwarfs the tolerance the rows are held to at the scale of
    // ẑ and z̃ (a gap of 3 is invisible beside a row that forces z̃ to 1e114).
    const double size = z.cwiseAbs().maxCoeff() + projected.cwiseAbs().maxCoeff();
    const double row_norm = c.G.row(0).cwiseAbs().sum();
    const bool empty = gap > 0 && std::isfinite(c.h(1)) &&
                       gap > 1e-5 * (1.0 + std::abs(c.h(0)) + std::abs(c.h(1)) +
                                     (row_norm > 0 && size > 0 ? row_norm * size : 0.0));
    require(!empty, "an empty set is never Success");
    for (int i = 0; i < Nc; ++i) {
      if (!std::isfinite(c.h(i))) continue;
      // ‖G_i‖₁ and the size may overflow; ∞ times a zero one would be NaN.
      const double norm_i = c.G.row(i).cwiseAbs().sum();
      const double row_size = norm_i > 0 && size > 0 ? norm_i * size : 0.0;
      const double scale = 1.0 + std::abs(c.h(i)) + row_size;
      require(c.G.row(i).dot(projected) - c.h(i) <= 1e-6 * scale,
              "a projected estimate lies in the set");
    }
    if (c.contains(z)) require(projected == z, "an estimate inside the set is unchanged");
  } else if (z.allFinite()) {
    require(projected == z, "a failed projection returns the estimate");
  }
  const State before = filter.state();
  const EstimationStatus written = filter.set_state(projected);
  if (ampc::fuzz::outside_domain(projected)) {
    require(written == EstimationStatus::InvalidInput && filter.state() == before,
            "set_state refuses an estimate outside the domain and changes nothing");
    return;
  }
  require(written == EstimationStatus::Success && filter.state() == projected,
          "set_state takes a finite estimate in the domain");
  State bad = projected;
  bad(in.choice(Nx)) = std::numeric_limits<double>::quiet_NaN();
  require(filter.set_state(bad) == EstimationStatus::NonFiniteInput && filter.state() == projected,
          "set_state refuses a NaN estimate and changes nothing");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  Process f;
  Measurement h;
  if (in.choice(4) == 0) {
    f.dt = in.value(0.1);
    f.damping = in.value(1.0);
    f.input_gain = in.value(10.0);
    h.length = in.value(1.0);
  }
  Filter filter(f, h);
  ampc::UnscentedParameters<double> parameters;
  if (in.choice(4) == 0) {
    parameters.alpha = in.value(1.0);
    parameters.beta = in.value(3.0);
    parameters.kappa = in.value(3.0);
  }
  const ampc::Matrix<Nx, Nx> Q = ampc::fuzz::covariance<Nx>(in, 0.1);
  const ampc::Matrix<Ny, Ny> R = ampc::fuzz::covariance<Ny>(in, 0.1);
  const EstimationStatus configured = filter.configure(Q, R, parameters);
  require(ampc::fuzz::is_named(to_string(configured)), "configure status named");
  if (Q.allFinite() && R.allFinite() &&
      ampc::fuzz::any_outside_domain(Q, R, parameters.alpha, parameters.beta, parameters.kappa)) {
    require(configured == EstimationStatus::InvalidInput, "configure outside the domain");
  }
  require(filter.is_configured() == (configured == EstimationStatus::Success),
          "configure failure leaves the filter unconfigured");
  State x0;
  for (int i = 0; i < Nx; ++i) x0(i) = in.value(3.0);
  const ampc::Matrix<Nx, Nx> P0 = ampc::fuzz::covariance<Nx>(in, 1.0);
  const EstimationStatus reset = filter.reset(x0, P0);
  require(ampc::fuzz::is_named(to_string(reset)), "reset status named");
  if (x0.allFinite() && P0.allFinite() && ampc::fuzz::any_outside_domain(x0, P0)) {
    require(reset == EstimationStatus::InvalidInput, "reset outside the domain");
  }

  for (int k = 0; k < 12 && !in.empty(); ++k) {
    Input u;
    ampc::Vector<Ny> y;
    u(0) = in.value();
    for (int i = 0; i < Ny; ++i) y(i) = in.value(1.0);
    const unsigned op = in.choice(3);
    const EstimationStatus status = ampc::fuzz::checked_cycle_call(filter, op, u, y);
    if (op == 1 && ampc::succeeded(status)) ampc::fuzz::check_nis(filter);
  }
  check_projection(in, filter);
  return 0;
}
