#pragma once
/// @file
/// The condensed quadratic program of eq. 7 / 15: Hessian \f$H = \Theta^T \bar Q \Theta + \bar R\f$
/// and linear term \f$F\f$, with \f$\bar Q = I_P \otimes Q\f$ and \f$\bar R = I_M \otimes R\f$
/// exploited as block-diagonal (no P·Ny × P·Ny matrix is ever formed).

#include <ampc/mpc/prediction.hpp>

#include <Eigen/Core>

#include <algorithm>

namespace ampc {

/// \f$w = \bar Q e\f$ for a stacked output sequence e: Q applied to each of the P blocks.
/// @param Q Ny×Ny output weight, @param e P·Ny, @param w P·Ny (output, must not alias e)
template <int Ny, int P, typename Scalar>
void apply_output_weight(const Matrix<Ny, Ny, Scalar>& Q, const Vector<Ny * P, Scalar>& e,
                         Vector<Ny * P, Scalar>& w) noexcept {
  Eigen::Map<Matrix<Ny, P, Scalar>>(w.data()).noalias() =
      Q * Eigen::Map<const Matrix<Ny, P, Scalar>>(e.data());
}

/// Condensed Hessian of eq. 7, \f$H = \Theta^T \bar Q \Theta + \bar R\f$ (Nu·M × Nu·M), so that
/// \f$\tfrac12 J = \tfrac12 \Delta U^T H \Delta U + z^T F \Delta U + \text{const}\f$ for the cost
/// J of eq. 6.
///
/// With \f$\Theta_{j,m} = S_{j+s-m}\f$ the blocks are
/// \f$H_{a,b} = \sum_{n=s}^{n_{max}} S_{n-a}^T Q S_{n-b}\f$ (\f$n_{max} = P-1+s\f$). The last
/// block row is summed directly (M sums of ≤ P terms); the rest follows from the Toeplitz
/// recursion \f$H_{a,b} = H_{a+1,b+1} + S_{n_{max}-a}^T Q S_{n_{max}-b}\f$ (minus
/// \f$S_0^T Q S_0\f$ at a = b = 0 when s = 1), which only adds terms: O(P·M) block products
/// instead of the O(P·M²) of a dense \f$\Theta^T \bar Q \Theta\f$. Allocation-free.
/// @param prediction built prediction matrices, @param Q Ny×Ny output weight,
/// @param R Nu×Nu move weight, @param H Nu·M × Nu·M (output, symmetric)
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar>
void condensed_hessian(const Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>& prediction,
                       const Matrix<Ny, Ny, Scalar>& Q, const Matrix<Nu, Nu, Scalar>& R,
                       Matrix<Nu * M, Nu * M, Scalar>& H) noexcept {
  using Stack = typename Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>::StepResponseStack;
  const Stack& S = prediction.step_responses();
  Stack QS;
  for (int n = 0; n <= P; ++n) {
    QS.template middleRows<Ny>(n * Ny).noalias() = Q * S.template middleRows<Ny>(n * Ny);
  }
  const int s = prediction.shift();
  const int n_max = P - 1 + s;
  const int n0 = std::max(s, M - 1);
  const int rows = (n_max - n0 + 1) * Ny;
  for (int b = 0; b < M; ++b) {
    H.template block<Nu, Nu>((M - 1) * Nu, b * Nu).noalias() =
        S.middleRows((n0 - M + 1) * Ny, rows)
            .transpose()
            .lazyProduct(QS.middleRows((n0 - b) * Ny, rows));
  }
  for (int a = M - 2; a >= 0; --a) {
    for (int b = 0; b <= a; ++b) {
      auto block = H.template block<Nu, Nu>(a * Nu, b * Nu);
      block = H.template block<Nu, Nu>((a + 1) * Nu, (b + 1) * Nu);
      block.noalias() += S.template middleRows<Ny>((n_max - a) * Ny).transpose() *
                         QS.template middleRows<Ny>((n_max - b) * Ny);
    }
  }
  if (s == 1 && M >= 2) {
    H.template block<Nu, Nu>(0, 0).noalias() -=
        S.template topRows<Ny>().transpose() * QS.template topRows<Ny>();
  }
  for (int a = 0; a < M; ++a) {
    for (int b = a + 1; b < M; ++b) {
      H.template block<Nu, Nu>(a * Nu, b * Nu) =
          H.template block<Nu, Nu>(b * Nu, a * Nu).transpose();
    }
    // Diagonal blocks SᵀQS + R are symmetric only up to round-off; the QP wants exact symmetry.
    auto diagonal = H.template block<Nu, Nu>(a * Nu, a * Nu);
    const Matrix<Nu, Nu, Scalar> block = diagonal + R;
    diagonal = Scalar(0.5) * (block + block.transpose());
  }
}

/// The linear term of eq. 7 / 15 split by the vector it acts on,
/// \f$F = [F_x; F_y; F_u; F_d]\f$ with \f$F_x = \Psi^T \bar Q \Theta\f$,
/// \f$F_y = -\bar Q \Theta\f$, \f$F_u = \Gamma^T \bar Q \Theta\f$, \f$F_d = \Xi^T \bar Q \Theta\f$,
/// so the QP gradient is \f$F^T [x_k; Y_d; u_{k-1}; d]\f$. The controllers evaluate the same
/// gradient as \f$\Theta^T \bar Q (\Psi x_k + \Gamma u_{k-1} + \Xi d - Y_d)\f$, which needs
/// no stored F and reuses the free response for the predicted outputs; this struct is for
/// inspection (e.g. an explicit control law) and tests. Large (P·Ny × Nu·M for F_y): keep it
/// off small stacks.
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar = double>
struct CondensedLinearTerm {
  static constexpr int num_moves = Nu * M;  ///< Nu·M, the length of ΔU (columns of each block)
  Matrix<Nx, num_moves, Scalar> Fx = Matrix<Nx, num_moves, Scalar>::Zero();  ///< acts on x_k
  Matrix<Ny * P, num_moves, Scalar> Fy = Matrix<Ny * P, num_moves, Scalar>::Zero();  ///< on Y_d
  Matrix<Nu, num_moves, Scalar> Fu = Matrix<Nu, num_moves, Scalar>::Zero();          ///< on u_{k-1}
  Matrix<Nd, num_moves, Scalar> Fd = Matrix<Nd, num_moves, Scalar>::Zero();          ///< on d

  /// \f$F^T [x; Y_d; u_{k-1}; d]\f$ (Nu·M).
  [[nodiscard]] Vector<num_moves, Scalar> gradient(const Vector<Nx, Scalar>& x,
                                                   const Vector<Ny * P, Scalar>& y_ref,
                                                   const Vector<Nu, Scalar>& u_prev,
                                                   const Vector<Nd, Scalar>& d) const noexcept {
    Vector<num_moves, Scalar> g = Fx.transpose() * x;
    g.noalias() += Fy.transpose() * y_ref;
    g.noalias() += Fu.transpose() * u_prev;
    if constexpr (Nd > 0) g.noalias() += Fd.transpose() * d;
    return g;
  }
};

/// Fills the linear term F of eq. 7 / 15 (see @ref CondensedLinearTerm). Setup-time cost
/// O((Nx + Nu + Nd)·P·M) block products; allocation-free.
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar>
void condensed_linear_term(const Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>& prediction,
                           const Matrix<Ny, Ny, Scalar>& Q,
                           CondensedLinearTerm<Nx, Nu, Ny, Nd, P, M, Scalar>& F) noexcept {
  using Pred = Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>;
  typename Pred::OutputSequence column;
  typename Pred::OutputSequence weighted;
  typename Pred::MoveVector row;
  // Row i of F_x is (Θᵀ Q̄ Ψ e_i)ᵀ; likewise for Γ and Ξ.
  const auto project = [&](const auto& source_column, auto&& destination_row) {
    column = source_column;
    apply_output_weight<Ny, P, Scalar>(Q, column, weighted);
    prediction.forced_response_transpose(weighted, row);
    destination_row = row.transpose();
  };
  for (int i = 0; i < Nx; ++i) project(prediction.psi().col(i), F.Fx.row(i));
  for (int i = 0; i < Nu; ++i) project(prediction.gamma().col(i), F.Fu.row(i));
  if constexpr (Nd > 0) {
    for (int i = 0; i < Nd; ++i) project(prediction.xi().col(i), F.Fd.row(i));
  }
  for (int j = 0; j < P; ++j) {
    for (int m = 0; m < M; ++m) {
      F.Fy.template block<Ny, Nu>(j * Ny, m * Nu).noalias() = -Q * prediction.theta_block(j, m);
    }
  }
}

}  // namespace ampc
