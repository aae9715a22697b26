#pragma once
/// @file
/// Allocation-free statistics of a real-time loop's cycle durations and statuses.

#include <ampc/monitor/running_statistics.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>

namespace ampc {

/// Feeds on each control cycle's duration and success flag and reports count, mean, min, max,
/// histogram-based percentiles (p99) and deadline misses against the sample period.
///
/// Durations are binned into @p Bins equal bins over [0, histogram_range]; a percentile is
/// reported as the upper edge of the bin that contains it (so it over-estimates by at most one
/// bin width, `histogram_range / Bins`), or the exact maximum when it falls beyond the range.
/// `record` is O(1), `noexcept` and allocation-free; the object is a few KiB of plain data.
template <int Bins = 1000>
class CycleMonitor {
  static_assert(Bins >= 1, "CycleMonitor: Bins must be at least 1");

 public:
  using Seconds = std::chrono::duration<double>;  ///< durations in seconds

  /// @param period          the deadline: cycles longer than this count as misses (> 0)
  /// @param histogram_range upper end of the histogram (defaults to the period)
  explicit CycleMonitor(Seconds period, Seconds histogram_range = Seconds::zero()) noexcept
      : period_(period.count() > 0 ? period.count() : 0.0),
        range_(histogram_range.count() > 0 ? histogram_range.count() : period_) {}

  /// Records one cycle. Non-finite or negative durations are counted as `invalid_samples`
  /// and otherwise ignored, so one bad clock reading cannot poison the statistics.
  void record(Seconds duration, bool succeeded = true) noexcept {
    const double d = duration.count();
    if (!std::isfinite(d) || d < 0) {
      ++invalid_;
      return;
    }
    durations_.add(d);
    if (d > period_) ++misses_;
    if (!succeeded) ++failures_;
    if (range_ > 0 && d < range_) {
      const auto bin = static_cast<std::size_t>(d / range_ * Bins);
      ++histogram_[std::min<std::size_t>(bin, Bins - 1)];
    } else {
      ++overflow_;
    }
  }

  /// Number of valid cycles recorded.
  [[nodiscard]] std::uint64_t count() const noexcept { return durations_.count(); }
  /// Cycles longer than the period.
  [[nodiscard]] std::uint64_t deadline_misses() const noexcept { return misses_; }
  /// Cycles recorded with `succeeded == false`.
  [[nodiscard]] std::uint64_t failures() const noexcept { return failures_; }
  /// Non-finite or negative durations that were rejected.
  [[nodiscard]] std::uint64_t invalid_samples() const noexcept { return invalid_; }
  /// Mean duration in seconds (0 before the first cycle).
  [[nodiscard]] double mean() const noexcept { return durations_.mean(); }
  /// Longest duration in seconds.
  [[nodiscard]] double max() const noexcept { return durations_.max(); }
  /// Shortest duration in seconds.
  [[nodiscard]] double min() const noexcept { return durations_.min(); }
  /// Count, mean, RMS, min and max of the valid durations (s).
  [[nodiscard]] const RunningStatistics<double>& durations() const noexcept { return durations_; }
  /// The deadline in seconds.
  [[nodiscard]] double period() const noexcept { return period_; }
  /// Width of one histogram bin in seconds: the resolution of `percentile`.
  [[nodiscard]] double bin_width() const noexcept { return range_ / Bins; }

  /// The q-quantile (0 < q ≤ 1) in seconds, histogram-based (see the class comment).
  [[nodiscard]] double percentile(double q) const noexcept {
    const std::uint64_t count = durations_.count();
    if (count == 0 || !(q > 0)) return 0.0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(std::min(q, 1.0) * double(count)));
    std::uint64_t seen = 0;
    for (int b = 0; b < Bins; ++b) {
      seen += histogram_[static_cast<std::size_t>(b)];
      if (seen >= rank) return std::min(max(), double(b + 1) * bin_width());
    }
    return max();
  }
  /// The 99th percentile in seconds, histogram-based.
  [[nodiscard]] double p99() const noexcept { return percentile(0.99); }

  /// Forgets every recorded cycle (keeps period and range).
  void reset() noexcept { *this = CycleMonitor(Seconds(period_), Seconds(range_)); }

 private:
  double period_;
  double range_;
  std::array<std::uint64_t, Bins> histogram_{};
  RunningStatistics<double> durations_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t misses_ = 0;
  std::uint64_t failures_ = 0;
  std::uint64_t invalid_ = 0;
};

}  // namespace ampc
