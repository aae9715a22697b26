// Fuzz target: the transformation method with arbitrary triangular fuzzy numbers, levels and
// forms. Contract: the status is a named enum value; Success means finite, nested output cuts
// and exactly count_evaluations() model calls; any failure returns no outputs; the first
// parameter that is invalid (InvalidParameter) or has an α-cut end point outside the numeric
// domain (InvalidInput) is reported as such, with its index.
#include <ampc/fuzzy/fuzzy.hpp>

#include <fuzz_input.hpp>
#include <fuzz_support.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ampc::fuzzy;
  ampc::fuzz::FuzzInput in(data, size);
  const unsigned n = 1 + in.choice(3);
  std::vector<TriangularFuzzyNumber<double>> params;
  for (unsigned i = 0; i < n; ++i) {
    if (in.choice(2) == 0) {
      const double left = in.number(), peak = in.number(), right = in.number();
      params.emplace_back(left, peak, right);
    } else {
      const double nominal = in.number(), spread = in.number(2.0);
      params.emplace_back(nominal, Spread<double>{spread});
    }
  }
  const std::size_t levels = in.choice(7);  // 0 is invalid on purpose
  const auto form = in.choice(2) ? TransformationForm::General : TransformationForm::Reduced;
  const unsigned model_kind = in.choice(4);
  const auto model = [model_kind](std::span<const double> p) {
    double product = 1.0, sum = 0.0;
    for (double v : p) {
      product *= v;
      sum += v;
    }
    switch (model_kind) {
      case 0:
        return product;
      case 1:
        return sum * sum - product;
      case 2:
        return std::sin(sum) / p[0];  // may divide by zero: must be reported, not returned
      default:
        return std::exp(sum);  // may overflow
    }
  };
  TransformationOptions options;
  options.threads = 1;
  options.max_evaluations = 100'000;
  const auto result = transformation_method(params, levels, model, form, options);
  require(std::strcmp(to_string(result.status), "Unknown") != 0);
  if (levels >= 1) {  // parameters are read only after the levels are accepted
    for (std::size_t i = 0; i < params.size(); ++i) {
      const auto cuts = decompose(params[i], levels);
      bool outside = false;
      if (cuts) {
        for (const auto& cut : cuts.value.cuts()) {
          outside = outside || ampc::fuzz::outside_domain(cut.lower) ||
                    ampc::fuzz::outside_domain(cut.upper);
        }
      }
      if (!cuts || outside) {
        require(result.status ==
                    (cuts ? FuzzyStatus::InvalidInput : FuzzyStatus::InvalidParameter) &&
                result.failed_index == i);
        break;
      }
    }
  }
  if (!result) {
    require(result.outputs.empty());
    return 0;
  }
  const auto planned = count_evaluations(params, levels, form, options.max_evaluations);
  require(planned && planned.value == result.evaluations);
  require(result.outputs.size() == 1);
  const auto& cuts = result.outputs[0].cuts();
  require(cuts.size() == levels + 1);
  for (std::size_t j = 0; j < cuts.size(); ++j) {
    require(std::isfinite(cuts[j].lower) && std::isfinite(cuts[j].upper));
    require(cuts[j].lower <= cuts[j].upper);
    if (j > 0) require(cuts[j - 1].lower <= cuts[j].lower && cuts[j].upper <= cuts[j - 1].upper);
  }
  return 0;
}
