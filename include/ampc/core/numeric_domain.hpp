#pragma once
/// @file
/// The numeric domain of ampc's inputs: the range of magnitudes inside which every module's
/// contract holds, and its O(data), branch-free, allocation-free check (docs/robustness.md,
/// "Numeric domain").

#include <Eigen/Core>

#include <limits>
#include <type_traits>

namespace ampc {

/// The magnitudes every finite, nonzero input entry must have: \f$[m, M]\f$ with
/// \f$M = 2^{\lfloor(e_{max} - 1 - h)/2\rfloor}\f$ and \f$m = 2^{\lceil(e_{min} - 1 +
/// h)/2\rceil}\f$, \f$e_{max}, e_{min}\f$ the exponent limits of `std::numeric_limits<Scalar>`
/// (max() lies in \f$[2^{e_{max}-1}, 2^{e_{max}})\f$, min() is \f$2^{e_{min}-1}\f$) and \f$h\f$ =
/// @ref headroom_bits.
///
/// Why: every algorithm of ampc forms products of two entries (A x, Cᵀ P C, ΘᵀQΘ, gᵀx) and
/// sums them. With both factors in the domain a product lies in
/// \f$[2^h \cdot min(), 2^{e_{max} - 1 - h}]\f$: a sum of up to \f$2^h\f$ of them stays below
/// \f$2^{e_{max}-1} \le max()\f$, and no product underflows into the subnormal range, where it
/// would lose bits silently (C P Cᵀ of denormal data reads 0; a tiny pivot becomes one of 0 or
/// ∞). For double that is [2^-503, 2^503] ≈ [3.8e-152, 2.6e151]; for float [2^-55, 2^55] ≈
/// [2.8e-17, 3.6e16].
/// Overflow that compounds beyond one product (powers of A over a horizon, H⁻¹ of an
/// ill-conditioned H) is still possible inside the domain and stays reported by the modules'
/// own `NumericalIssue` / `InvalidModel` checks.
///
/// Exact zeros are in the domain. Subnormal numbers are outside it (below m); on a target that
/// flushes them (FTZ/DAZ) they compare as zero and pass as zeros. NaN and ±∞ are not the
/// domain's business: each module rejects them first (`NonFiniteInput`) or, for bounds and
/// limits, reads ±∞ as "no bound", so @ref contains lets them through.
/// @tparam Scalar float or double
template <typename Scalar>
struct NumericDomain {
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
  // Integer halves rounded towards the inside of the domain: (1023 − 16)/2 and (127 − 16)/2
  // truncate down; e_min − 1 + h is even for both IEEE types (−1022 + 16, −126 + 16).
  static constexpr int max_exponent = (limits::max_exponent - 1 - headroom_bits) / 2;
  static constexpr int min_exponent = (limits::min_exponent - 1 + headroom_bits) / 2;

 public:
  /// M, the largest magnitude in the domain.
  static constexpr Scalar max_magnitude = power_of_two(max_exponent);
  /// m, the smallest nonzero magnitude in the domain (m² = 2^h · min()).
  static constexpr Scalar min_magnitude = power_of_two(min_exponent);

  /// True when every finite nonzero coefficient of @p m has a magnitude in [m, M]; NaN, ±∞ and
  /// zeros pass (see the class). Two vectorized reductions, no branch per entry, and no
  /// operation that raises a floating-point exception for finite data (0/0 would, for every
  /// zero, under trapping FE_INVALID):
  /// - |x| + (|x| − |x|) is |x| when finite and NaN otherwise; Eigen's NaN-skipping max
  ///   (`PropagateNumbers`) of it exceeds M exactly when a finite entry does;
  /// - min(|x|, m − |x|) is positive exactly when 0 < |x| < m (0 for a zero, ≤ 0 from m on,
  ///   NaN for NaN); a denormal |x| scores itself, so nothing underflows to a false pass.
  /// An all-NaN reduction (nothing to check) compares false, so it passes.
  template <typename Derived>
  [[nodiscard]] static bool contains(const Eigen::DenseBase<Derived>& m) noexcept {
    static_assert(std::is_same_v<typename Derived::Scalar, Scalar>,
                  "NumericDomain: the matrix must hold the domain's Scalar");
    if (m.size() == 0) return true;
    const auto magnitude = m.derived().array().abs();
    const Scalar largest =
        (magnitude + (magnitude - magnitude)).template maxCoeff<Eigen::PropagateNumbers>();
    const Scalar below_smallest =
        magnitude.min(min_magnitude - magnitude).template maxCoeff<Eigen::PropagateNumbers>();
    return !(largest > max_magnitude) && !(below_smallest > Scalar(0));
  }

  /// The scalar form of @ref contains.
  [[nodiscard]] static constexpr bool contains(Scalar x) noexcept {
    const Scalar magnitude = x < Scalar(0) ? -x : x;
    return !(magnitude > max_magnitude && magnitude < limits::infinity()) &&
           !(magnitude < min_magnitude && magnitude > Scalar(0));
  }
};

/// True when every finite nonzero coefficient of @p m lies in the numeric domain of its scalar
/// type (`NumericDomain<Scalar>::contains`).
template <typename Derived>
[[nodiscard]] bool in_numeric_domain(const Eigen::DenseBase<Derived>& m) noexcept {
  return NumericDomain<typename Derived::Scalar>::contains(m);
}

}  // namespace ampc
