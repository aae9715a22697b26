#pragma once
/// @file
/// Running statistics of a sample stream: a simulated signal (e.g. the quadratic tracking error
/// \f$e_r = \|r_d - r\|_2^2\f$ of Fig. 8, a deflection or a cart travel) or the cycle
/// durations of @ref ampc::CycleMonitor.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace ampc {

/// Count, mean, root mean square, minimum, maximum and maximum magnitude of a sample stream.
/// `add` is O(1), `noexcept` and allocation-free; non-finite samples are counted in
/// `rejected` and otherwise ignored. The mean and RMS use Kahan-compensated sums.
template <typename Scalar = double>
class RunningStatistics {
 public:
  /// Adds one sample.
  void add(Scalar value) noexcept {
    if (!std::isfinite(value)) {
      ++rejected_;
      return;
    }
    if (count_ == 0) {
      min_ = max_ = value;
    } else {
      min_ = std::min(min_, value);
      max_ = std::max(max_, value);
    }
    ++count_;
    accumulate(sum_, sum_carry_, value);
    accumulate(sum_squares_, squares_carry_, value * value);
  }

  /// Number of finite samples added.
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  /// Number of non-finite samples ignored.
  [[nodiscard]] std::uint64_t rejected() const noexcept { return rejected_; }
  /// Arithmetic mean (0 without samples).
  [[nodiscard]] Scalar mean() const noexcept { return count_ ? sum_ / Scalar(count_) : Scalar(0); }
  /// \f$\sqrt{\frac1n\sum x_i^2}\f$ (0 without samples).
  [[nodiscard]] Scalar rms() const noexcept {
    return count_ ? std::sqrt(std::max(Scalar(0), sum_squares_) / Scalar(count_)) : Scalar(0);
  }
  /// Smallest sample (0 without samples).
  [[nodiscard]] Scalar min() const noexcept { return min_; }
  /// Largest sample (0 without samples).
  [[nodiscard]] Scalar max() const noexcept { return max_; }
  /// Largest magnitude \f$\max_i |x_i|\f$ (0 without samples).
  [[nodiscard]] Scalar max_abs() const noexcept { return std::max(std::abs(min_), std::abs(max_)); }
  /// Forgets all samples.
  void reset() noexcept { *this = RunningStatistics{}; }

 private:
  static void accumulate(Scalar& sum, Scalar& carry, Scalar value) noexcept {
    const Scalar y = value - carry;
    const Scalar t = sum + y;
    carry = (t - sum) - y;
    sum = t;
  }

  std::uint64_t count_ = 0;
  std::uint64_t rejected_ = 0;
  Scalar sum_ = Scalar(0);
  Scalar sum_carry_ = Scalar(0);
  Scalar sum_squares_ = Scalar(0);
  Scalar squares_carry_ = Scalar(0);
  Scalar min_ = Scalar(0);
  Scalar max_ = Scalar(0);
};

}  // namespace ampc
