#include <ampc/core/realization.hpp>

#include <ampc_test_support.hpp>

#include <array>
#include <complex>
#include <limits>

namespace core_realization_test {

namespace {
const std::array<std::complex<double>, 5> test_points{
    {{0.3, 0.0}, {0.0, 2.0}, {-1.5, 0.7}, {4.0, -3.0}, {0.01, 10.0}}};
}

TEST_CASE("controllable_canonical: realization reproduces G(s) with non-zero D") {
  // G(s) = (2 s^3 - s + 5) / (4 s^3 + 2 s^2 + 3 s + 1): proper, D = 1/2.
  ampc::TransferFunction<3> tf;
  tf.numerator << 2, 0, -1, 5;
  tf.denominator << 4, 2, 3, 1;
  const auto result = ampc::controllable_canonical(tf);
  REQUIRE(result);
  CHECK(result.value.D(0, 0) == doctest::Approx(0.5));
  for (const auto s : test_points) {
    const auto g = ampc::frequency_response(result.value, s)(0, 0);
    CHECK(std::abs(g - tf(s)) <= 1e-12 * std::max(1.0, std::abs(tf(s))));
  }
}

TEST_CASE("block_diagonal: MIMO composition equals the diagonal transfer matrix") {
  ampc::TransferFunction<2> gx;  // the pendulum-like (a s^2 + b)/(c s^2 + d)
  gx.numerator << -0.3, 0, 12.0;
  gx.denominator << 1.0, 0.1, 12.0;
  ampc::TransferFunction<1> gy;
  gy.numerator << 1.0, 2.0;
  gy.denominator << 1.0, 3.0;
  ampc::TransferFunction<2> gz;
  gz.numerator << 0, 0, 1;
  gz.denominator << 1, 1, 1;
  const auto sys = ampc::block_diagonal(ampc::controllable_canonical(gx).value,
                                        ampc::controllable_canonical(gy).value,
                                        ampc::controllable_canonical(gz).value);
  static_assert(decltype(sys)::num_states == 5 && decltype(sys)::num_inputs == 3);
  for (const auto s : test_points) {
    const auto g = ampc::frequency_response(sys, s);
    CHECK(std::abs(g(0, 0) - gx(s)) <= 1e-12 * std::abs(gx(s)));
    CHECK(std::abs(g(1, 1) - gy(s)) <= 1e-12 * std::abs(gy(s)));
    CHECK(std::abs(g(2, 2) - gz(s)) <= 1e-12 * std::abs(gz(s)));
    CHECK(std::abs(g(0, 1)) == 0.0);
    CHECK(std::abs(g(2, 0)) == 0.0);
  }
  // Interleaving states keeps the transfer matrix.
  Eigen::PermutationMatrix<5, 5, int> perm;
  perm.indices() << 2, 0, 4, 1, 3;
  const auto permuted = ampc::permute_states(sys, perm);
  for (const auto s : test_points) {
    CHECK((ampc::frequency_response(permuted, s) - ampc::frequency_response(sys, s)).norm() <=
          1e-12);
  }
}

TEST_CASE("controllable_canonical: float and bad input") {
  ampc::TransferFunction<2, float> tf;
  tf.numerator << 1, 0, 4;
  tf.denominator << 2, 1, 4;
  const auto result = ampc::controllable_canonical(tf);
  REQUIRE(result);
  const std::complex<float> s(0.5f, 1.0f);
  CHECK(std::abs(ampc::frequency_response(result.value, s)(0, 0) - tf(s)) <= 1e-5f);

  tf.denominator(0) = 0;
  CHECK(ampc::controllable_canonical(tf).status == ampc::ModelStatus::ImproperDenominator);
  tf.denominator(0) = std::numeric_limits<float>::quiet_NaN();
  const auto bad = ampc::controllable_canonical(tf);
  CHECK(bad.status == ampc::ModelStatus::NonFiniteInput);
  CHECK(bad.value.is_finite());
}

}  // namespace core_realization_test
