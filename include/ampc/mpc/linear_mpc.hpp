#pragma once
/// @file
/// The nominal linear MPC of the paper (eq. 4–7) in the condensed Δu formulation.

#include <ampc/mpc/argument_sizes.hpp>
#include <ampc/mpc/condensed_mpc.hpp>

namespace ampc {

/// Condensed linear MPC (eq. 6–7): minimizes
/// \f$J = \sum_{i} \|y_i - y_{d,i}\|_Q^2 + \sum_{m=0}^{M-1} \|\Delta u_{k+m}\|_R^2\f$ over
/// \f$\Delta U\f$ subject to the model \f$x_{k+1} = A x_k + B u_k,\; y_k = C x_k + D u_k\f$
/// (eq. 4–5), inputs held after the control horizon, hard limits on u and Δu and, with Pc > 0,
/// soft output limits over the first Pc predicted outputs (see @ref OutputLimits). The output
/// sum runs over \f$i = k \dots k+P-1\f$ (eq. 6 literally, y_k depends on Δu_k through D) or,
/// with OutputWindow::NextStep, over \f$k+1 \dots k+P\f$.
///
/// H is built and factorized once in @ref configure; each @ref step computes the gradient
/// \f$\Theta^T \bar Q (\Psi \hat x_k + \Gamma u_{k-1} - Y_d)\f$, the input-row bounds and
/// calls the warm-started `ActiveSetSolver::resolve`. `step` is `noexcept` and allocation-free.
/// The object is large (≈ 20 KB for the pendulum sizes): keep it as a member or on the heap.
///
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam P prediction horizon,
/// @tparam M control horizon (1 ≤ M ≤ P), @tparam Scalar double or float,
/// @tparam Pc constraint horizon of the soft output limits (0: none; the QP then has Nu·M
///         variables and Nu·M rows, otherwise Nu·M + 1 variables and Nu·M + 2·Pc·Ny rows).
template <int Nx, int Nu, int Ny, int P, int M, typename Scalar = double, int Pc = 0>
class LinearMpc : public CondensedMpc<Nx, Nu, Ny, 0, P, M, Scalar, Pc> {
  using Base = CondensedMpc<Nx, Nu, Ny, 0, P, M, Scalar, Pc>;

 public:
  using Base::Base;  ///< default or given QP settings; not configured
  // The engine's types of the signatures below (documented on CondensedMpc).
  using typename Base::InputVector, typename Base::Model, typename Base::OutputSequence,
      typename Base::Result, typename Base::StateVector, typename Base::Tuning;

  /// Validates the tuning, builds the prediction matrices and H, and factorizes H.
  /// @param model  discrete model of eq. 4–5 (dt is not used)
  /// @param tuning Q (Ny×Ny) and R (Nu×Nu) of eq. 6, input and Δu limits, the output window
  ///               (and the soft output limits when Pc > 0)
  /// @return Success, InvalidInput (an entry outside the `NumericDomain`), InvalidWeights,
  ///         InvalidLimits or InvalidModel (then not configured)
  [[nodiscard]] MpcStatus configure(const Model& model, const Tuning& tuning) noexcept {
    return Base::configure(model, Matrix<Nx, 0, Scalar>(), tuning);
  }

  /// One control step (eq. 7) from the controller's last input: the optimal ΔU for the
  /// estimated state and the reference.
  /// @param x      estimated state \f$\hat x_k\f$ (Nx)
  /// @param y_ref  reference preview \f$Y_d\f$ over the output window (P·Ny, stacked per step;
  ///               see @ref CondensedMpc::constant_reference)
  /// @return the result held by the controller (valid until the next step); on failure the
  ///         safe input of @ref MpcResult with the status flag, never NaN
  [[nodiscard]] const Result& step(const StateVector& x, const OutputSequence& y_ref) noexcept {
    return Base::step(x, Vector<0, Scalar>(), y_ref);
  }
  /// As above from the input @p u_prev that was really applied at k−1 (Nu).
  [[nodiscard]] const Result& step(const StateVector& x, const OutputSequence& y_ref,
                                   const InputVector& u_prev) noexcept {
    return Base::step(x, Vector<0, Scalar>(), y_ref, u_prev);
  }
  /// Arguments whose state or reference has the wrong size stop the build with a message that
  /// says which and why (detail::reject_step_argument_sizes); never called.
  template <typename State, typename Reference, typename... Input>
  requires detail::wrong_step_argument_sizes<State, Reference, Nx, P, Ny>
  const Result& step(const State&, const Reference&, const Input&...) noexcept {
    detail::reject_step_argument_sizes<State, Reference, Nx, P, Ny>();
    return Base::result();
  }
};

}  // namespace ampc
