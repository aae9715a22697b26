// LinearMpc: unconstrained steps against batch least squares, limits along closed loops,
// the failure policy and the setup validation.

#include <ampc/mpc/linear_mpc.hpp>

#include <ampc_test_support.hpp>
#include "mpc_test_models.hpp"

#include <Eigen/Dense>

#include <limits>
#include <memory>
#include <string>

namespace mpc_linear_mpc_test {

namespace {

using ampc::MpcStatus;
using ampc::OutputWindow;
using ampc::test::DenseModel;
using ampc::test::relative_error;

template <typename Scalar>
double ls_tolerance() {
  return std::is_same_v<Scalar, float> ? 2e-3 : 1e-9;
}

template <int Nx, int Nu, int Ny, int P, int M, typename Scalar>
void check_unconstrained(const DenseModel& model, OutputWindow window, unsigned seed) {
  using Mpc = ampc::LinearMpc<Nx, Nu, Ny, P, M, Scalar>;
  const int s = window == OutputWindow::NextStep ? 1 : 0;
  const auto mpc = std::make_unique<Mpc>();
  typename Mpc::Tuning tuning;
  const Eigen::MatrixXd Q = ampc::test::random_spd(Ny, 0.5, seed);
  const Eigen::MatrixXd R = ampc::test::random_spd(Nu, 0.1, seed + 1);
  tuning.Q = Q.cast<Scalar>();
  tuning.R = R.cast<Scalar>();
  tuning.window = window;
  REQUIRE(mpc->configure(ampc::test::to_fixed<Nx, Nu, Ny, Scalar>(model), tuning) ==
          MpcStatus::Success);
  for (unsigned trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd x = ampc::test::random_vector(Nx, 1.0, seed + 10 * trial);
    const Eigen::VectorXd u = ampc::test::random_vector(Nu, 1.0, seed + 10 * trial + 1);
    const Eigen::VectorXd y_ref = ampc::test::random_vector(Ny * P, 1.0, seed + 10 * trial + 2);
    const auto& r = mpc->step(x.cast<Scalar>(), y_ref.cast<Scalar>(), u.cast<Scalar>());
    REQUIRE(r.status == MpcStatus::Success);
    CHECK(r.qp_status == ampc::QpStatus::Success);
    CHECK(r.iterations == 0);
    const Eigen::VectorXd du_ls = ampc::test::batch_least_squares(
        model, Q, R, x, u, Eigen::VectorXd::Zero(0), y_ref, P, M, s);
    CHECK(relative_error(r.delta_u, du_ls) <= ls_tolerance<Scalar>());
    CHECK(relative_error(r.u, u + du_ls.head(Nu)) <= ls_tolerance<Scalar>());
    const Eigen::VectorXd y_sim = ampc::test::simulate(
        model, x, u, r.delta_u.template cast<double>(), Eigen::VectorXd::Zero(0), P, M, s);
    CHECK(relative_error(r.predicted_outputs, y_sim) <= ls_tolerance<Scalar>());
  }
}

}  // namespace

TEST_CASE_TEMPLATE("LinearMpc unconstrained: ΔU equals batch least squares over simulated moves",
                   Scalar, double, float) {
  for (const double radius : {0.7, 1.1}) {
    for (const auto window : {OutputWindow::CurrentStep, OutputWindow::NextStep}) {
      const std::string window_name = ampc::to_string(window);
      CAPTURE(radius);
      CAPTURE(window_name);
      check_unconstrained<3, 2, 2, 12, 4, Scalar>(ampc::test::random_model(3, 2, 2, 0, radius, 5u),
                                                  window, 100u);
      if constexpr (std::is_same_v<Scalar, double>) {  // the other shapes once (compile time)
        check_unconstrained<2, 1, 1, 6, 6, Scalar>(ampc::test::random_model(2, 1, 1, 0, radius, 6u),
                                                   window, 110u);
        check_unconstrained<4, 3, 2, 9, 1, Scalar>(ampc::test::random_model(4, 3, 2, 0, radius, 7u),
                                                   window, 120u);
      }
    }
  }
}

TEST_CASE("LinearMpc unconstrained: pendulum sizes (P = 70, M = 10), paper tuning") {
  const auto sys = ampc::test::pendulum_model();
  const DenseModel model{sys.A, sys.B, sys.C, sys.D, Eigen::MatrixXd::Zero(4, 0)};
  using Mpc = ampc::LinearMpc<4, 2, 2, 70, 10>;
  const auto mpc = std::make_unique<Mpc>();
  Mpc::Tuning tuning;
  tuning.Q = 10 * ampc::Matrix<2, 2>::Identity();
  tuning.R = 80 * ampc::Matrix<2, 2>::Identity();
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const Eigen::VectorXd x = ampc::test::random_vector(4, 0.05, 3u);
  const Eigen::VectorXd u = ampc::test::random_vector(2, 0.1, 4u);
  const Eigen::VectorXd y_ref = ampc::constant_reference<70>(ampc::Vector<2>(0.3, -0.2));
  const auto& r = mpc->step(x, y_ref, u);
  REQUIRE(r.status == MpcStatus::Success);
  const Eigen::VectorXd du_ls = ampc::test::batch_least_squares(
      model, tuning.Q, tuning.R, x, u, Eigen::VectorXd::Zero(0), y_ref, 70, 10, 0);
  CHECK(relative_error(r.delta_u, du_ls) <= 1e-9);
}

TEST_CASE_TEMPLATE("LinearMpc: limits on u and Δu hold along a closed loop", Scalar, double,
                   float) {
  using Mpc = ampc::LinearMpc<3, 2, 2, 12, 4, Scalar>;  // shared with the tests above
  const DenseModel model = ampc::test::random_model(3, 2, 2, 0, 0.95, 8u);
  const auto sys = ampc::test::to_fixed<3, 2, 2, Scalar>(model);
  const auto mpc = std::make_unique<Mpc>();
  typename Mpc::Tuning tuning;
  tuning.R = Scalar(0.01) * ampc::Matrix<2, 2, Scalar>::Identity();  // aggressive: limits bind
  tuning.input_limits.u_min << Scalar(-0.4), Scalar(-1.0);
  tuning.input_limits.u_max << Scalar(0.5), Scalar(0.3);
  tuning.input_limits.du_min << Scalar(-0.05), Scalar(-0.1);
  tuning.input_limits.du_max << Scalar(0.08), Scalar(0.1);
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const auto& lim = tuning.input_limits;
  const Scalar tol = std::is_same_v<Scalar, float> ? Scalar(1e-5) : Scalar(1e-9);
  ampc::Vector<3, Scalar> x = ampc::Vector<3, Scalar>::Zero();
  ampc::Vector<2, Scalar> u = ampc::Vector<2, Scalar>::Zero();
  int u_active = 0;
  int du_active = 0;
  for (int k = 0; k < 120; ++k) {
    // Set-points that the limits make unreachable, switching sign every 40 samples.
    const ampc::Vector<2, Scalar> target = (k / 40) % 2 == 0
                                               ? ampc::Vector<2, Scalar>(Scalar(5), Scalar(-5))
                                               : ampc::Vector<2, Scalar>(Scalar(-5), Scalar(5));
    const auto& r = mpc->step(x, ampc::constant_reference<12>(target), u);
    REQUIRE(r.status == MpcStatus::Success);
    const ampc::Vector<2, Scalar> du = r.u - u;
    CHECK(((r.u - lim.u_min).array() >= Scalar(0)).all());
    CHECK(((lim.u_max - r.u).array() >= Scalar(0)).all());
    CHECK(((du - lim.du_min).array() >= -tol).all());
    CHECK(((lim.du_max - du).array() >= -tol).all());
    // The whole planned sequence respects the limits, too.
    ampc::Vector<2, Scalar> planned = u;
    for (int m = 0; m < 4; ++m) {
      const ampc::Vector<2, Scalar> move = r.delta_u.template segment<2>(2 * m);
      planned += move;
      CHECK(((move - lim.du_min).array() >= -tol).all());
      CHECK(((lim.du_max - move).array() >= -tol).all());
      CHECK(((planned - lim.u_min).array() >= -tol).all());
      CHECK(((lim.u_max - planned).array() >= -tol).all());
    }
    u_active += static_cast<int>(((r.u - lim.u_min).array().abs() < tol).count() +
                                 ((r.u - lim.u_max).array().abs() < tol).count());
    du_active += static_cast<int>(((du - lim.du_min).array().abs() < tol).count() +
                                  ((du - lim.du_max).array().abs() < tol).count());
    x = sys.A * x + sys.B * r.u;
    u = r.u;
  }
  CHECK(u_active > 20);  // both kinds of limits were actually binding
  CHECK(du_active > 10);
}

TEST_CASE("LinearMpc: failure policy gives the clipped previous input, never NaN") {
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3>;
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, double>(ampc::test::random_model(3, 2, 2, 0, 0.9, 9u));
  const auto mpc = std::make_unique<Mpc>();
  const Mpc::OutputSequence y_ref = Mpc::OutputSequence::Ones();
  const Mpc::StateVector x = Mpc::StateVector::Constant(0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN();

  // Not configured: the previous input (no limits known yet).
  const auto& r0 = mpc->step(x, y_ref, Mpc::InputVector(0.2, -0.3));
  CHECK(r0.status == MpcStatus::NotConfigured);
  CHECK(r0.u == Mpc::InputVector(0.2, -0.3));
  CHECK(r0.predicted_outputs.isZero());

  Mpc::Tuning tuning;
  tuning.input_limits.u_min << -1, -1;
  tuning.input_limits.u_max << 1, 1;
  tuning.input_limits.du_min << -0.1, -0.1;
  tuning.input_limits.du_max << 0.1, 0.1;
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);

  // NaN state: previous input, finite prediction fields.
  Mpc::StateVector bad_x = x;
  bad_x(1) = nan;
  const auto& r1 = mpc->step(bad_x, y_ref, Mpc::InputVector(0.5, 0.2));
  CHECK(r1.status == MpcStatus::NonFiniteInput);
  CHECK(r1.qp_status == ampc::QpStatus::NotConfigured);
  CHECK(r1.u == Mpc::InputVector(0.5, 0.2));
  CHECK(r1.delta_u.isZero());
  CHECK(r1.predicted_outputs.isZero());

  // NaN in the reference: the prediction of holding the input is still reported.
  Mpc::OutputSequence bad_ref = y_ref;
  bad_ref(7) = nan;
  const auto& r2 = mpc->step(x, bad_ref, Mpc::InputVector(0.5, 0.2));
  CHECK(r2.status == MpcStatus::NonFiniteInput);
  Mpc::OutputSequence hold;
  mpc->prediction().free_response(x, Mpc::InputVector(0.5, 0.2), ampc::Vector<0>(), hold);
  CHECK((r2.predicted_outputs - hold).norm() <= 1e-12);

  // NaN in u_prev: that component is replaced by the last output (0.5, 0.2 above).
  const auto& r3 = mpc->step(x, y_ref, Mpc::InputVector(nan, -0.4));
  CHECK(r3.status == MpcStatus::NonFiniteInput);
  CHECK(r3.u == Mpc::InputVector(0.5, -0.4));

  // Previous input far outside the box: the QP is infeasible (the box is out of reach within
  // the control horizon); the safe input moves one admissible step towards the box.
  const auto& r4 = mpc->step(x, y_ref, Mpc::InputVector(3.0, -0.95));
  CHECK(r4.status == MpcStatus::SolverFailed);
  CHECK(r4.qp_status == ampc::QpStatus::Infeasible);
  CHECK(r4.u(0) == doctest::Approx(2.9));
  CHECK(r4.u(1) == doctest::Approx(-0.95));
  CHECK(r4.delta_u(0) == doctest::Approx(-0.1));
  CHECK(r4.predicted_outputs.allFinite());
  CHECK(!r4.predicted_outputs.isZero());

  // Back to normal afterwards.
  const auto& r5 = mpc->step(x, y_ref, Mpc::InputVector(0.0, 0.0));
  CHECK(r5.status == MpcStatus::Success);
  CHECK(static_cast<bool>(r5));
}

TEST_CASE(
    "LinearMpc: a box that one move misses by round-off is infeasible, never a violated move") {
  // Fuzzing (issue 23): u_{k-1} = 3.5e30 far outside the box, du_min reaching it but for 2.3e15
  // (a few ulps of u_{k-1}); the QP's relative tolerance accepted it and u landed in the box
  // beyond one move. The box and the move interval do not meet: the safe input.
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3>;
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, double>(ampc::test::random_model(3, 2, 2, 0, 0.9, 9u));
  const auto mpc = std::make_unique<Mpc>();
  Mpc::Tuning tuning;
  tuning.input_limits.u_min << -0.32745098039215692, -1;
  tuning.input_limits.u_max << 1.1549019607843136, 1;
  tuning.input_limits.du_min << -3.5295369713083944e30, -0.1;
  tuning.input_limits.du_max << 0.19882352941176468, 0.1;
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const Mpc::InputVector u_prev(3.5295369713083967e30, 0.0);
  const auto& r = mpc->step(Mpc::StateVector::Constant(0.1), Mpc::OutputSequence::Ones(), u_prev);
  CHECK(r.status == MpcStatus::SolverFailed);
  CHECK(r.qp_status == ampc::QpStatus::Infeasible);
  CHECK(r.u.allFinite());
  // One admissible move towards the box: u_{k-1} + du_min, 2.3e15 above u_max.
  CHECK(r.u(0) == u_prev(0) + tuning.input_limits.du_min(0));
  CHECK(r.u(0) > tuning.input_limits.u_max(0));
  CHECK(std::abs(r.u(1)) <= 0.1);
}

TEST_CASE("LinearMpc: a pinned input (u_min = u_max) and tiny data are solved, denormals refused") {
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3>;
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, double>(ampc::test::random_model(3, 2, 2, 0, 0.9, 11u));
  const auto mpc = std::make_unique<Mpc>();
  Mpc::Tuning tuning;
  tuning.input_limits.u_min << 0.25, -1;  // u₁ pinned at 0.25: an equality in every step
  tuning.input_limits.u_max << 0.25, 1;
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const Mpc::OutputSequence y_ref = Mpc::OutputSequence::Ones();
  Mpc::InputVector u = Mpc::InputVector::Zero();
  Mpc::StateVector x = Mpc::StateVector::Constant(0.1);
  for (int k = 0; k < 20; ++k) {
    CAPTURE(k);
    const auto& r = mpc->step(x, y_ref, u);
    REQUIRE(r.status == MpcStatus::Success);
    // From u₁ = 0 the first move reaches the pinned value (no Δu limit), then it stays.
    CHECK(r.u(0) == doctest::Approx(0.25).epsilon(1e-12));
    CHECK(std::abs(r.u(1)) <= 1.0 + 1e-12);
    u = r.u;
    x = sys.next_state(x, u);
  }

  // Tiny states, reference and previous input inside the numeric domain are ordinary numbers: a
  // finite, solved step whose input is as tiny as the data (the problem is linear in them).
  // Denormals and values below the domain are refused (InvalidInput, the safe input).
  tuning.input_limits = {};
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  for (const double tiny : {1e-100, 1e-150, ampc::NumericDomain<double>::min_magnitude}) {
    CAPTURE(tiny);
    const auto& r = mpc->step(Mpc::StateVector::Constant(tiny), Mpc::OutputSequence::Constant(tiny),
                              Mpc::InputVector::Constant(tiny));
    CHECK(r.status == MpcStatus::Success);
    CHECK(r.u.allFinite());
    CHECK(r.u.cwiseAbs().maxCoeff() <= 1e6 * tiny);
  }
  for (const double tiny : {4.9e-324, 1e-310, std::nextafter(2.2250738585072014e-308, 0.0)}) {
    CAPTURE(tiny);
    const auto& r = mpc->step(Mpc::StateVector::Constant(tiny), Mpc::OutputSequence::Constant(tiny),
                              Mpc::InputVector::Constant(tiny));
    CHECK(r.status == MpcStatus::InvalidInput);
    CHECK(r.u == Mpc::InputVector::Constant(tiny));  // the safe input: no limits, held
  }
}

TEST_CASE("LinearMpc: an iteration limit too small for the active set is reported") {
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3>;
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, double>(ampc::test::random_model(3, 2, 2, 0, 0.9, 10u));
  ampc::QpSettings<double> settings;
  settings.max_iterations = 1;
  const auto mpc = std::make_unique<Mpc>(settings);
  Mpc::Tuning tuning;
  tuning.R = 1e-3 * ampc::Matrix<2, 2>::Identity();
  tuning.input_limits.du_min << -0.01, -0.01;
  tuning.input_limits.du_max << 0.01, 0.01;
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const auto& r =
      mpc->step(Mpc::StateVector::Zero(), ampc::constant_reference<10>(ampc::Vector<2>(3, -3)),
                Mpc::InputVector(0.1, 0.2));
  CHECK(r.status == MpcStatus::SolverFailed);
  CHECK(r.qp_status == ampc::QpStatus::MaxIterations);
  CHECK(r.iterations == 1);
  CHECK(r.u == Mpc::InputVector(0.1, 0.2));
}

TEST_CASE("LinearMpc: configure rejects bad weights, limits and models") {
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3>;
  using SoftMpc = ampc::LinearMpc<3, 2, 2, 10, 3, double, 4>;
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, double>(ampc::test::random_model(3, 2, 2, 0, 0.9, 11u));
  const auto mpc = std::make_unique<Mpc>();
  const auto soft = std::make_unique<SoftMpc>();
  Mpc::Tuning good;
  REQUIRE(mpc->configure(sys, good) == MpcStatus::Success);
  CHECK(mpc->is_configured());

  auto t = good;
  t.R(0, 1) = 0.5;  // asymmetric
  CHECK(mpc->configure(sys, t) == MpcStatus::InvalidWeights);
  CHECK(!mpc->is_configured());
  t = good;
  t.R << 1, 0, 0, 0;  // only semidefinite
  CHECK(mpc->configure(sys, t) == MpcStatus::InvalidWeights);
  t = good;
  t.Q << 1, 0, 0, -1;  // indefinite
  CHECK(mpc->configure(sys, t) == MpcStatus::InvalidWeights);
  t = good;
  t.Q << 0, 0, 0, 0;  // zero Q is allowed (PSD)
  CHECK(mpc->configure(sys, t) == MpcStatus::Success);
  t = good;
  t.input_limits.u_min(0) = 2;
  t.input_limits.u_max(0) = 1;
  CHECK(mpc->configure(sys, t) == MpcStatus::InvalidLimits);
  t = good;
  t.input_limits.du_min(1) = 0.1;  // Δu = 0 excluded
  CHECK(mpc->configure(sys, t) == MpcStatus::InvalidLimits);
  t = good;
  t.input_limits.u_max(1) = std::numeric_limits<double>::quiet_NaN();
  CHECK(mpc->configure(sys, t) == MpcStatus::InvalidLimits);
  // Output limits exist only in the tuning of a controller with Pc > 0 (SoftLimitedMpcTuning;
  // `good.output_limits` would not compile).
  static_assert(std::is_same_v<SoftMpc::Tuning, ampc::SoftLimitedMpcTuning<2, 2>>);
  static_assert(std::is_same_v<Mpc::Tuning, ampc::MpcTuning<2, 2>>);
  SoftMpc::Tuning s;
  s.output_limits.y_max(0) = 1;
  CHECK(soft->configure(sys, s) == MpcStatus::Success);
  s.output_limits.quadratic_penalty = 0;
  CHECK(soft->configure(sys, s) == MpcStatus::InvalidLimits);

  auto bad_model = sys;
  bad_model.C(1, 1) = std::numeric_limits<double>::infinity();
  CHECK(mpc->configure(bad_model, good) == MpcStatus::InvalidModel);
  CHECK(!mpc->is_configured());
  CHECK(mpc->step(Mpc::StateVector::Zero(), Mpc::OutputSequence::Zero(), Mpc::InputVector::Zero())
            .status == MpcStatus::NotConfigured);
}

TEST_CASE("MpcStatus and OutputWindow names") {
  CHECK(std::string(ampc::to_string(MpcStatus::Success)) == "Success");
  CHECK(std::string(ampc::to_string(MpcStatus::SolverFailed)) == "SolverFailed");
  CHECK(std::string(ampc::to_string(MpcStatus::NonFiniteInput)) == "NonFiniteInput");
  CHECK(std::string(ampc::to_string(MpcStatus::InvalidModel)) == "InvalidModel");
  CHECK(std::string(ampc::to_string(MpcStatus::InvalidWeights)) == "InvalidWeights");
  CHECK(std::string(ampc::to_string(MpcStatus::InvalidLimits)) == "InvalidLimits");
  CHECK(std::string(ampc::to_string(MpcStatus::NotConfigured)) == "NotConfigured");
  CHECK(std::string(ampc::to_string(MpcStatus::InvalidInput)) == "InvalidInput");
  CHECK(std::string(ampc::to_string(OutputWindow::NextStep)) == "NextStep");
}

TEST_CASE("LinearMpc: step(x, Y_d) continues from the controller's own last input") {
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3>;
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, double>(ampc::test::random_model(3, 2, 2, 0, 0.9, 11u));
  Mpc::Tuning tuning;
  tuning.input_limits.u_min = ampc::Vector<2>::Constant(-0.4);
  tuning.input_limits.u_max = ampc::Vector<2>::Constant(0.4);
  tuning.input_limits.du_min = ampc::Vector<2>::Constant(-0.1);
  tuning.input_limits.du_max = ampc::Vector<2>::Constant(0.1);
  const auto own = std::make_unique<Mpc>();
  const auto applied = std::make_unique<Mpc>();
  REQUIRE(own->configure(sys, tuning) == MpcStatus::Success);
  REQUIRE(applied->configure(sys, tuning) == MpcStatus::Success);
  CHECK(own->last_input() == ampc::Vector<2>::Zero());  // the safe input of the limits
  const Mpc::OutputSequence reference = Mpc::constant_reference(ampc::Vector<2>(1.0, -0.5));
  CHECK(reference == ampc::constant_reference<10>(ampc::Vector<2>(1.0, -0.5)));
  ampc::Vector<3> x = ampc::Vector<3>::Zero();
  ampc::Vector<2> u = ampc::Vector<2>::Zero();
  for (int k = 0; k < 30; ++k) {
    const auto& a = own->step(x, reference);
    const auto& b = applied->step(x, reference, u);
    REQUIRE(a.status == MpcStatus::Success);
    CHECK(a.u == b.u);  // bit-identical: the same u_{k-1}
    CHECK(own->last_input() == a.u);
    u = b.u;
    x = sys.A * x + sys.B * u;
  }
  // An input that was applied instead (a supervisor halved it) becomes the starting point.
  const ampc::Vector<2> overridden = 0.5 * own->last_input();
  const auto& next = own->step(x, reference, overridden);
  CHECK(own->last_input() == next.u);
  CHECK(((next.u - overridden).array().abs() <= 0.1 + 1e-12).all());  // one move from it
}

// The numeric domain (docs/robustness.md): just inside it the step holds its limits, just outside
// configure refuses (not configured) and step gives InvalidInput with the safe input, the QP's
// warm start untouched.
TEST_CASE_TEMPLATE("LinearMpc: the edges of the numeric domain", Scalar, double, float) {
  using Mpc = ampc::LinearMpc<3, 2, 2, 10, 3, Scalar, 2>;
  using Domain = ampc::NumericDomain<Scalar>;
  const Scalar inf = ampc::infinity<Scalar>;
  const Scalar above = std::nextafter(Domain::max_magnitude, inf);
  const Scalar below = std::nextafter(Domain::min_magnitude, Scalar(0));
  const auto sys =
      ampc::test::to_fixed<3, 2, 2, Scalar>(ampc::test::random_model(3, 2, 2, 0, 0.9, 9u));
  const auto mpc = std::make_unique<Mpc>();
  typename Mpc::Tuning tuning;
  tuning.input_limits.u_min << -1, -Domain::max_magnitude;  // an edge as a limit
  tuning.input_limits.u_max << 1, inf;                      // ±∞: no limit
  tuning.input_limits.du_min << -Scalar(0.1), -Domain::min_magnitude;
  tuning.input_limits.du_max << Scalar(0.1), Scalar(0.1);
  tuning.output_limits.y_max << Scalar(2), inf;
  auto tiny_model = sys;
  tiny_model.B(2, 1) = Domain::min_magnitude;
  REQUIRE(mpc->configure(tiny_model, tuning) == MpcStatus::Success);
  const auto y_ref = Mpc::constant_reference(ampc::Vector<2, Scalar>(Scalar(0.5), Scalar(-0.5)));
  typename Mpc::StateVector x = Mpc::StateVector::Constant(Scalar(0.1));
  x(1) = Domain::min_magnitude;
  const typename Mpc::InputVector u_prev(Scalar(0.2), -Domain::min_magnitude);
  const auto& r = mpc->step(x, y_ref, u_prev);
  REQUIRE(r.status == MpcStatus::Success);
  const auto& l = tuning.input_limits;
  const Scalar tol = std::is_same_v<Scalar, float> ? Scalar(1e-5) : Scalar(1e-9);
  CHECK(((r.u.array() >= l.u_min.array() - tol) && (r.u.array() <= l.u_max.array() + tol)).all());
  const typename Mpc::InputVector du = r.u - u_prev;
  CHECK(((du.array() >= l.du_min.array() - tol) && (du.array() <= l.du_max.array() + tol)).all());
  const int working_set = mpc->qp_solver().working_set_size();
  const auto last = mpc->last_input();

  // Just outside, step: each argument in turn.
  const auto refused = [&](const typename Mpc::StateVector& xs,
                           const typename Mpc::OutputSequence& ys,
                           const typename Mpc::InputVector& us) {
    const auto& bad = mpc->step(xs, ys, us);
    CHECK(bad.status == MpcStatus::InvalidInput);
    CHECK(bad.u == tuning.input_limits.safe_input(us));
    CHECK(bad.u.allFinite());
    CHECK(mpc->qp_solver().working_set_size() == working_set);
    CHECK(mpc->is_configured());
  };
  typename Mpc::StateVector x_out = x;
  x_out(0) = above;
  refused(x_out, y_ref, last);
  typename Mpc::OutputSequence y_out = y_ref;
  y_out(5) = -below;
  refused(x, y_out, last);
  refused(x, y_ref, typename Mpc::InputVector(below, 0));
  // Nothing else changed: the next step from the same input is the same step, warm.
  const auto& again = mpc->step(x, y_ref, u_prev);
  REQUIRE(again.status == MpcStatus::Success);
  CHECK((again.u - r.u).cwiseAbs().maxCoeff() <= tol);

  // Just outside, configure: the model, the weights, the limits, the soft limits' penalties.
  const auto not_configured = [&](const auto& model, const auto& t) {
    CHECK(mpc->configure(model, t) == MpcStatus::InvalidInput);
    CHECK_FALSE(mpc->is_configured());
  };
  auto model = sys;
  model.A(1, 2) = above;
  not_configured(model, tuning);
  model = sys;
  model.C(0, 0) = below;
  not_configured(model, tuning);
  auto t = tuning;
  t.Q(1, 1) = above;
  not_configured(sys, t);
  t = tuning;
  t.R(0, 0) = below;
  not_configured(sys, t);
  t = tuning;
  t.input_limits.u_max(1) = above;
  not_configured(sys, t);
  t = tuning;
  t.input_limits.du_min(0) = -below;
  not_configured(sys, t);
  t = tuning;
  t.output_limits.y_min(1) = -above;
  not_configured(sys, t);
  t = tuning;
  t.output_limits.linear_penalty = below;
  not_configured(sys, t);
}

}  // namespace mpc_linear_mpc_test
