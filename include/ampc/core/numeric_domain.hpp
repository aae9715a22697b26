#pragma once
/// @file
/// The numeric domain of ampc's inputs: the range of magnitudes inside which every module's
/// contract holds, and its O(data), branch-free, allocation-free check (docs/robustness.md,
/// "Numeric domain").

#include <Eigen/Core>

#include <bit>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace ampc {

/// The magnitudes every finite, nonzero input entry must have: \f$[m, M]\f$ with
/// \f$M = 2^{\lfloor(e_{max} - 1 - h)/2\rfloor}\f$ and \f$m = 2^{e_{min} - 1}\f$ = min(), the
/// smallest normal number, \f$e_{max}, e_{min}\f$ the exponent limits of
/// `std::numeric_limits<Scalar>` (max() lies in \f$[2^{e_{max}-1}, 2^{e_{max}})\f$) and \f$h\f$ =
/// @ref headroom_bits.
///
/// Why: every algorithm of ampc forms products of two entries (A x, Cᵀ P C, ΘᵀQΘ, gᵀx) and
/// sums them. With both factors below M a product is below \f$2^{e_{max} - 1 - h}\f$: a sum of
/// up to \f$2^h\f$ of them stays below \f$2^{e_{max}-1} \le max()\f$. Subnormal inputs are
/// refused (C P Cᵀ of denormal data reads 0; a tiny pivot becomes one of 0 or ∞). Tiny normal
/// numbers are not: the loop's own state produces them (a decaying estimate, θ̂ growing from
/// zero, a covariance's off-diagonal entries; refusing those below 2^((e_min − 1 + h)/2) made
/// the float pendulum controllers fail 70 of 1000 cycles), and a product of two of them that
/// underflows is negligible beside the sum it enters. For double that is [2^-1022, 2^503] ≈
/// [2.2e-308, 2.6e151]; for float [2^-126, 2^55] ≈ [1.2e-38, 3.6e16].
/// Overflow that compounds beyond one product (powers of A over a horizon, H⁻¹ of an
/// ill-conditioned H) is still possible inside the domain and stays reported by the modules'
/// own `NumericalIssue` / `InvalidModel` checks.
///
/// Exact zeros are in the domain. Subnormal numbers are outside it (below m), also on a target
/// that flushes them (FTZ/DAZ: the test reads bit patterns, not values). NaN and ±∞ are not the
/// domain's business: each module rejects them first (`NonFiniteInput`) or, for bounds and
/// limits, reads ±∞ as "no bound", so @ref contains lets them through.
/// @tparam Scalar float or double
template <typename Scalar>
struct NumericDomain {
  static_assert(std::numeric_limits<Scalar>::is_iec559 &&
                    (sizeof(Scalar) == 4 || sizeof(Scalar) == 8),
                "NumericDomain: IEEE float or double");
  /// h: bits of headroom above the overflow and below the underflow threshold kept for the
  /// square of a domain value, i.e. sums of up to 2^h products of two entries stay finite.
  static constexpr int headroom_bits = 16;

 private:
  [[nodiscard]] static constexpr Scalar power_of_two(int exponent) noexcept {
    Scalar value = Scalar(1);
    for (; exponent > 0; --exponent) value *= Scalar(2);
    for (; exponent < 0; ++exponent) value /= Scalar(2);
    return value;
  }
  using limits = std::numeric_limits<Scalar>;
  // The integer half rounded towards the inside of the domain: (1023 − 16)/2 and (127 − 16)/2
  // truncate down.
  static constexpr int max_exponent = (limits::max_exponent - 1 - headroom_bits) / 2;
  static constexpr int min_exponent = limits::min_exponent - 1;

 public:
  /// M, the largest magnitude in the domain.
  static constexpr Scalar max_magnitude = power_of_two(max_exponent);
  /// m, the smallest nonzero magnitude in the domain: min(), the smallest normal number.
  static constexpr Scalar min_magnitude = power_of_two(min_exponent);

  /// Unsigned integer of the Scalar's width, for the bit-pattern test of @ref outside.
  using Bits = std::conditional_t<sizeof(Scalar) == 8, std::uint64_t, std::uint32_t>;

  /// Nonzero exactly when @p x is finite, nonzero and outside [m, M] (NaN, ±∞, ±0 give 0).
  /// The bit patterns of non-negative IEEE numbers are ordered like their values, so on
  /// b = |x|'s bits the two intervals 0 < b < m and M < b < ∞ are two unsigned range tests
  /// (b − lo < hi − lo): integer operations that vectorize, with no branch, no floating-point
  /// exception and no dependence on the FTZ/DAZ modes (a denormal is outside either way).
  /// OR-able over many entries, so the modules fold it into loops they already run.
  [[nodiscard]] static constexpr Bits outside(Scalar x) noexcept {
    const Bits b = std::bit_cast<Bits>(x) & magnitude_mask;
    return Bits(b - 1 < min_bits - 1) | Bits(b - max_bits - 1 < infinity_bits - max_bits - 1);
  }

  /// Nonzero exactly when @p x is not a valid input entry: NaN, ±∞, or finite, nonzero and
  /// outside [m, M]. Two range tests on b = |x|'s bits (0 < b < m, b > M; ∞ and NaN lie above
  /// M): the hot path's one test of an argument, cheaper than `outside` plus a finiteness
  /// test; which of the two a suspect entry is, is asked only when there is one.
  [[nodiscard]] static constexpr Bits suspect(Scalar x) noexcept {
    const Bits b = std::bit_cast<Bits>(x) & magnitude_mask;
    return Bits(b - 1 < min_bits - 1) | Bits(b > max_bits);
  }

  /// Nonzero exactly when @p x is NaN or ±∞ (b ≥ the bits of ∞).
  [[nodiscard]] static constexpr Bits non_finite(Scalar x) noexcept {
    return Bits((std::bit_cast<Bits>(x) & magnitude_mask) >= infinity_bits);
  }

  /// The OR of @p test (`outside`, `suspect` or `non_finite`) over the coefficients of @p m: one
  /// vectorized reduction, nonzero when some coefficient passes the test.
  template <typename Derived, typename Test>
  [[nodiscard]] static Bits any_of(const Eigen::DenseBase<Derived>& m, Test test) noexcept {
    static_assert(std::is_same_v<typename Derived::Scalar, Scalar>,
                  "NumericDomain: the matrix must hold the domain's Scalar");
    const Derived& d = m.derived();
    Bits any = 0;
    if constexpr (std::is_base_of_v<Eigen::PlainObjectBase<Derived>, Derived>) {
      // One flat loop over the storage: the compilers vectorize it, not the unrolled
      // coefficient accessors of a fixed-size matrix (10× slower for 20×20).
      const Scalar* data = d.data();
      for (Eigen::Index i = 0; i < d.size(); ++i) any |= test(data[i]);
    } else {
      for (Eigen::Index j = 0; j < d.cols(); ++j) {
        for (Eigen::Index i = 0; i < d.rows(); ++i) any |= test(d.coeff(i, j));
      }
    }
    return any;
  }

  /// True when every coefficient of @p m passes `outside`: each finite nonzero one has a
  /// magnitude in [m, M]; NaN, ±∞ and zeros pass (see the class). One vectorized OR reduction.
  template <typename Derived>
  [[nodiscard]] static bool contains(const Eigen::DenseBase<Derived>& m) noexcept {
    return any_of(m, outside) == 0;
  }

  /// The scalar form of @ref contains.
  [[nodiscard]] static constexpr bool contains(Scalar x) noexcept { return outside(x) == 0; }

 private:
  static constexpr Bits magnitude_mask = ~Bits(0) >> 1;
  static constexpr Bits min_bits = std::bit_cast<Bits>(min_magnitude);
  static constexpr Bits max_bits = std::bit_cast<Bits>(max_magnitude);
  static constexpr Bits infinity_bits = std::bit_cast<Bits>(limits::infinity());
};

/// True when every finite nonzero coefficient of @p m (matrices of one Scalar) lies in the
/// numeric domain of its scalar type (`NumericDomain<Scalar>::contains`).
template <typename... Derived>
[[nodiscard]] bool in_numeric_domain(const Eigen::DenseBase<Derived>&... m) noexcept {
  using Domain = NumericDomain<std::common_type_t<typename Derived::Scalar...>>;
  return (Domain::any_of(m, Domain::outside) | ...) == 0;
}

/// What a check of input entries found, in the precedence the modules report it: a NaN or ±∞
/// entry first (their `NonFiniteInput`), then a finite one outside the numeric domain
/// (`InvalidInput`).
enum class EntryCheck {
  Valid,      ///< every entry finite and in the domain
  NonFinite,  ///< some entry NaN or ±∞
  Outside,    ///< every entry finite, some outside the domain
};

/// The @ref EntryCheck of all of @p m (matrices of one Scalar): one pass of
/// `NumericDomain::suspect` over them, which replaces a finiteness check and a domain check;
/// only when it finds an entry, a second pass tells NonFinite from Outside.
template <typename... Derived>
[[nodiscard]] EntryCheck check_entries(const Eigen::DenseBase<Derived>&... m) noexcept {
  using Domain = NumericDomain<std::common_type_t<typename Derived::Scalar...>>;
  if ((Domain::any_of(m, Domain::suspect) | ...) == 0) return EntryCheck::Valid;
  return (Domain::any_of(m, Domain::non_finite) | ...) != 0 ? EntryCheck::NonFinite
                                                            : EntryCheck::Outside;
}

/// @p m with its subnormal coefficients set to zero, for values the loop computes itself (tiny
/// covariances, θ̂ growing from zero) before they reach an entry point that refuses
/// subnormals: to the precision of the scalar type they are zero.
template <typename Derived>
[[nodiscard]] typename Derived::PlainObject flush_subnormals(
    const Eigen::DenseBase<Derived>& m) noexcept {
  using Scalar = typename Derived::Scalar;
  return (m.derived().array().abs() < std::numeric_limits<Scalar>::min())
      .select(Scalar(0), m.derived());
}

}  // namespace ampc
