// The closed-loop harness with a trivial outer controller (the carts are told to stay put):
// the force pulse then swings the sphere as far as the paper reports for the uncontrolled
// pendulum (≈ 30 cm), runs are reproducible for a seed, and independent runs in parallel
// threads give the same results as sequential ones (the fuzzy study relies on it).
#include <pendulum/closed_loop.hpp>

#include <ampc_test_support.hpp>

#include <thread>

namespace pendulum_closed_loop_harness_test {

namespace {

struct HoldCarts {
  void step(const pendulum::Vector2& /*y*/, const pendulum::ReferencePreview& /*preview*/,
            pendulum::ControlDecision& decision) noexcept {
    decision.u.setZero();
  }
};

pendulum::RunResult run(pendulum::Scenario scenario, std::uint64_t seed, double duration) {
  pendulum::RunConfig config;
  config.scenario = scenario;
  config.seed = seed;
  config.settings.duration = duration;
  HoldCarts controller;
  return scenario == pendulum::Scenario::AddedMass ? pendulum::simulate<7>(config, controller)
                                                   : pendulum::simulate<4>(config, controller);
}

bool same_series(const pendulum::RunResult& a, const pendulum::RunResult& b) {
  if (a.samples.size() != b.samples.size()) return false;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    if (a.samples[i].sphere != b.samples[i].sphere || a.samples[i].q != b.samples[i].q)
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("closed-loop harness: the pulse swings the held pendulum by about 30 cm") {
  const auto result = run(pendulum::Scenario::Pulse, 1, 4.0);
  REQUIRE(result.summary.plant_status == ampc::sim::SimStatus::Success);
  CHECK(result.summary.samples == 400);
  CHECK(result.samples.size() == 400);
  MESSAGE("held carts under the pulse: max deflection "
          << result.summary.max_deflection << " m, cart travel " << result.summary.max_cart_travel
          << " m");
  CHECK(result.summary.max_deflection > 0.2);
  CHECK(result.summary.max_deflection < 0.4);
  CHECK(result.summary.max_cart_travel < 2e-3);  // the inner loop holds against the swing
  // The reference is at rest, so e_r is the squared horizontal deflection.
  CHECK(result.summary.max_tracking_error ==
        doctest::Approx(result.summary.max_deflection * result.summary.max_deflection));
}

TEST_CASE("closed-loop harness: reproducible per seed and safe to run in parallel") {
  const auto first = run(pendulum::Scenario::AddedMass, 3, 2.0);
  const auto again = run(pendulum::Scenario::AddedMass, 3, 2.0);
  const auto other_seed = run(pendulum::Scenario::AddedMass, 4, 2.0);
  CHECK(same_series(first, again));
  CHECK(!same_series(first, other_seed));
  pendulum::RunResult parallel_a, parallel_b;
  std::thread a([&] { parallel_a = run(pendulum::Scenario::AddedMass, 3, 2.0); });
  std::thread b([&] { parallel_b = run(pendulum::Scenario::Circle, 3, 2.0); });
  a.join();
  b.join();
  CHECK(same_series(parallel_a, first));
  CHECK(same_series(parallel_b, run(pendulum::Scenario::Circle, 3, 2.0)));
}

}  // namespace pendulum_closed_loop_harness_test
