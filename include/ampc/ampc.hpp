#pragma once
/// @file
/// Umbrella header of the control library: every module that a control program needs, with
/// Eigen only (no threads). Separate: the offline fuzzy analysis, <ampc/fuzzy/fuzzy.hpp>
/// (target ampc::fuzzy, threads), and the Boost.Odeint simulation layer, <ampc/sim/sim.hpp>
/// (target ampc::sim).

#include <ampc/control/control.hpp>
#include <ampc/core/core.hpp>
#include <ampc/estimation/estimation.hpp>
#include <ampc/monitor/monitor.hpp>
#include <ampc/mpc/mpc.hpp>
#include <ampc/qp/qp.hpp>

/// @namespace ampc
/// The library: models and discretization (core), the QP solver, the MPC controllers, the
/// estimators, PD/PID control and cycle monitoring. Submodules with their own namespace:
/// ampc::fuzzy (uncertainty analysis) and ampc::sim (simulation).
