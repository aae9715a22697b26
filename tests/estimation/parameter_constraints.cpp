// Constraint builders for parameter estimates (estimation/parameter_constraints.hpp): rows and
// their composition by hand, and the Jury triangle against the eigenvalues of the 2×2 block
// (closed form, and core/stability.hpp's spectral_radius) on grids and random θ, for the
// companion structure (θ in one row), θ in one column, and structures that are not affine.
#include "estimation_test_support.hpp"

#include <ampc/core/stability.hpp>

#include <cmath>
#include <complex>
#include <limits>
#include <random>

namespace estimation_parameter_constraints_test {

using ampc::EstimationStatus;

namespace {

const double k_inf = std::numeric_limits<double>::infinity();
const double k_nan = std::numeric_limits<double>::quiet_NaN();
using Model2 = ampc::ParameterAugmentedModel<2, 1, 1, 2>;

/// |λ|max of a real 2×2 matrix from its trace and determinant (λ = t/2 ± √(t²/4 − d)).
double block_radius(const ampc::Matrix<2, 2>& b) {
  const double t = b.trace(), d = b.determinant();
  const std::complex<double> root = std::sqrt(std::complex<double>(t * t / 4 - d));
  return std::max(std::abs(t / 2 + root), std::abs(t / 2 - root));
}

ampc::Matrix<2, 2> unit(int r, int c) {
  ampc::Matrix<2, 2> m = ampc::Matrix<2, 2>::Zero();
  m(r, c) = 1.0;
  return m;
}

Model2 two_state_model(const ampc::Matrix<2, 2>& A0, const ampc::Matrix<2, 2>& A1,
                       const ampc::Matrix<2, 2>& A2) {
  ampc::DiscreteStateSpace<2, 1, 1> nominal;
  nominal.A = A0;
  nominal.B << 0.0, 1.0;
  nominal.C << 1.0, 0.0;
  Model2 model(nominal);
  REQUIRE(model.set_structure(0, A1, ampc::Matrix<2, 1>::Zero()));
  REQUIRE(model.set_structure(1, A2, ampc::Matrix<2, 1>(0.0, 1.0)));
  return model;
}

struct GridStats {
  int inside = 0, outside = 0, in_band = 0;
};

/// Over a grid of θ, `contains` must agree with ρ(block of A(θ)) ≤ ρ except within a band of
/// 1e-6 around the boundary (a double root's modulus from √(t²/4 − d) has error ~√ε).
template <typename BlockOf>
GridStats check_grid(const ampc::JuryConstraints<2, double>& jury, BlockOf&& block_of,
                     double radius, double span1, double span2) {
  GridStats stats;
  for (int i = 0; i <= 80; ++i) {
    for (int j = 0; j <= 80; ++j) {
      const ampc::Vector<2> theta(span1 * (i / 40.0 - 1.0), span2 * (j / 40.0 - 1.0));
      const double rho = block_radius(block_of(theta));
      if (std::abs(rho - radius) <= 1e-6) {
        ++stats.in_band;
        continue;
      }
      CAPTURE(theta.transpose());
      CAPTURE(rho);
      const bool stable = rho <= radius;
      CHECK(jury.rows.contains(theta, 1e-12) == stable);
      ++(stable ? stats.inside : stats.outside);
    }
  }
  return stats;
}

}  // namespace

TEST_CASE("LinearConstraints: bounds, stacking and the parameter part of an extended state") {
  const auto lower = ampc::lower_bound<3>(1, 0.5);  // θ₂ ≥ 0.5
  CHECK(lower.G == ampc::Matrix<1, 3>(0.0, -1.0, 0.0));
  CHECK(lower.h(0) == -0.5);
  CHECK(lower.contains(ampc::Vector<3>(9.0, 0.5, -9.0)));
  CHECK_FALSE(lower.contains(ampc::Vector<3>(0.0, 0.49, 0.0)));
  CHECK(lower.contains(ampc::Vector<3>(0.0, 0.49, 0.0), 0.02));  // tolerance
  const auto upper = ampc::upper_bound<3>(2, 2.0);               // θ₃ ≤ 2
  CHECK(upper.G == ampc::Matrix<1, 3>(0.0, 0.0, 1.0));
  CHECK(upper.h(0) == 2.0);
  // Out-of-range indices give no constraint (G = 0, h = +∞), which is valid.
  for (const int bad : {-1, 3}) {
    CAPTURE(bad);
    const auto none = ampc::lower_bound<3>(bad, 1.0);
    CHECK(none.G.isZero(0));
    CHECK(none.h(0) == k_inf);
    CHECK(none.is_valid());
    CHECK(none.contains(ampc::Vector<3>(-1e300, 1e300, 0.0)));
    CHECK(ampc::upper_bound<3>(bad, 1.0).h(0) == k_inf);
  }
  const auto both = ampc::stack(lower, upper);
  static_assert(decltype(both)::num_rows == 2 && decltype(both)::size == 3);
  CHECK(both.G.row(0) == lower.G.row(0));
  CHECK(both.G.row(1) == upper.G.row(0));
  CHECK(both.h == ampc::Vector<2>(-0.5, 2.0));
  const auto three = ampc::stack(both, ampc::upper_bound<3>(0, -1.0));
  CHECK(three.G.row(2) == ampc::Matrix<1, 3>(1.0, 0.0, 0.0));
  CHECK(three.h(2) == -1.0);

  // On [x; θ] with Nx = 2: zero coefficients on x.
  const auto extended = ampc::on_parameters<2>(both);
  static_assert(decltype(extended)::size == 5);
  CHECK(extended.G.leftCols<2>().isZero(0));
  CHECK(extended.G.rightCols<3>() == both.G);
  CHECK(extended.h == both.h);
  CHECK(extended.contains(ampc::Vector<5>(1e6, -1e6, 0.0, 1.0, 2.0)));
  CHECK_FALSE(extended.contains(ampc::Vector<5>(0.0, 0.0, 0.0, 1.0, 2.1)));

  // Validity: NaN or ±∞ in G, NaN or −∞ in h are invalid; +∞ in h is valid.
  ampc::LinearConstraints<2, 3> c;
  CHECK(c.is_valid());  // the default: no constraint at all
  c.h(0) = -k_inf;
  CHECK_FALSE(c.is_valid());
  c.h(0) = k_nan;
  CHECK_FALSE(c.is_valid());
  c.h(0) = 1.0;
  c.G(1, 1) = k_inf;
  CHECK_FALSE(c.is_valid());
  c.G(1, 1) = k_nan;
  CHECK_FALSE(c.is_valid());
}

TEST_CASE("jury_triangle: companion structure (θ in the second row) equals ρ ≤ radius") {
  // A(θ) = [0 1; −0.7 + θ₁  1.5 + θ₂]: t = 1.5 + θ₂, d = 0.7 − θ₁.
  ampc::Matrix<2, 2> A0;
  A0 << 0.0, 1.0, -0.7, 1.5;
  const Model2 model = two_state_model(A0, unit(1, 0), unit(1, 1));
  for (const double radius : {1.0, 0.9}) {
    CAPTURE(radius);
    const auto jury = ampc::jury_triangle(model, 0, 1, radius);
    REQUIRE(jury.affine);
    // By hand: d ≤ ρ² → −θ₁ ≤ ρ² − 0.7; ρt − d ≤ ρ² → ρθ₂ + θ₁ ≤ ρ² − 1.5ρ + 0.7;
    // −ρt − d ≤ ρ² → −ρθ₂ + θ₁ ≤ ρ² + 1.5ρ + 0.7.
    const double r2 = radius * radius;
    CHECK((jury.rows.G.row(0) - ampc::Matrix<1, 2>(-1.0, 0.0)).norm() <= 1e-15);
    CHECK(std::abs(jury.rows.h(0) - (r2 - 0.7)) <= 1e-15);
    CHECK((jury.rows.G.row(1) - ampc::Matrix<1, 2>(1.0, radius)).norm() <= 1e-15);
    CHECK(std::abs(jury.rows.h(1) - (r2 - 1.5 * radius + 0.7)) <= 1e-15);
    CHECK((jury.rows.G.row(2) - ampc::Matrix<1, 2>(1.0, -radius)).norm() <= 1e-15);
    CHECK(std::abs(jury.rows.h(2) - (r2 + 1.5 * radius + 0.7)) <= 1e-15);
    const auto stats = check_grid(
        jury, [&](const ampc::Vector<2>& theta) { return model.A(theta); }, radius, 2.0, 4.0);
    MESSAGE("grid: " << stats.inside << " inside, " << stats.outside << " outside, "
                     << stats.in_band << " within 1e-6 of the boundary");
    CHECK(stats.inside >= 500);
    CHECK(stats.outside >= 500);
    CHECK(stats.in_band <= 200);
  }
}

TEST_CASE("jury_triangle: the pendulum-like parameter model, random θ against spectral_radius") {
  // Two ZOH-discretized oscillators, θ on the acceleration rows (eq. 10). The block of states
  // (0, 2) is the first axis: θ₁ → A(2,0), θ₃ → A(2,2), one row of the block: affine.
  const auto nominal = ampc::test::oscillator_pair();
  const auto model = ampc::make_acceleration_parameter_model(nominal);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> spread(-3.0, 3.0);
  for (const double radius : {1.0, 0.9}) {
    CAPTURE(radius);
    const auto jury = ampc::jury_triangle(model, 0, 2, radius);
    REQUIRE(jury.affine);
    // Only θ₁ and θ₃ act on the block.
    for (const int k : {1, 3, 4, 5}) CHECK(jury.rows.G.col(k).isZero(0));
    int inside = 0, outside = 0, in_band = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      ampc::Vector<6> theta;
      for (int k = 0; k < 6; ++k) theta(k) = spread(rng) * (k == 2 ? 0.3 : 1.0);
      const ampc::Matrix<4, 4> A = model.A(theta);
      ampc::Matrix<2, 2> block;
      block << A(0, 0), A(0, 2), A(2, 0), A(2, 2);
      const double rho = ampc::spectral_radius(block);
      const double exact = block_radius(block);
      CHECK(std::abs(rho - exact) <= 1e-6 * (1.0 + exact));
      if (std::abs(exact - radius) <= 1e-6) {
        ++in_band;
        continue;
      }
      CAPTURE(theta.transpose());
      const bool stable = exact <= radius;
      CHECK(jury.rows.contains(theta, 1e-12) == stable);
      ++(stable ? inside : outside);
    }
    MESSAGE(inside << " inside, " << outside << " outside, " << in_band << " in the band");
    CHECK(inside >= 200);
    CHECK(outside >= 200);
  }
}

TEST_CASE("jury_triangle: θ in one column is affine; θ in both rows and columns is not") {
  ampc::Matrix<2, 2> A0;
  A0 << 0.5, 0.3, -0.2, 0.4;
  SUBCASE("first column") {
    const Model2 model = two_state_model(A0, unit(0, 0), unit(1, 0));
    const auto jury = ampc::jury_triangle(model, 0, 1);
    REQUIRE(jury.affine);
    const auto stats = check_grid(
        jury, [&](const ampc::Vector<2>& theta) { return model.A(theta); }, 1.0, 2.5, 8.0);
    CHECK(stats.inside >= 300);
    CHECK(stats.outside >= 300);
  }
  SUBCASE("the block's two diagonal entries: det has a θ₁θ₂ term") {
    const Model2 model = two_state_model(A0, unit(0, 0), unit(1, 1));
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1).affine);
  }
  SUBCASE("one parameter scaling the whole block: det has a θ² term") {
    const Model2 model = two_state_model(A0, ampc::Matrix<2, 2>::Identity(), unit(0, 1));
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1).affine);
  }
  SUBCASE("off-diagonal entries in both rows") {
    const Model2 model = two_state_model(A0, unit(0, 1), unit(1, 0));
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1).affine);
  }
  SUBCASE("bad indices and radii") {
    const Model2 model = two_state_model(A0, unit(1, 0), unit(1, 1));
    REQUIRE(ampc::jury_triangle(model, 0, 1).affine);
    REQUIRE(ampc::jury_triangle(model, 1, 0).affine);  // the block with the states swapped
    CHECK_FALSE(ampc::jury_triangle(model, 0, 0).affine);
    CHECK_FALSE(ampc::jury_triangle(model, -1, 1).affine);
    CHECK_FALSE(ampc::jury_triangle(model, 0, 2).affine);
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1, 0.0).affine);
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1, -1.0).affine);
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1, k_nan).affine);
    CHECK_FALSE(ampc::jury_triangle(model, 0, 1, k_inf).affine);
  }
}

TEST_CASE("jury_triangle with EstimateProjection: a projected θ̂ gives a stable block") {
  // The pipeline of the adaptive MPC: project [x; θ̂] onto the triangle of the first axis.
  const auto nominal = ampc::test::oscillator_pair();
  const auto model = ampc::make_acceleration_parameter_model(nominal);
  const auto jury = ampc::jury_triangle(model, 0, 2);
  REQUIRE(jury.affine);
  ampc::EstimateProjection<10, 3> projection;
  REQUIRE(projection.configure(ampc::on_parameters<4>(jury.rows)) == EstimationStatus::Success);
  ampc::Vector<10> z = ampc::Vector<10>::Zero();
  z(4) = 0.8;  // θ₁ pushes the first axis outside the triangle
  z(6) = 1.5;  // θ₃ (damping) too
  ampc::Matrix<4, 4> A = model.A(z.tail<6>());
  ampc::Matrix<2, 2> block;
  block << A(0, 0), A(0, 2), A(2, 0), A(2, 2);
  REQUIRE(block_radius(block) > 1.0);
  ampc::Matrix<10, 10> P = 0.01 * ampc::Matrix<10, 10>::Identity();
  P(0, 4) = P(4, 0) = 0.005;  // x₁ correlated with θ₁: it moves too
  REQUIRE(projection.project(z, P) == EstimationStatus::Success);
  const ampc::Vector<10>& zt = projection.projected();
  A = model.A(zt.tail<6>());
  block << A(0, 0), A(0, 2), A(2, 0), A(2, 2);
  CHECK(block_radius(block) <= 1.0 + 1e-9);
  CHECK(zt(0) != 0.0);
  // Uncorrelated states stay, to the round-off of the projection's rotations (the move is of
  // order 1: 1.5e-16 measured in x₂ after a 1e-16 change of the model's ZOH round-off).
  CHECK(zt.segment<3>(1).cwiseAbs().maxCoeff() <= 1e-14);
  CHECK(std::abs(zt(5)) <= 1e-14);
}

}  // namespace estimation_parameter_constraints_test
