#include <ampc/fuzzy/fuzzy.hpp>

#include <ampc_test_support.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace fuzzy_transformation_method_test {

namespace fz = ampc::fuzzy;
using Params = std::vector<fz::TriangularFuzzyNumber<double>>;
using Span = std::span<const double>;

namespace {

auto product = [](Span p) { return p[0] * p[1]; };

// Single-threaded runs unless a test is about threads: keeps the suite fast on 2 shared cores.
fz::TransformationOptions serial() {
  fz::TransformationOptions options;
  options.threads = 1;
  return options;
}

double mu_of(std::size_t j, std::size_t m) {
  return static_cast<double>(j) / static_cast<double>(m);
}

}  // namespace

// The model concept accepts scalars, Eigen vectors and ranges, and nothing else.
static_assert(fz::FuzzyModel<decltype(product), double>);
static_assert(fz::FuzzyModel<decltype([](Span) { return 1.0f; }), double>);
static_assert(fz::FuzzyModel<decltype([](Span) { return std::vector<double>{}; }), double>);
static_assert(fz::FuzzyModel<decltype([](Span) { return std::array<float, 3>{}; }), double>);
static_assert(fz::FuzzyModel<decltype([](Span) { return Eigen::VectorXd(); }), double>);
static_assert(fz::FuzzyModel<decltype([](Span) { return Eigen::Vector3f(); }), double>);
static_assert(!fz::FuzzyModel<decltype([](Span) { return Eigen::Matrix2d(); }), double>);
static_assert(!fz::FuzzyModel<decltype([](Span) { return std::string(); }), double>);
static_assert(!fz::FuzzyModel<decltype([](Span) { return true; }), double>);
static_assert(!fz::FuzzyModel<decltype([](int) { return 1.0; }), double>);
static_assert(
    !fz::FuzzyModel<decltype([calls = 0](Span) mutable { return double(++calls); }), double>);

TEST_CASE("transformation method: p1·p2 has the exact, non-triangular α-cuts (reduced form)") {
  const Params p{{1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}};
  for (std::size_t m : {1u, 2u, 4u, 10u}) {
    CAPTURE(m);
    const auto r =
        fz::transformation_method(p, m, product, fz::TransformationForm::Reduced, serial());
    REQUIRE(r.status == fz::FuzzyStatus::Success);
    REQUIRE(r.outputs.size() == 1);
    const fz::FuzzyNumber<double>& q = r.outputs[0];
    REQUIRE(q.levels() == m);
    for (std::size_t j = 0; j <= m; ++j) {
      const double mu = mu_of(j, m);
      CHECK(q.cuts()[j].lower == doctest::Approx((1 + mu) * (2 + mu)).epsilon(1e-14));
      CHECK(q.cuts()[j].upper == doctest::Approx((3 - mu) * (4 - mu)).epsilon(1e-14));
    }
    CHECK(r.evaluations == m * 4 + 1);
  }
  // Not triangular: at μ = 1/2 the lower bound is 3.75, not the 4 of a straight line 2 → 6.
  const auto r =
      fz::transformation_method(p, 2, product, fz::TransformationForm::Reduced, serial());
  CHECK(r.outputs[0].cuts()[1].lower == 3.75);
  CHECK(r.outputs[0].cuts()[1].upper == 8.75);
  CHECK(r.outputs[0].membership(3.75) == 0.5);
  // The general form agrees for this monotone model.
  const auto g =
      fz::transformation_method(p, 4, product, fz::TransformationForm::General, serial());
  REQUIRE(g);
  for (std::size_t j = 0; j <= 4; ++j) {
    const double mu = mu_of(j, 4);
    CHECK(g.outputs[0].cuts()[j].lower == doctest::Approx((1 + mu) * (2 + mu)).epsilon(1e-14));
    CHECK(g.outputs[0].cuts()[j].upper == doctest::Approx((3 - mu) * (4 - mu)).epsilon(1e-14));
  }
}

TEST_CASE("transformation method: x − x is exactly 0, unlike naive interval arithmetic") {
  const fz::TriangularFuzzyNumber x(1.0, 2.0, 3.0);
  constexpr std::size_t m = 4;
  for (auto form : {fz::TransformationForm::Reduced, fz::TransformationForm::General}) {
    CAPTURE(fz::to_string(form));
    const auto same = fz::transformation_method(
        Params{x}, m, [](Span p) { return p[0] - p[0]; }, form, serial());
    REQUIRE(same);
    // Two independent copies of x: what naive interval arithmetic computes for x − x.
    const auto copies = fz::transformation_method(
        Params{x, x}, m, [](Span p) { return p[0] - p[1]; }, form, serial());
    REQUIRE(copies);
    for (std::size_t j = 0; j <= m; ++j) {
      const fz::Interval<double> cut = x.alpha_cut(mu_of(j, m)).value;
      const fz::Interval<double> naive{cut.lower - cut.upper, cut.upper - cut.lower};
      CHECK(same.outputs[0].cuts()[j] == fz::Interval<double>{0.0, 0.0});
      CHECK(copies.outputs[0].cuts()[j].lower == doctest::Approx(naive.lower));
      CHECK(copies.outputs[0].cuts()[j].upper == doctest::Approx(naive.upper));
      if (j < m) CHECK(naive.width() > 0.0);
    }
  }
}

TEST_CASE("transformation method: non-monotone x² — the reduced form misses the minimum") {
  // x = ⟨−1, 1, 2⟩: cut [−1 + 2μ, 2 − μ]; exact x² cut [max(0, −1 + 2μ)², (2 − μ)²].
  const Params x{{-1.0, 1.0, 2.0}};
  const auto square = [](Span p) { return p[0] * p[0]; };
  const auto exact_lower = [](double mu) { return mu <= 0.5 ? 0.0 : (2 * mu - 1) * (2 * mu - 1); };

  const auto coarse =
      fz::transformation_method(x, 1, square, fz::TransformationForm::Reduced, serial());
  REQUIRE(coarse);
  CHECK(coarse.outputs[0].support() == fz::Interval<double>{1.0, 4.0});  // exact: [0, 4]

  double previous_error = std::numeric_limits<double>::infinity();
  for (std::size_t m : {1u, 3u, 9u, 27u}) {
    CAPTURE(m);
    const auto g =
        fz::transformation_method(x, m, square, fz::TransformationForm::General, serial());
    const auto r =
        fz::transformation_method(x, m, square, fz::TransformationForm::Reduced, serial());
    REQUIRE(g);
    REQUIRE(r);
    double error = 0.0;
    for (std::size_t j = 0; j <= m; ++j) {
      const double mu = mu_of(j, m);
      const fz::Interval<double> cut = g.outputs[0].cuts()[j];
      CHECK(cut.upper == doctest::Approx((2 - mu) * (2 - mu)));
      CHECK(cut.lower >= exact_lower(mu) - 1e-15);  // sampling never undershoots the minimum
      error = std::max(error, cut.lower - exact_lower(mu));
      // In one dimension the grid of the general form is the end points of the levels, which
      // the reduced form reaches through retransformation: both forms coincide.
      CHECK(r.outputs[0].cuts()[j] == cut);
    }
    // The nearest lower end point of a level above is within 1/m of 0.
    CHECK(error <= 1.0 / static_cast<double>(m * m) + 1e-15);
    CHECK(error < previous_error);
    previous_error = error;
  }
}

TEST_CASE("transformation method: x1² + x2² — only the general form converges") {
  // Separable, non-monotone; x1 = ⟨−1, 1, 2⟩ crosses 0 at μ = 1/2, x2 = ⟨−3, 1, 2⟩ at μ = 3/4.
  // The exact support minimum is 0 at (0, 0), a point the reduced form never visits: its corners
  // pair x1 and x2 at the same level, min over μ of (2μ − 1)² + (4μ − 3)² is 0.2 (μ = 0.7), and
  // the mixed corners are larger still.
  const Params x{{-1.0, 1.0, 2.0}, {-3.0, 1.0, 2.0}};
  const auto model = [](Span p) { return p[0] * p[0] + p[1] * p[1]; };
  const auto exact_lower = [](double mu) {
    const double a1 = std::max(0.0, 2 * mu - 1);
    const double a2 = std::max(0.0, 4 * mu - 3);
    return a1 * a1 + a2 * a2;
  };
  for (std::size_t m : {4u, 8u}) {  // both zero crossings are levels: the general form is exact
    const auto g =
        fz::transformation_method(x, m, model, fz::TransformationForm::General, serial());
    REQUIRE(g);
    for (std::size_t j = 0; j <= m; ++j) {
      CHECK(g.outputs[0].cuts()[j].lower == doctest::Approx(exact_lower(mu_of(j, m))));
    }
  }
  for (std::size_t m : {5u, 11u, 23u}) {
    CAPTURE(m);
    const auto g =
        fz::transformation_method(x, m, model, fz::TransformationForm::General, serial());
    const auto r =
        fz::transformation_method(x, m, model, fz::TransformationForm::Reduced, serial());
    REQUIRE(g);
    REQUIRE(r);
    // Grid spacing 2/m along x1 and 4/m along x2 near their zeros.
    CHECK(g.outputs[0].support().lower <= 5.0 / static_cast<double>(m * m));
    CHECK(r.outputs[0].support().lower >= 0.2 - 1e-12);
    // The maximum sits in a corner, which both forms evaluate.
    CHECK(g.outputs[0].support().upper == r.outputs[0].support().upper);
    CHECK(g.outputs[0].support().upper == 4.0 + 9.0);
  }
}

TEST_CASE("transformation method: evaluation counts, each grid point once") {
  const fz::TriangularFuzzyNumber<double> u(1.0, 2.0, 3.0);
  const fz::TriangularFuzzyNumber<double> crisp(5.0, 5.0, 5.0);
  for (std::size_t n = 1; n <= 3; ++n) {
    for (std::size_t m : {1u, 2u, 5u}) {
      for (bool with_crisp : {false, true}) {
        Params p(n, u);
        if (with_crisp) p.push_back(crisp);
        for (auto form : {fz::TransformationForm::Reduced, fz::TransformationForm::General}) {
          CAPTURE(n);
          CAPTURE(m);
          CAPTURE(with_crisp);
          CAPTURE(fz::to_string(form));
          std::mutex mutex;
          std::multiset<std::vector<double>> seen;
          const auto record = [&](Span values) {
            const std::lock_guard<std::mutex> lock(mutex);
            seen.emplace(values.begin(), values.end());
            return values[0];
          };
          fz::TransformationOptions options;
          options.threads = 2;
          const auto r = fz::transformation_method(p, m, record, form, options);
          REQUIRE(r);
          std::size_t expected = 1;
          if (form == fz::TransformationForm::Reduced) {
            for (std::size_t i = 0; i < n; ++i) expected *= 2;
            expected = m * expected + 1;
          } else {
            for (std::size_t i = 0; i < n; ++i) expected *= 2 * m + 1;
          }
          CHECK(r.evaluations == expected);
          CHECK(seen.size() == expected);
          CHECK(std::set<std::vector<double>>(seen.begin(), seen.end()).size() == expected);
          CHECK(r.samples.num_points() == expected);
          const auto counted = fz::count_evaluations(p, m, form);
          REQUIRE(counted);
          CHECK(counted.value == expected);
        }
      }
    }
  }
}

namespace {

// A closed-loop-like time series: explicit Euler of ẍ + 2ζω ẋ + ω² x = ω² u with a pulse u,
// ω = p[0], ζ = p[1]; the work per call varies with ω so threads finish out of order.
std::vector<double> damped_response(Span p) {
  const double omega = p[0];
  const double zeta = p[1];
  const double dt = 1e-3;
  const int substeps = 5 + static_cast<int>(10 * omega) % 7;
  std::vector<double> y;
  double x = 0.0;
  double v = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double u = (k >= 20 && k < 60) ? 1.0 : 0.0;
    for (int s = 0; s < substeps; ++s) {
      const double a = omega * omega * (u - x) - 2 * zeta * omega * v;
      x += dt / substeps * v;
      v += dt / substeps * a;
    }
    y.push_back(x * 1e3 + std::sin(omega * k * dt));
  }
  return y;
}

bool bit_identical(const fz::TransformationResult<double>& a,
                   const fz::TransformationResult<double>& b) {
  if (a.outputs.size() != b.outputs.size()) return false;
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    const auto& ca = a.outputs[k].cuts();
    const auto& cb = b.outputs[k].cuts();
    if (ca.size() != cb.size() ||
        std::memcmp(ca.data(), cb.data(), ca.size() * sizeof(fz::Interval<double>)) != 0) {
      return false;
    }
  }
  const auto& oa = a.samples.outputs;
  const auto& ob = b.samples.outputs;
  return oa.rows() == ob.rows() && oa.cols() == ob.cols() &&
         std::memcmp(oa.data(), ob.data(), static_cast<std::size_t>(oa.size()) * sizeof(double)) ==
             0;
}

}  // namespace

TEST_CASE("transformation method: a time series, bit-identical for 1, 2 and 4 threads") {
  const Params p{{8.0, fz::Spread{0.5}}, {0.3, fz::Spread{0.6}}};
  for (auto form : {fz::TransformationForm::Reduced, fz::TransformationForm::General}) {
    CAPTURE(fz::to_string(form));
    fz::TransformationOptions options;
    options.threads = 1;
    const auto one = fz::transformation_method(p, 3, damped_response, form, options);
    REQUIRE(one);
    CHECK(one.outputs.size() == 200);
    for (unsigned threads : {2u, 4u}) {
      options.threads = threads;
      const auto many = fz::transformation_method(p, 3, damped_response, form, options);
      REQUIRE(many);
      CHECK(many.evaluations == one.evaluations);
      CHECK(bit_identical(one, many));
    }
    // Each time sample is a fuzzy number whose core is the nominal response.
    const std::array<double, 2> nominal{8.0, 0.3};
    const std::vector<double> y = damped_response(nominal);
    for (std::size_t k = 0; k < y.size(); ++k) {
      CHECK(one.outputs[k].core() == fz::Interval<double>{y[k], y[k]});
    }
  }
  // The same time series as an Eigen vector (dynamic and fixed size) gives the same result.
  const auto as_eigen = [](Span v) {
    const std::vector<double> y = damped_response(v);
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size())));
  };
  const auto a =
      fz::transformation_method(p, 3, damped_response, fz::TransformationForm::Reduced, serial());
  const auto b =
      fz::transformation_method(p, 3, as_eigen, fz::TransformationForm::Reduced, serial());
  REQUIRE(b);
  CHECK(bit_identical(a, b));
  const auto fixed = [](Span v) { return Eigen::Vector2d(v[0] + v[1], v[0] * v[1]); };
  const auto f = fz::transformation_method(p, 2, fixed, fz::TransformationForm::Reduced, serial());
  REQUIRE(f);
  CHECK(f.outputs.size() == 2);
  CHECK(f.outputs[1].support().lower == doctest::Approx(4.0 * 0.12));
}

TEST_CASE("transformation method: progress callback and cancellation") {
  const Params p{{1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}};
  for (unsigned threads : {1u, 3u}) {
    CAPTURE(threads);
    std::vector<std::size_t> calls;
    fz::TransformationOptions options;
    options.threads = threads;
    options.progress = [&](std::size_t done, std::size_t total) {
      CHECK(total == 21);  // 5 · 4 + 1
      calls.push_back(done);
      return true;
    };
    const auto r =
        fz::transformation_method(p, 5, product, fz::TransformationForm::Reduced, options);
    REQUIRE(r);
    REQUIRE(calls.size() == 21);
    for (std::size_t k = 0; k < calls.size(); ++k) CHECK(calls[k] == k + 1);
  }
  std::atomic<int> evaluated{0};
  const auto counting = [&](Span v) {
    ++evaluated;
    return v[0];
  };
  fz::TransformationOptions cancel;
  cancel.threads = 1;
  cancel.progress = [](std::size_t done, std::size_t) { return done < 3; };
  const auto cancelled =
      fz::transformation_method(p, 5, counting, fz::TransformationForm::Reduced, cancel);
  CHECK(cancelled.status == fz::FuzzyStatus::Cancelled);
  CHECK(cancelled.outputs.empty());
  CHECK(cancelled.evaluations == 3);
  CHECK(evaluated == 3);
  cancel.threads = 2;
  const auto cancelled2 =
      fz::transformation_method(p, 5, product, fz::TransformationForm::Reduced, cancel);
  CHECK(cancelled2.status == fz::FuzzyStatus::Cancelled);
  CHECK(cancelled2.evaluations < 21);

  fz::TransformationOptions throwing;
  throwing.threads = 2;
  throwing.progress = [](std::size_t done, std::size_t) -> bool {
    if (done == 4) throw std::runtime_error("stop");
    return true;
  };
  CHECK(
      fz::transformation_method(p, 5, product, fz::TransformationForm::Reduced, throwing).status ==
      fz::FuzzyStatus::CallbackException);
}

TEST_CASE("transformation method: bad input is reported, never NaN") {
  const Params good{{1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}};
  const auto reduced = fz::TransformationForm::Reduced;
  CHECK(fz::transformation_method(Params{}, 3, product, reduced).status ==
        fz::FuzzyStatus::NoParameters);
  CHECK(fz::transformation_method(good, 0, product, reduced).status ==
        fz::FuzzyStatus::InvalidLevels);
  CHECK(fz::count_evaluations(good, 0, reduced).status == fz::FuzzyStatus::InvalidLevels);

  const Params bad_spread{{1.0, 2.0, 3.0}, {3.0, fz::Spread{0.0}}};
  const auto invalid = fz::transformation_method(bad_spread, 3, product, reduced);
  CHECK(invalid.status == fz::FuzzyStatus::InvalidParameter);
  CHECK(invalid.failed_index == 1);
  CHECK(bad_spread[1].status() == fz::FuzzyStatus::InvalidSpread);

  // Grids too large are refused before anything is allocated or evaluated.
  const Params many(8, fz::TriangularFuzzyNumber<double>(1.0, 2.0, 3.0));
  CHECK(fz::count_evaluations(many, 10, fz::TransformationForm::General).status ==
        fz::FuzzyStatus::TooManyEvaluations);  // 21^8
  fz::TransformationOptions small;
  small.max_evaluations = 20;
  CHECK(fz::transformation_method(good, 5, product, reduced, small).status ==
        fz::FuzzyStatus::TooManyEvaluations);  // 21 > 20
  small.max_evaluations = 21;
  small.threads = 1;
  CHECK(fz::transformation_method(good, 5, product, reduced, small).status ==
        fz::FuzzyStatus::Success);

  // A model that returns NaN somewhere: the lowest failing point is reported, whatever the
  // thread count, and no output is produced.
  const auto nan_model = [](Span p) {
    return p[0] > 2.4 && p[1] < 3.5 ? std::numeric_limits<double>::quiet_NaN() : p[0] * p[1];
  };
  std::size_t first_failure = fz::TransformationResult<double>::npos;
  for (unsigned threads : {1u, 2u, 4u}) {
    CAPTURE(threads);
    fz::TransformationOptions options;
    options.threads = threads;
    const auto r = fz::transformation_method(good, 5, nan_model, reduced, options);
    CHECK(r.status == fz::FuzzyStatus::NonFiniteOutput);
    CHECK(r.outputs.empty());
    REQUIRE(r.failed_point.size() == 2);
    CHECK(std::isnan(nan_model(r.failed_point)));
    if (threads == 1) first_failure = r.failed_index;
    CHECK(r.failed_index == first_failure);
    // No point with a lower index fails.
    for (std::size_t q = 0; q < r.failed_index; ++q) {
      const std::array<double, 2> v{r.samples.parameter_value(q, 0),
                                    r.samples.parameter_value(q, 1)};
      CHECK(!std::isnan(nan_model(v)));
    }
  }
  const auto inf_model = [](Span p) { return 1.0 / (p[0] - 2.0); };  // ±∞ at the peak
  CHECK(fz::transformation_method(good, 2, inf_model, reduced, serial()).status ==
        fz::FuzzyStatus::NonFiniteOutput);

  const auto ragged = [](Span p) { return std::vector<double>(p[0] < 1.5 ? 3 : 4, 1.0); };
  CHECK(fz::transformation_method(good, 3, ragged, reduced).status ==
        fz::FuzzyStatus::InconsistentOutputSize);
  const auto empty = [](Span) { return std::vector<double>{}; };
  CHECK(fz::transformation_method(good, 3, empty, reduced).status == fz::FuzzyStatus::EmptyOutput);
  const auto thrower = [](Span p) -> double {
    if (p[1] > 3.5) throw std::runtime_error("diverged");
    return p[0];
  };
  const auto threw = fz::transformation_method(good, 3, thrower, reduced);
  CHECK(threw.status == fz::FuzzyStatus::ModelException);
  REQUIRE(threw.failed_point.size() == 2);
  CHECK(threw.failed_point[1] > 3.5);
  const auto first_throws = [](Span) -> double { throw std::runtime_error("always"); };
  const auto at_zero = fz::transformation_method(good, 3, first_throws, reduced);
  CHECK(at_zero.status == fz::FuzzyStatus::ModelException);
  CHECK(at_zero.failed_index == 0);
  CHECK(at_zero.evaluations == 1);
}

TEST_CASE("transformation method: fuzzy numbers in α-cut form as parameters") {
  // Feed the non-triangular product back in: 2·q doubles each of its cuts exactly.
  const Params p{{1.0, 2.0, 3.0}, {2.0, 3.0, 4.0}};
  const auto q =
      fz::transformation_method(p, 4, product, fz::TransformationForm::Reduced, serial());
  REQUIRE(q);
  const std::vector<fz::FuzzyNumber<double>> in{q.outputs[0]};
  const auto twice = fz::transformation_method(
      in, 4, [](Span v) { return 2.0 * v[0]; }, fz::TransformationForm::General, serial());
  REQUIRE(twice);
  for (std::size_t j = 0; j <= 4; ++j) {
    CHECK(twice.outputs[0].cuts()[j].lower == 2.0 * q.outputs[0].cuts()[j].lower);
    CHECK(twice.outputs[0].cuts()[j].upper == 2.0 * q.outputs[0].cuts()[j].upper);
  }
}

TEST_CASE("transformation method: float instantiation") {
  const std::vector<fz::TriangularFuzzyNumber<float>> p{{1.0f, 2.0f, 3.0f}, {2.0f, 3.0f, 4.0f}};
  const auto model = [](std::span<const float> v) { return v[0] * v[1]; };
  fz::TransformationOptions options;
  options.threads = 2;
  const auto r = fz::transformation_method(p, 4, model, fz::TransformationForm::Reduced, options);
  REQUIRE(r);
  for (std::size_t j = 0; j <= 4; ++j) {
    const float mu = static_cast<float>(j) / 4.0f;
    CHECK(std::abs(r.outputs[0].cuts()[j].lower - (1 + mu) * (2 + mu)) <= 1e-5f);
    CHECK(std::abs(r.outputs[0].cuts()[j].upper - (3 - mu) * (4 - mu)) <= 1e-5f);
  }
}

// The numeric domain (docs/robustness.md): every α-cut end point the model would see must lie
// in it. Just inside the transformation runs; just outside (or a cut that interpolates below
// it) it is refused as InvalidInput with the parameter's index, before any evaluation.
TEST_CASE("transformation method: the edges of the numeric domain") {
  using Domain = ampc::NumericDomain<double>;
  const double big = Domain::max_magnitude, tiny = Domain::min_magnitude;
  const auto reduced = fz::TransformationForm::Reduced;
  const auto first = [](Span p) { return p[0]; };
  const Params inside{{1.0, 2.0, 3.0}, {big / 2, big * 0.75, big}};
  const auto ok = fz::transformation_method(inside, 2, first, reduced, serial());
  REQUIRE(ok.status == fz::FuzzyStatus::Success);
  CHECK(ok.outputs[0].support().upper == 3.0);
  const Params crisp_tiny{{tiny, tiny, tiny}};
  CHECK(fz::transformation_method(crisp_tiny, 2, first, reduced, serial()).status ==
        fz::FuzzyStatus::Success);

  const double above = std::nextafter(big, std::numeric_limits<double>::infinity());
  const double below = std::nextafter(tiny, 0.0);
  int evaluations = 0;
  const auto counting = [&evaluations](Span p) {
    ++evaluations;
    return p[0];
  };
  for (const Params& outside :
       {Params{{1.0, 2.0, 3.0}, {1.0, 2.0, above}}, Params{{1.0, 2.0, 3.0}, {below, 1.0, 2.0}},
        Params{{1.0, 2.0, 3.0}, {-below, -below, -below}},
        Params{{1.0, 2.0, 3.0}, {1e-306, fz::Spread{0.999}}}}) {
    const auto refused = fz::transformation_method(outside, 2, counting, reduced, serial());
    CHECK(refused.status == fz::FuzzyStatus::InvalidInput);
    CHECK(refused.failed_index == 1);
    CHECK(refused.outputs.empty());
  }
  CHECK(evaluations == 0);
  CHECK(std::string(fz::to_string(fz::FuzzyStatus::InvalidInput)) == "InvalidInput");
}

}  // namespace fuzzy_transformation_method_test
