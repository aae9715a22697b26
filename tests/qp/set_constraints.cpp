#include <ampc/qp/qp.hpp>

#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

namespace qp_set_constraints_test {

// set_constraints() fixes A as set_hessian() fixes H: resolve() of the vectors alone then equals
// the whole-problem resolve() bit for bit, a refused A changes nothing, and a whole problem with
// another A sets it.

namespace {

constexpr int Nv = 10;
constexpr int Nc = 12;
using Solver = ampc::ActiveSetSolver<Nv, Nc>;
using Problem = ampc::QpProblem<Nv, Nc>;

/// A sequence of random problems that share H and A (g and the bounds differ).
std::vector<Problem> shared_matrix_sequence(std::uint64_t seed, int count) {
  ampc::test::GeneratorOptions options;
  options.infeasible_probability = 0.0;
  ampc::test::ProblemGenerator<Nv, Nc, double> random(seed, options);
  std::vector<Problem> problems(static_cast<std::size_t>(count));
  for (auto& p : problems) (void)random.next(p);
  for (auto& p : problems) {
    p.H = problems.front().H;
    p.A = problems.front().A;
  }
  return problems;
}

void require_same(const Solver::Result& a, const Solver::Result& b) {
  REQUIRE(a.status == b.status);
  CHECK(a.iterations == b.iterations);
  CHECK(a.active_constraints == b.active_constraints);
  CHECK(a.x == b.x);
  CHECK(a.constraint_multipliers == b.constraint_multipliers);
  CHECK(a.bound_multipliers == b.bound_multipliers);
}

}  // namespace

TEST_CASE("set_constraints: resolve of the vectors equals resolve of the whole problem") {
  const auto problems = shared_matrix_sequence(3, 120);
  Solver whole;
  Solver vectors_only;
  REQUIRE(whole.set_hessian(problems.front().H) == ampc::QpStatus::Success);
  REQUIRE(vectors_only.set_hessian(problems.front().H) == ampc::QpStatus::Success);
  REQUIRE(vectors_only.set_constraints(problems.front().A) == ampc::QpStatus::Success);
  int constrained = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    CAPTURE(k);
    const auto expected = whole.resolve(problems[k]);
    const auto& got = vectors_only.resolve(problems[k].vectors());
    require_same(got, expected);
    // The bounds come from problems with other rows, so some of these are infeasible.
    if (got.status != ampc::QpStatus::Success) continue;
    CHECK(ampc::test::relative_kkt(problems[k], got) <= ampc::test::kkt_tolerance<double>());
    constrained += got.active_constraints > 0;
  }
  CHECK(constrained > 30);
}

TEST_CASE("set_constraints: resolve of the vectors needs a Hessian and, with rows, an A") {
  const Problem p = shared_matrix_sequence(5, 1).front();
  Solver solver;
  CHECK(solver.resolve(p.vectors()).status == ampc::QpStatus::NotConfigured);
  REQUIRE(solver.set_hessian(p.H) == ampc::QpStatus::Success);
  CHECK(solver.resolve(p.vectors()).status == ampc::QpStatus::NotConfigured);
  REQUIRE(solver.set_constraints(p.A) == ampc::QpStatus::Success);
  CHECK(solver.resolve(p.vectors()).status == ampc::QpStatus::Success);

  // Without rows there is no A to set.
  ampc::ActiveSetSolver<3, 0> bounds_only;
  ampc::QpProblem<3, 0> q;
  q.g << 1, -2, 3;
  q.ub.setConstant(1.0);
  REQUIRE(bounds_only.set_hessian(q.H) == ampc::QpStatus::Success);
  const auto& r = bounds_only.resolve(q.vectors());
  REQUIRE(r.status == ampc::QpStatus::Success);
  CHECK(r.x == ampc::Vector<3>(-1, 1, -3));
}

TEST_CASE("set_constraints: a refused A changes nothing") {
  const auto problems = shared_matrix_sequence(9, 2);
  Solver solver;
  REQUIRE(solver.set_hessian(problems[0].H) == ampc::QpStatus::Success);
  REQUIRE(solver.set_constraints(problems[0].A) == ampc::QpStatus::Success);
  const auto before = solver.resolve(problems[0].vectors());
  REQUIRE(before.status == ampc::QpStatus::Success);
  const int working_set = solver.working_set_size();

  ampc::Matrix<Nc, Nv> bad = problems[0].A;
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(solver.set_constraints(bad) == ampc::QpStatus::NonFiniteInput);
  bad(1, 2) = std::numeric_limits<double>::infinity();
  CHECK(solver.set_constraints(bad) == ampc::QpStatus::NonFiniteInput);
  bad(1, 2) = 4 * ampc::NumericDomain<double>::max_magnitude;  // finite, outside the domain
  CHECK(solver.set_constraints(bad) == ampc::QpStatus::InvalidInput);
  CHECK(solver.working_set_size() == working_set);

  // The A that was set still solves, from the working set it left.
  const auto& again = solver.resolve(problems[0].vectors());
  REQUIRE(again.status == ampc::QpStatus::Success);
  CHECK(again.iterations == 0);
  CHECK(again.active_constraints == before.active_constraints);
  CHECK((again.x - before.x).cwiseAbs().maxCoeff() <= 1e-12 * (1 + before.x.norm()));
}

TEST_CASE("set_constraints: a whole problem with another A sets it; NaN in it is refused") {
  ampc::test::GeneratorOptions options;
  options.infeasible_probability = 0.0;
  ampc::test::ProblemGenerator<Nv, Nc, double> random(17, options);
  Solver solver;
  int constrained = 0;
  for (int n = 0; n < 60; ++n) {
    CAPTURE(n);
    Problem p;
    (void)random.next(p);
    const auto& got = solver.solve(p);  // H and A differ every time
    Solver fresh;
    const auto& expected = fresh.solve(p);
    REQUIRE(got.status == expected.status);
    if (got.status != ampc::QpStatus::Success) continue;
    const double scale = 1 + expected.x.cwiseAbs().maxCoeff();
    CHECK((got.x - expected.x).cwiseAbs().maxCoeff() <= 1e-9 * scale);
    // resolve() of the vectors now runs on this problem's A.
    const auto& vectors_only = solver.resolve(p.vectors());
    CHECK((vectors_only.x - expected.x).cwiseAbs().maxCoeff() <= 1e-9 * scale);
    constrained += expected.active_constraints > 0;
  }
  CHECK(constrained > 15);

  Problem p;
  (void)random.next(p);
  REQUIRE(solver.solve(p).status == ampc::QpStatus::Success);
  p.A(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(solver.resolve(p).status == ampc::QpStatus::NonFiniteInput);
}

}  // namespace qp_set_constraints_test
