// The paper's 3D pendulum in simulation: three scenarios (force pulse, circle, circle with an
// added mass) × the controllers of pendulum::all_controllers (MPC + Kalman filter, adaptive MPC
// + UKF on [x; θ], MPC with disturbance rejection + disturbance-augmented Kalman filter, …),
// each on the full nonlinear multibody model under the 1 kHz cart-position cascade, optionally
// with a plant–model mismatch of the rod length (--rod-length-error). Prints one comparison
// table and writes one CSV per run, <scenario>_<controller>.csv;
// examples/pendulum/plot_results.py turns them into figures like the paper's 5, 8 and 10. See
// docs/pendulum.md.
#include <pendulum/controllers.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace {

/// Largest relative rod-length error of the plant that --rod-length-error accepts.
constexpr double max_rod_length_error = 0.3;

// The controller names for the usage text, from pendulum::all_controllers: "mpc|adaptive|…".
std::string controller_names() {
  std::string names;
  for (const pendulum::ControllerKind c : pendulum::all_controllers) {
    names += pendulum::to_string(c);
    names += '|';
  }
  return names + "all";
}

void print_usage(std::FILE* stream) {
  std::fprintf(stream,
               "usage: pendulum_demo [--scenario pulse|circle|added-mass|all]\n"
               "                     [--controller %s] [--duration S]\n"
               "                     [--pulse-amplitude N] [--added-mass KG] [--friction on|off]\n"
               "                     [--rod-length-error F] [--seed N] [--out DIR]\n"
               "  --scenario          experiment (default all)\n"
               "  --controller        outer-loop controller (default all)\n"
               "  --duration          simulated seconds per run, > 0 (default 10)\n"
               "  --pulse-amplitude   p1 of eq. 19 in N, |p1| <= 100 (default 5)\n"
               "  --added-mass        m_a of Fig. 7 in kg, 0 < m_a <= 10 (default 1)\n"
               "  --friction          belt friction in the plant (default on)\n"
               "  --rod-length-error  plant rod length L_r = (1 + F) x the model's,\n"
               "                      |F| <= %g (default 0; the controllers keep the model's)\n"
               "  --seed              encoder-noise seed (default 1)\n"
               "  --out               directory for the CSV files (default pendulum_results)\n",
               controller_names().c_str(), max_rod_length_error);
}

struct Options {
  std::vector<pendulum::Scenario> scenarios{pendulum::all_scenarios.begin(),
                                            pendulum::all_scenarios.end()};
  std::vector<pendulum::ControllerKind> controllers{pendulum::all_controllers.begin(),
                                                    pendulum::all_controllers.end()};
  pendulum::ScenarioSettings settings{};
  bool friction = true;
  double rod_length_error = 0;  // F: plant L_r = (1 + F) × the model's
  std::uint64_t seed = 1;
  std::string out = "pendulum_results";
};

std::optional<double> parse_number(std::string_view text) {
  const std::string copy(text);
  char* end = nullptr;
  const double value = std::strtod(copy.c_str(), &end);
  if (copy.empty() || end != copy.c_str() + copy.size() || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// Parses the command line; nullopt (after printing why) on any error.
std::optional<Options> parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "pendulum_demo: %s needs a value\n", argv[i]);
      return std::nullopt;
    }
    const std::string_view value = argv[++i];
    bool ok = true;
    if (flag == "--scenario") {
      if (value == "all") {
        options.scenarios.assign(pendulum::all_scenarios.begin(), pendulum::all_scenarios.end());
      } else if (const auto s = pendulum::parse_scenario(value)) {
        options.scenarios = {*s};
      } else {
        ok = false;
      }
    } else if (flag == "--controller") {
      if (value == "all") {
        options.controllers.assign(pendulum::all_controllers.begin(),
                                   pendulum::all_controllers.end());
      } else if (const auto c = pendulum::parse_controller(value)) {
        options.controllers = {*c};
      } else {
        ok = false;
      }
    } else if (flag == "--duration") {
      const auto v = parse_number(value);
      ok = v && *v > 0 && *v <= 3600;
      if (ok) options.settings.duration = *v;
    } else if (flag == "--pulse-amplitude") {
      const auto v = parse_number(value);
      ok = v && std::abs(*v) <= 100;  // 20× the paper's pulse; beyond, the model's range ends
      if (ok) options.settings.pulse_amplitude = *v;
    } else if (flag == "--added-mass") {
      const auto v = parse_number(value);
      ok = v && *v > 0 && *v <= 10;  // 0: the mass matrix is singular (run the circle instead)
      if (ok) options.settings.added_mass = *v;
    } else if (flag == "--friction") {
      ok = value == "on" || value == "off";
      options.friction = value == "on";
    } else if (flag == "--rod-length-error") {
      const auto v = parse_number(value);
      if (!v || std::abs(*v) > max_rod_length_error) {
        std::fprintf(stderr, "pendulum_demo: --rod-length-error must be in [%g, %g], got %s\n",
                     -max_rod_length_error, max_rod_length_error, argv[i]);
        return std::nullopt;
      }
      options.rod_length_error = *v;
    } else if (flag == "--seed") {
      const auto v = parse_number(value);
      ok = v && *v >= 0 && *v == std::floor(*v) && *v < 1.8e19;
      if (ok) options.seed = static_cast<std::uint64_t>(*v);
    } else if (flag == "--out") {
      ok = !value.empty();
      options.out = std::string(value);
    } else {
      std::fprintf(stderr, "pendulum_demo: unknown option %s\n", argv[i - 1]);
      return std::nullopt;
    }
    if (!ok) {
      std::fprintf(stderr, "pendulum_demo: invalid value '%s' for %s\n", argv[i], argv[i - 1]);
      return std::nullopt;
    }
  }
  return options;
}

// Writes one run's time series; false when the file cannot be written.
bool write_csv(const std::filesystem::path& path, const pendulum::RunResult& result) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) return false;
  std::fputs(
      "t,r_d_x,r_d_y,r_x,r_y,r_z,x_c,y_c,alpha,beta,u_x,u_y,e_r,theta_1,theta_2,theta_3,"
      "theta_4,theta_5,theta_6,d_hat_x,d_hat_y,cycle_us,qp_iterations,mpc_status,qp_status\n",
      file);
  for (const auto& s : result.samples) {
    std::fprintf(file, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", s.t,
                 s.reference(0), s.reference(1), s.sphere(0), s.sphere(1), s.sphere(2), s.q(0),
                 s.q(1), s.q(2), s.q(3), s.u(0), s.u(1), s.tracking_error);
    for (int i = 0; i < 6; ++i) {
      if (s.decision.has_parameters) {
        std::fprintf(file, ",%.9g", s.decision.parameters(i));
      } else {
        std::fputs(",", file);
      }
    }
    for (int i = 0; i < 2; ++i) {
      if (s.decision.has_disturbance) {
        std::fprintf(file, ",%.9g", s.decision.disturbance(i));
      } else {
        std::fputs(",", file);
      }
    }
    std::fprintf(file, ",%.2f,%d,%s,%s\n", s.cycle_us, s.decision.qp_iterations,
                 ampc::to_string(s.decision.mpc_status), ampc::to_string(s.decision.qp_status));
  }
  const bool ok = std::ferror(file) == 0;
  return std::fclose(file) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
      print_usage(stdout);
      return 0;
    }
  }
  const auto options = parse(argc, argv);
  if (!options) {
    print_usage(stderr);
    return 2;
  }
  const std::filesystem::path out(options->out);
  std::error_code error;
  std::filesystem::create_directories(out, error);
  if (error || !std::filesystem::is_directory(out)) {
    std::fprintf(stderr, "pendulum_demo: cannot create the output directory '%s': %s\n",
                 options->out.c_str(), error ? error.message().c_str() : "not a directory");
    return 1;
  }

  if (options->rod_length_error != 0) {
    const double model_length = pendulum::ControllerSettings{}.model_parameters.rod_length;
    std::printf("plant rod length L_r = %.4f m = (1 %+g) x the model's %.4f m\n",
                model_length * (1 + options->rod_length_error), options->rod_length_error,
                model_length);
  }
  std::printf("%-11s %-11s %12s %12s %10s %10s %9s %9s %9s %7s %8s %8s\n", "scenario", "controller",
              "rms e_r", "max e_r", "max defl", "max cart", "cyc mean", "cyc p99", "cyc max",
              "max QP", "unsolved", "rejected");
  std::printf("%-11s %-11s %12s %12s %10s %10s %9s %9s %9s %7s %8s %8s\n", "", "", "[cm^2]",
              "[cm^2]", "[cm]", "[cm]", "[us]", "[us]", "[us]", "[iter]", "[cycles]", "[models]");
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (const auto scenario : options->scenarios) {
    for (const auto kind : options->controllers) {
      pendulum::RunConfig config;
      config.scenario = scenario;
      config.settings = options->settings;
      config.plant.friction.enabled = options->friction;
      // Plant–model mismatch: only the simulated plant's rod is longer or shorter; the
      // controllers build their prediction model from ControllerSettings::model_parameters
      // (the nominal Table 1 rod). The measured sphere position y uses the plant's (true)
      // geometry, as simulate() computes it from RunConfig::plant: the rig's sphere position
      // is taken to be measured correctly, so the study isolates the dynamic mismatch (ω₀, the
      // feedthrough D, C) from a calibration error of the kinematics, which would bias y by
      // F·L_r·sin β (≈ 1 cm on the circle at F = 0.15) and show as a tracking offset that no
      // controller can see. docs/pendulum.md, "Plant–model mismatch".
      config.plant.rod_length = (1 + options->rod_length_error) *
                                pendulum::ControllerSettings{}.model_parameters.rod_length;
      config.seed = options->seed;
      const pendulum::RunResult result = pendulum::run_closed_loop(config, kind);
      const auto& s = result.summary;
      // "rejected": samples whose adapted model the MPC's validity policy refused (it then
      // predicted with the last accepted one); always 0 for mpc and dr.
      std::printf("%-11s %-11s %12.4f %12.4f %10.2f %10.2f %9.1f %9.1f %9.1f %7d %8d %8d%s\n",
                  pendulum::to_string(scenario), pendulum::to_string(kind),
                  s.rms_tracking_error * 1e4, s.max_tracking_error * 1e4, s.max_deflection * 100,
                  s.max_cart_travel * 100, s.cycle_mean_us, s.cycle_p99_us, s.cycle_max_us,
                  s.max_qp_iterations, s.unsolved_cycles, s.rejected_models,
                  s.plant_status == ampc::sim::SimStatus::Success ? "" : "  (plant failed)");
      if (s.plant_status != ampc::sim::SimStatus::Success) {
        std::fprintf(
            stderr,
            "pendulum_demo: %s with %s: the plant integration stopped with %s after %d samples\n",
            pendulum::to_string(scenario), pendulum::to_string(kind),
            ampc::sim::to_string(s.plant_status), s.samples);
        ++failures;
      }
      const auto path = out / (std::string(pendulum::to_string(scenario)) + "_" +
                               pendulum::to_string(kind) + ".csv");
      if (!write_csv(path, result)) {
        std::fprintf(stderr, "pendulum_demo: cannot write '%s'\n", path.c_str());
        return 1;
      }
    }
  }
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  std::printf("\nCSV files in %s; total wall time %.2f s\n", options->out.c_str(), wall.count());
  return failures == 0 ? 0 : 1;
}
