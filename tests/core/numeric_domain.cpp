// The one-pass entry check of the numeric domain (core/numeric_domain.hpp) against a scalar
// reference written with <cmath>'s classification: every kind of entry, in every position of
// every argument, alone and combined.
#include <ampc/core/numeric_domain.hpp>
#include <ampc/core/types.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>

namespace core_numeric_domain_test {

namespace {

struct Expected {
  bool non_finite = false;  ///< some entry NaN or ±∞
  bool outside = false;     ///< some finite entry outside [m, M]
};

template <typename Scalar>
Expected classify(const std::array<Scalar, 7>& entries) {
  Expected e;
  for (const Scalar x : entries) {
    if (!std::isfinite(x)) {
      e.non_finite = true;
    } else if (x != Scalar(0) && (std::abs(x) < std::numeric_limits<Scalar>::min() ||
                                  std::abs(x) > ampc::NumericDomain<Scalar>::max_magnitude)) {
      e.outside = true;
    }
  }
  return e;
}

}  // namespace

TEST_CASE_TEMPLATE("numeric domain: check_entries tells non-finite from outside in one pass",
                   Scalar, double, float) {
  using limits = std::numeric_limits<Scalar>;
  const Scalar big = ampc::NumericDomain<Scalar>::max_magnitude;
  const Scalar inf = limits::infinity();
  // One entry of each kind: inside (0, ±m, ±M, 1), just outside (the next number beyond M, the
  // largest subnormal, the smallest one, max()), non-finite (±∞, NaN).
  const std::array<Scalar, 13> kinds = {Scalar(0),
                                        limits::min(),
                                        -big,
                                        Scalar(1),
                                        std::nextafter(big, inf),
                                        -std::nextafter(limits::min(), Scalar(0)),
                                        limits::denorm_min(),
                                        limits::max(),
                                        inf,
                                        -inf,
                                        limits::quiet_NaN(),
                                        -limits::min(),
                                        big};
  // Three arguments (a 2-vector, a 3-vector and a 2×1 block expression of a matrix), all inside
  // but for one or two entries set to a kind: every pair of kinds at every pair of positions.
  for (const Scalar first : kinds) {
    for (const Scalar second : kinds) {
      for (int i = 0; i < 7; ++i) {
        for (int j = 0; j < 7; ++j) {
          std::array<Scalar, 7> entries = {Scalar(1), Scalar(-2), Scalar(0), Scalar(3),
                                           Scalar(4), Scalar(5),  Scalar(6)};
          entries[static_cast<std::size_t>(i)] = first;
          entries[static_cast<std::size_t>(j)] = second;
          const ampc::Vector<2, Scalar> a(entries[0], entries[1]);
          const ampc::Vector<3, Scalar> b(entries[2], entries[3], entries[4]);
          ampc::Matrix<2, 2, Scalar> c = ampc::Matrix<2, 2, Scalar>::Zero();
          c.col(1) << entries[5], entries[6];
          const Expected e = classify(entries);
          const ampc::EntryCheck expected = e.non_finite ? ampc::EntryCheck::NonFinite
                                            : e.outside  ? ampc::EntryCheck::Outside
                                                         : ampc::EntryCheck::Valid;
          CHECK(ampc::check_entries(a, b, c.col(1)) == expected);
          CHECK(ampc::in_numeric_domain(a, b, c.col(1)) == !e.outside);
        }
      }
    }
  }
}

}  // namespace core_numeric_domain_test
