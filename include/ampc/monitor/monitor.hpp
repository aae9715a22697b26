#pragma once
/// @file
/// The monitor module: run-time statistics for users' control loops.

#include <ampc/monitor/cycle_monitor.hpp>
#include <ampc/monitor/running_statistics.hpp>
