#pragma once
/// @file
/// What the transformation method can analyse: a callable from parameter values to a scalar,
/// an Eigen vector or a time series.

#include <Eigen/Core>

#include <concepts>
#include <cstddef>
#include <functional>
#include <ranges>
#include <span>
#include <type_traits>

namespace ampc::fuzzy {

namespace detail {

template <typename R>
concept EigenVector = std::derived_from<R, Eigen::DenseBase<R>> && bool(R::IsVectorAtCompileTime);

template <typename R>
concept CharacterOrBool =
    std::same_as<R, bool> || std::same_as<R, char> || std::same_as<R, wchar_t> ||
    std::same_as<R, char8_t> || std::same_as<R, char16_t> || std::same_as<R, char32_t>;

/// A number: arithmetic, but not bool or a character type (a std::string is not a time series).
template <typename R>
concept ArithmeticValue = std::is_arithmetic_v<R> && !CharacterOrBool<R>;

template <typename R>
concept ArithmeticRange =
    std::ranges::random_access_range<const R> && std::ranges::sized_range<const R> &&
    ArithmeticValue<std::remove_cvref_t<std::ranges::range_value_t<const R>>>;

}  // namespace detail

/// A model result: one number, or a sequence of numbers (a fixed-size or dynamic Eigen vector,
/// `std::vector`, `std::array`, … — e.g. a sampled time series). Each element becomes one
/// fuzzy number of the transformation result.
template <typename R>
concept ModelOutput =
    detail::ArithmeticValue<R> || detail::EigenVector<R> || detail::ArithmeticRange<R>;

/// A model the transformation method can evaluate.
///
/// | expression   | type                             | meaning                                 |
/// |--------------|----------------------------------|-----------------------------------------|
/// | `model(p)`   | an @ref ampc::fuzzy::ModelOutput | output for the parameter values `p` (a  |
/// |              |                                  | `std::span<const Scalar>` of length n,  |
/// |              |                                  | in the order the parameters were given) |
///
/// `model` is called through a `const` reference from several threads at once, so it must not
/// modify shared state (build each simulation's state inside the call). Every call must return
/// the same number of elements.
template <typename Model, typename Scalar>
concept FuzzyModel = std::invocable<const Model&, std::span<const Scalar>> &&
    ModelOutput<std::remove_cvref_t<std::invoke_result_t<const Model&, std::span<const Scalar>>>>;

namespace detail {

/// Number of elements of a model output.
template <ModelOutput R>
[[nodiscard]] std::size_t output_size(const R& y) noexcept {
  if constexpr (ArithmeticValue<R>) {
    return 1;
  } else if constexpr (EigenVector<R>) {
    return static_cast<std::size_t>(y.size());
  } else {
    return static_cast<std::size_t>(std::ranges::size(y));
  }
}

/// Element k < output_size(y) of a model output, converted to Scalar.
template <typename Scalar, ModelOutput R>
[[nodiscard]] Scalar output_element(const R& y, std::size_t k) noexcept {
  if constexpr (ArithmeticValue<R>) {
    return static_cast<Scalar>(y);
  } else if constexpr (EigenVector<R>) {
    return static_cast<Scalar>(y.coeff(static_cast<Eigen::Index>(k)));
  } else {
    return static_cast<Scalar>(std::ranges::begin(y)[static_cast<std::ptrdiff_t>(k)]);
  }
}

}  // namespace detail

}  // namespace ampc::fuzzy
