#pragma once
/// @file
/// Status codes of the fuzzy-arithmetic module (codes shared with the other modules: see
/// <ampc/core/status.hpp>) and its value-plus-status result type.

#include <ampc/core/status.hpp>

namespace ampc::fuzzy {

/// Outcome of a fuzzy-number construction, a query or an analysis. Nothing in `ampc::fuzzy`
/// throws or returns NaN for bad input; it reports one of these instead.
enum class FuzzyStatus {
  Success,                 ///< valid result
  NonFiniteInput,          ///< a bound, nominal value, spread, level or query point was NaN/Inf
  InvalidSpread,           ///< relative spread not in (0, 1] (eq. 18)
  ZeroNominal,             ///< relative spread of a zero nominal value, or a Hanss normalization
                           ///< by a zero nominal parameter or output
  UnorderedBounds,         ///< triangular number with left > peak or peak > right
  TooFewCuts,              ///< α-cut form needs at least two cuts (m ≥ 1)
  NotNested,               ///< an α-cut has lower > upper or is not inside the cut below it
  InvalidMembershipLevel,  ///< μ outside [0, 1]
  InvalidLevels,           ///< number of α-levels m < 1
  NoParameters,            ///< the parameter list was empty
  InvalidParameter,        ///< a parameter did not have status Success (see `failed_index`)
  TooManyEvaluations,      ///< the grid exceeds `TransformationOptions::max_evaluations`
  EmptyOutput,             ///< the model returned an output with no elements
  InconsistentOutputSize,  ///< the model returned outputs of different lengths
  NonFiniteOutput,         ///< the model returned NaN/Inf
  ModelException,          ///< the model threw an exception
  CallbackException,       ///< the progress callback threw an exception
  Cancelled,               ///< the progress callback returned false
  NotAnalysed,             ///< influence measures of a failed transformation
  InvalidOutputIndex,      ///< output element index ≥ number of outputs
  InsufficientLevels,  ///< Hanss' degree of influence needs m ≥ 2 (its weights μ_j vanish at j = 0)
  ZeroInfluence,       ///< every influence measure is zero (a crisp output, or gain factors
                       ///< that cancel), so no share can be formed
  CheckpointIoError,   ///< a checkpoint file could not be read, created or appended to
  CheckpointCorrupt,   ///< a checkpoint file is truncated or a record fails its checksum
  CheckpointMismatch,  ///< a checkpoint file is not ampc's, or belongs to another study or build
  RemoteResult,        ///< this process evaluated grid points for another one (MPI rank 0), which
                       ///< holds the result
  InvalidInput,        ///< a parameter's α-cut end point lies outside the `NumericDomain` (see
                       ///< `failed_index`)
};

/// Human-readable name of a @ref ampc::fuzzy::FuzzyStatus.
[[nodiscard]] constexpr const char* to_string(FuzzyStatus s) noexcept {
  switch (s) {
    case FuzzyStatus::Success:
      return "Success";
    case FuzzyStatus::NonFiniteInput:
      return "NonFiniteInput";
    case FuzzyStatus::InvalidSpread:
      return "InvalidSpread";
    case FuzzyStatus::ZeroNominal:
      return "ZeroNominal";
    case FuzzyStatus::UnorderedBounds:
      return "UnorderedBounds";
    case FuzzyStatus::TooFewCuts:
      return "TooFewCuts";
    case FuzzyStatus::NotNested:
      return "NotNested";
    case FuzzyStatus::InvalidMembershipLevel:
      return "InvalidMembershipLevel";
    case FuzzyStatus::InvalidLevels:
      return "InvalidLevels";
    case FuzzyStatus::NoParameters:
      return "NoParameters";
    case FuzzyStatus::InvalidParameter:
      return "InvalidParameter";
    case FuzzyStatus::TooManyEvaluations:
      return "TooManyEvaluations";
    case FuzzyStatus::EmptyOutput:
      return "EmptyOutput";
    case FuzzyStatus::InconsistentOutputSize:
      return "InconsistentOutputSize";
    case FuzzyStatus::NonFiniteOutput:
      return "NonFiniteOutput";
    case FuzzyStatus::ModelException:
      return "ModelException";
    case FuzzyStatus::CallbackException:
      return "CallbackException";
    case FuzzyStatus::Cancelled:
      return "Cancelled";
    case FuzzyStatus::NotAnalysed:
      return "NotAnalysed";
    case FuzzyStatus::InvalidOutputIndex:
      return "InvalidOutputIndex";
    case FuzzyStatus::InsufficientLevels:
      return "InsufficientLevels";
    case FuzzyStatus::ZeroInfluence:
      return "ZeroInfluence";
    case FuzzyStatus::CheckpointIoError:
      return "CheckpointIoError";
    case FuzzyStatus::CheckpointCorrupt:
      return "CheckpointCorrupt";
    case FuzzyStatus::CheckpointMismatch:
      return "CheckpointMismatch";
    case FuzzyStatus::RemoteResult:
      return "RemoteResult";
    case FuzzyStatus::InvalidInput:
      return "InvalidInput";
  }
  return "Unknown";
}

/// A value together with the status of the call that produced it (@ref ampc::Result).
template <typename T>
using FuzzyResult = Result<T, FuzzyStatus>;

}  // namespace ampc::fuzzy
