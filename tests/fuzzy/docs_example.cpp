// The "Analysing your own model" example of docs/fuzzy.md, with a real (toy) closed loop in
// place of the pendulum: a mass on a PD position loop, disturbed by the pulse of eq. 19 whose
// peak force is fuzzy. The loop is linear in the force, so x(t; F) = F·g(t) and every output cut
// is known in closed form: [min(a g, b g), max(a g, b g)] for the force cut [a, b].
#include <ampc/fuzzy/fuzzy.hpp>

#include <ampc_test_support.hpp>

#include <cmath>
#include <cstdio>
#include <span>
#include <string>
#include <vector>

namespace fuzzy_docs_example_test {

namespace fz = ampc::fuzzy;

namespace {

// One closed-loop run per call; p[0] is the peak force of the disturbance pulse (eq. 19).
// Everything the run changes lives inside the call, so calls can run in parallel.
std::vector<double> pulse_response(std::span<const double> p) {
  const double peak_force = p[0];
  constexpr double mass = 2.0, kp = 40.0, kd = 12.0, dt = 0.01, t_end = 6.0;
  constexpr int substeps = 10;
  double x = 0.0, v = 0.0;
  std::vector<double> position{x};  // one sample per 10 ms
  for (int k = 1; k * dt <= t_end + 1e-9; ++k) {
    for (int s = 0; s < substeps; ++s) {
      const double t = (k - 1) * dt + s * dt / substeps;
      const double d = peak_force * std::exp(-(t - 1.0) * (t - 1.0) / (2 * 0.3 * 0.3));
      const double u = -kp * x - kd * v;
      v += dt / substeps * (u + d) / mass;
      x += dt / substeps * v;
    }
    position.push_back(x);
  }
  return position;
}

// The body of the documented main(): runs the study, writes the CSV to `csv` and the progress
// to `log`.
int write_pulse_study(std::FILE* csv, std::FILE* log, unsigned threads) {
  const std::vector params{fz::TriangularFuzzyNumber(5.0, fz::Spread{1.0})};  // ⟨0, 5, 10⟩ N
  fz::TransformationOptions options;
  options.threads = threads;
  options.progress = [log](std::size_t done, std::size_t total) {
    std::fprintf(log, "\r%zu/%zu simulations", done, total);
    return true;
  };
  const auto result = fz::transformation_method(params, 5, pulse_response,
                                                fz::TransformationForm::General, options);
  if (!result) {
    std::fprintf(log, "\n%s at point %zu\n", fz::to_string(result.status), result.failed_index);
    return 1;
  }
  for (std::size_t k = 0; k < result.outputs.size(); ++k) {
    std::fprintf(csv, "%zu", k);
    for (const fz::Interval<double>& cut : result.outputs[k].cuts()) {
      std::fprintf(csv, ",%.17g,%.17g", cut.lower, cut.upper);
    }
    std::fprintf(csv, "\n");
  }
  return 0;
}

std::string contents(std::FILE* f) {
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text.push_back(static_cast<char>(c));
  return text;
}

}  // namespace

TEST_CASE("docs example: fuzzy pulse study of a linear closed loop") {
  const std::vector params{fz::TriangularFuzzyNumber(5.0, fz::Spread{1.0})};
  fz::TransformationOptions options;
  options.threads = 2;
  const auto result = fz::transformation_method(params, 5, pulse_response,
                                                fz::TransformationForm::General, options);
  REQUIRE(result);
  CHECK(result.evaluations == 11);  // 2m + 1 for one parameter
  const std::vector<double> unit = pulse_response(std::vector<double>{1.0});
  REQUIRE(result.outputs.size() == unit.size());
  const std::vector<double> nominal = pulse_response(std::vector<double>{5.0});
  double unit_peak = 0.0;
  for (double y : unit) unit_peak = std::max(unit_peak, std::abs(y));
  const double tolerance = 1e-12 * 10.0 * unit_peak;  // round-off of the 10 N run
  double peak = 0.0;
  for (std::size_t k = 0; k < unit.size(); ++k) {
    const auto& cuts = result.outputs[k].cuts();
    for (std::size_t j = 0; j <= 5; ++j) {
      const double mu = static_cast<double>(j) / 5.0;
      const double a = 5.0 * mu * unit[k];
      const double b = (10.0 - 5.0 * mu) * unit[k];
      CHECK(std::abs(cuts[j].lower - std::min(a, b)) <= tolerance);
      CHECK(std::abs(cuts[j].upper - std::max(a, b)) <= tolerance);
    }
    CHECK(result.outputs[k].core() == fz::Interval<double>{nominal[k], nominal[k]});
    peak = std::max(peak, cuts[0].upper);
  }
  CHECK(peak > 0.05);  // the pulse deflects the mass visibly
  // A single parameter owns all of the uncertainty, except at t = 0 where the state is fixed.
  CHECK(fz::influence_measures(result, 0).shares_status == fz::FuzzyStatus::ZeroInfluence);
  const auto im = fz::influence_measures(result, 150);
  REQUIRE(im);
  CHECK(im.shares(0) == 1.0);
}

TEST_CASE("docs example: the CSV has one row per sample and 2(m + 1) bounds per row") {
  std::FILE* csv = std::tmpfile();
  std::FILE* log = std::tmpfile();
  REQUIRE(csv != nullptr);
  REQUIRE(log != nullptr);
  CHECK(write_pulse_study(csv, log, 1) == 0);
  const std::string table = contents(csv);
  const std::string progress = contents(log);
  std::fclose(csv);
  std::fclose(log);
  std::size_t rows = 0;
  std::size_t commas = 0;
  for (char c : table) {
    rows += c == '\n';
    commas += c == ',';
  }
  CHECK(rows == 601);
  CHECK(commas == 601 * 12);
  CHECK(progress.find("11/11 simulations") != std::string::npos);
}

}  // namespace fuzzy_docs_example_test
