#pragma once
/// @file
/// Readable compile errors for the MPC step arguments users most often size wrongly, the state
/// x̂ and the reference preview Y_d, in place of Eigen's YOU_MIXED_MATRICES_OF_DIFFERENT_SIZES
/// from inside a conversion.

#include <Eigen/Core>

namespace ampc::detail {

/// T is an Eigen type of a fixed size other than Rows × 1 (a dynamic size is checked at run
/// time by Eigen's conversion, as before).
template <typename T, int Rows>
concept fixed_size_other_than_vector = requires {
  T::RowsAtCompileTime;
  T::ColsAtCompileTime;
}
&&((int(T::RowsAtCompileTime) != Eigen::Dynamic && int(T::RowsAtCompileTime) != Rows) ||
   (int(T::ColsAtCompileTime) != Eigen::Dynamic && int(T::ColsAtCompileTime) != 1));

/// The state or the reference of a step call has the wrong fixed size.
template <typename State, typename Reference, int Nx, int P, int Ny>
concept wrong_step_argument_sizes =
    fixed_size_other_than_vector<State, Nx> || fixed_size_other_than_vector<Reference, P * Ny>;

/// Stops the build with the message of the argument that is wrong; called only from the
/// controllers' catch-all `step` overloads, which exist for these messages.
template <typename State, typename Reference, int Nx, int P, int Ny>
constexpr void reject_step_argument_sizes() noexcept {
  static_assert(!fixed_size_other_than_vector<State, Nx>,
                "ampc MPC step: the state x must be a vector of Nx entries (the number of states "
                "of the controller and of its model)");
  static_assert(!fixed_size_other_than_vector<Reference, P * Ny>,
                "ampc MPC step: the reference y_ref must be a vector of P*Ny entries (the desired "
                "outputs over the prediction horizon P, stacked per step); for a constant "
                "set-point pass constant_reference(y)");
}

}  // namespace ampc::detail
