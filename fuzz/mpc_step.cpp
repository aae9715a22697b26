// Fuzz target: one step of each MPC (LinearMpc, OffsetFreeMpc, AdaptiveMpc) at Nx = 2, Nu = 1,
// Ny = 1, P = 10, M = 3, with byte-built models and tunings (usually valid, sometimes special
// values) and arbitrary state, disturbance, adapted (A, B), reference and previous input. The
// controllers live across inputs, so each step also starts from an unrelated warm start.
// Contract: the status is a named value; u is finite for every status; Success means u is
// within [u_min, u_max] and one move [du_min, du_max] from u_prev; a failure with a finite
// u_prev inside the box returns the safe input, which satisfies both limits too; step
// allocates nothing.
#include <ampc/mpc/mpc.hpp>

#include <fuzz_input.hpp>
#include <fuzz_support.hpp>

#include <cmath>
#include <utility>

namespace {

using ampc::fuzz::FuzzInput;
using ampc::fuzz::require;

constexpr int Nx = 2, Nu = 1, Ny = 1, Nd = 1, P = 10, M = 3;
using Linear = ampc::LinearMpc<Nx, Nu, Ny, P, M>;
using OffsetFree = ampc::OffsetFreeMpc<Nx, Nu, Ny, Nd, P, M>;
using Adaptive = ampc::AdaptiveMpc<Nx, Nu, Ny, P, M>;
using Tuning = Linear::Tuning;

double maybe_special(FuzzInput& in, double scale) {
  return in.choice(16) == 0 ? in.value(scale) : in.number(scale);
}

template <int R, int C>
ampc::Matrix<R, C> matrix(FuzzInput& in, double scale) {
  ampc::Matrix<R, C> m;
  for (int i = 0; i < R * C; ++i) m(i) = maybe_special(in, scale);
  return m;
}

/// The contract of one step result for the limits it was configured with.
template <typename Result>
void check_step(const Result& r, const Tuning& tuning, const ampc::Vector<Nu>& u_prev,
                bool configured) {
  require(ampc::fuzz::is_named(ampc::to_string(r.status)), "MPC status named");
  require(ampc::fuzz::is_named(ampc::to_string(r.qp_status)), "QP status named");
  require(r.u.allFinite(), "u finite");
  if (!configured) {
    require(r.status == ampc::MpcStatus::NotConfigured, "unconfigured controller refuses");
    return;
  }
  const auto& l = tuning.input_limits;
  const bool prev_inside = u_prev.allFinite() && (u_prev.array() >= l.u_min.array()).all() &&
                           (u_prev.array() <= l.u_max.array()).all();
  if (r.status != ampc::MpcStatus::Success && !prev_inside) return;
  const double tol = 1e-6 * (1.0 + l.u_max.cwiseAbs().maxCoeff() + l.u_min.cwiseAbs().maxCoeff());
  require(
      (r.u.array() >= l.u_min.array() - tol).all() && (r.u.array() <= l.u_max.array() + tol).all(),
      "u within [u_min, u_max]");
  const ampc::Vector<Nu> du = r.u - u_prev;
  require(
      (du.array() >= l.du_min.array() - tol).all() && (du.array() <= l.du_max.array() + tol).all(),
      "u within one move of u_prev");
}

/// The three controllers, kept from round to round within an input.
struct Controllers {
  Linear linear;
  OffsetFree offset_free;
  Adaptive adaptive;
};

/// One round: configure every controller on a model from the bytes and take one step (warm
/// from the previous round's QP when the configuration keeps it).
void configure_and_step(FuzzInput& in, Controllers& controllers) {
  auto& [linear, offset_free, adaptive] = controllers;

  Linear::Model model;
  model.A = ampc::Matrix<Nx, Nx>::Identity() + matrix<Nx, Nx>(in, 0.2);
  model.B = matrix<Nx, Nu>(in, 1.0);
  model.C = matrix<Ny, Nx>(in, 1.0);
  model.D.setZero();
  model.dt = 0.01;
  Tuning tuning;
  tuning.Q(0, 0) = std::abs(maybe_special(in, 10.0));
  tuning.R(0, 0) = std::abs(maybe_special(in, 1.0));
  const double u_centre = in.number(0.5), u_width = std::abs(maybe_special(in, 1.0));
  tuning.input_limits.u_min(0) = u_centre - u_width;
  tuning.input_limits.u_max(0) = u_centre + u_width;
  tuning.input_limits.du_min(0) = -std::abs(maybe_special(in, 0.3));
  tuning.input_limits.du_max(0) = std::abs(maybe_special(in, 0.3));
  if (in.choice(8) == 0) std::swap(tuning.input_limits.u_min, tuning.input_limits.u_max);
  const ampc::Matrix<Nx, Nd> E = matrix<Nx, Nd>(in, 1.0);

  const bool linear_ok = linear.configure(model, tuning) == ampc::MpcStatus::Success;
  const bool offset_free_ok = offset_free.configure(model, E, tuning) == ampc::MpcStatus::Success;
  const bool adaptive_ok = adaptive.configure(model, tuning) == ampc::MpcStatus::Success;

  const ampc::Vector<Nx> x = matrix<Nx, 1>(in, 5.0);
  const ampc::Vector<Nd> d = matrix<Nd, 1>(in, 1.0);
  Linear::OutputSequence y_ref;
  const double level = maybe_special(in, 2.0), slope = in.number(0.2);
  for (int j = 0; j < Ny * P; ++j) y_ref(j) = level + slope * j;
  ampc::Vector<Nu> u_prev;
  u_prev(0) = in.choice(2) == 0 ? u_centre + in.number(1.0) * u_width : maybe_special(in, 2.0);
  const ampc::Matrix<Nx, Nx> A_adapted = model.A + matrix<Nx, Nx>(in, 0.05);
  const ampc::Matrix<Nx, Nu> B_adapted = model.B + matrix<Nx, Nu>(in, 0.2);

  ampc::fuzz::AllocationScope allocations;
  const auto& r_linear = linear.step(x, y_ref, u_prev);
  require(allocations.count() == 0, "LinearMpc::step allocates nothing");
  check_step(r_linear, tuning, u_prev, linear_ok);

  allocations = ampc::fuzz::AllocationScope{};
  const auto& r_offset_free = offset_free.step(x, d, y_ref, u_prev);
  require(allocations.count() == 0, "OffsetFreeMpc::step allocates nothing");
  check_step(r_offset_free, tuning, u_prev, offset_free_ok);

  allocations = ampc::fuzz::AllocationScope{};
  const auto& r_adaptive = adaptive.step(A_adapted, B_adapted, x, y_ref, u_prev);
  require(allocations.count() == 0, "AdaptiveMpc::step allocates nothing");
  check_step(r_adaptive, tuning, u_prev, adaptive_ok);
}

}  // namespace

/// An input is a sequence of up to three rounds on the same controllers, so that stale warm
/// starts from an unrelated model are exercised; the controllers start fresh for every input,
/// so that a finding replays from its input alone.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Controllers controllers;
  FuzzInput in(data, size);
  for (int round = 0; round < 3 && (round == 0 || !in.empty()); ++round) {
    configure_and_step(in, controllers);
  }
  return 0;
}
