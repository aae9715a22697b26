#pragma once
// Physical parameters of the paper's 3D pendulum (Table 1) and the values the paper does not
// give (carts, drives, friction, the added mass of Fig. 7, encoders), with their sources or
// reasons. docs/pendulum.md explains each choice.

#include <ampc/core/types.hpp>

#include <cmath>
#include <numbers>

namespace pendulum {

using Vector2 = ampc::Vector<2>;
using Vector3 = ampc::Vector<3>;

/// Viscous + smoothed Coulomb friction of the toothed-belt axes (per axis x, y), acting on the
/// cart velocity v: \f$F = -c_v v - F_c \tanh(v / v_s)\f$.
struct BeltFriction {
  bool enabled = true;
  Vector2 viscous{15.0, 30.0};        ///< c_v in N s/m (the y axis has two belts)
  Vector2 coulomb{8.0, 16.0};         ///< F_c in N
  double smoothing_velocity = 0.005;  ///< v_s in m/s: tanh replaces sign(v) below ~v_s
};

/// The mass of Fig. 7 on a universal-mounted spring at the bottom of the sphere (a point mass).
struct AddedMass {
  double mass = 1.0;          ///< m_a in kg (the paper's nominal p̂₂)
  double free_length = 0.10;  ///< ℓ₀ in m, joint to mass, unloaded
  double stiffness = 400.0;   ///< k_s in N/m: static stretch m_a g / k_s ≈ 2.5 cm, axial 3.2 Hz
  double damping = 2.0;       ///< c_s in N s/m along the spring (ζ ≈ 0.05)
  /// c_t in N s/m across the spring: the friction of the universal joint and of the coils that
  /// flex when the spring swings, ζ = c_t / (2 m_a ω_s) ≈ 0.15 of the 1.4 Hz swing at 1 kg
  /// (ω_s = √(g/ℓ), ℓ = ℓ₀ + m_a g / k_s), a typical damping ratio of a jointed assembly
  /// (docs/pendulum.md, "The added mass").
  double transverse_damping = 2.7;
};

/// Parameters of the multibody model of eq. 1. Defaults: Table 1 and the documented choices.
struct Parameters {
  // Table 1 of the paper.
  double rod_mass = 1.1;          ///< m_r in kg
  double rod_inertia = 0.0525;    ///< I_r,x in kg m², transverse, about the rod's centre
  double rod_length = 1.12;       ///< L_r in m, joint to sphere centre
  double sphere_mass = 4.05;      ///< m_s in kg
  double sphere_inertia = 0.095;  ///< I_s in kg m², isotropic about the sphere centre
  double gravity = 9.81;          ///< g in m/s²

  // Not in the paper.
  double x_cart_mass = 2.0;     ///< kg: the x-cart with the Cardan joint
  double y_cart_mass = 4.0;     ///< kg: both y-carts with the x-axis they carry
  double joint_damping = 0.0;   ///< N m s/rad in both Cardan axes (the paper neglects it)
  double pulley_radius = 0.02;  ///< r_p in m: cart force F = T / r_p
  double motor_constant = 0.2;  ///< k_M in N m/A: T = k_M I
  double current_limit = 25.0;  ///< A: servo amplifier peak current
  BeltFriction friction{};
  AddedMass added_mass{};

  /// First moment of rod + sphere about the joint, \f$S = (m_r/2 + m_s) L_r\f$ (kg m).
  [[nodiscard]] double static_moment() const noexcept {
    return (0.5 * rod_mass + sphere_mass) * rod_length;
  }
  /// Transverse inertia about the joint without the sphere's own,
  /// \f$J_0 = I_r + m_r L_r^2/4 + m_s L_r^2\f$ (kg m²).
  [[nodiscard]] double pivot_inertia_without_sphere() const noexcept {
    return rod_inertia + 0.25 * rod_mass * rod_length * rod_length +
           sphere_mass * rod_length * rod_length;
  }
  /// Transverse inertia about the joint, \f$J = J_0 + I_s\f$ (kg m²).
  [[nodiscard]] double pivot_inertia() const noexcept {
    return pivot_inertia_without_sphere() + sphere_inertia;
  }
  /// Mass moved by the x drive: x-cart, rod and sphere (kg).
  [[nodiscard]] double x_axis_mass() const noexcept { return x_cart_mass + rod_mass + sphere_mass; }
  /// Mass moved by the y drive: the x axis plus the y-carts (kg).
  [[nodiscard]] double y_axis_mass() const noexcept { return x_axis_mass() + y_cart_mass; }
  /// Sphere radius from I_s = 2/5 m_s R² (a solid sphere), ≈ 0.242 m; locates Fig. 7's spring.
  [[nodiscard]] double sphere_radius() const noexcept {
    return std::sqrt(2.5 * sphere_inertia / sphere_mass);
  }
  /// Small-oscillation angular frequency with the carts held, \f$\omega_0 = \sqrt{g S / J}\f$.
  [[nodiscard]] double pendulum_frequency() const noexcept {
    return std::sqrt(gravity * static_moment() / pivot_inertia());
  }
  /// Largest cart force the drives deliver, \f$k_M I_{max} / r_p\f$ (N).
  [[nodiscard]] double max_cart_force() const noexcept {
    return motor_constant * current_limit / pulley_radius;
  }
};

/// Incremental encoders: quantization steps and optional white Gaussian noise.
struct EncoderSpec {
  /// Cart position step: a 2048-line motor encoder read in quadrature (8192 counts/rev) on the
  /// 20 mm pulley, 2π·0.02 / 8192 ≈ 15.3 µm.
  double cart_resolution = 2.0 * std::numbers::pi * 0.02 / 8192.0;
  /// Cardan angle step: 4096 lines in quadrature, 2π / 16384 ≈ 0.38 mrad.
  double angle_resolution = 2.0 * std::numbers::pi / 16384.0;
  double cart_noise = 0.0;   ///< standard deviation in m (0: none)
  double angle_noise = 0.0;  ///< standard deviation in rad (0: none)
};

}  // namespace pendulum
