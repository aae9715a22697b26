#include <ampc/qp/qp.hpp>

#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

namespace qp_warm_start_test {

// Warm starts: along perturbed sequences (constant H with resolve, changing H with solve,
// changing A) the warm-started result equals the cold one; stale or wrong working sets still
// give the right answer; reset() forgets the working set.

namespace {

enum class Change { Gradient, Hessian, Rows };

struct SequenceStats {
  long warm_iterations = 0;
  long cold_iterations = 0;
  int constrained_steps = 0;
};

/// Random walk of a feasible problem: g drifts, the bounds move with a point x_f that stays
/// feasible (bounds shift by Δx_f, rows by A Δx_f, so widths and equalities are kept), and per
/// @p change H or a row of A drifts too; 5 % of the steps jump. The warm solver keeps its
/// working set; the cold one is reset before every solve.
template <int Nv, int Nc>
SequenceStats run_sequence(std::uint64_t seed, int steps, Change change) {
  ampc::test::GeneratorOptions options;
  options.infeasible_probability = 0.0;
  options.equality_probability = 0.05;
  ampc::test::ProblemGenerator<Nv, Nc, double> random(seed, options);
  ampc::QpProblem<Nv, Nc> p;
  (void)random.next(p);
  const ampc::Matrix<Nv, Nv> H0 = p.H;
  ampc::ActiveSetSolver<Nv, Nc> warm;
  ampc::ActiveSetSolver<Nv, Nc> cold;
  const auto& first = cold.solve(p);
  REQUIRE(first.status == ampc::QpStatus::Success);
  ampc::Vector<Nv> xf = first.x;  // a feasible point of the first problem
  REQUIRE(warm.set_hessian(p.H) == ampc::QpStatus::Success);
  SequenceStats stats;
  const auto shift = [](auto& lo, auto& hi, const auto& delta) {
    for (int i = 0; i < lo.size(); ++i) {
      if (std::isfinite(lo(i))) lo(i) += delta(i);
      if (std::isfinite(hi(i))) hi(i) += delta(i);
    }
  };
  for (int k = 0; k < steps; ++k) {
    CAPTURE(k);
    const bool jump = random.uniform() < 0.05;
    const double size = jump ? 1.0 : 0.03;
    for (int i = 0; i < Nv; ++i) p.g(i) += size * (1 + p.g.norm() / Nv) * random.normal();
    ampc::Vector<Nv> dx;
    for (int i = 0; i < Nv; ++i) dx(i) = size * random.normal();
    shift(p.lb, p.ub, dx);
    const ampc::Vector<Nc> row_shift = p.A * dx;
    shift(p.lbA, p.ubA, row_shift);
    xf += dx;
    if (change == Change::Hessian) {
      ampc::Matrix<Nv, Nv> E;
      for (int i = 0; i < Nv; ++i)
        for (int j = 0; j < Nv; ++j) E(i, j) = random.normal();
      p.H = H0 + 0.02 * E.transpose() * E / Nv;
    } else if (change == Change::Rows) {
      const int r = int(random.uniform() * Nc) % Nc;
      ampc::Vector<Nc> moved = ampc::Vector<Nc>::Zero();
      for (int j = 0; j < Nv; ++j) {
        const double delta = 0.01 * random.normal();
        p.A(r, j) += delta;
        moved(r) += delta * xf(j);
      }
      shift(p.lbA, p.ubA, moved);
    }
    const bool new_hessian = change == Change::Hessian;
    const auto warm_result = new_hessian ? warm.solve(p) : warm.resolve(p);
    cold.reset();
    const auto& cold_result = new_hessian ? cold.solve(p) : cold.resolve(p);
    REQUIRE(cold_result.status == ampc::QpStatus::Success);
    REQUIRE(warm_result.status == ampc::QpStatus::Success);
    CHECK(ampc::test::relative_kkt(p, warm_result) <= 1e-8);
    const double scale = 1 + cold_result.x.cwiseAbs().maxCoeff();
    CHECK((warm_result.x - cold_result.x).cwiseAbs().maxCoeff() <= 1e-7 * scale);
    CHECK(warm_result.objective == doctest::Approx(cold_result.objective).epsilon(1e-9));
    stats.warm_iterations += warm_result.iterations;
    stats.cold_iterations += cold_result.iterations;
    stats.constrained_steps += cold_result.active_constraints > 0;
  }
  return stats;
}

}  // namespace

TEST_CASE("warm start: perturbed sequences give the cold result with fewer iterations") {
  for (const Change change : {Change::Gradient, Change::Hessian, Change::Rows}) {
    CAPTURE(static_cast<int>(change));
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const SequenceStats a = run_sequence<8, 12>(seed, 150, change);
      const SequenceStats b = run_sequence<20, 20>(seed + 10, 150, change);
      CHECK(a.constrained_steps > 30);
      CHECK(b.constrained_steps > 30);
      // The warm start must actually be used: it saves working-set changes on these walks.
      CHECK(2 * a.warm_iterations < a.cold_iterations);
      CHECK(2 * b.warm_iterations < b.cold_iterations);
    }
  }
}

TEST_CASE("warm start: an unchanged problem re-solves without a working-set change") {
  ampc::test::GeneratorOptions options;
  options.infeasible_probability = 0.0;
  ampc::test::ProblemGenerator<10, 15, double> random(42, options);
  ampc::ActiveSetSolver<10, 15> solver;
  int constrained = 0;
  for (int n = 0; n < 50; ++n) {
    ampc::QpProblem<10, 15> p;
    (void)random.next(p);
    const auto first = solver.solve(p);
    REQUIRE(first.status == ampc::QpStatus::Success);
    const auto& again = solver.resolve(p);
    REQUIRE(again.status == ampc::QpStatus::Success);
    CHECK(again.iterations == 0);
    CHECK(again.active_constraints == first.active_constraints);
    CHECK((again.x - first.x).cwiseAbs().maxCoeff() <= 1e-12 * (1 + first.x.norm()));
    constrained += first.active_constraints > 0;
  }
  CHECK(constrained > 25);
}

TEST_CASE("refactor path: solve() (Cholesky factor only) equals set_hessian() + resolve()") {
  // solve() forms no H⁻¹ (its fast path runs two triangular solves on the factor) and L⁻ᵀ only
  // for a constrained problem; set_hessian() forms both. A resolve() after solve() reuses the
  // factor. The two paths must agree to round-off, constrained or not.
  ampc::test::GeneratorOptions options;
  options.infeasible_probability = 0.0;
  ampc::test::ProblemGenerator<12, 8, double> random(7, options);
  int constrained = 0;
  int unconstrained = 0;
  for (int n = 0; n < 200; ++n) {
    CAPTURE(n);
    ampc::QpProblem<12, 8> p;
    (void)random.next(p);
    if (n % 3 == 0) {  // every third problem unconstrained: the fast path of both
      p.lb.setConstant(-ampc::infinity<>);
      p.ub.setConstant(ampc::infinity<>);
      p.lbA.setConstant(-ampc::infinity<>);
      p.ubA.setConstant(ampc::infinity<>);
    }
    ampc::ActiveSetSolver<12, 8> refactored;
    ampc::ActiveSetSolver<12, 8> preset;
    const auto by_solve = refactored.solve(p);
    REQUIRE(preset.set_hessian(p.H) == ampc::QpStatus::Success);
    const auto by_resolve = preset.resolve(p);
    REQUIRE(by_solve.status == ampc::QpStatus::Success);
    REQUIRE(by_resolve.status == ampc::QpStatus::Success);
    const double scale = 1 + by_resolve.x.cwiseAbs().maxCoeff();
    CHECK((by_solve.x - by_resolve.x).cwiseAbs().maxCoeff() <= 1e-12 * scale);
    CHECK(by_solve.active_constraints == by_resolve.active_constraints);
    CHECK(ampc::test::relative_kkt(p, by_solve) <= 1e-9);
    (by_resolve.active_constraints > 0 ? constrained : unconstrained) += 1;
    // A new gradient on the reused factor (neither L⁻ᵀ nor H⁻¹ necessarily formed).
    p.g = -p.g;
    const auto again = refactored.resolve(p);
    const auto again_preset = preset.resolve(p);
    REQUIRE(again.status == ampc::QpStatus::Success);
    CHECK((again.x - again_preset.x).cwiseAbs().maxCoeff() <=
          1e-12 * (1 + again_preset.x.cwiseAbs().maxCoeff()));
  }
  CHECK(constrained > 40);
  CHECK(unconstrained > 20);
}

TEST_CASE("warm start: stale and wrong working sets still solve correctly") {
  ampc::ActiveSetSolver<3, 2> warm;
  ampc::ActiveSetSolver<3, 2> cold;
  ampc::QpProblem<3, 2> p;
  p.lb.setConstant(-1);
  p.ub.setConstant(1);
  p.A << 1, 1, 0, 0, 1, 1;
  p.lbA << -1.5, -1.5;
  p.ubA << 1.5, 1.5;
  const auto compare = [&](const ampc::QpProblem<3, 2>& problem) {
    const auto& w = warm.solve(problem);
    cold.reset();
    const auto& c = cold.solve(problem);
    REQUIRE(w.status == c.status);
    if (c.status == ampc::QpStatus::Success) {
      CHECK((w.x - c.x).norm() <= 1e-12);
      CHECK(ampc::test::relative_kkt(problem, w) <= 1e-12);
    }
    return w.active_constraints;
  };
  p.g << -10, -10, -10;  // upper sides active
  CHECK(compare(p) >= 2);
  SUBCASE("the opposite sides become active") {
    p.g << 10, 10, 10;
    CHECK(compare(p) >= 2);
  }
  SUBCASE("the active sides are removed") {
    p.ub.setConstant(ampc::infinity<double>);
    p.ubA.setConstant(ampc::infinity<double>);
    CHECK(compare(p) == 0);
  }
  SUBCASE("active rows turn into equalities elsewhere") {
    p.lbA << 0.5, -0.5;
    p.ubA = p.lbA;
    CHECK(compare(p) >= 2);
  }
  SUBCASE("the rows change under the working set") {
    p.A << 1, 0, 1, 1, -1, 0;
    CHECK(compare(p) >= 1);
  }
  SUBCASE("an infeasible problem in between") {
    ampc::QpProblem<3, 2> bad = p;
    bad.lbA(0) = 5;
    CHECK(warm.solve(bad).status == ampc::QpStatus::Infeasible);
    CHECK(warm.working_set_size() == 0);
    CHECK(compare(p) >= 2);
  }
}

TEST_CASE("warm start: a wrong working set with the same normals (sides swapped)") {
  // Solve with every upper side active, then a problem where those sides are far from active
  // and the lower sides are: the warm start must drop all members (negative multipliers) and
  // find the new set.
  ampc::test::GeneratorOptions options;
  options.infeasible_probability = 0.0;
  ampc::test::ProblemGenerator<20, 20, double> random(9, options);
  ampc::ActiveSetSolver<20, 20> warm;
  ampc::ActiveSetSolver<20, 20> cold;
  for (int n = 0; n < 100; ++n) {
    ampc::QpProblem<20, 20> p;
    (void)random.next(p);
    REQUIRE(warm.solve(p).status == ampc::QpStatus::Success);
    p.g = -p.g;
    const auto& w = warm.solve(p);
    const auto& c = cold.solve(p);
    cold.reset();
    REQUIRE(w.status == ampc::QpStatus::Success);
    REQUIRE(c.status == ampc::QpStatus::Success);
    CHECK((w.x - c.x).cwiseAbs().maxCoeff() <= 1e-7 * (1 + c.x.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("warm start: reset forgets the working set") {
  ampc::QpProblem<2, 0> p;
  p.g << -5, -5;
  p.ub << 1, 1;
  ampc::ActiveSetSolver<2, 0> solver;
  const int cold_iterations = solver.solve(p).iterations;
  CHECK(cold_iterations == 2);
  CHECK(solver.working_set_size() == 2);
  CHECK(solver.resolve(p).iterations == 0);
  solver.reset();
  CHECK(solver.working_set_size() == 0);
  CHECK(solver.resolve(p).iterations == cold_iterations);
  // A new Hessian keeps the working set (re-added on the new factor): no change needed.
  p.H << 2, 0.5, 0.5, 1;
  CHECK(solver.solve(p).iterations == 0);
  CHECK((solver.result().x - ampc::Vector<2>(1, 1)).norm() <= 1e-12);
}

}  // namespace qp_warm_start_test
