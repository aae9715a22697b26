#pragma once
/// @file
/// The MPC with disturbance rejection of the paper (eq. 13–15): offset-free tracking with an
/// estimated disturbance.

#include <ampc/mpc/argument_sizes.hpp>
#include <ampc/mpc/condensed_mpc.hpp>

namespace ampc {

/// Condensed linear MPC on the disturbance model (eq. 13–14)
/// \f$x_{k+1} = A x_k + B u_k + E d_k,\; y_k = C x_k + D u_k\f$: the cost of eq. 6 with the
/// outputs predicted for the estimate \f$\hat d\f$ held constant over the horizon, i.e. the
/// QP of eq. 15, whose linear term gains \f$F_d^T \hat d\f$ (here \f$\Theta^T \bar Q\, \Xi \hat
/// d\f$ inside the gradient). H is constant (the model does not depend on d), factorized once.
///
/// Pair it with a Kalman filter on the augmented model of eq. 16–17
/// (`augment_with_disturbance(sys, E)` in <ampc/estimation/disturbance_model.hpp>): pass
/// \f$\hat x\f$ = `state().head<Nx>()` and \f$\hat d\f$ = `state().tail<Nd>()` of its latest
/// update. (The paper writes \f$d_{k-1}\f$ in eq. 15; the filtered estimate at k is the same
/// quantity one update later.) With Nd ≤ Ny and the augmented pair observable, a constant
/// disturbance or model mismatch leaves no steady-state tracking error: at rest the gradient
/// \f$\Theta^T \bar Q (Y - Y_d)\f$ vanishes only for y = y_d.
///
/// Everything else (limits, soft limits, failure policy, sizes) is as for @ref LinearMpc.
/// @tparam Nd number of disturbances (columns of E)
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar = double, int Pc = 0>
class OffsetFreeMpc : public CondensedMpc<Nx, Nu, Ny, Nd, P, M, Scalar, Pc> {
  using Base = CondensedMpc<Nx, Nu, Ny, Nd, P, M, Scalar, Pc>;

 public:
  static constexpr int num_disturbances = Nd;  ///< Nd, the length of \f$\hat d\f$
  using Base::Base;                            ///< default or given QP settings; not configured
  // The engine's types of the signatures below (documented on CondensedMpc).
  using typename Base::DisturbanceMatrix, typename Base::DisturbanceVector,
      typename Base::InputVector, typename Base::Model, typename Base::OutputSequence,
      typename Base::Result, typename Base::StateVector, typename Base::Tuning;

  /// Validates the tuning, builds Ψ, Γ, Θ, Ξ and H, and factorizes H.
  /// @param model  discrete model of eq. 13–14 without the disturbance term
  /// @param E      disturbance input matrix of eq. 13 (Nx×Nd); E = B models input disturbances
  /// @param tuning Q (Ny×Ny) and R (Nu×Nu) of eq. 6, input and Δu limits, the output window
  ///               (and the soft output limits when Pc > 0)
  /// @return Success, InvalidInput (an entry outside the `NumericDomain`), InvalidWeights,
  ///         InvalidLimits or InvalidModel (then not configured)
  [[nodiscard]] MpcStatus configure(const Model& model, const DisturbanceMatrix& E,
                                    const Tuning& tuning) noexcept {
    return Base::configure(model, E, tuning);
  }

  /// One control step (eq. 15) from the controller's last input.
  /// @param x      estimated state \f$\hat x_k\f$ (Nx)
  /// @param d      estimated disturbance \f$\hat d\f$ (Nd), held over the horizon
  /// @param y_ref  reference preview \f$Y_d\f$ (P·Ny)
  /// @return as @ref LinearMpc::step; NaN/Inf in d gives NonFiniteInput with the safe input
  [[nodiscard]] const Result& step(const StateVector& x, const DisturbanceVector& d,
                                   const OutputSequence& y_ref) noexcept {
    return Base::step(x, d, y_ref);
  }
  /// As above from the input @p u_prev that was really applied at k−1 (Nu).
  [[nodiscard]] const Result& step(const StateVector& x, const DisturbanceVector& d,
                                   const OutputSequence& y_ref,
                                   const InputVector& u_prev) noexcept {
    return Base::step(x, d, y_ref, u_prev);
  }
  /// Arguments whose state or reference has the wrong size stop the build with a message that
  /// says which and why (detail::reject_step_argument_sizes); never called.
  template <typename State, typename Reference, typename... Input>
  requires detail::wrong_step_argument_sizes<State, Reference, Nx, P, Ny>
  const Result& step(const State&, const DisturbanceVector&, const Reference&,
                     const Input&...) noexcept {
    detail::reject_step_argument_sizes<State, Reference, Nx, P, Ny>();
    return Base::result();
  }
};

}  // namespace ampc
