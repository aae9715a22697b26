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

// Replays every regular file of a directory; false (with the reason on stderr) when the
// directory cannot be read or an entry cannot be.
bool replay_directory(const std::filesystem::path& directory, int& replayed) {
  std::error_code error;
  std::filesystem::directory_iterator entry(directory, error);
  for (; !error && entry != std::filesystem::directory_iterator(); entry.increment(error)) {
    std::error_code type_error;
    const bool regular = entry->is_regular_file(type_error);
    if (type_error) {
      std::fprintf(stderr, "fuzz replay: cannot stat %s: %s\n", entry->path().c_str(),
                   type_error.message().c_str());
      return false;
    }
    if (!regular) continue;
    if (!replay_file(entry->path())) return false;
    ++replayed;
  }
  if (error) {
    std::fprintf(stderr, "fuzz replay: cannot list %s: %s\n", directory.c_str(),
                 error.message().c_str());
    return false;
  }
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
    std::error_code not_a_directory;
    if (std::filesystem::is_directory(arg, not_a_directory)) {
      if (!replay_directory(arg, replayed)) return 1;
    } else if (replay_file(arg)) {
      ++replayed;
    } else {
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
