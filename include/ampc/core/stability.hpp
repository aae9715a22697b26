#pragma once
/// @file
/// Discrete-time (Schur) stability of a small square matrix without an eigenvalue solver: the
/// characteristic polynomial (Faddeev–LeVerrier) and the Schur–Cohn step-down test on it.
/// Allocation-free and `noexcept`: cheap enough to check an adapted model every sample.

#include <ampc/core/types.hpp>

#include <cmath>
#include <limits>
#include <type_traits>

namespace ampc {

/// Coefficients of \f$\det(\lambda I - A) = \lambda^N + c_1 \lambda^{N-1} + \dots + c_N\f$,
/// returned as \f$[1, c_1, \dots, c_N]\f$ (leading coefficient first), by the Faddeev–LeVerrier
/// recursion \f$M_k = A M_{k-1} + c_{k-1} I\f$, \f$c_k = -\operatorname{tr}(A M_k)/k\f$
/// (N matrix products). Exact in exact arithmetic; its round-off grows with N and with the
/// spread of the eigenvalues, so it is meant for the small blocks of control models (N ≲ 10).
template <int N, typename Scalar>
[[nodiscard]] Vector<N + 1, Scalar> characteristic_polynomial(
    const Matrix<N, N, Scalar>& A) noexcept {
  static_assert(N >= 1, "characteristic_polynomial: at least a 1×1 matrix");
  Vector<N + 1, Scalar> c;
  c(0) = Scalar(1);
  Matrix<N, N, Scalar> m = Matrix<N, N, Scalar>::Zero();
  for (int k = 1; k <= N; ++k) {
    m.diagonal().array() += c(k - 1);
    const Matrix<N, N, Scalar> am = A * m;
    c(k) = -am.trace() / Scalar(k);
    m = am;
  }
  return c;
}

/// True when every root of the real polynomial \f$p(\lambda) = a_0 \lambda^N + \dots + a_N\f$
/// (@p a leading coefficient first, \f$a_0 \ne 0\f$) lies strictly inside the circle of radius
/// @p radius: the Schur–Cohn (Jury) step-down on \f$p(\rho z)\f$. Each step takes the reflection
/// coefficient \f$k = a_m / a_0\f$ of the current degree-m polynomial (it must satisfy
/// \f$|k| < 1\f$) and reduces the degree by one, \f$a_i \leftarrow a_i - k\,a_{m-i}\f$.
/// False for non-finite coefficients, a zero leading coefficient or a radius that is not
/// finite and positive.
template <int N1, typename Scalar>
[[nodiscard]] bool roots_inside_circle(const Vector<N1, Scalar>& a, Scalar radius) noexcept {
  constexpr int N = N1 - 1;
  static_assert(N >= 1, "roots_inside_circle: at least a degree-1 polynomial");
  if (!(std::isfinite(radius) && radius > Scalar(0)) || !a.allFinite() || a(0) == Scalar(0)) {
    return false;
  }
  // p(ρ z) / ρᴺ: coefficient i of the scaled polynomial is a_i ρ⁻ⁱ.
  Vector<N1, Scalar> b;
  Scalar scale = Scalar(1);
  for (int i = 0; i <= N; ++i) {
    // A zero coefficient stays zero when ρ⁻ⁱ overflows (a tiny radius); a non-zero one that
    // overflows means a root outside the circle (|e_i| ≤ C(N, i) max|root|ⁱ): false below.
    b(i) = a(i) == Scalar(0) ? Scalar(0) : a(i) * scale;
    scale /= radius;
  }
  if (!b.allFinite()) return false;
  for (int m = N; m >= 1; --m) {
    const Scalar k = b(m) / b(0);
    if (!(std::abs(k) < Scalar(1))) return false;
    // (p − k p̃) / z with p̃ the reversed polynomial, renormalized to a leading 1 (it shrinks by
    // 1 − k² per step). Element loops: the degree shrinks, so no fixed-size expression fits.
    // Near the circle |k| → 1 and both b_i − k b_{m−i} and 1 − k² cancel: one rounding each
    // (fma, and 1 − k² as (1 − k)(1 + k), where 1 − k is exact for k ∈ [½, 1)) keeps the
    // reflection coefficients accurate enough to resolve a double root 1e-8 inside the circle
    // (b_i − k b_{m−i} rounded twice resolved only 1e-5).
    const Scalar lead = b(0) * ((Scalar(1) - k) * (Scalar(1) + k));
    Vector<N1, Scalar> reduced = b;
    for (int i = 0; i < m; ++i) reduced(i) = std::fma(-k, b(m - i), b(i)) / lead;
    b = reduced;
  }
  return true;
}

/// True when the spectral radius of @p A is below @p radius (every eigenvalue strictly inside
/// the circle): @ref roots_inside_circle on the @ref characteristic_polynomial of A scaled by a
/// power of two near its ∞-norm (exact, so that the answer does not depend on the units: the
/// coefficients of a matrix of 1e200 would overflow, those of 1e-200 underflow). A radius
/// above the ∞-norm is true without a test (every eigenvalue lies within it).
/// `spectral_radius_below(A, 1.0)` is Schur stability. False for a non-finite A or a radius
/// that is not finite and positive.
///
/// Resolution: an eigenvalue of multiplicity m is resolved only to about ε^{1/m} relative (the
/// roots of a polynomial with an m-fold root move that much for coefficient round-off ε): a
/// double eigenvalue on the circle is decided correctly 1e-8 from it, a triple one 1e-5, a
/// four-fold one (two double integrators) not at 1e-4. float matrices are tested in double.
template <int N, typename Scalar>
[[nodiscard]] bool spectral_radius_below(const Matrix<N, N, Scalar>& A, Scalar radius) noexcept {
  if (!A.allFinite() || !(std::isfinite(radius) && radius > Scalar(0))) return false;
  const Scalar norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  if (!std::isfinite(norm)) return false;
  if (radius > norm) return true;  // ρ(A) ≤ ‖A‖∞ < radius (also the zero matrix)
  // float is tested in double: its ε^{1/2} ≈ 3e-4 would not resolve the default bound 1 + 1e-4
  // of the model validity policy for a model with a double eigenvalue (two equal axes).
  using Work = std::conditional_t<(sizeof(Scalar) < sizeof(double)), double, Scalar>;
  int exponent = 0;
  static_cast<void>(std::frexp(norm, &exponent));
  const Work scale = std::ldexp(Work(1), exponent);  // power of two in (‖A‖∞, 2‖A‖∞]
  const Matrix<N, N, Work> scaled = A.template cast<Work>() / scale;
  return roots_inside_circle(characteristic_polynomial(scaled), Work(radius) / scale);
}

/// The spectral radius of @p A to the relative precision @p relative_tolerance, by bisection on
/// @ref spectral_radius_below (about 50 tests of O(N³) each: for setup and analysis, not for
/// every sample). NaN for a non-finite A.
template <int N, typename Scalar>
[[nodiscard]] Scalar spectral_radius(const Matrix<N, N, Scalar>& A,
                                     Scalar relative_tolerance = Scalar(1e-10)) noexcept {
  if (!A.allFinite()) return std::numeric_limits<Scalar>::quiet_NaN();
  // Every eigenvalue lies within the largest absolute row sum (the ∞-norm).
  const Scalar norm = A.cwiseAbs().rowwise().sum().maxCoeff();
  if (!std::isfinite(norm)) return std::numeric_limits<Scalar>::quiet_NaN();
  if (norm == Scalar(0)) return Scalar(0);
  Scalar high = norm * Scalar(1.001);
  if (!std::isfinite(high)) high = norm;
  Scalar low = Scalar(0);
  for (int i = 0; i < 200 && high - low > relative_tolerance * high; ++i) {
    const Scalar mid = Scalar(0.5) * (low + high);
    if (spectral_radius_below(A, mid)) {
      high = mid;
    } else {
      low = mid;
    }
  }
  return high;
}

}  // namespace ampc
