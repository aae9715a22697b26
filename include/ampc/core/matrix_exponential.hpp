#pragma once
/// @file
/// Matrix exponential of a small fixed-size matrix by scaling and squaring with a diagonal Padé
/// approximant (Higham, "The scaling and squaring method for the matrix exponential
/// revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005), for the exact ZOH discretization.
/// Unblocked loops and coefficient-based products for the same reason as ampc::Cholesky:
/// Eigen's MatrixFunctions module instantiates its blocked LU and general matrix-product
/// kernels, which made one `discretize_zoh` cost more compile time than the MPC it feeds
/// (≈ 6.5 s of GCC -O2 CPU per size); this one is allocation-free as well.

#include <ampc/core/lu.hpp>
#include <ampc/core/types.hpp>

#include <array>
#include <cmath>
#include <type_traits>

namespace ampc {

namespace detail {

/// Padé degree m and the largest ‖A‖₁ for which r_m(A) meets the unit round-off of Scalar
/// without scaling (Higham 2005, Table 2.3 for double; the single-precision values of the
/// same analysis).
template <typename Scalar>
struct PadeDegrees;

template <>
struct PadeDegrees<double> {
  static constexpr std::array<int, 5> degree{3, 5, 7, 9, 13};
  static constexpr std::array<double, 5> theta{1.495585217958292e-2, 2.539398330063230e-1,
                                               9.504178996162932e-1, 2.097847961257068e0,
                                               5.371920351148152e0};
};

template <>
struct PadeDegrees<float> {
  static constexpr std::array<int, 3> degree{3, 5, 7};
  static constexpr std::array<double, 3> theta{4.258730016922831e-1, 1.880152677804762e0,
                                               3.925724783138660e0};
};

/// Coefficients b_0..b_m of the numerator \f$p_m(x) = \sum_j b_j x^j\f$ of the [m/m] Padé
/// approximant of eˣ (the denominator is \f$p_m(-x)\f$), scaled so that b_m = 1:
/// \f$b_j \propto (2m - j)!\, m! / ((2m)!\, j!\, (m - j)!)\f$.
[[nodiscard]] constexpr std::array<double, 14> pade_coefficients(int m) noexcept {
  std::array<double, 14> b{};
  b[m] = 1.0;
  // b_{j-1} / b_j = j (2m - j + 1) / (m - j + 1)
  for (int j = m; j > 0; --j) b[j - 1] = b[j] * j * (2.0 * m - j + 1) / (m - j + 1);
  return b;
}

/// a·b as a coefficient-based product (no general matrix-product kernel for small sizes).
template <int N, typename Scalar>
[[nodiscard]] Matrix<N, N, Scalar> square_product(const Matrix<N, N, Scalar>& a,
                                                  const Matrix<N, N, Scalar>& b) noexcept {
  return a.lazyProduct(b);
}

}  // namespace detail

/// \f$e^{A}\f$ for a finite N×N @p a: the smallest Padé degree whose bound covers ‖A‖₁, or
/// degree 13 (7 in float) after scaling A by \f$2^{-s}\f$, then s squarings.
/// @param a the N×N matrix A
/// @param[out] result \f$e^{A}\f$; left unspecified on failure
/// @return false when @p a holds NaN/Inf, the denominator of the approximant is singular, or
///         the result overflows
template <int N, typename Scalar>
[[nodiscard]] bool matrix_exponential(const Matrix<N, N, Scalar>& a,
                                      Matrix<N, N, Scalar>& result) noexcept {
  static_assert(std::is_same_v<Scalar, double> || std::is_same_v<Scalar, float>,
                "matrix_exponential: Scalar must be double or float");
  using Square = Matrix<N, N, Scalar>;
  using Degrees = detail::PadeDegrees<Scalar>;
  if (!a.allFinite()) return false;
  const double norm = double(a.cwiseAbs().colwise().sum().maxCoeff());

  std::size_t choice = 0;
  while (choice + 1 < Degrees::degree.size() && norm > Degrees::theta[choice]) ++choice;
  const int m = Degrees::degree[choice];
  int squarings = 0;
  if (norm > Degrees::theta[choice]) {
    squarings = int(std::ceil(std::log2(norm / Degrees::theta[choice])));
  }
  const Square x = a * Scalar(std::ldexp(1.0, -squarings));

  // Odd part U = x Σ b_{2i+1} x^{2i}, even part V = Σ b_{2i} x^{2i}; r_m = (V − U)⁻¹ (V + U).
  const std::array<double, 14> b = detail::pade_coefficients(m);
  const Square identity = Square::Identity();
  const Square x2 = detail::square_product(x, x);
  Square odd;
  Square even;
  if (m == 13) {
    // Higham's evaluation with x², x⁴, x⁶ only (6 products instead of 12).
    const Square x4 = detail::square_product(x2, x2);
    const Square x6 = detail::square_product(x4, x2);
    const auto c = [&b](int j) { return Scalar(b[j]); };
    const Square odd_high = c(13) * x6 + c(11) * x4 + c(9) * x2;
    const Square even_high = c(12) * x6 + c(10) * x4 + c(8) * x2;
    odd =
        detail::square_product(x6, odd_high) + c(7) * x6 + c(5) * x4 + c(3) * x2 + c(1) * identity;
    even =
        detail::square_product(x6, even_high) + c(6) * x6 + c(4) * x4 + c(2) * x2 + c(0) * identity;
  } else {
    Square power = x2;  // x^{2i}
    odd = Scalar(b[1]) * identity;
    even = Scalar(b[0]) * identity;
    for (int i = 1; 2 * i <= m; ++i) {
      if (i > 1) power = detail::square_product(power, x2);
      even += Scalar(b[2 * i]) * power;
      if (2 * i + 1 <= m) odd += Scalar(b[2 * i + 1]) * power;
    }
  }
  const Square u = detail::square_product(x, odd);
  const PartialPivotLu<N, Scalar> denominator(even - u);
  if (!denominator.ok()) return false;
  result = denominator.solve(Square(even + u));
  for (int k = 0; k < squarings; ++k) result = detail::square_product(result, result);
  return result.allFinite();
}

}  // namespace ampc
