#include <ampc/monitor/cycle_monitor.hpp>

#include <doctest/doctest.h>
#include <allocation_counter.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

AMPC_DEFINE_ALLOCATION_COUNTER

namespace monitor_cycle_monitor_test {

using Seconds = std::chrono::duration<double>;

TEST_CASE("CycleMonitor: statistics equal the exact ones of the recorded sample") {
  ampc::CycleMonitor<2000> monitor(Seconds(0.010), Seconds(0.002));
  std::mt19937 rng(7);
  std::lognormal_distribution<double> duration(std::log(20e-6), 0.5);
  std::vector<double> samples;
  for (int i = 0; i < 20000; ++i) {
    double d = duration(rng);
    if (i % 5000 == 0) d = 0.012;  // a few deadline misses beyond the histogram range
    samples.push_back(d);
    monitor.record(Seconds(d), i % 1000 != 0);
  }
  std::vector<double> sorted = samples;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (double d : samples) sum += d;
  CHECK(monitor.count() == samples.size());
  CHECK(monitor.mean() == doctest::Approx(sum / double(samples.size())).epsilon(1e-12));
  CHECK(monitor.max() == sorted.back());
  CHECK(monitor.min() == sorted.front());
  CHECK(monitor.deadline_misses() == 4);
  CHECK(monitor.failures() == 20);
  const double exact_p99 = sorted[static_cast<std::size_t>(std::ceil(0.99 * 20000.0)) - 1];
  CHECK(monitor.p99() >= exact_p99);
  CHECK(monitor.p99() <= exact_p99 + monitor.bin_width());
  CHECK(monitor.percentile(1.0) == sorted.back());  // beyond the range: the exact maximum
}

TEST_CASE("CycleMonitor: invalid durations are counted, not folded into the statistics") {
  ampc::CycleMonitor<10> monitor(Seconds(1.0));
  monitor.record(Seconds(std::numeric_limits<double>::quiet_NaN()));
  monitor.record(Seconds(-1.0));
  monitor.record(Seconds(std::numeric_limits<double>::infinity()));
  monitor.record(Seconds(0.25));
  CHECK(monitor.invalid_samples() == 3);
  CHECK(monitor.count() == 1);
  CHECK(monitor.mean() == 0.25);
  CHECK(monitor.p99() == 0.25);  // clipped to the maximum, not the bin edge 0.3
  monitor.reset();
  CHECK(monitor.count() == 0);
  CHECK(monitor.p99() == 0.0);
  CHECK(monitor.period() == 1.0);
}

TEST_CASE("CycleMonitor: record allocates nothing") {
  ampc::CycleMonitor<> monitor(Seconds(0.01));
  const ampc::test::AllocationScope scope;
  for (int i = 0; i < 1000; ++i) monitor.record(Seconds(1e-6 * i), true);
  CHECK(scope.count() == 0);
  CHECK(monitor.count() == 1000);
}

}  // namespace monitor_cycle_monitor_test
