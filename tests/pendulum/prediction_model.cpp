// The prediction model of eq. 4–5: built with ampc::linearize from the nonlinear model code,
// its transfer functions checked against the linearization's and against the closed form,
// its state layout against eq. 10's, and the ZOH discretization against the exact sampled
// step response.
#include <pendulum/prediction_model.hpp>

#include <ampc_test_support.hpp>

#include <array>
#include <cmath>
#include <complex>

namespace pendulum_prediction_model_test {

namespace {

using Complex = std::complex<double>;
const std::array<Complex, 5> points{
    {{0.2, 0.0}, {0.0, 1.5}, {0.0, 7.0}, {-0.5, 2.0}, {3.0, -40.0}}};

// G(s) = D_u + s² C (sI − A)⁻¹ B_ü straight from the linearization.
ampc::Matrix<2, 2, Complex> linearization_response(const ampc::StateSpace<4, 4, 2>& lin,
                                                   Complex s) {
  ampc::StateSpace<4, 2, 2> acceleration_path;
  acceleration_path.A = lin.A;
  acceleration_path.B = lin.B.rightCols<2>();
  acceleration_path.C = lin.C;
  const auto g = ampc::frequency_response(acceleration_path, s);
  return s * s * g + lin.D.leftCols<2>().cast<Complex>();
}

}  // namespace

TEST_CASE("prediction model: the axes decouple and the transfer functions are proper") {
  const pendulum::Parameters p;
  const auto lin = pendulum::linearized_reduced_model(p);
  // x drives β (state 1), y drives α (state 0); nothing couples them at the equilibrium.
  CHECK(lin.A(2, 1) == 0.0);
  CHECK(lin.A(3, 0) == 0.0);
  CHECK(lin.B(2, 2) == 0.0);
  CHECK(lin.B(3, 3) == 0.0);
  CHECK(lin.C(0, 0) == 0.0);
  CHECK(lin.C(1, 1) == 0.0);
  CHECK(lin.D(0, 1) == 0.0);
  CHECK(lin.D(1, 0) == 0.0);
  // The acceleration reaches the angles through their rates only; r ignores the rates.
  CHECK(lin.B.topRows<2>().norm() == 0.0);
  CHECK(lin.C.rightCols<2>().norm() == 0.0);
  CHECK(lin.D.rightCols<2>().norm() == 0.0);
}

TEST_CASE("prediction model: G(s) = ((1 − L S/J) s² + ω₀²) / (s² + ω₀²) per axis") {
  const pendulum::Parameters p;
  const auto built = pendulum::make_prediction_model(p, 0.01);
  REQUIRE(built);
  const double w2 = p.gravity * p.static_moment() / p.pivot_inertia();
  const double b0 = 1.0 - p.rod_length * p.static_moment() / p.pivot_inertia();
  for (const auto& tf : built.value.axes) {
    CHECK(tf.denominator(0) == doctest::Approx(1.0));
    CHECK(std::abs(tf.denominator(1)) <= 1e-14);
    CHECK(tf.denominator(2) == doctest::Approx(w2).epsilon(1e-13));
    CHECK(tf.numerator(0) == doctest::Approx(b0).epsilon(1e-12));
    CHECK(std::abs(tf.numerator(1)) <= 1e-14);
    CHECK(tf.numerator(2) == doctest::Approx(w2).epsilon(1e-13));
  }
  // The sphere first moves against the cart: a small negative feedthrough.
  CHECK(b0 == doctest::Approx(-0.0354).epsilon(0.01));
}

TEST_CASE("prediction model: the realization's transfer matrix equals the linearization's") {
  for (const double damping : {0.0, 0.3}) {
    pendulum::Parameters p;
    p.joint_damping = damping;  // a damped joint gives the denominator its s term
    const auto built = pendulum::make_prediction_model(p, 0.01);
    REQUIRE(built);
    const auto& model = built.value;
    if (damping > 0) CHECK(model.axes[0].denominator(1) > 0.01);
    for (const auto s : points) {
      const auto expected = linearization_response(model.linearization, s);
      const auto realized = ampc::frequency_response(model.continuous, s);
      CHECK((realized - expected).norm() <= 1e-10 * expected.norm());
      CHECK(std::abs(realized(0, 1)) == 0.0);
      CHECK(std::abs(realized(1, 0)) == 0.0);
    }
  }
}

TEST_CASE("prediction model: state layout of eq. 10 and non-zero feedthrough") {
  const pendulum::Parameters p;
  const auto built = pendulum::make_prediction_model(p, 0.01);
  REQUIRE(built);
  const auto& c = built.value.continuous;
  ampc::Matrix<2, 4> integrators;
  integrators << 0, 0, 1, 0, 0, 0, 0, 1;
  CHECK(c.A.topRows<2>() == integrators);  // ż₁ = z₂ per axis
  CHECK(c.B.topRows<2>().norm() == 0.0);
  CHECK(c.B.bottomRows<2>() == ampc::Matrix<2, 2>::Identity());
  // The acceleration rows couple each axis only to itself (the ΔA pattern of eq. 10).
  CHECK(c.A(2, 1) == 0.0);
  CHECK(c.A(2, 3) == 0.0);
  CHECK(c.A(3, 0) == 0.0);
  CHECK(c.A(3, 2) == 0.0);
  CHECK(c.D(0, 0) == doctest::Approx(built.value.axes[0].numerator(0)));
  CHECK(c.D(0, 0) != 0.0);
  CHECK(c.D(0, 1) == 0.0);
  const auto& d = built.value.discrete;
  CHECK(d.dt == 0.01);
  CHECK(d.D == c.D);
  CHECK(d.C == c.C);
}

TEST_CASE("prediction model: discrete step response equals the sampled continuous one") {
  const pendulum::Parameters p;
  const double dt = 0.01;
  const auto built = pendulum::make_prediction_model(p, dt);
  REQUIRE(built);
  const auto& d = built.value.discrete;
  const double w = p.pendulum_frequency();
  const double b0 = built.value.axes[0].numerator(0);
  // Unit step in x_c at t = 0: r_x(t) = 1 − (1 − b₀) cos(ω₀ t); r_y stays 0.
  ampc::Vector<4> x = ampc::Vector<4>::Zero();
  const pendulum::Vector2 u(1.0, 0.0);
  double worst = 0;
  for (int k = 0; k <= 1000; ++k) {
    const pendulum::Vector2 y = d.output(x, u);
    const double expected = 1.0 - (1.0 - b0) * std::cos(w * k * dt);
    worst = std::max({worst, std::abs(y(0) - expected), std::abs(y(1))});
    x = d.next_state(x, u);
  }
  CHECK(worst <= 1e-9);
}

}  // namespace pendulum_prediction_model_test
