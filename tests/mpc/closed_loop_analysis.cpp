// Robust-stability analysis (closed_loop_analysis.hpp): the unconstrained gain against closed
// forms and batch least squares, the closed-loop matrix against simulations of the real
// controllers and Kalman filters, and a plant-model mismatch that destabilizes the loop.

#include <ampc/estimation/disturbance_model.hpp>
#include <ampc/estimation/kalman_filter.hpp>
#include <ampc/mpc/adaptive_mpc.hpp>
#include <ampc/mpc/closed_loop_analysis.hpp>
#include <ampc/mpc/linear_mpc.hpp>
#include <ampc/mpc/offset_free_mpc.hpp>

#include <ampc_test_support.hpp>
#include <docs_snippet.hpp>
#include "mpc_test_models.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace mpc_closed_loop_analysis_test {

// [closed-loop-example]
// Spectral radius of the unconstrained loop of a configured controller (LinearMpc,
// OffsetFreeMpc or AdaptiveMpc) and its Kalman filter in steady-state mode (after
// kf.use_steady_state_gain(); for OffsetFreeMpc the filter on augment_with_disturbance(sys, E))
// closed around `plant`, which may differ from their model. Below 1: stable as long as no
// limit is active.
template <typename Mpc, typename Filter, int Np, int Nu, int Ny>
double loop_radius(const Mpc& mpc, const Filter& kf,
                   const ampc::DiscreteStateSpace<Np, Nu, Ny>& plant) {
  // Δu_k = −Kx x̂ − Kd d̂ − Ku u_{k−1} + Kr Y_d: the first move of the unconstrained QP.
  const auto gain = ampc::unconstrained_gain(mpc);
  // z_{k+1} = Φ z_k with z_k = [x_p,k; kf.state() before its step at k; u_{k−1}].
  const auto loop = ampc::closed_loop_matrix(
      ampc::closed_loop_plant(plant),
      ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()), gain);
  return loop ? loop.spectral_radius : std::numeric_limits<double>::quiet_NaN();
}
// [closed-loop-example]

namespace {

using ampc::EstimationStatus;
using ampc::MpcStatus;
using ampc::OutputWindow;
using ampc::test::DenseModel;
using ampc::test::relative_error;

// ---------------------------------------------------------------------------------------------
// (a) Scalar plant x⁺ = a x + b u, y = c x, P = M = 1: gain and eigenvalues in closed form.

struct ScalarCase {
  double a = 1.2, b = 0.5, c = 1.0;  // unstable plant
  double q = 2.0, r = 0.1;           // MPC weights
  double qn = 0.1, rn = 1.0;         // Kalman filter noise covariances

  [[nodiscard]] ampc::DiscreteStateSpace<1, 1, 1> model() const {
    ampc::DiscreteStateSpace<1, 1, 1> sys;
    sys.A << a;
    sys.B << b;
    sys.C << c;
    sys.D << 0.0;
    return sys;
  }
  [[nodiscard]] ampc::MpcTuning<1, 1> tuning(OutputWindow window) const {
    ampc::MpcTuning<1, 1> t;
    t.Q << q;
    t.R << r;
    t.window = window;
    return t;
  }
  // J = q (c a x + c b (u + Δu) − y_d)² + r Δu²  ⇒  Δu = −(q c b (c a x + c b u − y_d)) / den.
  [[nodiscard]] double den() const { return q * c * c * b * b + r; }
  [[nodiscard]] double kx() const { return q * c * c * a * b / den(); }
  [[nodiscard]] double ku() const { return q * c * c * b * b / den(); }
  [[nodiscard]] double kr() const { return q * c * b / den(); }
  // Filter DARE p = a² p rn / (c² p + rn) + qn: c² p² + (rn (1 − a²) − qn c²) p − qn rn = 0.
  [[nodiscard]] double dare() const {
    const double h = rn * (1 - a * a) - qn * c * c;
    return (-h + std::sqrt(h * h + 4 * c * c * qn * rn)) / (2 * c * c);
  }
  [[nodiscard]] double kalman_gain() const { return dare() * c / (c * c * dare() + rn); }
};

std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd ev = m.eigenvalues();
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}

TEST_CASE("closed-loop analysis: scalar plant, gain and eigenvalues in closed form") {
  const ScalarCase sc;
  const auto sys = sc.model();

  // NextStep, P = 1: the cost weighs y_{k+1} only.
  const auto gain =
      ampc::unconstrained_gain<1, 1>(sys, ampc::Matrix<1, 0>(), sc.tuning(OutputWindow::NextStep));
  REQUIRE(gain.status == MpcStatus::Success);
  CHECK(gain.Kx(0, 0) == doctest::Approx(sc.kx()).epsilon(1e-13));
  CHECK(gain.Ku(0, 0) == doctest::Approx(sc.ku()).epsilon(1e-13));
  CHECK(gain.Kr(0, 0) == doctest::Approx(sc.kr()).epsilon(1e-13));
  CHECK(gain.constant_reference_gain()(0, 0) == doctest::Approx(sc.kr()).epsilon(1e-13));
  CHECK(gain.move(ampc::Vector<1>(0.3), ampc::Vector<0>(), ampc::Vector<1>(0.2),
                  ampc::Vector<1>(-0.1))(0) ==
        doctest::Approx(-sc.kx() * 0.3 - sc.ku() * -0.1 + sc.kr() * 0.2).epsilon(1e-13));

  // CurrentStep, P = 2: y_k = c x_k does not depend on Δu (D = 0), so the law is the same and
  // the reference of the first window block gets no weight.
  const auto current = ampc::unconstrained_gain<2, 1>(sys, ampc::Matrix<1, 0>(),
                                                      sc.tuning(OutputWindow::CurrentStep));
  REQUIRE(current.status == MpcStatus::Success);
  CHECK(current.Kx(0, 0) == doctest::Approx(sc.kx()).epsilon(1e-13));
  CHECK(current.Ku(0, 0) == doctest::Approx(sc.ku()).epsilon(1e-13));
  CHECK(current.Kr(0, 0) == 0.0);
  CHECK(current.Kr(0, 1) == doctest::Approx(sc.kr()).epsilon(1e-13));

  // CurrentStep, P = 1 with D = d0 ≠ 0: J = q (c x + d0 (u + Δu) − y_d)² + r Δu².
  auto with_d = sys;
  with_d.D << 0.7;
  const auto direct = ampc::unconstrained_gain<1, 1>(with_d, ampc::Matrix<1, 0>(),
                                                     sc.tuning(OutputWindow::CurrentStep));
  REQUIRE(direct.status == MpcStatus::Success);
  const double den_d = sc.q * 0.49 + sc.r;
  CHECK(direct.Kx(0, 0) == doctest::Approx(sc.q * 0.7 * sc.c / den_d).epsilon(1e-13));
  CHECK(direct.Ku(0, 0) == doctest::Approx(sc.q * 0.49 / den_d).epsilon(1e-13));
  CHECK(direct.Kr(0, 0) == doctest::Approx(sc.q * 0.7 / den_d).epsilon(1e-13));

  // Closed loop with the steady-state Kalman filter on the same model. In the coordinates
  // [x; e⁻; u_{k−1}] with the a-priori error e⁻ = x − a x̂_{k−1} − b u_{k−1} the loop is block
  // triangular: the state-feedback pair [[a − b Kx, b (1 − Ku)], [−Kx, 1 − Ku]], whose
  // characteristic polynomial is λ² − (1 − β)(a + 1) λ + a (1 − β) with β = Ku, and the
  // estimator eigenvalue a (1 − L c).
  ampc::KalmanFilter<1, 1, 1> kf;
  REQUIRE(kf.configure(sys, ampc::Matrix<1, 1>(sc.qn), ampc::Matrix<1, 1>(sc.rn)) ==
          EstimationStatus::Success);
  REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
  const double L = sc.kalman_gain();
  CHECK(kf.steady_state_gain()(0, 0) == doctest::Approx(L).epsilon(1e-12));
  const auto loop = ampc::closed_loop_matrix(
      ampc::closed_loop_plant(sys), ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()),
      gain);
  REQUIRE(loop.status == ampc::ClosedLoopStatus::Success);
  REQUIRE(loop.matrix.rows() == 3);
  CHECK(loop.plant_states == 1);
  CHECK(loop.estimator_states == 1);
  CHECK(loop.inputs == 1);

  const double beta = sc.ku();
  const double trace = (1 - beta) * (sc.a + 1);
  const double det = sc.a * (1 - beta);
  const std::complex<double> root = std::sqrt(std::complex<double>(trace * trace - 4 * det));
  std::vector<std::complex<double>> expected = {
      (trace - root) / 2.0, (trace + root) / 2.0, {sc.a * (1 - L * sc.c), 0.0}};
  std::sort(expected.begin(), expected.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  const auto actual = sorted_eigenvalues(loop.matrix);
  for (std::size_t i = 0; i < 3; ++i) CHECK(std::abs(actual[i] - expected[i]) <= 1e-12);
  // The values of this case: a complex pair of modulus √(a (1 − β)) = 0.447 and the
  // estimator pole 0.712, which sets the radius.
  const double expected_radius = std::max(std::sqrt(det), std::abs(sc.a * (1 - L * sc.c)));
  CHECK(trace * trace < 4 * det);
  CHECK(loop.spectral_radius == doctest::Approx(expected_radius).epsilon(1e-12));
  CHECK(loop.is_stable());
  MESSAGE("scalar case: Kx " << sc.kx() << ", Ku " << sc.ku() << ", Kr " << sc.kr() << ", L " << L
                             << ", |pair| " << std::sqrt(det) << ", estimator pole "
                             << sc.a * (1 - L * sc.c) << ", radius " << loop.spectral_radius);
}

// ---------------------------------------------------------------------------------------------
// (b) The closed-loop matrix reproduces simulations of the real controllers and filters.

constexpr int Nx = 3, Nu = 2, Ny = 2, Nd = 2, P = 10, M = 3;

ampc::MpcTuning<Nu, Ny> random_tuning(OutputWindow window, unsigned seed) {
  ampc::MpcTuning<Nu, Ny> tuning;
  tuning.Q = ampc::test::random_spd(Ny, 0.5, seed);
  tuning.R = ampc::test::random_spd(Nu, 0.1, seed + 1);
  tuning.window = window;
  return tuning;
}

/// z_k = [x_p; x̂_e; u_{k−1}] stacked.
Eigen::VectorXd stack(const Eigen::VectorXd& xp, const Eigen::VectorXd& xe,
                      const Eigen::VectorXd& u) {
  Eigen::VectorXd z(xp.size() + xe.size() + u.size());
  z << xp, xe, u;
  return z;
}

/// max_k ‖z_k − z̃_k‖∞ / max_k ‖z_k‖∞ for the simulated z and z̃_{k+1} = Φ z̃_k + G_r Y_d.
double trajectory_error(const std::vector<Eigen::VectorXd>& simulated, const Eigen::MatrixXd& phi,
                        const Eigen::MatrixXd& g_r, const Eigen::VectorXd& y_ref) {
  Eigen::VectorXd z = simulated.front();
  double error = 0.0;
  double scale = 0.0;
  for (const Eigen::VectorXd& zs : simulated) {
    error = std::max(error, (zs - z).cwiseAbs().maxCoeff());
    scale = std::max(scale, zs.cwiseAbs().maxCoeff());
    z = (phi * z + g_r * y_ref).eval();
  }
  return error / scale;
}

/// Runs measurement → kf.step(y, u_{k−1}) → controller → plant for @p steps samples from
/// (x_p0, the filter's current state, u_{−1}) and returns z_0 … z_steps. The plant is dense:
/// x_p⁺ = A x_p + B u_k, y_k = C x_p + D u_{k−1}.
template <typename Filter, typename Controller>
std::vector<Eigen::VectorXd> simulate_loop(const DenseModel& plant, const Eigen::VectorXd& xp0,
                                           const Eigen::VectorXd& u0, Filter& kf,
                                           const Controller& controller, int steps) {
  Eigen::VectorXd xp = xp0;
  typename Filter::InputVector u = u0;
  std::vector<Eigen::VectorXd> z;
  z.push_back(stack(xp, kf.state(), u));
  for (int k = 0; k < steps; ++k) {
    const typename Filter::OutputVector y = plant.C * xp + plant.D * u;
    REQUIRE(kf.step(y, u) == EstimationStatus::Success);
    const typename Filter::InputVector u_next = controller(kf.state(), u);
    xp = (plant.A * xp + plant.B * u_next).eval();
    u = u_next;
    z.push_back(stack(xp, kf.state(), u));
  }
  return z;
}

ampc::ClosedLoopPlant<double> dense_plant(const DenseModel& m) {
  return {m.A, m.B, m.C, m.D};
}

/// The gain's columns are the negated first moves of the unconstrained MPC for unit data,
/// computed independently by batch least squares on simulated outputs.
template <int Nd_, int M_>
void check_gain_against_least_squares(const ampc::UnconstrainedGain<Nx, Nu, Ny, Nd_, P>& gain,
                                      const DenseModel& model,
                                      const ampc::MpcTuning<Nu, Ny>& tuning) {
  const int s = tuning.window == OutputWindow::NextStep ? 1 : 0;
  const auto first_move = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                              const Eigen::VectorXd& d, const Eigen::VectorXd& y_ref) {
    return Eigen::VectorXd(
        ampc::test::batch_least_squares(model, tuning.Q, tuning.R, x, u, d, y_ref, P, M_, s)
            .head(Nu));
  };
  const Eigen::VectorXd zx = Eigen::VectorXd::Zero(Nx), zu = Eigen::VectorXd::Zero(Nu);
  const Eigen::VectorXd zd = Eigen::VectorXd::Zero(Nd_), zy = Eigen::VectorXd::Zero(Ny * P);
  Eigen::MatrixXd kx(Nu, Nx), ku(Nu, Nu), kd(Nu, Nd_), kr(Nu, Ny * P);
  for (int i = 0; i < Nx; ++i) kx.col(i) = -first_move(Eigen::VectorXd::Unit(Nx, i), zu, zd, zy);
  for (int i = 0; i < Nu; ++i) ku.col(i) = -first_move(zx, Eigen::VectorXd::Unit(Nu, i), zd, zy);
  for (int i = 0; i < Nd_; ++i) kd.col(i) = -first_move(zx, zu, Eigen::VectorXd::Unit(Nd_, i), zy);
  for (int i = 0; i < Ny * P; ++i) {
    kr.col(i) = first_move(zx, zu, zd, Eigen::VectorXd::Unit(Ny * P, i));
  }
  CHECK(relative_error(gain.Kx, kx) <= 1e-10);
  CHECK(relative_error(gain.Ku, ku) <= 1e-10);
  CHECK(relative_error(gain.Kr, kr) <= 1e-10);
  if constexpr (Nd_ > 0) CHECK(relative_error(gain.Kd, kd) <= 1e-10);
}

struct RandomLoop {
  DenseModel model = ampc::test::random_model(Nx, Nu, Ny, Nd, 0.95, 41u);
  DenseModel plant = model;  ///< the truth: A, B, D perturbed
  Eigen::VectorXd xp0 = ampc::test::random_vector(Nx, 1.0, 42u);
  Eigen::VectorXd xhat0 = ampc::test::random_vector(Nx, 0.5, 43u);
  Eigen::VectorXd u0 = ampc::test::random_vector(Nu, 0.5, 44u);
  ampc::Matrix<Nx, Nx> Qn = 1e-2 * ampc::Matrix<Nx, Nx>::Identity();
  ampc::Matrix<Ny, Ny> Rn = 1e-2 * ampc::Matrix<Ny, Ny>::Identity();

  RandomLoop() {
    model.E = model.B;  // input disturbance
    plant.A += 0.03 * ampc::test::random_model(Nx, Nu, Ny, 0, 1.0, 45u).A;
    plant.B *= 1.1;
    plant.D *= 0.9;
  }
  [[nodiscard]] ampc::DiscreteStateSpace<Nx, Nu, Ny> fixed_model() const {
    return ampc::test::to_fixed<Nx, Nu, Ny, double>(model);
  }
};

TEST_CASE("closed-loop analysis: LinearMpc + Kalman filter, matrix = simulation") {
  const RandomLoop rl;
  const auto sys = rl.fixed_model();
  for (const OutputWindow window : {OutputWindow::CurrentStep, OutputWindow::NextStep}) {
    const std::string window_name = ampc::to_string(window);
    CAPTURE(window_name);
    const auto tuning = random_tuning(window, 50u);
    const auto mpc = std::make_unique<ampc::LinearMpc<Nx, Nu, Ny, P, M>>();
    REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
    const auto gain = ampc::unconstrained_gain(*mpc);
    REQUIRE(gain.status == MpcStatus::Success);
    check_gain_against_least_squares<0, M>(
        gain, {rl.model.A, rl.model.B, rl.model.C, rl.model.D, Eigen::MatrixXd(Nx, 0)},
        mpc->tuning());

    ampc::KalmanFilter<Nx, Nu, Ny> kf;
    REQUIRE(kf.configure(sys, rl.Qn, rl.Rn) == EstimationStatus::Success);
    REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
    const auto loop = ampc::closed_loop_matrix(
        dense_plant(rl.plant), ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()),
        gain);
    REQUIRE(loop.status == ampc::ClosedLoopStatus::Success);
    CHECK(loop.matrix.rows() == Nx + Nx + Nu);
    CHECK(loop.is_stable());

    // Reference 0 and a constant set-point (through G_r).
    const ampc::Vector<Ny> set_point(0.4, -0.25);
    for (const ampc::Vector<Ny * P>& y_ref : {ampc::Vector<Ny * P>(ampc::Vector<Ny * P>::Zero()),
                                              ampc::constant_reference<P>(set_point)}) {
      REQUIRE(kf.reset(rl.xhat0, ampc::Matrix<Nx, Nx>::Identity()) == EstimationStatus::Success);
      mpc->reset_warm_start();
      const auto z = simulate_loop(
          rl.plant, rl.xp0, rl.u0, kf,
          [&](const ampc::Vector<Nx>& x, const ampc::Vector<Nu>& u) {
            const auto& r = mpc->step(x, y_ref, u);
            REQUIRE(r.status == MpcStatus::Success);
            REQUIRE(r.iterations == 0);
            return r.u;
          },
          50);
      const double error = trajectory_error(z, loop.matrix, loop.reference_input, y_ref);
      CHECK(error <= 1e-9);
      MESSAGE("LinearMpc + KF, " << window_name << ": radius " << loop.spectral_radius
                                 << ", trajectory error " << error);
    }
  }
}

TEST_CASE("closed-loop analysis: OffsetFreeMpc + augmented Kalman filter, matrix = simulation") {
  const RandomLoop rl;
  const auto sys = rl.fixed_model();
  const ampc::Matrix<Nx, Nd> E = sys.B;
  const auto tuning = random_tuning(OutputWindow::CurrentStep, 60u);
  const auto mpc = std::make_unique<ampc::OffsetFreeMpc<Nx, Nu, Ny, Nd, P, M>>();
  REQUIRE(mpc->configure(sys, E, tuning) == MpcStatus::Success);
  const auto gain = ampc::unconstrained_gain(*mpc);
  REQUIRE(gain.status == MpcStatus::Success);
  check_gain_against_least_squares<Nd, M>(gain, rl.model, mpc->tuning());

  ampc::KalmanFilter<Nx + Nd, Nu, Ny> kf;
  REQUIRE(kf.configure(ampc::augment_with_disturbance(sys, E),
                       ampc::augmented_covariance(
                           rl.Qn, ampc::Matrix<Nd, Nd>(1e-3 * ampc::Matrix<Nd, Nd>::Identity())),
                       rl.Rn) == EstimationStatus::Success);
  REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);

  // The plant carries a constant input disturbance w as two extra states (eigenvalue 1):
  // x⁺ = A_p x + B_p (u + w), w⁺ = w. The loop cannot move them, so the radius is 1.
  DenseModel plant = rl.plant;
  plant.A = Eigen::MatrixXd::Identity(Nx + Nu, Nx + Nu);
  plant.A.topLeftCorner(Nx, Nx) = rl.plant.A;
  plant.A.topRightCorner(Nx, Nu) = rl.plant.B;
  plant.B = Eigen::MatrixXd::Zero(Nx + Nu, Nu);
  plant.B.topRows(Nx) = rl.plant.B;
  plant.C = Eigen::MatrixXd::Zero(Ny, Nx + Nu);
  plant.C.leftCols(Nx) = rl.plant.C;
  Eigen::VectorXd xp0(Nx + Nu);
  xp0 << rl.xp0, 0.2, -0.1;

  const auto loop = ampc::closed_loop_matrix(
      dense_plant(plant), ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()), gain);
  REQUIRE(loop.status == ampc::ClosedLoopStatus::Success);
  CHECK(loop.matrix.rows() == (Nx + Nu) + (Nx + Nd) + Nu);
  CHECK(loop.plant_states == Nx + Nu);
  CHECK(loop.estimator_states == Nx + Nd);
  CHECK(loop.spectral_radius == doctest::Approx(1.0).epsilon(1e-9));
  // Without the disturbance states the rest of the loop is stable.
  const auto nominal = ampc::closed_loop_matrix(
      dense_plant(rl.plant), ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()), gain);
  REQUIRE(nominal.status == ampc::ClosedLoopStatus::Success);
  CHECK(nominal.spectral_radius < 1.0);

  Eigen::VectorXd xe0(Nx + Nd);
  xe0 << rl.xhat0, 0.05, 0.0;
  REQUIRE(kf.reset(xe0, ampc::Matrix<Nx + Nd, Nx + Nd>::Identity()) == EstimationStatus::Success);
  const ampc::Vector<Ny* P> y_ref = ampc::Vector<Ny * P>::Zero();
  const auto z = simulate_loop(
      plant, xp0, rl.u0, kf,
      [&](const ampc::Vector<Nx + Nd>& xe, const ampc::Vector<Nu>& u) {
        const ampc::Vector<Nx> x = xe.head<Nx>();
        const ampc::Vector<Nd> d = xe.tail<Nd>();
        const auto& r = mpc->step(x, d, y_ref, u);
        REQUIRE(r.status == MpcStatus::Success);
        return r.u;
      },
      400);
  const double error = trajectory_error(z, loop.matrix, loop.reference_input, y_ref);
  CHECK(error <= 1e-9);
  // Offset-free: the measured output goes to 0 despite w (the slowest other mode is
  // nominal.spectral_radius, 0.96 here: 0.96⁴⁰⁰ ≈ 1e-7).
  const auto output = [&](const Eigen::VectorXd& zk) {
    return Eigen::VectorXd(plant.C * zk.head(Nx + Nu) + plant.D * zk.tail(Nu));
  };
  const double y_first = output(z.front()).norm();
  const double y_last = output(z.back()).norm();
  CHECK(y_last <= 1e-6 * y_first);
  MESSAGE("OffsetFreeMpc + augmented KF: radius "
          << loop.spectral_radius << " (without w: " << nominal.spectral_radius
          << "), trajectory error " << error << ", |y_0| " << y_first << ", |y_400| " << y_last);
}

TEST_CASE("closed-loop analysis: AdaptiveMpc at a frozen θ = LinearMpc on A(θ), B(θ)") {
  const RandomLoop rl;
  const auto sys = rl.fixed_model();
  const auto tuning = random_tuning(OutputWindow::CurrentStep, 70u);
  auto frozen = sys;  // A(θ), B(θ) for some θ, scaled to a stable A (an adaptive MPC may
                      // refuse unstable models)
  frozen.A += 0.05 * ampc::test::random_model(Nx, Nu, Ny, 0, 1.0, 71u).A;
  frozen.A *= 0.9 / ampc::spectral_radius(Eigen::MatrixXd(frozen.A));
  frozen.B *= 0.8;

  const auto mpc = std::make_unique<ampc::AdaptiveMpc<Nx, Nu, Ny, P, M>>();
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const auto nominal_gain = ampc::unconstrained_gain(*mpc);  // θ = 0 after configure
  const auto gain = ampc::unconstrained_gain<P, M>(frozen, ampc::Matrix<Nx, 0>(), tuning);
  REQUIRE(gain.status == MpcStatus::Success);
  CHECK(relative_error(gain.Kx, nominal_gain.Kx) >= 1e-2);  // the model matters
  check_gain_against_least_squares<0, M>(
      gain, {frozen.A, frozen.B, frozen.C, frozen.D, Eigen::MatrixXd(Nx, 0)}, mpc->tuning());

  ampc::KalmanFilter<Nx, Nu, Ny> kf;
  REQUIRE(kf.configure(frozen, rl.Qn, rl.Rn) == EstimationStatus::Success);
  REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
  REQUIRE(kf.reset(rl.xhat0, ampc::Matrix<Nx, Nx>::Identity()) == EstimationStatus::Success);
  const auto loop = ampc::closed_loop_matrix(
      ampc::closed_loop_plant(frozen),
      ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain()), gain);
  REQUIRE(loop.status == ampc::ClosedLoopStatus::Success);
  const ampc::Vector<Ny* P> y_ref = ampc::Vector<Ny * P>::Zero();
  const DenseModel plant{frozen.A, frozen.B, frozen.C, frozen.D, Eigen::MatrixXd(Nx, 0)};
  const auto z = simulate_loop(
      plant, rl.xp0, rl.u0, kf,
      [&](const ampc::Vector<Nx>& x, const ampc::Vector<Nu>& u) {
        const auto& r = mpc->step(frozen.A, frozen.B, x, y_ref, u);
        REQUIRE(r.status == MpcStatus::Success);
        return r.u;
      },
      50);
  const double error = trajectory_error(z, loop.matrix, loop.reference_input, y_ref);
  CHECK(error <= 1e-9);
  // After a step at θ the controller's own prediction and H are those of A(θ), B(θ).
  const auto after = ampc::unconstrained_gain(*mpc);
  REQUIRE(after.status == MpcStatus::Success);
  CHECK(relative_error(after.Kx, gain.Kx) <= 1e-12);
  CHECK(relative_error(after.Kr, gain.Kr) <= 1e-12);
  MESSAGE("AdaptiveMpc at frozen θ: radius " << loop.spectral_radius << ", trajectory error "
                                             << error);
}

// ---------------------------------------------------------------------------------------------
// (c) Plant-model mismatch: a loop that is stable on its model becomes unstable.

TEST_CASE("closed-loop analysis: input-gain mismatch destabilizes an aggressive loop") {
  const RandomLoop rl;
  const auto sys = rl.fixed_model();
  ampc::MpcTuning<Nu, Ny> tuning;  // aggressive: Q = I, R = 1e-3 I
  tuning.R = 1e-3 * ampc::Matrix<Nu, Nu>::Identity();
  const auto mpc = std::make_unique<ampc::LinearMpc<Nx, Nu, Ny, P, M>>();
  REQUIRE(mpc->configure(sys, tuning) == MpcStatus::Success);
  const auto gain = ampc::unconstrained_gain(*mpc);
  REQUIRE(gain.status == MpcStatus::Success);
  ampc::KalmanFilter<Nx, Nu, Ny> kf;
  REQUIRE(kf.configure(sys, rl.Qn, rl.Rn) == EstimationStatus::Success);
  REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
  const auto estimator = ampc::closed_loop_estimator(kf.model(), kf.steady_state_gain());

  DenseModel matched = rl.model;
  matched.E = Eigen::MatrixXd(Nx, 0);
  DenseModel mismatched = matched;
  mismatched.B *= 3.0;  // the actuator is three times stronger than modelled
  const auto nominal_loop = ampc::closed_loop_matrix(dense_plant(matched), estimator, gain);
  const auto mismatched_loop = ampc::closed_loop_matrix(dense_plant(mismatched), estimator, gain);
  REQUIRE(nominal_loop.status == ampc::ClosedLoopStatus::Success);
  REQUIRE(mismatched_loop.status == ampc::ClosedLoopStatus::Success);
  CHECK(nominal_loop.spectral_radius < 1.0);
  CHECK(mismatched_loop.spectral_radius > 1.05);
  CHECK_FALSE(mismatched_loop.is_stable());
  // The docs example gives the same radius from the controller and the filter themselves.
  auto mismatched_plant = sys;
  mismatched_plant.B *= 3.0;
  CHECK(loop_radius(*mpc, kf, mismatched_plant) == mismatched_loop.spectral_radius);
  CHECK(loop_radius(*mpc, kf, sys) == nominal_loop.spectral_radius);

  // Simulate the real controller on both plants; the growth rate per sample of the simulated
  // state, (max_{k∈[80,100]} ‖z_k‖ / max_{k∈[40,60]} ‖z_k‖)^(1/40), is the spectral radius.
  const ampc::Vector<Ny* P> y_ref = ampc::Vector<Ny * P>::Zero();
  const auto run = [&](const DenseModel& plant) {
    REQUIRE(kf.reset(rl.xhat0, ampc::Matrix<Nx, Nx>::Identity()) == EstimationStatus::Success);
    mpc->reset_warm_start();
    return simulate_loop(
        plant, rl.xp0, rl.u0, kf,
        [&](const ampc::Vector<Nx>& x, const ampc::Vector<Nu>& u) {
          const auto& r = mpc->step(x, y_ref, u);
          REQUIRE(r.status == MpcStatus::Success);
          return r.u;
        },
        100);
  };
  const auto peak = [](const std::vector<Eigen::VectorXd>& z, int from, int to) {
    double m = 0.0;
    for (int k = from; k <= to; ++k) m = std::max(m, z[static_cast<std::size_t>(k)].norm());
    return m;
  };
  const auto z_nominal = run(matched);
  const auto z_mismatched = run(mismatched);
  const double rate_nominal =
      std::pow(peak(z_nominal, 80, 100) / peak(z_nominal, 40, 60), 1.0 / 40);
  const double rate_mismatched =
      std::pow(peak(z_mismatched, 80, 100) / peak(z_mismatched, 40, 60), 1.0 / 40);
  CHECK(z_mismatched.back().norm() >= 1e3 * z_mismatched.front().norm());
  CHECK(z_nominal.back().norm() <= 1e-3 * z_nominal.front().norm());
  CHECK(rate_mismatched == doctest::Approx(mismatched_loop.spectral_radius).epsilon(0.01));
  CHECK(rate_nominal < 1.0);
  CHECK(trajectory_error(z_mismatched, mismatched_loop.matrix, mismatched_loop.reference_input,
                         y_ref) <= 1e-9);
  MESSAGE("mismatch: radius nominal "
          << nominal_loop.spectral_radius << " (simulated rate " << rate_nominal << "), B x3 "
          << mismatched_loop.spectral_radius << " (simulated rate " << rate_mismatched
          << "), |z_100| / |z_0| " << z_mismatched.back().norm() / z_mismatched.front().norm());
}

// ---------------------------------------------------------------------------------------------
// Validation and the spectral radius itself.

TEST_CASE("closed-loop analysis: invalid input and spectral_radius") {
  const RandomLoop rl;
  const auto sys = rl.fixed_model();
  const auto unconfigured = std::make_unique<ampc::LinearMpc<Nx, Nu, Ny, P, M>>();
  const auto none = ampc::unconstrained_gain(*unconfigured);
  CHECK(none.status == MpcStatus::NotConfigured);
  CHECK_FALSE(static_cast<bool>(none));
  const ampc::Matrix<Nx, Ny> L = 0.1 * ampc::Matrix<Nx, Ny>::Ones();
  const auto estimator = ampc::closed_loop_estimator(sys, L);
  const auto plant = ampc::closed_loop_plant(sys);
  CHECK(ampc::closed_loop_matrix(plant, estimator, none).status ==
        ampc::ClosedLoopStatus::InvalidGain);

  auto bad_weights = random_tuning(OutputWindow::CurrentStep, 80u);
  bad_weights.R(0, 0) = -1.0;
  CHECK(ampc::unconstrained_gain<P, M>(sys, ampc::Matrix<Nx, 0>(), bad_weights).status ==
        MpcStatus::InvalidWeights);
  auto nan_model = sys;
  nan_model.A(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const auto tuning = random_tuning(OutputWindow::CurrentStep, 80u);
  CHECK(ampc::unconstrained_gain<P, M>(nan_model, ampc::Matrix<Nx, 0>(), tuning).status ==
        MpcStatus::InvalidModel);

  const auto gain = ampc::unconstrained_gain<P, M>(sys, ampc::Matrix<Nx, 0>(), tuning);
  REQUIRE(gain.status == MpcStatus::Success);
  CHECK(ampc::closed_loop_matrix(plant, estimator, gain).status == ampc::ClosedLoopStatus::Success);
  auto short_b = plant;
  short_b.B.conservativeResize(Nx - 1, Nu);
  CHECK(ampc::closed_loop_matrix(short_b, estimator, gain).status ==
        ampc::ClosedLoopStatus::DimensionMismatch);
  auto wrong_l = estimator;
  wrong_l.L = Eigen::MatrixXd::Zero(Nx + 1, Ny);  // an augmented filter for a plain MPC
  CHECK(ampc::closed_loop_matrix(plant, wrong_l, gain).status ==
        ampc::ClosedLoopStatus::DimensionMismatch);
  auto nan_plant = plant;
  nan_plant.C(0, 0) = std::numeric_limits<double>::infinity();
  const auto rejected = ampc::closed_loop_matrix(nan_plant, estimator, gain);
  CHECK(rejected.status == ampc::ClosedLoopStatus::NonFiniteInput);
  CHECK(std::isnan(rejected.spectral_radius));
  CHECK(std::string(ampc::to_string(rejected.status)) == "NonFiniteInput");

  // ρ of a scaled rotation block plus a real eigenvalue, in a random basis.
  Eigen::MatrixXd block = Eigen::MatrixXd::Zero(3, 3);
  block.topLeftCorner(2, 2) << 0.9 * std::cos(0.7), -0.9 * std::sin(0.7), 0.9 * std::sin(0.7),
      0.9 * std::cos(0.7);
  block(2, 2) = -0.6;
  // T = I + N with N strictly upper triangular (N³ = 0): T⁻¹ = I − N + N².
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(3, 3);
  N(0, 1) = 0.8;
  N(0, 2) = -1.5;
  N(1, 2) = 0.6;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(3, 3);
  const Eigen::MatrixXd similar = (I + N) * block * (I - N + N * N);
  CHECK(ampc::spectral_radius(similar) == doctest::Approx(0.9).epsilon(1e-12));
  CHECK(ampc::spectral_radius(Eigen::MatrixXd(0, 0)) == 0.0);
  CHECK(std::isnan(ampc::spectral_radius(Eigen::MatrixXd(2, 3))));
}

}  // namespace

TEST_CASE("docs/mpc.md: the robust-stability example matches this file") {
  const std::string here = __FILE__;
  const std::string root = here.substr(0, here.rfind("/tests/mpc/"));
  const std::string code =
      ampc::test::region(ampc::test::read_file(here), "// [closed-loop-example]");
  REQUIRE_FALSE(code.empty());
  const std::string docs = ampc::test::read_file(root + "/docs/mpc.md");
  REQUIRE_FALSE(docs.empty());
  CHECK(docs.find(code) != std::string::npos);
}

}  // namespace mpc_closed_loop_analysis_test
