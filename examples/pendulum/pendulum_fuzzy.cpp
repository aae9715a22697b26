// Fuzzy-arithmetical uncertainty analysis of the three pendulum controllers (paper section
// "Fuzzy-Arithmetical Uncertainty Analysis", Figures 5 and 9) with Hanss' transformation method:
//   pulse       the peak force of the pulse of eq. 19 is the triangular fuzzy number
//               p̃₁ = 5 N ± 100 % = ⟨0, 5, 10⟩ N (eq. 18); outputs the fuzzy-valued sphere
//               position r_x(t) and cart position x_c(t) (Figure 5);
//   added-mass  the mass of Fig. 7 on the circle run is p̃₂ = 1 kg ± 100 % = ⟨0, 1, 2⟩ kg;
//               outputs the fuzzy-valued quadratic tracking error e_r(t) (Figure 9);
//   mismatch    plant–model mismatch: the plant's rod length is (1 + F̃) × the model's with
//               F̃ = ⟨−0.15, 0, 0.15⟩ on the 20 s circle (the controllers keep the nominal
//               model); outputs the fuzzy-valued e_r(t) and its RMS and peak.
// Every grid point of the transformation method is one closed-loop simulation of the nonlinear
// plant (run in parallel); every run uses the same encoder-noise realization, so the bands come
// from the fuzzy parameter alone. Writes one CSV per study and controller (per time sample the
// interval of every α-level) and prints a summary table; examples/pendulum/plot_fuzzy.py draws
// the membership-shaded bands. See docs/fuzzy.md, section "Fuzzy study".
#include <ampc/fuzzy/fuzzy.hpp>

#include <pendulum/cli.hpp>
#include <pendulum/controllers.hpp>
#include <pendulum/io.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace {

namespace fz = ampc::fuzzy;

/// A time series of one run that becomes a fuzzy-valued time series.
struct SignalSpec {
  const char* name;
  const char* unit;  // for the report, after scaling by `scale`
  double scale;      // from SI units to `unit`
  double (*value)(const pendulum::Sample&);
};

/// A scalar of one run (a peak, an RMS) that becomes one fuzzy number.
struct MeasureSpec {
  const char* name;
  const char* unit;  // after scaling by `scale`
  double scale;      // from SI units to `unit`
  double (*value)(const pendulum::RunResult&);
};

/// One study: the fuzzy parameter, how it enters a run, what is recorded.
struct StudySpec {
  const char* name;
  const char* symbol;        // "p1", "p2", "F"
  const char* parameter;     // description of p̃ for the report
  const char* unit;          // of the parameter ("" when dimensionless)
  double left, peak, right;  // p̃ = ⟨left, peak, right⟩ (eq. 18: p̂ ± 100 % for p1, p2)
  double duration;           // default simulated time (s)
  std::span<const SignalSpec> signals;
  std::span<const MeasureSpec> measures;
  void (*apply)(double value, pendulum::RunConfig& config);

  [[nodiscard]] fz::TriangularFuzzyNumber<> fuzzy_parameter() const noexcept {
    return {left, peak, right};
  }
};

double peak_abs(const pendulum::RunResult& r, double (*value)(const pendulum::Sample&)) {
  double peak = 0;
  for (const pendulum::Sample& s : r.samples) peak = std::max(peak, std::abs(value(s)));
  return peak;
}

double sphere_x(const pendulum::Sample& s) {
  return s.sphere(0);
}
double cart_x(const pendulum::Sample& s) {
  return s.q(0);
}
double tracking_error(const pendulum::Sample& s) {
  return s.tracking_error;
}

constexpr std::array pulse_signals{SignalSpec{"r_x", "cm", 100.0, sphere_x},
                                   SignalSpec{"x_c", "cm", 100.0, cart_x}};
constexpr std::array pulse_measures{
    MeasureSpec{"peak |r_x|", "cm", 100.0,
                [](const pendulum::RunResult& r) { return peak_abs(r, sphere_x); }},
    MeasureSpec{"peak |x_c|", "cm", 100.0,
                [](const pendulum::RunResult& r) { return peak_abs(r, cart_x); }}};

// The circle studies (added mass, mismatch): e_r(t), its peak and RMS.
constexpr std::array tracking_signals{SignalSpec{"e_r", "cm^2", 1e4, tracking_error}};
constexpr std::array tracking_measures{
    MeasureSpec{"peak e_r", "cm^2", 1e4,
                [](const pendulum::RunResult& r) { return r.summary.max_tracking_error; }},
    MeasureSpec{"rms e_r", "cm^2", 1e4,
                [](const pendulum::RunResult& r) { return r.summary.rms_tracking_error; }}};

constexpr std::array studies{
    StudySpec{"pulse", "p1", "peak force of eq. 19", "N", 0.0, 5.0, 10.0, 6.0, pulse_signals,
              pulse_measures,
              [](double value, pendulum::RunConfig& config) {
                config.scenario = pendulum::Scenario::Pulse;
                config.settings.pulse_amplitude = value;
              }},
    StudySpec{"added-mass", "p2", "added mass of Fig. 7 on the circle", "kg", 0.0, 1.0, 2.0, 10.0,
              tracking_signals, tracking_measures,
              [](double value, pendulum::RunConfig& config) {
                // Without mass the 7-DOF model's mass matrix is singular; its limit m_a → 0 is
                // the plain circle run, which is what the support's end point m_a = 0 means.
                config.scenario =
                    value > 0 ? pendulum::Scenario::AddedMass : pendulum::Scenario::Circle;
                config.settings.added_mass = value;
              }},
    StudySpec{"mismatch", "F", "plant rod length (1 + F) x the model's, on the circle", "", -0.15,
              0.0, 0.15, 20.0, tracking_signals, tracking_measures,
              [](double value, pendulum::RunConfig& config) {
                // As pendulum_demo --rod-length-error: only the plant changes; the controllers
                // keep the nominal model, and y uses the plant's (true) geometry.
                config.scenario = pendulum::Scenario::Circle;
                config.plant.rod_length =
                    (1 + value) * pendulum::ControllerSettings{}.model_parameters.rod_length;
              }}};

struct Options {
  std::vector<const StudySpec*> studies;
  std::vector<pendulum::ControllerKind> controllers{pendulum::all_controllers.begin(),
                                                    pendulum::all_controllers.end()};
  std::size_t levels = 5;
  unsigned threads = 0;
  std::optional<double> duration;
  std::string out = "fuzzy_results";
};

void add_options(pendulum::cli::Parser& parser, Options& options) {
  using pendulum::cli::Range;
  std::vector<std::string> study_names{"all"};
  for (const StudySpec& s : studies) study_names.emplace_back(s.name);
  parser.choice(
      "--study", study_names,
      [&options](const std::string& name) {
        for (const StudySpec& s : studies) {
          if (name == "all" || name == s.name) options.studies.push_back(&s);
        }
      },
      "", "the fuzzy parameter (below)");
  parser.footer(
      "Studies:\n"
      "  pulse       peak force p1 = <0, 5, 10> N of eq. 19; fuzzy r_x(t), x_c(t)\n"
      "  added-mass  added mass p2 = <0, 1, 2> kg on the circle; fuzzy e_r(t)\n"
      "  mismatch    plant rod length (1 + F) x the model's, F = <-0.15, 0, 0.15>, on the\n"
      "              circle; fuzzy e_r(t)");
  parser.number("--levels", options.levels, Range{.low = 1, .high = 100, .integer = true}, "M",
                "alpha-levels m above mu = 0 (2m + 1 runs per controller)");
  parser.number("--threads", options.threads, Range{.low = 0, .high = 1024, .integer = true}, "N",
                "worker threads, 0 = all hardware threads");
  parser.choice_or_all("--controller", options.controllers, pendulum::all_controllers,
                       "outer-loop controller");
  parser.number("--duration", options.duration,
                Range{.low = pendulum::outer_sample_time, .high = 3600}, "S",
                "simulated seconds per run (default: pulse 6, added-mass 10, mismatch 20)");
  parser.directory("--out", options.out, "directory for the CSV files (created if missing)");
}

// The model of one study and controller: parameter value → the concatenated output
//   [signal 0 (K samples), signal 1, …, measure 0, measure 1, …, unsolved QP cycles].
// A failed run returns NaN, which the transformation method reports with the failing point.
class StudyModel {
 public:
  StudyModel(const StudySpec& study, pendulum::ControllerKind kind, double duration)
      : study_(&study), kind_(kind), duration_(duration) {}

  [[nodiscard]] std::size_t samples() const noexcept {
    return static_cast<std::size_t>(std::lround(duration_ / pendulum::outer_sample_time));
  }
  [[nodiscard]] std::size_t measure_offset() const noexcept {
    return study_->signals.size() * samples();
  }
  [[nodiscard]] std::size_t unsolved_offset() const noexcept {
    return measure_offset() + study_->measures.size();
  }

  [[nodiscard]] pendulum::RunResult run(double value) const {
    pendulum::RunConfig config;
    config.settings.duration = duration_;
    study_->apply(value, config);
    return pendulum::run_closed_loop(config, kind_);
  }

  std::vector<double> operator()(std::span<const double> p) const {
    const pendulum::RunResult result = run(p[0]);
    const std::size_t k = samples();
    std::vector<double> out(unsolved_offset() + 1, std::numeric_limits<double>::quiet_NaN());
    if (result.summary.plant_status != ampc::sim::SimStatus::Success ||
        result.samples.size() != k) {
      return out;
    }
    for (std::size_t s = 0; s < study_->signals.size(); ++s) {
      for (std::size_t i = 0; i < k; ++i) {
        out[s * k + i] = study_->signals[s].value(result.samples[i]);
      }
    }
    for (std::size_t m = 0; m < study_->measures.size(); ++m) {
      out[measure_offset() + m] = study_->measures[m].value(result);
    }
    out[unsolved_offset()] = result.summary.unsolved_cycles;
    return out;
  }

 private:
  const StudySpec* study_;
  pendulum::ControllerKind kind_;
  double duration_;
};

// Writes one CSV: t, then for every signal and level j the cut [lo, hi] at μ_j = j/m.
void write_csv(const std::filesystem::path& path, const StudySpec& study, const StudyModel& model,
               const fz::TransformationResult<double>& result, std::size_t levels) {
  std::vector<std::string> columns{"t"};
  for (const SignalSpec& s : study.signals) {
    for (std::size_t j = 0; j <= levels; ++j) {
      char mu[32];
      std::snprintf(mu, sizeof mu, "%.4g", static_cast<double>(j) / static_cast<double>(levels));
      columns.push_back(std::string(s.name) + "_lo_mu" + mu);
      columns.push_back(std::string(s.name) + "_hi_mu" + mu);
    }
  }
  pendulum::io::CsvWriter csv(path, columns);
  const std::size_t k = model.samples();
  for (std::size_t i = 0; i < k; ++i) {
    csv.fixed(static_cast<double>(i) * pendulum::outer_sample_time, 3);
    for (std::size_t s = 0; s < study.signals.size(); ++s) {
      for (const fz::Interval<double>& cut : result.outputs[s * k + i].cuts()) {
        csv.number(cut.lower).number(cut.upper);
      }
    }
    csv.end_row();
  }
  csv.close();
}

// One row of the summary: the fuzzy measure of one study and controller.
struct MeasureRow {
  const char* controller;
  const MeasureSpec* measure;
  double nominal, lower, upper;
  double at_left, at_right;  // the runs at the support's ends, p = a⁽⁰⁾ and p = b⁽⁰⁾
  double gain, normalized_gain;  // η⁽⁰⁾ (unit per parameter unit) and η̄⁽⁰⁾ (dimensionless)
  bool normalized;               // η̄⁽⁰⁾ is defined (p̂ ≠ 0 and q̂ ≠ 0)
};

// Per study and controller: the widest μ = 0 band of each signal over time, the run facts.
struct ControllerRow {
  const char* controller;
  std::vector<double> widest_band;  // per signal, SI units
  std::vector<double> widest_at;    // time of it (s)
  double unsolved = 0;              // most unsolved QP cycles of any run
  std::size_t evaluations = 0;
  double wall = 0;  // s
};

void print_study(const StudySpec& study, const fz::TriangularFuzzyNumber<>& parameter,
                 std::size_t levels, double duration, const std::vector<MeasureRow>& measures,
                 const std::vector<ControllerRow>& controllers) {
  std::printf("\n%s study: %s = %s = <%g, %g, %g>%s%s, m = %zu levels, %.1f s per run\n",
              study.name, study.symbol, study.parameter, parameter.left(), parameter.peak(),
              parameter.right(), *study.unit != '\0' ? " " : "", study.unit, levels, duration);
  char left[32], right[32];
  std::snprintf(left, sizeof left, "at %s = %g", study.symbol, parameter.left());
  std::snprintf(right, sizeof right, "at %s = %g", study.symbol, parameter.right());
  std::printf("%-11s %-11s %9s %12s %12s %21s %9s %15s %9s\n", "", "", "nominal", left, right,
              "mu = 0 band", "width", "gain eta0", "eta0 norm");
  for (const MeasureRow& r : measures) {
    const double s = r.measure->scale;
    char band[64];
    std::snprintf(band, sizeof band, "[%.3f, %.3f]", r.lower * s, r.upper * s);
    char gain[48];
    std::snprintf(gain, sizeof gain, "%.3f %s%s%s", r.gain * s, r.measure->unit,
                  *study.unit != '\0' ? "/" : "", study.unit);
    char normalized[16] = "n/a";  // p̂ = 0 or q̂ = 0: η̄ is undefined
    if (r.normalized) std::snprintf(normalized, sizeof normalized, "%.3f", r.normalized_gain);
    std::printf("%-11s %-11s %9.3f %12.3f %12.3f %21s %9.3f %15s %9s   [%s]\n", r.controller,
                r.measure->name, r.nominal * s, r.at_left * s, r.at_right * s, band,
                (r.upper - r.lower) * s, gain, normalized, r.measure->unit);
  }
  std::printf("%-11s", "");
  for (const SignalSpec& s : study.signals)
    std::printf(" %22s", (std::string("widest ") + s.name + " band").c_str());
  std::printf(" %9s %6s %8s\n", "unsolved", "runs", "wall");
  for (const ControllerRow& c : controllers) {
    std::printf("%-11s", c.controller);
    for (std::size_t s = 0; s < c.widest_band.size(); ++s) {
      const SignalSpec& signal = study.signals[s];
      char text[48];
      std::snprintf(text, sizeof text, "%.3f %s @ %.2f s", c.widest_band[s] * signal.scale,
                    signal.unit, c.widest_at[s]);
      std::printf(" %22s", text);
    }
    std::printf(" %9.0f %6zu %7.2fs\n", c.unsolved, c.evaluations, c.wall);
  }
}

// Runs the chosen studies: the CSVs into options.out, the summary on stdout.
int run_studies(const Options& options) {
  // Refuse an unusable output directory before hours of simulation, not after.
  const std::filesystem::path out(options.out);
  pendulum::io::prepare_output_directory(out);

  const fz::TransformationForm form = fz::TransformationForm::General;
  const auto runs_per_controller = [&](const StudySpec& study) {
    const std::array parameter{study.fuzzy_parameter()};
    return fz::count_evaluations(parameter, options.levels, form).value;
  };
  std::size_t total = 0;
  for (const StudySpec* study : options.studies) {
    total += runs_per_controller(*study) * options.controllers.size();
  }
  pendulum::io::Progress progress(total);
  const unsigned threads =
      options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());

  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (const StudySpec* study : options.studies) {
    const fz::TriangularFuzzyNumber<> parameter = study->fuzzy_parameter();
    const std::array params{parameter};
    const double duration = options.duration.value_or(study->duration);
    std::vector<MeasureRow> measure_rows;
    std::vector<ControllerRow> controller_rows;
    for (const pendulum::ControllerKind kind : options.controllers) {
      const StudyModel model(*study, kind, duration);
      fz::TransformationOptions transformation;
      transformation.threads = threads;
      transformation.progress = [&progress, label = std::string(study->name) + " " +
                                                    pendulum::to_string(kind)](std::size_t done,
                                                                               std::size_t) {
        progress.show(done, label);
        return true;
      };
      const auto run_start = std::chrono::steady_clock::now();
      const auto result =
          fz::transformation_method(params, options.levels, model, form, transformation);
      const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - run_start;
      progress.finish_part(runs_per_controller(*study));
      if (!result) {
        // Report and go on: the other controllers' results are still worth having.
        progress.clear();
        std::fprintf(stderr, "pendulum_fuzzy: %s study, %s: %s", study->name,
                     pendulum::to_string(kind), fz::to_string(result.status));
        if (!result.failed_point.empty()) {
          // Run the failing point again to say what failed.
          const pendulum::RunResult failed = model.run(result.failed_point[0]);
          std::fprintf(stderr, " at %s = %g %s (closed loop: %s after %d samples)", study->symbol,
                       result.failed_point[0], study->unit,
                       ampc::sim::to_string(failed.summary.plant_status), failed.summary.samples);
        }
        std::fputc('\n', stderr);
        ++failures;
        continue;
      }
      const std::filesystem::path path =
          out / (std::string("fuzzy_") + study->name + "_" + pendulum::to_string(kind) + ".csv");
      write_csv(path, *study, model, result, options.levels);

      for (std::size_t m = 0; m < study->measures.size(); ++m) {
        const std::size_t index = model.measure_offset() + m;
        const fz::FuzzyNumber<double>& q = result.outputs[index];
        const auto influence = fz::influence_measures(result, index);
        // The support level's grid runs from the run at a⁽⁰⁾ to the run at b⁽⁰⁾.
        const std::vector<std::size_t>& support_grid = result.samples.level_points[0];
        const auto run_value = [&](std::size_t point) {
          return result.samples.outputs(static_cast<Eigen::Index>(index),
                                        static_cast<Eigen::Index>(point));
        };
        measure_rows.push_back(
            {pendulum::to_string(kind), &study->measures[m], q.core().midpoint(), q.support().lower,
             q.support().upper, run_value(support_grid.front()), run_value(support_grid.back()),
             influence.gain_factors(0, 0), influence.normalized_gain_factors(0, 0),
             influence.degree_status != fz::FuzzyStatus::ZeroNominal});
      }
      ControllerRow row{pendulum::to_string(kind), {}, {}, 0, result.evaluations, wall.count()};
      const std::size_t k = model.samples();
      for (std::size_t s = 0; s < study->signals.size(); ++s) {
        double widest = -1, at = 0;
        for (std::size_t i = 0; i < k; ++i) {
          const double width = result.outputs[s * k + i].support().width();
          if (width > widest) {
            widest = width;
            at = static_cast<double>(i) * pendulum::outer_sample_time;
          }
        }
        row.widest_band.push_back(widest);
        row.widest_at.push_back(at);
      }
      row.unsolved = result.outputs[model.unsolved_offset()].support().upper;
      controller_rows.push_back(std::move(row));
    }
    progress.clear();
    print_study(*study, parameter, options.levels, duration, measure_rows, controller_rows);
  }
  progress.clear();
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  std::printf("\n%zu closed-loop runs on %u threads in %.2f s; CSV files in %s\n", total, threads,
              wall.count(), options.out.c_str());
  if (failures > 0) {
    std::fprintf(stderr, "pendulum_fuzzy: %d of the transformations failed\n", failures);
    return pendulum::cli::failure;
  }
  return pendulum::cli::success;
}

}  // namespace

int main(int argc, char** argv) {
  pendulum::cli::Parser parser(
      "pendulum_fuzzy",
      "Fuzzy-arithmetical uncertainty analysis of the pendulum controllers (transformation "
      "method): one CSV per study and controller, a summary table on stdout.");
  Options options;
  add_options(parser, options);
  return parser.run(argc, argv, [&options] { return run_studies(options); });
}
