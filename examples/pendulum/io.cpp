#include "io.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace pendulum::io {

void prepare_output_directory(const std::filesystem::path& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (!error && !std::filesystem::is_directory(directory, error) && !error) {
    error = std::make_error_code(std::errc::not_a_directory);
  }
  if (error) {
    throw Error("cannot create the output directory '" + directory.string() +
                "': " + error.message());
  }
  const std::filesystem::path probe = directory / ".ampc_write_probe";
  std::FILE* file = std::fopen(probe.c_str(), "w");
  if (file == nullptr || std::fclose(file) != 0) {
    const int code = errno;
    throw Error("cannot write into the output directory '" + directory.string() +
                "': " + std::strerror(code));
  }
  std::filesystem::remove(probe, error);  // a probe left behind is harmless
}

CsvWriter::CsvWriter(std::filesystem::path path, const std::vector<std::string>& columns)
    : path_(std::move(path)), file_(std::fopen(path_.c_str(), "w")) {
  if (file_ == nullptr) {
    const int code = errno;
    throw Error("cannot write '" + path_.string() + "': " + std::strerror(code));
  }
  for (const std::string& column : columns) text(column);
  end_row();
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void CsvWriter::separate() {
  if (row_started_) std::fputc(',', file_);
  row_started_ = true;
}

CsvWriter& CsvWriter::number(double value) {
  separate();
  std::fprintf(file_, "%.9g", value);
  return *this;
}

CsvWriter& CsvWriter::fixed(double value, int decimals) {
  separate();
  std::fprintf(file_, "%.*f", decimals, value);
  return *this;
}

CsvWriter& CsvWriter::integer(long long value) {
  separate();
  std::fprintf(file_, "%lld", value);
  return *this;
}

CsvWriter& CsvWriter::text(std::string_view value) {
  separate();
  std::fwrite(value.data(), 1, value.size(), file_);
  return *this;
}

CsvWriter& CsvWriter::blank() {
  separate();
  return *this;
}

void CsvWriter::end_row() {
  std::fputc('\n', file_);
  row_started_ = false;
}

void CsvWriter::close() {
  const bool written = std::ferror(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!written || !closed) throw Error("cannot write '" + path_.string() + "'");
}

Progress::Progress(std::size_t total) : total_(total), enabled_(isatty(fileno(stderr)) != 0) {}

Progress::~Progress() {
  clear();
}

void Progress::show(std::size_t done, std::string_view label) const {
  if (!enabled_) return;
  constexpr int width = 30;
  const std::size_t steps = finished_ + done;
  const double fraction = total_ > 0 ? static_cast<double>(steps) / static_cast<double>(total_) : 1;
  const int filled = static_cast<int>(fraction * width);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start_;
  std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu runs  %-20.*s %6.1f s", filled,
               "##############################", width - filled, "", steps, total_,
               static_cast<int>(label.size()), label.data(), elapsed.count());
  std::fflush(stderr);
}

void Progress::clear() const {
  if (enabled_) std::fputs("\r\033[K", stderr);
}

}  // namespace pendulum::io
