#pragma once
/// @file
/// Hanss' transformation method (paper ref. [4]): propagates fuzzy parameters through an
/// arbitrary model by evaluating it on a grid per α-level, in parallel.

#include <ampc/core/numeric_domain.hpp>
#include <ampc/fuzzy/checkpoint.hpp>
#include <ampc/fuzzy/detail/evaluation.hpp>
#include <ampc/fuzzy/detail/grid.hpp>
#include <ampc/fuzzy/executor.hpp>
#include <ampc/fuzzy/fuzzy_model.hpp>
#include <ampc/fuzzy/fuzzy_number.hpp>
#include <ampc/fuzzy/fuzzy_parameter.hpp>
#include <ampc/fuzzy/interval.hpp>
#include <ampc/fuzzy/status.hpp>
#include <ampc/fuzzy/transformation_samples.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <limits>
#include <ranges>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace ampc::fuzzy {

/// How to run a transformation. Not part of the result: the same inputs give bit-identical
/// outputs whatever these are (except a cancelled run).
struct TransformationOptions {
  /// Worker threads of the overload without an executor (a @ref ThreadExecutor), the calling
  /// thread included; 0 means all hardware threads.
  unsigned threads = std::thread::hardware_concurrency();
  /// Called as progress(done, total) after every model evaluation, from the executor's threads
  /// but never concurrently (a mutex serializes it), with done rising to total (from the number
  /// of points restored from the checkpoint). Return false to cancel: the result then has
  /// status Cancelled. May be empty.
  std::function<bool(std::size_t done, std::size_t total)> progress;
  /// An open checkpoint, or null: points it holds for this transformation are restored instead
  /// of evaluated, and every point evaluated is appended to it. Used only by the process that
  /// holds the results.
  Checkpoint* checkpoint = nullptr;
  /// This transformation's name among those sharing @ref checkpoint (e.g. the controller).
  std::string checkpoint_label;
  /// Refuse (status TooManyEvaluations), before evaluating anything, a grid with more
  /// distinct points than this, or a level count m ≥ this.
  std::size_t max_evaluations = 10'000'000;
};

/// Result of @ref ampc::fuzzy::transformation_method.
template <typename Scalar = double>
struct TransformationResult {
  /// "No index": the value of @ref failed_index when no parameter or grid point failed.
  static constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

  /// Success, or the first problem found (see @ref ampc::fuzzy::transformation_method).
  FuzzyStatus status = FuzzyStatus::Success;
  /// One fuzzy number per output element (K of them; a time series becomes a fuzzy-valued time
  /// series), each with m + 1 cuts at μ_j = j/m. Empty unless status is Success.
  std::vector<FuzzyNumber<Scalar>> outputs;
  /// Model calls made: the number of distinct grid points on success, less those restored from
  /// the checkpoint (on failure or cancellation the count reached, which may depend on timing).
  std::size_t evaluations = 0;
  /// Grid points restored from the checkpoint instead of evaluated.
  std::size_t restored = 0;
  /// InvalidParameter, InvalidInput: index of the first invalid parameter. Model failures
  /// (NonFiniteOutput, EmptyOutput, InconsistentOutputSize, ModelException): the lowest failing
  /// grid point, whatever the thread count. npos otherwise.
  std::size_t failed_index = npos;
  /// Model failures: the parameter values at that grid point (else empty).
  std::vector<Scalar> failed_point;
  /// The grid and every evaluation; the input of @ref ampc::fuzzy::influence_measures.
  TransformationSamples<Scalar> samples;

  /// True when @ref status is FuzzyStatus::Success.
  [[nodiscard]] explicit operator bool() const noexcept { return status == FuzzyStatus::Success; }
};

namespace detail {

template <typename Params>
using parameter_scalar_t = typename std::ranges::range_value_t<Params>::scalar_type;

/// Decomposes @p params and builds the grid into result.samples (status set on failure).
template <typename Params, typename Scalar = parameter_scalar_t<Params>>
[[nodiscard]] TransformationResult<Scalar> plan_transformation(const Params& params,
                                                               std::size_t levels,
                                                               TransformationForm form,
                                                               std::size_t max_evaluations) {
  TransformationResult<Scalar> result;
  if (std::ranges::empty(params)) {
    result.status = FuzzyStatus::NoParameters;
    return result;
  }
  if (levels < 1) {
    result.status = FuzzyStatus::InvalidLevels;
    return result;
  }
  if (levels >= max_evaluations) {  // refuse before allocating m + 1 cuts per parameter
    result.status = FuzzyStatus::TooManyEvaluations;
    return result;
  }
  TransformationSamples<Scalar>& s = result.samples;
  s.form = form;
  s.levels = levels;
  std::size_t index = 0;
  for (const auto& p : params) {
    FuzzyResult<FuzzyNumber<Scalar>> decomposed = decompose(p, levels);
    if (!decomposed) {
      result.status = FuzzyStatus::InvalidParameter;
      result.failed_index = index;
      s.parameters.clear();
      return result;
    }
    // The model sees these values: each must lie in the numeric domain, whatever kind of
    // parameter produced it (one check for every FuzzyParameter).
    bool in_domain = true;
    for (const Interval<Scalar>& cut : decomposed.value.cuts()) {
      in_domain = in_domain && NumericDomain<Scalar>::contains(cut.lower) &&
                  NumericDomain<Scalar>::contains(cut.upper);
    }
    if (!in_domain) {
      result.status = FuzzyStatus::InvalidInput;
      result.failed_index = index;
      s.parameters.clear();
      return result;
    }
    s.parameters.push_back(std::move(decomposed.value));
    ++index;
  }
  result.status = build_grid(s, max_evaluations);
  return result;
}

}  // namespace detail

/// Number of model evaluations @ref transformation_method would make for these arguments (the
/// number of distinct grid points), without evaluating anything; same statuses as the method.
/// For n peaked parameters that are not crisp: reduced form m·2^n + 1, general form
/// (2m + 1)^n; each crisp parameter counts as one value.
template <std::ranges::forward_range Params>
requires FuzzyParameter<std::ranges::range_value_t<Params>>
[[nodiscard]] FuzzyResult<std::size_t> count_evaluations(
    const Params& params, std::size_t levels, TransformationForm form,
    std::size_t max_evaluations = TransformationOptions{}.max_evaluations) {
  const auto planned = detail::plan_transformation(params, levels, form, max_evaluations);
  return {planned.status, planned ? planned.samples.num_points() : 0};
}

/// Hanss' transformation method [4] with retransformation.
///
/// 1. Each parameter \f$\tilde p_i\f$ is decomposed into its α-cuts
///    \f$[a_i^{(j)}, b_i^{(j)}]\f$ at \f$\mu_j = j/m\f$, j = 0 … m.
/// 2. At each level the model is evaluated on a grid inside the box
///    \f$\prod_i [a_i^{(j)}, b_i^{(j)}]\f$ (see @ref TransformationForm); a point shared by
///    several levels is evaluated once.
/// 3. Retransformation: output element k's cut j is the hull of its values on level j's grid
///    and of cut j + 1, \f$[a^{(j)}, b^{(j)}] = [\min(a^{(j+1)}, \min q),
///    \max(b^{(j+1)}, \max q)]\f$, so the output cuts are nested.
///
/// Unlike naive interval arithmetic, a parameter that occurs several times in the model takes
/// one value per evaluation, so there is no dependency problem (x − x is exactly 0).
///
/// @p executor evaluates the grid points (@ref SerialExecutor, @ref ThreadExecutor, or
/// ampc::fuzzy::mpi::MpiExecutor); the result is bit-identical for every executor, thread or
/// rank count, and for a run resumed from a checkpoint. Throws nothing but std::bad_alloc when
/// memory runs out; the model's exceptions are caught and reported (ModelException).
///
/// @param params   n ≥ 1 parameters satisfying @ref ampc::fuzzy::FuzzyParameter
///                 (e.g. `std::vector<TriangularFuzzyNumber<>>`), in the order the model
///                 receives their values
/// @param levels   m ≥ 1 α-levels above μ = 0 (the result has m + 1 cuts)
/// @param model    a @ref ampc::fuzzy::FuzzyModel; `model(std::span<const Scalar> p)` returns
///                 a scalar, an Eigen vector or a sequence of K numbers (e.g. a simulated time
///                 series); it may be called from several threads at once
/// @param form     Reduced (monotone models) or General (any model)
/// @param options  progress callback, checkpoint, evaluation limit
/// @param executor an @ref ampc::fuzzy::Executor
/// @return status Success and K output fuzzy numbers, or the first problem found:
///         NoParameters, InvalidLevels, InvalidParameter or InvalidInput (an α-cut end point
///         outside the `NumericDomain`; see failed_index), TooManyEvaluations, EmptyOutput,
///         InconsistentOutputSize, NonFiniteOutput, ModelException (see failed_index and
///         failed_point), Cancelled, CallbackException, CheckpointIoError, CheckpointMismatch (see
///         options.checkpoint->error()); RemoteResult in a process whose executor does not hold the
///         results.
template <std::ranges::forward_range Params, typename Model, Executor E>
requires FuzzyParameter<std::ranges::range_value_t<Params>> &&
    FuzzyModel<Model, detail::parameter_scalar_t<Params>>
[[nodiscard]] TransformationResult<detail::parameter_scalar_t<Params>> transformation_method(
    const Params& params, std::size_t levels, const Model& model, TransformationForm form,
    const TransformationOptions& options, E& executor) {
  using Scalar = detail::parameter_scalar_t<Params>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  TransformationResult<Scalar> result =
      detail::plan_transformation(params, levels, form, options.max_evaluations);
  if (!result) return result;
  TransformationSamples<Scalar>& s = result.samples;

  const bool holds_results = executor.holds_results();
  Checkpoint* checkpoint = holds_results ? options.checkpoint : nullptr;
  detail::GridEvaluation<Scalar, Model> work(s, model, options.progress, checkpoint,
                                             detail::section_key(s, options.checkpoint_label));
  // Every process enters run(), even when prepare() leaves nothing to do: the others wait there.
  if (holds_results) work.prepare();
  executor.run(work);
  if (!holds_results) {
    result.status = FuzzyStatus::RemoteResult;
    return result;
  }
  const detail::EvaluationReport report = work.report();
  result.evaluations = report.evaluations;
  result.restored = report.restored;
  if (report.status != FuzzyStatus::Success) {
    result.status = report.status;
    if (report.failed_point != TransformationResult<Scalar>::npos) {
      result.failed_index = report.failed_point;
      for (std::size_t i = 0; i < s.num_parameters(); ++i) {
        result.failed_point.push_back(s.parameter_value(report.failed_point, i));
      }
    }
    return result;
  }

  // Retransformation, top level first; every element of the output at once.
  const auto outputs = static_cast<Eigen::Index>(s.num_outputs());
  std::vector<Vector> lower(levels + 1), upper(levels + 1);
  for (std::size_t j = levels + 1; j-- > 0;) {
    const std::vector<std::size_t>& points = s.level_points[j];
    lower[j] = s.outputs.col(static_cast<Eigen::Index>(points.front()));
    upper[j] = lower[j];
    for (std::size_t p : points) {
      lower[j] = lower[j].cwiseMin(s.outputs.col(static_cast<Eigen::Index>(p)));
      upper[j] = upper[j].cwiseMax(s.outputs.col(static_cast<Eigen::Index>(p)));
    }
    if (j < levels) {
      lower[j] = lower[j].cwiseMin(lower[j + 1]);
      upper[j] = upper[j].cwiseMax(upper[j + 1]);
    }
  }
  result.outputs.reserve(s.num_outputs());
  for (Eigen::Index k = 0; k < outputs; ++k) {
    std::vector<Interval<Scalar>> cuts(levels + 1);
    for (std::size_t j = 0; j <= levels; ++j) cuts[j] = {lower[j](k), upper[j](k)};
    result.outputs.emplace_back(std::move(cuts));
  }
  return result;
}

/// @ref transformation_method on a @ref ThreadExecutor with `options.threads` threads.
template <std::ranges::forward_range Params, typename Model>
requires FuzzyParameter<std::ranges::range_value_t<Params>> &&
    FuzzyModel<Model, detail::parameter_scalar_t<Params>>
[[nodiscard]] TransformationResult<detail::parameter_scalar_t<Params>> transformation_method(
    const Params& params, std::size_t levels, const Model& model, TransformationForm form,
    const TransformationOptions& options = {}) {
  ThreadExecutor executor{options.threads};
  return transformation_method(params, levels, model, form, options, executor);
}

}  // namespace ampc::fuzzy
