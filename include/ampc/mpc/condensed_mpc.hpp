#pragma once
/// @file
/// The MPC engine: the condensed Δu-QP of eq. 7 / 15 with input limits and optional soft
/// output limits, its per-step update (fixed or adapted model) and the failure policy. The four
/// controllers (LinearMpc, OffsetFreeMpc, AdaptiveMpc, AdaptiveOffsetFreeMpc) are this engine
/// with the arguments of their formulation.

#include <ampc/core/model_status.hpp>
#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/state_space.hpp>
#include <ampc/core/types.hpp>
#include <ampc/mpc/condensing.hpp>
#include <ampc/mpc/constraints.hpp>
#include <ampc/mpc/model_validity.hpp>
#include <ampc/mpc/mpc_result.hpp>
#include <ampc/mpc/prediction.hpp>
#include <ampc/mpc/tuning.hpp>
#include <ampc/qp/active_set_solver.hpp>
#include <ampc/qp/qp_problem.hpp>
#include <ampc/qp/qp_settings.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace ampc {

/// Condensed MPC engine for \f$x_{k+1} = A x_k + B u_k + E d\f$, \f$y = C x + D u\f$ with a
/// disturbance d held over the horizon (Nd = 0: none), minimizing eq. 6 over ΔU subject to hard
/// u/Δu limits and, with Pc > 0, soft output limits over the first Pc predicted outputs.
///
/// - @ref configure builds the prediction and H and factorizes H once.
/// - @ref step with the stored model (eq. 7 / 15) solves the warm-started QP; the overload
///   with A, B (eq. 8–10) first checks the adapted model against the @ref ModelValidityPolicy
///   and, when accepted, rebuilds the prediction and H(θ) and refactorizes.
/// - Each step uses the controller's own last input as \f$u_{k-1}\f$; the overloads with
///   `u_applied` take the input that was really applied instead (e.g. after an actuator
///   saturated or a supervisor overrode it), which then becomes the controller's last input.
///
/// The controllers LinearMpc, OffsetFreeMpc, AdaptiveMpc and AdaptiveOffsetFreeMpc are this
/// engine with their formulation's arguments. Every member is `noexcept`; `step` is
/// allocation-free; failures follow the policy documented on @ref MpcResult.
///
/// QP layout. Variables: ΔU (Nu·M), then the slack ε when Pc > 0. Rows: the Nu·M cumulative
/// input rows (block m: Σ_{i≤m} Δu_i), then per soft-limited output (j < Pc, i < Ny) an upper
/// row [Θ_{ji}, −1] and a lower row [Θ_{ji}, +1].
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam Nd disturbances (≥ 0),
/// @tparam P prediction horizon, @tparam M control horizon (1 ≤ M ≤ P), @tparam Scalar double or
/// float, @tparam Pc constraint horizon of the soft output limits (0: none)
template <int Nx, int Nu, int Ny, int Nd, int P, int M, typename Scalar = double, int Pc = 0>
class CondensedMpc {
  static_assert(Pc >= 0 && Pc <= P, "MPC: the constraint horizon Pc must be in [0, P]");

 public:
  using PredictionType =
      Prediction<Nx, Nu, Ny, Nd, P, M, Scalar>;  ///< Ψ, Γ, Θ, Ξ of the condensed prediction
  static constexpr int num_states = Nx;          ///< Nx
  static constexpr int num_inputs = Nu;          ///< Nu
  static constexpr int num_outputs = Ny;         ///< Ny
  static constexpr int prediction_horizon = P;   ///< P
  static constexpr int control_horizon = M;      ///< M
  static constexpr int constraint_horizon = Pc;  ///< Pc
  static constexpr int num_moves = Nu * M;       ///< Nu·M, the moves ΔU
  static constexpr int num_variables =
      num_moves + (Pc > 0 ? 1 : 0);  ///< QP variables: ΔU and the slack when Pc > 0
  static constexpr int num_constraints =
      num_moves + 2 * Pc * Ny;  ///< QP rows: Nu·M input rows and 2·Pc·Ny soft output rows
  using scalar_type = Scalar;   ///< floating-point type
  using Problem =
      QpProblem<num_variables, num_constraints, Scalar>;  ///< the QP (layout on this class)
  using Solver =
      ActiveSetSolver<num_variables, num_constraints, Scalar>;  ///< the bundled QP solver
  using Result = MpcResult<Nu, Ny, P, M, Scalar>;               ///< what a step returns
  /// The tuning: MpcTuning, or SoftLimitedMpcTuning (with the soft output limits) when Pc > 0.
  using Tuning =
      std::conditional_t<(Pc > 0), SoftLimitedMpcTuning<Nu, Ny, Scalar>, MpcTuning<Nu, Ny, Scalar>>;
  using Model =
      DiscreteStateSpace<Nx, Nu, Ny, Scalar>;     ///< the discrete model of configure (eq. 4–5)
  using StateVector = Vector<Nx, Scalar>;         ///< x, Nx
  using InputVector = Vector<Nu, Scalar>;         ///< u, Nu
  using OutputVector = Vector<Ny, Scalar>;        ///< y, Ny
  using DisturbanceVector = Vector<Nd, Scalar>;   ///< d, Nd
  using MoveVector = Vector<num_moves, Scalar>;   ///< ΔU, Nu·M
  using OutputSequence = Vector<Ny * P, Scalar>;  ///< Y_d and the predicted outputs, Ny·P
  using StateMatrix = Matrix<Nx, Nx, Scalar>;     ///< A, Nx×Nx
  using InputMatrix = Matrix<Nx, Nu, Scalar>;     ///< B, Nx×Nu
  using DisturbanceMatrix = Matrix<Nx, Nd, Scalar>;            ///< E, Nx×Nd
  using HessianMatrix = Matrix<num_moves, num_moves, Scalar>;  ///< H, Nu·M × Nu·M
  using ValidityPolicy =
      ModelValidityPolicy<Nx, Nu, Scalar>;  ///< which adapted models the adaptive steps accept

  /// Default QP settings; not configured (step returns the safe input with NotConfigured).
  CondensedMpc() noexcept = default;
  /// @param settings iteration limit and tolerances of the bundled QP solver
  explicit CondensedMpc(const QpSettings<Scalar>& settings) noexcept : solver_(settings) {}

  /// Validates the tuning, builds the prediction matrices and H for @p model, and factorizes H.
  /// @param model  discrete model of eq. 4–5 (dt is not used); its C and D stay fixed (eq. 9)
  /// @param E      disturbance input matrix (Nx×Nd; E = B models input disturbances)
  /// @param tuning Q (Ny×Ny) and R (Nu×Nu) of eq. 6, input and Δu limits, the output window
  ///               and, when Pc > 0, the soft output limits
  /// @return Success, InvalidInput (a finite entry of the model, E or the tuning outside the
  ///         @ref NumericDomain; ±∞ limits are "no limit"), InvalidWeights, InvalidLimits or
  ///         InvalidModel (then not configured)
  [[nodiscard]] MpcStatus configure(const Model& model, const DisturbanceMatrix& E,
                                    const Tuning& tuning) noexcept {
    configured_ = false;
    if (!setup_in_domain(model, E, tuning)) return MpcStatus::InvalidInput;
    if (!detail::weights_are_valid(tuning)) return MpcStatus::InvalidWeights;
    if (!tuning.input_limits.is_valid()) return MpcStatus::InvalidLimits;
    if constexpr (Pc > 0) {
      if (!tuning.output_limits.is_valid()) return MpcStatus::InvalidLimits;
    }
    tuning_ = tuning;
    tuning_.Q = Scalar(0.5) * (tuning.Q + tuning.Q.transpose());
    tuning_.R = Scalar(0.5) * (tuning.R + tuning.R.transpose());
    C_ = model.C;
    D_ = model.D;
    E_ = E;
    nominal_A_ = model.A;
    nominal_B_ = model.B;
    accepted_A_ = model.A;
    accepted_B_ = model.B;
    radius_bound_ = validity_.radius_bound_for(model.A);
    rejected_models_ = 0;
    set_constant_problem_parts();
    const MpcStatus built = rebuild(model.A, model.B);
    if (built != MpcStatus::Success) return built;
    if (solver_.set_hessian(problem_.H) != QpStatus::Success) return MpcStatus::InvalidWeights;
    if (solver_.set_constraints(problem_.A) != QpStatus::Success) return MpcStatus::InvalidModel;
    solver_.reset();
    last_u_ = tuning_.input_limits.safe_input(InputVector::Zero());
    configured_ = true;
    return MpcStatus::Success;
  }

  /// One step with the stored model and the Hessian factorized at setup (eq. 7 / 15), from the
  /// controller's last input.
  /// @param x estimated state \f$\hat x_k\f$ (Nx), @param d estimated disturbance (Nd)
  /// @param y_ref reference preview \f$Y_d\f$ over the output window (P·Ny, stacked per step;
  ///        see @ref constant_reference)
  /// @return the result held by the controller (valid until the next step); on failure the
  ///         safe input of @ref MpcResult with the status, never NaN
  [[nodiscard]] const Result& step(const StateVector& x, const DisturbanceVector& d,
                                   const OutputSequence& y_ref) noexcept {
    return step(x, d, y_ref, last_u_);
  }
  /// As above from the input @p u_applied that was really applied at k−1 (Nu).
  [[nodiscard]] const Result& step(const StateVector& x, const DisturbanceVector& d,
                                   const OutputSequence& y_ref,
                                   const InputVector& u_applied) noexcept {
    if (!configured_) return fail(MpcStatus::NotConfigured, x, d, u_applied);
    return checked_step(check_entries(x, d, y_ref, u_applied), x, d, y_ref, u_applied,
                        /*refactorize=*/false);
  }

  /// One step of the adaptive MPC (eq. 8–10) with the model (A, B) of this sample, from the
  /// controller's last input: (A, B) is checked against the validity policy; an accepted model
  /// rebuilds the prediction and H and solves with a fresh factorization, a rejected one is not
  /// used — the step predicts with the last accepted model and its factorization and reports
  /// the rejection in `MpcResult::model_check`. Warm-started from the previous working set
  /// either way. A non-finite or overflowing model gives InvalidModel with the safe input; a
  /// finite (A, B) or argument outside the @ref NumericDomain gives InvalidInput with the safe
  /// input before the model is used (`MpcResult::model_check` holds the policy's verdict on
  /// (A, B), which is not counted as a rejection).
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const DisturbanceVector& d,
                                   const OutputSequence& y_ref) noexcept {
    return step(A, B, x, d, y_ref, last_u_);
  }
  /// As above from the input @p u_applied that was really applied at k−1 (Nu).
  [[nodiscard]] const Result& step(const StateMatrix& A, const InputMatrix& B, const StateVector& x,
                                   const DisturbanceVector& d, const OutputSequence& y_ref,
                                   const InputVector& u_applied) noexcept {
    if (!configured_) return fail(MpcStatus::NotConfigured, x, d, u_applied);
    const ModelCheck check = validity_.check(A, B, nominal_A_, nominal_B_, radius_bound_);
    result_.model_check = check;
    if (check == ModelCheck::NonFinite) return fail(MpcStatus::InvalidModel, x, d, u_applied);
    // The domain first, whatever else is NaN (a NaN argument then gives NonFiniteInput); valid
    // arguments, the hot path, are read once.
    const EntryCheck arguments = check_entries(x, d, y_ref, u_applied);
    if (!in_numeric_domain(A, B) ||
        (arguments != EntryCheck::Valid && !in_numeric_domain(x, d, y_ref, u_applied))) {
      return fail(MpcStatus::InvalidInput, x, d, u_applied);
    }
    if (check != ModelCheck::Accepted) {
      ++rejected_models_;
      return checked_step(arguments, x, d, y_ref, u_applied, /*refactorize=*/false);
    }
    if (rebuild(A, B) != MpcStatus::Success) {
      // An overflowing prediction (finite A, B; possible with the policy disabled): restore the
      // last accepted model so that later rejected models still have one to fall back on.
      static_cast<void>(rebuild(accepted_A_, accepted_B_));
      static_cast<void>(solver_.set_hessian(problem_.H));
      result_.model_check = ModelCheck::NonFinite;
      return fail(MpcStatus::InvalidModel, x, d, u_applied);
    }
    accepted_A_ = A;
    accepted_B_ = B;
    return checked_step(arguments, x, d, y_ref, u_applied, /*refactorize=*/true);
  }

  /// The reference preview that holds @p y over the whole output window (P·Ny).
  [[nodiscard]] static OutputSequence constant_reference(const OutputVector& y) noexcept {
    return ampc::constant_reference<P>(y);
  }

  /// Forgets the QP warm start (the next step starts from an empty working set).
  void reset_warm_start() noexcept { solver_.reset(); }

  /// True after a successful `configure`.
  [[nodiscard]] bool is_configured() const noexcept { return configured_; }
  /// The result of the last step.
  [[nodiscard]] const Result& result() const noexcept { return result_; }
  /// The input \f$u_{k-1}\f$ the next step without `u_applied` starts from: the last step's u
  /// (the limits' safe input after `configure`).
  [[nodiscard]] const InputVector& last_input() const noexcept { return last_u_; }
  /// The tuning in use (Q and R symmetrized).
  [[nodiscard]] const Tuning& tuning() const noexcept { return tuning_; }
  /// Ψ, Γ, Θ, Ξ of the current model.
  [[nodiscard]] const PredictionType& prediction() const noexcept { return prediction_; }
  /// \f$H = \Theta^T \bar Q \Theta + \bar R\f$ (Nu·M × Nu·M) of the current model.
  [[nodiscard]] auto hessian() const noexcept {
    return problem_.H.template topLeftCorner<num_moves, num_moves>();
  }
  /// The QP as last posed (H, g, A and bounds; layout documented on this class).
  [[nodiscard]] const Problem& qp_problem() const noexcept { return problem_; }
  /// The bundled QP solver (settings, last result, working set).
  [[nodiscard]] const Solver& qp_solver() const noexcept { return solver_; }

  /// Replaces the validity policy of the adaptive steps (before `configure`, which computes
  /// the effective stability bound from the nominal model).
  /// @return false (nothing changes) for an invalid policy
  [[nodiscard]] bool set_validity_policy(const ValidityPolicy& policy) noexcept {
    if (!policy.is_valid()) return false;
    validity_ = policy;
    if (configured_) radius_bound_ = validity_.radius_bound_for(nominal_A_);
    return true;
  }
  /// The validity policy of the adaptive steps.
  [[nodiscard]] const ValidityPolicy& validity_policy() const noexcept { return validity_; }
  /// The stability bound in use (the policy's, or raised for an unstable nominal model).
  [[nodiscard]] Scalar model_radius_bound() const noexcept { return radius_bound_; }
  /// Adapted models rejected since `configure`.
  [[nodiscard]] long rejected_models() const noexcept { return rejected_models_; }
  /// The last accepted model's A (the nominal one after `configure`).
  [[nodiscard]] const StateMatrix& accepted_A() const noexcept { return accepted_A_; }
  /// The last accepted model's B.
  [[nodiscard]] const InputMatrix& accepted_B() const noexcept { return accepted_B_; }

 private:
  static constexpr int upper_row(int j, int i) noexcept { return num_moves + 2 * (j * Ny + i); }

  /// The setup data in the numeric domain (NaN and ±∞ are judged by the later checks).
  [[nodiscard]] static bool setup_in_domain(const Model& model, const DisturbanceMatrix& E,
                                            const Tuning& tuning) noexcept {
    const InputLimits<Nu, Scalar>& limits = tuning.input_limits;
    bool in_domain = in_numeric_domain(model.A) && in_numeric_domain(model.B) &&
                     in_numeric_domain(model.C) && in_numeric_domain(model.D) &&
                     in_numeric_domain(E) && in_numeric_domain(tuning.Q) &&
                     in_numeric_domain(tuning.R) && in_numeric_domain(limits.u_min) &&
                     in_numeric_domain(limits.u_max) && in_numeric_domain(limits.du_min) &&
                     in_numeric_domain(limits.du_max);
    if constexpr (Pc > 0) {
      const OutputLimits<Ny, Scalar>& soft = tuning.output_limits;
      in_domain = in_domain && in_numeric_domain(soft.y_min) && in_numeric_domain(soft.y_max) &&
                  NumericDomain<Scalar>::contains(soft.linear_penalty) &&
                  NumericDomain<Scalar>::contains(soft.quadratic_penalty);
    }
    return in_domain;
  }

  void set_constant_problem_parts() noexcept {
    const InputLimits<Nu, Scalar>& limits = tuning_.input_limits;
    problem_ = Problem{};
    for (int m = 0; m < M; ++m) {
      for (int i = 0; i <= m; ++i) problem_.A.template block<Nu, Nu>(m * Nu, i * Nu).setIdentity();
      problem_.lb.template segment<Nu>(m * Nu) = limits.du_min;
      problem_.ub.template segment<Nu>(m * Nu) = limits.du_max;
    }
    if constexpr (Pc > 0) {
      const OutputLimits<Ny, Scalar>& soft = tuning_.output_limits;
      problem_.H(num_moves, num_moves) = soft.quadratic_penalty;
      problem_.g(num_moves) = soft.linear_penalty;
      problem_.lb(num_moves) = Scalar(0);
      for (int j = 0; j < Pc; ++j) {
        for (int i = 0; i < Ny; ++i) {
          problem_.A(upper_row(j, i), num_moves) = Scalar(-1);
          problem_.A(upper_row(j, i) + 1, num_moves) = Scalar(1);
        }
      }
    }
  }

  /// Prediction, Hessian and the Θ part of the soft rows for the model (A, B).
  [[nodiscard]] MpcStatus rebuild(const StateMatrix& A, const InputMatrix& B) noexcept {
    if (prediction_.build(A, B, C_, D_, E_, tuning_.window) != ModelStatus::Success) {
      return MpcStatus::InvalidModel;
    }
    if constexpr (Pc == 0) {
      condensed_hessian(prediction_, tuning_.Q, tuning_.R, problem_.H);
    } else {
      HessianMatrix H;
      condensed_hessian(prediction_, tuning_.Q, tuning_.R, H);
      problem_.H.template topLeftCorner<num_moves, num_moves>() = H;
      for (int j = 0; j < Pc; ++j) {
        for (int m = 0; m < M; ++m) {
          const Matrix<Ny, Nu, Scalar> block = prediction_.theta_block(j, m);
          for (int i = 0; i < Ny; ++i) {
            problem_.A.template block<1, Nu>(upper_row(j, i), m * Nu) = block.row(i);
            problem_.A.template block<1, Nu>(upper_row(j, i) + 1, m * Nu) = block.row(i);
          }
        }
      }
    }
    // A prediction that overflows, or whose H leaves the numeric domain the QP is solved in,
    // cannot be used (the QP would refuse it).
    return all_finite(problem_.H) && in_numeric_domain(problem_.H) ? MpcStatus::Success
                                                                   : MpcStatus::InvalidModel;
  }

  /// The step of a configured controller whose arguments' entries were checked (@p arguments:
  /// `check_entries(x, d, y_ref, u_prev)`: one pass over valid ones).
  [[nodiscard]] const Result& checked_step(EntryCheck arguments, const StateVector& x,
                                           const DisturbanceVector& d, const OutputSequence& y_ref,
                                           const InputVector& u_prev, bool refactorize) noexcept {
    if (arguments == EntryCheck::NonFinite) return fail(MpcStatus::NonFiniteInput, x, d, u_prev);
    if (arguments == EntryCheck::Outside) return fail(MpcStatus::InvalidInput, x, d, u_prev);
    // Gradient Θᵀ Q̄ (Y_free − Y_d) = Fᵀ [x; Y_d; u_{k-1}; d] (eq. 7 / 15); Y_free is kept and
    // becomes the predicted output once Θ ΔU is added.
    OutputSequence& y = result_.predicted_outputs;
    prediction_.free_response(x, u_prev, d, y);
    residual_ = y - y_ref;
    apply_output_weight<Ny, P, Scalar>(tuning_.Q, residual_, weighted_);
    prediction_.forced_response_transpose(weighted_, gradient_);
    problem_.g.template head<num_moves>() = gradient_;
    const InputLimits<Nu, Scalar>& limits = tuning_.input_limits;
    for (int m = 0; m < M; ++m) {
      problem_.lbA.template segment<Nu>(m * Nu) = limits.u_min - u_prev;
      problem_.ubA.template segment<Nu>(m * Nu) = limits.u_max - u_prev;
    }
    if constexpr (Pc > 0) {
      const OutputLimits<Ny, Scalar>& soft = tuning_.output_limits;
      for (int j = 0; j < Pc; ++j) {
        for (int i = 0; i < Ny; ++i) {
          problem_.ubA(upper_row(j, i)) = soft.y_max(i) - y(j * Ny + i);
          problem_.lbA(upper_row(j, i) + 1) = soft.y_min(i) - y(j * Ny + i);
        }
      }
    }
    // Without soft limits A is constant (set in configure) and the hot path passes only g and
    // the bounds; with them the rows of Θ follow the model, and the solver compares A.
    const auto& qp = refactorize ? solver_.solve(problem_)
                     : Pc == 0   ? solver_.resolve(problem_.vectors())
                                 : solver_.resolve(problem_);
    result_.qp_status = qp.status;
    result_.iterations = qp.iterations;
    if (qp.status != QpStatus::Success || !all_finite(qp.x)) {
      solver_.reset();
      return fail(MpcStatus::SolverFailed, x, d, u_prev);
    }
    // Clip the QP's round-off (primal tolerance) so that u never leaves the box nor one move
    // from u_{k-1}. The QP's tolerance is relative to the problem's magnitudes: with a huge
    // u_{k-1} outside the box it accepted a first move that only reaches the box by round-off
    // (fuzzing: u_{k-1} = 3.5e30, the box 2.3e15 beyond one move). When the box and the move
    // interval do not meet, the step is infeasible: the safe input.
    const InputVector lowest = (u_prev + limits.du_min).cwiseMax(limits.u_min);
    const InputVector highest = (u_prev + limits.du_max).cwiseMin(limits.u_max);
    if (!(lowest.array() <= highest.array()).all()) {
      result_.qp_status = QpStatus::Infeasible;
      solver_.reset();
      return fail(MpcStatus::SolverFailed, x, d, u_prev);
    }
    result_.delta_u = qp.x.template head<num_moves>();
    result_.u = (u_prev + result_.delta_u.template head<Nu>()).cwiseMax(lowest).cwiseMin(highest);
    result_.delta_u.template head<Nu>() = result_.u - u_prev;
    prediction_.add_forced_response(result_.delta_u, y);
    result_.slack = Pc > 0 ? std::max(Scalar(0), qp.x(num_variables - 1)) : Scalar(0);
    result_.status = MpcStatus::Success;
    last_u_ = result_.u;
    return result_;
  }

  /// The failure policy documented on MpcResult.
  [[nodiscard]] const Result& fail(MpcStatus status, const StateVector& x,
                                   const DisturbanceVector& d, const InputVector& u_prev) noexcept {
    InputVector base;
    for (int i = 0; i < Nu; ++i) base(i) = std::isfinite(u_prev(i)) ? u_prev(i) : last_u_(i);
    result_.status = status;
    if (status != MpcStatus::SolverFailed) {
      result_.qp_status = QpStatus::NotConfigured;
      result_.iterations = 0;
    }
    result_.u = tuning_.input_limits.safe_input(base);
    result_.delta_u.setZero();
    result_.delta_u.template head<Nu>() = result_.u - base;
    result_.slack = Scalar(0);
    OutputSequence& y = result_.predicted_outputs;
    const bool predictable = configured_ && all_finite(x) && all_finite(d);
    if (predictable) {
      prediction_.free_response(x, base, d, y);
      prediction_.add_forced_response(result_.delta_u, y);
    }
    if (!predictable || !all_finite(y)) y.setZero();
    last_u_ = result_.u;
    return result_;
  }

  PredictionType prediction_{};
  Problem problem_{};
  Solver solver_{};
  Result result_{};
  Tuning tuning_{};
  Matrix<Ny, Nx, Scalar> C_ = Matrix<Ny, Nx, Scalar>::Zero();
  Matrix<Ny, Nu, Scalar> D_ = Matrix<Ny, Nu, Scalar>::Zero();
  DisturbanceMatrix E_ = DisturbanceMatrix::Zero();
  StateMatrix nominal_A_ = StateMatrix::Identity();
  InputMatrix nominal_B_ = InputMatrix::Zero();
  StateMatrix accepted_A_ = StateMatrix::Identity();
  InputMatrix accepted_B_ = InputMatrix::Zero();
  ValidityPolicy validity_{};
  Scalar radius_bound_ = Scalar(1);
  long rejected_models_ = 0;
  OutputSequence residual_ = OutputSequence::Zero();
  OutputSequence weighted_ = OutputSequence::Zero();
  MoveVector gradient_ = MoveVector::Zero();
  InputVector last_u_ = InputVector::Zero();
  bool configured_ = false;
};

}  // namespace ampc
