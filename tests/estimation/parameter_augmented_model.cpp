#include "estimation_test_support.hpp"

#include <limits>
#include <random>

namespace estimation_parameter_augmented_model_test {

using ampc::EstimationStatus;

TEST_CASE("make_entrywise_parameter_model: any sizes, each θ on its entry; bad entries refused") {
  // Nx = 3, Nu = 1: θ₀ on A(2,0), θ₁ on A(1,2), θ₂ on B(2,0).
  ampc::DiscreteStateSpace<3, 1, 1> nominal;
  nominal.A << 1, 0.1, 0, 0, 1, 0.1, -0.2, -0.3, 0.9;
  nominal.B << 0, 0, 0.1;
  nominal.C << 1, 0, 0;
  using Target = ampc::ParameterEntry::Target;
  const std::array<ampc::ParameterEntry, 3> entries{
      {{Target::A, 2, 0}, {Target::A, 1, 2}, {Target::B, 2, 0}}};
  const auto built = ampc::make_entrywise_parameter_model(nominal, entries);
  REQUIRE(built.status == ampc::ModelStatus::Success);
  const ampc::Vector<3> theta(0.5, -0.25, 2.0);
  ampc::Matrix<3, 3> expected_a = nominal.A;
  expected_a(2, 0) += 0.5;
  expected_a(1, 2) += -0.25;
  ampc::Matrix<3, 1> expected_b = nominal.B;
  expected_b(2, 0) += 2.0;
  CHECK(built.value.A(theta) == expected_a);
  CHECK(built.value.B(theta) == expected_b);

  for (const ampc::ParameterEntry bad :
       {ampc::ParameterEntry{Target::A, 3, 0}, ampc::ParameterEntry{Target::A, 0, -1},
        ampc::ParameterEntry{Target::B, 0, 1}}) {
    auto wrong = entries;
    wrong[1] = bad;
    const auto refused = ampc::make_entrywise_parameter_model(nominal, wrong);
    CHECK(refused.status == ampc::ModelStatus::InvalidInput);
    CHECK_FALSE(static_cast<bool>(refused));
    CHECK(refused.value.A(theta) == nominal.A);  // no structure at all
  }
}

TEST_CASE_TEMPLATE("make_acceleration_parameter_model: the structure of eq. 10", Scalar, double,
                   float) {
  const auto nominal = ampc::test::oscillator_pair<Scalar>();
  const auto model = ampc::make_acceleration_parameter_model(nominal);
  using Model = std::decay_t<decltype(model)>;
  static_assert(Model::num_parameters == 6 && Model::num_augmented_states == 10);
  ampc::Vector<6, Scalar> theta;
  theta << Scalar(0.1), Scalar(0.2), Scalar(0.3), Scalar(0.4), Scalar(0.5), Scalar(0.6);
  // ΔA, ΔB written out as in eq. 10 (1-based (3,1)=θ₁, (4,2)=θ₂, (3,3)=θ₃, (4,4)=θ₄; B: θ₅, θ₆).
  ampc::Matrix<4, 4, Scalar> delta_a;
  delta_a << 0, 0, 0, 0,         //
      0, 0, 0, 0,                //
      theta(0), 0, theta(2), 0,  //
      0, theta(1), 0, theta(3);
  ampc::Matrix<4, 2, Scalar> delta_b;
  delta_b << 0, 0, 0, 0, theta(4), 0, 0, theta(5);
  const Scalar tol = ampc::test::tight_tolerance<Scalar>();
  CHECK((model.A(theta) - (nominal.A + delta_a)).norm() <= tol);
  CHECK((model.B(theta) - (nominal.B + delta_b)).norm() <= tol);
  CHECK(model.A(ampc::Vector<6, Scalar>::Zero()) == nominal.A);
  const auto at_theta = model.system(theta);
  CHECK(at_theta.A == model.A(theta));
  CHECK(at_theta.B == model.B(theta));
  CHECK(at_theta.C == nominal.C);
  CHECK(at_theta.D == nominal.D);
  CHECK(at_theta.dt == nominal.dt);
  CHECK(model.state_structure(2)(2, 2) == Scalar(1));
  CHECK(model.state_structure(2).sum() == Scalar(1));
  CHECK(model.input_structure(5)(3, 1) == Scalar(1));
  CHECK(model.input_structure(5).sum() == Scalar(1));
  CHECK(model.input_structure(0).isZero(0));

  // The extended-state map (Kronecker form) equals forming A(θ), B(θ) explicitly (eq. 11-12).
  const ampc::Vector<4, Scalar> x(Scalar(0.3), Scalar(-0.7), Scalar(1.1), Scalar(0.2));
  const ampc::Vector<2, Scalar> u(Scalar(-0.4), Scalar(0.9));
  const auto xe = Model::augment(x, theta);
  CHECK(Model::state(xe) == x);
  CHECK(Model::parameters(xe) == theta);
  const auto next = model.next_state(xe, u);
  CHECK((Model::state(next) - at_theta.next_state(x, u)).norm() <= tol);
  CHECK(Model::parameters(next) == theta);
  CHECK((model.output(xe, u) - nominal.output(x, u)).norm() <= tol);
  CHECK((model.process()(xe, u) - next).norm() == Scalar(0));
  CHECK((model.measurement()(xe, u) - model.output(xe, u)).norm() == Scalar(0));
  static_assert(ampc::ProcessFunction<decltype(model.process()), 10, 2, Scalar>);
  static_assert(ampc::MeasurementFunction<decltype(model.measurement()), 10, 2, 2, Scalar>);
}

TEST_CASE("ParameterAugmentedModel: general structure and bad input") {
  ampc::DiscreteStateSpace<2, 1, 1> nominal;
  nominal.A << 0.9, 0.1, 0, 0.8;
  nominal.B << 0, 1;
  nominal.C << 1, 0;
  ampc::ParameterAugmentedModel<2, 1, 1, 2> model(nominal);
  // θ₁ scales the whole A (a dense structure matrix), θ₂ enters both A and B.
  ampc::Matrix<2, 2> a2;
  a2 << 0, 1, 1, 0;
  CHECK(model.set_structure(0, nominal.A, ampc::Matrix<2, 1>::Zero()));
  CHECK(model.set_structure(1, a2, ampc::Matrix<2, 1>(1, 0)));
  CHECK_FALSE(model.set_structure(2, a2, ampc::Matrix<2, 1>::Zero()));
  CHECK_FALSE(model.set_structure(-1, a2, ampc::Matrix<2, 1>::Zero()));
  CHECK_FALSE(model.set_structure(1, ampc::Matrix<2, 2>::Constant(std::nan("")),
                                  ampc::Matrix<2, 1>::Zero()));
  CHECK(model.state_structure(1) == a2);  // unchanged by the failed call
  const ampc::Vector<2> theta(0.5, -0.2);
  CHECK((model.A(theta) - (1.5 * nominal.A - 0.2 * a2)).norm() <= 1e-15);
  CHECK((model.B(theta) - ampc::Matrix<2, 1>(-0.2, 1.0)).norm() <= 1e-15);
  auto other = nominal;
  other.C << 0, 2;
  model.set_nominal(other);
  CHECK(model.nominal().C == other.C);
  CHECK(model.state_structure(0) == nominal.A);
}

TEST_CASE("UKF on the parameter-augmented model converges to the true parameters") {
  // Truth: the test plant with θ ≠ 0 in the eq. 10 structure; the filter starts from the nominal
  // model (θ̂ = 0) and sees only the two position outputs.
  const auto nominal = ampc::test::oscillator_pair();
  const auto model = ampc::make_acceleration_parameter_model(nominal);
  ampc::Vector<6> theta_true;
  theta_true << -0.04, -0.06, 0.03, -0.02, 0.05, -0.08;
  const auto plant = model.system(theta_true);

  auto ukf = ampc::make_unscented_kalman_filter<10, 2, 2>(model.process(), model.measurement());
  const ampc::Matrix<4, 4> qx = 1e-10 * ampc::Matrix<4, 4>::Identity();
  const ampc::Matrix<6, 6> qtheta = 1e-10 * ampc::Matrix<6, 6>::Identity();
  const ampc::Matrix<2, 2> r = 1e-8 * ampc::Matrix<2, 2>::Identity();
  REQUIRE(ukf.configure(ampc::augmented_covariance(qx, qtheta), r) == EstimationStatus::Success);
  ampc::Matrix<10, 10> p0 = ampc::Matrix<10, 10>::Identity();
  p0.bottomRightCorner<6, 6>() *= 0.01;
  REQUIRE(ukf.reset(ampc::Vector<10>::Zero(), p0) == EstimationStatus::Success);

  std::mt19937_64 rng(42);
  ampc::test::GaussianSampler<2> v(r);
  std::uniform_real_distribution<double> input(-1.0, 1.0);  // persistent excitation
  ampc::Vector<4> x = ampc::Vector<4>::Zero();
  for (int k = 0; k < 1500; ++k) {
    const ampc::Vector<2> u(input(rng), input(rng));
    const ampc::Vector<2> y = plant.output(x, u) + v(rng);
    REQUIRE(ampc::succeeded(ukf.update(y, u)));
    x = plant.next_state(x, u);
    REQUIRE(ampc::succeeded(ukf.predict(u)));
  }
  const ampc::Vector<6> theta_hat = decltype(model)::parameters(ukf.state());
  for (int i = 0; i < 6; ++i) {
    CAPTURE(i);
    CHECK(std::abs(theta_hat(i) - theta_true(i)) <= 0.05 * std::abs(theta_true(i)));
  }
  // The random inputs drive the oscillators to |x| ≈ 3e3: the state error is relative.
  CHECK((decltype(model)::state(ukf.state()) - x).norm() <= 1e-5 * x.norm());
}

TEST_CASE("ParameterAugmentedModel: leakage decays θ; without excitation its variance settles") {
  const auto nominal = ampc::test::oscillator_pair();
  auto model = ampc::make_acceleration_parameter_model(nominal);
  using Model = decltype(model);
  CHECK(model.parameter_leakage() == 0.0);
  for (const double bad :
       {-1e-3, 1.0, 2.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    CAPTURE(bad);
    CHECK_FALSE(model.set_parameter_leakage(bad));
  }
  CHECK(model.parameter_leakage() == 0.0);  // unchanged by the failed calls
  const double sigma = 0.01;
  REQUIRE(model.set_parameter_leakage(sigma));
  ampc::Vector<6> theta;
  theta << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  const ampc::Vector<4> x(0.3, -0.7, 1.1, 0.2);
  const ampc::Vector<2> u(-0.4, 0.9);
  const auto next = model.next_state(Model::augment(x, theta), u);
  CHECK((Model::parameters(next) - (1 - sigma) * theta).norm() <= 1e-15);
  // The state part still uses θ_k, not the decayed value (eq. 11's order).
  CHECK((Model::state(next) - model.system(theta).next_state(x, u)).norm() <= 1e-14);

  // At x = 0, u = 0 the outputs carry no information about θ: its covariance follows
  // P ← (1 − σ)² P + q exactly and settles at q / (1 − (1 − σ)²), the closed form.
  auto ukf = ampc::make_unscented_kalman_filter<10, 2, 2>(model.process(), model.measurement());
  const double q = 1e-6;
  REQUIRE(ukf.configure(
              ampc::augmented_covariance(ampc::Matrix<4, 4>(1e-8 * ampc::Matrix<4, 4>::Identity()),
                                         ampc::Matrix<6, 6>(q * ampc::Matrix<6, 6>::Identity())),
              1e-6 * ampc::Matrix<2, 2>::Identity()) == EstimationStatus::Success);
  REQUIRE(ukf.reset(ampc::Vector<10>::Zero(), ampc::Matrix<10, 10>::Identity() * 1e-4) ==
          EstimationStatus::Success);
  double expected = 1e-4;
  for (int k = 0; k < 2000; ++k) {
    REQUIRE(ampc::succeeded(ukf.step(ampc::Vector<2>::Zero(), ampc::Vector<2>::Zero())));
    expected = (1 - sigma) * (1 - sigma) * expected + q;
  }
  const double stationary = q / (1 - (1 - sigma) * (1 - sigma));
  CHECK(std::abs(expected - stationary) <= 1e-9 * stationary);  // 2000 samples: settled
  for (int i = 4; i < 10; ++i) {
    CAPTURE(i);
    CHECK(ukf.covariance()(i, i) == doctest::Approx(stationary).epsilon(1e-6));
  }
  CHECK(Model::parameters(ukf.state()).norm() <= 1e-30);  // zero up to the sigma points' round-off
}

TEST_CASE("with_disturbance: the joint model [x; d; θ] of eq. 8–17") {
  ampc::DiscreteStateSpace<2, 1, 1> nominal;
  nominal.A << 0.9, 0.1, -0.2, 0.8;
  nominal.B << 0.5, 1.0;
  nominal.C << 1.0, 0.3;
  nominal.D << 0.2;
  nominal.dt = 0.05;
  ampc::ParameterAugmentedModel<2, 1, 1, 2> model(nominal);
  ampc::Matrix<2, 2> a1, a2;
  a1 << 0.0, 0.0, 1.0, 0.0;
  a2 << 0.3, -0.1, 0.2, 0.4;
  REQUIRE(model.set_structure(0, a1, ampc::Matrix<2, 1>(0.0, 1.0)));
  REQUIRE(model.set_structure(1, a2, ampc::Matrix<2, 1>(-0.5, 0.25)));
  REQUIRE(model.set_parameter_leakage(0.01));
  const ampc::Matrix<2, 1> E(0.3, -0.2);
  const auto joint = ampc::with_disturbance(model, E);
  using Joint = std::decay_t<decltype(joint)>;
  static_assert(Joint::num_states == 3 && Joint::num_parameters == 2 &&
                Joint::num_augmented_states == 5);

  const ampc::Vector<2> x(0.7, -1.1);
  const double d = 0.4;
  const ampc::Vector<2> theta(0.05, -0.3);
  const ampc::Vector<1> u(0.6);
  ampc::Vector<5> xe;
  xe << x, d, theta;
  // By hand: A(θ) = A + θ₁A₁ + θ₂A₂, B(θ) = B + θ₁B₁ + θ₂B₂.
  ampc::Matrix<2, 2> a_theta;
  a_theta << 0.9 + 0.3 * theta(1), 0.1 - 0.1 * theta(1),  //
      -0.2 + theta(0) + 0.2 * theta(1), 0.8 + 0.4 * theta(1);
  const ampc::Vector<2> b_theta(0.5 - 0.5 * theta(1), 1.0 + theta(0) + 0.25 * theta(1));
  ampc::Vector<5> expected;
  expected << a_theta * x + b_theta * u(0) + E * d, d, (1.0 - 0.01) * theta;
  CHECK((joint.next_state(xe, u) - expected).norm() <= 1e-15);
  CHECK((joint.process()(xe, u) - expected).norm() <= 1e-15);
  // y = C x + D u: d does not enter the output directly.
  CHECK(std::abs(joint.output(xe, u)(0) - (0.7 + 0.3 * -1.1 + 0.2 * 0.6)) <= 1e-15);

  // A(θ) = [A(θ) E; 0 1], B(θ) = [B(θ); 0], the structure only on the x rows.
  const ampc::Matrix<3, 3> A_joint = joint.A(theta);
  CHECK((A_joint.topLeftCorner<2, 2>() - a_theta).norm() <= 1e-15);
  CHECK(A_joint.topRightCorner<2, 1>() == E);
  CHECK(A_joint.bottomLeftCorner<1, 2>().isZero(0));
  CHECK(A_joint(2, 2) == 1.0);
  CHECK((joint.B(theta).topRows<2>() - b_theta).norm() <= 1e-15);
  CHECK(joint.B(theta)(2, 0) == 0.0);
  for (int i = 0; i < 2; ++i) {
    CAPTURE(i);
    CHECK(joint.state_structure(i).topLeftCorner<2, 2>() == model.state_structure(i));
    CHECK(joint.state_structure(i).rightCols<1>().isZero(0));
    CHECK(joint.state_structure(i).bottomRows<1>().isZero(0));
    CHECK(joint.input_structure(i).topRows<2>() == model.input_structure(i));
    CHECK(joint.input_structure(i)(2, 0) == 0.0);
  }
  CHECK(joint.parameter_leakage() == 0.01);
  CHECK(joint.nominal().C == ampc::Matrix<1, 3>(1.0, 0.3, 0.0));
  CHECK(joint.nominal().D == nominal.D);
  CHECK(joint.nominal().dt == nominal.dt);
  CHECK(Joint::parameters(xe) == theta);
  CHECK(Joint::state(xe) == ampc::Vector<3>(0.7, -1.1, 0.4));
}

}  // namespace estimation_parameter_augmented_model_test
