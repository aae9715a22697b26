#pragma once
/// @file
/// The simulation module (target `ampc::sim`, needs Boost.Odeint): a zero-order-hold sampled
/// plant around an ODE right-hand side, the paper's test signals, and running statistics.

#include <ampc/sim/signals.hpp>
#include <ampc/sim/sim_status.hpp>
#include <ampc/sim/zoh_plant.hpp>

/// @namespace ampc::sim
/// Simulation: a zero-order-hold sampled plant integrated with Boost.Odeint, the paper's test
/// signals (e.g. the force pulse, eq. 19) and running statistics.
