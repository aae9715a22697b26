#pragma once
/// @file
/// Robust-stability analysis of a linear MPC loop, off the real-time path: the unconstrained
/// MPC as an explicit linear control law (first move of the condensed QP of eq. 7 / 15), the
/// closed-loop matrix of plant, constant-gain estimator and that law, and its spectral radius.
/// Uses dynamic-size Eigen and Eigen::EigenSolver; nothing here is for the control cycle.

#include <ampc/core/cholesky.hpp>
#include <ampc/core/model_status.hpp>
#include <ampc/core/state_space.hpp>
#include <ampc/core/types.hpp>
#include <ampc/mpc/condensed_mpc.hpp>
#include <ampc/mpc/condensing.hpp>
#include <ampc/mpc/mpc_result.hpp>
#include <ampc/mpc/prediction.hpp>
#include <ampc/mpc/tuning.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ampc {

/// The first move of the unconstrained condensed QP as a linear function of the data of one
/// step:
/// \f[\Delta u_k = -K_x \hat x_k - K_d \hat d_k - K_u u_{k-1} + K_r Y_d.\f]
/// With the gradient \f$g = \Theta^T \bar Q (\Psi \hat x + \Gamma u_{k-1} + \Xi \hat d - Y_d)\f$
/// of eq. 7 / 15 and \f$\Delta U = -H^{-1} g\f$, the law is
/// \f$K_r = [I_{Nu}\ 0]\, H^{-1} \Theta^T \bar Q\f$ (Nu × Ny·P), \f$K_x = K_r \Psi\f$,
/// \f$K_u = K_r \Gamma\f$, \f$K_d = K_r \Xi\f$, with \f$\bar Q = I_P \otimes Q\f$ (Q applied to
/// each output block, as `apply_output_weight` does). Block j of \f$K_r\f$ (columns j·Ny …)
/// acts on the reference of the j-th output of the controller's window, i.e. on
/// \f$y_{d,k+j+s}\f$ (s = 0 for OutputWindow::CurrentStep, 1 for NextStep).
///
/// It is what the controllers apply as long as no limit is active (no u / Δu limit and no
/// soft output limit binding). All members are fixed-size.
/// @tparam Nx model states, @tparam Nu inputs, @tparam Ny outputs, @tparam Nd disturbances
///         (0 for LinearMpc and AdaptiveMpc), @tparam P prediction horizon
template <int Nx, int Nu, int Ny, int Nd, int P, typename Scalar = double>
struct UnconstrainedGain {
  static constexpr int num_states = Nx;         ///< Nx
  static constexpr int num_inputs = Nu;         ///< Nu
  static constexpr int num_outputs = Ny;        ///< Ny
  static constexpr int num_disturbances = Nd;   ///< Nd
  static constexpr int num_predicted = Ny * P;  ///< length of Y_d
  using scalar_type = Scalar;                   ///< floating-point type

  /// Success, or why no gain was computed (then every gain is zero): NotConfigured (the
  /// controller was not configured), InvalidModel (non-finite or overflowing prediction, or a
  /// non-finite gain), InvalidWeights (Q, R not symmetric PSD / PD, or H not positive definite).
  MpcStatus status = MpcStatus::NotConfigured;
  Matrix<Nu, Nx, Scalar> Kx = Matrix<Nu, Nx, Scalar>::Zero();  ///< on \f$\hat x_k\f$ (Nu×Nx)
  Matrix<Nu, Nd, Scalar> Kd = Matrix<Nu, Nd, Scalar>::Zero();  ///< on \f$\hat d_k\f$ (Nu×Nd)
  Matrix<Nu, Nu, Scalar> Ku = Matrix<Nu, Nu, Scalar>::Zero();  ///< on \f$u_{k-1}\f$ (Nu×Nu)
  /// On the reference preview \f$Y_d\f$ (Nu × Ny·P).
  Matrix<Nu, Ny * P, Scalar> Kr = Matrix<Nu, Ny * P, Scalar>::Zero();

  /// True when @ref status is Success.
  explicit operator bool() const noexcept { return status == MpcStatus::Success; }

  /// \f$\Delta u_k = -K_x x - K_d d - K_u u_{k-1} + K_r Y_d\f$ (Nu).
  [[nodiscard]] Vector<Nu, Scalar> move(const Vector<Nx, Scalar>& x, const Vector<Nd, Scalar>& d,
                                        const Vector<Ny * P, Scalar>& y_ref,
                                        const Vector<Nu, Scalar>& u_prev) const noexcept {
    Vector<Nu, Scalar> du = Kr * y_ref;
    du.noalias() -= Kx * x;
    du.noalias() -= Ku * u_prev;
    if constexpr (Nd > 0) du.noalias() -= Kd * d;
    return du;
  }

  /// The gain on a constant set-point, \f$\sum_j K_{r,j}\f$ (Nu×Ny): with
  /// \f$Y_d\f$ = `constant_reference<P>(y_d)` the term \f$K_r Y_d\f$ equals this times y_d.
  [[nodiscard]] Matrix<Nu, Ny, Scalar> constant_reference_gain() const noexcept {
    Matrix<Nu, Ny, Scalar> sum = Matrix<Nu, Ny, Scalar>::Zero();
    for (int j = 0; j < P; ++j) sum += Kr.template middleCols<Ny>(j * Ny);
    return sum;
  }
};

namespace detail {

/// The law of @ref UnconstrainedGain from a built prediction, the (symmetric) output weight
/// and the condensed Hessian H of the same prediction.
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar, typename HessianType>
[[nodiscard]] UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar> gain_from_hessian(
    const Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>& prediction, const Matrix<Ny, Ny, Scalar>& Q,
    const HessianType& H) noexcept {
  constexpr int Nv = Nu * M;
  using Pred = Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>;
  UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar> gain;
  const Cholesky<Nv, Scalar> llt{Matrix<Nv, Nv, Scalar>(H)};
  if (!llt.ok()) {
    gain.status = MpcStatus::InvalidWeights;
    return gain;
  }
  // W = H⁻¹ [I; 0] (Nv×Nu); H is symmetric, so row i of [I 0] H⁻¹ is column i of W and
  // K_r = Wᵀ Θᵀ Q̄ = (Q̄ Θ W)ᵀ, one column of Θ W per input (Toeplitz products).
  Matrix<Nv, Nu, Scalar> first = Matrix<Nv, Nu, Scalar>::Zero();
  first.template topRows<Nu>().setIdentity();
  const Matrix<Nv, Nu, Scalar> w = llt.solve(first);
  typename Pred::MoveVector column;
  typename Pred::OutputSequence response;
  typename Pred::OutputSequence weighted;
  for (int c = 0; c < Nu; ++c) {
    column = w.col(c);
    response.setZero();
    prediction.add_forced_response(column, response);
    apply_output_weight<Ny, P, Scalar>(Q, response, weighted);
    gain.Kr.row(c) = weighted.transpose();
  }
  gain.Kx.noalias() = gain.Kr * prediction.psi();
  gain.Ku.noalias() = gain.Kr * prediction.gamma();
  if constexpr (Nd > 0) gain.Kd.noalias() = gain.Kr * prediction.xi();
  const bool finite =
      gain.Kr.allFinite() && gain.Kx.allFinite() && gain.Ku.allFinite() && gain.Kd.allFinite();
  if (!finite) return UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar>{MpcStatus::InvalidModel};
  gain.status = MpcStatus::Success;
  return gain;
}

}  // namespace detail

/// The unconstrained law (@ref UnconstrainedGain) of the condensed QP for a built prediction
/// and the weights Q, R of eq. 6 (both symmetrized here, as `configure` does); H is built with
/// @ref condensed_hessian. Use it for an adaptive MPC at a frozen θ: build the prediction of
/// (A(θ), B(θ), C, D).
/// @param prediction Ψ, Γ, Θ, Ξ (its window sets the meaning of K_r's blocks)
/// @param Q Ny×Ny output weight, symmetric PSD; @param R Nu×Nu move weight, symmetric PD
/// @return the gain; InvalidWeights for invalid weights or an H that is not positive definite,
///         InvalidModel for a non-finite prediction or gain
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar>
[[nodiscard]] UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar> unconstrained_gain(
    const Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>& prediction, const Matrix<Ny, Ny, Scalar>& Q,
    const Matrix<Nu, Nu, Scalar>& R) noexcept {
  using Gain = UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar>;
  MpcTuning<Nu, Ny, Scalar> weights;
  weights.Q = Scalar(0.5) * (Q + Q.transpose());
  weights.R = Scalar(0.5) * (R + R.transpose());
  if (!Q.allFinite() || !R.allFinite() || !detail::weights_are_valid(weights)) {
    return Gain{MpcStatus::InvalidWeights};
  }
  if (!(prediction.psi().allFinite() && prediction.step_responses().allFinite() &&
        prediction.xi().allFinite())) {
    return Gain{MpcStatus::InvalidModel};
  }
  Matrix<Nu * M, Nu * M, Scalar> H;
  condensed_hessian(prediction, weights.Q, weights.R, H);
  if (!H.allFinite()) return Gain{MpcStatus::InvalidModel};
  return detail::gain_from_hessian(prediction, weights.Q, H);
}

/// The unconstrained law (@ref UnconstrainedGain) of a configured LinearMpc, OffsetFreeMpc or
/// AdaptiveMpc (any controller, i.e. any @ref CondensedMpc), from its current
/// `prediction()`, `tuning().Q` and `hessian()`. For an AdaptiveMpc these belong to the model of
/// its last step (the nominal model after `configure`); for another frozen θ use the
/// (model, E, tuning) overload.
/// @return the gain, or NotConfigured / InvalidWeights / InvalidModel (gains zero)
template <int Nx, int Nu, int Ny, int Nd, int P, int M, int Pc, typename Scalar>
[[nodiscard]] UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar> unconstrained_gain(
    const CondensedMpc<Nx, Nu, Ny, Nd, P, M, Scalar, Pc>& mpc) noexcept {
  if (!mpc.is_configured()) return UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar>{};
  return detail::gain_from_hessian(mpc.prediction(), mpc.tuning().Q, mpc.hessian());
}

/// The unconstrained law (@ref UnconstrainedGain) of the MPC that `configure(model, E,
/// tuning)` would set up with horizons P, M, without building a controller: e.g.
/// `unconstrained_gain<P, M>(param_model.system(theta), Matrix<Nx, 0>(), tuning)` for an
/// AdaptiveMpc at a frozen θ (pass an Nx×0 E when there is no disturbance). Only Q, R and the
/// window of @p tuning are used.
/// @return the gain; InvalidWeights, or InvalidModel when the prediction cannot be built
template <int P, int M, int Nx, int Nu, int Ny, int Nd, typename Scalar>
[[nodiscard]] UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar> unconstrained_gain(
    const DiscreteStateSpace<Nx, Nu, Ny, Scalar>& model, const Matrix<Nx, Nd, Scalar>& E,
    const MpcTuning<Nu, Ny, Scalar>& tuning) noexcept {
  Prediction<Nx, Nu, Ny, Nd, P, M, Scalar> prediction;
  if (prediction.build(model.A, model.B, model.C, model.D, E, tuning.window) !=
      ModelStatus::Success) {
    return UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar>{MpcStatus::InvalidModel};
  }
  return unconstrained_gain(prediction, tuning.Q, tuning.R);
}

/// Dynamic-size matrix of the closed-loop analysis.
template <typename Scalar = double>
using DynamicMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

/// The plant of the analysed loop, in the sampling convention of the controllers:
/// \f$x_{p,k+1} = A x_{p,k} + B u_k\f$ and the measurement
/// \f$y_k = C x_{p,k} + D u_{k-1}\f$, taken while the previous input is still applied (as in
/// the examples: measure, estimate, then compute and apply u_k). Any state size n_p.
template <typename Scalar = double>
struct ClosedLoopPlant {
  DynamicMatrix<Scalar> A;  ///< n_p × n_p
  DynamicMatrix<Scalar> B;  ///< n_p × Nu
  DynamicMatrix<Scalar> C;  ///< n_y × n_p (n_y measured outputs)
  DynamicMatrix<Scalar> D;  ///< n_y × Nu
};

/// The estimator of the analysed loop: one `KalmanFilter::step(y_k, u_{k-1})` with a constant
/// gain L on the model (A, B, C, D) of the filter (e.g. `kf.model()` and
/// `kf.steady_state_gain()`, or the disturbance-augmented model of `augment_with_disturbance`):
/// predict \f$\hat x^- = A \hat x_{k-1} + B u_{k-1}\f$, then update
/// \f$\hat x_k = \hat x^- + L (y_k - C \hat x^- - D u_{k-1})\f$. Its state is
/// \f$\hat x_e = [\hat x; \hat d]\f$: the first Nx components go to K_x, the last Nd to K_d.
template <typename Scalar = double>
struct ClosedLoopEstimator {
  DynamicMatrix<Scalar> A;  ///< n_e × n_e, n_e = Nx + Nd of the gain
  DynamicMatrix<Scalar> B;  ///< n_e × Nu
  DynamicMatrix<Scalar> C;  ///< n_y × n_e
  DynamicMatrix<Scalar> D;  ///< n_y × Nu
  DynamicMatrix<Scalar> L;  ///< n_e × n_y, the constant gain
};

/// The plant (A, B, C, D) of a fixed-size model (its dt is not used).
template <int Nx, int Nu, int Ny, typename Scalar>
[[nodiscard]] ClosedLoopPlant<Scalar> closed_loop_plant(
    const DiscreteStateSpace<Nx, Nu, Ny, Scalar>& model) {
  return {model.A, model.B, model.C, model.D};
}

/// The estimator on @p model with the constant gain @p L, e.g.
/// `closed_loop_estimator(kf.model(), kf.steady_state_gain())`.
template <int Ne, int Nu, int Ny, typename Scalar>
[[nodiscard]] ClosedLoopEstimator<Scalar> closed_loop_estimator(
    const DiscreteStateSpace<Ne, Nu, Ny, Scalar>& model, const Matrix<Ne, Ny, Scalar>& L) {
  return {model.A, model.B, model.C, model.D, L};
}

/// Outcome of closed_loop_matrix().
enum class ClosedLoopStatus {
  Success,            ///< the matrices are built
  InvalidGain,        ///< the UnconstrainedGain's status was not Success
  DimensionMismatch,  ///< plant, estimator and gain sizes do not fit together
  NonFiniteInput,     ///< NaN/Inf in a plant or estimator matrix
};

/// Human-readable name of a @ref ClosedLoopStatus.
[[nodiscard]] constexpr const char* to_string(ClosedLoopStatus s) noexcept {
  switch (s) {
    case ClosedLoopStatus::Success:
      return "Success";
    case ClosedLoopStatus::InvalidGain:
      return "InvalidGain";
    case ClosedLoopStatus::DimensionMismatch:
      return "DimensionMismatch";
    case ClosedLoopStatus::NonFiniteInput:
      return "NonFiniteInput";
  }
  return "Unknown";
}

/// Spectral radius \f$\max_i |\lambda_i(m)|\f$ of a square dynamic-size matrix, from the
/// eigenvalues of Eigen::EigenSolver (no eigenvectors). 0 for an empty matrix; NaN for a
/// non-square or non-finite matrix or when the QR iteration does not converge. For a
/// fixed-size matrix pass `DynamicMatrix<Scalar>(m)`.
template <typename Scalar>
[[nodiscard]] Scalar spectral_radius(
    const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& m) {
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  if (m.rows() != m.cols() || !m.allFinite()) return nan;
  if (m.size() == 0) return Scalar(0);
  const Eigen::EigenSolver<DynamicMatrix<Scalar>> solver(m, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success) return nan;
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

/// The linear closed loop of plant, estimator and unconstrained MPC (see
/// closed_loop_matrix()): \f$z_{k+1} = \Phi z_k + G_r Y_d\f$.
template <typename Scalar = double>
struct ClosedLoop {
  /// Success, or why the matrices are empty and the radius NaN.
  ClosedLoopStatus status = ClosedLoopStatus::InvalidGain;
  /// \f$\Phi\f$, (n_p + n_e + Nu)², acting on \f$z_k = [x_{p,k};\ \hat x_{e,k-1};\ u_{k-1}]\f$.
  DynamicMatrix<Scalar> matrix;
  /// \f$G_r\f$, (n_p + n_e + Nu) × Ny·P: the reference preview's input (zero rows for \f$\hat
  /// x_e\f$).
  DynamicMatrix<Scalar> reference_input;
  /// `spectral_radius(matrix)`: below 1 iff the unconstrained loop is asymptotically stable.
  Scalar spectral_radius = std::numeric_limits<Scalar>::quiet_NaN();
  int plant_states = 0;      ///< n_p, the first block of z
  int estimator_states = 0;  ///< n_e = Nx + Nd, the second block
  int inputs = 0;            ///< Nu, the last block (u_{k−1})

  /// True when @ref status is Success.
  explicit operator bool() const noexcept { return status == ClosedLoopStatus::Success; }
  /// True when the loop was built and its spectral radius is below 1.
  [[nodiscard]] bool is_stable() const noexcept {
    return status == ClosedLoopStatus::Success && spectral_radius < Scalar(1);
  }
};

/// Builds the closed loop of a linear plant, a constant-gain estimator (one Kalman filter step
/// per sample) and the unconstrained MPC law, in the controllers' sampling convention. At
/// sample k, from \f$z_k = [x_{p,k};\ \hat x_{e,k-1};\ u_{k-1}]\f$ (plant state, the filter's
/// state before its step, the input still applied):
/// 1. \f$y_k = C_p x_{p,k} + D_p u_{k-1}\f$;
/// 2. `kf.step(y_k, u_{k-1})`: \f$\hat x^- = A_e \hat x_{e,k-1} + B_e u_{k-1}\f$,
///    \f$\hat x_{e,k} = \hat x^- + L (y_k - C_e \hat x^- - D_e u_{k-1})\f$;
/// 3. `mpc.step`: \f$u_k = u_{k-1} - [K_x\ K_d]\, \hat x_{e,k} - K_u u_{k-1} + K_r Y_d\f$;
/// 4. \f$x_{p,k+1} = A_p x_{p,k} + B_p u_k\f$.
///
/// With \f$\Lambda = I - L C_e\f$, \f$E_1 = L C_p\f$, \f$E_2 = \Lambda A_e\f$,
/// \f$E_3 = \Lambda B_e + L (D_p - D_e)\f$, \f$K_e = [K_x\ K_d]\f$ and
/// \f$U_i = -K_e E_i\f$ (\f$U_3 = I - K_u - K_e E_3\f$):
/// \f[\Phi = \begin{bmatrix} A_p + B_p U_1 & B_p U_2 & B_p U_3
///     \\ E_1 & E_2 & E_3 \\ U_1 & U_2 & U_3 \end{bmatrix},\qquad
///     G_r = \begin{bmatrix} B_p K_r\\ 0\\ K_r \end{bmatrix}.\f]
/// The state is a plain iteration variable: \f$z_0\f$ = [plant state, `kf.state()` before the
/// first step, the initial u_{k−1}] reproduces a simulation step for step as long as no limit
/// is active. LinearMpc / AdaptiveMpc at a frozen θ: n_e = Nx (the plain filter);
/// OffsetFreeMpc: n_e = Nx + Nd with the filter on `augment_with_disturbance(model, E)`.
/// Plant-model mismatch is any difference between (A_p, B_p, C_p, D_p) and the estimator's
/// model; the plant may have more states (unmodelled dynamics, a constant disturbance as a
/// state with eigenvalue 1, …).
/// @return the loop; DimensionMismatch unless A_p is n_p×n_p, B_p n_p×Nu, C_p n_y×n_p, D_p
///         n_y×Nu, A_e (Nx+Nd)², B_e (Nx+Nd)×Nu, C_e n_y×(Nx+Nd), D_e n_y×Nu, L (Nx+Nd)×n_y
///         (n_p, n_y ≥ 1); InvalidGain; NonFiniteInput
template <int Nx, int Nu, int Ny, int Nd, int P, typename Scalar>
[[nodiscard]] ClosedLoop<Scalar> closed_loop_matrix(
    const ClosedLoopPlant<Scalar>& plant, const ClosedLoopEstimator<Scalar>& estimator,
    const UnconstrainedGain<Nx, Nu, Ny, Nd, P, Scalar>& gain) {
  using Mat = DynamicMatrix<Scalar>;
  using Index = Eigen::Index;
  ClosedLoop<Scalar> loop;
  if (gain.status != MpcStatus::Success) return loop;
  const Index np = plant.A.rows();
  const Index ny = plant.C.rows();
  constexpr Index ne = Nx + Nd;
  constexpr Index nu = Nu;
  const auto has_size = [](const Mat& m, Index rows, Index cols) {
    return m.rows() == rows && m.cols() == cols;
  };
  const bool sizes_fit = np >= 1 && ny >= 1 && has_size(plant.A, np, np) &&
                         has_size(plant.B, np, nu) && has_size(plant.C, ny, np) &&
                         has_size(plant.D, ny, nu) && has_size(estimator.A, ne, ne) &&
                         has_size(estimator.B, ne, nu) && has_size(estimator.C, ny, ne) &&
                         has_size(estimator.D, ny, nu) && has_size(estimator.L, ne, ny);
  if (!sizes_fit) {
    loop.status = ClosedLoopStatus::DimensionMismatch;
    return loop;
  }
  const bool finite = plant.A.allFinite() && plant.B.allFinite() && plant.C.allFinite() &&
                      plant.D.allFinite() && estimator.A.allFinite() && estimator.B.allFinite() &&
                      estimator.C.allFinite() && estimator.D.allFinite() && estimator.L.allFinite();
  if (!finite) {
    loop.status = ClosedLoopStatus::NonFiniteInput;
    return loop;
  }

  Mat Ke(nu, ne);
  Ke.leftCols(Nx) = gain.Kx;
  if constexpr (Nd > 0) Ke.rightCols(Nd) = gain.Kd;
  const Mat lambda = Mat::Identity(ne, ne) - estimator.L * estimator.C;
  const Mat E1 = estimator.L * plant.C;
  const Mat E2 = lambda * estimator.A;
  const Mat E3 = lambda * estimator.B + estimator.L * (plant.D - estimator.D);
  const Mat U1 = -Ke * E1;
  const Mat U2 = -Ke * E2;
  const Mat U3 = Mat::Identity(nu, nu) - gain.Ku - Ke * E3;

  const Index n = np + ne + nu;
  loop.matrix.resize(n, n);
  loop.matrix.block(0, 0, np, np) = plant.A + plant.B * U1;
  loop.matrix.block(0, np, np, ne) = plant.B * U2;
  loop.matrix.block(0, np + ne, np, nu) = plant.B * U3;
  loop.matrix.block(np, 0, ne, np) = E1;
  loop.matrix.block(np, np, ne, ne) = E2;
  loop.matrix.block(np, np + ne, ne, nu) = E3;
  loop.matrix.block(np + ne, 0, nu, np) = U1;
  loop.matrix.block(np + ne, np, nu, ne) = U2;
  loop.matrix.block(np + ne, np + ne, nu, nu) = U3;

  loop.reference_input = Mat::Zero(n, Ny * P);
  loop.reference_input.topRows(np) = plant.B * gain.Kr;
  loop.reference_input.bottomRows(nu) = gain.Kr;

  loop.plant_states = static_cast<int>(np);
  loop.estimator_states = static_cast<int>(ne);
  loop.inputs = Nu;
  loop.status = ClosedLoopStatus::Success;
  loop.spectral_radius = ampc::spectral_radius<Scalar>(loop.matrix);
  return loop;
}

}  // namespace ampc
