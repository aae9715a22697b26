#pragma once
/// @file
/// Triangular fuzzy number ⟨left, peak, right⟩, the uncertain parameter of eq. 18.

#include <ampc/fuzzy/interval.hpp>
#include <ampc/fuzzy/status.hpp>

#include <algorithm>
#include <cmath>

namespace ampc::fuzzy {

/// Relative spread s of a nominal value p̂ (eq. 18's \f$\alpha_i\f$, renamed so it is not
/// confused with the α-cut level): the number ⟨p̂ − s|p̂|, p̂, p̂ + s|p̂|⟩. `Spread{1.0}` is ±100 %.
template <typename Scalar = double>
struct Spread {
  Scalar relative{};  ///< s, in (0, 1] for a valid number (1 = ±100 %)
};
/// `Spread{1.0}` deduces Spread<double> (explicit: clang < 17 has no aggregate deduction).
template <typename Scalar>
Spread(Scalar) -> Spread<Scalar>;

/// Triangular fuzzy number \f$\tilde p = \langle l, p, r\rangle\f$ with the membership function
/// \f[ \mu(x) = \begin{cases} (x - l)/(p - l), & l < x \le p, \\ (r - x)/(r - p), & p < x < r,
///     \\ 0, & \text{otherwise} \end{cases} \f]
/// (and μ(p) = 1 when l = p or p = r). Built from a nominal value p̂ and a relative spread s
/// it is eq. 18, with the sign of its second branch corrected:
/// \f$\mu(x) = 1 + (x - \hat p)/(s\hat p)\f$ on \f$((1-s)\hat p, \hat p]\f$ and
/// \f$\mu(x) = 1 - (x - \hat p)/(s\hat p)\f$ on \f$(\hat p, (1+s)\hat p)\f$ (for p̂ > 0; a
/// negative p̂ uses |p̂| so the number stays ⟨smaller, p̂, larger⟩).
///
/// Construction never fails loudly: an invalid number records why in @ref status() and holds
/// the harmless crisp value ⟨0, 0, 0⟩; analyses reject it with `FuzzyStatus::InvalidParameter`.
template <typename Scalar = double>
class TriangularFuzzyNumber {
 public:
  using scalar_type = Scalar;  ///< floating-point type of l, p and r

  /// The crisp number 0.
  constexpr TriangularFuzzyNumber() noexcept = default;

  /// ⟨left, peak, right⟩. Precondition (else status UnorderedBounds / NonFiniteInput):
  /// finite, left ≤ peak ≤ right. left == right is allowed (a crisp parameter).
  TriangularFuzzyNumber(Scalar left, Scalar peak, Scalar right) noexcept {
    if (!(std::isfinite(left) && std::isfinite(peak) && std::isfinite(right) &&
          std::isfinite(right - left))) {
      status_ = FuzzyStatus::NonFiniteInput;
    } else if (!(left <= peak && peak <= right)) {
      status_ = FuzzyStatus::UnorderedBounds;
    } else {
      left_ = left;
      peak_ = peak;
      right_ = right;
    }
  }

  /// Eq. 18: nominal value p̂ with relative spread s, i.e. ⟨p̂ − s|p̂|, p̂, p̂ + s|p̂|⟩.
  /// Precondition (else InvalidSpread / ZeroNominal / NonFiniteInput): 0 < s ≤ 1 — a larger
  /// relative deviation would let the parameter change sign; give the three points for a
  /// support that crosses zero — and p̂ ≠ 0, for which a relative spread means nothing.
  TriangularFuzzyNumber(Scalar nominal, Spread<Scalar> spread) noexcept {
    if (!(std::isfinite(nominal) && std::isfinite(spread.relative))) {
      status_ = FuzzyStatus::NonFiniteInput;
    } else if (!(spread.relative > Scalar(0) && spread.relative <= Scalar(1))) {
      status_ = FuzzyStatus::InvalidSpread;
    } else if (nominal == Scalar(0)) {
      status_ = FuzzyStatus::ZeroNominal;
    } else {
      const Scalar deviation = spread.relative * std::abs(nominal);
      left_ = nominal - deviation;
      peak_ = nominal;
      right_ = nominal + deviation;
    }
  }

  /// l, the left end of the support (0 when invalid).
  [[nodiscard]] Scalar left() const noexcept { return left_; }
  /// p, the peak, where μ = 1 (0 when invalid).
  [[nodiscard]] Scalar peak() const noexcept { return peak_; }
  /// r, the right end of the support (0 when invalid).
  [[nodiscard]] Scalar right() const noexcept { return right_; }
  /// Success, or why the constructor rejected its arguments.
  [[nodiscard]] FuzzyStatus status() const noexcept { return status_; }
  /// True when @ref status() is FuzzyStatus::Success.
  [[nodiscard]] explicit operator bool() const noexcept { return status_ == FuzzyStatus::Success; }

  /// μ(x) ∈ [0, 1]; 0 outside the open support and for NaN (NaN belongs to no set).
  [[nodiscard]] Scalar membership(Scalar x) const noexcept {
    if (x == peak_) return Scalar(1);
    if (left_ < x && x < peak_) return (x - left_) / (peak_ - left_);
    if (peak_ < x && x < right_) return (right_ - x) / (right_ - peak_);
    return Scalar(0);
  }

  /// α-cut \f$[l + \mu(p - l),\; r - \mu(r - p)]\f$ at level μ ∈ [0, 1]; μ = 1 gives [p, p]
  /// exactly. Status InvalidMembershipLevel for μ outside [0, 1] (NaN included).
  [[nodiscard]] FuzzyResult<Interval<Scalar>> alpha_cut(Scalar mu) const noexcept {
    if (!(mu >= Scalar(0) && mu <= Scalar(1))) return {FuzzyStatus::InvalidMembershipLevel, {}};
    if (mu == Scalar(1)) return {FuzzyStatus::Success, {peak_, peak_}};
    // The clamps keep rounding from pushing an end point past the peak.
    return {FuzzyStatus::Success,
            {std::min(left_ + mu * (peak_ - left_), peak_),
             std::max(right_ - mu * (right_ - peak_), peak_)}};
  }

 private:
  Scalar left_{};
  Scalar peak_{};
  Scalar right_{};
  FuzzyStatus status_ = FuzzyStatus::Success;
};

/// `TriangularFuzzyNumber(l, p, r)` deduces the scalar type from the three points.
template <typename Scalar>
TriangularFuzzyNumber(Scalar, Scalar, Scalar) -> TriangularFuzzyNumber<Scalar>;
/// `TriangularFuzzyNumber(nominal, Spread{s})` (eq. 18) deduces the scalar type from p̂.
template <typename Scalar>
TriangularFuzzyNumber(Scalar, Spread<Scalar>) -> TriangularFuzzyNumber<Scalar>;

}  // namespace ampc::fuzzy
