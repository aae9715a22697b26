#include <ampc/qp/qp.hpp>

#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

#include <cmath>
#include <numbers>

namespace qp_degenerate_test {

// Degenerate QPs: linearly dependent active constraints, duplicated rows, zero-width bounds,
// more active constraints than variables, zero rows. Each is checked against the hand solution,
// the KKT conditions and the brute-force enumeration.

namespace {

template <int Nv, int Nc>
const ampc::QpResult<Nv, Nc>& solve_and_check(ampc::ActiveSetSolver<Nv, Nc>& solver,
                                              const ampc::QpProblem<Nv, Nc>& p) {
  const auto& r = solver.solve(p);
  REQUIRE(r.status == ampc::QpStatus::Success);
  CHECK(ampc::test::relative_kkt(p, r) <= 1e-12);
  CHECK(r.active_constraints <= Nv);
  const auto reference = ampc::test::brute_force(p);
  REQUIRE(reference.feasible);
  CHECK((r.x - reference.x).cwiseAbs().maxCoeff() <= 1e-10);
  return r;
}

}  // namespace

TEST_CASE("degenerate: three active rows in two variables, one the sum of the others") {
  // x1 ≥ 1, x2 ≥ 1 and x1 + x2 ≥ 2 all hold with equality at the optimum (1, 1).
  ampc::QpProblem<2, 3> p;
  p.A << 1, 0, 0, 1, 1, 1;
  p.lbA << 1, 1, 2;
  ampc::ActiveSetSolver<2, 3> solver;
  for (const double pull : {0.0, 3.0}) {  // g ≥ 0 pulls x towards the origin
    p.g << pull, pull;
    const auto& r = solve_and_check(solver, p);
    CHECK((r.x - ampc::Vector<2>(1, 1)).norm() <= 1e-12);
  }
}

TEST_CASE("degenerate: duplicated rows") {
  ampc::ActiveSetSolver<2, 3> solver;
  ampc::QpProblem<2, 3> p;
  SUBCASE("identical inequality rows") {
    p.A << 1, 1, 1, 1, 1, 1;
    p.lbA << 2, 2, 2;
    const auto& r = solve_and_check(solver, p);
    CHECK((r.x - ampc::Vector<2>(1, 1)).norm() <= 1e-12);
    // The multipliers of copies are not unique; their sum is: Hx + g = (1, 1) = Σλ (1, 1).
    CHECK(r.constraint_multipliers.sum() == doctest::Approx(1.0));
  }
  SUBCASE("the tighter of two copies decides") {
    p.A << 1, 1, 1, 1, 2, 2;  // x1 + x2 ≥ 2, x1 + x2 ≥ 3, 2 x1 + 2 x2 ≥ 5
    p.lbA << 2, 3, 5;
    const auto& r = solve_and_check(solver, p);
    CHECK((r.x - ampc::Vector<2>(1.5, 1.5)).norm() <= 1e-12);
    CHECK(r.constraint_multipliers(0) == 0.0);
  }
  SUBCASE("consistent duplicated and scaled equalities") {
    p.A << 1, -1, 1, -1, 3, -3;  // x1 − x2 = 1 three times
    p.lbA << 1, 1, 3;
    p.ubA = p.lbA;
    p.g << -1, -1;
    const auto& r = solve_and_check(solver, p);
    CHECK((r.x - ampc::Vector<2>(1.5, 0.5)).norm() <= 1e-12);
  }
  SUBCASE("a row that duplicates a bound") {
    p.A << 1, 0, 0, 0, 0, 0;
    p.lbA << 2, -1, -1;
    p.ubA << ampc::infinity<double>, 1, 1;
    p.lb << 2, -ampc::infinity<double>;
    const auto& r = solve_and_check(solver, p);
    CHECK((r.x - ampc::Vector<2>(2, 0)).norm() <= 1e-12);
  }
}

TEST_CASE("degenerate: zero-width bounds and rows are equalities") {
  // min ½‖x‖² − Σx with x3 fixed at 2 and x1 − x2 = 0.5: x = (1.25, 0.75, 2),
  // Hx + g = (0.25, −0.25, 1) = 0.25·(1, −1, 0) + (0, 0, 1).
  ampc::QpProblem<3, 1> p;
  p.g << -1, -1, -1;
  p.A << 1, -1, 0;
  p.lbA << 0.5;
  p.ubA << 0.5;
  p.lb << -5, -5, 2;
  p.ub << 5, 5, 2;
  ampc::ActiveSetSolver<3, 1> solver;
  const auto& r = solve_and_check(solver, p);
  CHECK((r.x - ampc::Vector<3>(1.25, 0.75, 2)).norm() <= 1e-12);
  CHECK(r.constraint_multipliers(0) == doctest::Approx(0.25));
  CHECK((r.bound_multipliers - ampc::Vector<3>(0, 0, 1)).norm() <= 1e-12);

  // Fixing every variable leaves one feasible point.
  p.lb << 1, 0.5, 2;
  p.ub = p.lb;
  const auto& fixed = solve_and_check(solver, p);
  CHECK((fixed.x - p.lb).norm() <= 1e-12);
}

TEST_CASE("degenerate: more active constraints than variables at a vertex") {
  // Six rows aᵢᵀ(x − v) ≥ 0 with normals at 20°…70° form a cone with apex v; the unconstrained
  // minimizer v − (3, 3) lies outside and −∇f(v) ∝ (−1, −1) is inside the normal cone: x* = v.
  // Bounds x ≥ v pass through the same point, so 8 sides are active in 2 variables.
  constexpr int rows = 6;
  ampc::QpProblem<2, rows> p;
  const ampc::Vector<2> v(1, 2);
  for (int i = 0; i < rows; ++i) {
    const double angle = (20.0 + 10.0 * i) * std::numbers::pi / 180.0;
    p.A.row(i) << std::cos(angle), std::sin(angle);
    p.lbA(i) = p.A.row(i).dot(v);
  }
  p.lb = v;
  ampc::ActiveSetSolver<2, rows> solver;
  for (const double h12 : {0.0, 0.4, -0.7}) {
    p.H << 1, h12, h12, 1;
    p.g = -p.H * (v - ampc::Vector<2>(3, 3));
    const auto& r = solve_and_check(solver, p);
    CHECK((r.x - v).norm() <= 1e-12);
  }
}

TEST_CASE("degenerate: heavily degenerate random vertices terminate without cycling") {
  // 40 random rows and all 12 bounds pass through one point x_f; g pulls away from it in a
  // random direction, so the optimum is x_f or a face through it with many zero multipliers.
  ampc::test::ProblemGenerator<12, 40, double> random(7);
  ampc::ActiveSetSolver<12, 40> solver;
  for (int n = 0; n < 200; ++n) {
    CAPTURE(n);
    ampc::QpProblem<12, 40> p;
    (void)random.next(p);
    ampc::Vector<12> xf;
    for (int i = 0; i < 12; ++i) xf(i) = random.normal();
    for (int r = 0; r < 40; ++r) {
      p.lbA(r) = p.A.row(r).dot(xf);
      p.ubA(r) = ampc::infinity<double>;
    }
    p.lb = xf;
    p.ub.setConstant(ampc::infinity<double>);
    for (int i = 0; i < 12; ++i) p.g(i) = 10 * random.normal();
    const auto& r = solver.solve(p);
    REQUIRE(r.status == ampc::QpStatus::Success);
    CHECK(r.iterations <= 4 * (12 + 40));
    CHECK(ampc::test::relative_kkt(p, r) <= 1e-10);
  }
}

TEST_CASE("degenerate: zero rows are ignored when their range contains 0") {
  ampc::QpProblem<2, 2> p;
  p.A << 0, 0, 1, 1;
  p.lbA << -1, 1;
  p.ubA << 1, ampc::infinity<double>;
  ampc::ActiveSetSolver<2, 2> solver;
  const auto& r = solve_and_check(solver, p);
  CHECK((r.x - ampc::Vector<2>(0.5, 0.5)).norm() <= 1e-12);
  CHECK(r.constraint_multipliers(0) == 0.0);
}

}  // namespace qp_degenerate_test
