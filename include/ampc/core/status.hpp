#pragma once
/// @file
/// The status vocabulary shared by every module, `succeeded`, and the value-plus-status
/// `Result` that setup functions return.
///
/// Every call that can fail returns a module status enum (`ModelStatus`, `QpStatus`,
/// `EstimationStatus`, `MpcStatus`, `PidStatus`, `ClosedLoopStatus`, `sim::SimStatus`,
/// `fuzzy::FuzzyStatus`). The codes that mean the same in every module have the same name:
///
/// | code | meaning |
/// |---|---|
/// | `Success` | the call did what it says |
/// | `NotConfigured` | a per-sample call before a successful setup; nothing changed |
/// | `NonFiniteInput` | an argument held NaN/Inf; the call was rejected |
/// | `InvalidInput` | a finite argument outside the call's contract (an asymmetric matrix, bad
/// settings, crossed signs of infinity) | | `NumericalIssue` | valid arguments, but the result
/// would have been non-finite (overflow, an ill-conditioned factorization); nothing changed |
///
/// The other codes are module-specific (QP `Infeasible`, MPC `InvalidWeights`, ...). Every enum
/// has `to_string` and `succeeded`; `succeeded` is `s == Success` except for the two enums with
/// a second successful outcome (`EstimationStatus::Regularized`, `PidStatus::Saturated`).

#include <concepts>
#include <type_traits>

namespace ampc {

/// A status enum of ampc: a scoped enum with a `Success` code.
///
/// | expression | type | meaning |
/// |---|---|---|
/// | `E::Success` | `E` | the successful outcome |
template <typename E>
concept StatusCode = std::is_enum_v<E> && requires {
  E::Success;
};

/// True when @p s is the successful outcome of its module (overloaded for the enums with a
/// second successful code).
template <StatusCode E>
[[nodiscard]] constexpr bool succeeded(E s) noexcept {
  return s == E::Success;
}

/// A value together with the status of the call that produced it. On failure @ref value keeps
/// its default (finite and harmless, never NaN); check @ref status or `operator bool`.
/// @tparam T the value (e.g. a `DiscreteStateSpace`, a fuzzy number), @tparam Status its enum
template <typename T, StatusCode Status>
struct Result {
  Status status = Status::Success;  ///< Success, or why the call failed
  T value{};                        ///< the result; meaningful only when succeeded(status)
  /// True when succeeded(status).
  [[nodiscard]] explicit operator bool() const noexcept { return succeeded(status); }
};

}  // namespace ampc
