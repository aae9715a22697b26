#pragma once
/// @file
/// Umbrella header: every module of ampc that needs only Eigen.
/// The Boost.Odeint simulation layer is separate: include <ampc/sim/sim.hpp> (target ampc::sim).

#include <ampc/control/control.hpp>
#include <ampc/core/core.hpp>
#include <ampc/estimation/estimation.hpp>
#include <ampc/fuzzy/fuzzy.hpp>
#include <ampc/monitor/monitor.hpp>
#include <ampc/mpc/mpc.hpp>
#include <ampc/qp/qp.hpp>

/// @namespace ampc
/// The library: models and discretization (core), the QP solver, the MPC controllers, the
/// estimators, PD/PID control and cycle monitoring. Submodules with their own namespace:
/// ampc::fuzzy (uncertainty analysis) and ampc::sim (simulation).
