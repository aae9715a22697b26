#include <ampc/qp/qp.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>

#include "qp_test_support.hpp"

#include <array>
#include <limits>
#include <vector>

namespace qp_allocation_test {

// set_hessian, solve, resolve, reset and kkt_residual allocate nothing: proven with a global
// operator-new counter (tests/qp/allocation_counter.cpp) and with Eigen's run-time malloc check
// (EIGEN_RUNTIME_NO_MALLOC, which aborts on any Eigen heap allocation while malloc is disallowed).
// The sequence covers the fast path, cold and warm starts, a changed A, a new H, infeasible,
// invalid and non-convex input.

namespace {

template <int Nv, int Nc, typename Scalar>
void check_no_allocation(std::uint64_t seed) {
  using Problem = ampc::QpProblem<Nv, Nc, Scalar>;
  ampc::test::ProblemGenerator<Nv, Nc, Scalar> random(seed);
  std::vector<Problem> problems(40);
  for (auto& p : problems) (void)random.next(p);
  problems[5].g(0) = std::numeric_limits<Scalar>::quiet_NaN();
  problems[6].H(0, 0) = -problems[6].H(0, 0);
  problems[7] = problems[8];
  problems[7].g *= Scalar(1.001);
  problems[9] = Problem{};  // unconstrained: the fast path
  ampc::ActiveSetSolver<Nv, Nc, Scalar> solver;
  std::array<ampc::QpStatus, 2 * 40> statuses{};
  Scalar residual_sum = 0;

  Eigen::internal::set_is_malloc_allowed(false);
  const ampc::test::AllocationScope scope;
  int n = 0;
  for (const auto& p : problems) {
    statuses[n++] = solver.solve(p).status;
    statuses[n++] = solver.resolve(p).status;  // same H: the hot path
    residual_sum += ampc::kkt_residual(p, solver.result());
    if (n % 10 == 0) solver.reset();
  }
  statuses[0] = solver.set_hessian(problems[0].H);
  const long allocations = scope.count();
  Eigen::internal::set_is_malloc_allowed(true);

  CHECK(allocations == 0);
  int solved = 0;
  for (const auto s : statuses) solved += s == ampc::QpStatus::Success;
  CHECK(solved > 40);  // the sequence did real work, not only early exits
  CHECK(statuses[10] == ampc::QpStatus::NonFiniteInput);
  CHECK(statuses[12] == ampc::QpStatus::NonConvex);
  CHECK(statuses[0] == ampc::QpStatus::Success);
  CHECK(std::isfinite(residual_sum) == false);  // the NaN problem's residual is +inf
}

}  // namespace

TEST_CASE("allocation: no heap allocation in the solver (double, float, Nc = 0)") {
  check_no_allocation<20, 20, double>(1);
  check_no_allocation<20, 40, float>(2);
  check_no_allocation<6, 0, double>(3);
}

TEST_CASE("allocation: the counter does detect allocations") {
  // Guards the guard (Eigen's own heap use is caught by EIGEN_RUNTIME_NO_MALLOC instead).
  const ampc::test::AllocationScope scope;
  std::vector<double> v(100, 1.0);
  volatile double sink = v[7];
  (void)sink;
  CHECK(scope.count() >= 1);
  CHECK(Eigen::internal::is_malloc_allowed());
}

}  // namespace qp_allocation_test
