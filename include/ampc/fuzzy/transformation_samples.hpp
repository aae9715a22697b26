#pragma once
/// @file
/// The grid of parameter combinations the transformation method evaluates, and its outputs.

#include <ampc/fuzzy/fuzzy_number.hpp>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace ampc::fuzzy {

/// Which grid the transformation method evaluates at each α-level j (Hanss 2002, ref. [4]).
enum class TransformationForm {
  /// The \f$2^n\f$ corners of the level's box \f$\prod_i [a_i^{(j)}, b_i^{(j)}]\f$: exact for
  /// models monotone in every parameter on the box; m·2^n + 1 distinct evaluations.
  Reduced,
  /// The full factorial grid of every α-cut end point of the level and the levels above it
  /// (2(m − j) + 1 values per peaked parameter): exact for every continuous model as m grows;
  /// the grids nest, so the support level's grid holds them all: (2m + 1)^n evaluations.
  General,
};

/// Human-readable name of a @ref ampc::fuzzy::TransformationForm.
[[nodiscard]] constexpr const char* to_string(TransformationForm form) noexcept {
  return form == TransformationForm::Reduced ? "Reduced" : "General";
}

/// Every model evaluation of one transformation, indexed so the influence measures (and users
/// who want the raw data) can walk each α-level's grid. n parameters, m levels, N distinct grid
/// points, K output elements. Point p combines, for each parameter i, the value
/// `coordinates[i][point_coordinates[p * n + i]]`; points are numbered in lexicographic order of
/// those coordinate indices, so the numbering does not depend on the thread count.
template <typename Scalar = double>
struct TransformationSamples {
  using OutputMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< K × N

  /// The grid form the transformation used (Reduced or General).
  TransformationForm form = TransformationForm::Reduced;
  /// m, the number of α-levels above μ = 0.
  std::size_t levels = 0;
  /// The n parameters decomposed into m + 1 cuts each (`parameters[i].cuts()[j]`).
  std::vector<FuzzyNumber<Scalar>> parameters;
  /// [i]: ascending distinct values parameter i takes anywhere in the grid.
  std::vector<std::vector<Scalar>> coordinates;
  /// [j][i]: ascending indices into coordinates[i] of level j's grid along parameter i (its
  /// first and last entries are the end points of parameter i's cut j).
  std::vector<std::vector<std::vector<std::size_t>>> level_coordinates;
  /// [j]: the point index of every node of level j's grid, row-major (the last parameter runs
  /// fastest): node (t_0, …, t_{n−1}) is entry Σ_i t_i Π_{q>i} |level_coordinates[j][q]|.
  std::vector<std::vector<std::size_t>> level_points;
  /// N × n row-major coordinate indices of the points.
  std::vector<std::size_t> point_coordinates;
  /// K × N: column p is the model output at point p.
  OutputMatrix outputs;

  /// n, the number of parameters.
  [[nodiscard]] std::size_t num_parameters() const noexcept { return parameters.size(); }
  /// N, the number of distinct grid points (= model evaluations).
  [[nodiscard]] std::size_t num_points() const noexcept {
    return parameters.empty() ? 0 : point_coordinates.size() / parameters.size();
  }
  /// K, the number of output elements (rows of @ref outputs).
  [[nodiscard]] std::size_t num_outputs() const noexcept {
    return static_cast<std::size_t>(outputs.rows());
  }
  /// Value of parameter i at point p (p < N, i < n).
  [[nodiscard]] Scalar parameter_value(std::size_t p, std::size_t i) const noexcept {
    return coordinates[i][point_coordinates[p * num_parameters() + i]];
  }
};

}  // namespace ampc::fuzzy
