// The Lagrange closed form of model.hpp against an independent formulation: kinetic and
// potential energy computed from the rigid-body kinematics (rotation matrices, angular
// velocities, body inertia tensors), with M = ∂²T/∂q̇² by polarization,
// f = −(Ṁ q̇ − ∂T/∂q) − ∂V/∂q by central differences, and the sphere Jacobian by AutoDiff.
#include <pendulum/model.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace pendulum_model_test {

namespace {

using Matrix3 = Eigen::Matrix3d;
using pendulum::Vector3;

Matrix3 skew(const Vector3& v) {
  Matrix3 s;
  s << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return s;
}

// R = R_x(a) R_y(b), and its time derivative for rates (ad, bd):
// Ṙ = [e_x]× R ȧ + R [e_y]× ḃ.
struct Rotation {
  Matrix3 r;
  Matrix3 rate;
};
Rotation cardan_rotation(double a, double b, double ad, double bd) {
  Rotation out;
  out.r = (Eigen::AngleAxisd(a, Vector3::UnitX()) * Eigen::AngleAxisd(b, Vector3::UnitY()))
              .toRotationMatrix();
  out.rate = skew(Vector3::UnitX()) * out.r * ad + out.r * skew(Vector3::UnitY()) * bd;
  return out;
}

// Kinetic and potential energy of carts, rod, sphere (and the added point mass when Dof = 7)
// computed body by body.
template <int Dof>
double kinetic_energy_direct(const pendulum::Parameters& p, const ampc::Vector<Dof>& q,
                             const ampc::Vector<Dof>& qd) {
  const Vector3 down(0, 0, -1);
  const Vector3 pivot_velocity(qd(0), qd(1), 0);
  const Rotation rod = cardan_rotation(q(2), q(3), qd(2), qd(3));
  const Vector3 omega_body =
      rod.r.transpose() * Vector3::UnitX() * qd(2) + Vector3::UnitY() * qd(3);
  const Vector3 v_rod = pivot_velocity + rod.rate * down * (p.rod_length / 2);
  const Vector3 v_sphere = pivot_velocity + rod.rate * down * p.rod_length;
  const Matrix3 rod_inertia = Vector3(p.rod_inertia, p.rod_inertia, 0).asDiagonal();
  double t = 0.5 * p.x_cart_mass * (qd(0) * qd(0) + qd(1) * qd(1)) +
             0.5 * p.y_cart_mass * qd(1) * qd(1) + 0.5 * p.rod_mass * v_rod.squaredNorm() +
             0.5 * omega_body.dot(rod_inertia * omega_body) +
             0.5 * p.sphere_mass * v_sphere.squaredNorm() +
             0.5 * p.sphere_inertia * omega_body.squaredNorm();
  if constexpr (Dof == 7) t += 0.5 * p.added_mass.mass * qd.template tail<3>().squaredNorm();
  return t;
}

template <int Dof>
double potential_energy_direct(const pendulum::Parameters& p, const ampc::Vector<Dof>& q) {
  const Vector3 down(0, 0, -1);
  const Matrix3 r = cardan_rotation(q(2), q(3), 0, 0).r;
  const double z_rod = (r * down * (p.rod_length / 2))(2);
  const double z_sphere = (r * down * p.rod_length)(2);
  double v = p.gravity * (p.rod_mass * z_rod + p.sphere_mass * z_sphere);
  if constexpr (Dof == 7) {
    const Vector3 anchor = Vector3(q(0), q(1), 0) + r * down * (p.rod_length + p.sphere_radius());
    const double stretch = (q.template tail<3>() - anchor).norm() - p.added_mass.free_length;
    v += p.added_mass.mass * p.gravity * q(6) + 0.5 * p.added_mass.stiffness * stretch * stretch;
  }
  return v;
}

// M(q) = ∂²T/∂q̇² by polarization (T is quadratic in q̇: exact up to round-off).
template <int Dof>
ampc::Matrix<Dof, Dof> mass_matrix_direct(const pendulum::Parameters& p,
                                          const ampc::Vector<Dof>& q) {
  ampc::Matrix<Dof, Dof> m;
  const auto t = [&](const ampc::Vector<Dof>& qd) { return kinetic_energy_direct<Dof>(p, q, qd); };
  for (int i = 0; i < Dof; ++i) {
    for (int j = 0; j < Dof; ++j) {
      const ampc::Vector<Dof> ei = ampc::Vector<Dof>::Unit(i);
      const ampc::Vector<Dof> ej = ampc::Vector<Dof>::Unit(j);
      m(i, j) = t(ei + ej) - t(ei) - t(ej);
    }
  }
  return m;
}

// Lagrange's equations: f = −Ṁ q̇ + ∂T/∂q − ∂V/∂q, derivatives in q by central differences.
template <int Dof>
ampc::Vector<Dof> internal_forces_direct(const pendulum::Parameters& p, const ampc::Vector<Dof>& q,
                                         const ampc::Vector<Dof>& qd) {
  const double h = 1e-5;
  ampc::Matrix<Dof, Dof> m_dot = ampc::Matrix<Dof, Dof>::Zero();
  ampc::Vector<Dof> f;
  for (int j = 0; j < Dof; ++j) {
    const ampc::Vector<Dof> step = h * ampc::Vector<Dof>::Unit(j);
    const ampc::Matrix<Dof, Dof> dm =
        (mass_matrix_direct<Dof>(p, q + step) - mass_matrix_direct<Dof>(p, q - step)) / (2 * h);
    m_dot += dm * qd(j);
    const double dv =
        (potential_energy_direct<Dof>(p, q + step) - potential_energy_direct<Dof>(p, q - step)) /
        (2 * h);
    f(j) = 0.5 * qd.dot(dm * qd) - dv;
  }
  return f - m_dot * qd;
}

template <int Dof>
void check_against_direct(const pendulum::Parameters& p, const ampc::Vector<Dof>& q,
                          const ampc::Vector<Dof>& qd) {
  ampc::Matrix<Dof, Dof> m;
  ampc::Vector<Dof> f;
  pendulum::system_terms<Dof>(p, q, qd, m, f);
  const auto m_direct = mass_matrix_direct<Dof>(p, q);
  CHECK((m - m_direct).norm() <= 1e-12 * m_direct.norm());
  CHECK((m - m.transpose()).norm() == 0.0);
  CHECK(m.llt().info() == Eigen::Success);
  const auto f_direct = internal_forces_direct<Dof>(p, q, qd);
  CHECK((f - f_direct).norm() <= 1e-7 * (1 + f_direct.norm()));
  ampc::Vector<2 * Dof> x;
  x << q, qd;
  CHECK(pendulum::mechanical_energy<Dof>(p, x) ==
        doctest::Approx(kinetic_energy_direct<Dof>(p, q, qd) + potential_energy_direct<Dof>(p, q))
            .epsilon(1e-12));
}

}  // namespace

TEST_CASE("model: M(q), k, g of the Lagrange derivation equal the rigid-body energies") {
  const pendulum::Parameters p;
  const ampc::Vector<4> states[] = {
      {0.1, -0.3, 0.7, -0.4}, {0.0, 0.0, -1.2, 0.9}, {2.0, 1.0, 0.0, 0.0}};
  const ampc::Vector<4> rates[] = {
      {0.5, -0.2, 1.3, 0.8}, {-1.0, 0.4, -0.7, 2.1}, {0.0, 0.0, 0.0, 0.0}};
  for (int i = 0; i < 3; ++i) check_against_direct<4>(p, states[i], rates[i]);
  // k vanishes at rest, so f = g there.
  const ampc::Vector<4> q(0.3, 0.2, 0.5, -0.6);
  CHECK(pendulum::velocity_forces<double>(p, q, ampc::Vector<4>::Zero()).norm() == 0.0);
}

TEST_CASE("model: the added-mass terms equal the rigid-body energies (7 DOF)") {
  pendulum::Parameters p;
  p.added_mass.damping = 0.0;
  p.added_mass.transverse_damping = 0.0;
  ampc::Vector<7> q;
  q << 0.2, -0.1, 0.4, -0.3, 0.55, 0.35, -1.3;  // the mass 13 cm from the anchor
  ampc::Vector<7> qd;
  qd << -0.4, 0.6, 1.1, -0.9, 2.0, -1.5, 0.4;
  check_against_direct<7>(p, q, qd);
  // At rest with the static elongation nothing moves.
  const auto x_eq = pendulum::equilibrium_state<7>(p);
  const pendulum::AddedMassDynamics<> dynamics(p);
  CHECK(dynamics(x_eq, pendulum::Vector2::Zero(), 0.0).norm() <= 1e-12);
}

TEST_CASE("model: sphere Jacobian equals the AutoDiff derivative of r(q); B maps torque to force") {
  const pendulum::Parameters p;
  using AD = Eigen::AutoDiffScalar<ampc::Vector<4>>;
  const ampc::Vector<4> q(0.3, -0.2, 0.6, -0.8);
  ampc::Vector<4, AD> q_ad;
  for (int i = 0; i < 4; ++i) q_ad(i) = AD(q(i), 4, i);
  const auto r = pendulum::sphere_position(p, q_ad);
  const auto j = pendulum::sphere_jacobian(p, q);
  for (int row = 0; row < 3; ++row) {
    CHECK((j.row(row).transpose() - r(row).derivatives()).norm() <= 1e-14);
    CHECK(r(row).value() == doctest::Approx(pendulum::sphere_position(p, q)(row)));
  }
  CHECK(pendulum::sphere_position<double>(p, ampc::Vector<4>::Zero()) ==
        Vector3(0, 0, -p.rod_length));
  const auto b = pendulum::input_matrix(p);
  CHECK(b(0, 0) == doctest::Approx(50.0));
  CHECK(b(1, 1) == doctest::Approx(50.0));
  CHECK(b.bottomRows<2>().norm() == 0.0);
}

TEST_CASE("model: belt friction is viscous plus smoothed Coulomb and switchable") {
  pendulum::BeltFriction friction;
  const auto f = pendulum::belt_friction(friction, pendulum::Vector2(0.5, -0.001));
  CHECK(f(0) == doctest::Approx(-15.0 * 0.5 - 8.0 * std::tanh(100.0)));
  CHECK(f(1) == doctest::Approx(30.0 * 0.001 + 16.0 * std::tanh(0.2)));
  friction.enabled = false;
  CHECK(pendulum::belt_friction(friction, pendulum::Vector2(0.5, -0.001)).norm() == 0.0);
}

TEST_CASE("model: the plant right-hand side allocates nothing") {
  const pendulum::AddedMassDynamics<> dynamics{pendulum::Parameters{}};
  ampc::Vector<14> x = pendulum::equilibrium_state<7>(pendulum::Parameters{});
  x(2) = 0.1;
  long allocations = 0;
  ampc::Vector<14> dx;
  {
    const ampc::test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) dx = dynamics(x, pendulum::Vector2(0.1, -0.1), 0.01 * i);
    allocations = scope.count();
  }
  CHECK(allocations == 0);
  CHECK(dx.allFinite());
}

}  // namespace pendulum_model_test
