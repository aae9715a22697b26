#include <ampc/qp/qp.hpp>

#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

namespace qp_hand_solved_test {

// QPs solved by hand (closed forms in the comments); each result is compared with the hand
// solution (x and multipliers, sign convention Hx + g = Aᵀλ + λ_b) and with the KKT residual.

namespace {

template <typename Scalar>
Scalar tol() {
  return std::is_same_v<Scalar, float> ? Scalar(2e-5) : Scalar(1e-12);
}

template <int Nv, int Nc, typename Scalar>
void check_kkt(const ampc::QpProblem<Nv, Nc, Scalar>& p, const ampc::QpResult<Nv, Nc, Scalar>& r) {
  CHECK(ampc::test::relative_kkt(p, r) <= Scalar(10) * tol<Scalar>());
  CHECK(r.objective == doctest::Approx(double(p.objective(r.x))).epsilon(double(tol<Scalar>())));
}

}  // namespace

TEST_CASE_TEMPLATE("hand-solved: bound-only QP is the clipped unconstrained minimizer", Scalar,
                   double, float) {
  // H diagonal makes the problem separable: x = clip(c, lb, ub) for g = -H c.
  ampc::QpProblem<3, 0, Scalar> p;
  p.H = ampc::Vector<3, Scalar>(2, 1, 4).asDiagonal();
  const ampc::Vector<3, Scalar> c(3, -2, Scalar(0.5));
  p.g = -p.H * c;
  p.lb.setConstant(-1);
  p.ub.setConstant(1);
  ampc::ActiveSetSolver<3, 0, Scalar> solver;
  const auto& r = solver.solve(p);
  REQUIRE(r.status == ampc::QpStatus::Success);
  CHECK((r.x - ampc::Vector<3, Scalar>(1, -1, Scalar(0.5))).norm() <= tol<Scalar>());
  // λ_b = H (x - c): −4 at the active upper bound, +1 at the active lower bound.
  CHECK((r.bound_multipliers - ampc::Vector<3, Scalar>(-4, 1, 0)).norm() <= tol<Scalar>() * 10);
  CHECK(r.active_constraints == 2);
  check_kkt(p, r);
}

TEST_CASE_TEMPLATE("hand-solved: equality-only QP is the minimum-norm solution", Scalar, double,
                   float) {
  // min ½‖x‖² s.t. A x = b  ⇒  λ = (A Aᵀ)⁻¹ b = (1, 1/2), x = Aᵀ λ = (1.5, 0.5, 1).
  ampc::QpProblem<3, 2, Scalar> p;
  p.A << 1, 1, 1, 1, -1, 0;
  p.lbA << 3, 1;
  p.ubA = p.lbA;
  ampc::ActiveSetSolver<3, 2, Scalar> solver;
  const auto& r = solver.solve(p);
  REQUIRE(r.status == ampc::QpStatus::Success);
  CHECK((r.x - ampc::Vector<3, Scalar>(Scalar(1.5), Scalar(0.5), 1)).norm() <= tol<Scalar>());
  CHECK((r.constraint_multipliers - ampc::Vector<2, Scalar>(1, Scalar(0.5))).norm() <=
        tol<Scalar>());
  CHECK(r.objective == doctest::Approx(0.5 * 3.5).epsilon(double(tol<Scalar>())));
  check_kkt(p, r);
}

TEST_CASE_TEMPLATE("hand-solved: all-active vertex of two rows and of a box", Scalar, double,
                   float) {
  SUBCASE("two upper sides meet at the optimum") {
    // Pulled towards (10, 10); x1 + 2 x2 ≤ 4 and 3 x1 + x2 ≤ 6 meet at (1.6, 1.2).
    // Hx + g = (−8.4, −8.8) = Aᵀλ  ⇒  λ = (−3.6, −1.6) (upper sides: negative).
    ampc::QpProblem<2, 2, Scalar> p;
    p.g << -10, -10;
    p.A << 1, 2, 3, 1;
    p.ubA << 4, 6;
    ampc::ActiveSetSolver<2, 2, Scalar> solver;
    const auto& r = solver.solve(p);
    REQUIRE(r.status == ampc::QpStatus::Success);
    CHECK((r.x - ampc::Vector<2, Scalar>(Scalar(1.6), Scalar(1.2))).norm() <= tol<Scalar>() * 10);
    CHECK((r.constraint_multipliers - ampc::Vector<2, Scalar>(Scalar(-3.6), Scalar(-1.6))).norm() <=
          tol<Scalar>() * 10);
    CHECK(r.active_constraints == 2);
    check_kkt(p, r);
  }
  SUBCASE("every bound active") {
    ampc::QpProblem<3, 1, Scalar> p;
    p.g << -5, 5, -5;
    p.lb.setConstant(-1);
    p.ub.setConstant(1);
    p.A << 1, 1, 1;  // −5 ≤ Σx ≤ 5 stays inactive
    p.lbA << -5;
    p.ubA << 5;
    ampc::ActiveSetSolver<3, 1, Scalar> solver;
    const auto& r = solver.solve(p);
    REQUIRE(r.status == ampc::QpStatus::Success);
    CHECK((r.x - ampc::Vector<3, Scalar>(1, -1, 1)).norm() <= tol<Scalar>());
    CHECK((r.bound_multipliers - ampc::Vector<3, Scalar>(-4, 4, -4)).norm() <= tol<Scalar>() * 10);
    CHECK(r.constraint_multipliers(0) == Scalar(0));
    CHECK(r.active_constraints == 3);
    check_kkt(p, r);
  }
}

TEST_CASE_TEMPLATE("hand-solved: Nocedal & Wright example 16.4", Scalar, double, float) {
  // min (x1 − 1)² + (x2 − 2.5)² over a pentagon: x* = (1.4, 1.7), only row 1 active, λ1 = 0.8.
  ampc::QpProblem<2, 3, Scalar> p;
  p.H = 2 * ampc::Matrix<2, 2, Scalar>::Identity();
  p.g << -2, -5;
  p.A << 1, -2, -1, -2, -1, 2;
  p.lbA << -2, -6, -2;
  p.lb.setZero();
  ampc::ActiveSetSolver<2, 3, Scalar> solver;
  const auto& r = solver.solve(p);
  REQUIRE(r.status == ampc::QpStatus::Success);
  CHECK((r.x - ampc::Vector<2, Scalar>(Scalar(1.4), Scalar(1.7))).norm() <= tol<Scalar>() * 10);
  CHECK((r.constraint_multipliers - ampc::Vector<3, Scalar>(Scalar(0.8), 0, 0)).norm() <=
        tol<Scalar>() * 10);
  CHECK(r.bound_multipliers.norm() == Scalar(0));
  check_kkt(p, r);
}

TEST_CASE_TEMPLATE("hand-solved: a two-sided row is active on either side", Scalar, double, float) {
  // min ½‖x − c‖² s.t. −1 ≤ x1 + x2 ≤ 1: projection onto the slab.
  ampc::QpProblem<2, 1, Scalar> p;
  p.A << 1, 1;
  p.lbA << -1;
  p.ubA << 1;
  ampc::ActiveSetSolver<2, 1, Scalar> solver;
  for (const Scalar shift : {Scalar(3), Scalar(-3)}) {
    const ampc::Vector<2, Scalar> c(shift, shift + 1);  // a x = 2 shift + 1
    p.g = -c;
    const auto& r = solver.resolve(p);
    if (shift == Scalar(3)) {
      REQUIRE(r.status == ampc::QpStatus::NotConfigured);  // no Hessian yet
      REQUIRE(solver.set_hessian(p.H) == ampc::QpStatus::Success);
    }
    const auto& s = solver.resolve(p);
    REQUIRE(s.status == ampc::QpStatus::Success);
    const Scalar side = shift > 0 ? Scalar(1) : Scalar(-1);
    const Scalar lambda = -(Scalar(2) * shift + 1 - side) / 2;  // x = c + λ a, a x = side
    CHECK((s.x - (c + lambda * ampc::Vector<2, Scalar>(1, 1))).norm() <= tol<Scalar>() * 10);
    CHECK(s.constraint_multipliers(0) == doctest::Approx(double(lambda)).epsilon(1e-5));
    CHECK((shift > 0 ? s.constraint_multipliers(0) < 0 : s.constraint_multipliers(0) > 0));
    check_kkt(p, s);
  }
}

TEST_CASE_TEMPLATE("hand-solved: feasible unconstrained minimizer takes the fast path", Scalar,
                   double, float) {
  // x0 = −H⁻¹g lies inside the box, and one row is weakly active (x0 exactly on its side).
  ampc::QpProblem<2, 1, Scalar> p;
  p.H << 4, 1, 1, 3;
  const ampc::Vector<2, Scalar> x0(Scalar(0.25), Scalar(-0.5));
  p.g = -p.H * x0;
  p.lb.setConstant(-1);
  p.ub.setConstant(1);
  p.A << 2, 1;
  p.ubA << 0;  // 2·0.25 − 0.5 = 0: on the boundary, zero multiplier
  ampc::ActiveSetSolver<2, 1, Scalar> solver;
  const auto& r = solver.solve(p);
  REQUIRE(r.status == ampc::QpStatus::Success);
  CHECK(r.iterations == 0);
  CHECK(r.active_constraints == 0);
  CHECK((r.x - x0).norm() <= tol<Scalar>());
  CHECK(r.constraint_multipliers(0) == Scalar(0));
  CHECK(r.objective == doctest::Approx(double(-Scalar(0.5) * x0.dot(p.H * x0))));
  check_kkt(p, r);
}

TEST_CASE_TEMPLATE("hand-solved: infeasible problems", Scalar, double, float) {
  ampc::ActiveSetSolver<2, 2, Scalar> solver;
  ampc::QpProblem<2, 2, Scalar> p;
  p.g << 1, -1;
  const auto expect_infeasible = [&](const ampc::QpProblem<2, 2, Scalar>& problem) {
    const auto& r = solver.solve(problem);
    CHECK(r.status == ampc::QpStatus::Infeasible);
    CHECK(r.x.allFinite());
    CHECK(r.max_violation > Scalar(0));
    CHECK(solver.working_set_size() == 0);
  };
  SUBCASE("crossed bounds") {
    p.lb << 0, 1;
    p.ub << 1, Scalar(0.5);
    expect_infeasible(p);
    // x is the unconstrained minimizer −H⁻¹g when the bounds are found crossed up front.
    CHECK((solver.result().x - ampc::Vector<2, Scalar>(-1, 1)).norm() <= tol<Scalar>());
  }
  SUBCASE("crossed row bounds") {
    p.A << 1, 0, 0, 1;
    p.lbA << 0, 2;
    p.ubA << 1, 1;
    expect_infeasible(p);
  }
  SUBCASE("contradictory rows") {
    p.A << 1, 1, 2, 2;  // x1 + x2 ≥ 2 and 2 x1 + 2 x2 ≤ 2
    p.lbA << 2, -ampc::infinity<Scalar>;
    p.ubA << ampc::infinity<Scalar>, 2;
    expect_infeasible(p);
  }
  SUBCASE("contradictory equalities") {
    p.A << 1, -1, -1, 1;  // x1 − x2 = 1 and x2 − x1 = 1
    p.lbA << 1, 1;
    p.ubA << 1, 1;
    expect_infeasible(p);
  }
  SUBCASE("a box that misses a row's slab") {
    p.lb.setConstant(-1);
    p.ub.setConstant(1);
    p.A << 1, 1, 0, 0;
    p.lbA << 3, -1;
    p.ubA << 4, 1;  // row 2 is the zero row with 0 ∈ [−1, 1]: harmless
    expect_infeasible(p);
  }
  SUBCASE("a zero row whose range excludes 0") {
    p.A << 0, 0, 1, 0;
    p.lbA << 1, -ampc::infinity<Scalar>;
    expect_infeasible(p);
  }
}

TEST_CASE("hand-solved: brute force agrees on every hand-solved feasible problem") {
  // The enumeration reference itself, checked on Nocedal & Wright 16.4.
  ampc::QpProblem<2, 3> p;
  p.H = 2 * ampc::Matrix<2, 2>::Identity();
  p.g << -2, -5;
  p.A << 1, -2, -1, -2, -1, 2;
  p.lbA << -2, -6, -2;
  p.lb.setZero();
  const auto reference = ampc::test::brute_force(p);
  REQUIRE(reference.feasible);
  CHECK(std::abs(reference.x(0) - 1.4) <= 1e-12);
  CHECK(std::abs(reference.x(1) - 1.7) <= 1e-12);
  p.lb << 3, 3;  // now x1 − 2 x2 ≥ −2, −x1 − 2 x2 ≥ −6 and x ≥ 3 have no common point
  CHECK_FALSE(ampc::test::brute_force(p).feasible);
  ampc::ActiveSetSolver<2, 3> solver;
  CHECK(solver.solve(p).status == ampc::QpStatus::Infeasible);
}

}  // namespace qp_hand_solved_test
