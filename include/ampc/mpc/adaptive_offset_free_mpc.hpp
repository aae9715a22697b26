#pragma once
/// @file
/// The adaptive MPC with disturbance rejection: eq. 8–10 and eq. 13–15 combined, for the joint
/// estimate x_e = [x; d; θ].

#include <ampc/mpc/argument_sizes.hpp>
#include <ampc/mpc/condensed_mpc.hpp>

namespace ampc {

/// Condensed MPC on \f$x_{k+1} = A(\hat\theta) x_k + B(\hat\theta) u_k + E \hat d\f$,
/// \f$y_k = C x_k + D u_k\f$: the adaptive MPC's model update (eq. 8–10, H(θ) rebuilt every
/// step, see @ref AdaptiveMpc) with the disturbance estimate of eq. 13–15 held over the horizon
/// (see @ref OffsetFreeMpc). A force is then explained as a force (d̂) and a model error as
/// parameters (θ̂): the estimator does not have to bend θ̂ to fit a disturbance.
///
/// Pair it with a UKF on the joint model `with_disturbance(parameter_model, E)`
/// (<ampc/estimation/parameter_augmented_model.hpp>), whose state is [x; d; θ]: pass the top
/// Nx×Nx block of its `A(θ̂)`, the top Nx rows of `B(θ̂)`, \f$\hat x\f$ and \f$\hat d\f$.
///
/// The model validity policy, the failure policy, limits and soft limits are as for
/// @ref AdaptiveMpc; with A, B fixed at the configured model every step equals
/// @ref OffsetFreeMpc.
/// @tparam Nd number of disturbances (columns of E)
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar = double, int Pc = 0>
class AdaptiveOffsetFreeMpc : public CondensedMpc<Nx, Nu, Ny, Nd, P, M, Scalar, Pc> {
  using Base = CondensedMpc<Nx, Nu, Ny, Nd, P, M, Scalar, Pc>;

 public:
  static constexpr int num_disturbances = Nd;  ///< Nd, the length of \f$\hat d\f$
  using Base::Base;                            ///< default or given QP settings; not configured
  // The engine's types of the signatures below (documented on CondensedMpc).
  using typename Base::DisturbanceMatrix, typename Base::DisturbanceVector,
      typename Base::InputMatrix, typename Base::InputVector, typename Base::Model,
      typename Base::OutputSequence, typename Base::Result, typename Base::StateMatrix,
      typename Base::StateVector, typename Base::Tuning;

  /// Validates the tuning and builds the prediction (with Ξ) and H for the nominal model.
  /// @param model  nominal model; its C and D are used by every step
  /// @param E      disturbance input matrix (Nx×Nd), constant
  /// @param tuning as for @ref OffsetFreeMpc::configure
  /// @return Success, InvalidInput (an entry outside the `NumericDomain`), InvalidWeights,
  ///         InvalidLimits or InvalidModel (then not configured)
  [[nodiscard]] MpcStatus configure(const Model& model, const DisturbanceMatrix& E,
                                    const Tuning& tuning) noexcept {
    return Base::configure(model, E, tuning);
  }

  /// One step with the adapted model (A(θ̂), B(θ̂)) and the disturbance estimate d̂, from the
  /// controller's last input.
  /// @return as @ref AdaptiveMpc::step; NaN/Inf in d gives NonFiniteInput with the safe input
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const DisturbanceVector& d,
                                   const OutputSequence& y_ref) noexcept {
    return Base::step(A, B, x, d, y_ref);
  }
  /// As above from the input @p u_prev that was really applied at k−1 (Nu).
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const DisturbanceVector& d, const OutputSequence& y_ref,
                                   const InputVector& u_prev) noexcept {
    return Base::step(A, B, x, d, y_ref, u_prev);
  }
  /// Arguments whose state or reference has the wrong size stop the build with a message that
  /// says which and why (detail::reject_step_argument_sizes); never called.
  template <typename State, typename Reference, typename... Input>
  requires detail::wrong_step_argument_sizes<State, Reference, Nx, P, Ny>
  const Result& step(const StateMatrix&, const InputMatrix&, const State&, const DisturbanceVector&,
                     const Reference&, const Input&...) noexcept {
    detail::reject_step_argument_sizes<State, Reference, Nx, P, Ny>();
    return Base::result();
  }
};

}  // namespace ampc
