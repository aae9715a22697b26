// Schur stability without an eigenvalue solver (core/stability.hpp): the Faddeev–LeVerrier
// characteristic polynomial against closed forms, the Schur–Cohn test on polynomials with known
// roots (simple, double, on the circle), and both against Eigen's EigenSolver on random
// matrices of sizes 1–8. The references are dynamic-size (one EigenSolver instance serves every
// size) and never call the code under test.
#include <ampc/core/stability.hpp>

#include <ampc_test_support.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace core_stability_test {

namespace {

using Poly = std::vector<std::complex<double>>;

/// Coefficients of ∏(λ − r_i), leading first, by repeated multiplication (complex roots in
/// conjugate pairs give real coefficients up to round-off).
Poly from_roots(const std::vector<std::complex<double>>& roots) {
  Poly p{1.0};
  for (const auto& r : roots) {
    Poly next(p.size() + 1, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      next[i] += p[i];
      next[i + 1] -= r * p[i];
    }
    p = next;
  }
  return p;
}

template <int N1>
ampc::Vector<N1> real_coefficients(const Poly& p) {
  REQUIRE(static_cast<int>(p.size()) == N1);
  ampc::Vector<N1> a;
  for (int i = 0; i < N1; ++i) {
    REQUIRE(std::abs(p[i].imag()) <= 1e-12);
    a(i) = p[i].real();
  }
  return a;
}

/// Companion matrix (first row −a₁ … −a_N, ones below the diagonal) of the monic polynomial a.
template <int N>
ampc::Matrix<N, N> companion(const ampc::Vector<N + 1>& a) {
  ampc::Matrix<N, N> c = ampc::Matrix<N, N>::Zero();
  for (int j = 0; j < N; ++j) c(0, j) = -a(j + 1);
  for (int i = 1; i < N; ++i) c(i, i - 1) = 1.0;
  return c;
}

/// |λ|max by Eigen's (dynamic-size) EigenSolver.
double reference_radius(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(a, /*computeEigenvectors=*/false);
  REQUIRE(eig.info() == Eigen::Success);
  return eig.eigenvalues().cwiseAbs().maxCoeff();
}

/// Band around the boundary in which the Schur–Cohn answer may go either way: the test on the
/// Faddeev–LeVerrier coefficients of a random matrix must be right once |λ|max is more than this
/// (relative) away from the radius. The random matrices below have simple eigenvalues; the
/// test reports its wrong answers at any distance (none with this seed, one test of 8000 fell
/// within the band).
constexpr double boundary_band = 1e-7;

struct RandomStats {
  int samples = 0;
  int in_band = 0;
  int wrong = 0;                    // wrong answers at any distance (within the band allowed)
  double farthest_wrong = 0.0;      // largest relative distance |ρ − r|/r answered wrongly
  double worst_radius_error = 0.0;  // |spectral_radius − |λ|max| / |λ|max
};

template <int N>
void check_random(std::mt19937& rng, RandomStats& stats) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> target(0.8, 1.2);
  std::uniform_int_distribution<int> kind(0, 3);
  for (int sample = 0; sample < 200; ++sample) {
    ampc::Matrix<N, N> a = ampc::Matrix<N, N>::NullaryExpr([&] { return normal(rng); });
    if (kind(rng) == 0) {
      // Strongly non-normal: upper triangle amplified.
      a.template triangularView<Eigen::StrictlyUpper>() *= 10.0;
    }
    const Eigen::MatrixXd dense = a;
    const double rho0 = reference_radius(dense);
    if (!(rho0 > 1e-8)) continue;
    // Scale so that |λ|max lands in [0.8, 1.2], half the samples within 1e-4 of the circle.
    const double wanted = sample % 2 == 0 ? target(rng) : 1.0 + 1e-4 * (target(rng) - 1.0) * 5.0;
    a *= wanted / rho0;
    const double rho = reference_radius(Eigen::MatrixXd(a));
    CAPTURE(N);
    CAPTURE(sample);
    CAPTURE(rho);
    ++stats.samples;
    for (const double radius : {1.0, 0.9, 1.1, rho * (1.0 + 1e-5), rho * (1.0 - 1e-5)}) {
      const double distance = std::abs(rho - radius) / radius;
      const bool right = ampc::spectral_radius_below(a, radius) == (rho < radius);
      if (!right) {
        ++stats.wrong;
        stats.farthest_wrong = std::max(stats.farthest_wrong, distance);
      }
      if (distance <= boundary_band) {
        ++stats.in_band;
        continue;
      }
      CAPTURE(radius);
      CHECK(right);
    }
    const double estimate = ampc::spectral_radius(a);
    const double error = std::abs(estimate - rho) / rho;
    stats.worst_radius_error = std::max(stats.worst_radius_error, error);
    CHECK(error <= 1e-6);
  }
}

template <int... Ns>
void check_random_sizes(std::mt19937& rng, RandomStats& stats, std::integer_sequence<int, Ns...>) {
  (check_random<Ns + 1>(rng, stats), ...);
}

}  // namespace

TEST_CASE("characteristic_polynomial: closed forms") {
  SUBCASE("1×1: λ − a") {
    const ampc::Vector<2> c = ampc::characteristic_polynomial(ampc::Matrix<1, 1>(0.7));
    CHECK(c(0) == 1.0);
    CHECK(c(1) == -0.7);
  }
  SUBCASE("2×2 rotation scaled by r: λ² − 2r cos φ λ + r²") {
    const double r = 0.97, phi = 0.6;
    ampc::Matrix<2, 2> a;
    a << r * std::cos(phi), -r * std::sin(phi), r * std::sin(phi), r * std::cos(phi);
    const ampc::Vector<3> c = ampc::characteristic_polynomial(a);
    CHECK(c(0) == 1.0);
    CHECK(std::abs(c(1) + 2 * r * std::cos(phi)) <= 1e-15);
    CHECK(std::abs(c(2) - r * r) <= 1e-15);
  }
  SUBCASE("diagonal: the elementary symmetric polynomials of the diagonal") {
    const ampc::Vector<4> d(0.5, -0.25, 2.0, 1.5);
    const ampc::Vector<5> c = ampc::characteristic_polynomial(ampc::Matrix<4, 4>(d.asDiagonal()));
    // By hand: e₁ = 3.75, e₂ = 3.75, e₃ = 0.3125, e₄ = −0.375 (sums of the products of 1, 2, 3
    // and 4 distinct diagonal entries); λ⁴ − e₁λ³ + e₂λ² − e₃λ + e₄.
    const ampc::Vector<5> expected(1.0, -3.75, 3.75, -0.3125, -0.375);
    CHECK((c - expected).cwiseAbs().maxCoeff() <= 1e-14);
    CHECK((real_coefficients<5>(from_roots({0.5, -0.25, 2.0, 1.5})) - expected).norm() <= 1e-15);
  }
  SUBCASE("companion matrices reproduce their polynomial") {
    const auto p5 = real_coefficients<6>(
        from_roots({0.9, -0.5, {0.3, 0.8}, {0.3, -0.8}, std::complex<double>(-0.1)}));
    const ampc::Vector<6> c5 = ampc::characteristic_polynomial(companion<5>(p5));
    CHECK((c5 - p5).cwiseAbs().maxCoeff() <= 1e-14);
    const auto p8 = real_coefficients<9>(
        from_roots({1.0, 1.0, {0.0, 1.0}, {0.0, -1.0}, -0.99, 0.5, {0.6, 0.6}, {0.6, -0.6}}));
    const ampc::Vector<9> c8 = ampc::characteristic_polynomial(companion<8>(p8));
    CHECK((c8 - p8).cwiseAbs().maxCoeff() <= 1e-13);
  }
  SUBCASE("Jordan block: (λ − 0.99)³") {
    ampc::Matrix<3, 3> j = 0.99 * ampc::Matrix<3, 3>::Identity();
    j(0, 1) = j(1, 2) = 1.0;
    const ampc::Vector<4> c = ampc::characteristic_polynomial(j);
    const ampc::Vector<4> expected(1.0, -3 * 0.99, 3 * 0.99 * 0.99, -0.99 * 0.99 * 0.99);
    CHECK((c - expected).cwiseAbs().maxCoeff() <= 1e-15);
  }
  SUBCASE("float") {
    ampc::Matrix<2, 2, float> a;
    a << 0.5f, 1.0f, -0.25f, 0.5f;
    const ampc::Vector<3, float> c = ampc::characteristic_polynomial(a);
    CHECK(c(1) == -1.0f);
    CHECK(std::abs(c(2) - 0.5f) <= 1e-7f);
  }
}

TEST_CASE("roots_inside_circle: polynomials with known roots") {
  SUBCASE("degree 1, strict") {
    const ampc::Vector<2> p(1.0, -0.5);  // root 0.5
    CHECK(ampc::roots_inside_circle(p, 1.0));
    CHECK(ampc::roots_inside_circle(p, 0.5000001));
    CHECK_FALSE(ampc::roots_inside_circle(p, 0.5));  // on the circle: not inside
    CHECK_FALSE(ampc::roots_inside_circle(p, 0.4999999));
    CHECK(ampc::roots_inside_circle(ampc::Vector<2>(3.0, 1.5), 0.6));  // 3λ + 1.5, root −0.5
    CHECK_FALSE(ampc::roots_inside_circle(ampc::Vector<2>(3.0, 1.5), 0.4));
  }
  SUBCASE("mixed real and complex roots, largest modulus 0.9") {
    // |0.3 ± 0.8i| = 0.854 < 0.9.
    const auto p = real_coefficients<5>(from_roots({0.9, -0.5, {0.3, 0.8}, {0.3, -0.8}}));
    CHECK(ampc::roots_inside_circle(p, 1.0));
    CHECK(ampc::roots_inside_circle(p, 0.901));
    CHECK_FALSE(ampc::roots_inside_circle(p, 0.899));
    CHECK_FALSE(ampc::roots_inside_circle(p, 0.86));
    // Scaling the polynomial does not move its roots.
    CHECK(ampc::roots_inside_circle(ampc::Vector<5>(-4.0 * p), 0.901));
    CHECK_FALSE(ampc::roots_inside_circle(ampc::Vector<5>(-4.0 * p), 0.899));
  }
  SUBCASE("roots on the unit circle are not inside it") {
    const ampc::Vector<3> double_root(1.0, -2.0, 1.0);  // (λ − 1)²
    CHECK_FALSE(ampc::roots_inside_circle(double_root, 1.0));
    CHECK(ampc::roots_inside_circle(double_root, 1.0 + 1e-6));
    const ampc::Vector<3> imaginary(1.0, 0.0, 1.0);  // λ² + 1
    CHECK_FALSE(ampc::roots_inside_circle(imaginary, 1.0));
    CHECK(ampc::roots_inside_circle(imaginary, 1.0 + 1e-9));
    const ampc::Vector<3> minus_one(1.0, 2.0, 1.0);  // (λ + 1)²
    CHECK_FALSE(ampc::roots_inside_circle(minus_one, 1.0));
    const auto mixed = real_coefficients<5>(from_roots({-1.0, 0.5, {0.6, 0.8}, {0.6, -0.8}}));
    CHECK_FALSE(ampc::roots_inside_circle(mixed, 1.0));
    CHECK(ampc::roots_inside_circle(mixed, 1.0 + 1e-8));
  }
  SUBCASE("bad input is false") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const ampc::Vector<3> p(1.0, -0.5, 0.06);  // roots 0.2, 0.3
    REQUIRE(ampc::roots_inside_circle(p, 1.0));
    CHECK_FALSE(ampc::roots_inside_circle(p, 0.0));
    CHECK_FALSE(ampc::roots_inside_circle(p, -1.0));
    CHECK_FALSE(ampc::roots_inside_circle(p, nan));
    CHECK_FALSE(ampc::roots_inside_circle(p, inf));
    CHECK_FALSE(ampc::roots_inside_circle(ampc::Vector<3>(0.0, 1.0, 0.06), 1.0));
    CHECK_FALSE(ampc::roots_inside_circle(ampc::Vector<3>(1.0, nan, 0.06), 1.0));
    CHECK_FALSE(ampc::roots_inside_circle(ampc::Vector<3>(1.0, -0.5, inf), 1.0));
  }
}

TEST_CASE("spectral_radius_below and spectral_radius: Jordan blocks, non-normal, bad input") {
  SUBCASE("Jordan block on the unit circle (double eigenvalue 1)") {
    ampc::Matrix<2, 2> j;
    j << 1.0, 1.0, 0.0, 1.0;
    CHECK_FALSE(ampc::spectral_radius_below(j, 1.0));
    // The documented resolution of a double eigenvalue: 1e-8 (before the fma step-down the
    // test said "not below" up to 1 + 1e-6).
    CHECK(ampc::spectral_radius_below(j, 1.0 + 1e-7));
    CHECK(ampc::spectral_radius_below(j, 1.0 + 1e-6));
    CHECK(std::abs(ampc::spectral_radius(j) - 1.0) <= 1e-7);
    // A double integrator (dt = 0.01) and a triple eigenvalue at 1 (resolution 1e-5): the
    // default bound of the model validity policy, 1 + 1e-4, accepts both.
    ampc::Matrix<2, 2> di;
    di << 1.0, 0.01, 0.0, 1.0;
    CHECK(ampc::spectral_radius_below(di, 1.0 + 1e-7));
    CHECK_FALSE(ampc::spectral_radius_below(di, 1.0));
    ampc::Matrix<3, 3> j3 = ampc::Matrix<3, 3>::Identity();
    j3(0, 1) = j3(1, 2) = 1.0;
    CHECK(ampc::spectral_radius_below(j3, 1.0 + 1e-4));
    CHECK_FALSE(ampc::spectral_radius_below(j3, 1.0));
    CHECK(std::abs(ampc::spectral_radius(j3) - 1.0) <= 1e-4);
  }
  SUBCASE("rotation: eigenvalues r e^{±iφ}") {
    const double r = 0.999, phi = 0.1;
    ampc::Matrix<2, 2> a;
    a << r * std::cos(phi), -r * std::sin(phi), r * std::sin(phi), r * std::cos(phi);
    CHECK(ampc::spectral_radius_below(a, 1.0));
    CHECK(ampc::spectral_radius_below(a, 0.99901));
    CHECK_FALSE(ampc::spectral_radius_below(a, 0.99899));
    CHECK(std::abs(ampc::spectral_radius(a) - r) <= 1e-9 * r);
  }
  SUBCASE("non-normal: a large coupling does not move the eigenvalues") {
    ampc::Matrix<3, 3> a;
    a << 0.5, 100.0, -40.0,  //
        0.0, -0.6, 250.0,    //
        0.0, 0.0, 0.2;
    CHECK(ampc::spectral_radius_below(a, 1.0));
    CHECK(ampc::spectral_radius_below(a, 0.61));
    CHECK_FALSE(ampc::spectral_radius_below(a, 0.59));
    CHECK(std::abs(ampc::spectral_radius(a) - 0.6) <= 1e-9);
  }
  SUBCASE("companion matrix with a double root on the circle") {
    const auto p = real_coefficients<5>(from_roots({-1.0, -1.0, 0.3, 0.2}));
    const ampc::Matrix<4, 4> c = companion<4>(p);
    CHECK_FALSE(ampc::spectral_radius_below(c, 1.0));
    CHECK(ampc::spectral_radius_below(c, 1.0 + 1e-6));
    CHECK(std::abs(ampc::spectral_radius(c) - 1.0) <= 1e-7);
  }
  SUBCASE("zero and nilpotent matrices") {
    CHECK(ampc::spectral_radius_below(ampc::Matrix<3, 3>::Zero().eval(), 1e-3));
    CHECK(ampc::spectral_radius(ampc::Matrix<3, 3>::Zero().eval()) <= 1e-300);
    ampc::Matrix<3, 3> n = ampc::Matrix<3, 3>::Zero();
    n(0, 1) = 5.0;
    n(1, 2) = -3.0;
    CHECK(ampc::spectral_radius_below(n, 1e-3));
  }
  SUBCASE("badly scaled matrices: the answer does not depend on the units") {
    // ρ(s A) = s ρ(A): the characteristic polynomial of 1e200·A overflows and that of
    // 1e-200·A underflows unless the test scales A first.
    ampc::Matrix<3, 3> a;
    a << 0.5, 0.4, 0.0,  //
        -0.4, 0.5, 0.1,  //
        0.0, 0.2, -0.3;
    const double rho = reference_radius(Eigen::MatrixXd(a));
    for (const double s : {1e200, 1e-200, 1e30, 1e-30}) {
      CAPTURE(s);
      const ampc::Matrix<3, 3> scaled = s * a;
      CHECK(ampc::spectral_radius_below(scaled, s * rho * (1 + 1e-9)));
      CHECK_FALSE(ampc::spectral_radius_below(scaled, s * rho * (1 - 1e-9)));
      CHECK(std::abs(ampc::spectral_radius(scaled) - s * rho) <= 1e-9 * s * rho);
    }
  }
  SUBCASE("NaN and Inf: false and NaN") {
    ampc::Matrix<2, 2> a = 0.5 * ampc::Matrix<2, 2>::Identity();
    REQUIRE(ampc::spectral_radius_below(a, 1.0));
    a(0, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_FALSE(ampc::spectral_radius_below(a, 1.0));
    CHECK(std::isnan(ampc::spectral_radius(a)));
    a(0, 1) = std::numeric_limits<double>::infinity();
    CHECK_FALSE(ampc::spectral_radius_below(a, 1.0));
    CHECK(std::isnan(ampc::spectral_radius(a)));
    a(0, 1) = 0.0;
    CHECK_FALSE(ampc::spectral_radius_below(a, std::numeric_limits<double>::quiet_NaN()));
    CHECK_FALSE(ampc::spectral_radius_below(a, 0.0));
    CHECK_FALSE(ampc::spectral_radius_below(a, std::numeric_limits<double>::infinity()));
  }
}

TEST_CASE("spectral_radius_below agrees with EigenSolver on random matrices, N = 1..8") {
  std::mt19937 rng(20261218);
  RandomStats stats;
  check_random_sizes(rng, stats, std::make_integer_sequence<int, 8>{});
  MESSAGE(stats.samples << " matrices; " << stats.in_band << " tests within the band of "
                        << boundary_band << "; " << stats.wrong
                        << " wrong answers, the farthest at relative distance "
                        << stats.farthest_wrong << "; worst spectral_radius error "
                        << stats.worst_radius_error);
  CHECK(stats.samples >= 1500);
  CHECK(stats.in_band <= stats.samples / 50);  // the band is narrow: almost every test counts
}

TEST_CASE("spectral_radius_below: float") {
  ampc::Matrix<2, 2, float> a;
  a << 0.9f, 0.3f, -0.3f, 0.9f;  // eigenvalues 0.9 ± 0.3i, |λ| = 0.94868
  CHECK(ampc::spectral_radius_below(a, 1.0f));
  CHECK(ampc::spectral_radius_below(a, 0.95f));
  CHECK_FALSE(ampc::spectral_radius_below(a, 0.947f));
  CHECK(std::abs(ampc::spectral_radius(a, 1e-6f) - 0.9486833f) <= 1e-5f);
}

}  // namespace core_stability_test
