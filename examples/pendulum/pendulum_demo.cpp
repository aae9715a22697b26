// The paper's 3D pendulum in simulation: three scenarios (force pulse, circle, circle with an
// added mass) × the controllers of pendulum::all_controllers (MPC + Kalman filter, adaptive MPC
// + UKF on [x; θ], MPC with disturbance rejection + disturbance-augmented Kalman filter, …),
// each on the full nonlinear multibody model under the 1 kHz cart-position cascade, optionally
// with a plant–model mismatch of the rod length (--rod-length-error). Prints one comparison
// table and writes one CSV per run, <scenario>_<controller>.csv;
// examples/pendulum/plot_results.py turns them into figures like the paper's 5, 8 and 10. See
// docs/pendulum.md.
#include <pendulum/cli.hpp>
#include <pendulum/controllers.hpp>
#include <pendulum/io.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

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

void add_options(pendulum::cli::Parser& parser, Options& options) {
  using pendulum::cli::Range;
  parser.choice_or_all("--scenario", options.scenarios, pendulum::all_scenarios, "experiment");
  parser.choice_or_all("--controller", options.controllers, pendulum::all_controllers,
                       "outer-loop controller");
  parser.number("--duration", options.settings.duration,
                Range{.low = 0, .high = 3600, .low_open = true}, "S", "simulated seconds per run");
  // 20× the paper's pulse; beyond, the model's range ends.
  parser.number("--pulse-amplitude", options.settings.pulse_amplitude,
                Range{.low = -100, .high = 100}, "N", "p1 of eq. 19 in N");
  // 0: the mass matrix is singular (run the circle instead).
  parser.number("--added-mass", options.settings.added_mass,
                Range{.low = 0, .high = 10, .low_open = true}, "KG", "m_a of Fig. 7 in kg");
  parser.choice(
      "--friction", {"on", "off"},
      [&options](const std::string& v) { options.friction = v == "on"; }, "on",
      "belt friction in the plant");
  parser.number("--rod-length-error", options.rod_length_error, Range{.low = -0.3, .high = 0.3},
                "F",
                "plant rod length L_r = (1 + F) x the model's (the controllers keep the model's)");
  parser.number("--seed", options.seed,
                Range{.low = 0, .high = 1.8e19, .high_open = true, .integer = true}, "N",
                "encoder-noise seed");
  parser.directory("--out", options.out, "directory for the CSV files (created if missing)");
}

const std::vector<std::string> csv_columns{
    "t",        "r_d_x",         "r_d_y",      "r_x",      "r_y",     "r_z",     "x_c",
    "y_c",      "alpha",         "beta",       "u_x",      "u_y",     "e_r",     "theta_1",
    "theta_2",  "theta_3",       "theta_4",    "theta_5",  "theta_6", "d_hat_x", "d_hat_y",
    "cycle_us", "qp_iterations", "mpc_status", "qp_status"};

// Writes one run's time series.
void write_csv(const std::filesystem::path& path, const pendulum::RunResult& result) {
  pendulum::io::CsvWriter csv(path, csv_columns);
  for (const auto& s : result.samples) {
    csv.fixed(s.t, 3);
    for (const double v : {s.reference(0), s.reference(1), s.sphere(0), s.sphere(1), s.sphere(2),
                           s.q(0), s.q(1), s.q(2), s.q(3), s.u(0), s.u(1), s.tracking_error}) {
      csv.number(v);
    }
    for (int i = 0; i < 6; ++i) {
      if (s.decision.has_parameters) {
        csv.number(s.decision.parameters(i));
      } else {
        csv.blank();
      }
    }
    for (int i = 0; i < 2; ++i) {
      if (s.decision.has_disturbance) {
        csv.number(s.decision.disturbance(i));
      } else {
        csv.blank();
      }
    }
    csv.fixed(s.cycle_us, 2).integer(s.decision.qp_iterations);
    csv.text(ampc::to_string(s.decision.mpc_status)).text(ampc::to_string(s.decision.qp_status));
    csv.end_row();
  }
  csv.close();
}

// Runs every scenario with every controller: the table on stdout, the CSVs into options.out.
int simulate(const Options& options) {
  const std::filesystem::path out(options.out);
  pendulum::io::prepare_output_directory(out);

  if (options.rod_length_error != 0) {
    const double model_length = pendulum::ControllerSettings{}.model_parameters.rod_length;
    std::printf("plant rod length L_r = %.4f m = (1 %+g) x the model's %.4f m\n",
                model_length * (1 + options.rod_length_error), options.rod_length_error,
                model_length);
  }
  std::printf("%-11s %-11s %12s %12s %10s %10s %9s %9s %9s %7s %7s %8s %8s\n", "scenario",
              "controller", "rms e_r", "max e_r", "max defl", "max cart", "ctrl mean", "ctrl p99",
              "ctrl max", "misses", "max QP", "unsolved", "rejected");
  std::printf("%-11s %-11s %12s %12s %10s %10s %9s %9s %9s %7s %7s %8s %8s\n", "", "", "[cm^2]",
              "[cm^2]", "[cm]", "[cm]", "[us]", "[us]", "[us]", "[>dt]", "[iter]", "[cycles]",
              "[models]");
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (const auto scenario : options.scenarios) {
    for (const auto kind : options.controllers) {
      pendulum::RunConfig config;
      config.scenario = scenario;
      config.settings = options.settings;
      config.plant.friction.enabled = options.friction;
      // Plant–model mismatch: only the simulated plant's rod is longer or shorter; the
      // controllers build their prediction model from ControllerSettings::model_parameters
      // (the nominal Table 1 rod). The measured sphere position y uses the plant's (true)
      // geometry, as simulate() computes it from RunConfig::plant: the rig's sphere position
      // is taken to be measured correctly, so the study isolates the dynamic mismatch (ω₀, the
      // feedthrough D, C) from a calibration error of the kinematics, which would bias y by
      // F·L_r·sin β (≈ 1 cm on the circle at F = 0.15) and show as a tracking offset that no
      // controller can see. docs/pendulum.md, "Plant–model mismatch".
      config.plant.rod_length = (1 + options.rod_length_error) *
                                pendulum::ControllerSettings{}.model_parameters.rod_length;
      config.seed = options.seed;
      const pendulum::RunResult result = pendulum::run_closed_loop(config, kind);
      const auto& s = result.summary;
      // "rejected": samples whose adapted model the MPC's validity policy refused (it then
      // predicted with the last accepted one); always 0 for mpc and dr.
      std::printf("%-11s %-11s %12.4f %12.4f %10.2f %10.2f %9.1f %9.1f %9.1f %7d %7d %8d %8d%s\n",
                  pendulum::to_string(scenario), pendulum::to_string(kind),
                  s.rms_tracking_error * 1e4, s.max_tracking_error * 1e4, s.max_deflection * 100,
                  s.max_cart_travel * 100, s.cycle_mean_us, s.cycle_p99_us, s.cycle_max_us,
                  s.deadline_misses, s.max_qp_iterations, s.unsolved_cycles, s.rejected_models,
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
      write_csv(path, result);
    }
  }
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;
  // What the cycle columns measure: on a desktop the maxima include the operating system's
  // preemptions, which a real-time target does not have; the misses say whether any counted.
  std::printf(
      "\nctrl: wall-clock time of one controller cycle (estimator + MPC + QP) per sample of dt = "
      "%.0f ms, on this host, preemptions included; misses: cycles longer than dt\n",
      pendulum::outer_sample_time * 1e3);
  std::printf("CSV files in %s; total wall time %.2f s\n", options.out.c_str(), wall.count());
  return failures == 0 ? pendulum::cli::success : pendulum::cli::failure;
}

}  // namespace

int main(int argc, char** argv) {
  pendulum::cli::Parser parser(
      "pendulum_demo",
      "The paper's 3D pendulum: scenarios x controllers on the nonlinear plant; prints one "
      "comparison table and writes one CSV per run, <scenario>_<controller>.csv.");
  Options options;
  add_options(parser, options);
  return parser.run(argc, argv, [&options] { return simulate(options); });
}
