#pragma once
// The paper's three outer-loop controllers and their combination on the prediction model of
// eq. 4–5, each an estimator plus an MPC with the paper's tuning (Q = diag(10, 10),
// R = diag(80, 80), P = 70, M = 10, Δt = 10 ms), generic in the scalar:
//   mpc          LinearMpc + KalmanFilter on x (eq. 4–7);
//   adaptive     AdaptiveMpc + UKF on [x; θ] with θ₁…θ₆ in eq. 10's structure (eq. 8–12), θ̂
//                projected onto a stability set, adapted models checked before use;
//   dr           OffsetFreeMpc + the Kalman filter on [x; d] with d entering like the input,
//                E = B (eq. 13–17);
//   adaptive-dr  AdaptiveOffsetFreeMpc + UKF on [x; d; θ] (eq. 8–17 combined): a force is
//                estimated as d, a model error as θ.
// This header needs Eigen and ampc's control headers only (no Boost, no simulation, no I/O, no
// heap): the firmware of examples/pendulum/embedded includes it as the host programs do. The
// member definitions are in outer_controllers_impl.hpp, included by the one translation unit
// per scalar that instantiates them (controllers.cpp: double, controllers_float.cpp: float).

#include <ampc/estimation/estimation.hpp>
#include <ampc/mpc/mpc.hpp>

#include <pendulum/parameters.hpp>

#include <type_traits>
#include <utility>

namespace pendulum {

/// The paper's MPC tuning shared by all three controllers: P = 70, M = 10, Δt = 10 ms.
inline constexpr int prediction_horizon = 70;
/// Control horizon M.
inline constexpr int control_horizon = 10;
/// Outer-loop sample time Δt in s.
inline constexpr double outer_sample_time = 0.01;

/// The reference preview Y_d = [r_d(t_k); r_d(t_{k+1}); …; r_d(t_{k+P−1})] (2P) in @p Scalar.
template <typename Scalar>
using BasicReferencePreview = ampc::Vector<2 * prediction_horizon, Scalar>;
/// The reference preview of the double controllers.
using ReferencePreview = BasicReferencePreview<double>;

/// What an outer controller reports for one sample, in the controller's @p Scalar.
///
/// **Estimator failures.** A filter step or projection that does not succeed leaves the
/// estimate as it was (the prediction, for a rejected measurement update); the MPC then runs
/// on that finite estimate, never on NaN, and the failure is counted
/// (RunSummary::estimator_failures).
template <typename Scalar>
struct BasicControlDecision {
  ampc::Vector<2, Scalar> u = ampc::Vector<2, Scalar>::Zero();  ///< cart set-points (m)
  int qp_iterations = 0;  ///< active-set iterations of this sample's QP
  /// The MPC step's status (Success: its QP solved; otherwise u is the safe input).
  ampc::MpcStatus mpc_status = ampc::MpcStatus::Success;
  /// The QP's status (NotConfigured when the MPC rejected the step before posing it).
  ampc::QpStatus qp_status = ampc::QpStatus::Success;
  /// The estimator's: the filter step's status, or the projection's when that failed.
  ampc::EstimationStatus estimator_status = ampc::EstimationStatus::Success;
  bool has_parameters = false;  ///< θ̂ below is meaningful (adaptive MPC)
  ampc::Vector<6, Scalar> parameters = ampc::Vector<6, Scalar>::Zero();  ///< θ̂₁ … θ̂₆ (eq. 10)
  bool has_disturbance = false;  ///< d̂ below is meaningful (MPC with disturbance rejection)
  ampc::Vector<2, Scalar> disturbance = ampc::Vector<2, Scalar>::Zero();  ///< d̂ (eq. 13)
  bool model_rejected = false;  ///< the adaptive MPC's validity policy rejected this sample's model

  /// The MPC step succeeded (its QP solved).
  [[nodiscard]] bool solved() const noexcept { return ampc::succeeded(mpc_status); }
  /// The estimator's step (and projection) succeeded.
  [[nodiscard]] bool estimator_ok() const noexcept { return ampc::succeeded(estimator_status); }
  /// The same decision with its vectors in @p T (the simulation records double).
  template <typename T>
  [[nodiscard]] BasicControlDecision<T> cast() const noexcept {
    return {u.template cast<T>(),
            qp_iterations,
            mpc_status,
            qp_status,
            estimator_status,
            has_parameters,
            parameters.template cast<T>(),
            has_disturbance,
            disturbance.template cast<T>(),
            model_rejected};
  }
};
/// The decision of the double controllers.
using ControlDecision = BasicControlDecision<double>;

/// The scalar a controller computes in: its nested `Scalar`, double when it has none.
template <typename C>
struct controller_scalar {
  using type = double;  ///< double by default
};
/// A controller with a nested `Scalar` computes in it.
template <typename C>
requires requires {
  typename C::Scalar;
}
struct controller_scalar<C> {
  using type = typename C::Scalar;  ///< the controller's own
};

/// An outer-loop controller: one noexcept call per sample with the measured sphere position y
/// and the reference preview, filling a decision, all in the controller's scalar S.
///
/// | expression | meaning |
/// |---|---|
/// | `c.step(y, preview, decision)` | estimator update with y, MPC solve, decision.u = u_k |
template <typename C, typename S = typename controller_scalar<C>::type>
concept OuterLoopController = requires(C& c, const ampc::Vector<2, S>& y,
                                       const BasicReferencePreview<S>& preview,
                                       BasicControlDecision<S>& decision) {
  { c.step(y, preview, decision) }
  noexcept;
};

/// Noise models of the three estimators (the tuning knobs; docs/pendulum.md gives the reasons).
/// Covariances are per outer sample, in the units of the canonical states z (y = 9.39 z₁ + D u)
/// and of y (m).
struct EstimatorTuning {
  /// Measurement noise of y: the encoder quantization and noise seen through r(q), ≈ 0.3 mm.
  double measurement_variance = 1e-7;
  /// Process noise of the position-like states z₁.
  double position_variance = 1e-10;
  /// Process noise of the acceleration-row states z₂ (where eq. 10 and E = B act).
  double rate_variance = 1e-8;
  /// Random-walk variance of θ₁…θ₄ (the A entries of eq. 10) per sample (chosen by
  /// pendulum_tuning, as are θ₅, θ₆'s, the initial variance and both q_d).
  double theta_a_variance = 1e-11;
  /// Random-walk variance of θ₅, θ₆ (the B entries of eq. 10) per sample.
  double theta_b_variance = 1e-11;
  /// Initial variance of θ (θ̂₀ = 0): 1000 samples of its random walk.
  double theta_initial_variance = 1e-8;
  /// Leakage σ of θ towards the nominal model per sample (ParameterAugmentedModel::
  /// set_parameter_leakage), a 100 s time constant; 0 is eq. 11's random walk, with which θ̂
  /// drifts for 20 minutes on the added-mass plant and tracking degrades 20× (the soak).
  double theta_leakage = 1e-4;
  /// Random-walk variance of the input disturbance d (m²) per sample.
  double disturbance_variance = 1e-9;
  /// Random-walk variance of d in the joint estimator of adaptive-dr (m²) per sample.
  double joint_disturbance_variance = 1e-8;
  /// Keep θ̂ in the constraint set (the Jury stability triangle of each axis' 2×2 block with
  /// radius `stability_radius`, and input gains ≥ `min_input_gain` × nominal) by projecting the
  /// UKF's estimate after each update (EstimateProjection). On by the choice of pendulum_tuning
  /// (at the chosen adaptation speed on and off score within 1 %, and its tie-break prefers θ̂
  /// kept in the set; the MPC's model check then never has to refuse a model).
  bool constrain_parameters = true;
  /// Radius of the Jury triangles: every eigenvalue of each axis' block within it.
  double stability_radius = 1.0;
  /// Smallest input gain B(3,1) + θ₅, B(4,2) + θ₆ as a fraction of the nominal one (one-sided:
  /// the added mass needs larger gains).
  double min_input_gain = 0.5;
};

/// Weights, limits and output window of the three MPCs, in @p Scalar.
template <typename Scalar>
using BasicMpcTuning = ampc::MpcTuning<2, 2, Scalar>;
/// The tuning of the double controllers.
using MpcTuning = BasicMpcTuning<double>;

/// Cart travel limit |x_c|, |y_c| ≤ 0.45 m: the usable half-stroke of the cross table's axes.
inline constexpr double cart_travel_limit = 0.45;
/// Set-point move limit |Δu| ≤ 2 cm per 10 ms sample, i.e. 2 m/s cart speed (the inner loop's
/// force limit accelerates the y axis at ≈ 39 m/s², so it follows such steps within a sample).
inline constexpr double cart_move_limit = 0.02;

/// The paper's tuning, Q = diag(10, 10), R = diag(80, 80), with the cart-travel and Δu limits
/// above and the cost of eq. 6 over y_k … y_{k+P−1}.
[[nodiscard]] inline MpcTuning paper_tuning() {
  MpcTuning tuning;
  tuning.Q = 10 * ampc::Matrix<2, 2>::Identity();
  tuning.R = 80 * ampc::Matrix<2, 2>::Identity();
  tuning.input_limits.u_min.setConstant(-cart_travel_limit);
  tuning.input_limits.u_max.setConstant(cart_travel_limit);
  tuning.input_limits.du_min.setConstant(-cart_move_limit);
  tuning.input_limits.du_max.setConstant(cart_move_limit);
  tuning.window = ampc::OutputWindow::CurrentStep;
  return tuning;
}

/// Everything the three controllers share: the prediction model, the MPC tuning, the
/// estimator tuning (double: the design values; a float controller rounds them once, at setup).
struct ControllerSettings {
  Parameters model_parameters{};   ///< what the controllers believe (Table 1, no added mass)
  MpcTuning mpc = paper_tuning();  ///< weights and limits
  EstimatorTuning estimator{};     ///< noise models
};

/// The pendulum sizes: Nx = 4, Nu = 2, Ny = 2, P = 70, M = 10.
template <typename Scalar>
using BasicNominalMpc = ampc::LinearMpc<4, 2, 2, prediction_horizon, control_horizon, Scalar>;
/// The adaptive MPC of eq. 8–10 at the pendulum sizes.
template <typename Scalar>
using BasicAdaptiveMpc = ampc::AdaptiveMpc<4, 2, 2, prediction_horizon, control_horizon, Scalar>;
/// The MPC with disturbance rejection of eq. 13–15, two input disturbances.
template <typename Scalar>
using BasicOffsetFreeMpc =
    ampc::OffsetFreeMpc<4, 2, 2, 2, prediction_horizon, control_horizon, Scalar>;
/// The joint adaptive MPC with disturbance rejection (eq. 8–17), two input disturbances.
template <typename Scalar>
using BasicAdaptiveOffsetFreeMpc =
    ampc::AdaptiveOffsetFreeMpc<4, 2, 2, 2, prediction_horizon, control_horizon, Scalar>;
/// The parameter model of eq. 8–10 on the prediction model's states.
template <typename Scalar>
using BasicParameterModel = ampc::ParameterAugmentedModel<4, 2, 2, 6, Scalar>;
/// The constraint set on θ: two Jury triangles and two input-gain floors.
template <typename Scalar>
using BasicParameterConstraints = ampc::LinearConstraints<8, 6, Scalar>;
/// The nominal MPC of the host programs (double).
using NominalMpc = BasicNominalMpc<double>;
/// The adaptive MPC in double.
using AdaptiveMpc = BasicAdaptiveMpc<double>;
/// The MPC with disturbance rejection in double.
using OffsetFreeMpc = BasicOffsetFreeMpc<double>;
/// The joint adaptive MPC with disturbance rejection in double.
using AdaptiveOffsetFreeMpc = BasicAdaptiveOffsetFreeMpc<double>;
/// The parameter model in double.
using ParameterModel = BasicParameterModel<double>;
/// The constraint set on θ in double.
using ParameterConstraints = BasicParameterConstraints<double>;
/// The discrete prediction model of eq. 4–5 in @p Scalar.
template <typename Scalar>
using DiscreteModel = ampc::DiscreteStateSpace<4, 2, 2, Scalar>;

/// The constraint set of `EstimatorTuning::constrain_parameters` for @p model.
template <typename Scalar>
[[nodiscard]] BasicParameterConstraints<Scalar> parameter_constraints(
    const BasicParameterModel<Scalar>& model, const EstimatorTuning& tuning);

/// @p model with its matrices rounded to @p T (the float controllers' model is the double
/// design's, rounded once).
template <typename T, typename Scalar>
[[nodiscard]] DiscreteModel<T> cast_model(const DiscreteModel<Scalar>& model) noexcept {
  DiscreteModel<T> m;
  m.A = model.A.template cast<T>();
  m.B = model.B.template cast<T>();
  m.C = model.C.template cast<T>();
  m.D = model.D.template cast<T>();
  m.dt = static_cast<T>(model.dt);
  return m;
}

/// What the four controllers below share: whether their estimator and MPC accepted the setup.
class OuterControllerSetup {
 public:
  /// True when the filter and the MPC accepted their setup.
  [[nodiscard]] bool ok() const noexcept { return ok_; }

 protected:
  bool ok_ = false;  ///< set by the controller's constructor
};

/// `mpc`: the nominal MPC of eq. 6–7 with a Kalman filter on the canonical states.
template <typename ScalarT = double>
class BasicNominalController : public OuterControllerSetup {
 public:
  using Scalar = ScalarT;  ///< the type the filter and the MPC compute in

  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  BasicNominalController(const DiscreteModel<Scalar>& model, const ControllerSettings& settings);

  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const ampc::Vector<2, Scalar>& y, const BasicReferencePreview<Scalar>& preview,
            BasicControlDecision<Scalar>& decision) noexcept;

 private:
  ampc::KalmanFilter<4, 2, 2, Scalar> filter_;
  BasicNominalMpc<Scalar> mpc_;
};

/// `adaptive`: eq. 8–12. A UKF on [x; θ] estimates the six parameters of eq. 10, θ̂ is
/// projected onto `parameter_constraints`, and the MPC rebuilds its prediction (H(θ̂), F(θ̂))
/// from A(θ̂), B(θ̂) every sample unless its validity policy rejects the model.
template <typename ScalarT = double>
class BasicAdaptiveController : public OuterControllerSetup {
 public:
  using Scalar = ScalarT;  ///< the type the filter and the MPC compute in

 private:
  using Augmented = BasicParameterModel<Scalar>;
  using Process = decltype(std::declval<const Augmented&>().process());
  using Measurement = decltype(std::declval<const Augmented&>().measurement());

 public:
  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  BasicAdaptiveController(const DiscreteModel<Scalar>& model, const ControllerSettings& settings);

  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const ampc::Vector<2, Scalar>& y, const BasicReferencePreview<Scalar>& preview,
            BasicControlDecision<Scalar>& decision) noexcept;

 private:
  Augmented augmented_;
  bool leakage_ok_;  // before filter_: the filter's process copies the model with its leakage
  ampc::UnscentedKalmanFilter<10, 2, 2, Process, Measurement, Scalar> filter_;
  ampc::EstimateProjection<10, 8, Scalar> projection_;
  BasicAdaptiveMpc<Scalar> mpc_;
  bool constrained_ = true;
};

/// `dr`: eq. 13–17. A Kalman filter on [x; d] with d entering like the input (E = B, an input
/// disturbance: it lumps the pulse force, friction and model errors into cart-position
/// offsets, which the two outputs make observable), and the MPC predicting with d̂.
template <typename ScalarT = double>
class BasicDisturbanceRejectionController : public OuterControllerSetup {
 public:
  using Scalar = ScalarT;  ///< the type the filter and the MPC compute in

  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  BasicDisturbanceRejectionController(const DiscreteModel<Scalar>& model,
                                      const ControllerSettings& settings);

  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const ampc::Vector<2, Scalar>& y, const BasicReferencePreview<Scalar>& preview,
            BasicControlDecision<Scalar>& decision) noexcept;

 private:
  ampc::KalmanFilter<6, 2, 2, Scalar> filter_;
  BasicOffsetFreeMpc<Scalar> mpc_;
};

/// `adaptive-dr`: eq. 8–17 combined. A UKF on the joint model [x; d; θ]
/// (`ampc::with_disturbance(parameter model, E = B)`) explains a force by d̂ and a model error
/// by θ̂ (projected like `adaptive`'s), and the joint MPC predicts with A(θ̂), B(θ̂) and d̂.
template <typename ScalarT = double>
class BasicAdaptiveDisturbanceRejectionController : public OuterControllerSetup {
 public:
  using Scalar = ScalarT;  ///< the type the filter and the MPC compute in

 private:
  using Joint = ampc::ParameterAugmentedModel<6, 2, 2, 6, Scalar>;
  using Process = decltype(std::declval<const Joint&>().process());
  using Measurement = decltype(std::declval<const Joint&>().measurement());

 public:
  /// @param model the discrete prediction model of eq. 4–5, @param settings tuning
  BasicAdaptiveDisturbanceRejectionController(const DiscreteModel<Scalar>& model,
                                              const ControllerSettings& settings);

  /// The state estimator (to inspect its estimate and covariance).
  [[nodiscard]] const auto& filter() const noexcept { return filter_; }

  /// One outer sample (the @ref OuterLoopController interface).
  void step(const ampc::Vector<2, Scalar>& y, const BasicReferencePreview<Scalar>& preview,
            BasicControlDecision<Scalar>& decision) noexcept;

 private:
  Joint joint_;
  ampc::UnscentedKalmanFilter<12, 2, 2, Process, Measurement, Scalar> filter_;
  ampc::EstimateProjection<12, 8, Scalar> projection_;
  BasicAdaptiveOffsetFreeMpc<Scalar> mpc_;
  bool constrained_ = true;
};

/// The host programs' controllers: double.
using NominalController = BasicNominalController<double>;
/// `adaptive` in double.
using AdaptiveController = BasicAdaptiveController<double>;
/// `dr` in double.
using DisturbanceRejectionController = BasicDisturbanceRejectionController<double>;
/// `adaptive-dr` in double.
using AdaptiveDisturbanceRejectionController = BasicAdaptiveDisturbanceRejectionController<double>;

static_assert(OuterLoopController<NominalController>);
static_assert(OuterLoopController<AdaptiveController>);
static_assert(OuterLoopController<DisturbanceRejectionController>);
static_assert(OuterLoopController<AdaptiveDisturbanceRejectionController>);
static_assert(OuterLoopController<BasicAdaptiveController<float>>);

}  // namespace pendulum
