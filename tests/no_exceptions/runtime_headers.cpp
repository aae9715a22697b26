// Compiled with -fno-exceptions: every real-time header must build without exception support.
// Explicit instantiations make every member of the class templates compile (once each, double:
// the float instances are compiled by the unit tests).
#include <ampc/ampc.hpp>
#include <ampc/estimation/estimation.hpp>
#include <ampc/mpc/mpc.hpp>
#include <ampc/qp/qp.hpp>
#include <ampc/sim/sim.hpp>

template struct ampc::LtiModel<4, 2, 2, double, ampc::TimeDomain::Continuous>;  // StateSpace
template struct ampc::LtiModel<4, 2, 2, double, ampc::TimeDomain::Discrete>;  // DiscreteStateSpace
template class ampc::CycleMonitor<100>;

// QP: the solver with and without general rows.
template struct ampc::QpProblem<4, 3>;
template class ampc::ActiveSetSolver<4, 3>;
template class ampc::ActiveSetSolver<3, 0>;

// Estimation: linear Kalman filter, sigma points, and a UKF with plain function objects.
template class ampc::KalmanFilter<4, 2, 2>;
template class ampc::SigmaPoints<3>;

namespace {
struct NoExceptProcess {
  ampc::Vector<3> operator()(const ampc::Vector<3>& x, const ampc::Vector<1>& u) const noexcept {
    return ampc::Vector<3>(x(0) + 0.01 * x(1), x(1) + 0.01 * u(0), x(2));
  }
};
struct NoExceptMeasurement {
  ampc::Vector<2> operator()(const ampc::Vector<3>& x, const ampc::Vector<1>&) const noexcept {
    return x.head<2>();
  }
};
}  // namespace
template class ampc::UnscentedKalmanFilter<3, 1, 2, NoExceptProcess, NoExceptMeasurement>;

// MPC: the controllers at small sizes (the linear one with soft output limits).
template class ampc::LinearMpc<4, 2, 2, 10, 3, double, 5>;
template class ampc::OffsetFreeMpc<4, 2, 2, 2, 10, 3>;
template class ampc::AdaptiveMpc<4, 2, 2, 10, 3>;
template class ampc::AdaptiveOffsetFreeMpc<4, 2, 2, 2, 10, 3>;

// Simulation: the plant wrapper on Boost.Odeint's controlled stepper (a damped oscillator).
namespace {
struct NoExceptOscillator {
  ampc::Vector<2> operator()(const ampc::Vector<2>& x, const ampc::Vector<1>& u,
                             double /*t*/) const noexcept {
    return ampc::Vector<2>(x(1), u(0) - x(0) - 0.1 * x(1));
  }
};
}  // namespace
template class ampc::sim::ZohPlant<2, 1, NoExceptOscillator>;
