#pragma once
#include <ampc/qp/qp.hpp>

#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

#include <cstdint>

// Seeded randomized suite: ≥ 10,000 problems (2–20 variables, 0–40 rows, mixed bounds,
// equalities, duplicated rows, sides tight at the generating point, some infeasible by
// construction), each checked against the KKT conditions and — for ≤ 6 variables and ≤ 8 rows —
// against brute-force enumeration of active sets. Every problem is solved twice: by a solver
// that carries its working set over from the previous, unrelated problem (a stale warm start)
// and by a reset one; both must agree.

namespace ampc::test::randomized {

// The ASan+UBSan build runs 1/8 of the problems (ampc::test::sanitized_build); the normal
// build runs all.
inline constexpr int scale_down = ampc::test::sanitized_build ? 8 : 1;

struct Tally {
  int problems = 0;
  int infeasible = 0;
  Tally& operator+=(const Tally& other) {
    problems += other.problems;
    infeasible += other.infeasible;
    return *this;
  }
};

// Problems per size in the normal build (the ASan build runs 1/scale_down of each).
inline constexpr int small_counts[] = {400, 600, 600, 600, 400, 300};
inline constexpr int large_counts[] = {1200, 1000, 1200, 1200, 1200, 1200};
inline constexpr int float_counts[] = {400, 400};
inline constexpr int total_count = [] {
  int sum = 0;
  for (int c : small_counts) sum += c;
  for (int c : large_counts) sum += c;
  for (int c : float_counts) sum += c;
  return sum;
}();
static_assert(total_count >= 10000, "the issue asks for at least 10,000 random problems");

template <int Nv, int Nc, typename Scalar = double>
Tally run_suite(std::uint64_t seed, int count, bool brute,
                ampc::test::GeneratorOptions options = {}) {
  using Problem = ampc::QpProblem<Nv, Nc, Scalar>;
  ampc::test::ProblemGenerator<Nv, Nc, Scalar> generator(seed, options);
  ampc::ActiveSetSolver<Nv, Nc, Scalar> stale;
  ampc::ActiveSetSolver<Nv, Nc, Scalar> cold;
  const Scalar tol = ampc::test::kkt_tolerance<Scalar>();
  Problem p;
  Tally tally;
  for (int n = 0; n < count / scale_down; ++n) {
    const ampc::test::Construction construction = generator.next(p);
    const bool feasible = construction == ampc::test::Construction::Feasible;
    CAPTURE(Nv);
    CAPTURE(Nc);
    CAPTURE(n);
    CAPTURE(static_cast<int>(construction));
    cold.reset();
    const auto cold_result = cold.solve(p);
    const auto& warm_result = stale.solve(p);
    ++tally.problems;
    CHECK(cold_result.x.allFinite());
    CHECK(warm_result.x.allFinite());
    if (feasible) {
      REQUIRE(cold_result.status == ampc::QpStatus::Success);
      REQUIRE(warm_result.status == ampc::QpStatus::Success);
      CHECK(ampc::test::relative_kkt(p, cold_result) <= tol);
      CHECK(ampc::test::relative_kkt(p, warm_result) <= tol);
      const Scalar x_scale = Scalar(1) + cold_result.x.cwiseAbs().maxCoeff();
      CHECK((warm_result.x - cold_result.x).cwiseAbs().maxCoeff() <= Scalar(1e3) * tol * x_scale);
      CHECK(std::abs(cold_result.objective - p.objective(cold_result.x)) <=
            tol * (Scalar(1) + std::abs(cold_result.objective)));
      CHECK(cold_result.max_violation <= Scalar(10) * tol * x_scale);
    } else {
      ++tally.infeasible;
      CHECK(cold_result.status == ampc::QpStatus::Infeasible);
      CHECK(warm_result.status == ampc::QpStatus::Infeasible);
      CHECK(cold_result.max_violation > Scalar(0));
    }
    if (brute) {
      const ampc::test::BruteForce reference = ampc::test::brute_force(p);
      CHECK(reference.feasible == feasible);
      if (reference.feasible && cold_result.status == ampc::QpStatus::Success) {
        const double scale = 1 + reference.x.cwiseAbs().maxCoeff();
        const Eigen::VectorXd x = cold_result.x.template cast<double>();
        CHECK((x - reference.x).cwiseAbs().maxCoeff() <= 100 * double(tol) * scale);
        CHECK(std::abs(double(cold_result.objective) - reference.objective) <=
              double(tol) * (1 + std::abs(reference.objective)) * scale);
      }
    }
  }
  return tally;
}

/// Every problem ran, and a share of them was infeasible by construction.
inline void check_tally(const Tally& tally, const int (&counts)[6]) {
  int expected = 0;
  for (int c : counts) expected += c / scale_down;
  CHECK(tally.problems == expected);
  CHECK(tally.infeasible * 20 >= tally.problems);
}

inline ampc::test::GeneratorOptions brute_force_options(int max_finite_groups) {
  ampc::test::GeneratorOptions options;
  options.max_finite_groups = max_finite_groups;
  return options;
}

}  // namespace ampc::test::randomized
