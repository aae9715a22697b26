#pragma once
/// @file
/// The fuzzy module: fuzzy numbers, the transformation method and its influence measures
/// (offline uncertainty analysis, paper section "Fuzzy-Arithmetical Uncertainty Analysis").

#include <ampc/fuzzy/checkpoint.hpp>
#include <ampc/fuzzy/executor.hpp>
#include <ampc/fuzzy/fuzzy_model.hpp>
#include <ampc/fuzzy/fuzzy_number.hpp>
#include <ampc/fuzzy/fuzzy_parameter.hpp>
#include <ampc/fuzzy/influence_measures.hpp>
#include <ampc/fuzzy/interval.hpp>
#include <ampc/fuzzy/status.hpp>
#include <ampc/fuzzy/transformation_method.hpp>
#include <ampc/fuzzy/transformation_samples.hpp>
#include <ampc/fuzzy/triangular_fuzzy_number.hpp>

/// @namespace ampc::fuzzy
/// Fuzzy arithmetic: fuzzy numbers (triangular ones, eq. 18), Hanss' transformation method and
/// its influence measures.
