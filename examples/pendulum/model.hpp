#pragma once
// The nonlinear multibody model of the paper's 3D pendulum (eq. 1),
//   M(q) q̈ + k(q, q̇) = g(q, q̇) + B ū,   q = [x_c, y_c, α, β],  ū = [T₁, T₂],
// derived with Lagrange's equations (docs/pendulum.md writes every term out), its reduced
// form for the cascade (eq. 3) and the plant right-hand sides for Boost.Odeint: the 4-DOF
// pendulum and the 7-DOF variant with the added mass of Fig. 7.
//
// Conventions: inertial z up; the rod hangs along −z at α = β = 0; Cardan angles, α about the
// inertial x-axis first, then β about the rotated y-axis, so the rod direction is
//   d(α, β) = R_x(α) R_y(β) (0, 0, −1) = (−sin β, sin α cos β, −cos α cos β)
// (α > 0 swings the sphere towards +y, β > 0 towards −x). The x-cart rides on the y-carts.
//
// The functions of the 4-DOF model are generic in the scalar so that ampc::linearize can
// differentiate them exactly with AutoDiff; the plant right-hand sides are double-only.

#include <ampc/core/cholesky.hpp>
#include <ampc/core/linearize.hpp>
#include <ampc/core/types.hpp>

#include <pendulum/parameters.hpp>

#include <cmath>

namespace pendulum {

using ampc::model_constant;

/// Rod direction d(a, b) of the Cardan convention above and its first and second partials.
template <typename T>
struct CardanDirection {
  ampc::Vector<3, T> d;     ///< unit direction
  ampc::Vector<3, T> d_a;   ///< ∂d/∂a
  ampc::Vector<3, T> d_b;   ///< ∂d/∂b
  ampc::Vector<3, T> d_aa;  ///< ∂²d/∂a²
  ampc::Vector<3, T> d_ab;  ///< ∂²d/∂a∂b
  ampc::Vector<3, T> d_bb;  ///< ∂²d/∂b²
};

template <typename T>
[[nodiscard]] CardanDirection<T> cardan_direction(const T& a, const T& b) {
  using std::cos;
  using std::sin;
  const T sa = sin(a), ca = cos(a), sb = sin(b), cb = cos(b);
  const T zero = model_constant<T>(0.0);
  CardanDirection<T> k;
  k.d << T(-sb), T(sa * cb), T(-ca * cb);
  k.d_a << zero, T(ca * cb), T(sa * cb);
  k.d_b << T(-cb), T(-sa * sb), T(ca * sb);
  k.d_aa << zero, T(-sa * cb), T(ca * cb);
  k.d_ab << zero, T(-ca * sb), T(-sa * sb);
  k.d_bb << sb, T(-sa * cb), T(ca * cb);
  return k;
}

/// Mass matrix M(q) of eq. 1 (4×4), with S = (m_r/2 + m_s) L_r, J₀ = I_r + m_r L_r²/4 + m_s L_r²,
/// m_X = m_x + m_r + m_s and m_Y = m_X + m_y.
template <typename T>
[[nodiscard]] ampc::Matrix<4, 4, T> mass_matrix(const Parameters& p, const ampc::Vector<4, T>& q) {
  using std::cos;
  using std::sin;
  const T sa = sin(q(2)), ca = cos(q(2)), sb = sin(q(3)), cb = cos(q(3));
  const T s = model_constant<T>(p.static_moment());
  const T j0 = model_constant<T>(p.pivot_inertia_without_sphere());
  const T is = model_constant<T>(p.sphere_inertia);
  ampc::Matrix<4, 4, T> m = ampc::Matrix<4, 4, T>::Constant(model_constant<T>(0.0));
  m(0, 0) = model_constant<T>(p.x_axis_mass());
  m(1, 1) = model_constant<T>(p.y_axis_mass());
  m(0, 3) = m(3, 0) = T(-s * cb);
  m(1, 2) = m(2, 1) = T(s * ca * cb);
  m(1, 3) = m(3, 1) = T(-s * sa * sb);
  m(2, 2) = T(j0 * cb * cb + is);
  m(3, 3) = T(j0 + is);
  return m;
}

/// Coriolis, centrifugal and gyroscopic terms k(q, q̇) of eq. 1 (4), which depend on α, β and
/// their rates only.
template <typename T>
[[nodiscard]] ampc::Vector<4, T> velocity_forces(const Parameters& p, const ampc::Vector<4, T>& q,
                                                 const ampc::Vector<4, T>& qd) {
  using std::cos;
  using std::sin;
  const T sa = sin(q(2)), ca = cos(q(2)), sb = sin(q(3)), cb = cos(q(3));
  const T ad = qd(2), bd = qd(3);
  const T s = model_constant<T>(p.static_moment());
  const T j0 = model_constant<T>(p.pivot_inertia_without_sphere());
  const T two = model_constant<T>(2.0);
  ampc::Vector<4, T> k;
  k(0) = s * sb * bd * bd;
  k(1) = -s * (sa * cb * (ad * ad + bd * bd) + two * ca * sb * ad * bd);
  k(2) = -two * j0 * sb * cb * ad * bd;
  k(3) = j0 * sb * cb * ad * ad;
  return k;
}

/// Applied generalized forces g(q, q̇) of eq. 1 (4): gravity and the optional viscous damping
/// of the Cardan joint. Belt friction, drives and external forces are added by the plant.
template <typename T>
[[nodiscard]] ampc::Vector<4, T> applied_forces(const Parameters& p, const ampc::Vector<4, T>& q,
                                                const ampc::Vector<4, T>& qd) {
  using std::cos;
  using std::sin;
  const T sa = sin(q(2)), ca = cos(q(2)), sb = sin(q(3)), cb = cos(q(3));
  const T gs = model_constant<T>(p.gravity * p.static_moment());
  const T c = model_constant<T>(p.joint_damping);
  ampc::Vector<4, T> g;
  g(0) = model_constant<T>(0.0);
  g(1) = model_constant<T>(0.0);
  g(2) = -gs * sa * cb - c * qd(2);
  g(3) = -gs * ca * sb - c * qd(3);
  return g;
}

/// Input matrix B of eq. 1 (4×2): the motor torques act on the carts through the pulleys.
[[nodiscard]] inline ampc::Matrix<4, 2> input_matrix(const Parameters& p) {
  ampc::Matrix<4, 2> b = ampc::Matrix<4, 2>::Zero();
  b(0, 0) = b(1, 1) = 1.0 / p.pulley_radius;
  return b;
}

/// Sphere centre r(q) = [x_c, y_c, 0] + L_r d(α, β) (3).
template <typename T>
[[nodiscard]] ampc::Vector<3, T> sphere_position(const Parameters& p, const ampc::Vector<4, T>& q) {
  using std::cos;
  using std::sin;
  const T l = model_constant<T>(p.rod_length);
  const T sa = sin(q(2)), ca = cos(q(2)), sb = sin(q(3)), cb = cos(q(3));
  return ampc::Vector<3, T>(q(0) - l * sb, q(1) + l * sa * cb, -l * ca * cb);
}

/// Jacobian (3×4) of the point at @p distance along the rod from the joint,
/// [x_c, y_c, 0] + distance · d(α, β), with respect to q = [x_c, y_c, α, β].
[[nodiscard]] inline ampc::Matrix<3, 4> rod_point_jacobian(const ampc::Vector<4>& q,
                                                           double distance) {
  const auto dir = cardan_direction(q(2), q(3));
  ampc::Matrix<3, 4> j = ampc::Matrix<3, 4>::Zero();
  j(0, 0) = 1.0;
  j(1, 1) = 1.0;
  j.col(2) = distance * dir.d_a;
  j.col(3) = distance * dir.d_b;
  return j;
}

/// Jacobian ∂r/∂q of the sphere centre (3×4): maps a force on the sphere centre to generalized
/// forces, Q = Jᵀ F.
[[nodiscard]] inline ampc::Matrix<3, 4> sphere_jacobian(const Parameters& p,
                                                        const ampc::Vector<4>& q) {
  return rod_point_jacobian(q, p.rod_length);
}

/// The reduced equations of motion (eq. 3) with the cart accelerations as input:
/// \f$\ddot q_2 = M_{22}^{-1}(g_2 - k_2 - M_{12}^T \ddot u)\f$, q₂ = [α, β].
/// @param q2 [α, β], @param qd2 [α̇, β̇], @param cart_acceleration ü = [ẍ_c, ÿ_c]
template <typename T>
[[nodiscard]] ampc::Vector<2, T> reduced_accelerations(
    const Parameters& p, const ampc::Vector<2, T>& q2, const ampc::Vector<2, T>& qd2,
    const ampc::Vector<2, T>& cart_acceleration) {
  const T zero = model_constant<T>(0.0);
  const ampc::Vector<4, T> q(zero, zero, q2(0), q2(1));
  const ampc::Vector<4, T> qd(zero, zero, qd2(0), qd2(1));
  const ampc::Matrix<4, 4, T> m = mass_matrix(p, q);
  const ampc::Vector<4, T> k = velocity_forces(p, q, qd);
  const ampc::Vector<4, T> g = applied_forces(p, q, qd);
  const ampc::Vector<2, T> rhs = g.template tail<2>() - k.template tail<2>() -
                                 m.template block<2, 2>(2, 0) * cart_acceleration;
  // Explicit 2×2 solve: also valid for AutoDiff scalars. M₂₂ is positive definite.
  const T det = m(2, 2) * m(3, 3) - m(2, 3) * m(3, 2);
  return ampc::Vector<2, T>((m(3, 3) * rhs(0) - m(2, 3) * rhs(1)) / det,
                            (m(2, 2) * rhs(1) - m(3, 2) * rhs(0)) / det);
}

/// A force-free environment: no external force on the sphere.
struct NoExternalForce {
  /// Zero force (3) at every time.
  [[nodiscard]] Vector3 operator()(double /*t*/) const noexcept { return Vector3::Zero(); }
};

/// The point where the spring of Fig. 7 hangs: the bottom of the sphere,
/// A(q) = [x_c, y_c, 0] + (L_r + R_s) d(α, β), and its Jacobian ∂A/∂q (3×4).
struct SpringAnchor {
  Vector3 position;
  ampc::Matrix<3, 4> jacobian;
};

[[nodiscard]] inline SpringAnchor spring_anchor(const Parameters& p, const ampc::Vector<4>& q) {
  const double arm = p.rod_length + p.sphere_radius();
  SpringAnchor anchor;
  anchor.position = Vector3(q(0), q(1), 0.0) + arm * cardan_direction(q(2), q(3)).d;
  anchor.jacobian = rod_point_jacobian(q, arm);
  return anchor;
}

/// Mass matrix M(q) and the internal generalized forces f(q, q̇) = g − k (without drives,
/// belt friction and external forces) of the 4-DOF model (Dof = 4, q = [x_c, y_c, α, β]) or the
/// 7-DOF model with the added mass of Fig. 7 (Dof = 7, q = [x_c, y_c, α, β, p_a]): a point mass
/// m_a at the inertial position p_a, held by a massless spring from the anchor A(q) (see
/// @ref spring_anchor). Cartesian coordinates have no singularity however far the mass swings
/// (swing angles on a Cardan joint lock at 90°). M = diag(M₄(q), m_a I₃); the spring force
/// F = −k_s (ℓ − ℓ₀) n − c_s (w·n) n − c_t (w − (w·n) n), with s = p_a − A = ℓ n and the relative
/// velocity w = ṗ_a − J_A q̇₄, acts on the mass, its reaction −F on the anchor (Q = −J_Aᵀ F).
///
/// A detached mass (@p mass_attached false, Dof = 7) is parked: no spring, no gravity, no
/// reaction on the pendulum, so it stays where it is; see @ref hang_added_mass to re-attach.
template <int Dof>
void system_terms(const Parameters& p, const ampc::Vector<Dof>& q, const ampc::Vector<Dof>& qd,
                  ampc::Matrix<Dof, Dof>& m, ampc::Vector<Dof>& f, bool mass_attached = true) {
  static_assert(Dof == 4 || Dof == 7, "system_terms: Dof is 4 (pendulum) or 7 (added mass)");
  const ampc::Vector<4> q4 = q.template head<4>();
  const ampc::Vector<4> qd4 = qd.template head<4>();
  m.setZero();
  f.setZero();
  m.template topLeftCorner<4, 4>() = mass_matrix(p, q4);
  f.template head<4>() = applied_forces(p, q4, qd4) - velocity_forces(p, q4, qd4);
  if constexpr (Dof == 7) {
    const AddedMass& a = p.added_mass;
    const SpringAnchor anchor = spring_anchor(p, q4);
    const Vector3 s = q.template tail<3>() - anchor.position;
    const Vector3 w = qd.template tail<3>() - anchor.jacobian * qd4;
    const double length = s.norm();
    // A spring compressed to zero length has no direction; no motion of the study gets near.
    const Vector3 n = length > 0 ? Vector3(s / length) : Vector3(0.0, 0.0, -1.0);
    const double axial_rate = w.dot(n);
    const Vector3 force = -(a.stiffness * (length - a.free_length) + a.damping * axial_rate) * n -
                          a.transverse_damping * (w - axial_rate * n);
    m.template bottomRightCorner<3, 3>().diagonal().setConstant(a.mass);
    if (!mass_attached) return;
    f.template tail<3>() = force + Vector3(0.0, 0.0, -a.mass * p.gravity);
    f.template head<4>() -= anchor.jacobian.transpose() * force;
  }
}

/// Mechanical energy ½ q̇ᵀ M q̇ + V of the 4- or 7-DOF model (J), V = −g S cos α cos β
/// (+ m_a g z_a + ½ k_s (ℓ − ℓ₀)² with the added mass); the joint is the potential's origin.
template <int Dof>
[[nodiscard]] double mechanical_energy(const Parameters& p, const ampc::Vector<2 * Dof>& x) {
  const ampc::Vector<Dof> q = x.template head<Dof>();
  const ampc::Vector<Dof> qd = x.template tail<Dof>();
  ampc::Matrix<Dof, Dof> m;
  ampc::Vector<Dof> unused;
  system_terms<Dof>(p, q, qd, m, unused);
  double potential = -p.gravity * p.static_moment() * std::cos(q(2)) * std::cos(q(3));
  if constexpr (Dof == 7) {
    const AddedMass& a = p.added_mass;
    const double stretch =
        (q.template tail<3>() - spring_anchor(p, q.template head<4>()).position).norm() -
        a.free_length;
    potential += a.mass * p.gravity * q(6) + 0.5 * a.stiffness * stretch * stretch;
  }
  return 0.5 * qd.dot(m * qd) + potential;
}

/// Belt friction on the carts (2): \f$-c_v v - F_c \tanh(v / v_s)\f$ per axis, zero when off.
[[nodiscard]] inline Vector2 belt_friction(const BeltFriction& friction, const Vector2& velocity) {
  if (!friction.enabled) return Vector2::Zero();
  const Vector2 smoothed = (velocity / friction.smoothing_velocity).array().tanh().matrix();
  return -friction.viscous.cwiseProduct(velocity) - friction.coulomb.cwiseProduct(smoothed);
}

/// The plant right-hand side for ampc::sim::ZohPlant: x = [q; q̇] (2·Dof), input ū = [T₁, T₂]
/// (motor torques, N m), \f$\dot x = [\dot q;\ M^{-1}(f + B\bar u + F_{belt} + J_s^T
/// F_{ext}(t))]\f$.
/// @tparam Dof 4 (the pendulum) or 7 (with the added mass); see @ref system_terms
/// @tparam ExternalForce callable `Vector3(double t)`: force on the sphere centre (N)
template <int Dof, typename ExternalForce = NoExternalForce>
class Dynamics {
 public:
  static constexpr int dof = Dof;             ///< generalized coordinates
  static constexpr int num_states = 2 * Dof;  ///< [q; q̇]
  static constexpr int num_inputs = 2;        ///< motor torques
  using StateVector = ampc::Vector<2 * Dof>;  ///< [q; q̇]
  using InputVector = Vector2;                ///< [T₁, T₂] in N m

  /// @param parameters physical parameters, @param force external force on the sphere
  explicit Dynamics(const Parameters& parameters, ExternalForce force = {})
      : parameters_(parameters), force_(force), input_(input_matrix(parameters)) {}

  /// \f$\dot x\f$ at state @p x, torques @p torque and time @p t.
  [[nodiscard]] StateVector operator()(const StateVector& x, const InputVector& torque,
                                       double t) const noexcept {
    const ampc::Vector<Dof> q = x.template head<Dof>();
    const ampc::Vector<Dof> qd = x.template tail<Dof>();
    ampc::Matrix<Dof, Dof> m;
    ampc::Vector<Dof> f;
    system_terms<Dof>(parameters_, q, qd, m, f, mass_attached_);
    f.template head<4>() += input_ * torque;
    f.template head<2>() += belt_friction(parameters_.friction, qd.template head<2>());
    f.template head<4>() +=
        sphere_jacobian(parameters_, q.template head<4>()).transpose() * force_(t);
    StateVector dx;
    dx.template head<Dof>() = qd;
    dx.template tail<Dof>() = ampc::Cholesky<Dof>(m).solve(f);  // M(q) is positive definite
    return dx;
  }

  /// The physical parameters.
  [[nodiscard]] const Parameters& parameters() const noexcept { return parameters_; }
  /// The external force (e.g. to set the pulse amplitude).
  [[nodiscard]] ExternalForce& force() noexcept { return force_; }
  /// Detaches (false) or re-attaches (true) the added mass (Dof = 7; see @ref system_terms).
  /// Detach with the mass at rest and re-attach via @ref hang_added_mass, or the spring
  /// snaps: the state is the caller's (`ZohPlant::reset`).
  void set_mass_attached(bool attached) noexcept { mass_attached_ = attached; }
  /// Whether the added mass hangs on the pendulum (always true for Dof = 4).
  [[nodiscard]] bool mass_attached() const noexcept { return mass_attached_; }

 private:
  Parameters parameters_;
  ExternalForce force_;
  ampc::Matrix<4, 2> input_;
  bool mass_attached_ = true;
};

/// The 4-DOF pendulum plant (8 states).
template <typename ExternalForce = NoExternalForce>
using PendulumDynamics = Dynamics<4, ExternalForce>;
/// The pendulum with the added mass of Fig. 7 (14 states).
template <typename ExternalForce = NoExternalForce>
using AddedMassDynamics = Dynamics<7, ExternalForce>;

/// @p x (14 states) with the added mass hung on the spring at the anchor A(q): at rest
/// relative to A (ṗ_a = Ȧ), its static elongation m_a g / k_s below it — how a mass is
/// attached to the moving pendulum in the soak, and the equilibrium's mass position.
[[nodiscard]] inline ampc::Vector<14> hang_added_mass(const Parameters& p, ampc::Vector<14> x) {
  const AddedMass& a = p.added_mass;
  const SpringAnchor anchor = spring_anchor(p, x.head<4>());
  x.segment<3>(4) =
      anchor.position - Vector3(0.0, 0.0, a.free_length + a.mass * p.gravity / a.stiffness);
  x.tail<3>() = anchor.jacobian * x.segment<4>(7);
  return x;
}

/// The state at rest in the lower equilibrium (2·Dof); with the added mass the mass hangs
/// below the anchor on the spring stretched by its static elongation m_a g / k_s.
template <int Dof>
[[nodiscard]] ampc::Vector<2 * Dof> equilibrium_state(const Parameters& p) {
  const ampc::Vector<2 * Dof> rest = ampc::Vector<2 * Dof>::Zero();
  if constexpr (Dof == 7) return hang_added_mass(p, rest);
  return rest;
}

}  // namespace pendulum
