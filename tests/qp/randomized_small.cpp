#include "randomized_suite.hpp"

namespace qp_randomized_small_test {

using namespace ampc::test::randomized;

TEST_CASE("randomized: small problems against KKT and brute-force enumeration") {
  const auto& c = small_counts;
  Tally tally;
  tally += run_suite<2, 0>(101, c[0], true, brute_force_options(2));
  tally += run_suite<2, 4>(102, c[1], true, brute_force_options(6));
  tally += run_suite<3, 8>(103, c[2], true, brute_force_options(8));
  tally += run_suite<4, 2>(104, c[3], true, brute_force_options(6));
  tally += run_suite<5, 6>(105, c[4], true, brute_force_options(7));
  tally += run_suite<6, 8>(106, c[5], true, brute_force_options(7));
  check_tally(tally, small_counts);
}

}  // namespace qp_randomized_small_test
