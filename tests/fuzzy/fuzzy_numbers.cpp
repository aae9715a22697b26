#include <ampc/fuzzy/fuzzy_number.hpp>
#include <ampc/fuzzy/fuzzy_parameter.hpp>
#include <ampc/fuzzy/triangular_fuzzy_number.hpp>

#include <ampc_test_support.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fuzzy_fuzzy_numbers_test {

namespace fz = ampc::fuzzy;

static_assert(fz::FuzzyParameter<fz::TriangularFuzzyNumber<double>>);
static_assert(fz::FuzzyParameter<fz::TriangularFuzzyNumber<float>>);
static_assert(fz::FuzzyParameter<fz::FuzzyNumber<double>>);
static_assert(fz::FuzzyParameter<fz::FuzzyNumber<float>>);
static_assert(!fz::FuzzyParameter<double>);
static_assert(!fz::FuzzyParameter<fz::Interval<double>>);

namespace {

// Eq. 18 with its second branch's sign corrected, written out independently of the class.
template <typename Scalar>
Scalar eq18(Scalar x, Scalar nominal, Scalar spread) {
  const Scalar s = spread * nominal;
  if ((nominal - s) < x && x <= nominal) return Scalar(1) + (x - nominal) / s;
  if (nominal < x && x < (nominal + s)) return Scalar(1) - (x - nominal) / s;
  return Scalar(0);
}

}  // namespace

TEST_CASE_TEMPLATE("TriangularFuzzyNumber: eq. 18 with the corrected second branch", Scalar, double,
                   float) {
  const Scalar tol = ampc::test::tight_tolerance<Scalar>();
  const fz::TriangularFuzzyNumber p(Scalar(5), fz::Spread{Scalar(0.4)});
  REQUIRE(p.status() == fz::FuzzyStatus::Success);
  CHECK(p.left() == doctest::Approx(3.0));
  CHECK(p.peak() == Scalar(5));
  CHECK(p.right() == doctest::Approx(7.0));
  for (int k = -10; k <= 110; ++k) {
    const Scalar x = Scalar(2) + Scalar(6) * static_cast<Scalar>(k) / Scalar(100);
    CHECK(std::abs(p.membership(x) - eq18(x, Scalar(5), Scalar(0.4))) <= tol);
  }
  // The typo version 1 + (x − p̂)/(s p̂) exceeds 1 right of the peak; the corrected one does not.
  CHECK(p.membership(Scalar(6)) == doctest::Approx(0.5));
  CHECK(Scalar(1) + (Scalar(6) - Scalar(5)) / Scalar(2) > Scalar(1));
  // The paper's pulse amplitude: 5 N ± 100 % is ⟨0, 5, 10⟩.
  const fz::TriangularFuzzyNumber pulse(Scalar(5), fz::Spread{Scalar(1)});
  CHECK(pulse.left() == Scalar(0));
  CHECK(pulse.right() == Scalar(10));
  // A negative nominal value keeps left < peak < right.
  const fz::TriangularFuzzyNumber negative(Scalar(-2), fz::Spread{Scalar(0.5)});
  CHECK(negative.left() == Scalar(-3));
  CHECK(negative.right() == Scalar(-1));
  CHECK(negative.membership(Scalar(-2.5)) == doctest::Approx(0.5));
}

TEST_CASE("TriangularFuzzyNumber: membership and α-cuts are inverse to each other") {
  const fz::TriangularFuzzyNumber p(1.0, 2.0, 4.0);
  REQUIRE(p);
  CHECK(p.membership(1.0) == 0.0);
  CHECK(p.membership(4.0) == 0.0);
  CHECK(p.membership(2.0) == 1.0);
  CHECK(p.membership(1.5) == doctest::Approx(0.5));
  CHECK(p.membership(3.0) == doctest::Approx(0.5));
  CHECK(p.membership(std::numeric_limits<double>::quiet_NaN()) == 0.0);
  for (int k = 0; k <= 20; ++k) {
    const double mu = k / 20.0;
    const auto cut = p.alpha_cut(mu);
    REQUIRE(cut);
    CHECK(cut.value.lower == doctest::Approx(1.0 + mu));
    CHECK(cut.value.upper == doctest::Approx(4.0 - 2.0 * mu));
    if (k > 0) {
      CHECK(p.membership(cut.value.lower) == doctest::Approx(mu));
      CHECK(p.membership(cut.value.upper) == doctest::Approx(mu));
    }
  }
  CHECK(p.alpha_cut(1.0).value == fz::Interval<double>{2.0, 2.0});
  // A crisp number: left == peak == right.
  const fz::TriangularFuzzyNumber crisp(3.0, 3.0, 3.0);
  REQUIRE(crisp);
  CHECK(crisp.membership(3.0) == 1.0);
  CHECK(crisp.membership(3.0001) == 0.0);
  CHECK(crisp.alpha_cut(0.0).value == fz::Interval<double>{3.0, 3.0});
}

TEST_CASE("TriangularFuzzyNumber: bad input is reported, never NaN") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(fz::TriangularFuzzyNumber(5.0, fz::Spread{0.0}).status() == fz::FuzzyStatus::InvalidSpread);
  CHECK(fz::TriangularFuzzyNumber(5.0, fz::Spread{-0.1}).status() ==
        fz::FuzzyStatus::InvalidSpread);
  CHECK(fz::TriangularFuzzyNumber(5.0, fz::Spread{1.5}).status() == fz::FuzzyStatus::InvalidSpread);
  CHECK(fz::TriangularFuzzyNumber(0.0, fz::Spread{0.5}).status() == fz::FuzzyStatus::ZeroNominal);
  CHECK(fz::TriangularFuzzyNumber(nan, fz::Spread{0.5}).status() ==
        fz::FuzzyStatus::NonFiniteInput);
  CHECK(fz::TriangularFuzzyNumber(5.0, fz::Spread{nan}).status() ==
        fz::FuzzyStatus::NonFiniteInput);
  CHECK(fz::TriangularFuzzyNumber(1.0, 0.5, 2.0).status() == fz::FuzzyStatus::UnorderedBounds);
  CHECK(fz::TriangularFuzzyNumber(1.0, 3.0, 2.0).status() == fz::FuzzyStatus::UnorderedBounds);
  CHECK(fz::TriangularFuzzyNumber(nan, 1.0, 2.0).status() == fz::FuzzyStatus::NonFiniteInput);
  CHECK(fz::TriangularFuzzyNumber(-inf, 1.0, 2.0).status() == fz::FuzzyStatus::NonFiniteInput);
  // Finite bounds whose width overflows.
  CHECK(fz::TriangularFuzzyNumber(-1e308, 0.0, 1e308).status() == fz::FuzzyStatus::NonFiniteInput);
  const fz::TriangularFuzzyNumber bad(5.0, fz::Spread{2.0});
  CHECK(!bad);
  CHECK(bad.left() == 0.0);
  CHECK(bad.right() == 0.0);
  const fz::TriangularFuzzyNumber p(1.0, 2.0, 3.0);
  CHECK(p.alpha_cut(-0.1).status == fz::FuzzyStatus::InvalidMembershipLevel);
  CHECK(p.alpha_cut(1.1).status == fz::FuzzyStatus::InvalidMembershipLevel);
  CHECK(p.alpha_cut(nan).status == fz::FuzzyStatus::InvalidMembershipLevel);
  CHECK(std::string(fz::to_string(fz::FuzzyStatus::InvalidSpread)) == "InvalidSpread");
}

TEST_CASE_TEMPLATE("decompose: a triangular number's cuts, membership and α-cuts are kept", Scalar,
                   double, float) {
  const Scalar tol = ampc::test::tight_tolerance<Scalar>();
  const fz::TriangularFuzzyNumber<Scalar> t(Scalar(1), Scalar(2), Scalar(4));
  const auto decomposed = fz::decompose(t, 4);
  REQUIRE(decomposed);
  const fz::FuzzyNumber<Scalar>& f = decomposed.value;
  REQUIRE(f.levels() == 4);
  for (std::size_t j = 0; j <= 4; ++j) {
    const auto expected = t.alpha_cut(static_cast<Scalar>(j) / Scalar(4)).value;
    CHECK(f.cuts()[j] == expected);
  }
  CHECK(f.support() == fz::Interval<Scalar>{Scalar(1), Scalar(4)});
  CHECK(f.core() == fz::Interval<Scalar>{Scalar(2), Scalar(2)});
  // Piecewise-linear interpolation between levels is exact for a triangular number.
  for (int k = 0; k <= 60; ++k) {
    const Scalar x = Scalar(0.5) + static_cast<Scalar>(k) / Scalar(15);
    CHECK(std::abs(f.membership(x) - t.membership(x)) <= tol);
  }
  for (int k = 0; k <= 30; ++k) {
    const Scalar mu = static_cast<Scalar>(k) / Scalar(30);
    const auto a = f.alpha_cut(mu);
    const auto b = t.alpha_cut(mu);
    REQUIRE(a);
    CHECK(std::abs(a.value.lower - b.value.lower) <= tol);
    CHECK(std::abs(a.value.upper - b.value.upper) <= tol);
  }
}

TEST_CASE("FuzzyNumber: a non-triangular number, interpolated between its levels") {
  // The α-cuts [(1 + μ)(2 + μ), (3 − μ)(4 − μ)] of ⟨1, 2, 3⟩·⟨2, 3, 4⟩ at μ = 0, 1/2, 1.
  const fz::FuzzyNumber<double> f({{2.0, 12.0}, {3.75, 8.75}, {6.0, 6.0}});
  REQUIRE(f.status() == fz::FuzzyStatus::Success);
  CHECK(f.levels() == 2);
  CHECK(f.membership(2.0) == 0.0);
  CHECK(f.membership(12.0) == 0.0);
  CHECK(f.membership(1.9) == 0.0);
  CHECK(f.membership(3.75) == 0.5);
  CHECK(f.membership(8.75) == 0.5);
  CHECK(f.membership(6.0) == 1.0);
  CHECK(f.membership(2.875) == doctest::Approx(0.25));   // halfway between 2 and 3.75
  CHECK(f.membership(10.375) == doctest::Approx(0.25));  // halfway between 8.75 and 12
  CHECK(f.membership(4.875) == doctest::Approx(0.75));   // halfway between 3.75 and 6
  const auto quarter = f.alpha_cut(0.25);
  REQUIRE(quarter);
  CHECK(quarter.value.lower == doctest::Approx(2.875));
  CHECK(quarter.value.upper == doctest::Approx(10.375));
  for (int k = 1; k < 40; ++k) {
    const double mu = k / 40.0;
    const auto cut = f.alpha_cut(mu).value;
    CHECK(f.membership(cut.lower) == doctest::Approx(mu));
    CHECK(f.membership(cut.upper) == doctest::Approx(mu));
  }
  // A flat core (trapezoid): every point of it has membership 1.
  const fz::FuzzyNumber<double> trapezoid({{0.0, 5.0}, {2.0, 3.0}});
  REQUIRE(trapezoid);
  CHECK(trapezoid.membership(2.5) == 1.0);
  CHECK(trapezoid.membership(1.0) == doctest::Approx(0.5));
  CHECK(trapezoid.membership(4.0) == doctest::Approx(0.5));
}

TEST_CASE("FuzzyNumber: stored levels come back exactly from alpha_cut(j/m)") {
  constexpr std::size_t m = 49;  // (j/49)·49 is not always j in floating point
  std::vector<fz::Interval<double>> cuts(m + 1);
  for (std::size_t j = 0; j <= m; ++j) {
    const double mu = static_cast<double>(j) / m;
    cuts[j] = {std::sqrt(mu), 3.0 - mu * mu};
  }
  const fz::FuzzyNumber<double> f(cuts);
  REQUIRE(f);
  for (std::size_t j = 0; j <= m; ++j) {
    CHECK(f.alpha_cut(static_cast<double>(j) / m).value == cuts[j]);
  }
}

TEST_CASE("FuzzyNumber: nestedness check and bad input") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using I = fz::Interval<double>;
  const std::vector<I> nested{{0.0, 4.0}, {1.0, 3.0}, {2.0, 2.0}};
  const std::vector<I> widening{{0.0, 4.0}, {-1.0, 3.0}, {2.0, 2.0}};
  const std::vector<I> reversed{{0.0, 4.0}, {3.0, 1.0}};
  const std::vector<I> with_nan{{0.0, 4.0}, {nan, 3.0}};
  CHECK(fz::are_nested<double>(nested));
  CHECK(fz::are_nested<double>(std::vector<I>{{1.0, 1.0}, {1.0, 1.0}}));
  CHECK(!fz::are_nested<double>(widening));
  CHECK(!fz::are_nested<double>(reversed));
  CHECK(!fz::are_nested<double>(with_nan));
  CHECK(fz::FuzzyNumber<double>(nested).status() == fz::FuzzyStatus::Success);
  CHECK(fz::FuzzyNumber<double>(widening).status() == fz::FuzzyStatus::NotNested);
  CHECK(fz::FuzzyNumber<double>(reversed).status() == fz::FuzzyStatus::NotNested);
  CHECK(fz::FuzzyNumber<double>(with_nan).status() == fz::FuzzyStatus::NonFiniteInput);
  CHECK(fz::FuzzyNumber<double>(std::vector<I>{{0.0, 1.0}}).status() ==
        fz::FuzzyStatus::TooFewCuts);
  CHECK(fz::FuzzyNumber<double>().status() == fz::FuzzyStatus::TooFewCuts);
  const fz::FuzzyNumber<double> bad(widening);
  CHECK(bad.levels() == 0);
  CHECK(bad.cuts().empty());
  CHECK(bad.membership(2.0) == 0.0);
  CHECK(bad.alpha_cut(0.5).status == fz::FuzzyStatus::NotNested);
  const fz::FuzzyNumber<double> good(nested);
  CHECK(good.alpha_cut(nan).status == fz::FuzzyStatus::InvalidMembershipLevel);
  CHECK(good.alpha_cut(2.0).status == fz::FuzzyStatus::InvalidMembershipLevel);
  CHECK(good.membership(nan) == 0.0);

  CHECK(fz::decompose(fz::TriangularFuzzyNumber(1.0, fz::Spread{0.0}), 3).status ==
        fz::FuzzyStatus::InvalidSpread);
  CHECK(fz::decompose(fz::TriangularFuzzyNumber(1.0, 2.0, 3.0), 0).status ==
        fz::FuzzyStatus::InvalidLevels);
  CHECK(fz::decompose(bad, 3).status == fz::FuzzyStatus::NotNested);
  // Re-decomposing an α-cut-form number at other levels interpolates it.
  const auto finer = fz::decompose(good, 4);
  REQUIRE(finer);
  CHECK(finer.value.cuts()[1] == I{0.5, 3.5});
  CHECK(finer.value.cuts()[2] == I{1.0, 3.0});
}

}  // namespace fuzzy_fuzzy_numbers_test
