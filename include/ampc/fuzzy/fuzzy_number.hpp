#pragma once
/// @file
/// Fuzzy number in α-cut form: m + 1 nested intervals at the levels μ_j = j/m.

#include <ampc/fuzzy/interval.hpp>
#include <ampc/fuzzy/status.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace ampc::fuzzy {

/// True when @p cuts are finite, each has lower ≤ upper, and each lies inside the one before
/// it (cuts[j + 1] ⊆ cuts[j]), i.e. they can be the α-cuts of a fuzzy number at rising levels.
template <typename Scalar>
[[nodiscard]] bool are_nested(std::span<const Interval<Scalar>> cuts) noexcept {
  for (std::size_t j = 0; j < cuts.size(); ++j) {
    const Interval<Scalar>& c = cuts[j];
    if (!(std::isfinite(c.lower) && std::isfinite(c.upper) && c.lower <= c.upper)) return false;
    if (j > 0 && !cuts[j - 1].contains(c)) return false;
  }
  return true;
}

/// Fuzzy number \f$\tilde q\f$ in α-cut (decomposed) form, the representation the
/// transformation method works in (Hanss 2002, paper ref. [4]): cut j, j = 0 … m, is the
/// interval \f$[a^{(j)}, b^{(j)}] = \{x : \mu(x) \ge \mu_j\}\f$ at \f$\mu_j = j/m\f$; cut 0 is
/// the (closed) support, cut m the core. Between the levels the membership function is the
/// piecewise-linear interpolation of the cut end points, so @ref membership and @ref alpha_cut
/// at any μ are consistent with each other and exact for triangular numbers.
///
/// An invalid construction (fewer than two cuts, NaN/Inf, cuts not nested) records why in
/// @ref status() and holds no cuts; analyses reject it with `FuzzyStatus::InvalidParameter`.
template <typename Scalar = double>
class FuzzyNumber {
 public:
  using scalar_type = Scalar;  ///< floating-point type of the cut end points

  /// No cuts; status TooFewCuts.
  FuzzyNumber() noexcept = default;

  /// From the cuts at μ_j = j/m, j = 0 … m (so m = cuts.size() − 1 ≥ 1).
  /// Precondition (else TooFewCuts / NonFiniteInput / NotNested): at least two cuts, all
  /// finite, @ref are_nested.
  explicit FuzzyNumber(std::vector<Interval<Scalar>> cuts) noexcept : cuts_(std::move(cuts)) {
    if (cuts_.size() < 2) {
      status_ = FuzzyStatus::TooFewCuts;
    } else if (!are_nested(std::span<const Interval<Scalar>>(cuts_))) {
      status_ = all_finite() ? FuzzyStatus::NotNested : FuzzyStatus::NonFiniteInput;
    } else {
      status_ = FuzzyStatus::Success;
    }
    if (status_ != FuzzyStatus::Success) cuts_.clear();
  }

  /// Success, or why the constructor rejected its cuts.
  [[nodiscard]] FuzzyStatus status() const noexcept { return status_; }
  /// True when @ref status() is FuzzyStatus::Success.
  [[nodiscard]] explicit operator bool() const noexcept { return status_ == FuzzyStatus::Success; }

  /// Number of levels m (cuts().size() − 1); 0 when invalid.
  [[nodiscard]] std::size_t levels() const noexcept { return cuts_.empty() ? 0 : cuts_.size() - 1; }
  /// The m + 1 cuts; cuts()[j] is the α-cut at μ_j = j/m. Empty when invalid.
  [[nodiscard]] const std::vector<Interval<Scalar>>& cuts() const noexcept { return cuts_; }
  /// Cut 0, the closed support (an empty interval {0, 0} when invalid).
  [[nodiscard]] Interval<Scalar> support() const noexcept {
    return cuts_.empty() ? Interval<Scalar>{} : cuts_.front();
  }
  /// Cut m, the core (μ = 1).
  [[nodiscard]] Interval<Scalar> core() const noexcept {
    return cuts_.empty() ? Interval<Scalar>{} : cuts_.back();
  }

  /// μ(x) ∈ [0, 1], interpolated linearly between the levels; 0 outside the support, for NaN
  /// and for an invalid number.
  [[nodiscard]] Scalar membership(Scalar x) const noexcept {
    if (cuts_.empty() || !cuts_.front().contains(x)) return Scalar(0);
    // Nested cuts: "cut j contains x" holds for j = 0 … J and fails above; bisect for J.
    std::size_t inside = 0;
    std::size_t outside = cuts_.size();
    while (outside - inside > 1) {
      const std::size_t mid = inside + (outside - inside) / 2;
      (cuts_[mid].contains(x) ? inside : outside) = mid;
    }
    const std::size_t m = levels();
    if (inside == m) return Scalar(1);
    const Interval<Scalar>& here = cuts_[inside];
    const Interval<Scalar>& above = cuts_[inside + 1];
    // x lies in cut J but not in cut J + 1, so the divisor below is positive.
    const Scalar fraction = x < above.lower ? (x - here.lower) / (above.lower - here.lower)
                                            : (here.upper - x) / (here.upper - above.upper);
    return (static_cast<Scalar>(inside) + fraction) / static_cast<Scalar>(m);
  }

  /// α-cut at any level μ ∈ [0, 1], interpolated linearly between the stored levels (the
  /// inverse of @ref membership); μ = j/m returns cut j exactly. Status
  /// InvalidMembershipLevel for μ outside [0, 1] (NaN included), or the number's own status.
  [[nodiscard]] FuzzyResult<Interval<Scalar>> alpha_cut(Scalar mu) const noexcept {
    if (cuts_.empty()) return {status_, {}};
    if (!(mu >= Scalar(0) && mu <= Scalar(1))) return {FuzzyStatus::InvalidMembershipLevel, {}};
    const Scalar m = static_cast<Scalar>(levels());
    const Scalar position = mu * m;
    // j/m * m is not always exactly j in floating point; snap so stored cuts come back exact.
    const Scalar nearest = std::round(position);
    if (std::abs(position - nearest) <= Scalar(8) * std::numeric_limits<Scalar>::epsilon() * m) {
      return {FuzzyStatus::Success, cuts_[static_cast<std::size_t>(nearest)]};
    }
    const auto j = static_cast<std::size_t>(std::floor(position));
    const Scalar fraction = position - static_cast<Scalar>(j);
    const Interval<Scalar>& here = cuts_[j];
    const Interval<Scalar>& above = cuts_[j + 1];
    return {FuzzyStatus::Success,
            {here.lower + fraction * (above.lower - here.lower),
             here.upper - fraction * (here.upper - above.upper)}};
  }

 private:
  [[nodiscard]] bool all_finite() const noexcept {
    for (const Interval<Scalar>& c : cuts_) {
      if (!(std::isfinite(c.lower) && std::isfinite(c.upper))) return false;
    }
    return true;
  }

  std::vector<Interval<Scalar>> cuts_;
  FuzzyStatus status_ = FuzzyStatus::TooFewCuts;
};

}  // namespace ampc::fuzzy
