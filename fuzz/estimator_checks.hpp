#pragma once
// Contract of one estimator call, shared by the Kalman filter and UKF fuzz targets: the status
// is named; a failed call leaves x̂ and P bit-for-bit as they were; a successful one leaves them
// finite with P exactly symmetric (the filters symmetrize) and positive semidefinite to
// round-off; nothing allocates; an unconfigured filter refuses, and so does a configured one
// given a finite input or measurement outside the numeric domain; NIS is never NaN.

#include <ampc/estimation/estimation_status.hpp>

#include <fuzz_support.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>

namespace ampc::fuzz {

/// Smallest eigenvalue of P relative to its largest magnitude may not fall below −this: a few
/// hundred ulps per dimension covers the round-off of A P Aᵀ, the Joseph form and P − K S Kᵀ.
inline constexpr double psd_tolerance = 1e-9;

/// Runs @p call on @p filter and checks the contract. @p on_failure is the estimate a failed
/// call must leave: the filter as it was before (predict, update), or after its prediction
/// (step, whose rejected update keeps the prediction).
template <typename Filter, typename Call>
EstimationStatus checked_call(Filter& filter, const Filter& on_failure, Call&& call) {
  AllocationScope allocations;
  const EstimationStatus status = call(filter);
  require(allocations.count() == 0, "estimator cycle call allocates nothing");
  require(is_named(to_string(status)), "status is a named value");
  if (!succeeded(status)) {
    // The estimate was finite before (reset and successful calls guarantee it), so == is exact.
    require(filter.state() == on_failure.state() && filter.covariance() == on_failure.covariance(),
            "a rejected call leaves the estimate unchanged");
    return status;
  }
  const auto& x = filter.state();
  const auto& p = filter.covariance();
  require(x.allFinite() && p.allFinite(), "estimate finite after success");
  require(p == p.transpose(), "covariance symmetric");
  using Covariance = std::decay_t<decltype(p)>;
  const Eigen::SelfAdjointEigenSolver<Covariance> eig(p, Eigen::EigenvaluesOnly);
  require(eig.info() == Eigen::Success, "eigenvalues of P computable");
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
    std::cerr << "status " << to_string(status) << "\nP =\n"
              << p.format(Eigen::IOFormat(Eigen::FullPrecision)) << "\neigenvalues "
              << eig.eigenvalues().transpose() << "\n";
  }
  require(eig.eigenvalues().minCoeff() >= -psd_tolerance * largest,
          "covariance positive semidefinite");
  return status;
}

/// One cycle call, predict (@p op 0), update (1) or step (2) with @p u and @p y, checked by
/// checked_call and against the domain: an unconfigured filter answers NotConfigured; a finite
/// u or y outside the numeric domain gives InvalidInput.
template <typename Filter>
EstimationStatus checked_cycle_call(Filter& filter, unsigned op,
                                    const typename Filter::InputVector& u,
                                    const typename Filter::OutputVector& y) {
  Filter on_failure = filter;
  // A failed step keeps a successful prediction, unless y is outside the domain (rejected
  // before the prediction).
  const bool y_outside = outside_domain(y);
  if (op == 2 && !(filter.is_configured() && y_outside)) (void)on_failure.predict(u);
  const EstimationStatus status = checked_call(filter, on_failure, [&](Filter& f) {
    if (op == 0) return f.predict(u);
    if (op == 1) return f.update(y, u);
    return f.step(y, u);
  });
  if (!filter.is_configured()) {
    require(status == EstimationStatus::NotConfigured, "unconfigured filter refuses");
  } else if ((op == 2 && y_outside) || (u.allFinite() && (op == 0 || y.allFinite()) &&
                                        (outside_domain(u) || (op != 0 && y_outside)))) {
    require(status == EstimationStatus::InvalidInput, "a call outside the domain");
  }
  return status;
}

/// After a successful update: NIS may overflow to +Inf for an absurd measurement that the state
/// still absorbs finitely (reported, see docs/robustness.md); it is never NaN or negative.
template <typename Filter>
void check_nis(const Filter& filter) {
  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) std::fprintf(stderr, "NIS %g\n", filter.nis());
  require(!std::isnan(filter.nis()) && filter.nis() >= 0, "NIS not NaN, non-negative");
}

}  // namespace ampc::fuzz
