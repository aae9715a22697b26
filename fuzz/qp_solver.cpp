// Fuzz target: ActiveSetSolver on byte-built problems of two fixed sizes,
//   small  Nv = 4,  Nc = 3   every entry from the bytes, with degenerate structures forced
//                            on demand (duplicated, dependent and zero rows, zero-width,
//                            crossed, one-sided and infinite bounds);
//   large  Nv = 20, Nc = 20  a condensed Δu-MPC of two pendulum-like oscillators (M = 10 moves
//                            per axis, P = 30 outputs), weights, limits and errors from bytes.
// Each problem is solved by a solver that lives across inputs (so the warm start comes from an
// unrelated previous problem: a stale working set), re-solved with a perturbed gradient via
// resolve(), and compared with a cold solver.
// Contract: the status is a named enum value; x, multipliers, objective and max_violation are
// finite for every status; data with NaN gives NonFiniteInput; finite data outside the numeric
// domain gives InvalidInput (fuzz_input.hpp keeps such data to the hostile 1 input in 8); the
// failures without a point (NotConfigured, NonFiniteInput, InvalidInput, NonConvex, NumericalIssue)
// return x = 0; Success means bounds and rows hold to the solver's tolerance, small relative KKT
// residuals when H is reasonably conditioned, the reported objective, and the same x as a cold
// solve (the optimum of a strictly convex QP is unique); solve() and resolve() allocate nothing.
#include <ampc/qp/qp.hpp>

#include <fuzz_input.hpp>
#include <fuzz_support.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>

namespace {

using ampc::fuzz::FuzzInput;
using ampc::fuzz::require;

constexpr double inf = std::numeric_limits<double>::infinity();

/// One bound pair [lo, hi] of a kind chosen by the bytes.
void make_bounds(FuzzInput& in, double& lo, double& hi) {
  const double centre = in.value(), width = std::abs(in.number(5.0));
  switch (in.choice(8)) {
    case 0:
      lo = -inf, hi = inf;
      break;
    case 1:
      lo = centre, hi = inf;
      break;
    case 2:
      lo = -inf, hi = centre;
      break;
    case 3:
      lo = hi = centre;  // zero width: an equality
      break;
    case 4:
      lo = centre + width + 1.0, hi = centre - width;  // crossed
      break;
    case 5:
      lo = in.value(), hi = in.value();  // anything, including NaN and wrong-sign infinities
      break;
    default:
      lo = centre - width, hi = centre + width;
      break;
  }
}

template <int Nv, int Nc>
bool has_nan(const ampc::QpProblem<Nv, Nc>& p) {
  const auto nan_in = [](const auto& m) { return m.array().isNaN().any(); };
  return nan_in(p.H) || nan_in(p.g) || nan_in(p.A) || nan_in(p.lb) || nan_in(p.ub) ||
         nan_in(p.lbA) || nan_in(p.ubA);
}

/// Condition number of the symmetric part of H (+∞ when it is not positive definite).
template <int Nv>
double condition(const ampc::Matrix<Nv, Nv>& H) {
  if (!H.allFinite()) return inf;
  const ampc::Matrix<Nv, Nv> s = 0.5 * (H + H.transpose());
  const Eigen::SelfAdjointEigenSolver<ampc::Matrix<Nv, Nv>> eig(s, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues()(0) > 0)) return inf;
  return eig.eigenvalues()(Nv - 1) / eig.eigenvalues()(0);
}

/// cond(H), computed on first use: an eigendecomposition that only results with Success need,
/// and the largest cost of the target (the in-domain inputs mostly reach a solution).
template <int Nv>
class LazyCondition {
 public:
  explicit LazyCondition(const ampc::Matrix<Nv, Nv>& H) : H_(H) {}
  double operator()() {
    if (value_ < 0) value_ = condition<Nv>(H_);
    return value_;
  }

 private:
  ampc::Matrix<Nv, Nv> H_;
  double value_ = -1.0;
};

/// λ_min of the symmetric part of @p H (−∞ when it cannot be computed).
template <int Nv>
double smallest_eigenvalue(const ampc::Matrix<Nv, Nv>& H) {
  if (!H.allFinite()) return -inf;
  const ampc::Matrix<Nv, Nv> s = 0.5 * (H + H.transpose());
  const Eigen::SelfAdjointEigenSolver<ampc::Matrix<Nv, Nv>> eig(s, Eigen::EigenvaluesOnly);
  return eig.info() == Eigen::Success ? eig.eigenvalues()(0) : -inf;
}

template <typename V>
double inf_norm(const V& v) {
  return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff();
}

/// The contract of one result for the problem it was computed from; @p hessian_read: the call
/// was a solve() (resolve() ignores p.H).
template <int Nv, int Nc>
void check_result(const ampc::QpProblem<Nv, Nc>& p, const ampc::QpResult<Nv, Nc>& r,
                  const ampc::QpSettings<double>& settings, LazyCondition<Nv>& condition_of_H,
                  bool hessian_read) {
  using ampc::QpStatus;
  if (std::getenv("AMPC_FUZZ_VERBOSE") != nullptr) {
    const Eigen::IOFormat row(Eigen::FullPrecision, 0, ", ", ";\n", "", "", "[", "]");
    std::fprintf(stderr, "status %s iterations %d\n", ampc::to_string(r.status), r.iterations);
    std::cerr << "H =\n"
              << p.H.format(row) << "\ng = " << p.g.transpose().format(row) << "\nA =\n"
              << p.A.format(row) << "\nlbA = " << p.lbA.transpose().format(row)
              << "\nubA = " << p.ubA.transpose().format(row)
              << "\nlb = " << p.lb.transpose().format(row)
              << "\nub = " << p.ub.transpose().format(row)
              << "\nx = " << r.x.transpose().format(row) << "\n";
  }
  require(ampc::fuzz::is_named(ampc::to_string(r.status)), "status is a named value");
  require(
      r.x.allFinite() && r.bound_multipliers.allFinite() && r.constraint_multipliers.allFinite(),
      "x and multipliers finite");
  require(std::isfinite(r.objective) && std::isfinite(r.max_violation),
          "objective and max_violation finite");
  require(r.iterations >= 0 && r.iterations <= settings.max_iterations, "iterations bounded");
  // H is validated first (solve() factorizes it before looking at the rest), so NaN elsewhere
  // may also be reported as NonConvex, or as InvalidInput when a bound has the wrong-sign
  // infinity (bounds are checked before g and A); a resolve() without a Hessian reads nothing
  // (NotConfigured, which was InvalidInput before the statuses were split).
  if (p.H.array().isNaN().any()) {
    require(r.status == QpStatus::NonFiniteInput || r.status == QpStatus::NotConfigured ||
                r.status == QpStatus::InvalidInput,
            "NaN H: non-finite input (or data outside the domain)");
  }
  if (has_nan(p)) {
    require(r.status == QpStatus::NonFiniteInput || r.status == QpStatus::InvalidInput ||
                r.status == QpStatus::NonConvex || r.status == QpStatus::NotConfigured,
            "NaN data is rejected");
  }
  // The numeric domain. A finite H outside it is InvalidInput before anything else; g, A and
  // the bounds once the dual iteration needs them: the paths that answer before (the
  // unconstrained fast path, crossed bounds, an overflow of x0, A x0 or the objective, a
  // rejected or missing Hessian) may answer without looking.
  if (hessian_read && ampc::fuzz::outside_domain(p.H)) {
    require(r.status == QpStatus::InvalidInput, "H outside the numeric domain is InvalidInput");
  } else if (ampc::fuzz::any_outside_domain(p.g, p.A, p.lb, p.ub, p.lbA, p.ubA)) {
    const bool answered_before =
        r.active_constraints == 0 && r.iterations == 0 &&
        (r.status == QpStatus::Success || r.status == QpStatus::Infeasible);
    require(r.status == QpStatus::InvalidInput || answered_before ||
                r.status == QpStatus::NumericalIssue || r.status == QpStatus::NonFiniteInput ||
                r.status == QpStatus::NonConvex || r.status == QpStatus::NotConfigured,
            "data outside the numeric domain is InvalidInput once the iteration needs them");
  }
  if (r.status == QpStatus::NotConfigured || r.status == QpStatus::NonFiniteInput ||
      r.status == QpStatus::InvalidInput || r.status == QpStatus::NonConvex ||
      r.status == QpStatus::NumericalIssue) {
    require(r.x.isZero(0) && r.objective == 0.0, "failure without a point returns x = 0");
    return;
  }
  if (r.status != QpStatus::Success) return;

  // Primal feasibility: the solver's own test (tolerance·(1 + |b|)) plus the round-off of
  // evaluating a·x in floating point.
  const double tol = settings.primal_tolerance;
  const double eps = std::numeric_limits<double>::epsilon();
  // Every entry of a computed x carries an error of order ε‖x‖∞, which a row turns into a
  // residual of up to ‖a‖₁·ε‖x‖∞ (large when a huge coefficient meets a tiny entry of x). The
  // solver's guarantee for the sides it holds active is 4·Nv·ε·‖a‖₁‖x‖∞ (docs/qp.md); a bound
  // is a side with ‖a‖₁ = 1 (an active bound of 5 next to a fixed variable of 4.8e119 may
  // read −2.7e104).
  const double x_scale = inf_norm(r.x);
  for (int i = 0; i < Nv; ++i) {
    const double slack = 4 * Nv * eps * x_scale;
    require(r.x(i) >= p.lb(i) - tol * (1 + std::abs(p.lb(i))) - slack, "x >= lb");
    require(r.x(i) <= p.ub(i) + tol * (1 + std::abs(p.ub(i))) + slack, "x <= ub");
  }
  const ampc::Vector<Nc> ax = p.A * r.x;
  const ampc::Vector<Nc> ax_abs = p.A.cwiseAbs() * r.x.cwiseAbs();
  for (int i = 0; i < Nc; ++i) {
    // An infinite side is no constraint. Its aᵀx may still evaluate to NaN here: a row of
    // 2.1e291 and 2.7e276 at x ≈ ±1e141 gives −∞ + ∞ (regression_free_row_nan_product).
    const double slack = 4 * Nv * eps * p.A.row(i).template lpNorm<1>() * x_scale;
    if (p.lbA(i) > -inf) {
      require(ax(i) >= p.lbA(i) - tol * (1 + std::abs(p.lbA(i))) - slack, "A x >= lbA");
    }
    if (p.ubA(i) < inf) {
      require(ax(i) <= p.ubA(i) + tol * (1 + std::abs(p.ubA(i))) + slack, "A x <= ubA");
    }
  }
  // The objective of a computed x is known to the round-off of x itself: x solves H + δH with
  // |δH_ij| ≲ Nv ε √(H_ii H_jj) (the Cholesky factor's entries are bounded by √H_ii), so ½xᵀHx
  // is uncertain by about Nv² ε (Σ √H_ii |x_i|)², which |xᵀHx| underestimates when x lies near
  // H's soft directions (cond 1e13: regression_objective_soft_direction).
  // And the solver uses H's lower triangle when H is asymmetric within √ε·max|H| (documented),
  // so an objective of the full H differs by up to ½·max|H − Hᵀ|·‖x‖₁² (with an asymmetry of 6.4
  // beside entries of 4.7e9: regression_objective_asymmetric_hessian).
  const double objective = p.objective(r.x);
  const double soft = p.H.diagonal().cwiseAbs().cwiseSqrt().cwiseProduct(r.x.cwiseAbs()).sum();
  const double asymmetry = (p.H - p.H.transpose()).cwiseAbs().maxCoeff();
  const double x_sum = r.x.template lpNorm<1>();
  require(
      std::abs(objective - r.objective) <=
          1e-6 * (1 + std::abs(objective) + std::abs(p.g.dot(r.x)) + std::abs(r.x.dot(p.H * r.x))) +
              Nv * Nv * eps * soft * soft + 0.5 * asymmetry * x_sum * x_sum,
      "reported objective");

  // KKT residuals relative to the size of their terms; only meaningful when H is not close to
  // the solver's own positive-definiteness limit.
  const double cond = condition_of_H();
  if (cond > 1e8 || !std::isfinite(inf_norm(ax_abs)) || !std::isfinite(inf_norm(p.H * r.x))) {
    return;
  }
  const ampc::KktResiduals<double> k = ampc::kkt_residuals(p, r);
  const double lambda = std::max(inf_norm(r.bound_multipliers), inf_norm(r.constraint_multipliers));
  const double gradient_scale = 1 + inf_norm(p.g) + inf_norm(p.H * r.x) +
                                inf_norm(p.A.transpose() * r.constraint_multipliers) +
                                inf_norm(r.bound_multipliers);
  const double point_scale = 1 + inf_norm(r.x) + inf_norm(ax_abs);
  const double bound = 1e-6 * std::max(1.0, cond * 1e-2);
  require(k.stationarity <= bound * gradient_scale, "KKT stationarity");
  require(k.dual <= bound * (1 + lambda), "KKT dual feasibility");
  // An active side holds to the solver's certificate 4·Nv·ε·‖a‖₁‖x‖∞ (see the primal clauses),
  // so its multiplier times that is all complementarity can promise: with x₁ = 1.9e81 beside a
  // row of 2e81 on x₃, x₄ ≈ 1e65, the row's value is only known to 1e147, against an |A||x| of
  // 6e146 (regression_complementarity_certificate).
  double widest_row = 1.0;
  for (int i = 0; i < Nc; ++i) widest_row = std::max(widest_row, p.A.row(i).template lpNorm<1>());
  const double certificate = 4 * Nv * eps * widest_row * x_scale;
  require(k.complementarity <= (1 + lambda) * (bound * point_scale + certificate),
          "KKT complementarity");
}

/// The solvers of one problem size: `warm` keeps its working set from problem to problem within
/// an input, `cold` starts afresh for every reference solve.
template <int Nv, int Nc>
struct Solvers {
  ampc::ActiveSetSolver<Nv, Nc> warm;
  ampc::ActiveSetSolver<Nv, Nc> cold;
  /// The Hessian `warm` holds: a solve() refused for an H outside the numeric domain keeps the
  /// one of an earlier problem of the input, which its resolve() then uses.
  ampc::Matrix<Nv, Nv> warm_hessian = ampc::Matrix<Nv, Nv>::Identity();
};

/// One instance per size, replaced by fresh solvers at the start of every input: a finding
/// must replay from its input alone, not depend on the inputs the fuzzer ran before it.
template <int Nv, int Nc>
Solvers<Nv, Nc>& solvers() {
  static Solvers<Nv, Nc> instance;
  return instance;
}

/// Solves @p p warm (from the previous problem of this input), re-solves with a perturbed
/// gradient, compares both with a cold solver, and checks every result.
template <int Nv, int Nc>
void exercise(FuzzInput& in, ampc::QpProblem<Nv, Nc>& p) {
  auto& [warm, cold, warm_hessian] = solvers<Nv, Nc>();
  ampc::QpSettings<double> settings;
  if (in.choice(4) == 0) settings.max_iterations = 1 + static_cast<int>(in.choice(8));
  warm.set_settings(settings);
  cold.set_settings(ampc::QpSettings<double>{});
  if (in.choice(8) == 0) warm.reset();
  LazyCondition<Nv> cond(p.H);

  ampc::fuzz::AllocationScope allocations;
  const ampc::QpResult<Nv, Nc> first = warm.solve(p);
  require(allocations.count() == 0, "solve allocates nothing");
  check_result(p, first, settings, cond, /*hessian_read=*/true);
  if (!ampc::fuzz::outside_domain(p.H)) warm_hessian = p.H;  // factorized (or forgotten)

  cold.reset();
  const ampc::QpResult<Nv, Nc>& reference = cold.solve(p);
  check_result(p, reference, ampc::QpSettings<double>{}, cond, /*hessian_read=*/true);
  if (first.status == ampc::QpStatus::Success && reference.status == ampc::QpStatus::Success &&
      cond() <= 1e6) {
    const double scale = 1 + inf_norm(reference.x);
    // Two points meeting the KKT conditions to stationarity residuals r₁, r₂ lie within about
    // (r₁ + r₂) / λ_min(H) of each other, and no solver certifies more: with gradient entries
    // of 1e137 beside entries of 0.5 the round-off alone makes r ≈ 1e121, and the small
    // components of x are not determined at all.
    const double certified = (ampc::kkt_residuals(p, first).stationarity +
                              ampc::kkt_residuals(p, reference).stationarity) /
                             smallest_eigenvalue<Nv>(p.H);
    require(inf_norm(first.x - reference.x) <=
                1e-5 * scale * std::max(1.0, cond() * 1e-3) + 10 * certified,
            "warm and cold starts reach the same optimum");
  }

  // resolve(): the warm solver's H (p.H is ignored, so it is zeroed at times), perturbed
  // gradient and occasionally a bound, warm from the first solve.
  for (int i = 0; i < Nv; ++i) p.g(i) += in.number(0.5);
  if (in.choice(4) == 0) p.lb(static_cast<int>(in.choice(Nv))) = in.value();
  if (in.choice(2) == 0) p.H.setZero();
  allocations = ampc::fuzz::AllocationScope{};
  const ampc::QpResult<Nv, Nc>& second = warm.resolve(p);
  require(allocations.count() == 0, "resolve allocates nothing");
  if (!warm.has_hessian()) {
    require(second.status == ampc::QpStatus::NotConfigured, "resolve without a Hessian");
  }
  p.H = warm_hessian;  // the Hessian resolve() used
  LazyCondition<Nv> resolve_cond(p.H);
  check_result(p, second, settings, resolve_cond, /*hessian_read=*/false);
}

constexpr int small_variables = 4;
constexpr int small_rows = 3;

/// Small problem: every entry from the bytes, degenerate structures on demand.
void small_problem(FuzzInput& in) {
  constexpr int Nv = small_variables, Nc = small_rows;
  ampc::QpProblem<Nv, Nc> p;
  switch (in.choice(3)) {
    case 0: {  // M Mᵀ + δ I: positive definite (or nearly singular for tiny δ)
      ampc::Matrix<Nv, Nv> m;
      for (int i = 0; i < Nv * Nv; ++i) m(i) = in.number(3.0);
      p.H = m * m.transpose() + std::abs(in.number(1.0)) * ampc::Matrix<Nv, Nv>::Identity();
      break;
    }
    case 1:
      p.H.setZero();
      for (int i = 0; i < Nv; ++i) p.H(i, i) = in.value(100.0);
      break;
    default:  // raw entries: asymmetric, indefinite, special values
      for (int i = 0; i < Nv * Nv; ++i) p.H(i) = in.value();
      break;
  }
  if (in.choice(8) == 0) p.H(static_cast<int>(in.choice(Nv * Nv))) = in.value();
  for (int i = 0; i < Nv; ++i) p.g(i) = in.value();
  for (int i = 0; i < Nc * Nv; ++i) p.A(i) = in.number(3.0);
  if (in.choice(8) == 0) p.A(static_cast<int>(in.choice(Nc * Nv))) = in.value();
  switch (in.choice(5)) {
    case 0:
      p.A.row(1) = p.A.row(0);  // duplicated row
      break;
    case 1:
      p.A.row(2) = p.A.row(0) + p.A.row(1);  // dependent row
      break;
    case 2:
      p.A.row(static_cast<int>(in.choice(Nc))).setZero();
      break;
    default:
      break;
  }
  for (int i = 0; i < Nv; ++i) make_bounds(in, p.lb(i), p.ub(i));
  for (int i = 0; i < Nc; ++i) make_bounds(in, p.lbA(i), p.ubA(i));
  if (in.choice(4) == 0) {  // duplicated row with the same bounds (a common MPC redundancy)
    p.A.row(1) = p.A.row(0);
    p.lbA(1) = p.lbA(0);
    p.ubA(1) = p.ubA(0);
  }
  exercise(in, p);
}

constexpr int pendulum_moves = 10;
constexpr int pendulum_axes = 2;

/// Large problem from the template of the pendulum MPC: two decoupled damped oscillators (the
/// sphere's response to a cart move), Δu formulation with M = 10 moves per axis and P = 30.
void pendulum_problem(FuzzInput& in) {
  constexpr int M = pendulum_moves, P = 30, Nu = pendulum_axes, Nv = Nu * M, Nc = Nu * M;
  const double dt = 0.01;
  ampc::Matrix<Nu * P, Nv> gamma = ampc::Matrix<Nu * P, Nv>::Zero();
  for (int axis = 0; axis < Nu; ++axis) {
    const double omega = 3.0 * (1.0 + 0.3 * in.number(1.0));  // ≈ 2π / 2.09 s
    const double zeta = 0.05 * (1.0 + in.number(1.0));
    // Step response s_k of y'' = -2ζω y' - ω² (y - u) to a unit cart step (semi-implicit Euler).
    double y = 0.0, v = 0.0;
    ampc::Vector<P> step;
    for (int k = 0; k < P; ++k) {
      v += dt * (-2 * zeta * omega * v - omega * omega * (y - 1.0));
      y += dt * v;
      step(k) = y;
    }
    // A move Δu_j acts from sample j on; u stays after M (inputs held).
    for (int k = 0; k < P; ++k) {
      for (int j = 0; j < M && j <= k; ++j) gamma(Nu * k + axis, Nu * j + axis) = step(k - j);
    }
  }
  const double q = in.value(100.0), r = in.value(1.0);
  ampc::Vector<Nu * P> error;  // free response minus reference
  const double amplitude = in.value(0.5), frequency = in.number(2.0);
  for (int k = 0; k < Nu * P; ++k) error(k) = amplitude * std::sin(frequency * k) + in.number(0.1);
  ampc::QpProblem<Nv, Nc> p;
  p.H = 2.0 * (q * gamma.transpose() * gamma + r * ampc::Matrix<Nv, Nv>::Identity());
  p.g = 2.0 * q * gamma.transpose() * error;
  // Rows: u_j = u_prev + Σ_{i ≤ j} Δu_i within [u_min, u_max]; bounds: |Δu| ≤ du_max.
  p.A.setZero();
  for (int j = 0; j < M; ++j) {
    for (int i = 0; i <= j; ++i) {
      for (int axis = 0; axis < Nu; ++axis) p.A(Nu * j + axis, Nu * i + axis) = 1.0;
    }
  }
  for (int axis = 0; axis < Nu; ++axis) {
    const double u_prev = in.value(0.5);
    double u_min = -0.4 + in.number(0.1), u_max = 0.4 + in.number(0.1);
    double du_lo = -0.05, du_hi = 0.05;
    if (in.choice(4) == 0) make_bounds(in, u_min, u_max);
    if (in.choice(4) == 0) make_bounds(in, du_lo, du_hi);
    for (int j = 0; j < M; ++j) {
      p.lbA(Nu * j + axis) = u_min - u_prev;
      p.ubA(Nu * j + axis) = u_max - u_prev;
      p.lb(Nu * j + axis) = du_lo;
      p.ub(Nu * j + axis) = du_hi;
    }
  }
  exercise(in, p);
}

}  // namespace

/// An input is a sequence of up to three problems solved by the same solvers, so that warm
/// starts from an unrelated problem's working set are exercised and reproducible.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr int pendulum_size = pendulum_axes * pendulum_moves;
  solvers<small_variables, small_rows>() = {};
  solvers<pendulum_size, pendulum_size>() = {};
  FuzzInput in(data, size);
  for (int problem = 0; problem < 3 && (problem == 0 || !in.empty()); ++problem) {
    if (in.choice(3) == 0) {
      pendulum_problem(in);
    } else {
      small_problem(in);
    }
  }
  return 0;
}
