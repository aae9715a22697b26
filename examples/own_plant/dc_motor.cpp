// Bring your own plant: from the physics of a DC motor turning an arm (motor_arm.hpp) to a
// running MPC loop, in the steps that docs/getting-started.md ("Your own plant: a first MPC")
// walks through:
//   1. a linear model written as an ampc::StateSpace → ampc::discretize_zoh;
//   2. the nonlinear model → ampc::linearize at the operating point (exact AutoDiff Jacobians)
//      → discretize; it must equal step 1;
//   3. a Kalman filter on the discrete model: only the angle is measured, with noise;
//   4. a LinearMpc with voltage and slew limits that lifts the arm from rest to 45°;
//   5. the closed loop on ampc::sim::ZohPlant, which integrates the NONLINEAR equations;
//   6. the same loop with OffsetFreeMpc, against a load torque that the model does not know:
//      LinearMpc keeps an offset (predicted in closed form from the plant's DC gains),
//      OffsetFreeMpc removes it.
// Every status is checked, the claims of the summary too: the exit code is 0 only if all hold.
//
// usage: dc_motor [--out DIR]    writes DIR/dc_motor.csv (DIR: default the working directory)
#include "motor_arm.hpp"

#include <ampc/ampc.hpp>
#include <ampc/sim/sim.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace {

using ampc::Matrix;
using ampc::Vector;

// Sampling and horizons: 100 Hz; the prediction spans 0.5 s, longer than the arm's 0.2 s step.
constexpr double kDt = 0.01;  // [s]
constexpr int kP = 50;        // prediction horizon [samples]
constexpr int kM = 5;         // control horizon [samples]

// The scenario: the arm hangs at rest, the set-point is 45°; from t = 2 s a 1 kg counterweight
// on a 3 cm pulley on the shaft pulls with a constant torque that no model contains.
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSetPoint = 45.0 * kDeg;          // [rad], also the operating point
constexpr double kLoadTorque = 1.0 * 9.81 * 0.03;  // [N·m] = 0.294
constexpr double kLoadTime = 2.0;                  // [s]
constexpr double kDuration = 5.0;                  // [s]
constexpr double kSteadyFrom = 4.0;                // [s]: the offsets are averaged over [4, 5)
constexpr double kSettledFrom = 1.5;               // [s]: before the load, over [1.5, 2)
constexpr double kSlewLimit = 3.0;                 // |Δu| ≤ 3 V per sample: spares the gears
constexpr double kAngleNoise = 2.0e-3;             // [rad] standard deviation (a potentiometer)
constexpr unsigned kSeed = 2026;                   // the same noise for both controllers

// The claims the summary checks.
constexpr double kOffsetFreeBound = 0.05 * kDeg;  // OffsetFreeMpc's steady-state error below
constexpr double kPredictionTolerance = 0.02;     // LinearMpc's offset within 2 % of physics
constexpr double kLoadEstimateTolerance = 0.02;   // d̂ within 2 % of the true load torque
constexpr double kLimitTolerance = 1e-9;          // [V]: round-off of u0 + δu

using Model = ampc::DiscreteStateSpace<3, 1, 1>;  // voltage in, angle out: what controllers know
using Filter = ampc::KalmanFilter<3, 1, 1>;
using AugmentedFilter = ampc::KalmanFilter<4, 1, 1>;  // [x; d]: d the load torque
using Mpc = ampc::LinearMpc<3, 1, 1, kP, kM>;
using OffsetFree = ampc::OffsetFreeMpc<3, 1, 1, 1, kP, kM>;

// The linear models describe deviations from the operating point (x0, u0): the arm at rest at
// 45° held by the voltage u0. Controllers and filters work in deviations, the plant does not.
struct OperatingPoint {
  Vector<3> x;     // [φ0, 0, i0]
  double voltage;  // u0 [V]
};

// One sample of a closed loop, in the plant's own units.
struct Sample {
  double time, reference, angle, voltage, load, load_estimate;
};

struct Run {
  std::string error;  // empty: every status was Success
  std::vector<Sample> samples;
  double milliseconds = 0.0;  // wall time of the whole loop, plant integration included
};

// What a controller hands back each sample: the voltage deviation δu and its load estimate.
struct Move {
  std::string error;
  double voltage = 0.0;
  double load_estimate = std::nan("");
};

// The filters' noise model. Process noise: mostly on the speed (unmodelled torques) and on the
// current (voltage ripple); measurement noise: the sensor's variance.
Matrix<3, 3> process_noise() {
  return Vector<3>(1e-8, 1e-4, 1e-4).asDiagonal();
}
Matrix<1, 1> measurement_noise() {
  return Matrix<1, 1>::Constant(kAngleNoise * kAngleNoise);
}

// Step 3 + 4: a Kalman filter on the model and a LinearMpc, the first MPC of a new plant.
class NominalController {
 public:
  // x0: the initial estimate, reference: the set-point (both as deviations).
  std::string configure(const Model& model, const Mpc::Tuning& tuning, const Vector<3>& x0,
                        double reference) {
    reference_ = Mpc::constant_reference(Vector<1>(reference));  // the same at every step
    if (const auto s = kf_.configure(model, process_noise(), measurement_noise());
        s != ampc::EstimationStatus::Success)
      return std::string("KalmanFilter::configure: ") + ampc::to_string(s);
    // A constant gain: the cheapest cycle, and the one step 6's prediction is about.
    if (const auto s = kf_.use_steady_state_gain(); s != ampc::EstimationStatus::Success)
      return std::string("KalmanFilter::use_steady_state_gain: ") + ampc::to_string(s);
    if (const auto s = kf_.reset(x0, Matrix<3, 3>::Identity());
        s != ampc::EstimationStatus::Success)
      return std::string("KalmanFilter::reset: ") + ampc::to_string(s);
    if (const auto s = mpc_.configure(model, tuning); s != ampc::MpcStatus::Success)
      return std::string("LinearMpc::configure: ") + ampc::to_string(s);
    return {};
  }

  // y and u_prev are deviations; u_prev is the input applied since the last sample.
  Move step(double y, double u_prev) {
    const Vector<1> u(u_prev);
    if (const auto s = kf_.step(Vector<1>(y), u); s != ampc::EstimationStatus::Success)
      return {std::string("KalmanFilter::step: ") + ampc::to_string(s)};
    const auto& result = mpc_.step(kf_.state(), reference_, u);
    if (result.status != ampc::MpcStatus::Success)
      return {std::string("LinearMpc::step: ") + ampc::to_string(result.status)};
    return {{}, result.u(0)};
  }

  const Filter& filter() const { return kf_; }
  const Mpc& mpc() const { return mpc_; }

 private:
  Filter kf_;
  Mpc mpc_;
  Mpc::OutputSequence reference_ = Mpc::OutputSequence::Zero();
};

// Step 6: the filter estimates a constant load torque d (a random walk) entering through E, the
// torque column of the model, and the MPC predicts with d̂ held over the horizon.
class OffsetFreeController {
 public:
  std::string configure(const Model& model, const Matrix<3, 1>& E, const OffsetFree::Tuning& tuning,
                        const Vector<3>& x0, double reference) {
    reference_ = OffsetFree::constant_reference(Vector<1>(reference));
    const auto observability = ampc::check_disturbance_observability(model, E);
    if (!observability.observable()) return "the load torque is not observable from the angle";
    const auto augmented = ampc::augment_with_disturbance(model, E);
    // d's random walk, (2 mN·m)² per sample, sets how fast d̂ follows a change of the load.
    const Matrix<1, 1> load_noise = Matrix<1, 1>::Constant(4e-6);
    const Matrix<4, 4> q = ampc::augmented_covariance(process_noise(), load_noise);
    if (const auto s = kf_.configure(augmented, q, measurement_noise());
        s != ampc::EstimationStatus::Success)
      return std::string("KalmanFilter::configure (augmented): ") + ampc::to_string(s);
    if (const auto s = kf_.use_steady_state_gain(); s != ampc::EstimationStatus::Success)
      return std::string("KalmanFilter::use_steady_state_gain (augmented): ") + ampc::to_string(s);
    Vector<4> xe0;
    xe0 << x0, 0.0;  // no load expected at the start
    if (const auto s = kf_.reset(xe0, Matrix<4, 4>::Identity());
        s != ampc::EstimationStatus::Success)
      return std::string("KalmanFilter::reset (augmented): ") + ampc::to_string(s);
    if (const auto s = mpc_.configure(model, E, tuning); s != ampc::MpcStatus::Success)
      return std::string("OffsetFreeMpc::configure: ") + ampc::to_string(s);
    return {};
  }

  Move step(double y, double u_prev) {
    const Vector<1> u(u_prev);
    if (const auto s = kf_.step(Vector<1>(y), u); s != ampc::EstimationStatus::Success)
      return {std::string("KalmanFilter::step (augmented): ") + ampc::to_string(s)};
    const Vector<3> x_hat = kf_.state().head<3>();
    const Vector<1> d_hat = kf_.state().tail<1>();
    const auto& result = mpc_.step(x_hat, d_hat, reference_, u);
    if (result.status != ampc::MpcStatus::Success)
      return {std::string("OffsetFreeMpc::step: ") + ampc::to_string(result.status)};
    return {{}, result.u(0), d_hat(0)};
  }

 private:
  AugmentedFilter kf_;
  OffsetFree mpc_;
  OffsetFree::OutputSequence reference_ = OffsetFree::OutputSequence::Zero();
};

// Step 5: the controller against the nonlinear plant. Sampling convention: at t_k measure the
// angle (with noise) while u_{k−1} is still applied, filter, solve, then hold u_k until t_{k+1}.
template <typename Controller>
Run run_closed_loop(const own_plant::MotorArm& arm, const OperatingPoint& op,
                    Controller& controller) {
  // ZohPlant integrates ẋ = f(x, w) with w = [voltage, load torque] held over each sample.
  const auto rhs = [&arm](const Vector<3>& x, const Vector<2>& w, double /*t*/) {
    return own_plant::dynamics(arm, x, w);
  };
  ampc::sim::ZohPlant<3, 2, decltype(rhs)> plant(rhs, Vector<3>::Zero());  // hanging, at rest
  std::mt19937 rng(kSeed);
  std::normal_distribution<double> noise(0.0, kAngleNoise);

  Run run;
  const int steps = static_cast<int>(std::lround(kDuration / kDt));
  run.samples.reserve(static_cast<std::size_t>(steps));
  double u_prev = 0.0;  // the driver is off before the first sample
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt;
    const double load = t >= kLoadTime ? kLoadTorque : 0.0;
    const double y = plant.state()(0) + noise(rng);
    const Move move = controller.step(y - op.x(0), u_prev - op.voltage);
    if (!move.error.empty()) {
      run.error = move.error;
      return run;
    }
    const double u = op.voltage + move.voltage;
    run.samples.push_back({t, kSetPoint, plant.state()(0), u, load, move.load_estimate});
    if (const auto s = plant.advance(Vector<2>(u, load), kDt); s != ampc::sim::SimStatus::Success) {
      run.error = std::string("ZohPlant::advance: ") + ampc::sim::to_string(s);
      return run;
    }
    u_prev = u;
  }
  run.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return run;
}

// Step 6, the physics: at rest under a constant load the filter, the MPC (no limit active) and
// the plant satisfy static equations. Filter: x̂ = (I − L C)(A x̂ + B δu) + L δy. MPC: the first
// move is zero, K_x x̂ + K_u δu = K_r Y_d (= 0: the set-point is the operating point). So
// δu = −c δy: the controller's static gain c [V/rad], from the filter's steady-state gain and
// the MPC's unconstrained gains.
double controller_static_gain(const NominalController& controller) {
  const auto gain = ampc::unconstrained_gain(controller.mpc());
  const Model& m = controller.filter().model();
  const Matrix<3, 1> L = controller.filter().steady_state_gain();
  const Matrix<3, 3> innovation = Matrix<3, 3>::Identity() - L * m.C;
  const Matrix<3, 3> inverse = (Matrix<3, 3>::Identity() - innovation * m.A).inverse();
  const double from_input = gain.Ku(0) + (gain.Kx * inverse * innovation * m.B)(0);
  const double from_angle = (gain.Kx * inverse * L)(0);
  return from_angle / from_input;
}

// The plant's DC gain from one input column to the angle: at rest x = A x + B w, so
// y = C (I − A)⁻¹ B w. Finite because gravity makes the hanging arm a stable plant.
double dc_gain(const Model& m, const Matrix<3, 1>& input) {
  return (m.C * (Matrix<3, 3>::Identity() - m.A).inverse() * input)(0);
}

double mean_error(const Run& run, double from, double to) {
  double sum = 0.0;
  int n = 0;
  for (const Sample& s : run.samples) {
    if (s.time < from - 1e-9 || s.time >= to - 1e-9) continue;
    sum += s.reference - s.angle;
    ++n;
  }
  return sum / n;
}

double mean_load_estimate(const Run& run, double from) {
  double sum = 0.0;
  int n = 0;
  for (const Sample& s : run.samples) {
    if (s.time < from - 1e-9) continue;
    sum += s.load_estimate;
    ++n;
  }
  return sum / n;
}

// Largest |u| and |Δu| of a run; the first move starts from the driver's 0 V.
std::pair<double, double> largest_input_and_move(const Run& run) {
  double u_max = 0.0, du_max = 0.0, u_prev = 0.0;
  for (const Sample& s : run.samples) {
    u_max = std::max(u_max, std::abs(s.voltage));
    du_max = std::max(du_max, std::abs(s.voltage - u_prev));
    u_prev = s.voltage;
  }
  return {u_max, du_max};
}

bool write_csv(const std::filesystem::path& path, const Run& linear, const Run& offset_free) {
  std::FILE* file = std::fopen(path.string().c_str(), "w");
  if (file == nullptr) return false;
  std::fprintf(file,
               "time_s,reference_deg,load_torque_Nm,linear_angle_deg,linear_voltage_V,"
               "offset_free_angle_deg,offset_free_voltage_V,load_estimate_Nm\n");
  for (std::size_t k = 0; k < linear.samples.size(); ++k) {
    const Sample& a = linear.samples[k];
    const Sample& b = offset_free.samples[k];
    std::fprintf(file, "%.3f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f,%.6f\n", a.time, a.reference / kDeg,
                 a.load, a.angle / kDeg, a.voltage, b.angle / kDeg, b.voltage, b.load_estimate);
  }
  return std::fclose(file) == 0;
}

int usage(const char* message) {
  std::fprintf(stderr, "dc_motor: %s\nusage: dc_motor [--out DIR]\n", message);
  return 2;
}

// printf into a string, for the claims' texts.
__attribute__((format(printf, 1, 2))) std::string text(const char* format, ...) {
  char buffer[160];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

// Prints one claim of the summary and returns whether it holds.
bool claim(bool holds, const std::string& what) {
  std::printf("  [%s] %s\n", holds ? " ok " : "FAIL", what.c_str());
  return holds;
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = ".";
  const bool out_given = argc >= 2 && std::string_view(argv[1]) == "--out";
  if (argc == 3 && out_given && argv[2][0] != '\0') {
    out = argv[2];
  } else if (argc != 1) {
    return usage(out_given && argc <= 3 ? "--out needs a directory" : "unexpected arguments");
  }
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "dc_motor: cannot create %s: %s\n", out.string().c_str(),
                 ec.message().c_str());
    return 1;
  }

  const own_plant::MotorArm arm;
  OperatingPoint op;
  op.voltage = arm.holding_voltage(kSetPoint);
  op.x << kSetPoint, 0.0, op.voltage / arm.resistance;

  // Step 1: a linear model as a StateSpace, discretized exactly for a zero-order-hold input.
  const auto by_hand = ampc::discretize_zoh(own_plant::linearized_by_hand(arm, kSetPoint), kDt);
  if (!by_hand) {
    std::fprintf(stderr, "discretize_zoh (by hand): %s\n", ampc::to_string(by_hand.status));
    return 1;
  }

  // Step 2: the nonlinear equations, linearized at the operating point. Generic lambdas make
  // ampc::linearize use AutoDiff scalars: the Jacobians are exact, no step size to choose.
  const auto f = [&arm](const auto& x, const auto& w) { return own_plant::dynamics(arm, x, w); };
  const auto h = [](const auto& x, const auto& /*w*/) {
    using T = typename std::decay_t<decltype(x)>::Scalar;
    return Vector<1, T>(x(0));  // the measured angle
  };
  const auto linearized = ampc::linearize(f, h, op.x, Vector<2>(op.voltage, 0.0));
  const auto discrete = ampc::discretize_zoh(linearized, kDt);
  if (!discrete) {
    std::fprintf(stderr, "discretize_zoh (linearized): %s\n", ampc::to_string(discrete.status));
    return 1;
  }
  const double model_difference =
      std::max((discrete.value.A - by_hand.value.A).cwiseAbs().maxCoeff(),
               (discrete.value.B - by_hand.value.B).cwiseAbs().maxCoeff());

  // Step 3: the controllers' model has the voltage as its only input; the load torque's column
  // E is kept for the disturbance model of step 6 (per N·m, over one sample).
  Model model;
  model.A = discrete.value.A;
  model.B = discrete.value.B.col(0);
  model.C = discrete.value.C;
  model.D = discrete.value.D.col(0);
  model.dt = kDt;
  const Matrix<3, 1> E = discrete.value.B.col(1);
  const Vector<3> x0 = -op.x;                    // the plant starts at rest hanging down: x = 0
  const double reference = kSetPoint - op.x(0);  // 0: the arm is to stay where we linearized

  // Step 4: weights and limits. Q on the angle error [1/rad²], R on the voltage moves [1/V²];
  // the limits are on the absolute voltage, so they shift by u0 in deviations.
  Mpc::Tuning tuning;
  tuning.Q << 1e6;
  tuning.R << 1.0;
  tuning.input_limits.u_min << -arm.voltage_limit - op.voltage;
  tuning.input_limits.u_max << arm.voltage_limit - op.voltage;
  tuning.input_limits.du_min << -kSlewLimit;
  tuning.input_limits.du_max << kSlewLimit;

  // Controllers grow with their horizons (tens of kB at the pendulum's): keep them on the heap.
  auto nominal = std::make_unique<NominalController>();
  auto offset_free = std::make_unique<OffsetFreeController>();
  for (const std::string& error : {nominal->configure(model, tuning, x0, reference),
                                   offset_free->configure(model, E, tuning, x0, reference)}) {
    if (!error.empty()) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 1;
    }
  }

  // Step 5: both closed loops on the nonlinear plant, the same noise for both.
  const Run linear = run_closed_loop(arm, op, *nominal);
  const Run rejecting = run_closed_loop(arm, op, *offset_free);
  for (const Run* run : {&linear, &rejecting}) {
    if (!run->error.empty()) {
      std::fprintf(stderr, "%s\n", run->error.c_str());
      return 1;
    }
  }
  const std::filesystem::path csv = out / "dc_motor.csv";
  if (!write_csv(csv, linear, rejecting)) {
    std::fprintf(stderr, "dc_motor: cannot write %s\n", csv.string().c_str());
    return 1;
  }

  // Step 6: what physics predicts for LinearMpc's offset, and what the loops did.
  // Under a load τ the plant settles at δφ = G_u δu + G_τ τ and the controller at δu = −c δφ:
  // δφ = G_τ τ / (1 + c G_u). Linear in δφ: sin φ over the 1.7° of the offset is a straight
  // line to 0.1 %.
  const double c = controller_static_gain(*nominal);
  const double gain_voltage = dc_gain(model, model.B);  // G_u [rad/V]
  const double gain_load = dc_gain(model, E);           // G_τ [rad/(N·m)]
  const double predicted_offset = -gain_load * kLoadTorque / (1.0 + c * gain_voltage);
  const double linear_before = mean_error(linear, kSettledFrom, kLoadTime);
  const double rejecting_before = mean_error(rejecting, kSettledFrom, kLoadTime);
  const double linear_offset = mean_error(linear, kSteadyFrom, kDuration);
  const double rejecting_offset = mean_error(rejecting, kSteadyFrom, kDuration);
  const double load_estimate = mean_load_estimate(rejecting, kSteadyFrom);
  const auto [linear_u, linear_du] = largest_input_and_move(linear);
  const auto [rejecting_u, rejecting_du] = largest_input_and_move(rejecting);

  std::printf(
      "DC motor + arm, %.0f Hz: from rest to %.0f deg, %.3f N.m load torque from t = %.0f s\n",
      1.0 / kDt, kSetPoint / kDeg, kLoadTorque, kLoadTime);
  std::printf("operating point: u0 = %.4f V, i0 = %.4f A\n", op.voltage, op.x(2));
  std::printf(
      "\n| controller | error before load [deg] | offset under load [deg] | max |u| [V] | "
      "max |du| [V] | loop time [ms] |\n|---|---|---|---|---|---|\n");
  const auto row = [](const char* name, const Run& run, double before, double offset, double u,
                      double du) {
    std::printf("| %s | %.4f | %.4f | %.3f | %.3f | %.1f |\n", name, before / kDeg, offset / kDeg,
                u, du, run.milliseconds);
  };
  row("LinearMpc", linear, linear_before, linear_offset, linear_u, linear_du);
  row("OffsetFreeMpc", rejecting, rejecting_before, rejecting_offset, rejecting_u, rejecting_du);
  std::printf(
      "\nplant DC gains: G_u = %.4f rad/V, G_tau = %.4f rad/(N.m); LinearMpc's c = %.3f V/rad\n",
      gain_voltage, gain_load, c);
  std::printf(
      "LinearMpc's offset: predicted -G_tau tau / (1 + c G_u) = %.4f deg, measured %.4f deg\n",
      predicted_offset / kDeg, linear_offset / kDeg);
  std::printf("OffsetFreeMpc's load estimate %.4f N.m (true %.4f N.m)\n\nclaims:\n", load_estimate,
              kLoadTorque);

  bool all = true;
  all &= claim(
      model_difference < 1e-12,
      text("ampc::linearize equals the hand linearization (%.1e <= 1e-12)", model_difference));
  all &= claim(std::max(linear_u, rejecting_u) <= arm.voltage_limit + kLimitTolerance,
               text("|u| <= %.0f V at every sample, both controllers", arm.voltage_limit));
  all &= claim(std::max(linear_du, rejecting_du) <= kSlewLimit + kLimitTolerance,
               text("|du| <= %.0f V at every sample, both controllers", kSlewLimit));
  all &=
      claim(std::max(std::abs(linear_before), std::abs(rejecting_before)) < kOffsetFreeBound,
            text("without load both hold the set-point within %.2f deg", kOffsetFreeBound / kDeg));
  all &= claim(std::abs(linear_offset - predicted_offset) <
                   kPredictionTolerance * std::abs(predicted_offset),
               text("LinearMpc's offset under load is the predicted one (%.0f %%)",
                    100.0 * kPredictionTolerance));
  all &= claim(linear_offset > kOffsetFreeBound,
               text("LinearMpc's offset under load exceeds %.2f deg", kOffsetFreeBound / kDeg));
  all &=
      claim(std::abs(rejecting_offset) < kOffsetFreeBound,
            text("OffsetFreeMpc's offset under load is below %.2f deg", kOffsetFreeBound / kDeg));
  all &= claim(std::abs(load_estimate - kLoadTorque) < kLoadEstimateTolerance * kLoadTorque,
               text("OffsetFreeMpc's load estimate is the true load torque (%.0f %%)",
                    100.0 * kLoadEstimateTolerance));
  std::printf("\nwrote %s\n", csv.string().c_str());
  return all ? 0 : 1;
}
