// An outside project, compiled with GCC (the test preset compiles ampc's own suites with clang):
// realize a transfer function, discretize it, and close the loop with a Kalman filter and an MPC,
// so that both compilers instantiate the core, qp, estimation and mpc templates in every CI run.
#include <ampc/ampc.hpp>

#include <cmath>
#include <cstdio>

namespace {

int fail(const char* what) {
  std::printf("ampc consumer FAILED: %s\n", what);
  return 1;
}

}  // namespace

int main() {
  // Lightly damped oscillator G(s) = 1 / (s² + 0.2 s + 1), its output measured.
  ampc::TransferFunction<2> oscillator;
  oscillator.numerator << 0.0, 0.0, 1.0;
  oscillator.denominator << 1.0, 0.2, 1.0;
  const auto realization = ampc::controllable_canonical(oscillator);
  if (realization.status != ampc::ModelStatus::Success) return fail("realization");
  const double dt = 0.1;
  const auto model = ampc::discretize_zoh(realization.value, dt);
  if (!model) return fail("discretize_zoh");

  // A zero-order hold keeps the DC gain: C (I − A_d)⁻¹ B_d must equal G(0) = 1.
  const ampc::Matrix<2, 2> identity = ampc::Matrix<2, 2>::Identity();
  const double dc_gain = (model.value.C * (identity - model.value.A).inverse() * model.value.B)(0);
  if (std::abs(dc_gain - 1.0) > 1e-12) return fail("DC gain of the discrete model");

  ampc::KalmanFilter<2, 1, 1> filter;
  const ampc::Matrix<2, 2> process_noise = 1e-4 * identity;
  const ampc::Matrix<1, 1> measurement_noise = ampc::Matrix<1, 1>::Constant(1e-3);
  if (filter.configure(model.value, process_noise, measurement_noise) !=
      ampc::EstimationStatus::Success)
    return fail("Kalman filter configure");
  if (filter.use_steady_state_gain() != ampc::EstimationStatus::Success)
    return fail("steady-state Kalman gain");

  constexpr int P = 40, M = 4;
  ampc::LinearMpc<2, 1, 1, P, M> mpc;
  ampc::MpcTuning<1, 1> tuning;
  tuning.Q << 10.0;
  tuning.R << 0.1;
  const double u_max = 2.0;
  tuning.input_limits.u_min << -u_max;
  tuning.input_limits.u_max << u_max;
  if (mpc.configure(model.value, tuning) != ampc::MpcStatus::Success) return fail("configure");

  // The plant starts displaced; the filter starts at zero and must find it from y alone.
  ampc::Vector<2> x(-0.5, 0.0);  // y = x₁ in this realization
  ampc::Vector<1> u = ampc::Vector<1>::Zero();
  const auto reference = ampc::constant_reference<P>(ampc::Vector<1>(0.5));
  int saturated_steps = 0;  // the step must drive u into its limit, so the QP's rows engage
  for (int k = 0; k < 300; ++k) {
    const ampc::Vector<1> y = model.value.output(x, u);
    if (!ampc::succeeded(filter.step(y, u))) return fail("Kalman filter step");
    const auto& result = mpc.step(filter.state(), reference, u);
    if (!result) return fail("MPC step");
    if (std::abs(result.u(0)) > u_max * (1.0 + 1e-12)) return fail("input limit");
    if (std::abs(result.u(0)) > u_max * (1.0 - 1e-9)) ++saturated_steps;
    u = result.u;
    x = model.value.next_state(x, u);
  }
  if (saturated_steps == 0) return fail("the input limit never became active");
  const double y_final = model.value.output(x, u)(0);
  if (std::abs(y_final - 0.5) > 1e-3) return fail("the output did not settle at the reference");
  std::printf("ampc consumer OK: y = %.6f after 30 s, u at its limit in %d steps\n", y_final,
              saturated_steps);
  return 0;
}
