#include <ampc/core/discretize.hpp>
#include <ampc/sim/zoh_plant.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>

#include <cmath>
#include <limits>
#include <string>

AMPC_DEFINE_ALLOCATION_COUNTER

namespace sim_zoh_plant_test {

namespace {

// Damped oscillator with a force input: x = [position, velocity].
template <typename Scalar>
struct Oscillator {
  Scalar omega = Scalar(3);
  Scalar zeta = Scalar(0);
  ampc::Vector<2, Scalar> operator()(const ampc::Vector<2, Scalar>& x,
                                     const ampc::Vector<1, Scalar>& u,
                                     Scalar /*t*/) const noexcept {
    return {x(1), -omega * omega * x(0) - Scalar(2) * zeta * omega * x(1) + u(0)};
  }
};

// ẋ = cos t: exercises the time argument across intervals.
struct Cosine {
  ampc::Vector<1> operator()(const ampc::Vector<1>& /*x*/, const ampc::Vector<1>& u,
                             double t) const noexcept {
    return ampc::Vector<1>(std::cos(t) + u(0));
  }
};

// A decaying rotation ẋ = [−a −w; w −a] x: x(t) = e^(−a t) R(w t) x(0), and ‖e^(A t)‖₂ ≤ 1,
// so local errors are not amplified.
struct DecayingRotation {
  double a = 0.3;
  double w = 2.0;
  ampc::Vector<2> operator()(const ampc::Vector<2>& x, const ampc::Vector<1>& /*u*/,
                             double /*t*/) const noexcept {
    return {-a * x(0) - w * x(1), w * x(0) - a * x(1)};
  }
};

// ẋ = −x: smooth, so a 10 ms interval needs one step once the step size has grown.
struct Decay {
  ampc::Vector<1> operator()(const ampc::Vector<1>& x, const ampc::Vector<1>& /*u*/,
                             double /*t*/) const noexcept {
    return -x;
  }
};

template <typename Rhs>
using Plant2 = ampc::sim::ZohPlant<2, 1, Rhs>;

static_assert(ampc::sim::OdeRightHandSide<Oscillator<double>, 2, 1, double>);
static_assert(!ampc::sim::OdeRightHandSide<Oscillator<double>, 3, 1, double>);
static_assert(!ampc::sim::OdeRightHandSide<Cosine, 2, 1, double>);

}  // namespace

TEST_CASE_TEMPLATE("ZohPlant: free harmonic oscillator matches cos/sin", Scalar, double, float) {
  using Plant = ampc::sim::ZohPlant<2, 1, Oscillator<Scalar>, Scalar>;
  ampc::sim::IntegratorOptions<Scalar> options;
  if constexpr (std::is_same_v<Scalar, double>) {
    options.absolute_tolerance = options.relative_tolerance = 1e-11;
  }
  Plant plant(Oscillator<Scalar>{}, ampc::Vector<2, Scalar>(1, 0), Scalar(0), options);
  const ampc::Vector<1, Scalar> u = ampc::Vector<1, Scalar>::Zero();
  for (int k = 0; k < 100; ++k)
    REQUIRE(plant.advance(u, Scalar(0.1)) == ampc::sim::SimStatus::Success);
  const double t = 10.0;
  CHECK(static_cast<double>(plant.time()) == doctest::Approx(t).epsilon(1e-6));
  const double tolerance = std::is_same_v<Scalar, double> ? 1e-8 : 2e-3;
  CHECK(std::abs(static_cast<double>(plant.state()(0)) - std::cos(3 * t)) <= tolerance);
  CHECK(std::abs(static_cast<double>(plant.state()(1)) + 3 * std::sin(3 * t)) <= 3 * tolerance);
}

TEST_CASE("ZohPlant: piecewise-constant input equals the exact ZOH discretization") {
  const Oscillator<double> rhs{2.0, 0.15};
  ampc::StateSpace<2, 1, 1> sys;
  sys.A << 0, 1, -rhs.omega * rhs.omega, -2 * rhs.zeta * rhs.omega;
  sys.B << 0, 1;
  const double dt = 0.01;
  const auto discrete = ampc::discretize_zoh(sys, dt);
  REQUIRE(discrete);
  ampc::sim::IntegratorOptions<> options;
  options.absolute_tolerance = options.relative_tolerance = 1e-12;
  Plant2<Oscillator<double>> plant(rhs, ampc::Vector<2>(0.2, -0.1), 0.0, options);
  ampc::Vector<2> x = plant.state();
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    // A square wave with an irregular pattern, so the held value changes at many instants.
    const ampc::Vector<1> u(((k / 7) % 2 == 0 ? 1.0 : -0.5) + 0.01 * (k % 3));
    REQUIRE(plant.advance(u, dt) == ampc::sim::SimStatus::Success);
    x = discrete.value.next_state(x, u);
    worst = std::max(worst, (plant.state() - x).norm());
  }
  CHECK(worst <= 1e-10);
}

TEST_CASE("ZohPlant: the error shrinks with the tolerance") {
  auto final_error = [](double tolerance) {
    ampc::sim::IntegratorOptions<> options;
    options.absolute_tolerance = options.relative_tolerance = tolerance;
    Plant2<Oscillator<double>> plant(Oscillator<double>{}, ampc::Vector<2>(1, 0), 0.0, options);
    for (int k = 0; k < 20; ++k) (void)plant.advance(ampc::Vector<1>::Zero(), 0.5);
    return std::abs(plant.state()(0) - std::cos(30.0));
  };
  const double coarse = final_error(1e-5);
  const double medium = final_error(1e-8);
  const double fine = final_error(1e-11);
  CHECK(coarse > 10 * medium);
  CHECK(medium > 10 * fine);
  CHECK(fine <= 1e-8);
}

TEST_CASE("ZohPlant: the time argument runs continuously across intervals") {
  ampc::sim::IntegratorOptions<> options;
  options.absolute_tolerance = options.relative_tolerance = 1e-12;
  ampc::sim::ZohPlant<1, 1, Cosine> plant(Cosine{}, ampc::Vector<1>::Zero(), 0.5, options);
  for (int k = 0; k < 37; ++k)
    REQUIRE(plant.advance(ampc::Vector<1>::Zero(), 0.1) == ampc::sim::SimStatus::Success);
  CHECK(plant.time() == doctest::Approx(4.2).epsilon(1e-12));
  CHECK(plant.state()(0) == doctest::Approx(std::sin(4.2) - std::sin(0.5)).epsilon(1e-10));
  // A held input adds u·duration.
  const double before = plant.state()(0);
  REQUIRE(plant.advance(ampc::Vector<1>(2.0), 0.25) == ampc::sim::SimStatus::Success);
  CHECK(plant.state()(0) - before ==
        doctest::Approx(std::sin(4.45) - std::sin(4.2) + 0.5).epsilon(1e-10));
}

TEST_CASE("ZohPlant: a linear ODE matches its matrix exponential to the integration tolerance") {
  // Each accepted step's estimated error is within tol · (1 + |x| + h|ẋ|) < 3 tol per component
  // (|x| ≤ 1, h|ẋ| ≤ 2.1 · 0.25 here) and the flow does not amplify it: at most √2 · 3 tol per
  // accepted step. Measured: 0.75 tol (1e-6, 45 steps) and 1.6 tol (1e-9, 161 steps).
  for (const double tolerance : {1e-6, 1e-9}) {
    CAPTURE(tolerance);
    ampc::sim::IntegratorOptions<> options;
    options.absolute_tolerance = options.relative_tolerance = tolerance;
    options.max_step = 0.25;
    const DecayingRotation rhs;
    const ampc::Vector<2> x0(0.6, -0.8);
    Plant2<DecayingRotation> plant(rhs, x0, 0.0, options);
    double worst = 0;
    for (int k = 1; k <= 40; ++k) {
      REQUIRE(plant.advance(ampc::Vector<1>::Zero(), 0.125) == ampc::sim::SimStatus::Success);
      const double t = 0.125 * k;
      const ampc::Vector<2> exact =
          std::exp(-rhs.a * t) *
          ampc::Vector<2>(std::cos(rhs.w * t) * x0(0) - std::sin(rhs.w * t) * x0(1),
                          std::sin(rhs.w * t) * x0(0) + std::cos(rhs.w * t) * x0(1));
      worst = std::max(worst, (plant.state() - exact).norm());
    }
    const double steps = static_cast<double>(plant.statistics().accepted_steps);
    CHECK(worst <= std::sqrt(2.0) * 3 * tolerance * steps);
    CHECK(worst <= 10 * tolerance);
  }
}

TEST_CASE("ZohPlant: intervals end exactly, steps respect max_step, the step size carries over") {
  ampc::sim::IntegratorOptions<> options;
  options.max_step = 0.01;
  Plant2<Oscillator<double>> plant(Oscillator<double>{}, ampc::Vector<2>(1, 0), 0.3, options);
  REQUIRE(plant.advance(ampc::Vector<1>::Zero(), 0.5) == ampc::sim::SimStatus::Success);
  CHECK(plant.time() == 0.3 + 0.5);
  CHECK(plant.statistics().accepted_steps >= 50);

  // Each 10 ms interval after the first takes one step: the grown step is carried over.
  ampc::sim::ZohPlant<1, 1, Decay> decay(Decay{}, ampc::Vector<1>(1.0));
  REQUIRE(decay.advance(ampc::Vector<1>::Zero(), 0.01) == ampc::sim::SimStatus::Success);
  const auto first = decay.statistics().accepted_steps;
  CHECK(first > 1);
  for (int k = 0; k < 100; ++k) {
    const double start = decay.time();
    REQUIRE(decay.advance(ampc::Vector<1>::Zero(), 0.01) == ampc::sim::SimStatus::Success);
    CHECK(decay.time() == start + 0.01);
  }
  CHECK(decay.statistics().accepted_steps == first + 100);
  CHECK(decay.statistics().rejected_steps == 0);
  CHECK(decay.state()(0) == doctest::Approx(std::exp(-1.01)).epsilon(1e-8));
}

TEST_CASE("ZohPlant: work counters follow the Dormand-Prince stage count") {
  Plant2<Oscillator<double>> plant(Oscillator<double>{}, ampc::Vector<2>(1, 0));
  REQUIRE(plant.advance(ampc::Vector<1>::Zero(), 1.0) == ampc::sim::SimStatus::Success);
  REQUIRE(plant.advance(ampc::Vector<1>(1.0), 1.0) == ampc::sim::SimStatus::Success);
  const auto& s = plant.statistics();
  CHECK(s.accepted_steps > 0);
  CHECK(s.rhs_evaluations == 2 + 6 * (s.accepted_steps + s.rejected_steps));
  plant.reset(ampc::Vector<2>(1, 0));
  CHECK(plant.statistics().accepted_steps == 0);
  CHECK(plant.time() == 0.0);
}

TEST_CASE("ZohPlant: bad input, bad options and failing right-hand sides give statuses") {
  using ampc::sim::SimStatus;
  Plant2<Oscillator<double>> plant(Oscillator<double>{}, ampc::Vector<2>(1, 0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(plant.advance(ampc::Vector<1>(nan), 0.1) == SimStatus::NonFiniteInput);
  CHECK(plant.advance(ampc::Vector<1>::Zero(), 0.0) == SimStatus::InvalidInput);
  CHECK(plant.advance(ampc::Vector<1>::Zero(), -1.0) == SimStatus::InvalidInput);
  CHECK(plant.advance(ampc::Vector<1>::Zero(), std::numeric_limits<double>::infinity()) ==
        SimStatus::InvalidInput);
  CHECK(plant.state() == ampc::Vector<2>(1, 0));
  CHECK(plant.time() == 0.0);

  ampc::sim::IntegratorOptions<> bad;
  bad.relative_tolerance = 0;
  CHECK(plant.set_options(bad) == SimStatus::InvalidOptions);
  CHECK(plant.advance(ampc::Vector<1>::Zero(), 0.1) == SimStatus::Success);  // old options kept
  Plant2<Oscillator<double>> unusable(Oscillator<double>{}, ampc::Vector<2>(1, 0), 0.0, bad);
  CHECK(unusable.advance(ampc::Vector<1>::Zero(), 0.1) == SimStatus::InvalidOptions);

  ampc::sim::IntegratorOptions<> few;
  few.max_attempts_per_advance = 3;
  few.initial_step = 1e-3;
  few.max_step = 1e-3;
  Plant2<Oscillator<double>> limited(Oscillator<double>{}, ampc::Vector<2>(1, 0), 0.0, few);
  CHECK(limited.advance(ampc::Vector<1>::Zero(), 1.0) == SimStatus::StepLimit);
  CHECK(limited.state().allFinite());
  CHECK(limited.time() == doctest::Approx(3e-3));

  // The right-hand side turns NaN once the state passes 0.5: the plant stops at the last
  // finite state just before.
  auto poisoned = [](const ampc::Vector<1>& x, const ampc::Vector<1>& /*u*/, double /*t*/) {
    return ampc::Vector<1>(x(0) < 0.5 ? 1.0 : std::numeric_limits<double>::quiet_NaN());
  };
  ampc::sim::ZohPlant<1, 1, decltype(poisoned)> nan_plant(poisoned, ampc::Vector<1>::Zero());
  CHECK(nan_plant.advance(ampc::Vector<1>::Zero(), 1.0) == SimStatus::NumericalIssue);
  CHECK(nan_plant.state().allFinite());
  CHECK(nan_plant.state()(0) < 0.5);
  CHECK(nan_plant.state()(0) > 0.49);

  // ẋ = x², x(0) = 1 blows up at t = 1.
  auto blow_up = [](const ampc::Vector<1>& x, const ampc::Vector<1>& /*u*/, double /*t*/) {
    return ampc::Vector<1>(x(0) * x(0));
  };
  ampc::sim::ZohPlant<1, 1, decltype(blow_up)> exploding(blow_up, ampc::Vector<1>(1.0));
  // The relative tolerance shrinks the step with 1 − t until it underflows, x ≈ 1e13 still finite.
  const SimStatus status = exploding.advance(ampc::Vector<1>::Zero(), 2.0);
  CHECK(status == SimStatus::StepSizeUnderflow);
  CHECK(exploding.state().allFinite());
  CHECK(exploding.time() < 1.0);
  CHECK(std::string(ampc::sim::to_string(status)) != "Unknown");
}

TEST_CASE("ZohPlant: advance allocates nothing and copies evolve independently") {
  Plant2<Oscillator<double>> plant(Oscillator<double>{3.0, 0.1}, ampc::Vector<2>(1, 0));
  long allocations = 0;
  {
    const ampc::test::AllocationScope scope;
    for (int k = 0; k < 200; ++k) {
      const ampc::Vector<1> u(std::sin(0.1 * k));
      if (plant.advance(u, 1e-3) != ampc::sim::SimStatus::Success) break;
    }
    allocations = scope.count();
  }
  CHECK(allocations == 0);

  Plant2<Oscillator<double>> copy = plant;
  REQUIRE(plant.advance(ampc::Vector<1>(1.0), 0.3) == ampc::sim::SimStatus::Success);
  REQUIRE(copy.advance(ampc::Vector<1>(1.0), 0.3) == ampc::sim::SimStatus::Success);
  CHECK(plant.state() == copy.state());
  REQUIRE(copy.advance(ampc::Vector<1>(-1.0), 0.3) == ampc::sim::SimStatus::Success);
  CHECK(plant.state() != copy.state());
}

}  // namespace sim_zoh_plant_test
