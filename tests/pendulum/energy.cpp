// Invariants of the free motion: energy conservation with the carts held (the reduced model
// of eq. 3 with ü = 0) and with free, frictionless carts (plus conservation of the horizontal
// momentum, x_c and y_c being cyclic), for the pendulum and the added-mass variant; and
// dissipation with friction and damping switched on.
#include <ampc/sim/zoh_plant.hpp>
#include <pendulum/model.hpp>

#include <ampc_test_support.hpp>

#include <algorithm>
#include <cmath>

namespace pendulum_energy_test {

namespace {

// Rod and sphere with the carts held: x = [α, β, α̇, β̇], no input.
struct HeldCarts {
  pendulum::Parameters p;
  ampc::Vector<4> operator()(const ampc::Vector<4>& x, const ampc::Vector<1>& /*u*/,
                             double /*t*/) const noexcept {
    ampc::Vector<4> dx;
    dx << x.tail<2>(), pendulum::reduced_accelerations<double>(p, x.head<2>(), x.tail<2>(),
                                                               pendulum::Vector2::Zero());
    return dx;
  }
};

double held_cart_energy(const pendulum::Parameters& p, const ampc::Vector<4>& x) {
  ampc::Vector<8> full = ampc::Vector<8>::Zero();
  full.segment<2>(2) = x.head<2>();
  full.segment<2>(6) = x.tail<2>();
  return pendulum::mechanical_energy<4>(p, full);
}

pendulum::Parameters conservative() {
  pendulum::Parameters p;
  p.friction.enabled = false;
  p.joint_damping = 0.0;
  p.added_mass.damping = 0.0;
  p.added_mass.transverse_damping = 0.0;
  return p;
}

ampc::sim::IntegratorOptions<> tight() {
  ampc::sim::IntegratorOptions<> options;
  options.absolute_tolerance = options.relative_tolerance = 1e-11;
  return options;
}

// Horizontal momentum: the generalized momentum of the cyclic cart coordinates,
// ∂T/∂q̇₀,₁ = (M q̇)₀,₁, plus, with the added mass, m_a ṗ_a,xy = (M q̇)₄,₅.
template <int Dof>
pendulum::Vector2 horizontal_momentum(const pendulum::Parameters& p,
                                      const ampc::Vector<2 * Dof>& x) {
  ampc::Matrix<Dof, Dof> m;
  ampc::Vector<Dof> f;
  pendulum::system_terms<Dof>(p, x.template head<Dof>(), x.template tail<Dof>(), m, f);
  const ampc::Vector<Dof> momentum = m * x.template tail<Dof>();
  if constexpr (Dof == 7) return momentum.template head<2>() + momentum.template segment<2>(4);
  return momentum.template head<2>();
}

}  // namespace

TEST_CASE("energy: held carts, large 3D motion, 20 s: relative drift <= 1e-6") {
  const HeldCarts rhs{conservative()};
  const ampc::Vector<4> x0(0.7, -0.5, 0.8, 1.2);
  ampc::sim::ZohPlant<4, 1, HeldCarts> plant(rhs, x0, 0.0, tight());
  const double e0 = held_cart_energy(rhs.p, x0);
  // Measure the drift against the motion's energy above the equilibrium, not the potential's
  // arbitrary origin.
  const double scale = e0 + rhs.p.gravity * rhs.p.static_moment();
  REQUIRE(scale > 10.0);
  double drift = 0;
  for (int k = 0; k < 2000; ++k) {
    REQUIRE(plant.advance(ampc::Vector<1>::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    drift = std::max(drift, std::abs(held_cart_energy(rhs.p, plant.state()) - e0) / scale);
  }
  MESSAGE("held carts: max relative energy drift over 20 s = " << drift);
  CHECK(drift <= 1e-6);
}

TEST_CASE("energy: free frictionless carts conserve energy and cart momenta") {
  const pendulum::Parameters p = conservative();
  ampc::Vector<8> x0;
  x0 << 0.0, 0.0, 0.5, -0.6, 0.3, -0.2, 1.0, 0.7;
  ampc::sim::ZohPlant<8, 2, pendulum::PendulumDynamics<>> plant(pendulum::PendulumDynamics<>(p), x0,
                                                                0.0, tight());
  const double e0 = pendulum::mechanical_energy<4>(p, x0);
  const double scale = e0 + p.gravity * p.static_moment();
  const pendulum::Vector2 p0 = horizontal_momentum<4>(p, x0);
  double drift = 0, momentum = 0;
  for (int k = 0; k < 2000; ++k) {
    REQUIRE(plant.advance(pendulum::Vector2::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    drift =
        std::max(drift, std::abs(pendulum::mechanical_energy<4>(p, plant.state()) - e0) / scale);
    momentum = std::max(momentum, (horizontal_momentum<4>(p, plant.state()) - p0).norm());
  }
  MESSAGE("free carts: max relative energy drift over 20 s = " << drift);
  CHECK(drift <= 1e-6);
  CHECK(momentum <= 1e-8);
}

TEST_CASE("energy: the added-mass model conserves energy and cart momenta") {
  const pendulum::Parameters p = conservative();
  ampc::Vector<14> x0 = pendulum::equilibrium_state<7>(p);
  x0(2) = 0.3;
  x0(3) = -0.2;
  // The mass 15 cm from the anchor, off the rod's axis, thrown sideways.
  x0.segment<3>(4) =
      pendulum::spring_anchor(p, x0.head<4>()).position + pendulum::Vector3(0.05, -0.04, -0.13);
  x0(9) = 0.5;
  x0(11) = -1.0;
  x0(13) = 0.1;
  ampc::sim::ZohPlant<14, 2, pendulum::AddedMassDynamics<>> plant(pendulum::AddedMassDynamics<>(p),
                                                                  x0, 0.0, tight());
  const double e0 = pendulum::mechanical_energy<7>(p, x0);
  const double e_rest = pendulum::mechanical_energy<7>(p, pendulum::equilibrium_state<7>(p));
  const double scale = e0 - e_rest;
  REQUIRE(scale > 1.0);
  const pendulum::Vector2 p0 = horizontal_momentum<7>(p, x0);
  double drift = 0, momentum = 0;
  for (int k = 0; k < 2000; ++k) {
    REQUIRE(plant.advance(pendulum::Vector2::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    drift =
        std::max(drift, std::abs(pendulum::mechanical_energy<7>(p, plant.state()) - e0) / scale);
    momentum = std::max(momentum, (horizontal_momentum<7>(p, plant.state()) - p0).norm());
  }
  MESSAGE("added mass: max relative energy drift over 20 s = " << drift);
  CHECK(drift <= 1e-6);
  CHECK(momentum <= 1e-8);
}

TEST_CASE("energy: friction and damping only dissipate") {
  pendulum::Parameters p;
  p.joint_damping = 0.05;
  ampc::Vector<14> x0 = pendulum::equilibrium_state<7>(p);
  x0(2) = 0.3;
  x0(4) = 0.05;  // the mass displaced sideways
  x0(7) = 0.4;
  ampc::sim::ZohPlant<14, 2, pendulum::AddedMassDynamics<>> plant(pendulum::AddedMassDynamics<>(p),
                                                                  x0);
  double previous = pendulum::mechanical_energy<7>(p, x0);
  const double initial = previous;
  for (int k = 0; k < 500; ++k) {
    REQUIRE(plant.advance(pendulum::Vector2::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    const double e = pendulum::mechanical_energy<7>(p, plant.state());
    CHECK(e <= previous + 1e-9);
    previous = e;
  }
  CHECK(previous < initial - 0.1);
}

}  // namespace pendulum_energy_test
