// The file and terminal output of the example programs: the output directory, CSV files and the
// progress bar. Failures throw io::Error, which cli::run reports with exit code 1.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pendulum::io {

/// An output that cannot be written; what() says which and why.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Creates @p directory when it is missing and checks that a file can be created in it (a probe
/// file, removed again), so that a program refuses an unusable --out before it simulates, not
/// after. Throws Error naming the directory.
void prepare_output_directory(const std::filesystem::path& directory);

/// One CSV file: the header line, then rows of comma-separated fields. Numbers are written with
/// a fixed format (number: 9 significant digits, fixed: a given count of decimals), so that the
/// files of two runs compare digit by digit.
class CsvWriter {
 public:
  /// Creates @p path and writes the header line of @p columns; throws Error when it cannot.
  CsvWriter(std::filesystem::path path, const std::vector<std::string>& columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  CsvWriter& number(double value);               ///< %.9g
  CsvWriter& fixed(double value, int decimals);  ///< %.<decimals>f
  CsvWriter& integer(long long value);           ///< %lld
  CsvWriter& text(std::string_view value);       ///< as is (no quoting: no commas expected)
  CsvWriter& blank();                            ///< an empty field: a value the row lacks
  void end_row();
  /// Closes the file; throws Error when any write failed.
  void close();

 private:
  void separate();

  std::filesystem::path path_;
  std::FILE* file_;
  bool row_started_ = false;
};

/// A one-line progress bar on stderr over a known number of steps that come in labelled parts
/// (pendulum_fuzzy: the closed-loop runs of one transformation per study and controller). Drawn
/// only when stderr is a terminal; erased by clear() before other output, and on destruction.
class Progress {
 public:
  explicit Progress(std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Draws the finished parts plus @p done steps of the current one, labelled @p label.
  void show(std::size_t done, std::string_view label) const;
  /// Ends the current part, which had @p steps steps.
  void finish_part(std::size_t steps) { finished_ += steps; }
  void clear() const;

 private:
  std::size_t total_;
  bool enabled_;
  std::size_t finished_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace pendulum::io
