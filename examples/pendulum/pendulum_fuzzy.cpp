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
// plant (on threads, or on MPI ranks with --executor mpi under mpirun; --checkpoint FILE
// resumes a killed study); every run uses the same encoder-noise realization, so the bands come
// from the fuzzy parameter alone. Writes one CSV per study and controller (per time sample the
// interval of every α-level) and prints a summary table; examples/pendulum/plot_fuzzy.py draws
// the membership-shaded bands. See docs/fuzzy.md, section "Fuzzy study".
#include <ampc/fuzzy/fuzzy.hpp>

#if defined(AMPC_FUZZY_HAVE_MPI)
#include <ampc/fuzzy_mpi/mpi_executor.hpp>
#endif

#include <pendulum/cli.hpp>
#include <pendulum/controllers.hpp>
#include <pendulum/io.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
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

// The robustness study: the circle with the added mass of Fig. 7, and the pulse of eq. 19 on
// the sphere while it circles, with six quantities the real rig has uncertain at once. Each is
// a factor or value with a non-zero nominal (Hanss' normalized gain factors divide by it).
struct RobustnessParameter {
  const char* name;  // for the tables and the CSV
  const char* description;
  const char* unit;          // "" when dimensionless
  double left, peak, right;  // p̃ = ⟨left, peak, right⟩
  void (*apply)(double value, pendulum::RunConfig& config);
};

constexpr std::array robustness_parameters{
    RobustnessParameter{
        "pulse", "peak force of eq. 19's pulse at t = 3.5 s", "N", 0.0, 5.0, 10.0,
        [](double value, pendulum::RunConfig& config) { config.settings.pulse_amplitude = value; }},
    RobustnessParameter{"added-mass", "added mass of Fig. 7", "kg", 0.5, 1.0, 1.5,
                        [](double value, pendulum::RunConfig& config) {
                          config.settings.added_mass = value;  // > 0: a 7-DOF plant throughout
                        }},
    RobustnessParameter{"rod-length", "plant rod length / the model's", "", 0.9, 1.0, 1.1,
                        [](double value, pendulum::RunConfig& config) {
                          config.plant.rod_length =
                              value * pendulum::ControllerSettings{}.model_parameters.rod_length;
                        }},
    RobustnessParameter{"friction", "belt friction (viscous and Coulomb) / nominal", "", 0.5, 1.0,
                        1.5,
                        [](double value, pendulum::RunConfig& config) {
                          config.plant.friction.viscous *= value;
                          config.plant.friction.coulomb *= value;
                        }},
    RobustnessParameter{"bandwidth", "inner-loop natural frequency omega_n / 2 pi", "Hz", 15.0,
                        20.0, 25.0,
                        [](double value, pendulum::RunConfig& config) {
                          config.inner_loop.natural_frequency = 2 * std::numbers::pi * value;
                        }},
    RobustnessParameter{"noise", "encoder noise (5 um, 0.2 mrad) / nominal", "", 0.0, 1.0, 2.0,
                        [](double value, pendulum::RunConfig& config) {
                          config.encoders.cart_noise *= value;
                          config.encoders.angle_noise *= value;
                        }}};

constexpr std::array robustness_measures{
    MeasureSpec{"rms e_r", "cm^2", 1e4,
                [](const pendulum::RunResult& r) { return r.summary.rms_tracking_error; }},
    MeasureSpec{"max deflection", "cm", 100.0,
                [](const pendulum::RunResult& r) { return r.summary.max_deflection; }}};

enum class ExecutorKind { Serial, Threads, Mpi };

struct Options {
  std::vector<const StudySpec*> studies;
  bool robustness = false;
  std::vector<pendulum::ControllerKind> controllers{pendulum::all_controllers.begin(),
                                                    pendulum::all_controllers.end()};
  std::size_t levels = 5;
  unsigned threads = 0;
  std::optional<double> duration;
  std::string out = "fuzzy_results";
  std::optional<fz::TransformationForm> form;  // default: reduced for robustness, else general
  std::size_t parameters = robustness_parameters.size();
  ExecutorKind executor = ExecutorKind::Threads;
  std::string checkpoint;  // empty: none
};

void add_options(pendulum::cli::Parser& parser, Options& options) {
  using pendulum::cli::Range;
  std::vector<std::string> study_names{"all"};
  for (const StudySpec& s : studies) study_names.emplace_back(s.name);
  study_names.emplace_back("robustness");
  parser.choice(
      "--study", study_names,
      [&options](const std::string& name) {
        for (const StudySpec& s : studies) {
          if (name == "all" || name == s.name) options.studies.push_back(&s);
        }
        options.robustness = name == "robustness";
      },
      "", "the fuzzy parameters (below; all = the three one-parameter studies)");
  std::string robustness_help =
      "  robustness  circle with the added mass and a pulse at t = 3.5 s, six fuzzy parameters:\n";
  for (const RobustnessParameter& p : robustness_parameters) {
    char line[160];
    std::snprintf(line, sizeof line, "                %-11s <%g, %g, %g>%s%s  %s\n", p.name, p.left,
                  p.peak, p.right, *p.unit != '\0' ? " " : "", p.unit, p.description);
    robustness_help += line;
  }
  parser.footer(
      "Studies:\n"
      "  pulse       peak force p1 = <0, 5, 10> N of eq. 19; fuzzy r_x(t), x_c(t)\n"
      "  added-mass  added mass p2 = <0, 1, 2> kg on the circle; fuzzy e_r(t)\n"
      "  mismatch    plant rod length (1 + F) x the model's, F = <-0.15, 0, 0.15>, on the\n"
      "              circle; fuzzy e_r(t)\n" +
      robustness_help +
      "              fuzzy rms e_r and max deflection, and each parameter's influence\n"
      "Under MPI: mpirun -np N pendulum_fuzzy --executor mpi ... (rank 0 writes the output).");
  parser.number("--levels", options.levels, Range{.low = 1, .high = 100, .integer = true}, "M",
                "alpha-levels m above mu = 0 (one-parameter studies: 2m + 1 runs per controller)");
  parser.choice(
      "--form", {"reduced", "general"},
      [&options](const std::string& name) {
        options.form =
            name == "general" ? fz::TransformationForm::General : fz::TransformationForm::Reduced;
      },
      "reduced for robustness, else general",
      "transformation method: m 2^n + 1 runs (reduced) or (2m + 1)^n (general)");
  parser.number(
      "--parameters", options.parameters,
      Range{.low = 1, .high = static_cast<double>(robustness_parameters.size()), .integer = true},
      "N", "robustness: the first N parameters are fuzzy, the others at their peak");
  parser.choice(
      "--executor", {"serial", "threads", "mpi"},
      [&options](const std::string& name) {
        options.executor = name == "serial" ? ExecutorKind::Serial
                           : name == "mpi"  ? ExecutorKind::Mpi
                                            : ExecutorKind::Threads;
      },
      "threads", "who runs the closed loops: this thread, --threads threads, or the MPI ranks");
  parser.number("--threads", options.threads, Range{.low = 0, .high = 1024, .integer = true}, "N",
                "worker threads, 0 = all hardware threads");
  parser.choice_or_all("--controller", options.controllers, pendulum::all_controllers,
                       "outer-loop controller");
  parser.number("--duration", options.duration,
                Range{.low = pendulum::outer_sample_time, .high = 3600}, "S",
                "simulated seconds per run (default: pulse 6, added-mass 10, mismatch 20, "
                "robustness 6)");
  parser.directory("--out", options.out, "directory for the CSV files (created if missing)");
  parser.path("--checkpoint", options.checkpoint, "FILE",
              "append every finished run to FILE and resume from it (same options only)");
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

// What the transformations of one program run share: the executor, the checkpoint and the
// progress bar (both only where the results are), the counts for the closing line.
template <fz::Executor E>
struct Session {
  E& executor;
  fz::Checkpoint* checkpoint = nullptr;
  pendulum::io::Progress* progress = nullptr;
  // Test hook (ctest pendulum_fuzzy_resume): AMPC_FUZZY_TEST_KILL_AFTER=K kills the process
  // with SIGKILL after its K-th evaluation, as a cluster's time limit would.
  std::size_t kill_after = 0;
  std::size_t evaluated = 0;  // model calls of this run
  std::size_t restored = 0;   // points read from the checkpoint
  std::size_t points = 0;     // grid points of all transformations
};

// One transformation of a study on the session's executor, labelled @p label in the
// checkpoint and the progress bar; @p wall gets its wall time.
template <typename Params, typename Model, fz::Executor E>
fz::TransformationResult<double> transform(Session<E>& session, const Params& params,
                                           std::size_t levels, const Model& model,
                                           fz::TransformationForm form, const std::string& label,
                                           double& wall) {
  fz::TransformationOptions transformation;
  transformation.checkpoint = session.checkpoint;
  transformation.checkpoint_label = label;
  std::size_t calls = 0;
  transformation.progress = [&session, &label, &calls](std::size_t done, std::size_t) {
    if (session.kill_after != 0 && ++calls + session.evaluated >= session.kill_after) {
      std::raise(SIGKILL);
    }
    if (session.progress != nullptr) session.progress->show(done, label);
    return true;
  };
  const auto start = std::chrono::steady_clock::now();
  auto result =
      fz::transformation_method(params, levels, model, form, transformation, session.executor);
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::size_t points = fz::count_evaluations(params, levels, form).value;
  if (session.progress != nullptr) session.progress->finish_part(points);
  session.evaluated += result.evaluations;
  session.restored += result.restored;
  session.points += points;
  return result;
}

// Reports a failed transformation on stderr; @p point names the failing point ("" if none).
void report_failure(const char* study, pendulum::ControllerKind kind,
                    const fz::TransformationResult<double>& result, const std::string& point) {
  std::fprintf(stderr, "pendulum_fuzzy: %s study, %s: %s%s\n", study, pendulum::to_string(kind),
               fz::to_string(result.status), point.c_str());
}

// The one-parameter studies: one CSV per study and controller, a summary per study.
template <fz::Executor E>
int run_studies(const Options& options, fz::TransformationForm form, Session<E>& session) {
  const bool output = session.executor.holds_results();
  const std::filesystem::path out(options.out);
  int failures = 0;
  for (const StudySpec* study : options.studies) {
    const fz::TriangularFuzzyNumber<> parameter = study->fuzzy_parameter();
    const std::array params{parameter};
    const double duration = options.duration.value_or(study->duration);
    std::vector<MeasureRow> measure_rows;
    std::vector<ControllerRow> controller_rows;
    for (const pendulum::ControllerKind kind : options.controllers) {
      const StudyModel model(*study, kind, duration);
      double wall = 0;
      const auto result =
          transform(session, params, options.levels, model, form,
                    std::string(study->name) + " " + pendulum::to_string(kind), wall);
      if (!output) continue;
      if (!result) {
        // Report and go on: the other controllers' results are still worth having.
        if (session.progress != nullptr) session.progress->clear();
        std::string point;
        if (!result.failed_point.empty()) {
          // Run the failing point again to say what failed.
          const pendulum::RunResult failed = model.run(result.failed_point[0]);
          char text[160];
          std::snprintf(text, sizeof text, " at %s = %g %s (closed loop: %s after %d samples)",
                        study->symbol, result.failed_point[0], study->unit,
                        ampc::sim::to_string(failed.summary.plant_status), failed.summary.samples);
          point = text;
        }
        report_failure(study->name, kind, result, point);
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
      ControllerRow row{pendulum::to_string(kind), {}, {}, 0, result.evaluations, wall};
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
    if (!output) continue;
    if (session.progress != nullptr) session.progress->clear();
    print_study(*study, parameter, options.levels, duration, measure_rows, controller_rows);
  }
  return failures;
}

// The robustness study's model: the six parameter values → [rms e_r, max deflection, unsolved
// QP cycles] of one closed loop (NaN when the run fails, as StudyModel).
class RobustnessModel {
 public:
  RobustnessModel(pendulum::ControllerKind kind, double duration)
      : kind_(kind), duration_(duration) {}

  [[nodiscard]] pendulum::RunResult run(std::span<const double> p) const {
    pendulum::RunConfig config;
    config.scenario = pendulum::Scenario::AddedMass;
    config.settings.duration = duration_;
    config.record = false;
    for (std::size_t i = 0; i < robustness_parameters.size(); ++i) {
      robustness_parameters[i].apply(p[i], config);
    }
    CirclePulse pulse{config.settings.pulse_amplitude};
    auto result = pendulum::with_controller(kind_, {}, [&](auto& controller) {
      return pendulum::simulate<7>(config, controller, pulse);
    });
    if (result) return std::move(*result);
    pendulum::RunResult failed;
    failed.summary.plant_status = ampc::sim::SimStatus::InvalidOptions;
    return failed;
  }

  std::array<double, robustness_measures.size() + 1> operator()(std::span<const double> p) const {
    const pendulum::RunResult result = run(p);
    std::array<double, robustness_measures.size() + 1> out;
    out.fill(std::numeric_limits<double>::quiet_NaN());
    if (result.summary.plant_status != ampc::sim::SimStatus::Success ||
        result.summary.samples != std::lround(duration_ / pendulum::outer_sample_time)) {
      return out;
    }
    for (std::size_t m = 0; m < robustness_measures.size(); ++m) {
      out[m] = robustness_measures[m].value(result);
    }
    out.back() = result.summary.unsolved_cycles;
    return out;
  }

 private:
  // Puts eq. 19's pulse on the sphere at the first sample, centred at t = 3.5 s on the circle
  // after its 2 s fade-in (the demo's scenarios have it only without the circle).
  struct CirclePulse {
    double amplitude;
    bool applied = false;
    template <int Dof>
    void operator()(double /*t*/, pendulum::ClosedLoopPlant<Dof>& plant) noexcept {
      if (applied) return;
      plant.rhs().force().pulse = {amplitude, 3.5, 0.3, 2.0, 5.0};
      applied = true;
    }
  };

  pendulum::ControllerKind kind_;
  double duration_;
};

// The robustness study's parameters: the first options.parameters fuzzy, the others crisp at
// their peak.
std::vector<fz::TriangularFuzzyNumber<>> robustness_fuzzy_parameters(const Options& options) {
  std::vector<fz::TriangularFuzzyNumber<>> params;
  for (std::size_t i = 0; i < robustness_parameters.size(); ++i) {
    const RobustnessParameter& p = robustness_parameters[i];
    params.push_back(i < options.parameters ? fz::TriangularFuzzyNumber<>(p.left, p.peak, p.right)
                                            : fz::TriangularFuzzyNumber<>(p.peak, p.peak, p.peak));
  }
  return params;
}

// The robustness study: per controller the fuzzy measures and each parameter's influence, in
// fuzzy_robustness.csv (the α-cuts), fuzzy_robustness_influence.csv and a table.
template <fz::Executor E>
int run_robustness(const Options& options, fz::TransformationForm form, Session<E>& session) {
  const std::vector<fz::TriangularFuzzyNumber<>> params = robustness_fuzzy_parameters(options);
  const double duration = options.duration.value_or(6.0);
  const bool output = session.executor.holds_results();
  const std::filesystem::path out(options.out);
  struct Row {
    pendulum::ControllerKind kind;
    fz::TransformationResult<double> result;
    double wall;
  };
  std::vector<Row> rows;
  int failures = 0;
  for (const pendulum::ControllerKind kind : options.controllers) {
    double wall = 0;
    auto result = transform(session, params, options.levels, RobustnessModel(kind, duration), form,
                            std::string("robustness ") + pendulum::to_string(kind), wall);
    if (!output) continue;
    if (!result) {
      if (session.progress != nullptr) session.progress->clear();
      std::string point;
      for (std::size_t i = 0; i < result.failed_point.size(); ++i) {
        point += (i == 0 ? " at " : ", ") + std::string(robustness_parameters[i].name) + " = " +
                 pendulum::cli::format_number(result.failed_point[i]);
      }
      report_failure("robustness", kind, result, point);
      ++failures;
      continue;
    }
    rows.push_back({kind, std::move(result), wall});
  }
  if (!output) return failures;
  if (session.progress != nullptr) session.progress->clear();

  pendulum::io::CsvWriter cuts(out / "fuzzy_robustness.csv",
                               {"controller", "measure", "mu", "lo", "hi"});
  pendulum::io::CsvWriter influence(
      out / "fuzzy_robustness_influence.csv",
      {"controller", "measure", "parameter", "share", "degree_of_influence", "kappa0"});
  std::printf(
      "\nrobustness study: %s form, m = %zu levels, %zu fuzzy parameters, %.1f s per run "
      "(circle with the added mass, pulse at t = 3.5 s)\n",
      form == fz::TransformationForm::General ? "general" : "reduced", options.levels,
      options.parameters, duration);
  for (std::size_t i = 0; i < robustness_parameters.size(); ++i) {
    const RobustnessParameter& p = robustness_parameters[i];
    std::printf("  %-11s %-46s <%g, %g, %g>%s%s%s\n", p.name, p.description, p.left, p.peak,
                p.right, *p.unit != '\0' ? " " : "", p.unit,
                i < options.parameters ? "" : " (held at its peak)");
  }
  std::printf("\n%-11s %-15s %9s %21s  influence share %% (Hanss degree of influence %%)\n", "", "",
              "nominal", "mu = 0 support");
  std::printf("%-11s %-15s %9s %21s ", "", "", "", "");
  for (std::size_t i = 0; i < options.parameters; ++i) {
    std::printf(" %13s", robustness_parameters[i].name);
  }
  std::printf("\n");
  for (const Row& row : rows) {
    const char* controller = pendulum::to_string(row.kind);
    for (std::size_t m = 0; m < robustness_measures.size(); ++m) {
      const MeasureSpec& measure = robustness_measures[m];
      const fz::FuzzyNumber<double>& q = row.result.outputs[m];
      for (std::size_t j = 0; j <= options.levels; ++j) {
        cuts.text(controller).text(measure.name);
        cuts.number(static_cast<double>(j) / static_cast<double>(options.levels));
        cuts.number(q.cuts()[j].lower).number(q.cuts()[j].upper);
        cuts.end_row();
      }
      const auto im = fz::influence_measures(row.result, m);
      const bool degree = im.degree_status == fz::FuzzyStatus::Success;
      char support[64];
      std::snprintf(support, sizeof support, "[%.3f, %.3f]", q.support().lower * measure.scale,
                    q.support().upper * measure.scale);
      char name[40];
      std::snprintf(name, sizeof name, "%s [%s]", measure.name, measure.unit);
      std::printf("%-11s %-20s %9.3f %21s ", controller, name, q.core().midpoint() * measure.scale,
                  support);
      for (std::size_t i = 0; i < options.parameters; ++i) {
        const auto e = static_cast<Eigen::Index>(i);
        char cell[32];
        if (degree) {
          std::snprintf(cell, sizeof cell, "%.1f (%.1f)", 100 * im.shares(e),
                        100 * im.degree_of_influence(e));
        } else {  // m = 1 (or a zero nominal output): Hanss' degree is undefined
          std::snprintf(cell, sizeof cell, "%.1f (-)", 100 * im.shares(e));
        }
        std::printf(" %13s", cell);
        influence.text(controller).text(measure.name).text(robustness_parameters[i].name);
        influence.number(im.shares(e));
        if (degree) {
          influence.number(im.degree_of_influence(e));
        } else {
          influence.blank();
        }
        influence.number(im.absolute(0, e)).end_row();
      }
      std::printf("\n");
    }
  }
  cuts.close();
  influence.close();
  std::printf("\n%-11s %9s %6s %8s %12s\n", "", "unsolved", "runs", "wall", "wall/run");
  for (const Row& row : rows) {
    const double unsolved = row.result.outputs.back().support().upper;
    std::printf("%-11s %9.0f %6zu %7.2fs %10.1fms\n", pendulum::to_string(row.kind), unsolved,
                row.result.evaluations, row.wall,
                row.result.evaluations > 0
                    ? 1e3 * row.wall / static_cast<double>(row.result.evaluations)
                    : 0.0);
  }
  return failures;
}

// The study text of the checkpoint: every option that changes a result (not the controllers:
// each has its own section, so a run with more of them reuses the others' records).
std::string study_text(const Options& options, fz::TransformationForm form) {
  std::string text = "pendulum_fuzzy";
  for (const StudySpec* s : options.studies) text += std::string(" ") + s->name;
  if (options.robustness) text += " robustness parameters=" + std::to_string(options.parameters);
  text += std::string(" form=") + fz::to_string(form) +
          " levels=" + std::to_string(options.levels) + " duration=" +
          (options.duration ? pendulum::cli::format_number(*options.duration) : "default");
  return text;
}

// Runs the chosen studies on @p executor: the CSVs into options.out and the summary on stdout
// where the executor holds the results.
template <fz::Executor E>
int run(const Options& options, E& executor, const char* executor_name) {
  const bool output = executor.holds_results();
  const fz::TransformationForm form = options.form.value_or(
      options.robustness ? fz::TransformationForm::Reduced : fz::TransformationForm::General);
  Session<E> session{executor};
  // Refuse an unusable output directory or checkpoint before hours of simulation, not after.
  fz::Checkpoint checkpoint;
  std::optional<pendulum::io::Progress> progress;
  if (output) {
    pendulum::io::prepare_output_directory(options.out);
    if (!options.checkpoint.empty()) {
      if (checkpoint.open(options.checkpoint, study_text(options, form)) !=
          fz::FuzzyStatus::Success) {
        throw pendulum::io::Error(checkpoint.error());
      }
      session.checkpoint = &checkpoint;
    }
    std::size_t total = 0;
    for (const StudySpec* study : options.studies) {
      const std::array parameter{study->fuzzy_parameter()};
      total += fz::count_evaluations(parameter, options.levels, form).value;
    }
    if (options.robustness) {
      total +=
          fz::count_evaluations(robustness_fuzzy_parameters(options), options.levels, form).value;
    }
    progress.emplace(total * options.controllers.size());
    session.progress = &*progress;
    if (const char* kill = std::getenv("AMPC_FUZZY_TEST_KILL_AFTER")) {
      session.kill_after = std::strtoull(kill, nullptr, 10);
    }
  }

  const auto start = std::chrono::steady_clock::now();
  const int failures = options.robustness ? run_robustness(options, form, session)
                                          : run_studies(options, form, session);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  if (!output) return pendulum::cli::success;
  if (session.progress != nullptr) session.progress->clear();
  std::printf(
      "\n%zu grid points (%zu closed-loop runs, %zu restored from the checkpoint) on %s "
      "in %.2f s; CSV files in %s\n",
      session.points, session.evaluated, session.restored, executor_name, wall.count(),
      options.out.c_str());
  if (failures > 0) {
    std::fprintf(stderr, "pendulum_fuzzy: %d of the transformations failed\n", failures);
    return pendulum::cli::failure;
  }
  return pendulum::cli::success;
}

// --executor mpi: the ranks of the MPI job. An error on rank 0 ends every rank (the others
// would wait for work forever).
int run_mpi(const Options& options, int& argc, char**& argv) {
#if defined(AMPC_FUZZY_HAVE_MPI)
  const fz::mpi::Environment environment(argc, argv);
  fz::mpi::MpiExecutor executor;
  const std::string name = std::to_string(executor.size()) + " MPI ranks";
  int code = pendulum::cli::failure;
  try {
    code = run(options, executor, name.c_str());
  } catch (const pendulum::io::Error& error) {
    if (executor.size() == 1) throw;
    std::fprintf(stderr, "pendulum_fuzzy: %s\n", error.what());
  }
  if (code != pendulum::cli::success && executor.size() > 1) environment.abort(code);
  return code;
#else
  (void)options, (void)argc, (void)argv;
  throw pendulum::io::Error(
      "--executor mpi: this pendulum_fuzzy was built without MPI (install libopenmpi-dev "
      "openmpi-bin and configure again)");
#endif
}

}  // namespace

int main(int argc, char** argv) {
  pendulum::cli::Parser parser(
      "pendulum_fuzzy",
      "Fuzzy-arithmetical uncertainty analysis of the pendulum controllers (transformation "
      "method): CSV files per study and controller, a summary table on stdout.");
  Options options;
  add_options(parser, options);
  return parser.run(argc, argv, [&] {
    switch (options.executor) {
      case ExecutorKind::Serial: {
        fz::SerialExecutor serial;
        return run(options, serial, "1 thread (serial)");
      }
      case ExecutorKind::Threads: {
        fz::ThreadExecutor threads{options.threads};
        const unsigned count = options.threads > 0
                                   ? options.threads
                                   : std::max(1u, std::thread::hardware_concurrency());
        const std::string name = std::to_string(count) + " threads";
        return run(options, threads, name.c_str());
      }
      case ExecutorKind::Mpi:
        return run_mpi(options, argc, argv);
    }
    return static_cast<int>(pendulum::cli::failure);
  });
}
