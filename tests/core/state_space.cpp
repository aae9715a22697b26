#include <ampc/core/state_space.hpp>

#include <ampc_test_support.hpp>

#include <limits>
#include <type_traits>

namespace core_state_space_test {

// Whether a model takes a sample time after D, and which evolution it offers.
template <typename Model>
constexpr bool takes_sample_time = requires(typename Model::StateMatrix a,
                                            typename Model::InputMatrix b,
                                            typename Model::OutputMatrix c,
                                            typename Model::FeedthroughMatrix d) {
  Model{a, b, c, d, 0.5};
};
template <typename Model>
constexpr bool has_next_state = requires(const Model& m, typename Model::StateVector x,
                                         typename Model::InputVector u) {
  m.next_state(x, u);
};
template <typename Model>
constexpr bool has_derivative = requires(const Model& m, typename Model::StateVector x,
                                         typename Model::InputVector u) {
  m.derivative(x, u);
};

// The models are flat aggregates: initialized in the order A, B, C, D (then dt), also with
// designated initializers, with the defaults A = 0 (continuous) and A = I (discrete).
TEST_CASE("state-space models: aggregate initialization and defaults") {
  ampc::Matrix<2, 2> A;
  A << 0.0, 1.0, -2.0, -0.5;
  const ampc::Matrix<2, 1> B(0.0, 1.0);
  const ampc::Matrix<1, 2> C(1.0, 0.0);
  const ampc::Matrix<1, 1> D = ampc::Matrix<1, 1>::Constant(0.25);

  const ampc::StateSpace<2, 1, 1> continuous{A, B, C, D};
  CHECK(continuous.A == A);
  CHECK(continuous.B == B);
  CHECK(continuous.C == C);
  CHECK(continuous.D == D);
  const ampc::DiscreteStateSpace<2, 1, 1> discrete{A, B, C, D, 0.01};
  CHECK(discrete.A == A);
  CHECK(discrete.D == D);
  CHECK(discrete.dt == 0.01);

  const ampc::DiscreteStateSpace<2, 1, 1> designated{.A = A, .B = B, .C = C, .dt = 0.5};
  CHECK(designated.B == B);
  CHECK(designated.D.isZero(0));
  CHECK(designated.dt == 0.5);

  const ampc::StateSpace<2, 1, 1> zero;
  const ampc::DiscreteStateSpace<2, 1, 1> held;
  CHECK(zero.A.isZero(0));
  CHECK(held.A.isIdentity(0));
  CHECK(held.dt == 1.0);

  const ampc::Vector<2> x(1.0, 2.0);
  const ampc::Vector<1> u(4.0);
  CHECK(continuous.derivative(x, u) == A * x + B * u);
  CHECK(discrete.next_state(x, u) == A * x + B * u);
  CHECK(discrete.output(x, u) == C * x + D * u);
  CHECK(continuous.is_finite());
  CHECK(discrete.is_in_numeric_domain());
  CHECK(continuous.is_in_numeric_domain());
  static_assert(ampc::StateSpace<3, 2, 1>::num_inputs == 2);
  static_assert(std::is_same_v<ampc::DiscreteStateSpace<3, 2, 1, float>::StateVector,
                               ampc::Vector<3, float>>);
}

// Both are one template, LtiModel; the continuous one has no sample time (not even storage)
// and no next_state, the discrete one no derivative.
TEST_CASE("state-space models: what each time domain offers") {
  using Continuous = ampc::StateSpace<2, 1, 1>;
  using Discrete = ampc::DiscreteStateSpace<2, 1, 1>;
  static_assert(!takes_sample_time<Continuous> && takes_sample_time<Discrete>);
  static_assert(has_derivative<Continuous> && !has_next_state<Continuous>);
  static_assert(has_next_state<Discrete> && !has_derivative<Discrete>);
  static_assert(Continuous::time_domain == ampc::TimeDomain::Continuous &&
                !Continuous::is_discrete);
  static_assert(Discrete::time_domain == ampc::TimeDomain::Discrete && Discrete::is_discrete);
  // 1×1 double matrices are not over-aligned, so a byte for dt would show as padding.
  static_assert(sizeof(ampc::StateSpace<1, 1, 1>) == 4 * sizeof(double));

  Discrete model;
  CHECK(model.is_finite());
  model.dt = 0.0;  // a discrete model needs dt > 0
  CHECK_FALSE(model.is_finite());
  model.dt = std::numeric_limits<double>::denorm_min();  // positive, outside the domain
  CHECK(model.is_finite());
  CHECK_FALSE(model.is_in_numeric_domain());
  Continuous continuous;
  continuous.B(0, 0) = std::numeric_limits<double>::infinity();
  CHECK_FALSE(continuous.is_finite());
}

}  // namespace core_state_space_test
