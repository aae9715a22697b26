#include <ampc/sim/signals.hpp>

#include <ampc_test_support.hpp>

#include <cmath>
#include <limits>
#include <numbers>

namespace sim_signals_test {

TEST_CASE_TEMPLATE("GaussianPulse: eq. 19 with the paper's defaults", Scalar, double, float) {
  const ampc::sim::GaussianPulse<Scalar> pulse;
  CHECK(pulse(Scalar(1)) == doctest::Approx(5.0));
  // One standard deviation from the centre: p₁·e^{-1/2}.
  CHECK(pulse(Scalar(1.3)) == doctest::Approx(5.0 * std::exp(-0.5)).epsilon(1e-6));
  CHECK(pulse(Scalar(0.7)) == doctest::Approx(5.0 * std::exp(-0.5)).epsilon(1e-6));
  CHECK(pulse(Scalar(0)) == doctest::Approx(5.0 * std::exp(-1.0 / 0.18)).epsilon(1e-5));
  CHECK(pulse(Scalar(-0.01)) == 0);
  CHECK(pulse(Scalar(6.01)) == 0);
  CHECK(pulse(std::numeric_limits<Scalar>::quiet_NaN()) == 0);
  // ∫₀⁶ d dt = p₁ σ √(π/2) [erf(5 / (σ√2)) + erf(1 / (σ√2))].
  double integral = 0;
  const double h = 1e-3;
  for (int i = 0; i <= 6000; ++i) {
    integral += (i == 0 || i == 6000 ? 0.5 : 1.0) * h * static_cast<double>(pulse(Scalar(i * h)));
  }
  const double s2 = 0.3 * std::sqrt(2.0);
  const double exact =
      5.0 * 0.3 * std::sqrt(std::numbers::pi / 2) * (std::erf(5 / s2) + std::erf(1 / s2));
  CHECK(integral == doctest::Approx(exact).epsilon(1e-6));
}

TEST_CASE("CircleReference: radius, period and fade-in") {
  ampc::sim::CircleReference<> circle;
  circle.radius = 0.3;
  circle.period = 4.0;
  circle.ramp_time = 2.0;
  CHECK(circle(0.0).norm() == 0.0);
  CHECK(circle(1.0).norm() == doctest::Approx(0.15));  // smoothstep(1/2) = 1/2
  for (double t : {2.0, 3.1, 7.7}) CHECK(circle(t).norm() == doctest::Approx(0.3));
  CHECK((circle(2.5) - circle(6.5)).norm() <= 1e-12);            // periodic after the ramp
  CHECK(circle(3.0)(0) == doctest::Approx(0.0).epsilon(1e-12));  // φ = 3π/2
  CHECK(circle(3.0)(1) == doctest::Approx(-0.3));
  // The fade-in is C¹: the numerical derivative of s at both ends is zero.
  CHECK(std::abs(circle.fade_in(1e-4) / 1e-4) <= 1e-3);
  CHECK(std::abs((circle.fade_in(2.0) - circle.fade_in(2.0 - 1e-4)) / 1e-4) <= 1e-3);
  circle.ramp_time = 0;
  circle.center = ampc::Vector<2>(0.1, -0.2);
  CHECK((circle(0.0) - ampc::Vector<2>(0.4, -0.2)).norm() <= 1e-15);
}

TEST_CASE("quantize: nearest multiple of the resolution") {
  CHECK(ampc::sim::quantize(0.123456, 0.001) == doctest::Approx(0.123));
  CHECK(ampc::sim::quantize(-0.1236, 0.001) == doctest::Approx(-0.124));
  CHECK(ampc::sim::quantize(0.7, 0.0) == 0.7);
  CHECK(std::isnan(ampc::sim::quantize(std::numeric_limits<double>::quiet_NaN(), 0.1)));
  // The error is bounded by half a step.
  for (int i = 0; i < 1000; ++i) {
    const double v = 0.001234 * i - 0.6;
    CHECK(std::abs(ampc::sim::quantize(v, 1e-3) - v) <= 0.5e-3 + 1e-15);
  }
  CHECK(ampc::sim::quantize(0.26f, 0.5f) == 0.5f);
}

}  // namespace sim_signals_test
