#pragma once
// The physical plant of examples/own_plant: a DC gear motor turning an arm in the vertical plane.
// This is the file to replace with your own plant: its parameters with units, its nonlinear
// equations (generic in the scalar, so ampc::linearize differentiates them exactly) and, if you
// want to check your algebra, its linearization written out by hand.
//
//   states  x = [φ  arm angle (rad, 0 = hanging straight down);
//                ω  arm speed (rad/s);
//                i  armature current (A)]
//   inputs  w = [u  armature voltage (V), what the controller commands;
//                τ  load torque on the arm (N·m), what the world does to it]
//
//   J φ̈ = K_t i − b ω − m g l sin φ − τ      (torque balance at the arm's shaft)
//   L i̇ = u − R i − K_e ω                    (armature circuit with back-EMF)
#include <ampc/core/linearize.hpp>
#include <ampc/core/state_space.hpp>

#include <cmath>

namespace own_plant {

/// A small gear motor (12 V, 50:1 gearbox) with a 0.5 kg arm. Motor values are referred to the
/// arm's shaft, i.e. already multiplied by the gear ratio, so the model has one shaft only.
struct MotorArm {
  double resistance = 2.0;         ///< R [Ω], armature resistance
  double inductance = 5.0e-3;      ///< L [H], armature inductance (L/R = 2.5 ms)
  double torque_constant = 1.0;    ///< K_t [N·m/A]: 0.02 N·m/A of the motor × 50
  double back_emf_constant = 1.0;  ///< K_e [V·s/rad]; equals K_t in SI units
  double friction = 0.02;          ///< b [N·m·s/rad], viscous friction of bearings and gears
  double inertia = 0.025;          ///< J [kg·m²]: arm 0.020 + rotor 2·10⁻⁶ × 50²
  double mass = 0.5;               ///< m [kg], the arm
  double arm_length = 0.2;         ///< l [m], pivot to the arm's centre of mass
  double gravity = 9.81;           ///< g [m/s²]
  double voltage_limit = 12.0;     ///< |u| ≤ this [V]: the driver's supply

  /// m g l [N·m]: the gravity torque with the arm horizontal.
  [[nodiscard]] double gravity_torque() const { return mass * gravity * arm_length; }

  /// The voltage that holds the arm at rest at @p angle [rad] against gravity and the load
  /// torque @p load [N·m]: ω = 0 leaves i = u / R and K_t i = m g l sin φ + τ.
  [[nodiscard]] double holding_voltage(double angle, double load = 0.0) const {
    return resistance / torque_constant * (gravity_torque() * std::sin(angle) + load);
  }
};

/// ẋ = f(x, w) of the equations above. Generic in T so that the same function is the simulated
/// plant (T = double) and, through AutoDiff scalars, the source of exact Jacobians.
template <typename T>
[[nodiscard]] ampc::Vector<3, T> dynamics(const MotorArm& p, const ampc::Vector<3, T>& x,
                                          const ampc::Vector<2, T>& w) {
  using ampc::model_constant;
  using std::sin;  // found for double; AutoDiff's sin by argument-dependent lookup
  const T shaft_torque = model_constant<T>(p.torque_constant) * x(2) -
                         model_constant<T>(p.friction) * x(1) -
                         model_constant<T>(p.gravity_torque()) * sin(x(0)) - w(1);
  const T voltage_drop =
      w(0) - model_constant<T>(p.resistance) * x(2) - model_constant<T>(p.back_emf_constant) * x(1);
  ampc::Vector<3, T> dx;
  dx << x(1), shaft_torque / model_constant<T>(p.inertia),
      voltage_drop / model_constant<T>(p.inductance);
  return dx;
}

/// The same equations linearized by hand at rest at @p angle: only sin φ needs a derivative
/// (m g l cos φ, the gravity's stiffness); everything else is already linear.
[[nodiscard]] inline ampc::StateSpace<3, 2, 1> linearized_by_hand(const MotorArm& p, double angle) {
  const double J = p.inertia, L = p.inductance;
  ampc::StateSpace<3, 2, 1> sys;
  sys.A << 0.0, 1.0, 0.0,  // φ̇ = ω
      -p.gravity_torque() * std::cos(angle) / J, -p.friction / J, p.torque_constant / J,  // ω̇
      0.0, -p.back_emf_constant / L, -p.resistance / L;                                   // i̇
  sys.B << 0.0, 0.0,                                                                      //
      0.0, -1.0 / J,       // the load torque brakes the arm
      1.0 / L, 0.0;        // the voltage drives the current
  sys.C << 1.0, 0.0, 0.0;  // only the angle is measured
  return sys;
}

}  // namespace own_plant
