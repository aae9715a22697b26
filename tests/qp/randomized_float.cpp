#include "randomized_suite.hpp"

namespace qp_randomized_float_test {

using namespace ampc::test::randomized;

TEST_CASE("randomized: float instantiation with looser tolerances") {
  // Float keeps about 7 digits: condition numbers up to ~1e3 and no sides exactly through the
  // generating point, so that round-off does not decide which constraints are active.
  const auto for_float = [](ampc::test::GeneratorOptions options) {
    options.tight_probability = 0.0;
    options.conditioning_decades = 1.0;
    options.scaling_probability = 0.0;
    return options;
  };
  const ampc::test::GeneratorOptions options = for_float({});
  const ampc::test::GeneratorOptions small = for_float(brute_force_options(7));
  Tally tally;
  tally += run_suite<3, 4, float>(301, float_counts[0], true, small);
  tally += run_suite<10, 12, float>(302, float_counts[1], false, options);
  CHECK(tally.problems == (float_counts[0] + float_counts[1]) / scale_down);
}

}  // namespace qp_randomized_float_test
