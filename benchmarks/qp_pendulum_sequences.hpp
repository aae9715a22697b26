#pragma once
// Pendulum condensed MPC QP sequences for the qp benchmarks, built without the mpc module: the
// example's prediction model (per axis G(s) = ((J − L·c)s² + k)/(J s² + k), the linearized
// pendulum of eq. 3–5 from cart position to sphere position, in controllable canonical form; 2
// inputs, 2 outputs, 4 states; ZOH at dt = 0.01 s). The Δu-form
// condensing of eq. 6–7 (P = 70, M = 10, Q = 10·I, R = 80·I) gives 20 variables; the cart limits
// |u_{k+i}| ≤ u_max (i < M) are the 20 two-sided general rows and |Δu| ≤ Δu_max the bounds.
// A closed loop of the nominal model (state known) records one QP per sample.

#include <ampc/core/core.hpp>
#include <ampc/qp/qp.hpp>

#include <Eigen/Dense>
#include <pendulum/prediction_model.hpp>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace ampc::bench {

inline constexpr int pendulum_states = 4;
inline constexpr int pendulum_inputs = 2;
inline constexpr int pendulum_outputs = 2;
inline constexpr int prediction_horizon = 70;
inline constexpr int control_horizon = 10;
inline constexpr int qp_variables = pendulum_inputs * control_horizon;  // ΔU
inline constexpr int qp_rows = pendulum_inputs * control_horizon;       // u_{k+i}, i < M

using PendulumModel = DiscreteStateSpace<pendulum_states, pendulum_inputs, pendulum_outputs>;
using PendulumQp = QpProblem<qp_variables, qp_rows>;

/// The pendulum's prediction model of eq. 4–5 (the example's, compiled once in
/// pendulum_controllers; x and y axes identical).
inline PendulumModel pendulum_model(double dt = 0.01) {
  return pendulum::make_prediction_model(pendulum::Parameters{}, dt).value.discrete;
}

/// Condensed prediction \f$Y = \Psi x_k + \Gamma u_{k-1} + \Theta \Delta U\f$ over P samples
/// (outputs y_k … y_{k+P−1}, inputs held after M), and the QP data of eq. 7.
struct CondensedPendulum {
  Eigen::MatrixXd psi;             // (P·Ny)×Nx
  Eigen::MatrixXd gamma;           // (P·Ny)×Nu
  Eigen::MatrixXd theta;           // (P·Ny)×(M·Nu)
  Eigen::MatrixXd weighted_theta;  // Θᵀ Q̄, (M·Nu)×(P·Ny)
  PendulumQp base;                 // H = ΘᵀQ̄Θ + R̄ and the cart-limit rows A (constant)

  explicit CondensedPendulum(const PendulumModel& model, double q = 10.0, double r = 80.0) {
    constexpr int P = prediction_horizon, M = control_horizon;
    constexpr int Nx = pendulum_states, Nu = pendulum_inputs, Ny = pendulum_outputs;
    psi.resize(P * Ny, Nx);
    gamma.resize(P * Ny, Nu);
    theta = Eigen::MatrixXd::Zero(P * Ny, M * Nu);
    // step_response(i) = C Σ_{l<i} A^{i-1-l} B + D: output i for a unit input held from 0 on.
    std::vector<Eigen::MatrixXd> step_response(P);
    Eigen::MatrixXd a_power = Eigen::MatrixXd::Identity(Nx, Nx);
    Eigen::MatrixXd input_sum = Eigen::MatrixXd::Zero(Nx, Nu);
    for (int i = 0; i < P; ++i) {
      psi.block(i * Ny, 0, Ny, Nx) = model.C * a_power;
      step_response[i] = model.C * input_sum + model.D;
      input_sum = model.A * input_sum + model.B;
      a_power = model.A * a_power;
    }
    for (int i = 0; i < P; ++i) {
      gamma.block(i * Ny, 0, Ny, Nu) = step_response[i];
      for (int j = 0; j < M && j <= i; ++j) {
        theta.block(i * Ny, j * Nu, Ny, Nu) = step_response[i - j];
      }
    }
    weighted_theta = q * theta.transpose();
    const Eigen::MatrixXd H =
        weighted_theta * theta + r * Eigen::MatrixXd::Identity(M * Nu, M * Nu);
    base.H = 0.5 * (H + H.transpose());
    // u_{k+i} = u_{k−1} + Σ_{j≤i} Δu_{k+j}: block lower-triangular identities.
    base.A.setZero();
    for (int i = 0; i < M; ++i) {
      for (int j = 0; j <= i; ++j) {
        base.A.block<Nu, Nu>(i * Nu, j * Nu).setIdentity();
      }
    }
  }
};

/// What changes from one QP of a sequence to the next (H and A stay constant).
struct QpStep {
  Vector<qp_variables> g;
  Vector<qp_rows> lbA, ubA;
  Vector<qp_variables> lb, ub;
};

/// A recorded closed-loop sequence.
struct QpSequence {
  std::string name;
  PendulumQp base;
  std::vector<QpStep> steps;
  double constrained_fraction = 0;  // share of steps whose optimum has an active constraint
  double mean_active = 0;           // mean number of active constraints

  /// Writes step @p k into @p problem (H and A are taken from base once).
  void load(std::size_t k, PendulumQp& problem) const {
    problem.g = steps[k].g;
    problem.lbA = steps[k].lbA;
    problem.ubA = steps[k].ubA;
    problem.lb = steps[k].lb;
    problem.ub = steps[k].ub;
  }
};

enum class Scenario { CircleTracking, DisturbanceRejection };

/// Limits of the cart (|u| ≤ cart_limit, m) and of its step (|Δu| ≤ step_limit, m per sample).
struct ScenarioLimits {
  double cart_limit = 0.25;
  double step_limit = 0.004;
};

/// Runs the closed loop of the nominal model with the MPC of eq. 6–7 and records every QP.
/// Tracking: a 30 cm circle of period 5 s for the sphere, starting from rest (the start and
/// the circle's extremes saturate the cart). Disturbance rejection: regulation to 0 with an
/// input disturbance pulse (+15 cm / −10 cm on the carts for 0.5 s) at t = 1 s.
inline QpSequence record_sequence(Scenario scenario, int samples, ScenarioLimits limits = {}) {
  constexpr int P = prediction_horizon, M = control_horizon;
  constexpr int Nu = pendulum_inputs, Ny = pendulum_outputs;
  const PendulumModel model = pendulum_model();
  const CondensedPendulum condensed(model);
  QpSequence sequence;
  sequence.name = scenario == Scenario::CircleTracking ? "tracking" : "disturbance";
  sequence.base = condensed.base;
  ActiveSetSolver<qp_variables, qp_rows> solver;
  (void)solver.set_hessian(sequence.base.H);
  PendulumQp problem = sequence.base;
  Vector<pendulum_states> x = Vector<pendulum_states>::Zero();
  Vector<Nu> u_previous = Vector<Nu>::Zero();
  const double dt = model.dt;
  const double omega = 2 * std::numbers::pi / 5.0;
  const auto reference = [&](double t) {
    Vector<Ny> y = Vector<Ny>::Zero();
    if (scenario == Scenario::CircleTracking)
      y << 0.3 * std::cos(omega * t), 0.3 * std::sin(omega * t);
    return y;
  };
  const auto disturbance = [&](double t) {
    Vector<Nu> d = Vector<Nu>::Zero();
    if (scenario == Scenario::DisturbanceRejection && t >= 1.0 && t < 1.5) d << 0.15, -0.10;
    return d;
  };
  int constrained = 0;
  long active = 0;
  Eigen::VectorXd targets(P * Ny);
  for (int k = 0; k < samples; ++k) {
    const double t = k * dt;
    for (int i = 0; i < P; ++i) targets.segment<Ny>(i * Ny) = reference(t + i * dt);
    const Eigen::VectorXd free_response = condensed.psi * x + condensed.gamma * u_previous;
    QpStep step;
    step.g = condensed.weighted_theta * (free_response - targets);
    for (int i = 0; i < M; ++i) {
      step.lbA.segment<Nu>(i * Nu) = Vector<Nu>::Constant(-limits.cart_limit) - u_previous;
      step.ubA.segment<Nu>(i * Nu) = Vector<Nu>::Constant(limits.cart_limit) - u_previous;
    }
    step.lb.setConstant(-limits.step_limit);
    step.ub.setConstant(limits.step_limit);
    sequence.steps.push_back(step);
    sequence.load(sequence.steps.size() - 1, problem);
    const auto& result = solver.resolve(problem);
    const Vector<Nu> u = u_previous + result.x.head<Nu>();
    constrained += result.active_constraints > 0;
    active += result.active_constraints;
    x = model.next_state(x, u + disturbance(t));
    u_previous = u;
  }
  sequence.constrained_fraction = double(constrained) / samples;
  sequence.mean_active = double(active) / samples;
  return sequence;
}

}  // namespace ampc::bench
