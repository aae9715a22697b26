// Small oscillations: periods against the physical-pendulum formulas, and the nonlinear
// responses against the linearized ones at small amplitude.
#include <ampc/core/linearize.hpp>
#include <ampc/sim/zoh_plant.hpp>
#include <pendulum/model.hpp>
#include <pendulum/prediction_model.hpp>

#include <ampc_test_support.hpp>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <numbers>
#include <vector>

namespace pendulum_oscillation_test {

namespace {

pendulum::Parameters frictionless() {
  pendulum::Parameters p;
  p.friction.enabled = false;
  return p;
}

ampc::sim::IntegratorOptions<> tight() {
  ampc::sim::IntegratorOptions<> options;
  options.absolute_tolerance = options.relative_tolerance = 1e-12;
  return options;
}

// Mean period from the upward zero crossings of a signal sampled every h (linear interpolation).
double mean_period(const std::vector<double>& signal, double h) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < signal.size(); ++i) {
    if (signal[i - 1] < 0 && signal[i] >= 0) {
      crossings.push_back(h * (double(i - 1) + signal[i - 1] / (signal[i - 1] - signal[i])));
    }
  }
  REQUIRE(crossings.size() >= 3);
  return (crossings.back() - crossings.front()) / double(crossings.size() - 1);
}

// The reduced model of eq. 3 with a prescribed cart acceleration a(t), x = [α, β, α̇, β̇].
struct DrivenReduced {
  pendulum::Parameters p;
  double amplitude = 0.0;
  static pendulum::Vector2 profile(double t) {
    return {std::sin(2.1 * t) * std::exp(-0.1 * t), 0.7 * std::cos(3.7 * t) - 0.3};
  }
  ampc::Vector<4> operator()(const ampc::Vector<4>& x, const ampc::Vector<1>& /*u*/,
                             double t) const noexcept {
    ampc::Vector<4> dx;
    dx << x.tail<2>(), pendulum::reduced_accelerations<double>(p, x.head<2>(), x.tail<2>(),
                                                               amplitude * profile(t));
    return dx;
  }
};

// The same, linearized: ẋ = A x + B_acc a(t).
struct DrivenLinear {
  ampc::StateSpace<4, 4, 2> lin;
  double amplitude = 0.0;
  ampc::Vector<4> operator()(const ampc::Vector<4>& x, const ampc::Vector<1>& /*u*/,
                             double t) const noexcept {
    return lin.A * x + lin.B.rightCols<2>() * (amplitude * DrivenReduced::profile(t));
  }
};

// Largest deviation of the sphere offset r − [x_c, y_c] between nonlinear and linear response,
// relative to the largest offset.
double linearization_error(double amplitude) {
  const pendulum::Parameters p = frictionless();
  const auto lin = pendulum::linearized_reduced_model(p);
  ampc::sim::ZohPlant<4, 1, DrivenReduced> nonlinear(DrivenReduced{p, amplitude},
                                                     ampc::Vector<4>::Zero(), 0.0, tight());
  ampc::sim::ZohPlant<4, 1, DrivenLinear> linear(DrivenLinear{lin, amplitude},
                                                 ampc::Vector<4>::Zero(), 0.0, tight());
  double worst = 0, largest = 0;
  for (int k = 0; k < 600; ++k) {
    REQUIRE(nonlinear.advance(ampc::Vector<1>::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    REQUIRE(linear.advance(ampc::Vector<1>::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    ampc::Vector<4> q = ampc::Vector<4>::Zero();
    q.tail<2>() = nonlinear.state().head<2>();
    const pendulum::Vector2 offset = pendulum::sphere_position(p, q).head<2>();
    const pendulum::Vector2 offset_linear = lin.C * linear.state();
    worst = std::max(worst, (offset - offset_linear).norm());
    largest = std::max(largest, offset_linear.norm());
  }
  return worst / largest;
}

}  // namespace

TEST_CASE("oscillation: held carts swing with the physical-pendulum period 2π√(J/(g S))") {
  const pendulum::Parameters p = frictionless();
  const double expected =
      2 * std::numbers::pi * std::sqrt(p.pivot_inertia() / (p.gravity * p.static_moment()));
  CHECK(expected == doctest::Approx(2 * std::numbers::pi / p.pendulum_frequency()));
  for (int angle = 0; angle < 2; ++angle) {
    // Rod and sphere with the carts held: the reduced model with ü = 0.
    auto rhs = [&p](const ampc::Vector<4>& x, const ampc::Vector<1>& /*u*/, double /*t*/) {
      ampc::Vector<4> dx;
      dx << x.tail<2>(), pendulum::reduced_accelerations<double>(p, x.head<2>(), x.tail<2>(),
                                                                 pendulum::Vector2::Zero());
      return dx;
    };
    ampc::Vector<4> x0 = ampc::Vector<4>::Zero();
    x0(2 + angle) = 1e-3;  // start through zero with a small rate: amplitude ≈ 3e-4 rad
    ampc::sim::ZohPlant<4, 1, decltype(rhs)> plant(rhs, x0, 0.0, tight());
    std::vector<double> signal{0.0};
    const double h = 1e-3;
    for (int k = 0; k < 21000; ++k) {
      REQUIRE(plant.advance(ampc::Vector<1>::Zero(), h) == ampc::sim::SimStatus::Success);
      signal.push_back(plant.state()(angle));
    }
    const double period = mean_period(signal, h);
    MESSAGE("held carts, angle " << angle << ": period " << period << " s, formula " << expected
                                 << " s, relative error " << std::abs(period / expected - 1));
    CHECK(period == doctest::Approx(expected).epsilon(1e-6));
  }
}

TEST_CASE("oscillation: free carts swing with ω² = g S / (J − S²/m_axis)") {
  const pendulum::Parameters p = frictionless();
  const double s = p.static_moment(), j = p.pivot_inertia();
  for (int axis = 0; axis < 2; ++axis) {
    const double mass = axis == 0 ? p.x_axis_mass() : p.y_axis_mass();
    const double expected = 2 * std::numbers::pi / std::sqrt(p.gravity * s / (j - s * s / mass));
    ampc::Vector<8> x0 = ampc::Vector<8>::Zero();
    const int angle = axis == 0 ? 3 : 2;  // x swings β, y swings α
    x0(4 + angle) = 1e-3;
    // Give the cart the rate that keeps the total momentum zero, so the carts do not drift.
    x0(4 + axis) = (axis == 0 ? s : -s) * 1e-3 / mass;
    ampc::sim::ZohPlant<8, 2, pendulum::PendulumDynamics<>> plant(pendulum::PendulumDynamics<>(p),
                                                                  x0, 0.0, tight());
    std::vector<double> signal{0.0};
    const double h = 1e-3;
    for (int k = 0; k < 12000; ++k) {
      REQUIRE(plant.advance(pendulum::Vector2::Zero(), h) == ampc::sim::SimStatus::Success);
      signal.push_back(plant.state()(angle));
    }
    const double period = mean_period(signal, h);
    MESSAGE("free carts, axis " << axis << ": period " << period << " s, formula " << expected
                                << " s");
    CHECK(period == doctest::Approx(expected).epsilon(1e-6));
  }
}

TEST_CASE("oscillation: nonlinear and linearized reduced models agree at small amplitude") {
  const double small = linearization_error(0.01);  // cart accelerations of ≈ 1 cm/s²
  const double smaller = linearization_error(0.001);
  const double large = linearization_error(3.0);
  MESSAGE("relative deviation nonlinear vs linear: " << large << " (3 m/s²), " << small
                                                     << " (1 cm/s²), " << smaller << " (1 mm/s²)");
  CHECK(small <= 1e-4);
  // The deviation is of second order in the amplitude (the model is odd: cubic terms).
  CHECK(small / smaller == doctest::Approx(100).epsilon(0.3));
  CHECK(large > 100 * small);
}

TEST_CASE(
    "oscillation: full nonlinear model and its Jacobian linearization agree at small amplitude") {
  const pendulum::Parameters p = frictionless();
  const pendulum::PendulumDynamics<> dynamics(p);
  // ampc::linearize with a double-only callable: central differences (≈ 1e-9 accurate).
  const auto f = [&dynamics](const ampc::Vector<8>& x,
                             const pendulum::Vector2& u) -> ampc::Vector<8> {
    return dynamics(x, u, 0.0);
  };
  const auto h = [&p](const ampc::Vector<8>& x, const pendulum::Vector2& /*u*/) -> ampc::Vector<2> {
    return pendulum::sphere_position<double>(p, x.head<4>()).head<2>();
  };
  const ampc::Vector<8> rest = ampc::Vector<8>::Zero();
  const pendulum::Vector2 no_torque = pendulum::Vector2::Zero();
  const auto lin = ampc::linearize(f, h, rest, no_torque);
  ampc::Vector<8> direction;
  direction << 0, 0, 1.0, -0.5, 0.1, 0, 0, 0.3;
  for (const double amplitude : {1e-3, 1e-2}) {
    const ampc::Vector<8> x0 = amplitude * direction;
    ampc::sim::ZohPlant<8, 2, pendulum::PendulumDynamics<>> plant(dynamics, x0, 0.0, tight());
    REQUIRE(plant.advance(pendulum::Vector2::Zero(), 5.0) == ampc::sim::SimStatus::Success);
    const ampc::Matrix<8, 8> transition = (lin.A * 5.0).exp();
    const ampc::Vector<8> x_linear = transition * x0;
    const double deviation = (plant.state() - x_linear).norm() / x_linear.norm();
    MESSAGE("amplitude " << amplitude << ": relative deviation after 5 s " << deviation);
    CHECK(deviation <= 10 * amplitude * amplitude);
  }
}

}  // namespace pendulum_oscillation_test
