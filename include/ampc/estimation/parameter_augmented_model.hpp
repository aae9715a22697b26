#pragma once
/// @file
/// Parameter-augmented model of the adaptive MPC (the paper's eq. 8–12): a nominal discrete
/// model whose A and B depend affinely on parameters θ, with the extended state [x; θ].

#include <ampc/core/model_status.hpp>
#include <ampc/core/state_space.hpp>
#include <ampc/estimation/disturbance_model.hpp>

#include <array>
#include <cstddef>

namespace ampc {

/// Linear model with parameter-dependent matrices (eq. 8–10)
/// \f[A(\theta) = A + \sum_{i=1}^{N_p} \theta_i A_i,\quad
///    B(\theta) = B + \sum_{i=1}^{N_p} \theta_i B_i,\quad y = C x + D u,\f]
/// and its extended-state form (eq. 11–12) for estimating θ with an
/// `UnscentedKalmanFilter`: \f$x_e = [x; \theta]\f$,
/// \f$f(x_e, u) = [A(\theta) x + B(\theta) u;\ \theta]\f$ (constant parameters; their
/// random-walk noise is the θ block of the filter's Q; optionally decaying towards 0, see
/// `set_parameter_leakage`), \f$h(x_e, u) = C x + D u\f$.
/// The structure matrices \f$A_i, B_i\f$ are constant; entrywise structures of any size come
/// from `make_entrywise_parameter_model`, the paper's eq. 10 choice is
/// `make_acceleration_parameter_model`. The current \f$A(\hat\theta), B(\hat\theta)\f$ go to
/// the adaptive MPC through `system`.
/// @tparam Nx states, @tparam Nu inputs, @tparam Ny outputs, @tparam Np parameters
template <int Nx, int Nu, int Ny, int Np, typename Scalar = double>
class ParameterAugmentedModel {
 public:
  static constexpr int num_states = Nx;                    ///< Nx
  static constexpr int num_inputs = Nu;                    ///< Nu
  static constexpr int num_outputs = Ny;                   ///< Ny
  static constexpr int num_parameters = Np;                ///< Np
  static constexpr int num_augmented_states = Nx + Np;     ///< Nx + Np, the size of x_e
  using scalar_type = Scalar;                              ///< floating-point type
  using Nominal = DiscreteStateSpace<Nx, Nu, Ny, Scalar>;  ///< the model at θ = 0
  using StateVector = Vector<Nx, Scalar>;                  ///< x, Nx
  using InputVector = Vector<Nu, Scalar>;                  ///< u, Nu
  using OutputVector = Vector<Ny, Scalar>;                 ///< y, Ny
  using ParameterVector = Vector<Np, Scalar>;              ///< θ, Np
  using AugmentedVector = Vector<Nx + Np, Scalar>;         ///< x_e = [x; θ], Nx + Np
  using StateMatrix = Matrix<Nx, Nx, Scalar>;              ///< A and A_i, Nx×Nx
  using InputMatrix = Matrix<Nx, Nu, Scalar>;              ///< B and B_i, Nx×Nu

  /// Nominal model A = I, B = C = D = 0, and all structure matrices zero.
  ParameterAugmentedModel() = default;
  /// The nominal model, with all structure matrices zero (θ has no effect until
  /// `set_structure`).
  explicit ParameterAugmentedModel(const Nominal& nominal) noexcept : nominal_(nominal) {}

  /// Sets how parameter i enters: \f$\partial A/\partial\theta_i = A_i\f$,
  /// \f$\partial B/\partial\theta_i = B_i\f$.
  /// @param i  parameter index, 0 ≤ i < Np (0-based: θ₁ of the paper is i = 0)
  /// @param Ai Nx×Nx, @param Bi Nx×Nu
  /// @return false (nothing changes) when i is out of range or a matrix is not finite
  [[nodiscard]] bool set_structure(int i, const StateMatrix& Ai, const InputMatrix& Bi) noexcept {
    if (i < 0 || i >= Np || !Ai.allFinite() || !Bi.allFinite()) return false;
    a_structure_.template middleCols<Nx>(i * Nx) = Ai;
    b_structure_.template middleCols<Nu>(i * Nu) = Bi;
    return true;
  }

  /// Lets θ decay towards 0, the nominal model, between samples:
  /// \f$\theta_{k+1} = (1 - \sigma)\,\theta_k\f$ (plus the filter's random walk) instead of
  /// eq. 11's constant parameters — a first-order Gauss–Markov parameter model, the
  /// "leakage" (σ-modification) of adaptive control. Without excitation θ then cannot drift
  /// without bound and its variance settles at \f$q_\theta / (1 - (1 - \sigma)^2)\f$ instead
  /// of growing by \f$q_\theta\f$ per sample. Set it before taking `process()`.
  /// @param sigma leakage per sample, 0 ≤ σ < 1 (0, the default, is eq. 11; Δt/σ is the
  ///              time constant of the decay)
  /// @return false (nothing changes) unless 0 ≤ σ < 1
  [[nodiscard]] bool set_parameter_leakage(Scalar sigma) noexcept {
    if (!(sigma >= Scalar(0) && sigma < Scalar(1))) return false;
    leakage_ = sigma;
    return true;
  }
  /// The leakage σ per sample (0: eq. 11's constant parameters).
  [[nodiscard]] Scalar parameter_leakage() const noexcept { return leakage_; }

  /// Replaces the nominal model (the structure is kept).
  void set_nominal(const Nominal& nominal) noexcept { nominal_ = nominal; }
  /// The nominal model (θ = 0).
  [[nodiscard]] const Nominal& nominal() const noexcept { return nominal_; }
  /// Structure matrix \f$A_i\f$ (0 ≤ i < Np), Nx×Nx.
  [[nodiscard]] StateMatrix state_structure(int i) const noexcept {
    return a_structure_.template middleCols<Nx>(i * Nx);
  }
  /// Structure matrix \f$B_i\f$ (0 ≤ i < Np), Nx×Nu.
  [[nodiscard]] InputMatrix input_structure(int i) const noexcept {
    return b_structure_.template middleCols<Nu>(i * Nu);
  }

  /// \f$A(\theta) = A + \sum_i \theta_i A_i\f$ (eq. 8, 10).
  [[nodiscard]] StateMatrix A(const ParameterVector& theta) const noexcept {
    StateMatrix result = nominal_.A;
    for (int i = 0; i < Np; ++i) result += theta(i) * a_structure_.template middleCols<Nx>(i * Nx);
    return result;
  }
  /// \f$B(\theta) = B + \sum_i \theta_i B_i\f$ (eq. 8, 10).
  [[nodiscard]] InputMatrix B(const ParameterVector& theta) const noexcept {
    InputMatrix result = nominal_.B;
    for (int i = 0; i < Np; ++i) result += theta(i) * b_structure_.template middleCols<Nu>(i * Nu);
    return result;
  }
  /// The model at θ: A(θ), B(θ) and the nominal C, D, dt — what the adaptive MPC rebuilds
  /// its prediction matrices from each sample.
  [[nodiscard]] Nominal system(const ParameterVector& theta) const noexcept {
    Nominal result = nominal_;
    result.A = A(theta);
    result.B = B(theta);
    return result;
  }

  /// Extended-state transition (eq. 11 without noise):
  /// \f$[x; \theta] \mapsto [A(\theta) x + B(\theta) u;\ (1 - \sigma)\,\theta]\f$, σ the
  /// leakage (0 unless `set_parameter_leakage`).
  /// @param xe Nx + Np extended state, @param u Nu input
  [[nodiscard]] AugmentedVector next_state(const AugmentedVector& xe,
                                           const InputVector& u) const noexcept {
    // A(θ) x + B(θ) u with A(θ), B(θ) formed first: the same multiply-adds as applying the
    // structure to θ ⊗ x and θ ⊗ u, but as axpys over whole Nx×Nx and Nx×Nu blocks, which
    // vectorize better than the Nx-row products (the UKF calls this for every sigma point).
    const ParameterVector theta = xe.template tail<Np>();
    AugmentedVector next;
    next.template head<Nx>() = A(theta) * xe.template head<Nx>() + B(theta) * u;
    next.template tail<Np>() = (Scalar(1) - leakage_) * xe.template tail<Np>();
    return next;
  }
  /// Measurement of the extended state (eq. 12 without noise): \f$y = [C\ 0] x_e + D u\f$.
  /// @param xe Nx + Np extended state, @param u Nu input
  [[nodiscard]] OutputVector output(const AugmentedVector& xe,
                                    const InputVector& u) const noexcept {
    return nominal_.C * xe.template head<Nx>() + nominal_.D * u;
  }

  /// Extended state \f$[x; \theta]\f$ from its parts.
  [[nodiscard]] static AugmentedVector augment(const StateVector& x,
                                               const ParameterVector& theta) noexcept {
    AugmentedVector xe;
    xe << x, theta;
    return xe;
  }
  /// The x part of an extended state, Nx.
  [[nodiscard]] static StateVector state(const AugmentedVector& xe) noexcept {
    return xe.template head<Nx>();
  }
  /// The θ part of an extended state, Np.
  [[nodiscard]] static ParameterVector parameters(const AugmentedVector& xe) noexcept {
    return xe.template tail<Np>();
  }

  /// Process callable for the UKF: holds a copy of this model and calls `next_state`.
  [[nodiscard]] auto process() const noexcept {
    return [model = *this](const AugmentedVector& xe, const InputVector& u) noexcept {
      return model.next_state(xe, u);
    };
  }
  /// Measurement callable for the UKF: holds copies of C and D, computes eq. 12.
  [[nodiscard]] auto measurement() const noexcept {
    return [c = nominal_.C, d = nominal_.D](const AugmentedVector& xe,
                                            const InputVector& u) noexcept -> OutputVector {
      return c * xe.template head<Nx>() + d * u;
    };
  }

 private:
  Nominal nominal_{};
  Scalar leakage_ = Scalar(0);
  Matrix<Nx, Nx * Np, Scalar> a_structure_ = Matrix<Nx, Nx * Np, Scalar>::Zero();
  Matrix<Nx, Nu * Np, Scalar> b_structure_ = Matrix<Nx, Nu * Np, Scalar>::Zero();
};

/// The joint model of eq. 8–17 combined: the parameter model @p model with the disturbance of
/// eq. 13 appended to its state, \f$x_{k+1} = A(\theta) x_k + B(\theta) u_k + E d_k\f$,
/// \f$d_{k+1} = d_k\f$, so that the extended state is \f$x_e = [x; d; \theta]\f$. The nominal
/// part is `augment_with_disturbance(model.nominal(), E)`; each structure matrix
/// \f$A_i, B_i\f$ acts on the x rows only; the leakage is kept. Its `A(θ)` is
/// \f$\begin{bmatrix}A(\theta) & E\\ 0 & I\end{bmatrix}\f$: the joint adaptive MPC
/// (`AdaptiveOffsetFreeMpc`) takes the top-left Nx×Nx block and the top Nx rows of `B(θ)`.
/// @param model parameter model on x, @param E Nx×Nd disturbance input matrix (finite)
template <int Nx, int Nu, int Ny, int Np, int Nd, typename Scalar>
[[nodiscard]] ParameterAugmentedModel<Nx + Nd, Nu, Ny, Np, Scalar> with_disturbance(
    const ParameterAugmentedModel<Nx, Nu, Ny, Np, Scalar>& model,
    const Matrix<Nx, Nd, Scalar>& E) noexcept {
  using Joint = ParameterAugmentedModel<Nx + Nd, Nu, Ny, Np, Scalar>;
  Joint joint(augment_with_disturbance(model.nominal(), E));
  for (int i = 0; i < Np; ++i) {
    typename Joint::StateMatrix ai = Joint::StateMatrix::Zero();
    typename Joint::InputMatrix bi = Joint::InputMatrix::Zero();
    ai.template topLeftCorner<Nx, Nx>() = model.state_structure(i);
    bi.template topRows<Nx>() = model.input_structure(i);
    static_cast<void>(joint.set_structure(i, ai, bi));
  }
  static_cast<void>(joint.set_parameter_leakage(model.parameter_leakage()));
  return joint;
}

/// Where one parameter enters an entrywise structure: \f$\theta_i\f$ is added to one entry of A
/// or of B (\f$A_i\f$ or \f$B_i\f$ is the unit matrix of that entry), the kind of structure of
/// eq. 10.
struct ParameterEntry {
  /// The matrix that the parameter enters.
  enum class Target { A, B };
  Target matrix = Target::A;  ///< A or B
  int row = 0;                ///< 0-based row
  int column = 0;             ///< 0-based column
};

/// The parameter model on @p nominal whose parameter i adds to the entry `entries[i]` (any Nx,
/// Nu, Np; e.g. uncertain accelerations of a mechanical model).
/// @return the model, or InvalidInput (and a model without structure) when an entry lies
///         outside its matrix
template <int Nx, int Nu, int Ny, std::size_t Np, typename Scalar>
[[nodiscard]] ModelResult<ParameterAugmentedModel<Nx, Nu, Ny, int(Np), Scalar>>
make_entrywise_parameter_model(const DiscreteStateSpace<Nx, Nu, Ny, Scalar>& nominal,
                               const std::array<ParameterEntry, Np>& entries) noexcept {
  using Model = ParameterAugmentedModel<Nx, Nu, Ny, int(Np), Scalar>;
  ModelResult<Model> result{ModelStatus::Success, Model(nominal)};
  for (int i = 0; i < int(Np); ++i) {
    const ParameterEntry& e = entries[static_cast<std::size_t>(i)];
    const bool in_a = e.matrix == ParameterEntry::Target::A;
    const int columns = in_a ? Nx : Nu;
    if (e.row < 0 || e.row >= Nx || e.column < 0 || e.column >= columns) {
      return {ModelStatus::InvalidInput, Model(nominal)};
    }
    typename Model::StateMatrix ai = Model::StateMatrix::Zero();
    typename Model::InputMatrix bi = Model::InputMatrix::Zero();
    (in_a ? ai(e.row, e.column) : bi(e.row, e.column)) = Scalar(1);
    static_cast<void>(result.value.set_structure(i, ai, bi));
  }
  return result;
}

/// The paper's eq. 10 structure for Nx = 4, Nu = 2 (parameters acting on the accelerations,
/// rows 3–4 of the canonical-form model), 1-based positions:
/// θ₁ → A(3,1), θ₂ → A(4,2), θ₃ → A(3,3), θ₄ → A(4,4), θ₅ → B(3,1), θ₆ → B(4,2); an instance of
/// @ref make_entrywise_parameter_model.
/// @param nominal discrete model with Nx = 4, Nu = 2 (any Ny)
/// @return ParameterAugmentedModel<4, 2, Ny, 6> (θ index i is the paper's θ_{i+1})
template <int Ny, typename Scalar>
[[nodiscard]] ParameterAugmentedModel<4, 2, Ny, 6, Scalar> make_acceleration_parameter_model(
    const DiscreteStateSpace<4, 2, Ny, Scalar>& nominal) noexcept {
  using Target = ParameterEntry::Target;
  constexpr std::array<ParameterEntry, 6> eq10{{{Target::A, 2, 0},
                                                {Target::A, 3, 1},
                                                {Target::A, 2, 2},
                                                {Target::A, 3, 3},
                                                {Target::B, 2, 0},
                                                {Target::B, 3, 1}}};
  return make_entrywise_parameter_model(nominal, eq10).value;  // every entry is inside A, B
}

}  // namespace ampc
