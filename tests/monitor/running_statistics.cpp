#include <ampc/monitor/running_statistics.hpp>

#include <ampc_test_support.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace monitor_running_statistics_test {

TEST_CASE_TEMPLATE("RunningStatistics: equals the direct formulas", Scalar, double, float) {
  ampc::RunningStatistics<Scalar> stats;
  CHECK(stats.rms() == 0);
  double sum = 0, squares = 0, lo = 1e9, hi = -1e9;
  for (int i = 0; i < 1000; ++i) {
    const double v = std::sin(0.37 * i) * 2 - 0.3;
    stats.add(static_cast<Scalar>(v));
    sum += v;
    squares += v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  stats.add(std::numeric_limits<Scalar>::quiet_NaN());
  const double eps = std::is_same_v<Scalar, float> ? 1e-5 : 1e-12;
  CHECK(stats.count() == 1000);
  CHECK(stats.rejected() == 1);
  CHECK(static_cast<double>(stats.mean()) == doctest::Approx(sum / 1000).epsilon(eps * 100));
  CHECK(static_cast<double>(stats.rms()) ==
        doctest::Approx(std::sqrt(squares / 1000)).epsilon(eps));
  CHECK(static_cast<double>(stats.min()) == doctest::Approx(lo).epsilon(eps));
  CHECK(static_cast<double>(stats.max()) == doctest::Approx(hi).epsilon(eps));
  CHECK(static_cast<double>(stats.max_abs()) == doctest::Approx(std::max(-lo, hi)).epsilon(eps));
  stats.reset();
  CHECK(stats.count() == 0);
}

}  // namespace monitor_running_statistics_test
