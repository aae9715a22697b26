#pragma once
/// @file
/// The mpc module: condensed prediction (eq. 4–7), the condensed QP, limits, and the three
/// controllers of the paper: LinearMpc (eq. 6–7), OffsetFreeMpc (eq. 13–15) and AdaptiveMpc
/// (eq. 8–10).

#include <ampc/mpc/adaptive_mpc.hpp>
#include <ampc/mpc/adaptive_offset_free_mpc.hpp>
#include <ampc/mpc/closed_loop_analysis.hpp>
#include <ampc/mpc/condensing.hpp>
#include <ampc/mpc/constraints.hpp>
#include <ampc/mpc/linear_mpc.hpp>
#include <ampc/mpc/model_validity.hpp>
#include <ampc/mpc/mpc_result.hpp>
#include <ampc/mpc/offset_free_mpc.hpp>
#include <ampc/mpc/prediction.hpp>
#include <ampc/mpc/tuning.hpp>
