#include "estimation_test_support.hpp"

#include <random>

namespace estimation_disturbance_model_test {

using ampc::EstimationStatus;

TEST_CASE_TEMPLATE("augment_with_disturbance: the block structure of eq. 16-17", Scalar, double,
                   float) {
  const auto sys = ampc::test::oscillator_pair<Scalar>();
  ampc::Matrix<4, 3, Scalar> e;
  e << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0;
  const auto aug = ampc::augment_with_disturbance(sys, e);
  static_assert(decltype(aug)::num_states == 7);
  CHECK(aug.A.template topLeftCorner<4, 4>() == sys.A);
  CHECK(aug.A.template topRightCorner<4, 3>() == e);
  CHECK(aug.A.template bottomLeftCorner<3, 4>().isZero(0));
  CHECK(aug.A.template bottomRightCorner<3, 3>().isIdentity(0));
  CHECK(aug.B.template topRows<4>() == sys.B);
  CHECK(aug.B.template bottomRows<3>().isZero(0));
  CHECK(aug.C.template leftCols<4>() == sys.C);
  CHECK(aug.C.template rightCols<3>().isZero(0));
  CHECK(aug.D == sys.D);
  CHECK(aug.dt == sys.dt);
  // x⁺ = A x + B u + E d and d⁺ = d, evaluated directly.
  const ampc::Vector<4, Scalar> x(Scalar(0.1), Scalar(-0.2), Scalar(0.3), Scalar(0.4));
  const ampc::Vector<3, Scalar> d(Scalar(1), Scalar(2), Scalar(-1));
  const ampc::Vector<2, Scalar> u(Scalar(0.5), Scalar(-0.5));
  ampc::Vector<7, Scalar> xe;
  xe << x, d;
  const ampc::Vector<7, Scalar> next = aug.next_state(xe, u);
  CHECK((next.template head<4>() - (sys.A * x + sys.B * u + e * d)).norm() <=
        ampc::test::tight_tolerance<Scalar>());
  CHECK(next.template tail<3>() == d);
  CHECK((aug.output(xe, u) - sys.output(x, u)).norm() <= ampc::test::tight_tolerance<Scalar>());
}

TEST_CASE("check_disturbance_observability: rank condition agrees with the observability matrix") {
  const auto sys = ampc::test::oscillator_pair();
  SUBCASE("input disturbance E = B, Nd = Ny: observable") {
    const auto result = ampc::check_disturbance_observability(sys, sys.B);
    CHECK(result.required == 6);
    CHECK(result.rank_condition == 6);
    CHECK(result.augmented_rank == 6);
    CHECK(result.observable());
  }
  SUBCASE("Nd = 3 > Ny = 2: never observable") {
    ampc::Matrix<4, 3> e = ampc::Matrix<4, 3>::Zero();
    e.bottomLeftCorner<2, 2>() = sys.B.bottomRows<2>();
    e(0, 2) = 1.0;
    const auto result = ampc::check_disturbance_observability(sys, e);
    CHECK(result.required == 7);
    CHECK(result.rank_condition <= 6);
    CHECK(result.augmented_rank <= 6);
    CHECK_FALSE(result.observable());
  }
  SUBCASE("a disturbance that looks like a state offset invisible at the output") {
    // E = (A − I) v with C v = 0: the pair (d, x) = (1, −v) is a steady state with zero output.
    const ampc::Vector<4> v(0.0, 0.0, 1.0, 0.0);
    REQUIRE((sys.C * v).isZero(0));
    ampc::Matrix<4, 2> e;
    e.col(0) = (sys.A - ampc::Matrix<4, 4>::Identity()) * v;
    e.col(1) = sys.B.col(1);
    const auto result = ampc::check_disturbance_observability(sys, e);
    CHECK(result.rank_condition == 5);
    CHECK(result.augmented_rank == 5);
    CHECK_FALSE(result.observable());
  }
  SUBCASE("an unobservable plant fails although the rank condition holds") {
    auto blind = sys;
    blind.C << 1, 0, 0, 0, 0, 0, 0, 0;  // q₂ is invisible
    const ampc::Matrix<4, 1> e = sys.B.col(0);
    const auto result = ampc::check_disturbance_observability(blind, e);
    CHECK(result.rank_condition == 5);
    CHECK(result.augmented_rank < 5);
    CHECK_FALSE(result.observable());
  }
}

TEST_CASE_TEMPLATE("disturbance-augmented Kalman filter recovers a constant disturbance", Scalar,
                   double, float) {
  const auto sys = ampc::test::oscillator_pair<double>();
  const ampc::Matrix<4, 2> e = sys.B;  // input disturbance
  const ampc::Vector<2> d_true(0.4, -0.25);
  const auto aug = ampc::augment_with_disturbance(ampc::test::oscillator_pair<Scalar>(),
                                                  ampc::Matrix<4, 2, Scalar>(e.cast<Scalar>()));
  const ampc::Matrix<4, 4> qx = 1e-6 * ampc::Matrix<4, 4>::Identity();
  const ampc::Matrix<2, 2> qd = 1e-6 * ampc::Matrix<2, 2>::Identity();
  const ampc::Matrix<2, 2> r = 1e-6 * ampc::Matrix<2, 2>::Identity();
  const ampc::Matrix<6, 6> qe = ampc::augmented_covariance(qx, qd);
  CHECK(qe.topRightCorner<4, 2>().isZero(0));
  CHECK(qe.bottomRightCorner<2, 2>() == qd);
  for (const bool steady_state : {false, true}) {
    CAPTURE(steady_state);
    ampc::KalmanFilter<6, 2, 2, Scalar> kf;
    REQUIRE(kf.configure(aug, qe.cast<Scalar>(), r.cast<Scalar>()) == EstimationStatus::Success);
    if (steady_state) REQUIRE(kf.use_steady_state_gain() == EstimationStatus::Success);
    REQUIRE(kf.reset(ampc::Vector<6, Scalar>::Zero(), ampc::Matrix<6, 6, Scalar>::Identity()) ==
            EstimationStatus::Success);
    std::mt19937_64 rng(7);
    ampc::test::GaussianSampler<2> v(r);
    std::uniform_real_distribution<double> input(-1.0, 1.0);
    ampc::Vector<4> x = ampc::Vector<4>::Zero();
    for (int k = 0; k < 800; ++k) {
      const ampc::Vector<2> u(input(rng), input(rng));
      const ampc::Vector<2> y = sys.output(x, u) + v(rng);
      REQUIRE(kf.update(y.cast<Scalar>(), u.cast<Scalar>()) == EstimationStatus::Success);
      x = sys.next_state(x, u) + e * d_true;
      REQUIRE(kf.predict(u.cast<Scalar>()) == EstimationStatus::Success);
    }
    const ampc::Vector<2> d_hat = kf.state().template tail<2>().template cast<double>();
    CHECK((d_hat - d_true).norm() <= 0.02 * d_true.norm());
    CHECK((kf.state().template head<4>().template cast<double>() - x).norm() <= 0.02);
  }
}

}  // namespace estimation_disturbance_model_test
