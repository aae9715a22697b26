#pragma once
// Turns libFuzzer's bytes into numbers: raw doubles and small bounded integers for sizes and
// choices. Two modes, chosen by the input's last byte so that the stream itself decodes the
// same in both (a seed keeps its structure whichever mode it lands in):
// - hostile (1 input in 8): raw bit patterns, so NaN, ±Inf, denormals and values beyond the
//   numeric domain all occur, and the specials of value() include 1e300, denormals, DBL_MAX;
// - in-domain (the rest): every finite nonzero raw double is folded into the library's
//   NumericDomain (its binary exponent taken modulo the domain's range of exponents, so the
//   magnitudes spread over the whole domain) and the specials are the domain's edges, so the
//   search spends its time where the contract is tight, not at the input checks.

#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace ampc::fuzz {

using Domain = NumericDomain<double>;

/// The smallest magnitude the harnesses generate inside the domain (2^-503, the domain's lower
/// end before it was lowered to min()): products of two generated entries stay normal, and the
/// seeds keep decoding to the data they were found with.
inline constexpr double generated_min_magnitude = 0x1p-503;

/// @p x with its binary exponent folded into the domain's [ilogb(m), ilogb(M) − 1] (x itself
/// when it is zero or not finite).
[[nodiscard]] inline double fold_into_domain(double x) noexcept {
  if (!std::isfinite(x) || x == 0.0) return x;
  const int lowest = std::ilogb(generated_min_magnitude);
  const int range = std::ilogb(Domain::max_magnitude) - lowest;
  const int exponent = std::ilogb(x);
  const double significand = std::scalbn(std::abs(x), -exponent);  // in [1, 2)
  const int folded = lowest + ((exponent - lowest) % range + range) % range;
  return std::copysign(std::scalbn(significand, folded), x);
}

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) noexcept
      : data_(data), size_(size), hostile_(size > 0 && data[size - 1] % 8 == 0) {}

  /// The next 8 bytes as a double (zero once the input is exhausted), folded into the domain
  /// unless the input is hostile.
  [[nodiscard]] double raw_double() noexcept {
    double value = 0.0;
    if (size_ >= sizeof(double)) {
      std::memcpy(&value, data_, sizeof(double));
      data_ += sizeof(double);
      size_ -= sizeof(double);
    } else {
      size_ = 0;
    }
    return hostile_ ? value : fold_into_domain(value);
  }

  /// A double that is usually moderate: one byte picks raw bits (1 in 8) or a value in
  /// [-scale, scale] so that most inputs reach deep into the algorithms instead of stopping at
  /// the input checks.
  [[nodiscard]] double number(double scale = 10.0) noexcept {
    if (byte() % 8 == 0) return raw_double();
    return scale * (static_cast<double>(byte()) - 127.5) / 127.5;
  }

  /// Like number(), but one value in eight becomes a constant instead, so that each class of
  /// number is hit deliberately rather than only through random bit patterns: hostile inputs
  /// get NaN, ±Inf, ±1e300, a denormal, ±0 or the largest finite double; in-domain inputs NaN
  /// (the non-finite minority), the domain's edges ±M, ±m, large and small values inside, ±0.
  [[nodiscard]] double value(double scale = 10.0) noexcept {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    constexpr double inf = std::numeric_limits<double>::infinity();
    static constexpr double hostile[] = {
        nan,      inf,    -inf, 1e300, -1e300,
        4.9e-324, 1e-310, 0.0,  -0.0,  std::numeric_limits<double>::max()};
    static constexpr double in_domain[] = {nan,
                                           Domain::max_magnitude,
                                           -Domain::max_magnitude,
                                           1e150,
                                           -1e150,
                                           generated_min_magnitude,
                                           -generated_min_magnitude,
                                           0.0,
                                           -0.0,
                                           1e-150};
    static_assert(sizeof(hostile) == sizeof(in_domain), "both modes consume the same bytes");
    if (byte() % 8 == 0) {
      const unsigned i = choice(sizeof(hostile) / sizeof(hostile[0]));
      return hostile_ ? hostile[i] : in_domain[i];
    }
    return number(scale);
  }

  /// True when this input may hold values outside the numeric domain (see the file comment).
  [[nodiscard]] bool hostile() const noexcept { return hostile_; }

  /// An integer in [0, bound).
  [[nodiscard]] unsigned choice(unsigned bound) noexcept { return bound ? byte() % bound : 0; }

  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }

 private:
  [[nodiscard]] std::uint8_t byte() noexcept {
    if (size_ == 0) return 0;
    --size_;
    return *data_++;
  }

  const std::uint8_t* data_;
  std::size_t size_;
  bool hostile_;
};

/// A covariance for the estimators: usually M Mᵀ (+ δI), sometimes raw entries (asymmetric,
/// indefinite, special).
template <int N>
[[nodiscard]] Matrix<N, N> covariance(FuzzInput& in, double scale) {
  Matrix<N, N> m;
  if (in.choice(4) == 0) {
    for (int i = 0; i < N * N; ++i) m(i) = in.value(scale);
    return m;
  }
  for (int i = 0; i < N * N; ++i) m(i) = in.number(scale);
  return m * m.transpose() + std::abs(in.number(0.1)) * Matrix<N, N>::Identity();
}

}  // namespace ampc::fuzz
