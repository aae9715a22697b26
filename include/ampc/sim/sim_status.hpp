#pragma once
/// @file
/// Status of a simulation step (`ampc::sim::ZohPlant::advance`; codes shared with the other
/// modules: see <ampc/core/status.hpp>).

#include <ampc/core/status.hpp>

namespace ampc::sim {

/// Outcome of `ZohPlant::advance`.
enum class SimStatus {
  Success,            ///< the interval was integrated to its end within the tolerances
  NonFiniteInput,     ///< the input held NaN/Inf
  InvalidInput,       ///< the duration was not finite and positive
  InvalidOptions,     ///< tolerances or step bounds were not finite and positive
  NumericalIssue,     ///< the right-hand side produced NaN/Inf even at the smallest step
  StepSizeUnderflow,  ///< the tolerances could not be met with a representable step
  StepLimit,          ///< more step attempts than `max_attempts_per_advance` were needed
};

/// Human-readable name of a `SimStatus`.
[[nodiscard]] constexpr const char* to_string(SimStatus s) noexcept {
  switch (s) {
    case SimStatus::Success:
      return "Success";
    case SimStatus::NonFiniteInput:
      return "NonFiniteInput";
    case SimStatus::InvalidInput:
      return "InvalidInput";
    case SimStatus::InvalidOptions:
      return "InvalidOptions";
    case SimStatus::NumericalIssue:
      return "NumericalIssue";
    case SimStatus::StepSizeUnderflow:
      return "StepSizeUnderflow";
    case SimStatus::StepLimit:
      return "StepLimit";
  }
  return "Unknown";
}

}  // namespace ampc::sim
