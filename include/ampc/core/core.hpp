#pragma once
/// @file
/// The core module: types, state-space models, discretization, linearization, realization.

#include <ampc/core/discretize.hpp>
#include <ampc/core/linearize.hpp>
#include <ampc/core/matrix_checks.hpp>
#include <ampc/core/model_status.hpp>
#include <ampc/core/realization.hpp>
#include <ampc/core/stability.hpp>
#include <ampc/core/state_space.hpp>
#include <ampc/core/types.hpp>
