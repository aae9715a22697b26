#include <ampc/fuzzy/fuzzy.hpp>

#include <ampc_test_support.hpp>

#include <span>
#include <vector>

namespace fuzzy_influence_measures_test {

namespace fz = ampc::fuzzy;
using Params = std::vector<fz::TriangularFuzzyNumber<double>>;
using Span = std::span<const double>;

namespace {

constexpr auto both_forms = {fz::TransformationForm::Reduced, fz::TransformationForm::General};

fz::TransformationResult<double> run(const Params& p, std::size_t m, auto model,
                                     fz::TransformationForm form) {
  fz::TransformationOptions options;
  options.threads = 1;
  return fz::transformation_method(p, m, model, form, options);
}

double mu_of(std::size_t j, std::size_t m) {
  return static_cast<double>(j) / static_cast<double>(m);
}

}  // namespace

TEST_CASE("influence measures: a parameter the model ignores has no influence") {
  const Params p{{1.0, 2.0, 4.0}, {2.0, 3.0, 4.0}};
  for (auto form : both_forms) {
    CAPTURE(fz::to_string(form));
    const auto r = run(
        p, 4, [](Span v) { return v[0] * v[0] + 3.0; }, form);
    REQUIRE(r);
    const auto im = fz::influence_measures(r, 0);
    REQUIRE(im.status == fz::FuzzyStatus::Success);
    REQUIRE(im.shares_status == fz::FuzzyStatus::Success);
    REQUIRE(im.degree_status == fz::FuzzyStatus::Success);
    CHECK(im.gain_factors.col(1).isZero(0.0));
    CHECK(im.absolute.col(1).isZero(0.0));
    CHECK(im.relative.col(1).isZero(0.0));
    CHECK(im.shares(1) == 0.0);
    CHECK(im.shares(0) == 1.0);
    CHECK(im.degree_of_influence(1) == 0.0);
    CHECK(im.degree_of_influence(0) == 1.0);
  }
}

TEST_CASE("influence measures: sum p1 + p2, derived by hand") {
  // p1 = ⟨1, 2, 3⟩, p2 = ⟨0, 3, 8⟩: level widths w1 = 2(1 − μ), w2 = 8(1 − μ).
  // κ_i = w_i (the output moves by w_i along every edge), so every level's shares and the
  // overall shares are 2/10 and 8/10, and κ1 + κ2 is the output width.
  // Gain factors are 1; normalized by the nominal values 2, 3 and output 5: 2/5 and 3/5 at
  // every level, hence the degree of influence 0.4, 0.6 (it weighs slopes, not widths).
  const Params p{{1.0, 2.0, 3.0}, {0.0, 3.0, 8.0}};
  constexpr std::size_t m = 4;
  for (auto form : both_forms) {
    CAPTURE(fz::to_string(form));
    const auto r = run(
        p, m, [](Span v) { return v[0] + v[1]; }, form);
    REQUIRE(r);
    const auto im = fz::influence_measures(r, 0);
    REQUIRE(im);
    REQUIRE(im.absolute.rows() == static_cast<Eigen::Index>(m));
    REQUIRE(im.absolute.cols() == 2);
    for (std::size_t j = 0; j < m; ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      const double mu = mu_of(j, m);
      CHECK(im.absolute(row, 0) == doctest::Approx(2 * (1 - mu)));
      CHECK(im.absolute(row, 1) == doctest::Approx(8 * (1 - mu)));
      CHECK(im.absolute.row(row).sum() == doctest::Approx(r.outputs[0].cuts()[j].width()));
      CHECK(im.relative(row, 0) == doctest::Approx(0.2));
      CHECK(im.relative(row, 1) == doctest::Approx(0.8));
      CHECK(im.gain_factors(row, 0) == doctest::Approx(1.0));
      CHECK(im.gain_factors(row, 1) == doctest::Approx(1.0));
      CHECK(im.normalized_gain_factors(row, 0) == doctest::Approx(0.4));
      CHECK(im.normalized_gain_factors(row, 1) == doctest::Approx(0.6));
    }
    CHECK(im.shares(0) == doctest::Approx(0.2));
    CHECK(im.shares(1) == doctest::Approx(0.8));
    CHECK(im.degree_of_influence(0) == doctest::Approx(0.4));
    CHECK(im.degree_of_influence(1) == doctest::Approx(0.6));
  }
}

TEST_CASE("influence measures: product p1·p2, derived by hand") {
  // p1 = ⟨1, 2, 3⟩, p2 = ⟨2, 3, 4⟩, cuts [1 + μ, 3 − μ] and [2 + μ, 4 − μ].
  // Along p1 the output changes by w1·p2 with p2 at its cut ends (or, in the general form, at
  // points symmetric about 3): mean range κ1 = 2(1 − μ)·3, likewise κ2 = 2(1 − μ)·2, so the
  // shares are 0.6 and 0.4 at every level; κ1 + κ2 = 10(1 − μ) = (3 − μ)(4 − μ) − (1 + μ)(2 + μ),
  // the output width. Gain factors are the mean of the other factor, 3 and 2; normalized by the
  // nominal values 2, 3 and output 6 both are 1: degree of influence 0.5, 0.5.
  const Params p{{1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}};
  constexpr std::size_t m = 5;
  for (auto form : both_forms) {
    CAPTURE(fz::to_string(form));
    const auto r = run(
        p, m, [](Span v) { return v[0] * v[1]; }, form);
    REQUIRE(r);
    const auto im = fz::influence_measures(r, 0);
    REQUIRE(im);
    for (std::size_t j = 0; j < m; ++j) {
      const auto row = static_cast<Eigen::Index>(j);
      const double mu = mu_of(j, m);
      CHECK(im.absolute(row, 0) == doctest::Approx(6 * (1 - mu)));
      CHECK(im.absolute(row, 1) == doctest::Approx(4 * (1 - mu)));
      CHECK(im.absolute.row(row).sum() == doctest::Approx(10 * (1 - mu)));
      CHECK(im.absolute.row(row).sum() == doctest::Approx(r.outputs[0].cuts()[j].width()));
      CHECK(im.relative(row, 0) == doctest::Approx(0.6));
      CHECK(im.gain_factors(row, 0) == doctest::Approx(3.0));
      CHECK(im.gain_factors(row, 1) == doctest::Approx(2.0));
      CHECK(im.normalized_gain_factors(row, 0) == doctest::Approx(1.0));
      CHECK(im.normalized_gain_factors(row, 1) == doctest::Approx(1.0));
    }
    CHECK(im.shares(0) == doctest::Approx(0.6));
    CHECK(im.shares(1) == doctest::Approx(0.4));
    CHECK(im.degree_of_influence(0) == doctest::Approx(0.5));
    CHECK(im.degree_of_influence(1) == doctest::Approx(0.5));
  }
}

TEST_CASE("influence measures: level-dependent influence, p1² + p2") {
  // p1 = ⟨1, 2, 4⟩ (cut [1 + μ, 4 − 2μ]), p2 = ⟨0, 3, 6⟩ (cut [3μ, 6 − 3μ]), m = 4.
  // η1 = ((4 − 2μ)² − (1 + μ)²)/(3 − 3μ) = 5 − μ, η2 = 1; nominal output 4 + 3 = 7:
  // η̄1 = 2(5 − μ)/7, η̄2 = 3/7. Weights μ = 1/4, 1/2, 3/4 (μ = 0 weighs 0):
  // Σ μ·2(5 − μ) = 13.25, Σ μ·3 = 4.5, so ρ1 = 13.25/17.75.
  // κ1 = (4 − 2μ)² − (1 + μ)² = 15 − 18μ + 3μ²: 15, 10.6875, 6.75, 3.1875 (Σ 35.625);
  // κ2 = 6(1 − μ): 6, 4.5, 3, 1.5 (Σ 15): share1 = 35.625/50.625 = 19/27.
  const Params p{{1.0, 2.0, 4.0}, {0.0, 3.0, 6.0}};
  const auto r = run(
      p, 4, [](Span v) { return v[0] * v[0] + v[1]; }, fz::TransformationForm::Reduced);
  REQUIRE(r);
  const auto im = fz::influence_measures(r, 0);
  REQUIRE(im);
  REQUIRE(im.degree_status == fz::FuzzyStatus::Success);
  for (std::size_t j = 0; j < 4; ++j) {
    const auto row = static_cast<Eigen::Index>(j);
    const double mu = mu_of(j, 4);
    CHECK(im.gain_factors(row, 0) == doctest::Approx(5 - mu));
    CHECK(im.gain_factors(row, 1) == doctest::Approx(1.0));
    CHECK(im.absolute(row, 0) == doctest::Approx(15 - 18 * mu + 3 * mu * mu));
    CHECK(im.absolute(row, 1) == doctest::Approx(6 * (1 - mu)));
  }
  CHECK(im.degree_of_influence(0) == doctest::Approx(13.25 / 17.75));
  CHECK(im.degree_of_influence(1) == doctest::Approx(4.5 / 17.75));
  CHECK(im.shares(0) == doctest::Approx(19.0 / 27.0));
  CHECK(im.shares(1) == doctest::Approx(8.0 / 27.0));
}

TEST_CASE("influence measures: non-monotone dependence — end values miss it, grid lines do not") {
  // p1 = ⟨−1, 0, 1⟩ enters as p1²: symmetric, so q(b1) − q(a1) = 0 at every level and both the
  // gain factor and the reduced form's κ1 vanish. The general form's lines pass through p1 = 0:
  // κ1 = (1 − μ)², while κ2 = 2(1 − μ) for p2 = ⟨1, 2, 3⟩, and κ1 + κ2 is the output width
  // [1 + μ, (1 − μ)² + 3 − μ]. m = 2: share1 = (1 + 0.25)/(1 + 0.25 + 2 + 1) = 1.25/4.25.
  // The nominal value of p1 is 0, so Hanss' normalization (and degree of influence) is undefined.
  const Params p{{-1.0, 0.0, 1.0}, {1.0, 2.0, 3.0}};
  const auto model = [](Span v) { return v[0] * v[0] + v[1]; };
  const auto general = run(p, 2, model, fz::TransformationForm::General);
  const auto reduced = run(p, 2, model, fz::TransformationForm::Reduced);
  REQUIRE(general);
  REQUIRE(reduced);
  const auto g = fz::influence_measures(general, 0);
  const auto r = fz::influence_measures(reduced, 0);
  REQUIRE(g);
  REQUIRE(r);
  for (std::size_t j = 0; j < 2; ++j) {
    const auto row = static_cast<Eigen::Index>(j);
    const double mu = mu_of(j, 2);
    CHECK(g.gain_factors(row, 0) == 0.0);
    CHECK(r.gain_factors(row, 0) == 0.0);
    CHECK(r.absolute(row, 0) == 0.0);
    CHECK(g.absolute(row, 0) == doctest::Approx((1 - mu) * (1 - mu)));
    CHECK(g.absolute(row, 1) == doctest::Approx(2 * (1 - mu)));
    CHECK(g.absolute.row(row).sum() == doctest::Approx(general.outputs[0].cuts()[j].width()));
  }
  CHECK(g.shares(0) == doctest::Approx(1.25 / 4.25));
  CHECK(r.shares(0) == 0.0);
  CHECK(g.degree_status == fz::FuzzyStatus::ZeroNominal);
  CHECK(g.degree_of_influence.isZero(0.0));
  CHECK(g.normalized_gain_factors.isZero(0.0));
}

TEST_CASE("influence measures: a time series has one set of measures per sample") {
  // q_k = k·p1 + p2: κ1 = k·w1, κ2 = w2, share1 = k w1 / (k w1 + w2); w1 = 2, w2 = 4 at μ = 0.
  const Params p{{1.0, 2.0, 3.0}, {1.0, 3.0, 5.0}};
  const auto r = run(
      p, 3,
      [](Span v) {
        return std::vector<double>{0 * v[0] + v[1], v[0] + v[1], 2 * v[0] + v[1]};
      },
      fz::TransformationForm::Reduced);
  REQUIRE(r);
  REQUIRE(r.outputs.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto im = fz::influence_measures(r, k);
    REQUIRE(im);
    const double kw1 = 2.0 * static_cast<double>(k);
    CHECK(im.shares(0) == doctest::Approx(kw1 / (kw1 + 4.0)));
  }
}

TEST_CASE("influence measures: statuses") {
  const Params p{{1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}};
  const auto product = [](Span v) { return v[0] * v[1]; };
  const auto r = run(p, 3, product, fz::TransformationForm::Reduced);
  REQUIRE(r);
  CHECK(fz::influence_measures(r, 1).status == fz::FuzzyStatus::InvalidOutputIndex);

  fz::TransformationResult<double> failed = run(
      p, 3, [](Span) { return std::vector<double>{}; }, fz::TransformationForm::Reduced);
  REQUIRE(!failed);
  const auto none = fz::influence_measures(failed, 0);
  CHECK(none.status == fz::FuzzyStatus::NotAnalysed);
  CHECK(none.shares.size() == 0);

  // m = 1: only the support level, whose weight μ_0 is 0 in Hanss' degree of influence; the
  // shares are still defined.
  const auto coarse =
      fz::influence_measures(run(p, 1, product, fz::TransformationForm::Reduced), 0);
  REQUIRE(coarse);
  CHECK(coarse.degree_status == fz::FuzzyStatus::InsufficientLevels);
  CHECK(coarse.degree_of_influence.isZero(0.0));
  CHECK(coarse.shares(0) == doctest::Approx(0.6));

  // A crisp output: nothing has a share.
  const auto constant =
      fz::influence_measures(run(
                                 p, 3, [](Span) { return 2.0; }, fz::TransformationForm::General),
                             0);
  REQUIRE(constant);
  CHECK(constant.shares_status == fz::FuzzyStatus::ZeroInfluence);
  CHECK(constant.degree_status == fz::FuzzyStatus::ZeroInfluence);
  CHECK(constant.shares.isZero(0.0));
  CHECK(constant.relative.isZero(0.0));

  // Nominal output 0: normalized gain factors undefined.
  const auto difference = fz::influence_measures(
      run(
          Params{{1.0, 2.0, 3.0}, {0.0, 2.0, 4.0}}, 3, [](Span v) { return v[0] - v[1]; },
          fz::TransformationForm::Reduced),
      0);
  REQUIRE(difference);
  CHECK(difference.degree_status == fz::FuzzyStatus::ZeroNominal);
  CHECK(difference.shares(1) == doctest::Approx(2.0 / 3.0));

  // A crisp parameter has no influence and needs no normalization.
  const auto with_crisp = fz::influence_measures(
      run(
          Params{{1.0, 2.0, 3.0}, {0.0, 0.0, 0.0}}, 3, [](Span v) { return v[0] + v[1]; },
          fz::TransformationForm::General),
      0);
  REQUIRE(with_crisp);
  CHECK(with_crisp.degree_status == fz::FuzzyStatus::Success);
  CHECK(with_crisp.shares(1) == 0.0);
  CHECK(with_crisp.degree_of_influence(0) == 1.0);
}

TEST_CASE("influence measures: float instantiation") {
  const std::vector<fz::TriangularFuzzyNumber<float>> p{{1.0f, 2.0f, 3.0f}, {2.0f, 3.0f, 4.0f}};
  fz::TransformationOptions options;
  options.threads = 1;
  const auto r = fz::transformation_method(
      p, 3, [](std::span<const float> v) { return v[0] * v[1]; }, fz::TransformationForm::Reduced,
      options);
  REQUIRE(r);
  const auto im = fz::influence_measures(r, 0);
  REQUIRE(im);
  CHECK(im.shares(0) == doctest::Approx(0.6).epsilon(1e-5));
  CHECK(im.degree_of_influence(0) == doctest::Approx(0.5).epsilon(1e-5));
}

}  // namespace fuzzy_influence_measures_test
