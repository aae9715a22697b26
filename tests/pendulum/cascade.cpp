// The inner cart-position loop on the full nonlinear plant (friction on, encoders quantized):
// gains as designed, tracking at the outer loop's frequencies, bandwidth well above them.
#include <ampc/sim/zoh_plant.hpp>
#include <pendulum/cascade.hpp>
#include <pendulum/model.hpp>
#include <pendulum/sensors.hpp>

#include <ampc_test_support.hpp>

#include <cmath>
#include <complex>
#include <numbers>

namespace pendulum_cascade_test {

namespace {

// Gain and phase (rad) of the cart x response to a sinusoidal x set-point of frequency f (Hz),
// by projecting the steady-state response onto sin/cos over whole periods.
std::complex<double> cart_response(double frequency, double amplitude) {
  const pendulum::Parameters p;
  pendulum::CartPositionLoop loop;
  REQUIRE(loop.configure(p) == ampc::PidStatus::Success);
  pendulum::Encoders encoders;
  ampc::sim::ZohPlant<8, 2, pendulum::PendulumDynamics<>> plant(pendulum::PendulumDynamics<>(p),
                                                                pendulum::equilibrium_state<4>(p));
  const double h = 1e-3;
  const int per_period = static_cast<int>(std::lround(1.0 / (frequency * h)));
  const int settle = 3 * per_period > 2000 ? 3 * per_period : 2000;
  const int measured = 4 * per_period;
  std::complex<double> projection = 0;
  for (int k = 0; k < settle + measured; ++k) {
    const double t = k * h;
    const double w = 2 * std::numbers::pi * frequency;
    const pendulum::Vector2 setpoint(amplitude * std::sin(w * t), 0.0);
    const ampc::Vector<4> reading = encoders.read(plant.state().head<4>());
    pendulum::Vector2 torque;
    (void)loop.update(setpoint, reading.head<2>(), torque);
    REQUIRE(plant.advance(torque, h) == ampc::sim::SimStatus::Success);
    if (k >= settle) {
      // Response sampled at the end of the tick, t + h.
      projection += plant.state()(0) * std::exp(std::complex<double>(0, -w * (t + h)));
    }
  }
  // x = |G| A sin(wt + φ) projects onto (|G| A / 2i) e^{iφ} per sample on average.
  return projection / double(measured) * std::complex<double>(0, 2) / amplitude;
}

}  // namespace

TEST_CASE("cascade: PD gains from the high-frequency axis masses") {
  const pendulum::Parameters p;
  pendulum::CartPositionLoop loop;
  REQUIRE(loop.configure(p) == ampc::PidStatus::Success);
  const auto masses = pendulum::high_frequency_axis_masses(p);
  const double pendulum_share =
      p.rod_mass + p.sphere_mass - p.static_moment() * p.static_moment() / p.pivot_inertia();
  CHECK(pendulum_share == doctest::Approx(0.387).epsilon(0.01));
  const pendulum::InnerLoopDesign design;
  const double w = design.natural_frequency;
  const auto& gains = loop.controller().gains();
  CHECK(gains.proportional(0) == doctest::Approx(masses(0) * w * w));
  CHECK(gains.derivative(1) == doctest::Approx(2 * design.damping_ratio * w * masses(1)));
  CHECK(gains.output_max(0) == doctest::Approx(250.0));
  CHECK(loop.controller().sample_time() == 1e-3);
}

TEST_CASE("cascade: carts track 1 Hz set-points closely and the bandwidth exceeds 10 Hz") {
  const auto slow = cart_response(1.0, 0.02);
  const auto fast = cart_response(10.0, 0.002);
  MESSAGE("inner loop: |G(1 Hz)| = " << std::abs(slow) << ", phase "
                                     << std::arg(slow) * 180 / std::numbers::pi
                                     << " deg; |G(10 Hz)| = " << std::abs(fast) << ", phase "
                                     << std::arg(fast) * 180 / std::numbers::pi << " deg");
  CHECK(std::abs(slow) == doctest::Approx(1.0).epsilon(0.02));
  // A second-order loop lags by ≈ 2ζ ω/ω_n = 4.6° at 1 Hz (derivative on the measurement).
  CHECK(std::abs(std::arg(slow)) <= 8 * std::numbers::pi / 180);
  CHECK(std::abs(fast) >= std::sqrt(0.5));
}

TEST_CASE("sensors: encoders quantize to their resolution and add the configured noise") {
  pendulum::EncoderSpec spec;
  pendulum::Encoders exact(spec);
  const ampc::Vector<4> q(0.1234567, -0.0421, 0.0123, -0.2);
  const ampc::Vector<4> reading = exact.read(q);
  for (int i = 0; i < 4; ++i) {
    const double step = i < 2 ? spec.cart_resolution : spec.angle_resolution;
    CHECK(std::abs(reading(i) - q(i)) <= 0.5 * step + 1e-15);
    CHECK(std::abs(reading(i) / step - std::round(reading(i) / step)) <= 1e-9);
  }
  spec.angle_noise = 1e-3;
  spec.angle_resolution = 0;
  pendulum::Encoders noisy(spec, 7);
  double sum = 0, squares = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double e = noisy.read(q)(2) - q(2);
    sum += e;
    squares += e * e;
  }
  CHECK(std::abs(sum / n) <= 5 * 1e-3 / std::sqrt(double(n)));
  CHECK(std::sqrt(squares / n) == doctest::Approx(1e-3).epsilon(0.03));
  const pendulum::Parameters p;
  CHECK(
      (pendulum::measured_sphere_position(p, q) - pendulum::sphere_position<double>(p, q).head<2>())
          .norm() == 0.0);
}

}  // namespace pendulum_cascade_test
