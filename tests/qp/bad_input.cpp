#include <ampc/qp/qp.hpp>

#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

#include <cmath>
#include <limits>
#include <string_view>

namespace qp_bad_input_test {

// Bad input gets a clear status and a finite, documented point; the iteration limit is honoured.

namespace {

template <typename Scalar>
ampc::QpProblem<3, 2, Scalar> good_problem() {
  ampc::QpProblem<3, 2, Scalar> p;
  p.H << 4, 1, 0, 1, 3, Scalar(0.5), 0, Scalar(0.5), 2;
  p.g << -1, 2, -3;
  p.A << 1, 1, 1, 1, -1, 0;
  p.lbA << -1, -ampc::infinity<Scalar>;
  p.ubA << 1, Scalar(0.5);
  p.lb.setConstant(-2);
  p.ub.setConstant(2);
  return p;
}

template <int Nv, int Nc, typename Scalar>
void check_failure_point(const ampc::QpResult<Nv, Nc, Scalar>& r) {
  CHECK(r.x.isZero(0));
  CHECK(r.bound_multipliers.isZero(0));
  CHECK(r.constraint_multipliers.isZero(0));
  CHECK(r.objective == Scalar(0));
}

}  // namespace

static_assert(std::string_view(ampc::to_string(ampc::QpStatus::Success)) == "Success");
static_assert(std::string_view(ampc::to_string(ampc::QpStatus::NumericalIssue)) ==
              "NumericalIssue");

TEST_CASE("bad input: every status has its own name") {
  const ampc::QpStatus all[] = {ampc::QpStatus::Success,       ampc::QpStatus::MaxIterations,
                                ampc::QpStatus::Infeasible,    ampc::QpStatus::NonConvex,
                                ampc::QpStatus::NotConfigured, ampc::QpStatus::NonFiniteInput,
                                ampc::QpStatus::InvalidInput,  ampc::QpStatus::NumericalIssue};
  for (const auto a : all) {
    for (const auto b : all) {
      CHECK((a == b) == (std::string_view(ampc::to_string(a)) == ampc::to_string(b)));
    }
  }
}

TEST_CASE_TEMPLATE(
    "bad input: NaN/Inf in H, g, A or bounds is NonFiniteInput, a wrong-sign infinity or an "
    "asymmetric H InvalidInput",
    Scalar, double, float) {
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar inf = ampc::infinity<Scalar>;
  ampc::ActiveSetSolver<3, 2, Scalar> solver;
  REQUIRE(solver.solve(good_problem<Scalar>()).status == ampc::QpStatus::Success);
  const auto expect = [&](const ampc::QpProblem<3, 2, Scalar>& p, ampc::QpStatus expected) {
    const auto& r = solver.solve(p);
    CHECK(r.status == expected);
    check_failure_point(r);
    // The solver recovers on the next good problem.
    CHECK(solver.solve(good_problem<Scalar>()).status == ampc::QpStatus::Success);
  };
  for (const Scalar bad : {nan, inf, -inf}) {
    auto p = good_problem<Scalar>();
    p.H(1, 2) = p.H(2, 1) = bad;
    expect(p, ampc::QpStatus::NonFiniteInput);
    p = good_problem<Scalar>();
    p.g(1) = bad;
    expect(p, ampc::QpStatus::NonFiniteInput);
    p = good_problem<Scalar>();
    p.A(1, 0) = bad;
    expect(p, ampc::QpStatus::NonFiniteInput);
  }
  auto p = good_problem<Scalar>();
  p.lb(0) = nan;
  expect(p, ampc::QpStatus::NonFiniteInput);
  p = good_problem<Scalar>();
  p.ubA(1) = nan;
  expect(p, ampc::QpStatus::NonFiniteInput);
  p = good_problem<Scalar>();
  p.lb(2) = inf;  // x ≥ +∞ is not a bound
  expect(p, ampc::QpStatus::InvalidInput);
  p = good_problem<Scalar>();
  p.ubA(0) = -inf;
  expect(p, ampc::QpStatus::InvalidInput);
  p = good_problem<Scalar>();
  p.H(0, 1) += Scalar(0.1);  // asymmetric
  expect(p, ampc::QpStatus::InvalidInput);
}

TEST_CASE_TEMPLATE("bad input: crossed bounds are Infeasible", Scalar, double, float) {
  ampc::ActiveSetSolver<3, 2, Scalar> solver;
  auto p = good_problem<Scalar>();
  p.lb(1) = 1;
  p.ub(1) = Scalar(0.9);
  const auto& r = solver.solve(p);
  CHECK(r.status == ampc::QpStatus::Infeasible);
  CHECK(r.x.allFinite());
  CHECK(r.max_violation >= Scalar(0.05));
  p = good_problem<Scalar>();
  p.lbA(0) = Scalar(1.5);
  CHECK(solver.solve(p).status == ampc::QpStatus::Infeasible);
}

TEST_CASE_TEMPLATE("bad input: non-positive-definite H is NonConvex", Scalar, double, float) {
  ampc::ActiveSetSolver<3, 2, Scalar> solver;
  auto p = good_problem<Scalar>();
  SUBCASE("indefinite") {
    p.H(2, 2) = -1;
  }
  SUBCASE("singular positive semidefinite") {
    p.H << 1, 1, 0, 1, 1, 0, 0, 0, 1;
  }
  SUBCASE("numerically singular") {
    p.H << 1, 0, 0, 0, 1, 0, 0, 0, std::numeric_limits<Scalar>::epsilon();
  }
  SUBCASE("zero") {
    p.H.setZero();
  }
  CHECK(solver.set_hessian(p.H) == ampc::QpStatus::NonConvex);
  CHECK_FALSE(solver.has_hessian());
  const auto& r = solver.solve(p);
  CHECK(r.status == ampc::QpStatus::NonConvex);
  check_failure_point(r);
  // resolve() after a rejected Hessian has nothing to work with.
  CHECK(solver.resolve(good_problem<Scalar>()).status == ampc::QpStatus::NotConfigured);
}

TEST_CASE("bad input: no Hessian yet, or invalid settings") {
  ampc::ActiveSetSolver<3, 2> fresh;
  CHECK_FALSE(fresh.has_hessian());
  CHECK(fresh.result().status == ampc::QpStatus::NotConfigured);
  CHECK(fresh.resolve(good_problem<double>()).status == ampc::QpStatus::NotConfigured);
  CHECK(fresh.result().status == ampc::QpStatus::NotConfigured);

  ampc::QpSettings<double> settings;
  CHECK(settings.is_valid());
  SUBCASE("no iterations") {
    settings.max_iterations = 0;
  }
  SUBCASE("negative tolerance") {
    settings.dual_tolerance = -1;
  }
  SUBCASE("zero primal tolerance") {
    settings.primal_tolerance = 0;
  }
  SUBCASE("NaN tolerance") {
    settings.dependency_tolerance = std::nan("");
  }
  SUBCASE("dependency tolerance of 1") {
    settings.dependency_tolerance = 1;
  }
  CHECK_FALSE(settings.is_valid());
  ampc::ActiveSetSolver<3, 2> solver(settings);
  const auto& r = solver.solve(good_problem<double>());
  CHECK(r.status == ampc::QpStatus::InvalidInput);
  check_failure_point(r);
  solver.set_settings(ampc::QpSettings<double>{});
  CHECK(solver.resolve(good_problem<double>()).status == ampc::QpStatus::Success);
}

TEST_CASE_TEMPLATE("bad input: the iteration limit gives MaxIterations and a flagged point", Scalar,
                   double, float) {
  // Pulled far outside a box in 4 variables: the optimum needs 4 working-set changes.
  ampc::QpProblem<4, 1, Scalar> p;
  p.g << -10, 20, -30, 40;
  p.lb.setConstant(-1);
  p.ub.setConstant(1);
  p.A << 1, 1, 1, 1;
  p.lbA << -3;
  p.ubA << 3;
  ampc::QpSettings<Scalar> settings;
  settings.max_iterations = 2;
  ampc::ActiveSetSolver<4, 1, Scalar> limited(settings);
  const auto& r = limited.solve(p);
  CHECK(r.status == ampc::QpStatus::MaxIterations);
  CHECK(r.iterations == 2);
  CHECK(r.x.allFinite());
  CHECK(r.max_violation > Scalar(1));  // flagged: x is not yet feasible
  // x holds the constraints of its working set: the sides whose multipliers are non-zero.
  CHECK(r.active_constraints == 2);
  for (int i = 0; i < 4; ++i) {
    if (r.bound_multipliers(i) < 0) CHECK(r.x(i) == doctest::Approx(1.0));
    if (r.bound_multipliers(i) > 0) CHECK(r.x(i) == doctest::Approx(-1.0));
  }
  CHECK(r.objective == doctest::Approx(double(p.objective(r.x))).epsilon(1e-5));
  CHECK(limited.working_set_size() == 0);

  ampc::ActiveSetSolver<4, 1, Scalar> unlimited;
  const auto& full = unlimited.solve(p);
  REQUIRE(full.status == ampc::QpStatus::Success);
  CHECK(full.iterations == 4);
  CHECK((full.x - ampc::Vector<4, Scalar>(1, -1, 1, -1)).norm() <= Scalar(1e-5));
}

TEST_CASE("bad input: kkt_residual of a non-finite point is infinite") {
  ampc::QpProblem<2, 1> p;
  ampc::QpResult<2, 1> r;
  CHECK(ampc::kkt_residual(p, r) == 0.0);  // x = 0 is optimal for the default problem
  r.x(0) = std::nan("");
  CHECK(ampc::kkt_residual(p, r) == ampc::infinity<double>);
  r.x(0) = 0;
  r.constraint_multipliers(0) = ampc::infinity<double>;
  CHECK(ampc::kkt_residual(p, r) == ampc::infinity<double>);
}

// Found by fuzzing (fuzz/corpus/qp_solver/regression_objective_overflow): g near the overflow
// threshold gives a finite x0 = −H⁻¹g but an infinite objective gᵀx0/2. Such a g is outside the
// numeric domain, which the fast path does not need (its answer is exact or an overflow); inside
// it, a tiny H still makes x0 = −H⁻¹g huge and the objective overflow.
TEST_CASE("bad input: an objective that overflows is NumericalIssue, not Success with ±Inf") {
  ampc::QpProblem<2, 0> p;
  p.H.setIdentity();
  p.g.setConstant(1e308);
  p.lb.setConstant(-ampc::infinity<double>);
  p.ub.setConstant(ampc::infinity<double>);
  ampc::ActiveSetSolver<2, 0> solver;
  CHECK(solver.solve(p).status == ampc::QpStatus::NumericalIssue);
  check_failure_point(solver.result());
  p.H = 1e-150 * ampc::Matrix<2, 2>::Identity();
  p.g.setConstant(1e150);  // x0 = −1e300, gᵀx0 = −2e450
  const auto& r = solver.solve(p);
  CHECK(r.status == ampc::QpStatus::NumericalIssue);
  check_failure_point(r);
}

// Found by fuzzing (regression_badly_scaled_row): a duplicated row with a 1e172 coefficient on a
// variable fixed by lb == ub is infeasible. Its norm squared overflows, which used to make the
// row's scaled violation 0 (never a candidate) and the result a wrong Success.
TEST_CASE("bad input: a row whose squared norm overflows is still checked (Infeasible)") {
  const double inf = ampc::infinity<double>;
  ampc::QpProblem<4, 3> p;
  p.H << 18.3205074971165, -7.68166089965398, -6.45259515570934, 3.35114186851211,
      -7.68166089965398, 9.37822376009227, 1.59723183391003, -7.93633217993079, -6.45259515570934,
      1.59723183391003, 6.26459054209919, -1.79100346020761, 3.35114186851211, -7.93633217993079,
      -1.79100346020761, 17.9086043829296;
  p.g << 10, -1.45098039215686, 7.33333333333333, -4.11764705882353;
  const double huge = -2.85970131860854e+172;
  p.A << 0.505882352941176, huge, 1.54117647058824, 0.741176470588235,  //
      0.505882352941176, huge, 1.54117647058824, 0.741176470588235,     //
      0, -0.2, -1, -1.8;
  p.lbA << -8.50980392156863, -8.50980392156863, -inf;
  p.ubA << -1.13725490196078, -1.13725490196078, inf;
  p.lb << -inf, 4.66666666666667, -0.509803921568627, -4.49019607843137;
  p.ub << -0.666666666666667, 4.66666666666667, inf, -1.86274509803922;
  ampc::ActiveSetSolver<4, 3> solver;
  // The coefficient is outside the numeric domain (the solver's row norms are scaled since this
  // fix, so the check would hold anyway).
  CHECK(solver.solve(p).status == ampc::QpStatus::InvalidInput);
  // Scaled down by 1e171 the same structure is an ordinary feasible problem, solved.
  p.A(0, 1) = p.A(1, 1) = huge * 1e-172;
  CHECK(solver.solve(p).status == ampc::QpStatus::Success);
}

// Found by fuzzing (regression_huge_row_small_entry): an equality row with a −4.8e148
// coefficient on a variable the solution puts at ≈ 0. The solver's x is accurate to round-off
// (that entry is −1.1e-16 instead of ≈ −6e-149), which the huge coefficient turns into an aᵀx
// residual of 5e132 — the residual of the exact solution rounded to doubles, not an error. The
// contract measures it against ‖a‖₁‖x‖∞ε; the feasible set itself is checked by distance.
TEST_CASE("bad input: a huge coefficient meeting a tiny entry of x is still Success") {
  const double inf = ampc::infinity<double>;
  ampc::QpProblem<4, 3> p;
  p.H << 28, 27, 27, 27, 27, 28, 27, 27, 27, 27, 28, 27, 27, 27, 27, 37;
  p.g.setConstant(10);
  const double huge = -4.75296851134266e+148;
  p.A << 3, 3, -3, 0,  //
      3, 3, 0, huge,   //
      3, 3, 0, -3;
  p.lbA << -3.90196078431373, 6.70567443252722e-77, -4.56862745098039;
  p.ubA << -3.07843137254902, 6.70567443252722e-77, 5.43137254901961;
  // (The fuzzer's bound was −1.6e-190, outside the numeric domain; −1.6e-150 is the same case.)
  p.lb << -inf, 1, -1.6456093131914e-150, -inf;
  p.ub << inf, 8.33333333333333, -1.6456093131914e-150, inf;
  ampc::ActiveSetSolver<4, 3> solver;
  const auto& r = solver.solve(p);
  REQUIRE(r.status == ampc::QpStatus::Success);
  // The huge row pins x₄ to (3x₁ + 3x₂)/4.75e148 ≈ 0: its distance to the row's plane is tiny.
  const double distance = std::abs(p.A.row(1).dot(r.x) - p.lbA(1)) / p.A.row(1).norm();
  CHECK(distance <= 1e-15);
  const double eps = std::numeric_limits<double>::epsilon();
  const double x_scale = r.x.lpNorm<Eigen::Infinity>();
  for (int i = 0; i < 3; ++i) {
    const double ax = p.A.row(i).dot(r.x);
    const double slack =
        1e-9 * (1 + std::abs(p.ubA(i))) + 16 * eps * p.A.row(i).lpNorm<1>() * x_scale;
    CHECK(ax <= p.ubA(i) + slack);
    CHECK(ax >= p.lbA(i) - slack);
  }
  // The other rows and bounds: x₁ = 1 at its bound, row 1 active.
  CHECK(r.x(1) == doctest::Approx(1.0));
  CHECK(3 * r.x(0) + 3 * r.x(1) - 3 * r.x(2) == doctest::Approx(-3.07843137254902));
}

// A row pinned at DBL_MAX makes the primal step length violation / ‖z‖² overflow to inf: the
// step is refused as a NumericalIssue before x changes. (Fuzzing found the NaN variant of this
// step, which the solver took as blocked by no member and so removed member −1 from an empty
// factorization, an out-of-bounds write: fuzz/corpus/qp_solver/regression_overflowing_step.)
// DBL_MAX is outside the numeric domain now; a tiny row pinned at a huge value inside it
// overflows the same step.
TEST_CASE("bad input: a row bound at DBL_MAX overflows the step: NumericalIssue, x = 0") {
  const double big = std::numeric_limits<double>::max();
  ampc::QpProblem<2, 1> p;
  p.H.setIdentity();
  p.g.setZero();
  p.A << 0.5, 0.5;
  p.lbA << big;
  p.ubA << big;
  p.lb.setConstant(-ampc::infinity<double>);
  p.ub.setConstant(ampc::infinity<double>);
  ampc::ActiveSetSolver<2, 1> solver;
  CHECK(solver.solve(p).status == ampc::QpStatus::InvalidInput);
  p.A << 1e-150, 1e-150;  // ‖z‖² = 2e-300, so violation / ‖z‖² = 5e450 = inf
  p.lbA << 1e151;
  p.ubA << 1e151;
  const auto& r = solver.solve(p);
  CHECK(r.status == ampc::QpStatus::NumericalIssue);
  CHECK(r.x.isZero(0));  // a failure without a point returns x = 0
  // The solver stays usable: an ordinary row next is solved.
  p.A << 0.5, 0.5;
  p.lbA << 1.0;
  p.ubA << 1.0;
  const auto& ok = solver.solve(p);
  REQUIRE(ok.status == ampc::QpStatus::Success);
  CHECK(ok.x(0) == doctest::Approx(1.0));
  CHECK(ok.x(1) == doctest::Approx(1.0));
}

// Found by fuzzing (regression_free_row_nan_product): a row of 2.1e291 and 2.7e276 at x ≈ ±1e141
// evaluates to −∞ + ∞ = NaN. Against a free row that is harmless (Success); against a finite
// side it hid the row from the iteration's scores and from max_violation, and the result was
// Success with the side violated. Success is now certified on every side, NaN failing. Such
// rows are outside the numeric domain now (inside it, aᵀx of Nv ≤ 2^16 terms cannot overflow):
// both are refused before the solver looks at them.
TEST_CASE("bad input: a row value of inf - inf is refused outside the numeric domain") {
  const double inf = ampc::infinity<double>;
  ampc::QpProblem<2, 1> p;
  p.H.setIdentity();
  p.g.setZero();
  p.A << 1e300, 1e300;  // at x = (1e10, −1e10): 1e310 − 1e310 = ∞ − ∞ (exactly 0)
  p.lb << 1e10, -1e10;
  p.ub = p.lb;
  p.lbA << 1.0;  // so the exact row value 0 violates it
  p.ubA << inf;
  ampc::ActiveSetSolver<2, 1> solver;
  const auto& r = solver.solve(p);
  CHECK(r.status == ampc::QpStatus::InvalidInput);
  check_failure_point(r);
  p.lbA << -inf;  // a free row
  CHECK(solver.solve(p).status == ampc::QpStatus::InvalidInput);
  p.A << 1e150, 1e150;  // inside: 1e160 − 1e160 = 0 exactly, the finite side is violated
  p.lbA << 1.0;
  const auto& inside = solver.solve(p);
  CHECK(inside.status == ampc::QpStatus::Infeasible);
  CHECK(std::isfinite(inside.max_violation));
}

// The shape of defect 14 (found through EstimateProjection): a row whose norm overflows
// (1e300, DBL_MAX, DBL_MAX) scores every violation as 0 and hid the violated zero row beside it;
// the solver returned Success with max_violation = 1.06. The certificate of every side catches it.
TEST_CASE("bad input: a row norm that overflows never gives Success with a violated side") {
  const double inf = ampc::infinity<double>;
  const double big = std::numeric_limits<double>::max();
  ampc::QpProblem<3, 3> p;
  p.H.setIdentity();
  p.g.setZero();
  p.A << 1e300, big, big,  //
      0, 0, 0,             // 0 ≤ −1.06: an empty set
      1, 1, 1;
  p.lbA.setConstant(-inf);
  p.ubA << big, -1.06, 1;
  p.lb.setConstant(-inf);
  p.ub.setConstant(inf);
  ampc::ActiveSetSolver<3, 3> solver;
  const auto& r = solver.solve(p);
  CHECK(r.status == ampc::QpStatus::InvalidInput);  // outside the numeric domain
  CHECK(std::isfinite(r.max_violation));
  // At the top of the domain the row's norm is finite and the empty set is found.
  p.A.row(0).setConstant(ampc::NumericDomain<double>::max_magnitude);
  p.ubA(0) = ampc::NumericDomain<double>::max_magnitude;
  const auto& inside = solver.solve(p);
  CHECK(inside.status == ampc::QpStatus::Infeasible);
  CHECK(std::isfinite(inside.max_violation));
}

// The numeric domain (docs/robustness.md): just inside it the contract holds, just outside it
// every entry point refuses with InvalidInput and changes nothing (Hessian, warm start). g, A
// and the bounds are checked when the dual iteration needs them, here a constrained problem (the
// unconstrained fast path is exact for any finite data and does not look).
TEST_CASE_TEMPLATE("numeric domain: the edges of H, g, A and the bounds", Scalar, double, float) {
  using Domain = ampc::NumericDomain<Scalar>;
  const Scalar big = Domain::max_magnitude, tiny = Domain::min_magnitude;
  const Scalar inf = ampc::infinity<Scalar>;
  // The limits follow the type: M² keeps 2^16 of headroom, m is the smallest normal number.
  CHECK(big * big <= std::numeric_limits<Scalar>::max() / Scalar(65536));
  CHECK(tiny == std::numeric_limits<Scalar>::min());
  CHECK(ampc::in_numeric_domain(ampc::Vector<4, Scalar>(big, -tiny, 0, inf)));
  CHECK_FALSE(ampc::in_numeric_domain(ampc::Vector<1, Scalar>(std::nextafter(big, inf))));
  CHECK_FALSE(ampc::in_numeric_domain(ampc::Vector<1, Scalar>(-std::nextafter(tiny, Scalar(0)))));
  CHECK_FALSE(
      ampc::in_numeric_domain(ampc::Vector<1, Scalar>(std::numeric_limits<Scalar>::denorm_min())));

  // Just inside: a problem scaled to the top of the domain (H and A at M, g = M·(…)) and one
  // with entries at the bottom (bounds and coefficients at m) are solved, KKT to the usual
  // tolerance.
  ampc::ActiveSetSolver<3, 2, Scalar> solver;
  ampc::QpProblem<3, 2, Scalar> top = good_problem<Scalar>();
  top.H *= big / Scalar(4);
  top.A *= big;
  top.lbA(0) = -big;
  top.ubA(0) = big;
  const auto& r_top = solver.solve(top);
  REQUIRE(r_top.status == ampc::QpStatus::Success);
  CHECK(ampc::test::relative_kkt(top, r_top) <= ampc::test::kkt_tolerance<Scalar>());
  ampc::QpProblem<3, 2, Scalar> bottom = good_problem<Scalar>();
  bottom.A(1, 1) = -tiny;
  bottom.lb(2) = tiny;
  bottom.ubA(1) = tiny;
  const auto& r_bottom = solver.solve(bottom);
  REQUIRE(r_bottom.status == ampc::QpStatus::Success);
  CHECK(ampc::test::relative_kkt(bottom, r_bottom) <= ampc::test::kkt_tolerance<Scalar>());

  // Just outside: the next representable number beyond either edge, in each part of the data.
  const Scalar above = std::nextafter(big, inf), below = std::nextafter(tiny, Scalar(0));
  ampc::ActiveSetSolver<3, 2, Scalar> warm;
  ampc::QpProblem<3, 2, Scalar> p = good_problem<Scalar>();
  p.lb(0) = Scalar(0.5);  // an active bound: a non-empty working set to keep
  REQUIRE(warm.set_hessian(p.H) == ampc::QpStatus::Success);
  const auto reference = warm.resolve(p);
  REQUIRE(reference.status == ampc::QpStatus::Success);
  REQUIRE(warm.working_set_size() > 0);
  const int working_set = warm.working_set_size();
  const auto refused = [&](auto change) {
    ampc::QpProblem<3, 2, Scalar> q = p;
    change(q);
    CHECK(warm.resolve(q).status == ampc::QpStatus::InvalidInput);
    check_failure_point(warm.result());
    CHECK(warm.solve(q).status == ampc::QpStatus::InvalidInput);
    CHECK(warm.working_set_size() == working_set);
    CHECK(warm.has_hessian());
  };
  refused([&](auto& q) { q.g(1) = above; });
  refused([&](auto& q) { q.g(1) = -below; });
  refused([&](auto& q) { q.A(0, 2) = above; });
  refused([&](auto& q) { q.A(1, 0) = below; });
  refused([&](auto& q) { q.lb(1) = -above; });
  refused([&](auto& q) { q.ub(2) = below; });
  refused([&](auto& q) { q.lbA(0) = below; });
  refused([&](auto& q) { q.ubA(1) = above; });
  // H: resolve() ignores it, solve() and set_hessian() refuse it.
  ampc::QpProblem<3, 2, Scalar> q = p;
  q.H(0, 0) = above;
  CHECK(warm.solve(q).status == ampc::QpStatus::InvalidInput);
  ampc::Matrix<3, 3, Scalar> H = p.H;
  H(1, 1) = above;
  CHECK(warm.set_hessian(H) == ampc::QpStatus::InvalidInput);
  H = p.H;
  H(0, 2) = H(2, 0) = below;
  CHECK(warm.set_hessian(H) == ampc::QpStatus::InvalidInput);
  CHECK(warm.has_hessian());
  CHECK(warm.working_set_size() == working_set);
  // Nothing changed but the factorization of the same H (solve() refactorizes before it looks
  // at g, A and the bounds): the next in-domain call is the same solve, warm.
  const auto& again = warm.resolve(p);
  REQUIRE(again.status == ampc::QpStatus::Success);
  CHECK((again.x - reference.x).cwiseAbs().maxCoeff() <=
        100 * std::numeric_limits<Scalar>::epsilon());
  CHECK(again.iterations == 0);
}

}  // namespace qp_bad_input_test
