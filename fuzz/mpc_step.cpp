// Fuzz target: one step of each MPC (LinearMpc, OffsetFreeMpc, AdaptiveMpc) at Nx = 2, Nu = 1,
// Ny = 1, P = 10, M = 3, with byte-built models and tunings (usually valid, sometimes special
// values) and arbitrary state, disturbance, adapted (A, B), reference and previous input. The
// controllers live across inputs, so each step also starts from an unrelated warm start.
// Contract: the status is a named value; u is finite for every status; Success means u is
// within [u_min, u_max] and one move [du_min, du_max] from u_prev; a failure with a finite
// u_prev inside the box returns the safe input, which satisfies both limits too; step
// allocates nothing. Finite data outside the numeric domain gives InvalidInput (configure:
// whatever else is wrong; step: after the NaN checks, the adaptive one after its NonFinite
// model check).
// The adaptive MPC's model validity guard (appended bytes of a round): the adapted model may be
// made unstable, non-finite or overflowing, and the policy disabled, replaced by a random one
// (valid or not) or given a box. Contract: a non-finite model is InvalidModel (NonFinite); a
// rejected model (Unstable, OutsideBox) is counted and gives exactly the step of the LinearMpc
// configured with the same nominal model in the same round; the nominal model always passes
// its own check; the radius bound is finite and positive; an accepted model becomes the
// fallback.
#include <ampc/mpc/mpc.hpp>

#include <fuzz_input.hpp>
#include <fuzz_support.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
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
void check_step(const char* name, const Result& r, const Tuning& tuning,
                const ampc::Vector<Nu>& u_prev, bool configured, bool outside_domain) {
  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
    const auto& l = tuning.input_limits;
    std::fprintf(stderr,
                 "%s: %s (QP %s, %d iterations), u_prev %.17g, u %.17g, u in [%.17g, %.17g], "
                 "du in [%.17g, %.17g], Q %.17g, R %.17g\n",
                 name, ampc::to_string(r.status), ampc::to_string(r.qp_status), r.iterations,
                 u_prev(0), r.u(0), l.u_min(0), l.u_max(0), l.du_min(0), l.du_max(0),
                 tuning.Q(0, 0), tuning.R(0, 0));
  }
  require(ampc::fuzz::is_named(ampc::to_string(r.status)), "MPC status named");
  require(ampc::fuzz::is_named(ampc::to_string(r.qp_status)), "QP status named");
  require(r.u.allFinite(), "u finite");
  if (!configured) {
    require(r.status == ampc::MpcStatus::NotConfigured, "unconfigured controller refuses");
    return;
  }
  if (outside_domain) {
    require(r.status == ampc::MpcStatus::InvalidInput, "a step outside the domain");
  }
  const auto& l = tuning.input_limits;
  const bool prev_inside = u_prev.allFinite() && (u_prev.array() >= l.u_min.array()).all() &&
                           (u_prev.array() <= l.u_max.array()).all();
  if (r.status != ampc::MpcStatus::Success && !prev_inside) return;
  const double tol = 1e-6 * (1.0 + l.u_max.cwiseAbs().maxCoeff() + l.u_min.cwiseAbs().maxCoeff());
  require(
      (r.u.array() >= l.u_min.array() - tol).all() && (r.u.array() <= l.u_max.array() + tol).all(),
      "u within [u_min, u_max]");
  // The move u − u_prev is rounded at u_prev's magnitude: a few ulps of it are representation.
  const double move_tol =
      tol + 8 * std::numeric_limits<double>::epsilon() * u_prev.cwiseAbs().maxCoeff();
  const ampc::Vector<Nu> du = r.u - u_prev;
  require((du.array() >= l.du_min.array() - move_tol).all() &&
              (du.array() <= l.du_max.array() + move_tol).all(),
          "u within one move of u_prev");
}

/// The contract of the model validity guard for one adaptive step, the first since its
/// configure (one step per round), beside the LinearMpc configured with the same nominal model.
template <typename Result>
void check_guard(const Adaptive& adaptive, const Result& r, const Result& r_linear,
                 const Linear::Model& model, const ampc::Matrix<Nx, Nx>& A,
                 const ampc::Matrix<Nx, Nu>& B, bool configured, bool linear_configured,
                 long rejected_before) {
  const char* verbose = std::getenv("AMPC_FUZZ_VERBOSE");
  if (verbose != nullptr) {
    std::fprintf(stderr, "adaptive: %s, model %s, rejected %ld, bound %g\n",
                 ampc::to_string(r.status), ampc::to_string(r.model_check),
                 adaptive.rejected_models(), adaptive.model_radius_bound());
  }
  if (!configured) return;
  require(ampc::fuzz::is_named(ampc::to_string(r.model_check)), "model check named");
  const double bound = adaptive.model_radius_bound();
  require(std::isfinite(bound) && bound > 0, "radius bound finite and positive");
  require(adaptive.validity_policy().check(model.A, model.B, model.A, model.B, bound) ==
              ampc::ModelCheck::Accepted,
          "the nominal model passes its own check");
  require(adaptive.accepted_A().allFinite() && adaptive.accepted_B().allFinite(),
          "the fallback model is finite");
  const bool finite = A.allFinite() && B.allFinite();
  if (!finite) {
    require(
        r.status == ampc::MpcStatus::InvalidModel && r.model_check == ampc::ModelCheck::NonFinite,
        "a non-finite model is InvalidModel (NonFinite)");
  }
  // InvalidInput refuses the step before the verdict is used: not counted, nothing to compare.
  const bool rejected =
      r.status != ampc::MpcStatus::InvalidInput && (r.model_check == ampc::ModelCheck::Unstable ||
                                                    r.model_check == ampc::ModelCheck::OutsideBox);
  require(adaptive.rejected_models() == rejected_before + (rejected ? 1 : 0),
          "rejected models are counted");
  if (rejected) {
    // Configured this round with the nominal model, never accepted another: the fallback is
    // the nominal model, and the step is the LinearMpc's step bit for bit.
    require(adaptive.accepted_A() == model.A && adaptive.accepted_B() == model.B,
            "the fallback after configure is the nominal model");
    require(linear_configured, "LinearMpc configured like the adaptive one");
    require(r.status == r_linear.status && r.u == r_linear.u && r.delta_u == r_linear.delta_u,
            "a rejected model gives the LinearMpc step of the fallback model");
  }
  if (r.model_check == ampc::ModelCheck::Accepted && r.status == ampc::MpcStatus::Success) {
    require(adaptive.accepted_A() == A && adaptive.accepted_B() == B,
            "an accepted model becomes the fallback");
  }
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

  const ampc::MpcStatus linear_setup = linear.configure(model, tuning);
  const ampc::MpcStatus offset_free_setup = offset_free.configure(model, E, tuning);
  const ampc::MpcStatus adaptive_setup = adaptive.configure(model, tuning);
  const auto& limits = tuning.input_limits;
  const bool setup_outside =
      ampc::fuzz::any_outside_domain(model.A, model.B, model.C, model.D, tuning.Q, tuning.R,
                                     limits.u_min, limits.u_max, limits.du_min, limits.du_max);
  if (setup_outside) {
    require(linear_setup == ampc::MpcStatus::InvalidInput &&
                adaptive_setup == ampc::MpcStatus::InvalidInput,
            "configure outside the domain");
  }
  if (setup_outside || ampc::fuzz::outside_domain(E)) {
    require(offset_free_setup == ampc::MpcStatus::InvalidInput, "configure outside the domain");
  }
  const bool linear_ok = linear_setup == ampc::MpcStatus::Success;
  const bool offset_free_ok = offset_free_setup == ampc::MpcStatus::Success;
  const bool adaptive_ok = adaptive_setup == ampc::MpcStatus::Success;

  const ampc::Vector<Nx> x = matrix<Nx, 1>(in, 5.0);
  const ampc::Vector<Nd> d = matrix<Nd, 1>(in, 1.0);
  Linear::OutputSequence y_ref;
  const double level = maybe_special(in, 2.0), slope = in.number(0.2);
  for (int j = 0; j < Ny * P; ++j) y_ref(j) = level + slope * j;
  ampc::Vector<Nu> u_prev;
  u_prev(0) = in.choice(2) == 0 ? u_centre + in.number(1.0) * u_width : maybe_special(in, 2.0);
  ampc::Matrix<Nx, Nx> A_adapted = model.A + matrix<Nx, Nx>(in, 0.05);
  ampc::Matrix<Nx, Nu> B_adapted = model.B + matrix<Nx, Nu>(in, 0.2);

  // The validity guard; an exhausted input reads 0 everywhere: default policy, model as above.
  Adaptive::ValidityPolicy policy = adaptive.validity_policy();
  bool replace_policy = false;
  switch (in.choice(8)) {
    case 1:  // unstable: A scaled by 1.01–3.5
      A_adapted *= 1.01 + std::abs(in.number(2.5));
      break;
    case 2:  // a NaN/Inf/huge entry in A or B (in-domain inputs: huge within the domain)
      if (in.choice(2) == 0) {
        A_adapted(in.choice(Nx * Nx)) = in.value(in.hostile() ? 1e300 : 1e150);
      } else {
        B_adapted(in.choice(Nx * Nu)) = in.value(in.hostile() ? 1e300 : 1e150);
      }
      break;
    case 3:  // overflowing prediction from a finite model (B Θ … overflows within the domain)
      B_adapted *= in.hostile() ? 1e200 : 1e150;
      break;
    case 4:  // policy disabled
      policy.enabled = in.choice(2) == 0;
      replace_policy = true;
      break;
    case 5:  // random policy, possibly invalid, with a box
      policy.enabled = in.choice(4) != 0;
      policy.max_spectral_radius = maybe_special(in, 2.0);
      for (int i = 0; i < Nx * Nx; ++i) policy.max_state_deviation(i) = maybe_special(in, 0.1);
      for (int i = 0; i < Nx * Nu; ++i) policy.max_input_deviation(i) = maybe_special(in, 0.3);
      replace_policy = true;
      break;
    default:
      break;
  }
  if (replace_policy) {
    const Adaptive::ValidityPolicy before = adaptive.validity_policy();
    const bool taken = adaptive.set_validity_policy(policy);
    require(taken == policy.is_valid(), "set_validity_policy takes exactly the valid policies");
    if (!taken) {
      require(adaptive.validity_policy().max_spectral_radius == before.max_spectral_radius &&
                  adaptive.validity_policy().enabled == before.enabled,
              "a refused policy changes nothing");
    }
  }

  // Outside the domain with finite data (NaN is NonFiniteInput first); the adaptive step
  // judges its arguments after the model's NonFinite check, whatever else is NaN.
  const bool finite_arguments = x.allFinite() && y_ref.allFinite() && u_prev.allFinite();
  const bool arguments_outside = ampc::fuzz::any_outside_domain(x, y_ref, u_prev);
  ampc::fuzz::AllocationScope allocations;
  const auto& r_linear = linear.step(x, y_ref, u_prev);
  require(allocations.count() == 0, "LinearMpc::step allocates nothing");
  check_step("linear", r_linear, tuning, u_prev, linear_ok, finite_arguments && arguments_outside);

  allocations = ampc::fuzz::AllocationScope{};
  const auto& r_offset_free = offset_free.step(x, d, y_ref, u_prev);
  require(allocations.count() == 0, "OffsetFreeMpc::step allocates nothing");
  check_step(
      "offset-free", r_offset_free, tuning, u_prev, offset_free_ok,
      finite_arguments && d.allFinite() && (arguments_outside || ampc::fuzz::outside_domain(d)));

  const long rejected_before = adaptive.rejected_models();
  allocations = ampc::fuzz::AllocationScope{};
  const auto& r_adaptive = adaptive.step(A_adapted, B_adapted, x, y_ref, u_prev);
  require(allocations.count() == 0, "AdaptiveMpc::step allocates nothing");
  check_step("adaptive", r_adaptive, tuning, u_prev, adaptive_ok,
             A_adapted.allFinite() && B_adapted.allFinite() &&
                 (arguments_outside || ampc::fuzz::any_outside_domain(A_adapted, B_adapted)));
  check_guard(adaptive, r_adaptive, r_linear, model, A_adapted, B_adapted, adaptive_ok, linear_ok,
              rejected_before);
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
