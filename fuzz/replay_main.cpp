// Replays fuzz inputs without libFuzzer: the `main` a fuzz target gets in the asan build, so that
// the seed corpus (each input that ever broke the contract) runs as an ordinary ctest under ASan
// and UBSan. Arguments are input files or directories of them; a contract violation aborts, as
// it would under libFuzzer.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

bool replay_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "fuzz replay: cannot read %s\n", path.c_str());
    return false;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  std::printf("fuzz replay: %s (%zu bytes)\n", path.c_str(), bytes.size());
  std::fflush(stdout);  // the name is on record before a crash
  LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <input file or directory>...\n", argv[0]);
    return 2;
  }
  int replayed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path arg(argv[i]);
    std::error_code error;
    if (std::filesystem::is_directory(arg, error)) {
      for (const auto& entry : std::filesystem::directory_iterator(arg, error)) {
        if (!entry.is_regular_file(error)) continue;
        if (!replay_file(entry.path())) return 1;
        ++replayed;
      }
    } else if (!replay_file(arg)) {
      return 1;
    } else {
      ++replayed;
    }
    if (error) {
      std::fprintf(stderr, "fuzz replay: cannot list %s: %s\n", argv[i], error.message().c_str());
      return 1;
    }
  }
  if (replayed == 0) {
    std::fprintf(stderr, "fuzz replay: no inputs\n");
    return 1;
  }
  std::printf("fuzz replay: %d inputs passed\n", replayed);
  return 0;
}
