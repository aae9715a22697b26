#pragma once
/// @file
/// The adaptive MPC of the paper (eq. 8–10): the prediction model, and with it H(θ) and F(θ),
/// is updated every step.

#include <ampc/mpc/argument_sizes.hpp>
#include <ampc/mpc/condensed_mpc.hpp>

namespace ampc {

/// Condensed linear MPC whose model \f$x_{k+1} = A(\hat\theta) x_k + B(\hat\theta) u_k\f$,
/// \f$y_k = C x_k + D u_k\f$ (eq. 8–9) changes every step: each @ref step rebuilds the
/// prediction from the Markov parameters of (A, B) (P+s block products), rebuilds
/// \f$H(\theta)\f$ by the Toeplitz recursion of @ref condensed_hessian (O(P·M) block products,
/// reusing C, D, the weights and the constant parts of the QP), refactorizes it, and solves the
/// QP warm-started from the previous working set. \f$F(\theta)\f$ is never formed: the gradient
/// \f$\Theta(\theta)^T \bar Q (\Psi(\theta) x_k + \Gamma(\theta) u_{k-1} - Y_d)\f$ is computed
/// from the same prediction. C and D are fixed at @ref configure (eq. 9).
///
/// Pair it with the UKF on the parameter-augmented model (eq. 11–12,
/// `ParameterAugmentedModel` in <ampc/estimation/parameter_augmented_model.hpp>): pass
/// `model.A(θ̂)`, `model.B(θ̂)` and \f$\hat x\f$ = `ParameterAugmentedModel::state(ukf.state())`.
///
/// **Model validity.** Before a model is used it is checked by the @ref ModelValidityPolicy
/// (on by default: spectral radius below 1 + 1e-4, optional box around the nominal model). A
/// rejected model is not used: the step predicts with the last accepted model (its H and
/// factorization are kept), returns Success if the QP solves, and reports the rejection in
/// `MpcResult::model_check`; `rejected_models()` counts them. An estimator that fits a force
/// pulse as parameters thus cannot make the MPC predict with an unstable model.
///
/// With A, B equal to the configured model every step gives exactly the @ref LinearMpc result.
/// Everything else (limits, soft limits, failure policy) is as for @ref LinearMpc; a non-finite
/// or overflowing model gives InvalidModel with the safe input.
template <int Nx, int Nu, int Ny, int P, int M, typename Scalar = double, int Pc = 0>
class AdaptiveMpc : public CondensedMpc<Nx, Nu, Ny, 0, P, M, Scalar, Pc> {
  using Base = CondensedMpc<Nx, Nu, Ny, 0, P, M, Scalar, Pc>;

 public:
  using Base::Base;  ///< default or given QP settings; not configured
  // The engine's types of the signatures below (documented on CondensedMpc).
  using typename Base::InputMatrix, typename Base::InputVector, typename Base::Model,
      typename Base::OutputSequence, typename Base::Result, typename Base::StateMatrix,
      typename Base::StateVector, typename Base::Tuning;

  /// Validates the tuning and builds the prediction and H for the nominal model (θ = 0).
  /// @param model  nominal model of eq. 4–5; its C and D are used by every step (eq. 9)
  /// @param tuning Q (Ny×Ny) and R (Nu×Nu) of eq. 6, input and Δu limits, the output window
  ///               (and the soft output limits when Pc > 0)
  /// @return Success, InvalidInput (an entry outside the `NumericDomain`), InvalidWeights,
  ///         InvalidLimits or InvalidModel (then not configured)
  [[nodiscard]] MpcStatus configure(const Model& model, const Tuning& tuning) noexcept {
    return Base::configure(model, Matrix<Nx, 0, Scalar>(), tuning);
  }

  /// One adaptive control step (eq. 7 with H(θ), F(θ); eq. 8–10) from the controller's last
  /// input.
  /// @param A      current \f$A + \Delta A(\hat\theta)\f$ (Nx×Nx)
  /// @param B      current \f$B + \Delta B(\hat\theta)\f$ (Nx×Nu)
  /// @param x      estimated state \f$\hat x_k\f$ (Nx)
  /// @param y_ref  reference preview \f$Y_d\f$ (P·Ny)
  /// @return as @ref LinearMpc::step, plus InvalidModel for a non-finite or overflowing model;
  ///         `model_check` says whether (A, B) or the last accepted model predicted
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const OutputSequence& y_ref) noexcept {
    return Base::step(A, B, x, Vector<0, Scalar>(), y_ref);
  }
  /// As above from the input @p u_prev that was really applied at k−1 (Nu).
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const OutputSequence& y_ref,
                                   const InputVector& u_prev) noexcept {
    return Base::step(A, B, x, Vector<0, Scalar>(), y_ref, u_prev);
  }
  /// Arguments whose state or reference has the wrong size stop the build with a message that
  /// says which and why (detail::reject_step_argument_sizes); never called.
  template <typename State, typename Reference, typename... Input>
  requires detail::wrong_step_argument_sizes<State, Reference, Nx, P, Ny>
  const Result& step(const StateMatrix&, const InputMatrix&, const State&, const Reference&,
                     const Input&...) noexcept {
    detail::reject_step_argument_sizes<State, Reference, Nx, P, Ny>();
    return Base::result();
  }
};

}  // namespace ampc
