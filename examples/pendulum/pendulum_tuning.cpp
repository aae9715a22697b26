// The estimator tuning of the pendulum's controllers, chosen by a program instead of by hand
// per scenario (docs/pendulum.md, "Estimator tuning"). For each estimator knob set of dr,
// adaptive and adaptive-dr it runs a training set of scenarios that is disjoint from the
// evaluation scenarios of the demo, the claims test and the fuzzy studies, scores every run
// against the nominal MPC on the same scenario, and keeps the candidate whose worst score is
// lowest; a candidate whose unconstrained linear loop is not stable for rod lengths ±15 % of
// the model's (ampc::closed_loop_matrix) is excluded. `--check` exits 1 unless the chosen values
// are the defaults of EstimatorTuning.
#include <pendulum/cli.hpp>
#include <pendulum/controllers.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <thread>
#include <vector>

namespace {

using pendulum::ControllerKind;
using pendulum::EstimatorTuning;
using pendulum::RunConfig;
using pendulum::Scenario;

// A training scenario, its measure of merit and where it is measured.
struct TrainingCase {
  const char* name;
  RunConfig config;
  double window_start;  // the rms of e_r is taken over t ≥ window_start (tracking cases)
  bool deflection;      // measure: max deflection (pulse) instead of the windowed rms e_r
};

// Pulse 7.5 N (the evaluation uses 5 and 10 N), the added mass at 1.25 and 1.75 kg over 30 s
// (evaluation: 0.5, 1, 1.5, 2 kg over 60 s), and the circle on a plant whose rod is 5 % short
// (evaluation: −10 % and the nominal plant).
std::vector<TrainingCase> training_set() {
  std::vector<TrainingCase> cases;
  RunConfig pulse;
  pulse.scenario = Scenario::Pulse;
  pulse.settings.pulse_amplitude = 7.5;
  cases.push_back({"pulse 7.5 N", pulse, 0.0, true});
  for (const double mass : {1.25, 1.75}) {
    RunConfig added;
    added.scenario = Scenario::AddedMass;
    added.settings.added_mass = mass;
    added.settings.duration = 30;
    cases.push_back({mass == 1.25 ? "mass 1.25 kg" : "mass 1.75 kg", added, 15.0, false});
  }
  RunConfig circle;
  circle.scenario = Scenario::Circle;
  circle.plant.rod_length *= 0.95;
  circle.settings.duration = 20;
  cases.push_back({"circle, rod -5 %", circle, 5.0, false});
  for (TrainingCase& c : cases) c.config.record = !c.deflection;
  return cases;
}

// The measure of a run; +∞ when the plant failed or the carts reached the travel limit (a loop
// that only the limits hold is not a candidate).
double measure(const TrainingCase& c, ControllerKind kind, const EstimatorTuning& tuning) {
  pendulum::ControllerSettings settings;
  settings.estimator = tuning;
  const pendulum::RunResult run = pendulum::run_closed_loop(c.config, kind, settings);
  const pendulum::RunSummary& s = run.summary;
  const bool bounded = s.plant_status == ampc::sim::SimStatus::Success &&
                       s.max_cart_travel < 0.98 * pendulum::cart_travel_limit &&
                       s.estimator_failures == 0 && s.unsolved_cycles == 0;
  if (!bounded) return std::numeric_limits<double>::infinity();
  return c.deflection ? s.max_deflection : pendulum::rms_tracking_error_after(run, c.window_start);
}

struct Candidate {
  ControllerKind kind;
  EstimatorTuning tuning;
  std::vector<double> ratios{};  // measure / mpc's measure, per training case
  double worst = 0;
  double mean = 0;  // printed for information; the choice is by the worst case alone
};

// The knob grid per controller: dr's disturbance random walk q_d; adaptive's parameter random
// walk Q_θ with P_θ,0 = 1000 Q_θ; adaptive-dr's joint q_d × Q_θ; for both adaptive ones the
// projection of θ̂ onto the constraint set on or off (the MPC's model check stays on). Leakage,
// the set itself and the state noise stay at their documented values.
std::vector<Candidate> candidates() {
  std::vector<Candidate> list;
  const EstimatorTuning base;
  for (const double qd : {1e-9, 3e-9, 1e-8, 3e-8, 1e-7}) {
    EstimatorTuning t = base;
    t.disturbance_variance = qd;
    list.push_back({ControllerKind::DisturbanceRejection, t});
  }
  // Slower than 1e-11 is adaptation switched off: with the leakage σ = 1e-4 the stationary
  // prior standard deviation of θ, √(Q_θ / 2σ), would fall below 1e-4, 1 % of the model
  // entries θ corrects (A(3,1) = −0.09, B(3,1) = 0.01).
  const std::array<double, 3> theta_walks{1e-11, 1e-10, 1e-9};
  for (const bool constrained : {true, false}) {
    for (const double qt : theta_walks) {
      EstimatorTuning t = base;
      t.theta_a_variance = t.theta_b_variance = qt;
      t.theta_initial_variance = 1000 * qt;
      t.constrain_parameters = constrained;
      list.push_back({ControllerKind::Adaptive, t});
    }
    for (const double qd : {1e-9, 1e-8, 1e-7}) {
      for (const double qt : theta_walks) {
        EstimatorTuning t = base;
        t.joint_disturbance_variance = qd;
        t.theta_a_variance = t.theta_b_variance = qt;
        t.theta_initial_variance = 1000 * qt;
        t.constrain_parameters = constrained;
        list.push_back({ControllerKind::AdaptiveDisturbanceRejection, t});
      }
    }
  }
  return list;
}

// The plant family of the robust-stability check: rod lengths (1 + F) × the model's.
constexpr std::array<double, 7> rod_errors{-0.15, -0.1, -0.05, 0.0, 0.05, 0.1, 0.15};

// The largest spectral radius of the candidate's unconstrained linear loop over the rod family
// (pendulum::linear_loop_radius: the adaptive kinds at θ̂ = 0).
double worst_loop_radius(ControllerKind kind, const EstimatorTuning& tuning,
                         std::array<double, rod_errors.size()>* per_plant = nullptr) {
  pendulum::ControllerSettings settings;
  settings.estimator = tuning;
  double worst = 0;
  for (std::size_t i = 0; i < rod_errors.size(); ++i) {
    pendulum::Parameters plant;
    plant.rod_length *= 1 + rod_errors[i];
    const double r = pendulum::linear_loop_radius(kind, settings, plant);
    if (per_plant != nullptr) (*per_plant)[i] = r;
    worst = std::isnan(r) ? std::numeric_limits<double>::infinity() : std::max(worst, r);
  }
  return worst;
}

// Runs every (candidate, case) pair on two threads; each run is independent.
void evaluate(std::vector<Candidate>& list, const std::vector<TrainingCase>& cases,
              const std::vector<double>& reference) {
  const std::size_t jobs = list.size() * cases.size();
  std::vector<double> values(jobs, 0.0);
  const auto worker = [&](std::size_t first) {
    for (std::size_t j = first; j < jobs; j += 2) {
      values[j] = measure(cases[j % cases.size()], list[j / cases.size()].kind,
                          list[j / cases.size()].tuning);
    }
  };
  std::thread other(worker, 1);
  worker(0);
  other.join();
  for (std::size_t i = 0; i < list.size(); ++i) {
    list[i].ratios.resize(cases.size());
    for (std::size_t c = 0; c < cases.size(); ++c) {
      list[i].ratios[c] = values[i * cases.size() + c] / reference[c];
    }
    list[i].worst = *std::max_element(list[i].ratios.begin(), list[i].ratios.end());
    // Not a candidate unless its linear loop is stable for the whole rod family.
    if (!(worst_loop_radius(list[i].kind, list[i].tuning) < 1.0)) {
      list[i].worst = std::numeric_limits<double>::infinity();
    }
    list[i].mean = std::accumulate(list[i].ratios.begin(), list[i].ratios.end(), 0.0) /
                   static_cast<double>(cases.size());
  }
}

// Tie-break preference among candidates of equal worst case: the projection of θ̂ on (θ̂ kept
// in the physical set), then slower parameter adaptation, then a slower disturbance model.
bool preferred(const EstimatorTuning& a, const EstimatorTuning& b) {
  if (a.constrain_parameters != b.constrain_parameters) return a.constrain_parameters;
  if (a.theta_a_variance != b.theta_a_variance) return a.theta_a_variance < b.theta_a_variance;
  // Within one kind only one of the two disturbance variances varies.
  return a.disturbance_variance + a.joint_disturbance_variance <
         b.disturbance_variance + b.joint_disturbance_variance;
}

// The candidate of @p kind with the lowest worst case; worst cases within 1 % of the lowest
// count as equal (round-off differs between compilers and flags, and the projection on and off
// score within 0.1 % of each other: a strict comparison of such near-twins would be decided by
// it) and `preferred` decides among them.
const Candidate* choose(const std::vector<Candidate>& list, ControllerKind kind) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const Candidate& c : list) {
    if (c.kind == kind) lowest = std::min(lowest, c.worst);
  }
  const Candidate* best = nullptr;
  for (const Candidate& c : list) {
    if (c.kind != kind || !(c.worst <= 1.01 * lowest)) continue;
    if (best == nullptr || preferred(c.tuning, best->tuning)) best = &c;
  }
  return best;
}

// The knob values that differ between candidates of @p kind.
void print_knobs(ControllerKind kind, const EstimatorTuning& t) {
  if (kind == ControllerKind::DisturbanceRejection) {
    std::printf("q_d %-7.0e                     ", t.disturbance_variance);
  } else if (kind == ControllerKind::Adaptive) {
    std::printf("Q_th %-7.0e          proj %-3s", t.theta_a_variance,
                t.constrain_parameters ? "on" : "off");
  } else {
    std::printf("q_d %-7.0e Q_th %-7.0e proj %-3s", t.joint_disturbance_variance,
                t.theta_a_variance, t.constrain_parameters ? "on" : "off");
  }
}

bool same_knobs(ControllerKind kind, const EstimatorTuning& a, const EstimatorTuning& b) {
  switch (kind) {
    case ControllerKind::DisturbanceRejection:
      return a.disturbance_variance == b.disturbance_variance;
    case ControllerKind::Adaptive:
      return a.theta_a_variance == b.theta_a_variance &&
             a.theta_initial_variance == b.theta_initial_variance &&
             a.constrain_parameters == b.constrain_parameters;
    case ControllerKind::AdaptiveDisturbanceRejection:
      return a.joint_disturbance_variance == b.joint_disturbance_variance &&
             a.theta_a_variance == b.theta_a_variance &&
             a.theta_initial_variance == b.theta_initial_variance &&
             a.constrain_parameters == b.constrain_parameters;
    case ControllerKind::Mpc:
      break;
  }
  return true;
}

// Chooses the tuning and prints the tables; with @p check, fails unless the choice is the
// defaults.
int tune(bool check) {
  const std::vector<TrainingCase> cases = training_set();
  std::vector<double> reference;
  for (const TrainingCase& c : cases) reference.push_back(measure(c, ControllerKind::Mpc, {}));
  std::printf("training case       mpc measure\n");
  for (std::size_t c = 0; c < cases.size(); ++c) {
    std::printf("%-18s  %.4g %s\n", cases[c].name,
                cases[c].deflection ? 100 * reference[c] : 1e4 * reference[c],
                cases[c].deflection ? "cm (max deflection)" : "cm^2 (rms e_r, window)");
  }
  if (!std::all_of(reference.begin(), reference.end(),
                   [](double r) { return std::isfinite(r) && r > 0; })) {
    std::fprintf(stderr, "pendulum_tuning: the nominal MPC is not bounded on the training set\n");
    return pendulum::cli::failure;
  }

  std::vector<Candidate> list = candidates();
  evaluate(list, cases, reference);
  std::printf(
      "\nratio to mpc per training case (inf: not bounded or not robustly stable); * chosen\n"
      "(lowest worst case; within 1 %%: projection on, then slower adaptation, then slower q_d)\n");
  std::printf("%-12s %-37s", "controller", "knobs");
  for (const TrainingCase& c : cases) std::printf(" %17s", c.name);
  std::printf(" %8s %8s\n", "mean", "worst");
  bool defaults_chosen = true;
  const EstimatorTuning defaults;
  for (const ControllerKind kind : pendulum::all_controllers) {
    if (kind == ControllerKind::Mpc) continue;
    const Candidate* best = choose(list, kind);
    for (const Candidate& c : list) {
      if (c.kind != kind) continue;
      std::printf("%-12s ", pendulum::to_string(kind));
      print_knobs(kind, c.tuning);
      for (const double r : c.ratios) std::printf(" %17.3f", r);
      std::printf(" %8.3f %8.3f%s\n", c.mean, c.worst, &c == best ? " *" : "");
    }
    if (best != nullptr && !same_knobs(kind, best->tuning, defaults)) defaults_chosen = false;
  }
  std::printf(
      "\nspectral radius of the unconstrained linear loop (carts ideal) over the rod family\n"
      "L_r = (1 + F) x the model's; adaptive kinds at theta = 0 (adaptive = mpc); >= 1 excludes\n");
  std::printf("%-12s %-12s", "controller", "q_d");
  for (const double f : rod_errors) std::printf("  F=%+5.2f", f);
  std::printf("\n");
  const auto print_radii = [](ControllerKind kind, const EstimatorTuning& t, double qd) {
    std::array<double, rod_errors.size()> radii{};
    static_cast<void>(worst_loop_radius(kind, t, &radii));
    std::printf("%-12s ", pendulum::to_string(kind));
    if (qd > 0) {
      std::printf("%-12.0e", qd);
    } else {
      std::printf("%-12s", "-");
    }
    for (const double r : radii) std::printf("  %7.5f", r);
    std::printf("\n");
  };
  print_radii(ControllerKind::Mpc, defaults, 0);
  for (const double qd : {1e-9, 1e-8, 1e-7}) {
    EstimatorTuning t = defaults;
    t.disturbance_variance = qd;
    print_radii(ControllerKind::DisturbanceRejection, t, qd);
  }
  if (check && !defaults_chosen) {
    std::fprintf(stderr,
                 "pendulum_tuning: the chosen tuning differs from EstimatorTuning's defaults\n");
    return pendulum::cli::failure;
  }
  return pendulum::cli::success;
}

}  // namespace

int main(int argc, char** argv) {
  pendulum::cli::Parser parser(
      "pendulum_tuning",
      "Chooses the estimator tuning of dr, adaptive and adaptive-dr on a training set disjoint "
      "from the evaluation scenarios (docs/pendulum.md, \"Estimator tuning\").");
  bool check = false;
  parser.flag("--check", check, "exit 1 unless the chosen tuning is EstimatorTuning's default");
  return parser.run(argc, argv, [&check] { return tune(check); });
}
