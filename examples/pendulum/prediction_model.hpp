#pragma once
// The outer loop's prediction model (eq. 3–5): the reduced dynamics of eq. 3 and the sphere
// position r(q), linearized at the lower equilibrium with ampc::linearize (exact AutoDiff
// Jacobians of the nonlinear model code in model.hpp), turned into the transfer functions from
// the cart positions u = [x_c, y_c] to the sphere position y = [r_x, r_y], realized in
// controllable canonical form (non-physical states, D ≠ 0) and discretized with a zero-order
// hold at Δt. The functions are compiled once, in prediction_model.cpp (pendulum_controllers).
//
// State order of the realization: x = [z₁ˣ, z₁ʸ, z₂ˣ, z₂ʸ] with ż₁ = z₂ and ż₂ = −a₂ z₁ − a₁ z₂ + u
// per axis, so that rows 3–4 are the acceleration rows that eq. 10's ΔA, ΔB perturb.

#include <ampc/core/model_status.hpp>
#include <ampc/core/realization.hpp>
#include <ampc/core/state_space.hpp>

#include <pendulum/model.hpp>

#include <array>

namespace pendulum {

/// Number of states of the prediction model.
inline constexpr int prediction_states = 4;

/// Linearization of eq. 3 and r(q) at q = 0, q̇ = 0, with the cart positions and accelerations
/// as separate inputs (they enter separately: the position only through r, the acceleration
/// only through eq. 3). State [α, β, α̇, β̇], input [x_c, y_c, ẍ_c, ÿ_c], output [r_x, r_y].
[[nodiscard]] ampc::StateSpace<4, 4, 2> linearized_reduced_model(const Parameters& p);

/// Transfer function from one cart position to the same sphere coordinate,
/// \f$G(s) = D + s^2\, c\,(sI - A_2)^{-1} b\f$, from the 2×2 block of the angle that the axis
/// swings (x ↔ β, y ↔ α; the axes decouple at the lower equilibrium). The angle reacts to the
/// cart acceleration through its rate only and r does not depend on the rates, so G is proper
/// of order 2: for this model \f$G(s) = ((1 - L_r S/J) s^2 + \omega_0^2)/(s^2 + \omega_0^2)\f$
/// (plus a damping term when the joint is damped).
/// @param lin  @ref linearized_reduced_model, @param axis 0 (x) or 1 (y)
[[nodiscard]] ampc::TransferFunction<2> axis_transfer_function(const ampc::StateSpace<4, 4, 2>& lin,
                                                               int axis);

/// The prediction model and the steps that produced it.
struct PredictionModel {
  ampc::StateSpace<4, 4, 2> linearization;        ///< @ref linearized_reduced_model
  std::array<ampc::TransferFunction<2>, 2> axes;  ///< r_x/x_c and r_y/y_c
  ampc::StateSpace<4, 2, 2> continuous;           ///< canonical realization, eq. 10 order
  ampc::DiscreteStateSpace<4, 2, 2> discrete;     ///< ZOH at Δt: eq. 4–5
};

/// Builds the prediction model of eq. 4–5 for the sample time @p dt (s).
[[nodiscard]] ampc::ModelResult<PredictionModel> make_prediction_model(const Parameters& p,
                                                                       double dt = 0.01);

}  // namespace pendulum
