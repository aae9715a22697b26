#include <ampc/core/discretize.hpp>

#include <ampc_test_support.hpp>

#include <cmath>
#include <limits>
#include <string>

namespace core_discretize_test {

using ampc::test::tight_tolerance;

TEST_CASE_TEMPLATE("discretize_zoh: double integrator closed form", Scalar, double, float) {
  ampc::StateSpace<2, 1, 1, Scalar> sys;
  sys.A << 0, 1, 0, 0;
  sys.B << 0, 1;
  sys.C << 1, 0;
  sys.D << Scalar(0.5);
  const Scalar dt = Scalar(0.1);
  const auto result = ampc::discretize_zoh(sys, dt);
  REQUIRE(result);
  ampc::Matrix<2, 2, Scalar> a_exact;
  a_exact << 1, dt, 0, 1;
  ampc::Vector<2, Scalar> b_exact;
  b_exact << dt * dt / 2, dt;
  CHECK((result.value.A - a_exact).norm() <= tight_tolerance<Scalar>() * a_exact.norm());
  CHECK((result.value.B - b_exact).norm() <= tight_tolerance<Scalar>() * b_exact.norm());
  CHECK(result.value.C == sys.C);
  CHECK(result.value.D == sys.D);
  CHECK(result.value.dt == dt);
}

TEST_CASE("discretize_zoh: harmonic oscillator closed form") {
  const double w = 3.0;
  const double dt = 0.05;
  ampc::StateSpace<2, 1, 1> sys;
  sys.A << 0, 1, -w * w, 0;
  sys.B << 0, 1;
  sys.C << 1, 0;
  const auto result = ampc::discretize_zoh(sys, dt);
  REQUIRE(result);
  ampc::Matrix<2, 2> a_exact;
  a_exact << std::cos(w * dt), std::sin(w * dt) / w, -w * std::sin(w * dt), std::cos(w * dt);
  ampc::Vector<2> b_exact;
  b_exact << (1 - std::cos(w * dt)) / (w * w), std::sin(w * dt) / w;
  CHECK((result.value.A - a_exact).norm() <= 1e-12 * a_exact.norm());
  CHECK((result.value.B - b_exact).norm() <= 1e-12 * b_exact.norm());
}

TEST_CASE("discretize_zoh: diagonal system closed form") {
  ampc::StateSpace<3, 2, 1> sys;
  const ampc::Vector<3> poles(-1.0, -0.5, 2.0);
  sys.A = poles.asDiagonal();
  sys.B << 1, 0, 0, 2, 3, -1;
  const double dt = 0.2;
  const auto result = ampc::discretize_zoh(sys, dt);
  REQUIRE(result);
  for (int i = 0; i < 3; ++i) {
    const double e = std::exp(poles(i) * dt);
    CHECK(std::abs(result.value.A(i, i) - e) <= 1e-12 * e);
    for (int j = 0; j < 2; ++j) {
      const double b = sys.B(i, j) * (e - 1) / poles(i);
      CHECK(std::abs(result.value.B(i, j) - b) <= 1e-12 * std::max(1.0, std::abs(b)));
    }
  }
}

TEST_CASE("discretize_zoh: agrees with a tight RK4 integration of the ODE") {
  ampc::StateSpace<3, 1, 1> sys;
  sys.A << 0, 1, 0, 0, 0, 1, -2, -3, -1.5;
  sys.B << 0, 0.5, 1;
  const double dt = 0.1;
  const auto result = ampc::discretize_zoh(sys, dt);
  REQUIRE(result);
  // Integrate each unit initial state and the unit input over one step with 2000 RK4 steps.
  const int steps = 2000;
  const double h = dt / steps;
  auto integrate = [&](ampc::Vector<3> x, double u) {
    const ampc::Vector<1> uu = ampc::Vector<1>::Constant(u);
    for (int k = 0; k < steps; ++k) {
      const ampc::Vector<3> k1 = sys.derivative(x, uu);
      const ampc::Vector<3> k2 = sys.derivative(x + h / 2 * k1, uu);
      const ampc::Vector<3> k3 = sys.derivative(x + h / 2 * k2, uu);
      const ampc::Vector<3> k4 = sys.derivative(x + h * k3, uu);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
  };
  for (int i = 0; i < 3; ++i) {
    const ampc::Vector<3> column = integrate(ampc::Vector<3>::Unit(i), 0.0);
    CHECK((column - result.value.A.col(i)).norm() <= 1e-12);
  }
  CHECK((integrate(ampc::Vector<3>::Zero(), 1.0) - result.value.B).norm() <= 1e-12);
}

TEST_CASE("discretize_zoh: bad input gets a status, never NaN") {
  ampc::StateSpace<2, 1, 1> sys;
  sys.A << 0, 1, 0, 0;
  sys.B << 0, 1;
  CHECK(ampc::discretize_zoh(sys, 0.0).status == ampc::ModelStatus::InvalidTimeStep);
  CHECK(ampc::discretize_zoh(sys, -0.1).status == ampc::ModelStatus::InvalidTimeStep);
  CHECK(ampc::discretize_zoh(sys, std::numeric_limits<double>::quiet_NaN()).status ==
        ampc::ModelStatus::InvalidTimeStep);
  CHECK(ampc::discretize_zoh(sys, std::numeric_limits<double>::infinity()).status ==
        ampc::ModelStatus::InvalidTimeStep);
  auto bad = sys;
  bad.A(0, 0) = std::numeric_limits<double>::quiet_NaN();
  const auto result = ampc::discretize_zoh(bad, 0.1);
  CHECK(result.status == ampc::ModelStatus::NonFiniteInput);
  CHECK_FALSE(static_cast<bool>(result));
  CHECK(result.value.is_finite());
  bad = sys;
  bad.A(1, 1) = 1e6;  // exp(1e5) overflows
  CHECK(ampc::discretize_zoh(bad, 0.1).status == ampc::ModelStatus::NumericalIssue);
  CHECK(std::string(ampc::to_string(ampc::ModelStatus::InvalidTimeStep)) == "InvalidTimeStep");
}

}  // namespace core_discretize_test
