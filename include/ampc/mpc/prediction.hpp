#pragma once
/// @file
/// Condensed output prediction of the Δu formulation (eq. 4–7, 13–15):
/// \f$Y = \Psi x_k + \Gamma u_{k-1} + \Theta\,\Delta U + \Xi d\f$, built from the Markov
/// parameters of the model with O(P) block products and applied with O(P·M) block work.

#include <ampc/core/model_status.hpp>
#include <ampc/core/types.hpp>

#include <algorithm>

namespace ampc {

/// Which P outputs the cost of eq. 6 sums over.
enum class OutputWindow {
  /// Eq. 6 literally: \f$y_k \dots y_{k+P-1}\f$. With \f$D \ne 0\f$ the current output
  /// \f$y_k = C x_k + D u_k\f$ already depends on the first move \f$\Delta u_k\f$.
  CurrentStep,
  /// The other common convention: \f$y_{k+1} \dots y_{k+P}\f$.
  NextStep,
};

/// Human-readable name of an @ref OutputWindow.
[[nodiscard]] constexpr const char* to_string(OutputWindow w) noexcept {
  switch (w) {
    case OutputWindow::CurrentStep:
      return "CurrentStep";
    case OutputWindow::NextStep:
      return "NextStep";
  }
  return "Unknown";
}

/// Prediction matrices of the condensed Δu formulation for the model
/// \f$x_{i+1} = A x_i + B u_i + E d,\; y_i = C x_i + D u_i\f$ (eq. 4–5, 13–14) with the
/// disturbance d held constant over the horizon and the inputs held after the control
/// horizon M: \f$u_{k+t} = u_{k-1} + \sum_{m=0}^{\min(t, M-1)} \Delta u_{k+m}\f$.
///
/// With the step-response coefficients \f$S_0 = D,\; S_n = D + \sum_{l=1}^{n} C A^{l-1} B\f$,
/// \f$T_n = \sum_{l=1}^{n} C A^{l-1} E\f$ and the window offset s (0 for
/// OutputWindow::CurrentStep, 1 for OutputWindow::NextStep), the j-th predicted output
/// (j = 0 … P−1) is \f$y_{k+j+s}\f$ and its blocks are
/// \f$\Psi_j = C A^{j+s}\f$, \f$\Gamma_j = S_{j+s}\f$, \f$\Xi_j = T_{j+s}\f$,
/// \f$\Theta_{j,m} = S_{j+s-m}\f$ (zero when j+s < m).
///
/// Θ is block Toeplitz, so only the P+1 coefficients \f$S_n\f$ are stored, never the
/// P·Ny × Nu·M matrix; @ref theta materializes it for inspection. All members are fixed-size.
/// @tparam Nd number of disturbances (0: none), @tparam P prediction horizon,
/// @tparam M control horizon (1 ≤ M ≤ P).
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar = double>
class Prediction {
  static_assert(Nx >= 1 && Nu >= 1 && Ny >= 1 && Nd >= 0, "Prediction: invalid model sizes");
  static_assert(P >= 1 && M >= 1 && M <= P, "Prediction: need 1 <= M <= P");

 public:
  static constexpr int num_states = Nx;                   ///< Nx
  static constexpr int num_inputs = Nu;                   ///< Nu
  static constexpr int num_outputs = Ny;                  ///< Ny
  static constexpr int num_disturbances = Nd;             ///< Nd (0: no disturbance term)
  static constexpr int prediction_horizon = P;            ///< P
  static constexpr int control_horizon = M;               ///< M
  static constexpr int num_moves = Nu * M;                ///< length of ΔU
  static constexpr int num_predicted = Ny * P;            ///< length of Y and Y_d
  using scalar_type = Scalar;                             ///< floating-point type
  using StateVector = Vector<Nx, Scalar>;                 ///< a state, e.g. x_k (Nx)
  using InputVector = Vector<Nu, Scalar>;                 ///< an input, e.g. u_{k-1} (Nu)
  using DisturbanceVector = Vector<Nd, Scalar>;           ///< d (Nd)
  using MoveVector = Vector<num_moves, Scalar>;           ///< ΔU (Nu·M)
  using OutputSequence = Vector<num_predicted, Scalar>;   ///< Y or Y_d (P·Ny, stacked per step)
  using StateMatrix = Matrix<Nx, Nx, Scalar>;             ///< A (Nx×Nx)
  using InputMatrix = Matrix<Nx, Nu, Scalar>;             ///< B (Nx×Nu)
  using OutputMatrix = Matrix<Ny, Nx, Scalar>;            ///< C (Ny×Nx)
  using FeedthroughMatrix = Matrix<Ny, Nu, Scalar>;       ///< D (Ny×Nu)
  using DisturbanceMatrix = Matrix<Nx, Nd, Scalar>;       ///< E (Nx×Nd)
  using PsiMatrix = Matrix<num_predicted, Nx, Scalar>;    ///< Ψ (P·Ny × Nx)
  using GammaMatrix = Matrix<num_predicted, Nu, Scalar>;  ///< Γ (P·Ny × Nu)
  using XiMatrix = Matrix<num_predicted, Nd, Scalar>;     ///< Ξ (P·Ny × Nd)
  using ThetaMatrix = Matrix<num_predicted, num_moves, Scalar>;  ///< Θ (P·Ny × Nu·M)
  /// \f$[S_0; S_1; \dots; S_P]\f$ ((P+1)·Ny × Nu), the stored step-response coefficients.
  using StepResponseStack = Matrix<(P + 1) * Ny, Nu, Scalar>;

  /// Builds Ψ, the coefficients \f$S_0 \dots S_{P-1+s}\f$ and Ξ from the Markov parameters
  /// \f$W_n = C A^n\f$ (n = 0 … P−1+s), \f$S_{n+1} = S_n + W_n B\f$, \f$T_{n+1} = T_n + W_n E\f$.
  /// The \f$W_n\f$ are stacked by doubling: the first k blocks times \f$A^k\f$ are the next k,
  /// so ⌈log₂ P⌉ tall products (vectorized over all their rows) replace a chain of P dependent
  /// Ny×Nx by Nx×Nx products, whose latency dominated the adaptive MPC's rebuild; then all
  /// \f$W_n B\f$ and \f$W_n E\f$ are one product each, and S and T their running sums.
  /// Allocation-free; used in the adaptive MPC's hot path.
  /// @param A Nx×Nx, @param B Nx×Nu, @param C Ny×Nx, @param D Ny×Nu, @param E Nx×Nd
  /// @param window which P outputs Y holds (sets the offset s: 0 for CurrentStep, 1 for NextStep)
  /// @return NonFiniteInput if an input holds NaN/Inf, NumericalIssue if the prediction
  ///         overflowed (the stored matrices are then not meaningful), else Success.
  [[nodiscard]] ModelStatus build(const StateMatrix& A, const InputMatrix& B, const OutputMatrix& C,
                                  const FeedthroughMatrix& D, const DisturbanceMatrix& E,
                                  OutputWindow window) noexcept {
    window_ = window;
    if (!(all_finite(A) && all_finite(B) && all_finite(C) && all_finite(D) && all_finite(E))) {
      return ModelStatus::NonFiniteInput;
    }
    const int s = shift();
    const int blocks = P + s;  // W_0 … W_{P−1+s}
    markov_.template topRows<Ny>() = C;
    StateMatrix power = A;  // A^k
    for (int k = 1; k < blocks; k *= 2) {
      const int rows = std::min(k, blocks - k) * Ny;
      markov_.middleRows(k * Ny, rows).noalias() = markov_.topRows(rows).lazyProduct(power);
      if (2 * k < blocks) {
        const StateMatrix squared = power.lazyProduct(power);
        power = squared;
      }
    }
    // S_0 = D, S_{n+1} = S_n + W_n B for n < P−1+s; S_P stays zero for CurrentStep.
    const int sums = (blocks - 1) * Ny;
    steps_.template topRows<Ny>() = D;
    steps_.middleRows(Ny, sums).noalias() = markov_.topRows(sums).lazyProduct(B);
    if (s == 0) steps_.template bottomRows<Ny>().setZero();
    for (int n = 1; n < blocks; ++n) {
      steps_.template middleRows<Ny>(n * Ny) += steps_.template middleRows<Ny>((n - 1) * Ny);
    }
    if constexpr (Nd > 0) {
      // Block j of Ξ is T_{j+s} = Σ_{l < j+s} W_l E (T_0 = 0).
      const int first = (1 - s) * Ny;
      xi_.template topRows<Ny>().setZero();
      xi_.middleRows(first, sums).noalias() = markov_.topRows(sums).lazyProduct(E);
      for (int j = 1; j < P; ++j) {
        xi_.template middleRows<Ny>(j * Ny) += xi_.template middleRows<Ny>((j - 1) * Ny);
      }
    }
    const bool finite = all_finite(markov_) && all_finite(steps_) && all_finite(xi_);
    return finite ? ModelStatus::Success : ModelStatus::NumericalIssue;
  }

  /// \f$Y_{free} = \Psi x_k + \Gamma u_{k-1} + \Xi d\f$: the prediction for ΔU = 0.
  /// @param x Nx, @param u_prev Nu, @param d Nd, @param y P·Ny (output)
  void free_response(const StateVector& x, const InputVector& u_prev, const DisturbanceVector& d,
                     OutputSequence& y) const noexcept {
    y.noalias() = psi() * x;
    y.noalias() += gamma() * u_prev;
    if constexpr (Nd > 0) y.noalias() += xi_ * d;
  }

  /// \f$y \mathrel{+}= \Theta\,\Delta U\f$ using the Toeplitz structure of Θ.
  /// @param du Nu·M, @param y P·Ny (input and output)
  void add_forced_response(const MoveVector& du, OutputSequence& y) const noexcept {
    for (int m = 0; m < M; ++m) {
      const Column col = column(m);
      for (int c = 0; c < Nu; ++c) {
        y.segment(col.first_row, col.rows).noalias() +=
            du(m * Nu + c) * steps_.col(c).segment(col.first_step_row, col.rows);
      }
    }
  }

  /// \f$g = \Theta^T w\f$ using the Toeplitz structure of Θ.
  /// @param w P·Ny, @param g Nu·M (output)
  void forced_response_transpose(const OutputSequence& w, MoveVector& g) const noexcept {
    for (int m = 0; m < M; ++m) {
      const Column col = column(m);
      for (int c = 0; c < Nu; ++c) {
        g(m * Nu + c) = steps_.col(c)
                            .segment(col.first_step_row, col.rows)
                            .dot(w.segment(col.first_row, col.rows));
      }
    }
  }

  /// Ψ (P·Ny × Nx), block j = \f$C A^{j+s}\f$ (a view into the stacked Markov parameters).
  [[nodiscard]] auto psi() const noexcept {
    return markov_.template middleRows<num_predicted>(shift() * Ny);
  }
  /// Γ (P·Ny × Nu), block j = \f$S_{j+s}\f$ (a view into the step-response stack).
  [[nodiscard]] auto gamma() const noexcept {
    return steps_.template middleRows<num_predicted>(shift() * Ny);
  }
  /// Ξ (P·Ny × Nd), block j = \f$T_{j+s}\f$.
  [[nodiscard]] const XiMatrix& xi() const noexcept { return xi_; }
  /// The stacked step-response coefficients \f$[S_0; S_1; \dots; S_P]\f$ ((P+1)·Ny × Nu);
  /// \f$S_P\f$ is zero for OutputWindow::CurrentStep, which never uses it.
  [[nodiscard]] const StepResponseStack& step_responses() const noexcept { return steps_; }
  /// \f$S_n\f$ (Ny × Nu) for 0 ≤ n ≤ P, zero for n < 0.
  [[nodiscard]] FeedthroughMatrix step_response(int n) const noexcept {
    if (n < 0) return FeedthroughMatrix::Zero();
    return steps_.template middleRows<Ny>(n * Ny);
  }
  /// Block \f$\Theta_{j,m} = S_{j+s-m}\f$ (Ny × Nu), 0 ≤ j < P, 0 ≤ m < M.
  [[nodiscard]] FeedthroughMatrix theta_block(int j, int m) const noexcept {
    return step_response(j + shift() - m);
  }
  /// Θ materialized (P·Ny × Nu·M); for inspection and tests, returned by value.
  [[nodiscard]] ThetaMatrix theta() const noexcept {
    ThetaMatrix theta = ThetaMatrix::Zero();
    for (int m = 0; m < M; ++m) {
      const Column col = column(m);
      theta.block(col.first_row, m * Nu, col.rows, Nu) =
          steps_.middleRows(col.first_step_row, col.rows);
    }
    return theta;
  }
  /// The output window the matrices were built for.
  [[nodiscard]] OutputWindow window() const noexcept { return window_; }
  /// The window offset s: 0 (CurrentStep) or 1 (NextStep).
  [[nodiscard]] int shift() const noexcept { return window_ == OutputWindow::NextStep ? 1 : 0; }

 private:
  /// Non-zero part of the block column m of Θ: rows j ≥ max(0, m − s) of Y hold
  /// \f$S_{j+s-m}\f$, i.e. a contiguous slice of the step-response stack.
  struct Column {
    int first_row;       ///< first scalar row in Y
    int first_step_row;  ///< first scalar row in the step-response stack
    int rows;            ///< number of scalar rows
  };
  [[nodiscard]] Column column(int m) const noexcept {
    const int s = shift();
    const int j0 = std::max(0, m - s);
    return {j0 * Ny, (j0 + s - m) * Ny, (P - j0) * Ny};
  }

  // [W_0; W_1; …; W_P] with W_n = C Aⁿ ((P+1)·Ny × Nx); W_P is used by NextStep only.
  Matrix<(P + 1) * Ny, Nx, Scalar> markov_ = Matrix<(P + 1) * Ny, Nx, Scalar>::Zero();
  StepResponseStack steps_ = StepResponseStack::Zero();
  XiMatrix xi_ = XiMatrix::Zero();
  OutputWindow window_ = OutputWindow::CurrentStep;
};

/// The stacked reference preview \f$Y_d = [y_d; \dots; y_d]\f$ (P·Ny) of a constant set-point.
template <int P, int Ny, typename Scalar>
[[nodiscard]] Vector<Ny * P, Scalar> constant_reference(const Vector<Ny, Scalar>& y_d) noexcept {
  return y_d.template replicate<P, 1>();
}

}  // namespace ampc
