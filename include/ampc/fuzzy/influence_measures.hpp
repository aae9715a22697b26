#pragma once
/// @file
/// Influence measures of the transformation method: how much each fuzzy parameter contributes
/// to the uncertainty of an output (Hanss 2002, ref. [4]; Gauger, Turrin, Hanss, Gaul 2008,
/// ref. [3]). Computed from the evaluations already made, no new model calls.

#include <ampc/fuzzy/status.hpp>
#include <ampc/fuzzy/transformation_method.hpp>
#include <ampc/fuzzy/transformation_samples.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace ampc::fuzzy {

/// Influence measures of one output element. Tables have one row per α-level j = 0 … m − 1
/// (μ_j = j/m; the core level m has no width) and one column per parameter i. With the grid
/// lines of level j parallel to parameter i's axis — the sets of grid points that differ only
/// in parameter i, ordered by it; \f$L_i^{(j)}\f$ of them, each with end values
/// \f$q_{\text{first}}\f$ at \f$a_i^{(j)}\f$ and \f$q_{\text{last}}\f$ at \f$b_i^{(j)}\f$:
///
/// - gain factor (Hanss [4]): \f$\eta_i^{(j)} = \frac{1}{L_i^{(j)}}\sum_{\text{lines}}
///   \frac{q_{\text{last}} - q_{\text{first}}}{b_i^{(j)} - a_i^{(j)}}\f$ — in the reduced form
///   the mean over the \f$2^{n-1}\f$ box edges along axis i;
/// - normalized gain factor \f$\bar\eta_i^{(j)} = \eta_i^{(j)}\,\bar p_i / \bar q\f$ with the
///   nominal (core midpoint) values \f$\bar p_i\f$ and \f$\bar q\f$;
/// - degree of influence \f$\rho_i = \sum_j \mu_j |\bar\eta_i^{(j)}| \big/
///   \sum_l \sum_j \mu_j |\bar\eta_l^{(j)}|\f$;
/// - absolute influence (after Gauger et al. [3]): \f$\kappa_i^{(j)} = \frac{1}{L_i^{(j)}}
///   \sum_{\text{lines}} (\max_{\text{line}} q - \min_{\text{line}} q)\f$, the mean range of the
///   output along parameter i, in output units; for models that are sums of one-parameter
///   terms \f$\sum_i \kappa_i^{(j)}\f$ is the output width at level j;
/// - relative influence \f$\kappa_i^{(j)} / \sum_l \kappa_l^{(j)}\f$ and the share
///   \f$\sum_j \kappa_i^{(j)} / \sum_l \sum_j \kappa_l^{(j)}\f$, parameter i's part of the
///   output's membership-weighted width (the discretized area under its membership function).
///
/// A parameter that is crisp at a level has η = κ = 0 there. Undefined values are 0 and
/// flagged by the statuses; nothing is NaN.
template <typename Scalar = double>
struct InfluenceMeasures {
  /// m × n table, entry (j, i) for level j and parameter i.
  using Table = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  /// n-vector, entry i for parameter i.
  using PerParameter = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  /// Success, NotAnalysed (the transformation failed) or InvalidOutputIndex; nothing below is
  /// filled unless Success.
  FuzzyStatus status = FuzzyStatus::Success;

  /// m × n, \f$\eta_i^{(j)}\f$.
  Table gain_factors;
  /// m × n, \f$\bar\eta_i^{(j)}\f$ (zeros unless normalization_status is Success).
  Table normalized_gain_factors;
  /// n, \f$\rho_i\f$, summing to 1 (zeros unless degree_status is Success).
  PerParameter degree_of_influence;
  /// Success; ZeroNominal (nominal output is 0, or an uncertain parameter's nominal value
  /// is 0: the normalization is undefined); InsufficientLevels (m = 1: every weight μ_j is
  /// 0); ZeroInfluence (all normalized gain factors are 0).
  FuzzyStatus degree_status = FuzzyStatus::Success;

  /// m × n, \f$\kappa_i^{(j)}\f$.
  Table absolute;
  /// m × n, per-level shares, each row summing to 1 (a zero row where the output is crisp).
  Table relative;
  /// n, each parameter's share of the output uncertainty, summing to 1 (zeros when
  /// shares_status is ZeroInfluence, i.e. the output is crisp).
  PerParameter shares;
  /// Success or ZeroInfluence.
  FuzzyStatus shares_status = FuzzyStatus::Success;

  /// True when @ref status is FuzzyStatus::Success.
  [[nodiscard]] explicit operator bool() const noexcept { return status == FuzzyStatus::Success; }
};

/// Influence measures of output element @p output of a successful transformation (both forms;
/// for the general form the lines run through the interior grid too, so κ sees non-monotone
/// dependence that the end values miss).
/// @param result a Success result of @ref ampc::fuzzy::transformation_method
/// @param output output element index, < result.outputs.size()
template <typename Scalar>
[[nodiscard]] InfluenceMeasures<Scalar> influence_measures(
    const TransformationResult<Scalar>& result, std::size_t output) {
  InfluenceMeasures<Scalar> im;
  if (!result) {
    im.status = FuzzyStatus::NotAnalysed;
    return im;
  }
  if (output >= result.outputs.size()) {
    im.status = FuzzyStatus::InvalidOutputIndex;
    return im;
  }
  const TransformationSamples<Scalar>& s = result.samples;
  const std::size_t n = s.num_parameters();
  const std::size_t m = s.levels;
  const auto rows = static_cast<Eigen::Index>(m);
  const auto cols = static_cast<Eigen::Index>(n);
  const auto q = [&](std::size_t point) {
    return s.outputs(static_cast<Eigen::Index>(output), static_cast<Eigen::Index>(point));
  };

  im.gain_factors.setZero(rows, cols);
  im.absolute.setZero(rows, cols);
  for (std::size_t j = 0; j < m; ++j) {
    const std::vector<std::vector<std::size_t>>& axes = s.level_coordinates[j];
    const std::vector<std::size_t>& points = s.level_points[j];
    std::size_t stride = 1;  // Π_{l>i} |axis l| (row-major, last axis fastest)
    for (std::size_t i = n; i-- > 0; stride *= axes[i].size()) {
      const std::size_t length = axes[i].size();
      if (length < 2) continue;
      const Scalar width = s.coordinates[i][axes[i].back()] - s.coordinates[i][axes[i].front()];
      const std::size_t blocks = points.size() / (length * stride);
      Scalar slope_sum(0);
      Scalar range_sum(0);
      for (std::size_t block = 0; block < blocks; ++block) {
        for (std::size_t inner = 0; inner < stride; ++inner) {
          const std::size_t base = block * length * stride + inner;
          Scalar low = q(points[base]);
          Scalar high = low;
          for (std::size_t t = 1; t < length; ++t) {
            const Scalar v = q(points[base + t * stride]);
            low = std::min(low, v);
            high = std::max(high, v);
          }
          slope_sum += (q(points[base + (length - 1) * stride]) - q(points[base])) / width;
          range_sum += high - low;
        }
      }
      const auto lines = static_cast<Scalar>(blocks * stride);
      im.gain_factors(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) =
          slope_sum / lines;
      im.absolute(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = range_sum / lines;
    }
  }

  // Hanss: normalized gain factors and the μ-weighted degree of influence.
  im.normalized_gain_factors.setZero(rows, cols);
  im.degree_of_influence.setZero(cols);
  const Scalar nominal_output = result.outputs[output].core().midpoint();
  bool normalizable = nominal_output != Scalar(0);
  for (std::size_t i = 0; i < n; ++i) {
    const Scalar nominal = s.parameters[i].core().midpoint();
    if (s.parameters[i].support().width() > Scalar(0) && nominal == Scalar(0)) {
      normalizable = false;
    }
    if (normalizable) {
      im.normalized_gain_factors.col(static_cast<Eigen::Index>(i)) =
          im.gain_factors.col(static_cast<Eigen::Index>(i)) * (nominal / nominal_output);
    }
  }
  if (!normalizable) {
    im.normalized_gain_factors.setZero();
    im.degree_status = FuzzyStatus::ZeroNominal;
  } else if (m < 2) {
    im.degree_status = FuzzyStatus::InsufficientLevels;
  } else {
    for (std::size_t j = 0; j < m; ++j) {
      const Scalar mu = static_cast<Scalar>(j) / static_cast<Scalar>(m);
      im.degree_of_influence +=
          mu * im.normalized_gain_factors.row(static_cast<Eigen::Index>(j)).transpose().cwiseAbs();
    }
    const Scalar total = im.degree_of_influence.sum();
    if (total > Scalar(0)) {
      im.degree_of_influence /= total;
    } else {
      im.degree_status = FuzzyStatus::ZeroInfluence;
    }
  }

  // Absolute measures → per-level relative measures and overall shares.
  im.relative.setZero(rows, cols);
  for (Eigen::Index j = 0; j < rows; ++j) {
    const Scalar level_total = im.absolute.row(j).sum();
    if (level_total > Scalar(0)) im.relative.row(j) = im.absolute.row(j) / level_total;
  }
  im.shares = im.absolute.colwise().sum().transpose();
  const Scalar total = im.shares.sum();
  if (total > Scalar(0)) {
    im.shares /= total;
  } else {
    im.shares_status = FuzzyStatus::ZeroInfluence;
  }
  return im;
}

}  // namespace ampc::fuzzy
