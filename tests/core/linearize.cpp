#include <ampc/core/linearize.hpp>

#include <ampc_test_support.hpp>

#include <cmath>

namespace core_linearize_test {

namespace {

// Pendulum on a cart-like input: x = [φ, φ̇], u = [a],  φ̈ = -(g/l) sin φ - (a/l) cos φ - c φ̇.
constexpr double g_over_l = 9.81 / 0.7;
constexpr double inv_l = 1.0 / 0.7;
constexpr double damping = 0.3;

auto pendulum_f = [](const auto& x, const auto& u) {
  using std::cos;
  using std::sin;
  using T = typename std::decay_t<decltype(x)>::Scalar;
  ampc::Vector<2, T> dx;
  dx << x(1), -ampc::model_constant<T>(g_over_l) * sin(x(0)) -
                  ampc::model_constant<T>(inv_l) * u(0) * cos(x(0)) -
                  ampc::model_constant<T>(damping) * x(1);
  return dx;
};
auto pendulum_h = [](const auto& x, const auto& u) {
  using std::sin;
  using T = typename std::decay_t<decltype(x)>::Scalar;
  ampc::Vector<2, T> y;
  y << u(0) + ampc::model_constant<T>(0.7) * sin(x(0)), x(0) * x(1);
  return y;
};

ampc::StateSpace<2, 1, 2> analytic(double phi, double rate, double a) {
  ampc::StateSpace<2, 1, 2> sys;
  sys.A << 0, 1, -g_over_l * std::cos(phi) + inv_l * a * std::sin(phi), -damping;
  sys.B << 0, -inv_l * std::cos(phi);
  sys.C << 0.7 * std::cos(phi), 0, rate, phi;
  sys.D << 1, 0;
  return sys;
}

}  // namespace

TEST_CASE("linearize: generic callables give exact (AutoDiff) Jacobians") {
  static_assert(ampc::DifferentiableModelFunction<decltype(pendulum_f), 2, 1, double>);
  const ampc::Vector<2> x0(0.4, -1.2);
  const ampc::Vector<1> u0(0.8);
  const auto sys = ampc::linearize(pendulum_f, pendulum_h, x0, u0);
  static_assert(decltype(sys)::num_outputs == 2);
  const auto expected = analytic(x0(0), x0(1), u0(0));
  CHECK((sys.A - expected.A).norm() <= 1e-14);
  CHECK((sys.B - expected.B).norm() <= 1e-14);
  CHECK((sys.C - expected.C).norm() <= 1e-14);
  CHECK((sys.D - expected.D).norm() <= 1e-14);
}

TEST_CASE("linearize: double-only callables use central differences (accuracy ~1e-9)") {
  auto f = [](const ampc::Vector<2>& x, const ampc::Vector<1>& u) -> ampc::Vector<2> {
    return pendulum_f(x, u);
  };
  auto h = [](const ampc::Vector<2>& x, const ampc::Vector<1>& u) -> ampc::Vector<2> {
    return pendulum_h(x, u);
  };
  static_assert(ampc::ModelFunction<decltype(f), 2, 1, double>);
  static_assert(!ampc::DifferentiableModelFunction<decltype(f), 2, 1, double>);
  const ampc::Vector<2> x0(0.4, -1.2);
  const ampc::Vector<1> u0(0.8);
  const auto sys = ampc::linearize(f, h, x0, u0);
  const auto expected = analytic(x0(0), x0(1), u0(0));
  CHECK((sys.A - expected.A).norm() <= 1e-9 * expected.A.norm());
  CHECK((sys.B - expected.B).norm() <= 1e-9 * expected.B.norm());
  CHECK((sys.C - expected.C).norm() <= 1e-9 * expected.C.norm());
  CHECK((sys.D - expected.D).norm() <= 1e-9 * expected.D.norm());
}

TEST_CASE("linearize: float instantiation") {
  const ampc::Vector<2, float> x0(0.4f, -1.2f);
  const ampc::Vector<1, float> u0(0.8f);
  const auto sys = ampc::linearize(pendulum_f, pendulum_h, x0, u0);
  const auto expected = analytic(0.4f, -1.2f, 0.8f);
  CHECK((sys.A.cast<double>() - expected.A).norm() <= 1e-5);
  CHECK((sys.B.cast<double>() - expected.B).norm() <= 1e-5);
}

}  // namespace core_linearize_test
