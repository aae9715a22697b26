// The three outer-loop controllers of the demo: names, setup, the estimator wiring against
// the library's filters run by hand, allocation-free cycles, and thread-safe runs.
#include <pendulum/controllers.hpp>

#include <allocation_counter.hpp>
#include <ampc_test_support.hpp>

#include <memory>
#include <thread>

namespace pendulum_controllers_test {

namespace {

using pendulum::ControllerKind;

// The discrete prediction model of eq. 4–5 for the nominal parameters.
ampc::DiscreteStateSpace<4, 2, 2> nominal_model() {
  const auto model = pendulum::make_prediction_model(pendulum::Parameters{});
  REQUIRE(model);
  return model.value.discrete;
}

// A reference preview of a constant set-point r (P samples).
pendulum::ReferencePreview constant_preview(const pendulum::Vector2& r) {
  pendulum::ReferencePreview preview;
  for (int i = 0; i < pendulum::prediction_horizon; ++i) preview.segment<2>(2 * i) = r;
  return preview;
}

// Feeds a controller a measurement sequence and returns its decisions' inputs.
template <typename Controller>
std::vector<pendulum::Vector2> drive(Controller& controller, const pendulum::ReferencePreview& pv,
                                     int steps) {
  std::vector<pendulum::Vector2> inputs;
  pendulum::ControlDecision decision;
  for (int k = 0; k < steps; ++k) {
    // An arbitrary but deterministic measurement: a slow sphere swing of a few centimetres.
    const pendulum::Vector2 y(0.03 * std::sin(0.05 * k), -0.02 * std::cos(0.07 * k));
    controller.step(y, pv, decision);
    inputs.push_back(decision.u);
  }
  return inputs;
}

}  // namespace

TEST_CASE("controllers: names round-trip, unknown names are rejected") {
  for (const ControllerKind kind : pendulum::all_controllers) {
    const auto parsed = pendulum::parse_controller(pendulum::to_string(kind));
    REQUIRE(parsed);
    CHECK(*parsed == kind);
  }
  CHECK(std::string(pendulum::to_string(ControllerKind::DisturbanceRejection)) == "dr");
  CHECK_FALSE(pendulum::parse_controller("MPC"));
  CHECK_FALSE(pendulum::parse_controller(""));
  CHECK_FALSE(pendulum::parse_controller("all"));
}

TEST_CASE("controllers: the paper's tuning and the documented limits") {
  const pendulum::MpcTuning tuning = pendulum::paper_tuning();
  CHECK(tuning.Q == 10 * ampc::Matrix<2, 2>::Identity());
  CHECK(tuning.R == 80 * ampc::Matrix<2, 2>::Identity());
  CHECK(tuning.input_limits.is_valid());
  CHECK(tuning.input_limits.u_max(0) == pendulum::cart_travel_limit);
  CHECK(tuning.input_limits.du_max(1) == pendulum::cart_move_limit);
  CHECK(pendulum::prediction_horizon == 70);
  CHECK(pendulum::control_horizon == 10);
}

TEST_CASE("controllers: the mpc controller is the library's KalmanFilter + LinearMpc") {
  const auto model = nominal_model();
  const pendulum::ControllerSettings settings;
  const auto controller = std::make_unique<pendulum::NominalController>(model, settings);
  REQUIRE(controller->ok());

  // The same cycle written out with the library's objects.
  ampc::KalmanFilter<4, 2, 2> filter;
  const pendulum::EstimatorTuning& t = settings.estimator;
  const ampc::Matrix<4, 4> q =
      ampc::Vector<4>(t.position_variance, t.position_variance, t.rate_variance, t.rate_variance)
          .asDiagonal();
  REQUIRE(filter.configure(model, q, t.measurement_variance * ampc::Matrix<2, 2>::Identity()) ==
          ampc::EstimationStatus::Success);
  REQUIRE(filter.reset(ampc::Vector<4>::Zero(), 10 * q + 1e-8 * ampc::Matrix<4, 4>::Identity()) ==
          ampc::EstimationStatus::Success);
  const auto mpc = std::make_unique<pendulum::NominalMpc>();
  REQUIRE(mpc->configure(model, settings.mpc) == ampc::MpcStatus::Success);

  const auto preview = constant_preview({0.1, -0.05});
  const auto inputs = drive(*controller, preview, 50);
  pendulum::Vector2 u = pendulum::Vector2::Zero();
  for (int k = 0; k < 50; ++k) {
    const pendulum::Vector2 y(0.03 * std::sin(0.05 * k), -0.02 * std::cos(0.07 * k));
    REQUIRE(filter.step(y, u) == ampc::EstimationStatus::Success);
    const auto& result = mpc->step(filter.state(), preview, u);
    REQUIRE(result.status == ampc::MpcStatus::Success);
    u = result.u;
    CHECK((inputs[static_cast<std::size_t>(k)] - u).norm() == doctest::Approx(0).epsilon(1e-12));
  }
  // The limits hold along the way.
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const pendulum::Vector2 previous = k == 0 ? pendulum::Vector2::Zero() : inputs[k - 1];
    CHECK((inputs[k] - previous).cwiseAbs().maxCoeff() <= pendulum::cart_move_limit + 1e-12);
    CHECK(inputs[k].cwiseAbs().maxCoeff() <= pendulum::cart_travel_limit + 1e-12);
  }
}

TEST_CASE("controllers: adaptive reports θ̂, dr reports d̂, and the cycles allocate nothing") {
  const auto model = nominal_model();
  pendulum::ControllerSettings settings;
  settings.estimator.constrain_parameters = true;  // checked below: θ̂ stays in the set
  const auto adaptive = std::make_unique<pendulum::AdaptiveController>(model, settings);
  const auto dr = std::make_unique<pendulum::DisturbanceRejectionController>(model, settings);
  const auto nominal = std::make_unique<pendulum::NominalController>(model, settings);
  const auto joint =
      std::make_unique<pendulum::AdaptiveDisturbanceRejectionController>(model, settings);
  REQUIRE(joint->ok());
  REQUIRE(adaptive->ok());
  REQUIRE(dr->ok());
  REQUIRE(nominal->ok());
  const auto preview = constant_preview({0.05, 0.05});
  pendulum::ControlDecision a, d, n, j;
  const pendulum::Vector2 y(0.01, -0.02);
  adaptive->step(y, preview, a);  // warm up
  joint->step(y, preview, j);
  const ampc::test::AllocationScope allocations;
  for (int k = 0; k < 20; ++k) {
    adaptive->step(y, preview, a);
    dr->step(y, preview, d);
    nominal->step(y, preview, n);
    joint->step(y, preview, j);
  }
  CHECK(allocations.count() == 0);
  // adaptive-dr estimates both; both θ̂ stay in the constraint set (the projection's invariant).
  CHECK(j.has_parameters);
  CHECK(j.has_disturbance);
  const auto constraints = pendulum::parameter_constraints(
      ampc::make_acceleration_parameter_model(model), settings.estimator);
  CHECK(constraints.contains(a.parameters, 1e-9));
  CHECK(constraints.contains(j.parameters, 1e-9));
  CHECK(a.estimator_ok());
  CHECK(j.estimator_ok());
  CHECK(a.has_parameters);
  CHECK_FALSE(a.has_disturbance);
  CHECK(a.parameters.allFinite());
  CHECK(a.parameters.norm() > 0);  // the measurements do not fit the nominal model
  CHECK(d.has_disturbance);
  CHECK_FALSE(d.has_parameters);
  CHECK(d.disturbance.norm() > 0);
  CHECK_FALSE(n.has_parameters);
  CHECK_FALSE(n.has_disturbance);
  for (const auto* decision : {&a, &d, &n, &j}) {
    CHECK(decision->solved());
    CHECK(decision->mpc_status == ampc::MpcStatus::Success);
    CHECK(decision->qp_status == ampc::QpStatus::Success);
    CHECK(decision->estimator_status == ampc::EstimationStatus::Success);
    CHECK(decision->u.allFinite());
  }
}

TEST_CASE("controllers: runs are reproducible and independent runs may execute in parallel") {
  pendulum::RunConfig config;
  config.scenario = pendulum::Scenario::AddedMass;
  config.settings.duration = 1.0;
  const auto sequential = pendulum::run_closed_loop(config, ControllerKind::Adaptive);
  REQUIRE(sequential.summary.plant_status == ampc::sim::SimStatus::Success);
  REQUIRE(sequential.samples.size() == 100);
  pendulum::RunResult parallel_a, parallel_b;
  std::thread first(
      [&] { parallel_a = pendulum::run_closed_loop(config, ControllerKind::Adaptive); });
  std::thread second(
      [&] { parallel_b = pendulum::run_closed_loop(config, ControllerKind::Adaptive); });
  first.join();
  second.join();
  for (const auto* other : {&parallel_a, &parallel_b}) {
    REQUIRE(other->samples.size() == sequential.samples.size());
    bool same = true;
    for (std::size_t i = 0; i < sequential.samples.size(); ++i) {
      same = same && other->samples[i].q == sequential.samples[i].q &&
             other->samples[i].u == sequential.samples[i].u;
    }
    CHECK(same);
  }
}

TEST_CASE("controllers: a model the MPC rejects makes run_closed_loop fail cleanly") {
  pendulum::ControllerSettings settings;
  settings.mpc.R(0, 0) = -1;  // not positive definite
  pendulum::RunConfig config;
  config.settings.duration = 0.1;
  for (const ControllerKind kind : pendulum::all_controllers) {
    const auto result = pendulum::run_closed_loop(config, kind, settings);
    CHECK(result.summary.plant_status == ampc::sim::SimStatus::InvalidOptions);
    CHECK(result.samples.empty());
  }
}

}  // namespace pendulum_controllers_test
