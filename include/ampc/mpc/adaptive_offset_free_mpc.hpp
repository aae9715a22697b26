#pragma once
/// @file
/// The adaptive MPC with disturbance rejection: eq. 8–10 and eq. 13–15 combined, for the joint
/// estimate x_e = [x; d; θ].

#include <ampc/mpc/detail/condensed_mpc.hpp>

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
class AdaptiveOffsetFreeMpc : public detail::CondensedMpc<Nx, Nu, Ny, Nd, P, M, Pc, Scalar> {
  using Base = detail::CondensedMpc<Nx, Nu, Ny, Nd, P, M, Pc, Scalar>;

 public:
  static constexpr int num_disturbances = Nd;  ///< Nd, the length of \f$\hat d\f$
  using Base::accepted_A;
  using Base::accepted_B;
  using Base::model_radius_bound;
  using Base::rejected_models;
  using Base::set_validity_policy;
  using Base::validity_policy;
  using typename Base::DisturbanceMatrix;
  using typename Base::DisturbanceVector;
  using typename Base::InputMatrix;
  using typename Base::InputVector;
  using typename Base::Model;
  using typename Base::OutputSequence;
  using typename Base::Result;
  using typename Base::StateMatrix;
  using typename Base::StateVector;
  using typename Base::Tuning;
  using typename Base::ValidityPolicy;

  /// Default QP settings; not configured (step returns the safe input with NotConfigured).
  AdaptiveOffsetFreeMpc() noexcept = default;
  /// @param settings iteration limit and tolerances of the bundled QP solver
  explicit AdaptiveOffsetFreeMpc(const QpSettings<Scalar>& settings) noexcept : Base(settings) {}

  /// Validates the tuning and builds the prediction and H for the nominal model (θ = 0).
  /// @param model  nominal model of eq. 4–5 (its C, D are used by every step)
  /// @param E      disturbance input matrix of eq. 13 (Nx×Nd), fixed
  /// @param tuning as for @ref AdaptiveMpc
  /// @return Success, InvalidWeights, InvalidLimits or InvalidModel (then not configured)
  [[nodiscard]] MpcStatus configure(const Model& model, const DisturbanceMatrix& E,
                                    const Tuning& tuning) noexcept {
    return Base::configure_model(model, E, tuning);
  }

  /// One control step with the current model and disturbance estimate.
  /// @param A      current \f$A(\hat\theta)\f$ (Nx×Nx)
  /// @param B      current \f$B(\hat\theta)\f$ (Nx×Nu)
  /// @param x      estimated state \f$\hat x_k\f$ (Nx)
  /// @param d      estimated disturbance \f$\hat d\f$ (Nd), held over the horizon
  /// @param y_ref  reference preview \f$Y_d\f$ (P·Ny)
  /// @param u_prev previous input \f$u_{k-1}\f$ (Nu)
  /// @return as @ref AdaptiveMpc::step
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const DisturbanceVector& d, const OutputSequence& y_ref,
                                   const InputVector& u_prev) noexcept {
    return Base::step_adapted(A, B, x, d, y_ref, u_prev);
  }
};

}  // namespace ampc
