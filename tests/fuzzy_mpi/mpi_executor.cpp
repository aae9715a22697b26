// The MPI executor against the serial one, under mpirun (ctest fuzzy_mpi: 2 ranks). Checks on
// rank 0: both forms bit-identical to SerialExecutor; the lowest failing point and its status
// as the serial run reports them; a run cancelled part-way and resumed from its checkpoint
// equals the uninterrupted one. Exit code 0 when every check holds (every rank takes part).
#include <ampc/fuzzy/fuzzy.hpp>
#include <ampc/fuzzy_mpi/mpi_executor.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace fz = ampc::fuzzy;
namespace {

using Params = std::vector<fz::TriangularFuzzyNumber<>>;
const Params params{{-1.0, 0.5, 2.0}, {0.5, 1.0, 1.5}, {-2.0, -1.0, 1.0}};

// Non-monotone, two outputs, cost varying with the point (the ranks finish out of order).
std::vector<double> model(std::span<const double> p) {
  double spin = 0;
  const int work = 2000 + static_cast<int>(20000 * std::abs(p[0]));
  for (int i = 0; i < work; ++i) spin += std::sin(spin + p[1]);
  return {p[0] * p[0] - p[1] * p[2], std::sin(3 * p[0]) * p[1] + 1e-300 * spin};
}

int failures = 0;
void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzzy_mpi: FAILED: %s\n", what);
    ++failures;
  }
}

bool same_bits(const fz::TransformationResult<double>& a,
               const fz::TransformationResult<double>& b) {
  if (a.status != b.status || a.samples.outputs.cols() != b.samples.outputs.cols() ||
      a.samples.outputs.rows() != b.samples.outputs.rows() ||
      a.samples.outputs != b.samples.outputs) {
    return false;
  }
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    for (std::size_t j = 0; j < a.outputs[k].cuts().size(); ++j) {
      if (a.outputs[k].cuts()[j].lower != b.outputs[k].cuts()[j].lower ||
          a.outputs[k].cuts()[j].upper != b.outputs[k].cuts()[j].upper) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  fz::mpi::Environment environment(argc, argv);
  fz::mpi::MpiExecutor mpi;
  const bool root = mpi.holds_results();
  fz::SerialExecutor serial;

  for (const auto form : {fz::TransformationForm::Reduced, fz::TransformationForm::General}) {
    const auto distributed = fz::transformation_method(params, 3, model, form, {}, mpi);
    if (root) {
      const auto reference = fz::transformation_method(params, 3, model, form, {}, serial);
      check(reference && same_bits(distributed, reference), "MPI result == serial result");
      check(distributed.evaluations == reference.samples.num_points(), "every point once");
    } else {
      check(distributed.status == fz::FuzzyStatus::RemoteResult, "RemoteResult off rank 0");
    }
  }

  const auto failing = [](std::span<const double> p) {
    return p[0] > 1.0 ? std::nan("") : model(p)[0];
  };
  const auto general = fz::TransformationForm::General;
  const auto failed = fz::transformation_method(params, 4, failing, general, {}, mpi);
  if (root) {
    const auto reference = fz::transformation_method(params, 4, failing, general, {}, serial);
    check(failed.status == fz::FuzzyStatus::NonFiniteOutput, "the failure is reported");
    check(failed.failed_index == reference.failed_index, "the lowest failing point");
  }

  // Killed part-way (cancelled after 30 points), resumed from the checkpoint.
  const auto path = std::filesystem::temp_directory_path() / "ampc_fuzzy_mpi_test.ckpt";
  if (root) std::filesystem::remove(path);
  fz::Checkpoint checkpoint;
  fz::TransformationOptions options;
  if (root) {
    check(checkpoint.open(path, "mpi test") == fz::FuzzyStatus::Success, "checkpoint opens");
    options.checkpoint = &checkpoint;
  }
  options.progress = [](std::size_t done, std::size_t) { return done < 30; };
  const auto stopped = fz::transformation_method(params, 3, model, general, options, mpi);
  options.progress = nullptr;
  const auto resumed = fz::transformation_method(params, 3, model, general, options, mpi);
  if (root) {
    const auto reference = fz::transformation_method(params, 3, model, general, {}, serial);
    check(stopped.status == fz::FuzzyStatus::Cancelled, "the first run stops");
    check(same_bits(resumed, reference), "resumed == uninterrupted");
    check(resumed.restored >= 30 &&
              resumed.restored + resumed.evaluations == reference.samples.num_points(),
          "only the missing points are evaluated");
    std::printf("fuzzy_mpi: %d ranks, %zu points restored, %zu evaluated on resume, %d failures\n",
                mpi.size(), resumed.restored, resumed.evaluations, failures);
  }
  return failures == 0 ? 0 : 1;
}
