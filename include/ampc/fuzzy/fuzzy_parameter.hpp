#pragma once
/// @file
/// The FuzzyParameter concept (anything with α-cuts) and its decomposition into m + 1 levels.

#include <ampc/fuzzy/fuzzy_number.hpp>
#include <ampc/fuzzy/interval.hpp>
#include <ampc/fuzzy/status.hpp>
#include <ampc/fuzzy/triangular_fuzzy_number.hpp>

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <utility>
#include <vector>

namespace ampc::fuzzy {

/// An uncertain parameter of the transformation method.
///
/// | expression       | type                                  | meaning                        |
/// |------------------|---------------------------------------|--------------------------------|
/// | `P::scalar_type` | floating-point type `S`               | value type                     |
/// | `p.status()`     | `FuzzyStatus`                         | Success when `p` is valid      |
/// | `p.alpha_cut(mu)`| `FuzzyResult<Interval<S>>`            | α-cut at level μ ∈ [0, 1]      |
///
/// Models: @ref ampc::fuzzy::TriangularFuzzyNumber, @ref ampc::fuzzy::FuzzyNumber.
template <typename P>
concept FuzzyParameter = std::floating_point<typename P::scalar_type> &&
    requires(const P& p, typename P::scalar_type mu) {
  { p.status() } -> std::same_as<FuzzyStatus>;
  { p.alpha_cut(mu) } -> std::same_as<FuzzyResult<Interval<typename P::scalar_type>>>;
};

/// Decomposition of @p p into its α-cuts at μ_j = j/m, j = 0 … m (the first step of the
/// transformation method). Rounding in the parameter's cut formula can break nesting by an ulp;
/// each cut is widened to hold the cut above it so the result is always nested.
/// Status: the parameter's own status if it is invalid, InvalidLevels for m < 1.
/// @param p      parameter to decompose
/// @param levels m ≥ 1
template <FuzzyParameter P>
[[nodiscard]] FuzzyResult<FuzzyNumber<typename P::scalar_type>> decompose(const P& p,
                                                                          std::size_t levels) {
  using Scalar = typename P::scalar_type;
  if (p.status() != FuzzyStatus::Success) return {p.status(), {}};
  if (levels < 1) return {FuzzyStatus::InvalidLevels, {}};
  std::vector<Interval<Scalar>> cuts(levels + 1);
  for (std::size_t j = 0; j <= levels; ++j) {
    const Scalar mu =
        j == levels ? Scalar(1) : static_cast<Scalar>(j) / static_cast<Scalar>(levels);
    const FuzzyResult<Interval<Scalar>> cut = p.alpha_cut(mu);
    if (!cut) return {cut.status, {}};
    cuts[j] = cut.value;
  }
  for (std::size_t j = levels; j-- > 0;) {
    cuts[j].lower = std::min(cuts[j].lower, cuts[j + 1].lower);
    cuts[j].upper = std::max(cuts[j].upper, cuts[j + 1].upper);
  }
  FuzzyNumber<Scalar> number(std::move(cuts));
  const FuzzyStatus status = number.status();
  return {status, std::move(number)};
}

}  // namespace ampc::fuzzy
