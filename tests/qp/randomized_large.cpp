#include "randomized_suite.hpp"

namespace qp_randomized_large_test {

using namespace ampc::test::randomized;

TEST_CASE("randomized: larger problems against KKT") {
  const auto& c = large_counts;
  Tally tally;
  tally += run_suite<8, 12>(201, c[0], false);
  tally += run_suite<10, 0>(202, c[1], false);
  tally += run_suite<12, 24>(203, c[2], false);
  tally += run_suite<16, 40>(204, c[3], false);
  tally += run_suite<20, 20>(205, c[4], false);
  tally += run_suite<20, 40>(206, c[5], false);
  check_tally(tally, large_counts);
}

}  // namespace qp_randomized_large_test
