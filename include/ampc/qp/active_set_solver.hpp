#pragma once
/// @file
/// Dense dual active-set QP solver (Goldfarb–Idnani) with an unconstrained fast path and a
/// working-set warm start, for the condensed MPC problems of the paper (eq. 7, 15).

#include <ampc/core/cholesky.hpp>
#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>
#include <ampc/qp/detail/dense_kernels.hpp>
#include <ampc/qp/detail/inverse_factor_qr.hpp>
#include <ampc/qp/qp_problem.hpp>
#include <ampc/qp/qp_result.hpp>
#include <ampc/qp/qp_settings.hpp>
#include <ampc/qp/qp_status.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ampc {

/// Solver for strictly convex @ref QpProblem s: the dual active-set method of Goldfarb and
/// Idnani (1983) on the inverted Cholesky factor \f$J = L^{-T}\f$ of H, with QR/Givens updates of
/// the working set (see docs/qp.md for the algorithm and why it was chosen).
///
/// - **Setup** (@ref set_hessian, @ref set_constraints): validate H, factorize it once and keep
///   \f$L^{-T}\f$ and \f$H^{-1}\f$; validate A and keep its rows and their norms; @ref resolve
///   reuses them (constant H and A: the hot path takes only g and the bounds, no setup work).
///   @ref solve factorizes `problem.H` on every call (adaptive MPC: H(θ) changes each step) and
///   forms only what that call needs: the fast path runs on the Cholesky factor itself.
/// - **Fast path**: \f$x_0 = -H^{-1}g\f$ and one feasibility check; when \f$x_0\f$ is feasible
///   it is the optimum and the call costs two matrix–vector products.
/// - **Warm start**: otherwise the dual method starts from the previous call's working set
///   (re-using its factorization when H and A are unchanged, re-adding it otherwise), drops
///   members whose multipliers became negative, and continues; if that start fails it falls back
///   to a cold start within the same iteration budget. @ref reset forgets the working set.
/// - Simple bounds cost O(Nv) per working-set change plus the rotations; a two-sided row is one
///   constraint whose active side is stored with it; `lb == ub` is an equality that is never
///   dropped. Linearly dependent normals are detected (QpSettings::dependency_tolerance) and never
///   enter the factorization, so duplicated or redundant rows and more active constraints than
///   variables are handled by exchanging constraints, not by a singular factor.
///
/// Every member is `noexcept` and allocation-free; results never hold NaN.
/// @tparam Nv variables (≥ 1), @tparam Nc general rows (≥ 0, 0 allowed)
template <int Nv, int Nc, typename Scalar = double>
class ActiveSetSolver {
  static_assert(Nv >= 1, "ActiveSetSolver: at least one variable");
  static_assert(Nc >= 0, "ActiveSetSolver: the number of rows cannot be negative");

 public:
  static constexpr int num_variables = Nv;    ///< Nv
  static constexpr int num_constraints = Nc;  ///< Nc, general rows (bounds not counted)
  using scalar_type = Scalar;                 ///< floating-point type
  using Problem = QpProblem<Nv, Nc, Scalar>;  ///< the QP this solver accepts
  using Vectors = QpVectors<Nv, Nc, Scalar>;  ///< g and the bounds: what resolve() may take alone
  using Result = QpResult<Nv, Nc, Scalar>;    ///< what solve() and resolve() return
  using Settings = QpSettings<Scalar>;        ///< iteration limit and tolerances
  using VariableVector = Vector<Nv, Scalar>;  ///< a vector over the variables (Nv)
  using HessianMatrix = Matrix<Nv, Nv, Scalar>;     ///< H (Nv×Nv)
  using ConstraintMatrix = Matrix<Nc, Nv, Scalar>;  ///< A (Nc×Nv)

  /// Default settings; no Hessian yet (resolve() returns NotConfigured until one is set).
  ActiveSetSolver() noexcept = default;
  /// @param settings iteration limit and tolerances (checked by every solve: InvalidInput if bad)
  explicit ActiveSetSolver(const Settings& settings) noexcept : settings_(settings) {}

  /// Validates and factorizes the Nv×Nv Hessian for later @ref resolve calls, and forms
  /// everything that depends on H alone (\f$L^{-T}\f$ and \f$H^{-1}\f$), so that no resolve()
  /// does setup work; the warm-start working set is kept (it is re-added on the new factor).
  /// @return Success when accepted; InvalidInput for a finite entry outside the
  ///         @ref NumericDomain (checked first; then nothing changes: the previous Hessian and
  ///         working set stay); NonFiniteInput for NaN/Inf; InvalidInput for an asymmetric H
  ///         (\f$|H_{ij}-H_{ji}| > \sqrt{\varepsilon}\max|H|\f$; the lower triangle is used);
  ///         NonConvex when H is not numerically positive definite
  ///         (Cholesky fails or \f$\min_i L_{ii}^2 \le N_v\,\varepsilon \max_i H_{ii}\f$).
  [[nodiscard]] QpStatus set_hessian(const HessianMatrix& H) noexcept {
    if (!in_numeric_domain(H)) return QpStatus::InvalidInput;  // before anything changes
    const QpStatus status = factorize(H);
    if (status != QpStatus::Success) return status;
    form_inverse_factor();
    Hinv_.noalias() = J0_ * J0_.transpose();
    hessian_inverse_formed_ = true;
    return QpStatus::Success;
  }

  /// Factorizes `problem.H` and solves; the working set of the previous call is the warm start.
  /// Use it when H changes between calls. Only what this solve needs is formed: the Cholesky
  /// factor always, \f$L^{-T}\f$ only when a constraint is active, \f$H^{-1}\f$ never (a
  /// following resolve() reuses the factor; call set_hessian() for a constant H).
  /// @return the result (also kept, see @ref result); `status` as documented on @ref QpResult,
  ///         and the statuses of @ref set_hessian for a rejected H (an H outside the
  ///         @ref NumericDomain changes nothing; the rest of the data is checked as by
  ///         @ref resolve, after the new H was factorized)
  [[nodiscard]] const Result& solve(const Problem& problem) noexcept {
    iterations_ = 0;
    // H is refused before the factorization, so that nothing changes; resolve checks the rest.
    if (!in_numeric_domain(problem.H)) return reject(QpStatus::InvalidInput);
    const QpStatus setup = factorize(problem.H);
    if (setup != QpStatus::Success) return fail(setup);
    return resolve(problem);
  }

  /// Sets the constraint matrix A (Nc×Nv) for later @ref resolve calls that take only g and the
  /// bounds (@ref QpVectors), and forms what depends on A alone (its transposed rows and their
  /// norms), as @ref set_hessian does for H: the hot path then carries only what changes. A
  /// @ref solve or @ref resolve of a whole @ref QpProblem sets its A this way when it differs
  /// from the one set. The warm-start working set is kept (re-added on the new rows).
  /// @return Success; InvalidInput for a finite entry outside the @ref NumericDomain,
  ///         NonFiniteInput for NaN/Inf (for both, nothing changes: the previous A stays)
  [[nodiscard]] QpStatus set_constraints(const ConstraintMatrix& A) noexcept {
    if (!in_numeric_domain(A)) return QpStatus::InvalidInput;
    if (!all_finite(A)) return QpStatus::NonFiniteInput;
    cache_rows(A);
    return QpStatus::Success;
  }

  /// Solves `problem` with the Hessian of the last successful @ref set_hessian / @ref solve
  /// (`problem.H` is ignored) and `problem.A`, which is set as by @ref set_constraints when it
  /// differs from the one set (one comparison when it does not), warm-started from the previous
  /// working set. The hot path with a constant A is the @ref QpVectors overload.
  /// @return NotConfigured when no Hessian is set; InvalidInput for invalid settings,
  ///         lb = +∞ / ub = −∞, a finite entry of a new A outside the @ref NumericDomain, or
  ///         one of g or a bound once the dual iteration needs them (it changes nothing, the
  ///         warm start stays; the unconstrained fast path and crossed bounds answer before,
  ///         exactly for any finite data, so the hot path pays nothing for the domain);
  ///         NonFiniteInput when g, A or a bound holds NaN/Inf; NumericalIssue when finite data
  ///         overflow (−H⁻¹g, A x₀, the iteration) or the final point cannot be certified on every
  ///         finite side (a row value of ∞ − ∞); Infeasible for crossed bounds or an empty feasible
  ///         set; otherwise Success or MaxIterations.
  [[nodiscard]] const Result& resolve(const Problem& problem) noexcept {
    iterations_ = 0;
    if (!has_hessian_) return fail(QpStatus::NotConfigured);
    if (!settings_.is_valid()) return fail(QpStatus::InvalidInput);
    if (!constraints_equal(problem.A)) {
      const QpStatus rows = set_constraints(problem.A);
      if (rows == QpStatus::InvalidInput) return reject(rows);
      if (rows != QpStatus::Success) return fail(rows);
    }
    return solve_with_set_matrices(problem.vectors());
  }

  /// The hot path with H and A fixed (@ref set_hessian or @ref solve, and @ref set_constraints):
  /// solves for the gradient and bounds of @p vectors alone, warm-started from the previous
  /// working set.
  /// @return NotConfigured when no Hessian or (Nc > 0) no constraint matrix is set; otherwise as
  ///         the whole-problem @ref resolve
  [[nodiscard]] const Result& resolve(const Vectors& vectors) noexcept {
    iterations_ = 0;
    if (!has_hessian_ || !rows_cached_) return fail(QpStatus::NotConfigured);
    if (!settings_.is_valid()) return fail(QpStatus::InvalidInput);
    return solve_with_set_matrices(vectors);
  }

  /// Forgets the warm-start working set: the next solve starts cold.
  void reset() noexcept { clear_working_set(); }

  /// The result of the last call.
  [[nodiscard]] const Result& result() const noexcept { return result_; }
  /// Current settings.
  [[nodiscard]] const Settings& settings() const noexcept { return settings_; }
  /// Replaces the settings (validated by the next solve).
  void set_settings(const Settings& settings) noexcept { settings_ = settings; }
  /// True when a Hessian was accepted and resolve() can run.
  [[nodiscard]] bool has_hessian() const noexcept { return has_hessian_; }
  /// Number of constraints in the warm-start working set (0 after reset() or an unconstrained
  /// optimum).
  [[nodiscard]] int working_set_size() const noexcept { return working_set_size_; }

 private:
  using Factor = detail::InverseFactorQr<Nv, Scalar>;

  /// One member of the working set, identified by id (0..Nv-1: bound, Nv..Nv+Nc-1: row). The
  /// side σ = +1 holds \f$a^T x \ge lower\f$, σ = −1 holds \f$-a^T x \ge -upper\f$, so every
  /// member reads \f$n^T x \ge b\f$ with \f$n = \sigma a\f$.
  struct Member {
    int id = 0;
    Scalar sign = Scalar(1);
    Scalar norm = Scalar(1);  // ‖a‖, for scale-free dependency tests
    bool equality = false;
  };

  /// A violated side chosen to enter.
  struct Candidate {
    int id = -1;
    Scalar sign = Scalar(1);
    Scalar score = Scalar(0);
  };

  [[nodiscard]] static Scalar lower(const Vectors& p, int id) noexcept {
    return id < Nv ? p.lb(id) : p.lbA(id - Nv);
  }
  [[nodiscard]] static Scalar upper(const Vectors& p, int id) noexcept {
    return id < Nv ? p.ub(id) : p.ubA(id - Nv);
  }
  [[nodiscard]] static bool is_equality(const Vectors& p, int id) noexcept {
    return lower(p, id) >= upper(p, id);
  }
  /// Right-hand side b of the side (n^T x ≥ b).
  [[nodiscard]] static Scalar side_bound(const Vectors& p, int id, Scalar sign) noexcept {
    return sign > Scalar(0) ? lower(p, id) : -upper(p, id);
  }
  [[nodiscard]] Scalar row_value(int id, const VariableVector& x) const noexcept {
    if constexpr (Nc > 0) {
      if (id >= Nv) return At_.col(id - Nv).dot(x);
    }
    return x(id);
  }
  [[nodiscard]] Scalar normal_norm(int id) const noexcept {
    if constexpr (Nc > 0) {
      if (id >= Nv) return row_norm_(id - Nv);
    }
    return Scalar(1);
  }
  void project(int id, Scalar sign, VariableVector& d) const noexcept {
    if constexpr (Nc > 0) {
      if (id >= Nv) {
        factor_.project(At_.col(id - Nv), d);
        d *= sign;
        return;
      }
    }
    factor_.project_unit(id, sign, d);
  }
  [[nodiscard]] Scalar tolerance_for(Scalar bound) const noexcept {
    return settings_.primal_tolerance * (Scalar(1) + std::abs(bound));
  }

  /// Checks the bounds: NonFiniteInput for NaN, InvalidInput for wrong-sign infinities,
  /// Infeasible for crossed
  /// bounds. A branch-free loop the compiler can vectorize (it runs on every call). g and A are
  /// checked through x0 = −H⁻¹g and A x0 instead: IEEE arithmetic makes every entry of x0
  /// non-finite when one of g is (H⁻¹ has a positive diagonal, and 0·∞ is NaN), and a row of A x0
  /// non-finite when one of its coefficients is.
  [[nodiscard]] QpStatus check_bounds(const Vectors& p) const noexcept {
    const Scalar tol = settings_.primal_tolerance;
    int not_a_number = 0;  // int flags: branch-free, and no bitwise-on-bool warnings
    int invalid = 0;
    int crossed = 0;
    const auto check = [&](const auto& lo, const auto& hi) {
      for (int i = 0; i < lo.size(); ++i) {
        not_a_number |= int(lo(i) != lo(i)) | int(hi(i) != hi(i));
        // `<` and `>` are false for NaN, so this also flags NaN bounds.
        invalid |= int(!(lo(i) < infinity<Scalar>)) | int(!(hi(i) > -infinity<Scalar>));
        crossed |= int(lo(i) - hi(i) > tol * (Scalar(1) + std::abs(hi(i))));
      }
    };
    check(p.lb, p.ub);
    check(p.lbA, p.ubA);
    if (not_a_number) return QpStatus::NonFiniteInput;
    if (invalid) return QpStatus::InvalidInput;
    return crossed ? QpStatus::Infeasible : QpStatus::Success;
  }

  /// Everything of a resolve after the checks of its arguments, on the H and A that are set.
  [[nodiscard]] const Result& solve_with_set_matrices(const Vectors& p) noexcept {
    const QpStatus input = check_bounds(p);
    if (input != QpStatus::Success && input != QpStatus::Infeasible) return fail(input);
    unconstrained_minimizer(p.g);
    detail::multiply(A_, x0_, ax_);
    if (!all_finite(x0_) || !all_finite(ax_)) {
      // Off the hot path: tell NaN/Inf in g from an overflow of finite data (A is finite).
      return fail(all_finite(p.g) ? QpStatus::NumericalIssue : QpStatus::NonFiniteInput);
    }
    if (input == QpStatus::Infeasible) {
      x_ = x0_;
      clear_working_set();
      return finish(QpStatus::Infeasible, p);
    }
    if (unconstrained_is_feasible(p)) return finish_unconstrained(p);

    // The dual iteration multiplies the data with each other (violations, step lengths, Jᵀg):
    // from here on the numeric domain is needed. Refused before the warm start is touched.
    if (!in_domain(p)) return reject(QpStatus::InvalidInput);
    cache_bounds(p);
    QpStatus status = QpStatus::Infeasible;
    if (working_set_size_ > 0) {
      status = iterate(p, /*warm=*/true);
      if (status != QpStatus::Success && iterations_ < settings_.max_iterations) {
        status = iterate(p, /*warm=*/false);
      }
    } else {
      status = iterate(p, /*warm=*/false);
    }
    return finish(status, p);
  }

  /// Whether @p A is the constraint matrix that is set. The sum of |A − A_| is NaN or ∞ for
  /// any NaN or ∞ in A, so only an equal, finite A compares equal (one vectorized reduction).
  [[nodiscard]] bool constraints_equal(const ConstraintMatrix& A) const noexcept {
    if constexpr (Nc == 0) {
      return true;
    } else {
      return rows_cached_ && (A - A_).cwiseAbs().sum() == Scalar(0);
    }
  }

  /// Whether the finite entries of g and the bounds lie in the numeric domain (A is checked when
  /// it is set). The unconstrained fast path and crossed bounds answer before this is needed:
  /// x0 = −H⁻¹g is the optimum once it lies within the sides, and crossed bounds are infeasible,
  /// whatever the size of the finite data (an overflow of x0, A x0 or the objective is
  /// NumericalIssue).
  [[nodiscard]] static bool in_domain(const Vectors& p) noexcept {
    return in_numeric_domain(p.g, p.lb, p.ub, p.lbA, p.ubA);
  }

  /// Validates H and computes its Cholesky factor; \f$L^{-T}\f$ and \f$H^{-1}\f$ are marked as not
  /// formed (set_hessian forms both, a solve() only what it needs).
  [[nodiscard]] QpStatus factorize(const HessianMatrix& H) noexcept {
    // x − x is 0 for a finite x and NaN for NaN and ±∞, so one vectorized sum tells whether
    // every entry is finite; then the scale (vectorized) and the asymmetry over the pairs i > j.
    has_hessian_ = false;
    factor_valid_ = false;
    inverse_factor_formed_ = false;
    hessian_inverse_formed_ = false;
    if (!((H.array() - H.array()).sum() == Scalar(0))) return QpStatus::NonFiniteInput;
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Scalar scale = H.cwiseAbs().maxCoeff();
    // Hᵀ through Eigen's blocked in-place transpose (packet shuffles) keeps the comparison
    // vectorized; H_ is the scratch and ends up holding H.
    H_ = H;
    H_.transposeInPlace();
    const Scalar asymmetry = (H_ - H).cwiseAbs().maxCoeff();
    if (asymmetry > std::sqrt(eps) * scale) return QpStatus::InvalidInput;
    H_ = H;
    if (!llt_.compute(H_)) return QpStatus::NonConvex;
    const Scalar min_pivot = llt_.matrixL().diagonal().minCoeff();
    if (!(min_pivot * min_pivot > Scalar(Nv) * eps * H_.diagonal().maxCoeff())) {
      return QpStatus::NonConvex;
    }
    has_hessian_ = true;
    return QpStatus::Success;
  }

  /// J0 = L^{-T}: the dual method works in the coordinates y = L^T x, where H becomes I.
  void form_inverse_factor() noexcept {
    detail::invert_lower_triangular(llt_.matrixL(), llt_.inverse_diagonal(), J0_);
    J0_.transposeInPlace();
    inverse_factor_formed_ = true;
  }

  /// Starts the working-set factorization from J0 (formed here when a solve() skipped it).
  void reset_factor() noexcept {
    if (!inverse_factor_formed_) form_inverse_factor();
    factor_.reset(J0_);
  }

  /// x0_ = −H⁻¹g: one product with H⁻¹ after set_hessian, two triangular solves with the
  /// Cholesky factor after a solve() (which does not form H⁻¹).
  void unconstrained_minimizer(const VariableVector& g) noexcept {
    if (hessian_inverse_formed_) {
      detail::multiply(Hinv_, g, x0_);
      x0_ = -x0_;
    } else {
      x0_ = -llt_.solve(g);
    }
  }

  /// Whether x0 and A x0 satisfy every side to the primal tolerance (infinite sides pass).
  [[nodiscard]] bool unconstrained_is_feasible(const Vectors& p) const noexcept {
    const Scalar tol = settings_.primal_tolerance;
    const auto worst = [tol](const auto& v, const auto& lo, const auto& hi) {
      const auto below = lo.array() - tol * (Scalar(1) + lo.array().abs()) - v.array();
      const auto above = v.array() - hi.array() - tol * (Scalar(1) + hi.array().abs());
      return std::max(below.maxCoeff(), above.maxCoeff());
    };
    Scalar violation = worst(x0_, p.lb, p.ub);
    if constexpr (Nc > 0) violation = std::max(violation, worst(ax_, p.lbA, p.ubA));
    return !(violation > Scalar(0));
  }

  /// Keeps A, Aᵀ (contiguous rows) and the row norms; a new A invalidates the factorization.
  void cache_rows(const ConstraintMatrix& A) noexcept {
    if constexpr (Nc > 0) {
      A_ = A;
      At_ = A.transpose();
      for (int r = 0; r < Nc; ++r) {
        // ‖a‖ scaled by its largest entry: no overflow of the squares for huge rows, and no
        // stableNorm, whose blocked kernel reserves a 16–32 kB stack frame (a Cortex-M's whole
        // stack budget) even for a 20-entry row.
        const Scalar largest = At_.col(r).cwiseAbs().maxCoeff();
        row_norm_(r) = largest > Scalar(0) ? largest * (At_.col(r) / largest).norm() : Scalar(0);
        inv_row_norm_(r) = row_norm_(r) > Scalar(0) ? Scalar(1) / row_norm_(r) : Scalar(1);
        row_abs_sum_(r) = At_.col(r).template lpNorm<1>();
      }
    }
    rows_cached_ = true;
    factor_valid_ = false;
  }

  /// The sides moved out by their tolerances, once per constrained solve: a side is violated
  /// when the value crosses them.
  void cache_bounds(const Vectors& p) noexcept {
    const Scalar tol = settings_.primal_tolerance;
    lb_tol_ = p.lb.array() - tol * (Scalar(1) + p.lb.array().abs());
    ub_tol_ = p.ub.array() + tol * (Scalar(1) + p.ub.array().abs());
    lbA_tol_ = p.lbA.array() - tol * (Scalar(1) + p.lbA.array().abs());
    ubA_tol_ = p.ubA.array() + tol * (Scalar(1) + p.ubA.array().abs());
  }

  void clear_working_set() noexcept {
    working_set_size_ = 0;
    factor_valid_ = false;
  }

  void erase_member(int j) noexcept {
    const int k = working_set_size_;
    for (int i = j; i + 1 < k; ++i) {
      members_[i] = members_[i + 1];
      u_(i) = u_(i + 1);
    }
    working_set_size_ = k - 1;
  }

  /// Re-validates the previous working set for this problem (sides that became infinite leave)
  /// and makes sure the factorization matches it, re-adding the members when H or A changed.
  void prepare_warm_start(const Vectors& p) noexcept {
    int kept = 0;
    for (int j = 0; j < working_set_size_; ++j) {
      Member m = members_[j];
      if (!std::isfinite(side_bound(p, m.id, m.sign))) continue;
      m.equality = is_equality(p, m.id);
      m.norm = normal_norm(m.id);
      members_[kept++] = m;
    }
    if (factor_valid_ && kept == working_set_size_) return;
    reset_factor();
    const int candidates = kept;
    working_set_size_ = 0;
    const Scalar dep2 = settings_.dependency_tolerance * settings_.dependency_tolerance;
    for (int j = 0; j < candidates; ++j) {
      const Member m = members_[j];
      project(m.id, m.sign, d_);
      if (factor_.size() < Nv && factor_.null_space_norm2(d_) > dep2 * d_.squaredNorm()) {
        factor_.primal_direction(d_, z_);
        factor_.append(d_, z_);
        members_[working_set_size_++] = m;
      }
    }
    factor_valid_ = true;
  }

  /// Solves the equality-constrained QP of the working set from the factorization,
  /// \f$y_{:k} = R^{-T} b,\ y_{k:} = -J_{:,k:}^T g,\ x = J y,\ u = R^{-1}(y_{:k} + J_{:,:k}^T
  /// g)\f$, dropping members whose multipliers are negative until the set is dual feasible (each
  /// drop counts as an iteration). Sets x_ and u_.
  [[nodiscard]] QpStatus solve_on_working_set(const Vectors& p) noexcept {
    QpStatus status = QpStatus::Success;
    factor_.project(p.g, w_);
    for (;;) {
      const int k = working_set_size_;
      for (int j = 0; j < k; ++j) b_(j) = side_bound(p, members_[j].id, members_[j].sign);
      factor_.solve_transposed(b_, y_);
      t_.head(k) = y_.head(k) + w_.head(k);
      factor_.dual_direction(t_, u_);
      int most_negative = -1;
      Scalar largest = Scalar(1);
      for (int j = 0; j < k; ++j) largest = std::max(largest, std::abs(u_(j)));
      Scalar threshold = -settings_.dual_tolerance * largest;
      for (int j = 0; j < k; ++j) {
        if (!members_[j].equality && u_(j) < threshold) {
          threshold = u_(j);
          most_negative = j;
        }
      }
      if (most_negative < 0) break;
      if (iterations_ >= settings_.max_iterations) {
        status = QpStatus::MaxIterations;
        break;
      }
      ++iterations_;
      factor_.remove(most_negative, w_);
      erase_member(most_negative);
    }
    const int k = working_set_size_;
    for (int j = 0; j < k; ++j) {
      if (!members_[j].equality) u_(j) = std::max(u_(j), Scalar(0));
    }
    y_.tail(Nv - k) = -w_.tail(Nv - k);
    detail::multiply(factor_.J(), y_, x_);
    return status;
  }

  [[nodiscard]] bool is_member(int id) const noexcept {
    for (int j = 0; j < working_set_size_; ++j) {
      if (members_[j].id == id) return true;
    }
    return false;
  }

  /// The most violated side at x_ (A x_ recomputed), violations in units of ‖a‖; none
  /// (id −1) when every side holds to the primal tolerance. Vectorized over all sides. Members
  /// of the working set are never candidates: they hold by construction, and re-adding one that
  /// drifted by round-off would look like a dependent, infeasible side; when the best side is
  /// such a member (rare), a scalar scan that skips members decides.
  [[nodiscard]] Candidate most_violated() noexcept {
    detail::multiply(A_, x_, ax_);
    Candidate best;
    const auto consider = [&](Scalar score, int id, Scalar sign) {
      if (score > best.score) best = {id, sign, score};
    };
    // Scores of all four kinds of sides, evaluated and maximized with packet operations; the
    // index is looked up afterwards, in the one array that holds the maximum.
    const VariableVector below = lb_tol_ - x_;
    const VariableVector above = x_ - ub_tol_;
    const auto locate = [](const auto& scores, Scalar value) {
      int i = 0;
      while (scores(i) != value) ++i;
      return i;
    };
    const Scalar below_max = below.maxCoeff();
    const Scalar above_max = above.maxCoeff();
    if (below_max > best.score) consider(below_max, locate(below, below_max), Scalar(1));
    if (above_max > best.score) consider(above_max, locate(above, above_max), Scalar(-1));
    if constexpr (Nc > 0) {
      const Vector<Nc, Scalar> row_below = (lbA_tol_ - ax_).cwiseProduct(inv_row_norm_);
      const Vector<Nc, Scalar> row_above = (ax_ - ubA_tol_).cwiseProduct(inv_row_norm_);
      const Scalar row_below_max = row_below.maxCoeff();
      const Scalar row_above_max = row_above.maxCoeff();
      if (row_below_max > best.score) {
        consider(row_below_max, Nv + locate(row_below, row_below_max), Scalar(1));
      }
      if (row_above_max > best.score) {
        consider(row_above_max, Nv + locate(row_above, row_above_max), Scalar(-1));
      }
    }
    if (best.id < 0 || !is_member(best.id)) return best;
    best = Candidate{};
    for (int id = 0; id < Nv + Nc; ++id) {
      if (is_member(id)) continue;
      const Scalar value = id < Nv ? x_(id) : ax_(id - Nv);
      const Scalar scale = id < Nv ? Scalar(1) : inv_row_norm_(id - Nv);
      const Scalar lo = id < Nv ? lb_tol_(id) : lbA_tol_(id - Nv);
      const Scalar hi = id < Nv ? ub_tol_(id) : ubA_tol_(id - Nv);
      consider((lo - value) * scale, id, Scalar(1));
      consider((value - hi) * scale, id, Scalar(-1));
    }
    return best;
  }

  /// Every side at x_ (A x_ recomputed): the largest violation, for the result (0 when feasible),
  /// and whether each side holds to the primal tolerance plus the round-off of aᵀx at a computed
  /// x, 4·Nv·ε·‖a‖₁‖x‖∞ — the certificate a Success result needs. The iteration's scaled scores
  /// cannot give it on their own: a row whose norm overflows scores every violation as 0, and a
  /// NaN score may hide the other rows from maxCoeff (defects 14 and 16 in docs/robustness.md).
  struct SideCheck {
    Scalar max_violation = Scalar(0);
    bool holds = true;
  };
  [[nodiscard]] SideCheck check_sides(const Vectors& p) noexcept {
    detail::multiply(A_, x_, ax_);
    const Scalar roundoff = Scalar(4 * Nv) * std::numeric_limits<Scalar>::epsilon() *
                            x_.template lpNorm<Eigen::Infinity>();
    SideCheck check;
    // An infinite side holds for every value, even ±∞ or NaN from an aᵀx whose products overflow
    // with opposite signs (2.1e291·(−3e125) + 2.7e276·1.1e141 = −∞ + ∞): its true value is
    // finite. A finite side cannot be checked against NaN, which counts as violated by ∞.
    const auto side = [&](Scalar value, Scalar lo, Scalar hi, Scalar abs_sum) {
      const Scalar slack = roundoff * abs_sum;
      const bool comparable = value == value;
      if (lo > -infinity<Scalar>) {
        check.max_violation =
            std::max(check.max_violation, comparable ? lo - value : infinity<Scalar>);
        check.holds = check.holds && value >= lo - tolerance_for(lo) - slack;  // false for NaN
      }
      if (hi < infinity<Scalar>) {
        check.max_violation =
            std::max(check.max_violation, comparable ? value - hi : infinity<Scalar>);
        check.holds = check.holds && value <= hi + tolerance_for(hi) + slack;
      }
    };
    for (int i = 0; i < Nv; ++i) side(x_(i), p.lb(i), p.ub(i), Scalar(1));
    for (int r = 0; r < Nc; ++r) side(ax_(r), p.lbA(r), p.ubA(r), row_abs_sum_(r));
    return check;
  }

  /// One Goldfarb–Idnani major iteration: moves x and the multipliers along the primal/dual
  /// directions of the violated side until it holds (then it joins the working set) or a member's
  /// multiplier reaches zero (that member leaves, and the step continues). A side that is
  /// dependent on the working set and cannot release any member proves infeasibility.
  [[nodiscard]] QpStatus add_constraint(const Vectors& p, const Candidate& c) noexcept {
    const Scalar norm = normal_norm(c.id);
    const Scalar b = side_bound(p, c.id, c.sign);
    const Scalar dep = settings_.dependency_tolerance;
    project(c.id, c.sign, d_);
    const Scalar d_norm2 = d_.squaredNorm();  // invariant under the rotations below
    Scalar u_new = Scalar(0);
    ++iterations_;
    for (;;) {
      const int k = working_set_size_;
      const Scalar z_norm2 = factor_.null_space_norm2(d_);
      factor_.dual_direction(d_, r_);
      int blocking = -1;
      Scalar t_dual = infinity<Scalar>;
      for (int j = 0; j < k; ++j) {
        const Member& m = members_[j];
        if (!m.equality && r_(j) * m.norm > dep * norm && u_(j) < t_dual * r_(j)) {
          t_dual = u_(j) / r_(j);
          blocking = j;
        }
      }
      const bool dependent = k == Nv || z_norm2 <= dep * dep * d_norm2;
      bool full_step = false;
      Scalar t = t_dual;
      if (dependent) {
        if (blocking < 0) return QpStatus::Infeasible;
      } else {
        const Scalar violation = std::max(b - c.sign * row_value(c.id, x_), Scalar(0));
        const Scalar t_primal = violation / z_norm2;
        full_step = t_primal <= t_dual;
        t = full_step ? t_primal : t_dual;
        // A NaN or infinite step (the violation or x overflowed) neither completes nor is
        // blocked: stop before it corrupts x or removes a member that is not there.
        if (!(t < infinity<Scalar>)) return QpStatus::NumericalIssue;
        factor_.primal_direction(d_, z_);
        x_ += t * z_;
      }
      for (int j = 0; j < k; ++j) {
        u_(j) -= t * r_(j);
        if (!members_[j].equality) u_(j) = std::max(u_(j), Scalar(0));
      }
      u_new += t;
      if (full_step) {
        factor_.append(d_, z_);
        members_[k] = {c.id, c.sign, norm, is_equality(p, c.id)};
        u_(k) = u_new;
        working_set_size_ = k + 1;
        return QpStatus::Success;
      }
      factor_.remove(blocking, d_);
      erase_member(blocking);
      if (iterations_ >= settings_.max_iterations) return QpStatus::MaxIterations;
      ++iterations_;
    }
  }

  /// The dual method from a warm (previous working set) or cold (x0, empty set) start. When the
  /// working set has changed it re-solves on it (fresh x and multipliers from the factors
  /// instead of the accumulated steps) and only stops when that point is feasible.
  [[nodiscard]] QpStatus iterate(const Vectors& p, bool warm) noexcept {
    bool resolve_needed = warm;
    if (warm) {
      prepare_warm_start(p);
    } else {
      reset_factor();
      working_set_size_ = 0;
      x_ = x0_;
    }
    factor_valid_ = false;  // the factorization now follows the iteration, not the stored set
    bool changed = false;
    for (;;) {
      if (resolve_needed) {
        const QpStatus status = solve_on_working_set(p);
        if (status != QpStatus::Success) return status;
        resolve_needed = false;
        changed = false;
      }
      const Candidate c = most_violated();
      if (c.id < 0) {
        if (!changed) return QpStatus::Success;
        resolve_needed = true;
        continue;
      }
      if (iterations_ >= settings_.max_iterations) return QpStatus::MaxIterations;
      const QpStatus status = add_constraint(p, c);
      if (status != QpStatus::Success) return status;
      changed = true;
    }
  }

  [[nodiscard]] const Result& finish_unconstrained(const Vectors& p) noexcept {
    clear_working_set();
    result_.status = QpStatus::Success;
    result_.x = x0_;
    result_.bound_multipliers.setZero();
    result_.constraint_multipliers.setZero();
    result_.iterations = 0;
    result_.active_constraints = 0;
    result_.objective = Scalar(0.5) * p.g.dot(x0_);
    result_.max_violation = Scalar(0);
    // g near the overflow threshold: x0 is finite but gᵀx0 is not.
    if (!std::isfinite(result_.objective)) return fail(QpStatus::NumericalIssue);
    return result_;
  }

  /// Fills the result from x_, the working set and its multipliers. Keeps the working set for the
  /// next warm start only after success.
  [[nodiscard]] const Result& finish(QpStatus status, const Vectors& p) noexcept {
    // A numerical failure of the iteration (a non-finite step) leaves no meaningful point.
    if (status == QpStatus::NumericalIssue) return fail(status);
    // Members are never re-tested by most_violated, and badly scaled data can hide a non-member
    // from it, so Success is certified on every side; a point that fails is not a solution.
    const SideCheck sides = check_sides(p);
    if (status == QpStatus::Success && !sides.holds) return fail(QpStatus::NumericalIssue);
    result_.status = status;
    result_.x = x_;
    result_.bound_multipliers.setZero();
    result_.constraint_multipliers.setZero();
    for (int j = 0; j < working_set_size_; ++j) {
      const Member& m = members_[j];
      const Scalar lambda = m.sign * u_(j);
      if (m.id < Nv) {
        result_.bound_multipliers(m.id) = lambda;
      } else {
        result_.constraint_multipliers(m.id - Nv) = lambda;
      }
    }
    result_.iterations = iterations_;
    result_.active_constraints = working_set_size_;
    // From x itself, not the dual iteration's running value: that one is a difference of terms
    // of size gᵀH⁻¹g, which cancels to nothing when huge gradients are held by active sides.
    VariableVector hx;
    detail::multiply(H_, x_, hx);
    result_.objective = Scalar(0.5) * x_.dot(hx) + p.g.dot(x_);
    if (status == QpStatus::Success) {
      factor_valid_ = true;
    } else {
      clear_working_set();
    }
    result_.max_violation = sides.max_violation;
    const bool finite = all_finite(result_.x) && all_finite(result_.bound_multipliers) &&
                        all_finite(result_.constraint_multipliers) &&
                        std::isfinite(result_.objective) && std::isfinite(result_.max_violation);
    if (!finite) return fail(QpStatus::NumericalIssue);
    return result_;
  }

  /// Failure without a meaningful point: x = 0, multipliers 0, the working set forgotten.
  [[nodiscard]] const Result& fail(QpStatus status) noexcept {
    clear_working_set();
    return reject(status);
  }

  /// The result of a refused call (data outside the numeric domain): as @ref fail, but the
  /// working set and factorization stay for the next call, which nothing here has changed.
  [[nodiscard]] const Result& reject(QpStatus status) noexcept {
    result_.status = status;
    result_.x.setZero();
    result_.bound_multipliers.setZero();
    result_.constraint_multipliers.setZero();
    result_.iterations = iterations_;
    result_.active_constraints = 0;
    result_.objective = Scalar(0);
    result_.max_violation = Scalar(0);
    return result_;
  }

  Settings settings_{};
  Result result_{};
  Factor factor_{};
  HessianMatrix H_ = HessianMatrix::Identity();
  Cholesky<Nv, Scalar> llt_{};                      // H = L Lᵀ
  HessianMatrix J0_ = HessianMatrix::Identity();    // L^{-T}
  HessianMatrix Hinv_ = HessianMatrix::Identity();  // L^{-T} L^{-1}
  Matrix<Nc, Nv, Scalar> A_ = Matrix<Nc, Nv, Scalar>::Zero();
  Matrix<Nv, Nc, Scalar> At_ = Matrix<Nv, Nc, Scalar>::Zero();
  Vector<Nc, Scalar> row_norm_ = Vector<Nc, Scalar>::Zero();
  // ‖a‖₁ of each row: times ε‖x‖∞ it scales the round-off in aᵀx at a computed x, whose every
  // entry carries an error of order ε‖x‖∞ (a huge coefficient meeting a tiny entry of x still
  // turns that error into a large aᵀx residual). Kept with A: the result check reads it for
  // every row of every constrained solve.
  Vector<Nc, Scalar> row_abs_sum_ = Vector<Nc, Scalar>::Zero();
  Vector<Nc, Scalar> inv_row_norm_ = Vector<Nc, Scalar>::Zero();  // 1/‖a‖ (1 for a zero row)
  Vector<Nc, Scalar> lbA_tol_ = Vector<Nc, Scalar>::Zero();  // sides moved out by the tolerance
  Vector<Nc, Scalar> ubA_tol_ = Vector<Nc, Scalar>::Zero();
  VariableVector lb_tol_ = VariableVector::Zero();
  VariableVector ub_tol_ = VariableVector::Zero();
  Vector<Nc, Scalar> ax_ = Vector<Nc, Scalar>::Zero();
  VariableVector x0_ = VariableVector::Zero();
  VariableVector x_ = VariableVector::Zero();
  VariableVector u_ = VariableVector::Zero();  // multipliers of the members, u ≥ 0 for inequalities
  VariableVector d_ = VariableVector::Zero();
  VariableVector z_ = VariableVector::Zero();
  VariableVector r_ = VariableVector::Zero();
  VariableVector w_ = VariableVector::Zero();
  VariableVector b_ = VariableVector::Zero();
  VariableVector y_ = VariableVector::Zero();
  VariableVector t_ = VariableVector::Zero();
  std::array<Member, Nv> members_{};
  int working_set_size_ = 0;
  int iterations_ = 0;
  bool has_hessian_ = false;
  bool inverse_factor_formed_ = false;   // J0_ holds L^{-T} of the current H
  bool hessian_inverse_formed_ = false;  // Hinv_ holds H^{-1} of the current H
  bool factor_valid_ = false;
  bool rows_cached_ = Nc == 0;  // a matrix of no rows is always set
};

}  // namespace ampc
