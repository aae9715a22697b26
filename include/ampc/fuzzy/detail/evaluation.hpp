#pragma once
/// @file
/// The evaluation of a model on the grid points of a transformation, as the work an executor
/// runs (internal).

#include <ampc/fuzzy/checkpoint.hpp>
#include <ampc/fuzzy/fuzzy_model.hpp>
#include <ampc/fuzzy/status.hpp>
#include <ampc/fuzzy/transformation_samples.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace ampc::fuzzy::detail {

/// What happened while evaluating the grid.
struct EvaluationReport {
  FuzzyStatus status = FuzzyStatus::Success;
  std::size_t evaluations = 0;  ///< model calls of this run
  std::size_t restored = 0;     ///< points read from the checkpoint instead
  std::size_t failed_point = std::numeric_limits<std::size_t>::max();
};

/// The checkpoint section of the transformation @p s under @p label: its Scalar, form, levels
/// and every parameter cut, so a record can only be read back into the grid it was made on.
template <typename Scalar>
[[nodiscard]] std::uint64_t section_key(const TransformationSamples<Scalar>& s,
                                        std::string_view label) noexcept {
  Fnv1a hash;
  hash.add(std::as_bytes(std::span<const char>(label.data(), label.size())));
  hash.add_value(sizeof(Scalar)).add_value(s.form).add_value(s.levels);
  for (const FuzzyNumber<Scalar>& p : s.parameters) {
    for (const Interval<Scalar>& cut : p.cuts()) hash.add_value(cut.lower).add_value(cut.upper);
  }
  return hash.value();
}

/// A @ref ampc::fuzzy::GridWork: evaluates @p model at the points of @p s into s.outputs
/// (K × N). Each point's output goes to its own column, so the outputs do not depend on who
/// evaluated which point or in what order. Points are handed out in ascending order and none
/// above a failed one f, so every point below f is finished when the executor returns: the
/// reported failure is the lowest failing point whatever the timing.
template <typename Scalar, typename Model>
class GridEvaluation {
 public:
  using scalar_type = Scalar;  ///< the output value type
  /// progress(done, N) after every completed point, serialized; false cancels.
  using Progress = std::function<bool(std::size_t, std::size_t)>;

  /// @param checkpoint may be null; @param section this transformation's key in it
  GridEvaluation(TransformationSamples<Scalar>& s, const Model& model, const Progress& progress,
                 Checkpoint* checkpoint, std::uint64_t section)
      : s_(s), model_(model), progress_(progress), checkpoint_(checkpoint), section_(section) {}

  /// In the process holding the results, before the executor runs: restores the checkpoint's
  /// points, lists the missing ones and, when K is still unknown, evaluates the first of them
  /// here alone to learn it. A checkpoint that is not open (its open() failed) stops the run
  /// before anything is evaluated.
  void prepare() {
    if (checkpoint_ != nullptr && !checkpoint_->is_open()) {
      stop(FuzzyStatus::CheckpointIoError);
      return;
    }
    const std::size_t total = s_.num_points();
    std::vector<bool> restored(total, false);
    if (checkpoint_ != nullptr) {
      for (const auto& [p, payload] : checkpoint_->section(section_)) {
        const std::size_t k = payload.size() / sizeof(Scalar);
        if (p >= total || k == 0 || payload.size() % sizeof(Scalar) != 0 ||
            (s_.outputs.rows() != 0 && k != s_.num_outputs())) {
          stop(checkpoint_->refuse(FuzzyStatus::CheckpointMismatch,
                                   "has records that do not fit this transformation"));
          return;
        }
        if (s_.outputs.rows() == 0) resize(k);
        std::memcpy(s_.outputs.col(static_cast<Eigen::Index>(p)).data(), payload.data(),
                    payload.size());
        restored[p] = true;
        ++restored_;
      }
    }
    for (std::size_t p = 0; p < total; ++p) {
      if (!restored[p]) pending_.push_back(p);
    }
    done_ = restored_;
    if (s_.outputs.rows() == 0 && !pending_.empty()) {
      std::vector<Scalar> y;
      const std::size_t first = pending_[cursor_++];
      const FuzzyStatus status = evaluate(first, y);
      complete(first, status, y);
    }
  }

  /// The next point to evaluate, or none (all handed out, a lower point failed, stopped).
  [[nodiscard]] std::optional<std::size_t> next() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (stop_reason_ != FuzzyStatus::Success || cursor_ >= pending_.size()) return std::nullopt;
    const std::size_t p = pending_[cursor_];
    if (p > lowest_failure_) return std::nullopt;
    ++cursor_;
    return p;
  }

  /// The model at point @p p into @p y: Success, EmptyOutput, NonFiniteOutput or
  /// ModelException (the output size is checked by complete()).
  [[nodiscard]] FuzzyStatus evaluate(std::size_t p, std::vector<Scalar>& y) const {
    std::vector<Scalar> x(s_.num_parameters());
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = s_.parameter_value(p, i);
    const auto store = [&y](const auto& out) {
      y.resize(output_size(out));
      if (y.empty()) return FuzzyStatus::EmptyOutput;
      for (std::size_t k = 0; k < y.size(); ++k) {
        y[k] = output_element<Scalar>(out, k);
        if (!std::isfinite(y[k])) return FuzzyStatus::NonFiniteOutput;
      }
      return FuzzyStatus::Success;
    };
#if defined(__cpp_exceptions)
    try {
      return store(model_(std::span<const Scalar>(x)));
    } catch (...) {
      return FuzzyStatus::ModelException;
    }
#else
    return store(model_(std::span<const Scalar>(x)));
#endif
  }

  /// Records point @p p's outcome: its column (and checkpoint record) on success, else the
  /// lowest failure; then the progress callback.
  void complete(std::size_t p, FuzzyStatus status, std::span<const Scalar> y) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++evaluations_;
    if (status == FuzzyStatus::Success) {
      if (s_.outputs.rows() == 0) resize(y.size());
      if (y.size() != s_.num_outputs()) status = FuzzyStatus::InconsistentOutputSize;
    }
    if (status == FuzzyStatus::Success) {
      std::memcpy(s_.outputs.col(static_cast<Eigen::Index>(p)).data(), y.data(), y.size_bytes());
      if (checkpoint_ != nullptr &&
          checkpoint_->append(section_, p, std::as_bytes(y)) != FuzzyStatus::Success) {
        stop(FuzzyStatus::CheckpointIoError);
      }
    } else if (p < lowest_failure_) {
      lowest_failure_ = p;
      failure_status_ = status;
    }
    ++done_;
    if (!progress_ || stop_reason_ != FuzzyStatus::Success) return;
#if defined(__cpp_exceptions)
    try {
      if (!progress_(done_, s_.num_points())) stop(FuzzyStatus::Cancelled);
    } catch (...) {
      stop(FuzzyStatus::CallbackException);
    }
#else
    if (!progress_(done_, s_.num_points())) stop(FuzzyStatus::Cancelled);
#endif
  }

  /// The outcome, once the executor has returned.
  [[nodiscard]] EvaluationReport report() const {
    EvaluationReport report;
    report.evaluations = evaluations_;
    report.restored = restored_;
    if (stop_reason_ != FuzzyStatus::Success) {
      report.status = stop_reason_;
    } else if (lowest_failure_ < s_.num_points()) {
      report.status = failure_status_;
      report.failed_point = lowest_failure_;
    }
    return report;
  }

 private:
  void resize(std::size_t outputs) {
    s_.outputs.resize(static_cast<Eigen::Index>(outputs),
                      static_cast<Eigen::Index>(s_.num_points()));
  }
  void stop(FuzzyStatus reason) noexcept {
    if (stop_reason_ == FuzzyStatus::Success) stop_reason_ = reason;
  }

  TransformationSamples<Scalar>& s_;
  const Model& model_;
  const Progress& progress_;
  Checkpoint* checkpoint_;
  std::uint64_t section_;
  std::mutex mutex_;  // guards everything below once the executor runs
  std::vector<std::size_t> pending_;
  std::size_t cursor_ = 0;
  std::size_t done_ = 0;
  std::size_t evaluations_ = 0;
  std::size_t restored_ = 0;
  std::size_t lowest_failure_ = std::numeric_limits<std::size_t>::max();
  FuzzyStatus failure_status_ = FuzzyStatus::Success;
  FuzzyStatus stop_reason_ = FuzzyStatus::Success;
};

}  // namespace ampc::fuzzy::detail
