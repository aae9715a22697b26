#include <ampc/control/control.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

AMPC_DEFINE_ALLOCATION_COUNTER

namespace control_pid_controller_test {

namespace {

// A unit-free mass m ẍ = F + F_d integrated exactly over one sample with the force held:
// x⁺ = x + v dt + a dt²/2, v⁺ = v + a dt.
struct Mass {
  double m = 2.0;
  double x = 0.0;
  double v = 0.0;
  void step(double force, double disturbance, double dt) {
    const double a = (force + disturbance) / m;
    x += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
};

struct LoopResult {
  double peak = 0;
  double final_position = 0;
};

LoopResult run_loop(ampc::PidController<1>& pid, double disturbance, double seconds, double dt) {
  Mass mass;
  LoopResult result;
  ampc::Vector<1> force;
  const int steps = static_cast<int>(seconds / dt);
  for (int k = 0; k < steps; ++k) {
    (void)pid.update(ampc::Vector<1>(1.0), ampc::Vector<1>(mass.x), force);
    mass.step(force(0), disturbance, dt);
    result.peak = std::max(result.peak, mass.x);
  }
  result.final_position = mass.x;
  return result;
}

}  // namespace

TEST_CASE("PD on a mass: step overshoot of the designed second-order loop") {
  const double dt = 1e-4;
  for (const double zeta : {0.3, 0.5, 0.7}) {
    ampc::PidController<1> pid;
    const auto gains = ampc::pd_gains_for_mass(ampc::Vector<1>(2.0), 10.0, zeta, 0.0);
    REQUIRE(pid.configure(gains, dt) == ampc::PidStatus::Success);
    const auto result = run_loop(pid, 0.0, 5.0, dt);
    const double overshoot = std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
    CHECK(result.peak - 1.0 == doctest::Approx(overshoot).epsilon(0.02));
    CHECK(result.final_position == doctest::Approx(1.0).epsilon(1e-4));
  }
}

TEST_CASE("PD leaves the static offset F_d / K_p, PID removes it") {
  const double dt = 1e-3;
  const double disturbance = -3.0;
  auto gains = ampc::pd_gains_for_mass(ampc::Vector<1>(2.0), 20.0, 1.0, 1e-3);
  ampc::PidController<1> pd;
  REQUIRE(pd.configure(gains, dt) == ampc::PidStatus::Success);
  const auto pd_result = run_loop(pd, disturbance, 5.0, dt);
  CHECK(pd_result.final_position - 1.0 ==
        doctest::Approx(disturbance / gains.proportional(0)).epsilon(1e-6));

  gains.integral(0) = 0.8 * gains.proportional(0);  // PI zero at 0.8 rad/s, well below ω_n
  ampc::PidController<1> pid;
  REQUIRE(pid.configure(gains, dt) == ampc::PidStatus::Success);
  const auto pid_result = run_loop(pid, disturbance, 20.0, dt);
  CHECK(std::abs(pid_result.final_position - 1.0) <= 1e-6);
  CHECK(pid.integral_state()(0) == doctest::Approx(-disturbance).epsilon(1e-5));
}

TEST_CASE_TEMPLATE("PID: derivative filter response to a measurement ramp", Scalar, double, float) {
  ampc::PidGains<1, Scalar> gains;
  gains.derivative(0) = Scalar(0.5);
  gains.derivative_filter_time(0) = Scalar(0.004);
  const Scalar dt = Scalar(0.001);
  ampc::PidController<1, Scalar> pid;
  REQUIRE(pid.configure(gains, dt) == ampc::PidStatus::Success);
  const Scalar slope = Scalar(2);  // y = slope · t
  const double a = 0.004 / 0.005;
  ampc::Vector<1, Scalar> u;
  for (int n = 1; n <= 50; ++n) {
    (void)pid.update(ampc::Vector<1, Scalar>::Zero(),
                     ampc::Vector<1, Scalar>(slope * dt * Scalar(n)), u);
    // D_n = -K_d v (1 - a^{n-1}): the first sample has no previous measurement.
    const double expected = -0.5 * 2.0 * (1 - std::pow(a, n - 1));
    CHECK(static_cast<double>(u(0)) ==
          doctest::Approx(expected).epsilon(std::is_same_v<Scalar, float> ? 1e-4 : 1e-12));
  }
}

TEST_CASE("PID: set-point steps cause no derivative kick; limits and anti-windup") {
  ampc::PidGains<2> gains;
  gains.proportional << 3.0, 1.0;
  gains.integral << 10.0, 0.0;
  gains.derivative << 7.0, 7.0;
  gains.output_min << -1.0, -5.0;
  gains.output_max << 1.0, 5.0;
  ampc::PidController<2> pid;
  REQUIRE(pid.configure(gains, 0.01) == ampc::PidStatus::Success);
  ampc::Vector<2> u;
  REQUIRE(pid.update(ampc::Vector<2>::Zero(), ampc::Vector<2>::Zero(), u) ==
          ampc::PidStatus::Success);
  // Channel 2 (no integral): a set-point step moves the output by K_p Δr only.
  CHECK(pid.update(ampc::Vector<2>(0.0, 2.0), ampc::Vector<2>::Zero(), u) ==
        ampc::PidStatus::Success);
  CHECK(u(1) == doctest::Approx(2.0));
  // Channel 1 saturates: the integrator stops growing in the direction of the error.
  for (int k = 0; k < 100; ++k) {
    CHECK(pid.update(ampc::Vector<2>(5.0, 0.0), ampc::Vector<2>::Zero(), u) ==
          ampc::PidStatus::Saturated);
    CHECK(u(0) == 1.0);
  }
  const double wound = pid.integral_state()(0);
  CHECK(wound <= 1.0 + 10.0 * 0.01 * 5.0);
  // Once the error reverses the output leaves the limit immediately (no windup to unwind).
  CHECK(pid.update(ampc::Vector<2>(-0.2, 0.0), ampc::Vector<2>::Zero(), u) ==
        ampc::PidStatus::Success);
  CHECK(u(0) < 1.0);
}

TEST_CASE("PID: invalid configuration and non-finite inputs keep a finite output") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ampc::PidController<1> pid;
  ampc::Vector<1> u(42.0);
  CHECK(pid.update(ampc::Vector<1>(1.0), ampc::Vector<1>(0.0), u) ==
        ampc::PidStatus::NotConfigured);
  CHECK(u(0) == 0.0);
  ampc::PidGains<1> gains;
  gains.proportional(0) = 2.0;
  CHECK(pid.configure(gains, 0.0) == ampc::PidStatus::InvalidInput);
  auto bad = gains;
  bad.derivative(0) = -1.0;
  CHECK(pid.configure(bad, 0.01) == ampc::PidStatus::InvalidInput);
  bad = gains;
  bad.output_min(0) = 1.0;
  bad.output_max(0) = -1.0;
  CHECK(pid.configure(bad, 0.01) == ampc::PidStatus::InvalidInput);
  bad = gains;
  bad.integral(0) = nan;
  CHECK(pid.configure(bad, 0.01) == ampc::PidStatus::InvalidInput);
  REQUIRE(pid.configure(gains, 0.01) == ampc::PidStatus::Success);
  REQUIRE(pid.update(ampc::Vector<1>(1.0), ampc::Vector<1>(0.0), u) == ampc::PidStatus::Success);
  CHECK(u(0) == 2.0);
  CHECK(pid.update(ampc::Vector<1>(nan), ampc::Vector<1>(0.0), u) ==
        ampc::PidStatus::NonFiniteInput);
  CHECK(u(0) == 2.0);
  CHECK(pid.update(ampc::Vector<1>(1.0), ampc::Vector<1>(nan), u) ==
        ampc::PidStatus::NonFiniteInput);
  CHECK(u(0) == 2.0);
  CHECK(std::string(ampc::to_string(ampc::PidStatus::Saturated)) == "Saturated");
}

TEST_CASE("PID: update allocates nothing") {
  ampc::PidController<2> pid;
  REQUIRE(pid.configure(ampc::pd_gains_for_mass(ampc::Vector<2>(1.0, 3.0), 50.0, 1.0, 1e-3, 100.0),
                        1e-3) == ampc::PidStatus::Success);
  ampc::Vector<2> u;
  long allocations = 0;
  {
    const ampc::test::AllocationScope scope;
    for (int k = 0; k < 1000; ++k) {
      (void)pid.update(ampc::Vector<2>(0.1, -0.1), ampc::Vector<2>(std::sin(k * 1e-3), 0.0), u);
    }
    allocations = scope.count();
  }
  CHECK(allocations == 0);
  CHECK(u.allFinite());
}

}  // namespace control_pid_controller_test
