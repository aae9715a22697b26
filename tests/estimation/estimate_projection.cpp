// EstimateProjection (estimation/estimate_projection.hpp): the covariance-weighted projection
// onto G z ≤ h against its closed form for one active half-space and against a brute-force
// enumeration of active sets (dynamic-size Eigen, independent of the QP solver); the statuses
// for an empty set, bad numbers and a non-positive-definite P; UnscentedKalmanFilter::set_state
// with a projected estimate.
#include "estimation_test_support.hpp"

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace estimation_estimate_projection_test {

using ampc::EstimationStatus;

namespace {

constexpr int N = 3, Nc = 3;
using Projection = ampc::EstimateProjection<N, Nc>;
using Constraints = Projection::Constraints;
using Vec = ampc::Vector<N>;
using Cov = ampc::Matrix<N, N>;
const double k_inf = std::numeric_limits<double>::infinity();
const double k_nan = std::numeric_limits<double>::quiet_NaN();

/// The minimizer of (z − ẑ)ᵀP⁻¹(z − ẑ) over G z ≤ h by enumerating the active sets: for each
/// subset S the equality-constrained minimizer z_S = ẑ − P G_Sᵀ (G_S P G_Sᵀ)⁻¹ (G_S ẑ − h_S);
/// the optimum is the feasible z_S of least objective. Dynamic-size, for any N, Nc ≤ 16.
Eigen::VectorXd brute_force(const Eigen::MatrixXd& G, const Eigen::VectorXd& h,
                            const Eigen::VectorXd& z, const Eigen::MatrixXd& P) {
  const int rows = static_cast<int>(G.rows());
  const Eigen::MatrixXd P_inv = P.inverse();
  Eigen::VectorXd best = z;
  double best_cost = k_inf;
  for (unsigned mask = 0; mask < (1u << rows); ++mask) {
    std::vector<int> active;
    for (int r = 0; r < rows; ++r) {
      if (mask & (1u << r)) active.push_back(r);
    }
    Eigen::VectorXd candidate = z;
    if (!active.empty()) {
      Eigen::MatrixXd Gs(active.size(), G.cols());
      Eigen::VectorXd hs(active.size());
      for (std::size_t i = 0; i < active.size(); ++i) {
        Gs.row(i) = G.row(active[i]);
        hs(i) = h(active[i]);
      }
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(Gs * P * Gs.transpose());
      if (!lu.isInvertible()) continue;
      candidate = z - P * Gs.transpose() * lu.solve(Gs * z - hs);
    }
    bool feasible = true;
    for (int r = 0; r < rows; ++r) {
      if (std::isinf(h(r))) continue;  // +∞: no constraint
      feasible = feasible && G.row(r).dot(candidate) - h(r) <= 1e-9 * (1.0 + std::abs(h(r)));
    }
    if (!feasible) continue;
    const double cost = (candidate - z).dot(P_inv * (candidate - z));
    if (cost < best_cost) {
      best_cost = cost;
      best = candidate;
    }
  }
  return best;
}

Cov random_spd(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  const Cov a = Cov::NullaryExpr([&] { return normal(rng); });
  return a * a.transpose() + 0.1 * Cov::Identity();
}

/// (z − ẑ)ᵀP⁻¹(z − ẑ) by the dynamic-size LU.
double weighted_distance(const Vec& z, const Vec& z_hat, const Cov& P) {
  const Eigen::VectorXd dz = z - z_hat;
  return dz.dot(Eigen::MatrixXd(P).fullPivLu().solve(dz));
}

}  // namespace

TEST_CASE("EstimateProjection: one active half-space has the closed form") {
  // Minimize (z − ẑ)ᵀP⁻¹(z − ẑ) s.t. g z = h: stationarity P⁻¹(z − ẑ) + λ gᵀ = 0 gives
  // z = ẑ − λ P gᵀ, and g z = h gives λ = (g ẑ − h) / (g P gᵀ) > 0 when ẑ violates the row.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Projection projection;
  for (int trial = 0; trial < 50; ++trial) {
    CAPTURE(trial);
    Constraints c;
    c.G = ampc::Matrix<Nc, N>::NullaryExpr([&] { return normal(rng); });
    c.h << normal(rng), k_inf, k_inf;  // rows 2 and 3 are no constraint
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    const Cov P = random_spd(rng);
    const Eigen::Matrix<double, 1, N> g = c.G.row(0);
    Vec z = 2.0 * Vec::NullaryExpr([&] { return normal(rng); });
    if (g.dot(z) <= c.h(0)) z += (c.h(0) - g.dot(z) + 0.5) / g.squaredNorm() * g.transpose();
    REQUIRE(g.dot(z) > c.h(0));
    const double lambda = (g.dot(z) - c.h(0)) / g.dot(P * g.transpose());
    const Vec expected = z - lambda * P * g.transpose();
    REQUIRE(projection.project(z, P) == EstimationStatus::Success);
    CHECK((projection.projected() - expected).norm() <= 1e-12 * (1.0 + z.norm()));
    CHECK(std::abs(g.dot(projection.projected()) - c.h(0)) <= 1e-12 * (1.0 + z.norm()));
    CHECK(projection.active_rows() == 1);
  }
  SUBCASE("uncorrelated coordinates stay, correlated ones move with the constrained one") {
    Constraints c;
    c.G.row(0) << 1.0, 0.0, 0.0;  // z₁ ≤ 1
    c.h << 1.0, k_inf, k_inf;
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    Cov P = Cov::Zero();
    P.topLeftCorner<2, 2>() << 4.0, 1.0, 1.0, 2.0;  // z₂ correlated with z₁, z₃ not
    P(2, 2) = 3.0;
    const Vec z(3.0, -1.0, 0.7);
    REQUIRE(projection.project(z, P) == EstimationStatus::Success);
    // λ = (3 − 1)/4, z̃ = ẑ − λ P e₁ = (3 − 2, −1 − 0.5, 0.7).
    CHECK(std::abs(projection.projected()(0) - 1.0) <= 1e-15);
    CHECK(std::abs(projection.projected()(1) + 1.5) <= 1e-15);
    CHECK(projection.projected()(2) == 0.7);
  }
}

TEST_CASE("EstimateProjection: random sets against the brute-force enumeration of active sets") {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> offset(-1.0, 1.0);
  Projection projection;  // kept across the problems of a set: warm-started projections
  int active_counts[Nc + 1] = {0, 0, 0, 0};
  double worst = 0.0;
  for (int set = 0; set < 20; ++set) {
    Constraints c;
    c.G = ampc::Matrix<Nc, N>::NullaryExpr([&] { return normal(rng); });
    c.h = ampc::Vector<Nc>::NullaryExpr([&] { return offset(rng); });
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    for (int trial = 0; trial < 30; ++trial) {
      CAPTURE(set);
      CAPTURE(trial);
      const Cov P = random_spd(rng);
      const Vec z = 3.0 * Vec::NullaryExpr([&] { return normal(rng); });
      REQUIRE(projection.project(z, P) == EstimationStatus::Success);
      const Vec& zt = projection.projected();
      const Eigen::VectorXd reference = brute_force(c.G, c.h, z, P);
      const double error = (zt - reference).norm() / (1.0 + reference.norm());
      worst = std::max(worst, error);
      CHECK(error <= 1e-9);
      CHECK(c.contains(zt, 1e-9));
      // Optimality without the reference: no feasible point is closer (the reference is one).
      CHECK(weighted_distance(zt, z, P) <= weighted_distance(reference, z, P) * (1 + 1e-9) + 1e-12);
      ++active_counts[projection.active_rows()];
      if (c.contains(z)) CHECK(zt == z);
    }
  }
  MESSAGE("active rows 0/1/2/3: " << active_counts[0] << "/" << active_counts[1] << "/"
                                  << active_counts[2] << "/" << active_counts[3] << "; worst error "
                                  << worst);
  CHECK(active_counts[0] > 0);
  CHECK(active_counts[1] > 0);
  CHECK(active_counts[2] > 0);
}

TEST_CASE("EstimateProjection: two active rows against the KKT conditions") {
  // z₁ + z₂ ≤ 1 and z₁ − z₂ ≤ 0 with P = I: from ẑ = (3, 0.5) both bind, z̃ = (0.5, 0.5),
  // λ = (GGᵀ)⁻¹(Gẑ − h) = diag(½, ½)(2.5, 2.5) = (1.25, 1.25) > 0; z₃ is free and stays.
  Projection projection;
  Constraints c;
  c.G << 1.0, 1.0, 0.0,  //
      1.0, -1.0, 0.0,    //
      0.0, 0.0, 0.0;
  c.h << 1.0, 0.0, k_inf;
  REQUIRE(projection.configure(c) == EstimationStatus::Success);
  const Vec z(3.0, 0.5, -2.0);
  REQUIRE(projection.project(z, Cov::Identity()) == EstimationStatus::Success);
  CHECK((projection.projected() - Vec(0.5, 0.5, -2.0)).norm() <= 1e-14);
  CHECK(projection.active_rows() == 2);
  // With P stretched along z₂ the same ẑ is projected along it: only the first row binds
  // (λ₁ = (3.5 − 1)/(1 + 100) and z̃₁ = 3 − λ₁ ≤ z̃₂ = 0.5 − 100 λ₁ fails), brute force decides.
  Cov P = Cov::Identity();
  P(1, 1) = 100.0;
  REQUIRE(projection.project(z, P) == EstimationStatus::Success);
  const Eigen::VectorXd reference = brute_force(c.G, c.h, z, P);
  CHECK((projection.projected() - reference).norm() <= 1e-12);
  CHECK(c.contains(projection.projected(), 1e-12));
}

TEST_CASE("EstimateProjection: inside the set nothing changes") {
  Projection projection;
  Constraints c;
  c.G = Cov::Identity();
  c.h << 1.0, 2.0, 3.0;
  REQUIRE(projection.configure(c) == EstimationStatus::Success);
  const Vec z(1.0, -5.0, 2.999);  // z₁ on its bound: inside
  REQUIRE(projection.project(z, 2.0 * Cov::Identity()) == EstimationStatus::Success);
  CHECK(projection.projected() == z);
  CHECK(projection.active_rows() == 0);
  // P is not even looked at when ẑ is inside (documented: one product G ẑ).
  REQUIRE(projection.project(z, -Cov::Identity()) == EstimationStatus::Success);
  CHECK(projection.projected() == z);
}

TEST_CASE("EstimateProjection: empty sets, bad numbers and bad covariances get a status") {
  Projection projection;
  const Vec z(0.3, -0.2, 0.1);
  const Cov P = Cov::Identity();
  CHECK(projection.project(z, P) == EstimationStatus::NotConfigured);
  CHECK(projection.projected() == z);

  SUBCASE("z₁ ≤ −1 and −z₁ ≤ −1: empty") {
    Constraints c;
    c.G.row(0) << 1.0, 0.0, 0.0;
    c.G.row(1) << -1.0, 0.0, 0.0;
    c.h << -1.0, -1.0, k_inf;
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    CHECK(projection.project(z, P) == EstimationStatus::ConstraintsInfeasible);
    CHECK(projection.projected() == z);
    CHECK(projection.active_rows() == 0);
    const Vec left(-3.0, 1.0, 1.0);  // satisfies the first row, violates the second
    std::mt19937 rng(3);
    CHECK(projection.project(left, random_spd(rng)) == EstimationStatus::ConstraintsInfeasible);
    CHECK(projection.projected() == left);
  }
  SUBCASE("a zero row with h < 0: empty") {
    Constraints c;
    c.G.row(0) << 1.0, 0.0, 0.0;
    c.h << 0.0, -0.5, k_inf;  // 0ᵀz ≤ −0.5
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    CHECK(projection.project(z, P) == EstimationStatus::ConstraintsInfeasible);
    CHECK(projection.projected() == z);
  }
  SUBCASE("NaN or Inf ẑ or P: NonFiniteInput, finite output") {
    Constraints c;
    c.G.row(0) << 1.0, 0.0, 0.0;
    c.h << 0.0, k_inf, k_inf;
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    const Vec z_nan(k_nan, 0.0, 0.0);
    CHECK(projection.project(z_nan, P) == EstimationStatus::NonFiniteInput);
    CHECK(projection.projected().allFinite());
    CHECK(projection.project(Vec(k_inf, 0.0, 0.0), P) == EstimationStatus::NonFiniteInput);
    CHECK(projection.projected().allFinite());
    Cov P_nan = P;
    P_nan(1, 2) = P_nan(2, 1) = k_nan;
    CHECK(projection.project(z, P_nan) == EstimationStatus::NonFiniteInput);
    CHECK(projection.projected() == z);
    // Still usable afterwards.
    CHECK(projection.project(z, P) == EstimationStatus::Success);
    CHECK(projection.projected() == Vec(0.0, -0.2, 0.1));
  }
  SUBCASE("P not positive definite: CovarianceNotPositiveDefinite") {
    Constraints c;
    c.G.row(0) << 1.0, 0.0, 0.0;
    c.h << 0.0, k_inf, k_inf;
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    Cov indefinite = P;
    indefinite(2, 2) = -1.0;
    CHECK(projection.project(z, indefinite) == EstimationStatus::CovarianceNotPositiveDefinite);
    CHECK(projection.projected() == z);
    Cov singular = P;
    singular(0, 0) = 0.0;
    CHECK(projection.project(z, singular) == EstimationStatus::CovarianceNotPositiveDefinite);
    CHECK(projection.projected() == z);
  }
  SUBCASE("configure refuses non-finite G, NaN or −∞ h, and keeps what it had") {
    Constraints good;
    good.G.row(0) << 1.0, 0.0, 0.0;
    good.h << 0.0, k_inf, k_inf;  // +∞: no constraint, valid
    CHECK(good.is_valid());
    REQUIRE(projection.configure(good) == EstimationStatus::Success);
    Constraints bad = good;
    bad.G(1, 2) = k_nan;
    CHECK(projection.configure(bad) == EstimationStatus::InvalidParameters);
    bad = good;
    bad.G(2, 0) = k_inf;
    CHECK(projection.configure(bad) == EstimationStatus::InvalidParameters);
    bad = good;
    bad.h(1) = -k_inf;
    CHECK(projection.configure(bad) == EstimationStatus::InvalidParameters);
    bad = good;
    bad.h(2) = k_nan;
    CHECK(projection.configure(bad) == EstimationStatus::InvalidParameters);
    CHECK(projection.is_configured());
    CHECK(projection.constraints().G == good.G);
    CHECK(projection.project(z, P) == EstimationStatus::Success);
    CHECK(projection.projected()(0) == 0.0);
  }
  SUBCASE("a row whose norm overflows does not hide a violated row (found by fuzzing)") {
    // Row 1 is 0ᵀz ≤ −1.06, an empty set. The QP solver's scaled violation test did not see it
    // beside row 0, whose norm overflows, and reported Success at ẑ; the projection re-checks.
    const double big = std::numeric_limits<double>::max();
    Constraints c;
    c.G << 1e300, big, big,  //
        0.0, 0.0, 0.0,       //
        1.37254901960784, -0.509803921568627, 1.62352941176471;
    c.h << big, -1.05882352941176, -0.258823529411765;
    REQUIRE(projection.configure(c) == EstimationStatus::Success);
    const EstimationStatus status = projection.project(Vec::Zero(), P);
    CHECK(status != EstimationStatus::Success);
    CHECK(projection.projected() == Vec::Zero());
  }
  CHECK(ampc::to_string(EstimationStatus::ConstraintsInfeasible) ==
        std::string("ConstraintsInfeasible"));
}

TEST_CASE("UnscentedKalmanFilter::set_state replaces the estimate and keeps the covariance") {
  // x = [position; gain θ; offset], f = [0.9 p + θ u + offset; θ; offset], y = p.
  const auto f = [](const Vec& x, const ampc::Vector<1>& u) {
    return Vec(0.9 * x(0) + x(1) * u(0) + x(2), x(1), x(2));
  };
  const auto h = [](const Vec& x, const ampc::Vector<1>&) { return ampc::Vector<1>(x(0)); };
  auto ukf = ampc::make_unscented_kalman_filter<3, 1, 1>(f, h);
  REQUIRE(ukf.configure(1e-4 * Cov::Identity(), ampc::Matrix<1, 1>(1e-2)) ==
          EstimationStatus::Success);
  Cov P0 = Cov::Identity();
  P0(0, 1) = P0(1, 0) = 0.5;
  REQUIRE(ukf.reset(Vec(0.0, 2.0, 0.0), P0) == EstimationStatus::Success);
  REQUIRE(ampc::succeeded(ukf.step(ampc::Vector<1>(1.0), ampc::Vector<1>(1.0))));

  // The gain may not exceed 1.5: project and write the projected estimate back.
  Projection projection;
  Constraints c;
  c.G.row(0) << 0.0, 1.0, 0.0;
  c.h << 1.5, k_inf, k_inf;
  REQUIRE(projection.configure(c) == EstimationStatus::Success);
  const Vec before = ukf.state();
  const Cov covariance = ukf.covariance();
  REQUIRE(before(1) > 1.5);
  REQUIRE(projection.project(before, covariance) == EstimationStatus::Success);
  REQUIRE(ukf.set_state(projection.projected()) == EstimationStatus::Success);
  CHECK(ukf.state() == projection.projected());
  CHECK(std::abs(ukf.state()(1) - 1.5) <= 1e-12);
  CHECK(ukf.covariance() == covariance);

  const Vec bad(0.0, k_nan, 0.0);
  CHECK(ukf.set_state(bad) == EstimationStatus::NonFiniteInput);
  CHECK(ukf.state() == projection.projected());
  CHECK(ukf.set_state(Vec(k_inf, 0.0, 0.0)) == EstimationStatus::NonFiniteInput);
  CHECK(ukf.state() == projection.projected());
  // The filter goes on from the written estimate: its prediction is f of it.
  const Vec written = ukf.state();
  REQUIRE(ampc::succeeded(ukf.predict(ampc::Vector<1>(0.0))));
  CHECK((ukf.state() - f(written, ampc::Vector<1>(0.0))).norm() <= 1e-12);
}

}  // namespace estimation_estimate_projection_test
