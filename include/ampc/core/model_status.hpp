#pragma once
/// @file
/// Status of the setup-time model functions (discretization, realization) and their result type.

#include <ampc/core/status.hpp>

namespace ampc {

/// Outcome of a model construction such as `discretize_zoh` or `controllable_canonical`.
enum class ModelStatus {
  Success,              ///< the model is valid
  InvalidTimeStep,      ///< dt was not finite and positive
  NonFiniteInput,       ///< an input matrix/coefficient held NaN/Inf
  NumericalIssue,       ///< finite inputs, but the result overflowed (e.g. e^{A dt})
  InvalidInput,         ///< a finite argument outside the contract (e.g. a structure entry
                        ///< outside its matrix)
  ImproperDenominator,  ///< the transfer function's leading denominator coefficient is zero
};

/// Human-readable name of a `ModelStatus`.
[[nodiscard]] constexpr const char* to_string(ModelStatus s) noexcept {
  switch (s) {
    case ModelStatus::Success:
      return "Success";
    case ModelStatus::InvalidTimeStep:
      return "InvalidTimeStep";
    case ModelStatus::NonFiniteInput:
      return "NonFiniteInput";
    case ModelStatus::NumericalIssue:
      return "NumericalIssue";
    case ModelStatus::InvalidInput:
      return "InvalidInput";
    case ModelStatus::ImproperDenominator:
      return "ImproperDenominator";
  }
  return "Unknown";
}

/// A model together with the status of its construction (`value` is the model; on failure
/// it keeps its default, finite and harmless, never NaN); check `status` or `operator bool`.
template <typename System>
using ModelResult = Result<System, ModelStatus>;

}  // namespace ampc
