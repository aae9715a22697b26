// The README's minimal example, compiled and checked: a double-integrator MPC that moves the
// position to 1 within the input limit |u| ≤ 0.5.
#include <doctest/doctest.h>

#include <cmath>

// --- README snippet begin ---
#include <ampc/ampc.hpp>

namespace docs_readme_example_test {

double run_readme_example() {
  ampc::StateSpace<2, 1, 1> plant;  // double integrator: position, velocity
  plant.A << 0, 1, 0, 0;
  plant.B << 0, 1;
  plant.C << 1, 0;
  const auto model = ampc::discretize_zoh(plant, 0.1);  // exact ZOH, status-checked
  if (!model) return NAN;

  using Mpc = ampc::LinearMpc<2, 1, 1, /*P=*/30, /*M=*/5>;
  Mpc mpc;
  Mpc::Tuning tuning;
  tuning.Q << 10.0;
  tuning.R << 1.0;
  tuning.input_limits.u_min << -0.5;
  tuning.input_limits.u_max << 0.5;
  if (mpc.configure(model.value, tuning) != ampc::MpcStatus::Success) return NAN;

  ampc::Vector<2> x = ampc::Vector<2>::Zero();
  const auto reference = Mpc::constant_reference(ampc::Vector<1>(1.0));
  for (int k = 0; k < 100; ++k) {
    const auto& result = mpc.step(x, reference);  // noexcept, allocation-free
    x = model.value.next_state(x, result.u);      // u is the safe input if the QP fails
  }
  return x(0);
}
// --- README snippet end ---

TEST_CASE("README example: the MPC drives the double integrator to the reference") {
  CHECK(std::abs(run_readme_example() - 1.0) < 1e-3);
}

}  // namespace docs_readme_example_test
