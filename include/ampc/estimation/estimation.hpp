#pragma once
/// @file
/// The estimation module: Kalman filter (time-varying and steady-state), disturbance-augmented
/// model, unscented transform and UKF, parameter-augmented model (the paper's eq. 8–17).

#include <ampc/estimation/covariance.hpp>
#include <ampc/estimation/disturbance_model.hpp>
#include <ampc/estimation/estimate_projection.hpp>
#include <ampc/estimation/estimation_status.hpp>
#include <ampc/estimation/kalman_filter.hpp>
#include <ampc/estimation/kalman_filter_base.hpp>
#include <ampc/estimation/parameter_augmented_model.hpp>
#include <ampc/estimation/parameter_constraints.hpp>
#include <ampc/estimation/riccati.hpp>
#include <ampc/estimation/unscented_kalman_filter.hpp>
#include <ampc/estimation/unscented_transform.hpp>
