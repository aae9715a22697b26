// Executors and checkpoints of the transformation method: every executor gives the serial
// result bit for bit; a run cancelled part-way (a killed job) and resumed from its checkpoint
// equals an uninterrupted one; a truncated, corrupt or foreign checkpoint is refused.
#include <ampc/fuzzy/fuzzy.hpp>

#include <doctest/doctest.h>

// Only ampc::fuzzy_mpi's header includes MPI; the fuzzy module never does.
#if defined(MPI_VERSION) || defined(OMPI_MPI_H)
#error "<ampc/fuzzy/fuzzy.hpp> includes <mpi.h>"
#endif

#include <atomic>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

namespace fuzzy_executors_test {

namespace fz = ampc::fuzzy;
namespace {

using Params = std::vector<fz::TriangularFuzzyNumber<>>;
const Params params{{-1.0, 0.5, 2.0}, {0.5, 1.0, 1.5}, {-2.0, -1.0, 1.0}};

// Non-monotone, three outputs; its cost varies with the point, so the threads finish out of
// order.
std::vector<double> model(std::span<const double> p) {
  double spin = 0;
  const int work = 200 + static_cast<int>(1000 * std::abs(p[0]));
  for (int i = 0; i < work; ++i) spin += std::sin(spin + p[1]);
  return {p[0] * p[0] - p[1] * p[2], std::sin(3 * p[0]) * p[1] + 1e-300 * spin,
          std::exp(p[2]) - p[0]};
}

bool same_bits(const fz::TransformationResult<double>& a,
               const fz::TransformationResult<double>& b) {
  if (a.status != b.status || a.outputs.size() != b.outputs.size()) return false;
  if (a.samples.outputs.rows() != b.samples.outputs.rows() ||
      a.samples.outputs.cols() != b.samples.outputs.cols() ||
      a.samples.outputs != b.samples.outputs) {
    return false;
  }
  for (std::size_t k = 0; k < a.outputs.size(); ++k) {
    const auto& ca = a.outputs[k].cuts();
    const auto& cb = b.outputs[k].cuts();
    for (std::size_t j = 0; j < ca.size(); ++j) {
      if (ca[j].lower != cb[j].lower || ca[j].upper != cb[j].upper) return false;
    }
  }
  return true;
}

std::filesystem::path scratch(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("ampc_fuzzy_" + name);
  std::filesystem::remove(path);
  return path;
}

// An executor of a process that does not hold the results (an MPI worker rank).
struct RemoteExecutor {
  [[nodiscard]] bool holds_results() const noexcept { return false; }
  template <fz::GridWork W>
  void run(W& /*work*/) const {}
};

}  // namespace

static_assert(fz::Executor<fz::SerialExecutor>);
static_assert(fz::Executor<fz::ThreadExecutor>);
static_assert(fz::Executor<RemoteExecutor>);
static_assert(!fz::Executor<int>);

TEST_CASE("executors: serial and every thread count give the same bits, both forms") {
  for (const auto form : {fz::TransformationForm::Reduced, fz::TransformationForm::General}) {
    CAPTURE(fz::to_string(form));
    fz::SerialExecutor serial;
    const auto reference = fz::transformation_method(params, 3, model, form, {}, serial);
    REQUIRE(reference);
    CHECK(reference.evaluations == reference.samples.num_points());
    CHECK(reference.restored == 0);
    for (const unsigned threads : {1u, 2u, 3u, 7u}) {
      CAPTURE(threads);
      fz::ThreadExecutor pool{threads};
      const auto r = fz::transformation_method(params, 3, model, form, {}, pool);
      CHECK(same_bits(r, reference));
    }
  }
}

TEST_CASE("executors: the lowest failing point is reported whatever the executor") {
  const auto failing = [](std::span<const double> p) {
    return p[0] > 1.0 ? std::nan("") : p[0] + p[1];  // fails on every point with p₀ > 1
  };
  fz::SerialExecutor serial;
  const auto a =
      fz::transformation_method(params, 4, failing, fz::TransformationForm::General, {}, serial);
  fz::ThreadExecutor pool{4};
  const auto b =
      fz::transformation_method(params, 4, failing, fz::TransformationForm::General, {}, pool);
  REQUIRE(a.status == fz::FuzzyStatus::NonFiniteOutput);
  CHECK(b.status == a.status);
  CHECK(b.failed_index == a.failed_index);
  CHECK(b.failed_point == a.failed_point);
}

TEST_CASE("executors: a process that does not hold the results gets RemoteResult") {
  RemoteExecutor remote;
  const auto r =
      fz::transformation_method(params, 2, model, fz::TransformationForm::Reduced, {}, remote);
  CHECK(r.status == fz::FuzzyStatus::RemoteResult);
  CHECK(r.outputs.empty());
  CHECK(fz::influence_measures(r, 0).status == fz::FuzzyStatus::NotAnalysed);
}

TEST_CASE("checkpoint: a run stopped part-way resumes to the uninterrupted result") {
  const auto form = fz::TransformationForm::General;
  fz::SerialExecutor serial;
  const auto reference = fz::transformation_method(params, 3, model, form, {}, serial);
  REQUIRE(reference);
  const std::size_t total = reference.samples.num_points();

  const auto path = scratch("resume.ckpt");
  for (const unsigned threads : {1u, 3u}) {
    CAPTURE(threads);
    std::filesystem::remove(path);
    fz::Checkpoint checkpoint;
    REQUIRE(checkpoint.open(path, "test study") == fz::FuzzyStatus::Success);
    fz::TransformationOptions options;
    options.checkpoint = &checkpoint;
    options.checkpoint_label = "model";
    options.progress = [](std::size_t done, std::size_t) { return done < 40; };  // "killed"
    fz::ThreadExecutor pool{threads};
    const auto stopped = fz::transformation_method(params, 3, model, form, options, pool);
    REQUIRE(stopped.status == fz::FuzzyStatus::Cancelled);
    const std::size_t written = checkpoint.records();
    CHECK(written >= 40);
    CHECK(written < total);
    checkpoint.close();

    // A new process: reopen, resume.
    fz::Checkpoint reopened;
    REQUIRE(reopened.open(path, "test study") == fz::FuzzyStatus::Success);
    CHECK(reopened.records() == written);
    std::atomic<std::size_t> calls{0};
    const auto counted = [&calls](std::span<const double> p) {
      ++calls;
      return model(p);
    };
    options.checkpoint = &reopened;
    std::size_t first_progress = 0;
    options.progress = [&first_progress](std::size_t done, std::size_t) {
      if (first_progress == 0) first_progress = done;
      return true;
    };
    const auto resumed = fz::transformation_method(params, 3, counted, form, options, pool);
    REQUIRE(resumed);
    CHECK(same_bits(resumed, reference));
    CHECK(resumed.restored == written);
    CHECK(resumed.evaluations == total - written);
    CHECK(calls == total - written);
    CHECK(first_progress == written + 1);
    CHECK(reopened.records() == total);

    // Everything restored: no model call at all.
    calls = 0;
    const auto again = fz::transformation_method(params, 3, counted, form, options, pool);
    CHECK(same_bits(again, reference));
    CHECK(calls == 0);
    CHECK(again.restored == total);
  }
}

TEST_CASE("checkpoint: transformations sharing a file keep their own records") {
  const auto path = scratch("sections.ckpt");
  fz::Checkpoint checkpoint;
  REQUIRE(checkpoint.open(path, "two") == fz::FuzzyStatus::Success);
  fz::TransformationOptions options;
  options.checkpoint = &checkpoint;
  fz::SerialExecutor serial;
  const auto reduced = fz::TransformationForm::Reduced;
  options.checkpoint_label = "a";
  REQUIRE(fz::transformation_method(params, 2, model, reduced, options, serial));
  options.checkpoint_label = "b";
  const auto negated = [](std::span<const double> p) { return -p[0]; };
  const auto b = fz::transformation_method(params, 2, negated, reduced, options, serial);
  REQUIRE(b);
  CHECK(b.restored == 0);  // label "a"'s records are not "b"'s
  const auto other_levels = fz::transformation_method(params, 3, negated, reduced, options, serial);
  CHECK(other_levels.restored == 0);  // nor those of another grid
  CHECK(fz::transformation_method(params, 2, negated, reduced, {}, serial).outputs[0].support() ==
        b.outputs[0].support());
}

TEST_CASE("checkpoint: truncated, corrupt, foreign and non-checkpoint files are refused") {
  const auto path = scratch("bad.ckpt");
  {
    fz::Checkpoint checkpoint;
    REQUIRE(checkpoint.open(path, "study") == fz::FuzzyStatus::Success);
    fz::TransformationOptions options;
    options.checkpoint = &checkpoint;
    fz::SerialExecutor serial;
    REQUIRE(fz::transformation_method(params, 2, model, fz::TransformationForm::Reduced, options,
                                      serial));
  }
  const auto size = std::filesystem::file_size(path);
  const auto expect = [&](const std::filesystem::path& file, const char* study,
                          fz::FuzzyStatus status, const std::string& words) {
    fz::Checkpoint checkpoint;
    CHECK(checkpoint.open(file, study) == status);
    CHECK_FALSE(checkpoint.is_open());
    CHECK(checkpoint.error().find(file.string()) != std::string::npos);
    CHECK(checkpoint.error().find(words) != std::string::npos);
  };
  expect(path, "another study", fz::FuzzyStatus::CheckpointMismatch, "belongs to another study");

  const auto truncated = scratch("truncated.ckpt");
  std::filesystem::copy_file(path, truncated);
  std::filesystem::resize_file(truncated, size - 3);
  expect(truncated, "study", fz::FuzzyStatus::CheckpointCorrupt, "truncated record");

  const auto flipped = scratch("flipped.ckpt");
  std::filesystem::copy_file(path, flipped);
  {
    std::fstream f(flipped, std::ios::binary | std::ios::in | std::ios::out);
    f.seekg(static_cast<std::streamoff>(size - 20));
    const char c = static_cast<char>(f.get());
    f.seekp(static_cast<std::streamoff>(size - 20));
    f.put(static_cast<char>(c ^ 0x10));
  }
  expect(flipped, "study", fz::FuzzyStatus::CheckpointCorrupt, "corrupt record");

  const auto text = scratch("text.ckpt");
  std::ofstream(text) << "t,r_x\n0,0\n";
  expect(text, "study", fz::FuzzyStatus::CheckpointMismatch, "not an ampc fuzzy checkpoint");

  // A transformation given a refused checkpoint evaluates nothing.
  fz::Checkpoint refused;
  REQUIRE(refused.open(truncated, "study") == fz::FuzzyStatus::CheckpointCorrupt);
  fz::TransformationOptions options;
  options.checkpoint = &refused;
  fz::SerialExecutor serial;
  std::size_t calls = 0;
  const auto counted = [&calls](std::span<const double> p) {
    ++calls;
    return p[0];
  };
  CHECK(fz::transformation_method(params, 2, counted, fz::TransformationForm::Reduced, options,
                                  serial)
            .status == fz::FuzzyStatus::CheckpointIoError);
  CHECK(calls == 0);
}

}  // namespace fuzzy_executors_test
