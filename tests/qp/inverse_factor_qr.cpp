#include <ampc/qp/detail/inverse_factor_qr.hpp>

#include <ampc_test_support.hpp>

#include <Eigen/Cholesky>

#include <random>
#include <vector>

namespace qp_inverse_factor_qr_test {

// The working-set factorization keeps its two invariants through appends and removals:
// J Jᵀ = H⁻¹ (J = L⁻ᵀ Q with Q orthogonal) and Jᵀ N = [R; 0] with R upper triangular, where N
// holds the current normals in order. Both are checked against direct computation.

namespace {

constexpr int n = 6;
using Factor = ampc::detail::InverseFactorQr<n, double>;

void check_invariants(const Factor& f, const ampc::Matrix<n, n>& h_inverse,
                      const std::vector<ampc::Vector<n>>& normals) {
  CHECK((f.J() * f.J().transpose() - h_inverse).norm() <= 1e-12 * h_inverse.norm());
  const int k = f.size();
  REQUIRE(k == static_cast<int>(normals.size()));
  for (int j = 0; j < k; ++j) {
    const ampc::Vector<n> projected = f.J().transpose() * normals[j];
    for (int i = 0; i < n; ++i) {
      const double expected = i <= j ? f.R()(i, j) : 0.0;
      CHECK(std::abs(projected(i) - expected) <= 1e-12 * (1 + normals[j].norm()));
    }
  }
}

}  // namespace

TEST_CASE("inverse factor QR: Givens rotation helper matches Eigen's adjoint rotation") {
  Eigen::JacobiRotation<double> G;
  double r = 0;
  G.makeGivens(3.0, -4.0, &r);
  double x = 3.0, y = -4.0;
  ampc::detail::rotate_pair(G, x, y);
  CHECK(std::abs(x - r) <= 1e-15);
  CHECK(std::abs(y) <= 1e-15);
  ampc::Vector<2> v(0.3, 1.7);
  double a = v(0), b = v(1);
  v.applyOnTheLeft(0, 1, G.adjoint());
  ampc::detail::rotate_pair(G, a, b);
  CHECK(std::abs(a - v(0)) <= 1e-15);
  CHECK(std::abs(b - v(1)) <= 1e-15);
}

TEST_CASE("inverse factor QR: invariants through appends and removals") {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  ampc::Matrix<n, n> M;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = normal(rng);
  const ampc::Matrix<n, n> H = M.transpose() * M + 0.1 * ampc::Matrix<n, n>::Identity();
  const Eigen::LLT<ampc::Matrix<n, n>> llt(H);
  ampc::Matrix<n, n> j0 = ampc::Matrix<n, n>::Identity();
  llt.matrixL().solveInPlace(j0);
  j0.transposeInPlace();
  const ampc::Matrix<n, n> h_inverse = llt.solve(ampc::Matrix<n, n>::Identity());

  Factor f;
  f.reset(j0);
  std::vector<ampc::Vector<n>> normals;
  check_invariants(f, h_inverse, normals);
  ampc::Vector<n> d;
  for (int step = 0; step < n; ++step) {
    ampc::Vector<n> a;
    if (step % 2 == 0) {
      a = ampc::Vector<n>::Unit(step);  // a bound: projected through a row of J
      f.project_unit(step, 1.0, d);
    } else {
      for (int i = 0; i < n; ++i) a(i) = normal(rng);
      f.project(a, d);
    }
    CHECK((d - f.J().transpose() * a).norm() <= 1e-14 * (1 + d.norm()));
    // The primal direction moves along the normal only outside the working set.
    ampc::Vector<n> z;
    f.primal_direction(d, z);
    CHECK(std::abs(a.dot(z) - f.null_space_norm2(d)) <= 1e-12 * (1 + d.squaredNorm()));
    for (const auto& active : normals) CHECK(std::abs(active.dot(z)) <= 1e-12);
    f.append(d, z);
    normals.push_back(a);
    check_invariants(f, h_inverse, normals);
  }
  // Remove from the middle, the front and the back; co-rotated vectors stay J^T v.
  ampc::Vector<n> v;
  for (int i = 0; i < n; ++i) v(i) = normal(rng);
  ampc::Vector<n> co = f.J().transpose() * v;
  for (const int j : {2, 0, 3, 1}) {
    f.remove(j, co);
    normals.erase(normals.begin() + j);
    check_invariants(f, h_inverse, normals);
    CHECK((co - f.J().transpose() * v).norm() <= 1e-12 * (1 + v.norm()));
  }
  // A normal in the span of the working set has no null-space part, and its dual direction
  // reproduces its coefficients.
  const int k = f.size();
  REQUIRE(k == 2);
  const ampc::Vector<2> coefficients(0.7, -1.3);
  const ampc::Vector<n> combination = coefficients(0) * normals[0] + coefficients(1) * normals[1];
  f.project(combination, d);
  CHECK(f.null_space_norm2(d) <= 1e-24 * (1 + d.squaredNorm()));
  ampc::Vector<n> r;
  f.dual_direction(d, r);
  CHECK((r.head<2>() - coefficients).norm() <= 1e-12);
  // R^T y = b solved by forward substitution.
  ampc::Vector<n> b = ampc::Vector<n>::Zero();
  b.head<2>() << 0.5, -2.0;
  ampc::Vector<n> y = ampc::Vector<n>::Zero();
  f.solve_transposed(b, y);
  const Eigen::Matrix2d R = f.R().topLeftCorner<2, 2>();
  CHECK((R.transpose() * y.head<2>() - b.head<2>()).norm() <= 1e-12);
}

}  // namespace qp_inverse_factor_qr_test
